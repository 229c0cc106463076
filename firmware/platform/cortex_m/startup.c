/*
 * startup.c — reset and fault vectors for the Cortex-M self-test image.
 *
 * Copies .data, clears .bss, enables the FPU where there is one, and runs main(); a fault ends
 * the run through semihosting with a non-zero status, so a crash under QEMU fails the test
 * instead of hanging it.
 */
#include <stdint.h>
#include <string.h>

#include "semihost.h"

extern uint32_t _data_load, _data_start, _data_end, _bss_start, _bss_end, _stack_top;
int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

void Reset_Handler(void)
{
    memcpy(&_data_start, &_data_load, (size_t)((uintptr_t)&_data_end - (uintptr_t)&_data_start));
    memset(&_bss_start, 0, (size_t)((uintptr_t)&_bss_end - (uintptr_t)&_bss_start));
#if defined(__ARM_FP)
    /* CPACR: full access to CP10 and CP11 (the FPU) before any code may use it. */
    *(volatile uint32_t *)0xE000ED88u |= (0xFu << 20);
    __asm volatile("dsb\n\tisb");
#endif
    semihost_exit(main());
}

void Fault_Handler(void)
{
    semihost_write("FAULT: the self-test image took a fault\n");
    semihost_exit(3);
}

typedef void (*vector_t)(void);

__attribute__((section(".vectors"), used)) static const vector_t vectors[16] = {
    (vector_t)(uintptr_t)&_stack_top,
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
};
