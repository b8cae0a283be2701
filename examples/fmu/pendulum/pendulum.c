/* The Salgado 2014 pendulum (seed 000, eq. 42) as an FMI 2.0 FMU, model exchange and
 * co-simulation, written for slidemode's tests, benches and examples: the same operations as
 * slidemode's built-in `pendulum` plant (crates/slidemode-plants/src/pendulum.rs),
 *
 *     theta' = omega,
 *     omega' = torque/J - (m g l / (2 J)) sin(theta) - (b/J) omega + eta,
 *
 * with the C library's sin. Besides the pendulum it has an end stop and a kick, to exercise the
 * importer's events, and two fault switches, to exercise its error paths:
 *   - state event: when theta rises through `stop_angle`, theta := stop_angle and
 *     omega := -restitution * omega (a wall);
 *   - time event: at t = `kick_time` (if >= 0), omega := omega + `kick`;
 *   - after t >= `fail_after`, fmi2DoStep and fmi2GetDerivatives return fmi2Error;
 *   - after t >= `nan_after`, the derivatives (and a step's result) are NaN.
 * Co-simulation integrates with `substeps` classical RK4 steps per communication step.
 *
 * The FMI 2.0 types are restated here (fmi2TypesPlatform.h of the standard: fmi2Real is
 * double, fmi2Integer and fmi2Boolean are int, fmi2ValueReference is unsigned int) so that the
 * file builds with nothing but a C compiler. */
#include <stdarg.h>
#include <stddef.h>

#include "model.h"

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;
    fmi2Boolean nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

#define GUID "{5b1f3c2e-8d4a-4f0b-9c7e-slidemode-pendulum}"

static void log_error(Model *m, const char *message) {
    const fmi2CallbackFunctions *cb = (const fmi2CallbackFunctions *)m->logger;
    if (cb && cb->logger) {
        cb->logger(cb->componentEnvironment, m->name, fmi2Error, "error", "%s", message);
    }
}

/* The instance: the model and the importer's callbacks (the model first: a Model* is one). */
typedef struct {
    Model m;
    fmi2CallbackFunctions cb;
} Instance;

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Instance *inst;
    (void)type; (void)resources; (void)visible; (void)logging;
    if (!cb || !guid || strcmp(guid, GUID) != 0) {
        if (cb && cb->logger) {
            cb->logger(cb->componentEnvironment, name, fmi2Error, "error", "GUID mismatch: %s", guid ? guid : "(null)");
        }
        return NULL;
    }
    inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    inst->cb = *cb;
    inst->m.logger = &inst->cb;
    inst->m.log_error = log_error;
    strncpy(inst->m.name, name ? name : "pendulum", sizeof inst->m.name - 1);
    model_defaults(&inst->m);
    return inst;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
    (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
    ((Model *)c)->time = start;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (model_check(m)) return fmi2Error;
    model_update_derivatives(m);
    return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = (Model *)c;
    size_t i;
    model_update_derivatives(m);
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return fmi2Error;
        v[i] = m->r[vr[i]];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (!model_settable(vr[i])) return fmi2Error;
        m->r[vr[i]] = v[i];
    }
    return fmi2OK;
}

#define UNSUPPORTED_GET(name, type)                                                         \
    EXPORT fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, type v[]) { \
        (void)c; (void)vr; (void)v;                                                         \
        return n == 0 ? fmi2OK : fmi2Error;                                                 \
    }
UNSUPPORTED_GET(fmi2GetInteger, fmi2Integer)
UNSUPPORTED_GET(fmi2GetBoolean, fmi2Boolean)
UNSUPPORTED_GET(fmi2GetString, fmi2String)
#define UNSUPPORTED_SET(name, type)                                                               \
    EXPORT fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, const type v[]) { \
        (void)c; (void)vr; (void)v;                                                               \
        return n == 0 ? fmi2OK : fmi2Error;                                                       \
    }
UNSUPPORTED_SET(fmi2SetInteger, fmi2Integer)
UNSUPPORTED_SET(fmi2SetBoolean, fmi2Boolean)
UNSUPPORTED_SET(fmi2SetString, fmi2String)

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)c; (void)s; (void)n; return fmi2Error; }
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[],
                                               size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return fmi2Error;
}

/* ---- model exchange ---- */

EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    int changed;
    double next;
    info->newDiscreteStatesNeeded = 0;
    info->terminateSimulation = 0;
    info->nominalsOfContinuousStatesChanged = 0;
    info->nextEventTimeDefined = model_event((Model *)c, &changed, &next);
    info->valuesOfContinuousStatesChanged = changed;
    info->nextEventTime = next;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_prior, fmi2Boolean *event, fmi2Boolean *terminate) {
    (void)c; (void)no_prior;
    *event = 0;
    *terminate = 0;
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }

EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    Model *m = (Model *)c;
    if (n != 2) return fmi2Error;
    m->r[THETA] = x[0];
    m->r[OMEGA] = x[1];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n) {
    Model *m = (Model *)c;
    double x[2] = {m->r[THETA], m->r[OMEGA]};
    if (n != 2) return fmi2Error;
    if (model_derivatives_available(m)) return fmi2Error;
    model_derivatives(m, m->time, x, dx);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t n) {
    if (n != 1) return fmi2Error;
    z[0] = model_indicator((Model *)c);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    Model *m = (Model *)c;
    if (n != 2) return fmi2Error;
    x[0] = m->r[THETA];
    x[1] = m->r[OMEGA];
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    size_t i;
    (void)c;
    for (i = 0; i < n; i++) x[i] = 1.0;
    return fmi2OK;
}

/* ---- co-simulation ---- */

EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)o; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) {
    (void)c; (void)vr; (void)o; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)no_prior;
    return model_do_step((Model *)c, t, h) ? fmi2Error : fmi2OK;
}

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
#define STATUS_GETTER(name, type)                                                   \
    EXPORT fmi2Status name(fmi2Component c, const fmi2StatusKind s, type *v) {       \
        (void)c; (void)s; (void)v;                                                  \
        return fmi2Discard;                                                         \
    }
STATUS_GETTER(fmi2GetStatus, fmi2Status)
STATUS_GETTER(fmi2GetRealStatus, fmi2Real)
STATUS_GETTER(fmi2GetIntegerStatus, fmi2Integer)
STATUS_GETTER(fmi2GetBooleanStatus, fmi2Boolean)
STATUS_GETTER(fmi2GetStringStatus, fmi2String)
