/* The batch reference of `slidemode sweep`: N runs of the seed-001 section 4.1 loop, each with
 * its own gravity coefficient, one scalar run per OpenMP thread at a time (what an engineer
 * writes first: a parallel for around the hand-written loop of loops.c). */
#include <stdint.h>

typedef struct {
    double max_abs_error, ise, energy, final_state[5];
} loop_result;

void slidemode_c_aguilar_gravity(double gml, uint64_t steps, double dt, loop_result *out);

void slidemode_c_aguilar_batch(uint64_t runs, uint64_t steps, double dt, const double *gml,
                               loop_result *out, int threads) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int64_t i = 0; i < (int64_t)runs; i++)
        slidemode_c_aguilar_gravity(gml[i], steps, dt, &out[i]);
}
