/* The SIMD-across-runs reference (issue 12's moonshot): the seed-001 section 4.1 loop for 8
 * runs in lockstep, one run per lane of an AVX-512 vector, the lane-dependent sin, tanh, sqrt
 * through glibc's vector math (libmvec), signs as selects; the time-only terms (reference and
 * load) once per stage for all lanes; groups of 8 runs spread over OpenMP threads.
 * Built with -O3 -fopenmp -fno-math-errno -mavx512f -mavx512dq -mprefer-vector-width=512 -ffp-contract=off;
 * libmvec's sin/tanh are accurate to a few ulp, so lanes differ from the scalar loop at
 * round-off (bench test: 1e-9 relative on the metrics). */
#include <math.h>
#include <stdint.h>

/* libmvec's variants are declared only under -ffast-math; declare them here instead, so the
 * arithmetic keeps IEEE semantics. */
#pragma omp declare simd notinbranch
extern double sin(double);
#pragma omp declare simd notinbranch
extern double tanh(double);

#define W 8

typedef struct {
    double max_abs_error, ise, energy, final_state[5];
} loop_result;

typedef struct {
    double r, r1, r2, w;
} time_terms;

static time_terms at(double t) {
    time_terms s = {sin(0.5 * t), 0.5 * cos(0.5 * t), -0.25 * sin(0.5 * t), 0.84 + 0.2 * sin(0.2 * t)};
    return s;
}

/* Branch-free sign (selects, not branches, so the lane loop vectorizes); sgn(0) = 0. */
static inline double sgn(double x) { return (x > 0.0 ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0); }

/* One right-hand side for 8 lanes; x and dx are [state][lane]. */
static inline void rhs8(const double *gml, time_terms tt, double x[5][W], double dx[5][W],
                        double *e_out, double *u_out) {
    const double f0 = 0.1, fc = 1.3, ku = 5.4, a1 = 3.7, a2 = 41.6, damping = 0.1;
    const double kp = 16.0, kd = 8.4, f0c = 0.1, slope = 40.0, km = 12000.0, k = 61.28;
    const double c = kd + f0c, root = 0.5 * sqrt(c * c - 4.0 * kp);
    const double ki = 0.5 * c + root, l = 0.5 * c - root;
#pragma omp simd
    for (int j = 0; j < W; j++) {
        double e = x[0][j] - tt.r;
        double d = x[3][j] - tt.r1;
        double s = d + l * e;
        double pd = -(kp * e + kd * d);
        double ff = f0c * (d + tt.r1) + tt.r2;
        double th = tanh(slope * s);
        double gain = k * slope * (1.0 - th * th);
        double u = (pd + ff - x[4][j]) / ku;
        double e1 = x[2][j] - x[0][j];
        dx[0][j] = x[1][j];
        dx[1][j] = -f0 * x[1][j] - fc * sgn(x[1][j]) - gml[j] * sin(x[0][j]) + tt.w + ku * u;
        dx[2][j] = x[3][j] - a1 * sqrt(fabs(e1)) * sgn(e1);
        dx[3][j] = -damping * x[3][j] + ku * u - a2 * sgn(e1);
        dx[4][j] = (-km + gain) * x[4][j] + km * k * th + gain * ki * s;
        e_out[j] = e;
        u_out[j] = u;
    }
}

static void group(const double *gml, uint64_t steps, double dt, loop_result *out) {
    double x[5][W], k1[5][W], k2[5][W], k3[5][W], k4[5][W], tmp[5][W];
    double e[W], u[W], ie[W], iu[W], max_e[W], ise[W], energy[W];
    for (int j = 0; j < W; j++) {
        x[0][j] = -1.57;
        x[1][j] = x[2][j] = x[3][j] = x[4][j] = 0.0;
        max_e[j] = ise[j] = energy[j] = 0.0;
    }
    for (uint64_t n = 0; n < steps; n++) {
        double t = (double)n * dt, h = 0.5 * dt;
        time_terms t0 = at(t), th = at(t + h), t1 = at(t + dt);
        rhs8(gml, t0, x, k1, e, u);
#pragma omp simd
        for (int j = 0; j < W; j++) {
            max_e[j] = fabs(e[j]) > max_e[j] ? fabs(e[j]) : max_e[j];
            ise[j] += e[j] * e[j] * dt;
            energy[j] += u[j] * u[j] * dt;
        }
        for (int i = 0; i < 5; i++)
#pragma omp simd
            for (int j = 0; j < W; j++) tmp[i][j] = x[i][j] + h * k1[i][j];
        rhs8(gml, th, tmp, k2, ie, iu);
        for (int i = 0; i < 5; i++)
#pragma omp simd
            for (int j = 0; j < W; j++) tmp[i][j] = x[i][j] + h * k2[i][j];
        rhs8(gml, th, tmp, k3, ie, iu);
        for (int i = 0; i < 5; i++)
#pragma omp simd
            for (int j = 0; j < W; j++) tmp[i][j] = x[i][j] + dt * k3[i][j];
        rhs8(gml, t1, tmp, k4, ie, iu);
        for (int i = 0; i < 5; i++)
#pragma omp simd
            for (int j = 0; j < W; j++)
                x[i][j] += dt / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j]);
    }
    for (int j = 0; j < W; j++) {
        out[j].max_abs_error = max_e[j];
        out[j].ise = ise[j];
        out[j].energy = energy[j];
        for (int i = 0; i < 5; i++) out[j].final_state[i] = x[i][j];
    }
}

/* `runs` must be a multiple of 8. */
void slidemode_c_aguilar_lockstep(uint64_t runs, uint64_t steps, double dt, const double *gml,
                                  loop_result *out, int threads) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int64_t g = 0; g < (int64_t)(runs / W); g++) group(gml + g * W, steps, dt, out + g * W);
}
