/* Plain C references of two slidemode closed loops, written the way an engineer writes a
 * simulation by hand: one right-hand side, classic RK4, the metrics accumulated on the fly.
 * They are the yardstick of `scripts/bench` (slidemode ns/step against these, in one run).
 * Compiled by build.rs with -O3 (no -ffast-math: slidemode does not use it either). */
#include <math.h>
#include <stdint.h>

typedef struct {
    double max_abs_error;  /* max |e| over the run */
    double ise;            /* sum of e^2 dt (left sums) */
    double energy;         /* sum of u^2 dt (left sums) */
    double final_state[5];
} loop_result;

static inline double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }

/* ---- seed 001 section 4.1: DC motor-pendulum, super-twisting observer, PD + smooth estimator ----
 * x = [theta, omega, x1_hat, x2_hat, w_hat]; reference sin(t/2); load 0.84 + 0.2 sin(t/5). */
typedef struct {
    double f0, fc, gml, ku;          /* plant, per unit inertia */
    double a1, a2, damping, ku_obs;  /* observer (12) */
    double kp, kd, f0c, slope, km, k, ki, l; /* law (24) */
} aguilar_params;

static void aguilar_rhs(const aguilar_params *p, double t, const double *x, double *dx,
                        double *e_out, double *u_out) {
    double r = sin(0.5 * t), r1 = 0.5 * cos(0.5 * t), r2 = -0.25 * sin(0.5 * t);
    double w = 0.84 + 0.2 * sin(0.2 * t);
    double e = x[0] - r;
    double d = x[3] - r1;
    double s = d + p->l * e;
    double pd = -(p->kp * e + p->kd * d);
    double ff = p->f0c * (d + r1) + r2;
    double ls = p->slope * s;
    double th = tanh(ls);
    double gain = p->k * p->slope * (1.0 - th * th);
    double nu = pd + ff - x[4];
    double u = nu / p->ku;
    double e1 = x[2] - x[0];
    dx[0] = x[1];
    dx[1] = -p->f0 * x[1] - p->fc * sgn(x[1]) - p->gml * sin(x[0]) + w + p->ku * u;
    dx[2] = x[3] - p->a1 * sqrt(fabs(e1)) * sgn(e1);
    dx[3] = -p->damping * x[3] + p->ku_obs * u - p->a2 * sgn(e1);
    dx[4] = (-p->km + gain) * x[4] + p->km * p->k * th + gain * p->ki * s;
    *e_out = e;
    *u_out = u;
}

/* The loop with gravity coefficient `gml` (14.03 printed): the unit of the batch references. */
void slidemode_c_aguilar_gravity(double gml, uint64_t steps, double dt, loop_result *out) {
    aguilar_params p = {0.1, 1.3, gml, 5.4, 3.7, 41.6, 0.1, 5.4,
                        16.0, 8.4, 0.1, 40.0, 12000.0, 61.28, 0.0, 0.0};
    double c = p.kd + p.f0c, root = 0.5 * sqrt(c * c - 4.0 * p.kp);
    p.ki = 0.5 * c + root;
    p.l = 0.5 * c - root;
    double x[5] = {-1.57, 0.0, 0.0, 0.0, 0.0}, k1[5], k2[5], k3[5], k4[5], tmp[5];
    double e, u, ignore_e, ignore_u, max_e = 0.0, ise = 0.0, energy = 0.0;
    for (uint64_t n = 0; n < steps; n++) {
        double t = (double)n * dt, h = 0.5 * dt;
        aguilar_rhs(&p, t, x, k1, &e, &u);
        if (fabs(e) > max_e) max_e = fabs(e);
        ise += e * e * dt;
        energy += u * u * dt;
        for (int i = 0; i < 5; i++) tmp[i] = x[i] + h * k1[i];
        aguilar_rhs(&p, t + h, tmp, k2, &ignore_e, &ignore_u);
        for (int i = 0; i < 5; i++) tmp[i] = x[i] + h * k2[i];
        aguilar_rhs(&p, t + h, tmp, k3, &ignore_e, &ignore_u);
        for (int i = 0; i < 5; i++) tmp[i] = x[i] + dt * k3[i];
        aguilar_rhs(&p, t + dt, tmp, k4, &ignore_e, &ignore_u);
        for (int i = 0; i < 5; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out->max_abs_error = max_e;
    out->ise = ise;
    out->energy = energy;
    for (int i = 0; i < 5; i++) out->final_state[i] = x[i];
}

void slidemode_c_aguilar(uint64_t steps, double dt, loop_result *out) {
    slidemode_c_aguilar_gravity(14.03, steps, dt, out);
}

/* ---- seed 000 section 4.1: pendulum, PD with a 1 ms backward difference, x* = pi/2 ----
 * x = [theta, omega]; disturbance 0.5 sin 2t + 0.5 cos 5t; u = J (-(110 e + 85 d)). */
static void pendulum_rhs(double t, const double *x, double u, double *dx) {
    const double mass = 1.1, length = 1.0, gravity = 9.81, friction = 0.18, inertia = 1.1;
    double w = 0.5 * sin(2.0 * t) + 0.5 * sin(5.0 * t + 1.5707963267948966);
    dx[0] = x[1];
    dx[1] = u / inertia - mass * gravity * length / (2.0 * inertia) * sin(x[0])
            - friction / inertia * x[1] + w;
}

void slidemode_c_pendulum_pd(uint64_t steps, double dt, loop_result *out) {
    const double inertia = 1.1, target = 1.5707963267948966, h_bd = 1e-3;
    const uint64_t every = 10; /* 1 ms at dt = 1e-4 */
    double x[2] = {-1.0, 3.0}, k1[2], k2[2], k3[2], k4[2], tmp[2];
    double previous = 0.0, d = 0.0, max_e = 0.0, ise = 0.0, energy = 0.0;
    for (uint64_t n = 0; n < steps; n++) {
        double t = (double)n * dt, h = 0.5 * dt;
        double e = x[0] - target;
        if (n % every == 0) {
            d = n == 0 ? 0.0 : (e - previous) / h_bd;
            previous = e;
        }
        /* The law reads the sampled derivative and the continuous error at every stage. */
        pendulum_rhs(t, x, inertia * -(110.0 * e + 85.0 * d), k1);
        double u = inertia * -(110.0 * e + 85.0 * d);
        if (fabs(e) > max_e) max_e = fabs(e);
        ise += e * e * dt;
        energy += u * u * dt;
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + h * k1[i];
        pendulum_rhs(t + h, tmp, inertia * -(110.0 * (tmp[0] - target) + 85.0 * d), k2);
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + h * k2[i];
        pendulum_rhs(t + h, tmp, inertia * -(110.0 * (tmp[0] - target) + 85.0 * d), k3);
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + dt * k3[i];
        pendulum_rhs(t + dt, tmp, inertia * -(110.0 * (tmp[0] - target) + 85.0 * d), k4);
        for (int i = 0; i < 2; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out->max_abs_error = max_e;
    out->ise = ise;
    out->energy = energy;
    out->final_state[0] = x[0];
    out->final_state[1] = x[1];
}
