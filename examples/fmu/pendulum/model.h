/* The pendulum model shared by the FMI 2.0 (pendulum.c) and FMI 3.0 (../pendulum3/pendulum3.c)
 * wrappers: the values, the right-hand side, the events and the co-simulation step. See
 * pendulum.c for what the model is. */
#ifndef SLIDEMODE_EXAMPLE_PENDULUM_MODEL_H
#define SLIDEMODE_EXAMPLE_PENDULUM_MODEL_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
#define EXPORT __declspec(dllexport)
#else
#define EXPORT __attribute__((visibility("default")))
#endif

/* Value references: the order of the value array. */
enum {
    THETA, OMEGA, DER_THETA, DER_OMEGA, TORQUE, ETA,
    M, L, G, B, J, STOP_ANGLE, RESTITUTION, KICK_TIME, KICK, FAIL_AFTER, NAN_AFTER, SUBSTEPS,
    GAP, /* the end stop's event indicator, stop_angle - theta (FMI 3.0 names it) */
    N_REALS
};

typedef struct Model Model;
struct Model {
    double r[N_REALS];
    double time;
    int kicked;
    /* The wrapper's logger: writes an error message for this instance. */
    void (*log_error)(Model *m, const char *message);
    void *environment;
    void *logger;
    char name[64];
};

static void model_defaults(Model *m) {
    m->r[THETA] = -1.0;
    m->r[OMEGA] = 3.0;
    m->r[M] = 1.1;
    m->r[L] = 1.0;
    m->r[G] = 9.81;
    m->r[B] = 0.18;
    m->r[J] = 1.1;
    m->r[STOP_ANGLE] = 1e300;
    m->r[RESTITUTION] = 0.5;
    m->r[KICK_TIME] = -1.0;
    m->r[KICK] = 0.0;
    m->r[FAIL_AFTER] = 1e300;
    m->r[NAN_AFTER] = 1e300;
    m->r[SUBSTEPS] = 1.0;
}

/* 0 when the parameters are admissible. */
static int model_check(Model *m) {
    if (!(m->r[M] > 0.0 && m->r[L] > 0.0 && m->r[J] > 0.0)) {
        m->log_error(m, "m, l and J must be positive");
        return 1;
    }
    return 0;
}

static void model_derivatives(const Model *m, double t, const double *x, double *dx) {
    const double *r = m->r;
    double gc = r[M] * r[G] * r[L] / (2.0 * r[J]);
    dx[0] = x[1];
    dx[1] = r[TORQUE] / r[J] - gc * sin(x[0]) - r[B] / r[J] * x[1] + r[ETA];
    if (t >= r[NAN_AFTER]) {
        dx[0] = NAN;
        dx[1] = NAN;
    }
}

static void model_update_derivatives(Model *m) {
    double x[2] = {m->r[THETA], m->r[OMEGA]}, dx[2];
    model_derivatives(m, m->time, x, dx);
    m->r[DER_THETA] = dx[0];
    m->r[DER_OMEGA] = dx[1];
    m->r[GAP] = m->r[STOP_ANGLE] - m->r[THETA];
}

/* Whether vr may be set (the derivatives and the indicator are computed). */
static int model_settable(unsigned int vr) { return vr < N_REALS && vr != DER_THETA && vr != DER_OMEGA && vr != GAP; }

/* The end stop's indicator: positive while theta is below it. */
static double model_indicator(const Model *m) { return m->r[STOP_ANGLE] - m->r[THETA]; }

/* The event update at the current time: the wall and the kick. Sets *changed when a state was
 * reset; returns whether a next time event is defined (then *next holds it). */
static int model_event(Model *m, int *changed, double *next) {
    *changed = 0;
    if (m->r[THETA] >= m->r[STOP_ANGLE] && m->r[OMEGA] > 0.0) {
        m->r[THETA] = m->r[STOP_ANGLE];
        m->r[OMEGA] = -m->r[RESTITUTION] * m->r[OMEGA];
        *changed = 1;
    }
    if (m->r[KICK_TIME] >= 0.0 && !m->kicked && m->time >= m->r[KICK_TIME]) {
        m->r[OMEGA] += m->r[KICK];
        m->kicked = 1;
        *changed = 1;
    }
    *next = m->r[KICK_TIME];
    return m->r[KICK_TIME] >= 0.0 && !m->kicked;
}

/* 0 when the derivatives can be computed at the current time. */
static int model_derivatives_available(Model *m) {
    if (m->time >= m->r[FAIL_AFTER]) {
        m->log_error(m, "the derivatives failed on request (fail_after)");
        return 1;
    }
    return 0;
}

/* Co-simulation: `substeps` classical RK4 steps over [t, t + h]; 0 on success. */
static int model_do_step(Model *m, double t, double h) {
    int n = (int)m->r[SUBSTEPS], k, i;
    double x[2] = {m->r[THETA], m->r[OMEGA]}, s[2], k1[2], k2[2], k3[2], k4[2], dt, tk;
    if (t >= m->r[FAIL_AFTER]) {
        m->log_error(m, "the step failed on request (fail_after)");
        return 1;
    }
    if (n < 1) n = 1;
    dt = h / n;
    for (k = 0; k < n; k++) {
        tk = t + k * dt;
        model_derivatives(m, tk, x, k1);
        for (i = 0; i < 2; i++) s[i] = x[i] + 0.5 * dt * k1[i];
        model_derivatives(m, tk + 0.5 * dt, s, k2);
        for (i = 0; i < 2; i++) s[i] = x[i] + 0.5 * dt * k2[i];
        model_derivatives(m, tk + 0.5 * dt, s, k3);
        for (i = 0; i < 2; i++) s[i] = x[i] + dt * k3[i];
        model_derivatives(m, tk + dt, s, k4);
        for (i = 0; i < 2; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    m->r[THETA] = x[0];
    m->r[OMEGA] = x[1];
    m->time = t + h;
    return 0;
}

#endif
