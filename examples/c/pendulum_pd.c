/* Seed 000's pendulum loop closed in C through slidemode's C ABI: the plant is this file's
 * (RK4 at dt = 1e-4 s, the pendulum (42) in slidemode-plants' operation order, sin from
 * slidemode_sin); the 1 ms backward difference, the PD law sampled at 1 kHz and the
 * disturbance come from the TOML of examples/c/pendulum_pd_sampled.toml. It prints every
 * recorded row of that scenario (t, theta, omega, torque as C99 hex floats, every 20 steps),
 * which the test (crates/slidemode-ffi/tests/c_example.rs) compares with the simulator's run
 * bit for bit, and a summary line.
 *
 * Build: cc -O2 -ffp-contract=off -Iinclude examples/c/pendulum_pd.c \
 *            target/release/libslidemode_ffi.a -lm -lpthread -ldl -o pendulum_pd
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "slidemode.h"

/* The scenario's [plant] (kind = "pendulum"). */
static const double MASS = 1.1, LENGTH = 1.0, GRAVITY = 9.81, FRICTION = 0.18, INERTIA = 1.1;

/* x' = f(t, x, u, eta(t)), as slidemode-plants writes it. */
static void pendulum(const double x[2], double u, double w, double dx[2]) {
    double g = MASS * GRAVITY * LENGTH / (2.0 * INERTIA);
    dx[0] = x[1];
    dx[1] = u / INERTIA - g * slidemode_sin(x[0]) - FRICTION / INERTIA * x[1] + w;
}

/* One RK4 step with u held, in slidemode's Integrator order; eta at each stage's time. */
static void rk4(const slidemode_signal *eta, double t, double dt, double u, double x[2]) {
    double k1[2], k2[2], k3[2], k4[2], tmp[2];
    double half = 0.5 * dt;
    pendulum(x, u, slidemode_signal_value(eta, t), k1);
    for (int i = 0; i < 2; i++) tmp[i] = x[i] + half * k1[i];
    pendulum(tmp, u, slidemode_signal_value(eta, t + half), k2);
    for (int i = 0; i < 2; i++) tmp[i] = x[i] + half * k2[i];
    pendulum(tmp, u, slidemode_signal_value(eta, t + half), k3);
    for (int i = 0; i < 2; i++) tmp[i] = x[i] + dt * k3[i];
    pendulum(tmp, u, slidemode_signal_value(eta, t + dt), k4);
    double sixth = dt / 6.0;
    for (int i = 0; i < 2; i++) x[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static void check(int ok, const slidemode_error *err) {
    if (!ok) {
        fprintf(stderr, "slidemode: %s\n", slidemode_error_message(err));
        exit(1);
    }
}

int main(void) {
    /* The scenario's tables, as its file holds them. */
    const char *law_toml = "kind = \"pid\"\nkp = [110.0]\nkd = [85.0]\n";
    const char *derivative_toml = "kind = \"backward_difference\"\nsample_time = 1e-3\n";
    const char *disturbance_toml =
        "kind = \"sum\"\n"
        "terms = [\n"
        "    { kind = \"sine\", amplitude = 0.5, angular_frequency = 2.0 },\n"
        "    { kind = \"sine\", amplitude = 0.5, angular_frequency = 5.0, phase = 1.5707963267948966 },\n"
        "]\n";
    const double dt = 1e-4, duration = 20.0, reference = 1.5707963267948966;
    const long steps = 200000, period = 10, decimation = 20; /* 1 ms sampling, 2 ms rows */

    slidemode_error err;
    slidemode_law *law = slidemode_law_new(law_toml, 1e-3, &err);
    check(law != NULL, &err);
    slidemode_differentiator *derivative = slidemode_differentiator_new(derivative_toml, &err);
    check(derivative != NULL, &err);
    slidemode_signal *eta = slidemode_signal_new(disturbance_toml, &err);
    check(eta != NULL, &err);

    double x[2] = {-1.0, 3.0}; /* plant.initial_state */
    double u = 0.0, max_error = 0.0, sum_squares = 0.0;
    long samples = 0;
    for (long k = 0; k <= steps; k++) {
        double t = (double)k * dt;
        if (k % period == 0) {
            /* The loop's order at an instant: measure, differentiate the error, the law, the
             * input gain (input_gain = plant: u = J nu). */
            double e = x[0] - reference;
            double rates[2];
            check(slidemode_differentiator_step(derivative, e, rates, 2, &err) == SLIDEMODE_OK, &err);
            slidemode_law_input in = {e, rates[1], 0.0, 0.0};
            double nu;
            check(slidemode_law_step(law, &in, &nu, &err) == SLIDEMODE_OK, &err);
            u = INERTIA * nu;
            if (t >= duration - 5.0) {
                max_error = fmax(max_error, fabs(e));
                sum_squares += e * e;
                samples++;
            }
        }
        if (k % decimation == 0 || k == steps) printf("%a %a %a %a\n", t, x[0], x[1], u);
        if (k < steps) rk4(eta, t, dt, u, x);
    }
    fprintf(stderr, "final theta = %.17g rad, omega = %.17g rad/s; over the last 5 s at the 1 ms samples: "
            "max |e| = %.6g rad, rms e = %.6g rad\n", x[0], x[1], max_error, sqrt(sum_squares / samples));
    slidemode_law_free(law);
    slidemode_differentiator_free(derivative);
    slidemode_signal_free(eta);
    (void)duration;
    return 0;
}
