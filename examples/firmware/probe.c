/* One block's probe on the Cortex-M4F (examples/firmware/measure): compiled with
 * -DPROBE=NAME (and -DPROBE_F32 for an f32 probe). Prints the block's RAM (its size), the
 * stack one step uses (found by painting the stack below main's frame) and the instructions
 * per step, read from SysTick under `qemu -icount shift=0` (one instruction = 1 ns of virtual
 * time; SysTick counts the 25 MHz system clock: 40 instructions per tick), averaged over 1000
 * steps, minus the loop's own cost (the probe `none`). */
#include <stdint.h>
#include <stdio.h>

#ifdef PROBE_F32
typedef float real;
#else
typedef double real;
#endif

#define CAT3(a, b, c) a##b##c
#define STR2(x) #x
#define STR(x) STR2(x)
#define NAME(p, s) CAT3(probe_, p, s)
uint32_t NAME(PROBE, _init)(void);
real NAME(PROBE, _step)(real e, real de);
#ifdef PROBE_F32
#define NONE_INIT probe_none_f32_init
#define NONE_STEP probe_none_f32_step
#else
#define NONE_INIT probe_none_init
#define NONE_STEP probe_none_step
#endif
uint32_t NONE_INIT(void);
real NONE_STEP(real e, real de);

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define STEPS 1000
#define PAINT 0xA5A5A5A5u
#define DEPTH 4096

static real es[STEPS], des[STEPS];
volatile real sink;

static uint32_t ticks(real (*step)(real, real)) {
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5; /* enabled, processor clock */
    uint32_t start = SYST_CVR;
    for (int k = 0; k < STEPS; k++) sink = step(es[k], des[k]);
    uint32_t end = SYST_CVR;
    SYST_CSR = 0;
    return (start - end) & 0xFFFFFFu;
}

__attribute__((noinline)) static uint32_t stack_of_one_step(void) {
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    uint32_t *low = sp - DEPTH / 4;
    for (uint32_t *p = low; p < sp - 16; p++) *p = PAINT;
    sink = NAME(PROBE, _step)(es[1], des[1]);
    uint32_t *p = low;
    while (p < sp && *p == PAINT) p++;
    return (uint32_t)((sp - p) * 4);
}

int main(void) {
    for (int k = 0; k < STEPS; k++) {
        es[k] = (real)0.01 * (real)((k % 7) - 3);
        des[k] = (real)0.02 * (real)((k % 5) - 2);
    }
    uint32_t ram = NAME(PROBE, _init)();
    NONE_INIT();
    uint32_t stack = stack_of_one_step();
    uint32_t block = ticks(NAME(PROBE, _step));
    uint32_t loop = ticks(NONE_STEP);
    long per_step = ((long)block - (long)loop) * 40L / STEPS;
    printf("probe %s ram %lu stack %lu instructions %ld\n", STR(PROBE), (unsigned long)ram, (unsigned long)stack, per_step);
    return 0;
}
