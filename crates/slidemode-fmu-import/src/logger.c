/* FMI 2.0's logger is variadic (fmi2CallbackLogger); stable Rust cannot define such a function,
 * so this one formats the message and passes the text to Rust's slidemode_fmu_log. */
#include <stdarg.h>
#include <stdio.h>

void slidemode_fmu_log(void *environment, int status, const char *category, const char *text);

void slidemode_fmu_logger(void *environment, const char *instance, int status,
                          const char *category, const char *message, ...) {
    char text[1024];
    va_list args;
    (void)instance;
    if (message == NULL) {
        message = "";
    }
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    slidemode_fmu_log(environment, status, category, text);
}
