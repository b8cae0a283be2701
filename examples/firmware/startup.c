/* Cortex-M4F start-up for QEMU's mps2-an386: the vector table (initial stack, reset), a reset
 * handler that enables the FPU (CP10/CP11 full access) before any floating-point code, then
 * newlib's start (zeroes .bss, sets up semihosting I/O, calls main, exits through semihosting
 * with main's status). */
#include <stdint.h>

extern uint32_t __stack_top;
extern void _start(void);
void reset_handler(void);

void reset_handler(void) {
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb");
    _start();
    for (;;) {
    }
}

static void fault_handler(void) {
    for (;;) {
    }
}

__attribute__((section(".vectors"), used)) void (*const vectors[16])(void) = {
    (void (*)(void))&__stack_top, reset_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, fault_handler, 0, 0, 0, 0,
    fault_handler, fault_handler, 0, fault_handler, fault_handler,
};
