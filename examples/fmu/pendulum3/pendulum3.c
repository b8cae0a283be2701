/* The example pendulum (../pendulum/pendulum.c says what it is) as an FMI 3.0 FMU, model
 * exchange and co-simulation, for slidemode's importer tests: the same model
 * (../pendulum/model.h) behind the FMI 3.0 functions an importer calls. The FMI 3.0 types are
 * restated (fmi3PlatformTypes.h: fmi3Float64 is double, fmi3Boolean is C's bool,
 * fmi3ValueReference is uint32_t) so that it builds with nothing but a C compiler. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../pendulum/model.h"

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

#define TOKEN "{5b1f3c2e-8d4a-4f0b-9c7e-slidemode-pendulum3}"

static void log_error(Model *m, const char *message) {
    fmi3LogMessageCallback log = (fmi3LogMessageCallback)m->logger;
    if (log) log(m->environment, fmi3Error, "error", message);
}

static fmi3Instance instantiate(fmi3String name, fmi3String token, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    Model *m;
    if (!token || strcmp(token, TOKEN) != 0) {
        if (log) log(env, fmi3Error, "error", "instantiation token mismatch");
        return NULL;
    }
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->environment = env;
    m->logger = (void *)log;
    m->log_error = log_error;
    strncpy(m->name, name ? name : "pendulum3", sizeof m->name - 1);
    model_defaults(m);
    return m;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                                 fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
    (void)resources; (void)visible; (void)logging;
    return instantiate(name, token, env, log);
}

EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
                                                fmi3Boolean logging, fmi3Boolean event_mode, fmi3Boolean early_return,
                                                const fmi3ValueReference required[], size_t n_required,
                                                fmi3InstanceEnvironment env, fmi3LogMessageCallback log, void *intermediate) {
    (void)resources; (void)visible; (void)logging; (void)event_mode; (void)early_return; (void)required;
    (void)n_required; (void)intermediate;
    return instantiate(name, token, env, log);
}

EXPORT void fmi3FreeInstance(fmi3Instance c) { free(c); }

EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tol_defined, fmi3Float64 tol, fmi3Float64 start,
                                              fmi3Boolean stop_defined, fmi3Float64 stop) {
    (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
    ((Model *)c)->time = start;
    return fmi3OK;
}

EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = (Model *)c;
    if (model_check(m)) return fmi3Error;
    model_update_derivatives(m);
    return fmi3OK;
}

EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { (void)c; return fmi3OK; }

EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, fmi3Float64 v[], size_t nv) {
    Model *m = (Model *)c;
    size_t i;
    if (nv != n) return fmi3Error;
    model_update_derivatives(m);
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return fmi3Error;
        v[i] = m->r[vr[i]];
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[], size_t nv) {
    Model *m = (Model *)c;
    size_t i;
    if (nv != n) return fmi3Error;
    for (i = 0; i < n; i++) {
        if (!model_settable(vr[i])) return fmi3Error;
        m->r[vr[i]] = v[i];
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { (void)c; return fmi3OK; }

EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *again, fmi3Boolean *terminate, fmi3Boolean *nominals,
                                           fmi3Boolean *changed, fmi3Boolean *next_defined, fmi3Float64 *next) {
    int values;
    *again = false;
    *terminate = false;
    *nominals = false;
    *next_defined = model_event((Model *)c, &values, next) != 0;
    *changed = values != 0;
    return fmi3OK;
}

EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { (void)c; return fmi3OK; }

EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean no_prior, fmi3Boolean *event, fmi3Boolean *terminate) {
    (void)c; (void)no_prior;
    *event = false;
    *terminate = false;
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 t) { ((Model *)c)->time = t; return fmi3OK; }

EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n) {
    Model *m = (Model *)c;
    if (n != 2) return fmi3Error;
    m->r[THETA] = x[0];
    m->r[OMEGA] = x[1];
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t n) {
    Model *m = (Model *)c;
    double x[2] = {m->r[THETA], m->r[OMEGA]};
    if (n != 2) return fmi3Error;
    if (model_derivatives_available(m)) return fmi3Error;
    model_derivatives(m, m->time, x, dx);
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t n) {
    if (n != 1) return fmi3Error;
    z[0] = model_indicator((Model *)c);
    return fmi3OK;
}

EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n) {
    Model *m = (Model *)c;
    if (n != 2) return fmi3Error;
    x[0] = m->r[THETA];
    x[1] = m->r[OMEGA];
    return fmi3OK;
}

EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean no_prior, fmi3Boolean *event,
                             fmi3Boolean *terminate, fmi3Boolean *early, fmi3Float64 *last) {
    (void)no_prior;
    *event = false;
    *terminate = false;
    *early = false;
    *last = t + h;
    return model_do_step((Model *)c, t, h) ? fmi3Error : fmi3OK;
}
