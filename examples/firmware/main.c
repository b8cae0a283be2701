/* The firmware's C side (scripts/firmware): runs the Rust loop (src/lib.rs) in f64 and in f32
 * on the Cortex-M4F and prints each recorded row's bits through semihosting, in the format of
 * the host run (`cargo run --example host`): "f64 <t> <theta> <omega> <torque>", 16 hex digits
 * of each value's IEEE-754 double bits. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef void (*report_fn)(const double *row);
int firmware_run_f64(report_fn report);
int firmware_run_f32(report_fn report);

static const char *precision;

static void report(const double *row) {
    printf("%s", precision);
    for (int i = 0; i < 4; i++) {
        uint64_t bits;
        memcpy(&bits, &row[i], sizeof bits);
        printf(" %08lx%08lx", (unsigned long)(bits >> 32), (unsigned long)(bits & 0xffffffffu));
    }
    printf("\n");
}

int main(void) {
    precision = "f64";
    int failed = firmware_run_f64(report);
    precision = "f32";
    failed |= firmware_run_f32(report);
    return failed;
}
