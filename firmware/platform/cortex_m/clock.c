/*
 * clock.c — the controller's clock: SysTick counting the core clock, its wraps counted by its
 * interrupt, together a 64-bit tick count (port_clock_ticks); and the idle tick, the CMSDK APB
 * timer 0 interrupting 100 times a second, which wakes the processor from its sleep and checks
 * the stack guard.
 *
 * SysTick runs from the processor clock (CSR.CLKSOURCE = 1), which on QEMU's MPS2 boards
 * (mps2-an385, mps2-an386) is the 25 MHz system clock: port_clock_hz() = EXPLORE_CORE_CLOCK_HZ,
 * 25000000 unless the build says otherwise (168 MHz on the reference STM32F405-class part).
 * The reload is the counter's full 24 bits: one interrupt every 2^24 ticks (0.67 s at 25 MHz),
 * which counts the wrap and checks the stack guard.
 *
 * The idle tick bounds how long the controller sleeps when the link is idle (port_link_read,
 * WFI; a received byte wakes it at once), so the HELLO and the watchdog are served within 10 ms.
 * It is a timer of its own so that the clock's interrupt can stay rare: without -icount, QEMU's
 * virtual time follows the host's clock, and a host that stalls QEMU for longer than SysTick's
 * period can merge two wraps into one interrupt, losing a period; at 0.67 s that takes a stall
 * the test machines never see, at 10 ms it happens under load. Also without -icount, SysTick
 * reads 0 from the end of a period until the host runs the timer's callback, so a stalled host
 * holds the count still meanwhile (a short step can measure 0 ticks). The count never goes
 * backwards. Under -icount the timers run in step with the instructions and the count is exact.
 *
 * Under QEMU's -icount shift=0 one instruction is 1 ns of virtual time, so one tick at 25 MHz is
 * 40 instructions: ticks × (10^9 / hz) = instructions executed, to within one tick (40
 * instructions). tests/target/clock_test.c checks this with a loop of known length, and checks
 * the rate against the host's clock without -icount.
 *
 * Reading: with interrupts masked, the wrap count, then the counter, then whether a wrap is
 * pending that the interrupt has not counted yet (ICSR.PENDSTSET); if one is, the counter is
 * read again and the wrap added. The count so read never goes backwards.
 */
#include <stdint.h>

#include "cortex_m.h"
#include "explore/port.h"

#ifndef EXPLORE_CORE_CLOCK_HZ
#define EXPLORE_CORE_CLOCK_HZ 25000000u
#endif

#define SYST_CSR CORTEX_M_REG(0xE000E010u)
#define SYST_RVR CORTEX_M_REG(0xE000E014u)
#define SYST_CVR CORTEX_M_REG(0xE000E018u)
#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_TICKINT (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2)

#define SYST_RELOAD 0x00FFFFFFu
#define SYST_PERIOD ((uint64_t)SYST_RELOAD + 1u)

/* The idle tick: CMSDK APB timer 0 (0x40000000, IRQ 8 on the MPS2 boards), clocked like the
 * processor, down-counting from RELOAD and interrupting at 0. */
#define TIMER0_CTRL CORTEX_M_REG(0x40000000u)
#define TIMER0_VALUE CORTEX_M_REG(0x40000004u)
#define TIMER0_RELOAD CORTEX_M_REG(0x40000008u)
#define TIMER0_INTCLEAR CORTEX_M_REG(0x4000000Cu)
#define TIMER_CTRL_ENABLE (1u << 0)
#define TIMER_CTRL_IRQ_ENABLE (1u << 3)
#define IDLE_TICK_HZ 100u
#define NVIC_ISER0 CORTEX_M_REG(0xE000E100u)
#define NVIC_ICPR0 CORTEX_M_REG(0xE000E280u)

#if EXPLORE_CORE_CLOCK_HZ % IDLE_TICK_HZ != 0u
#error "EXPLORE_CORE_CLOCK_HZ: a multiple of 100 Hz"
#endif

void SysTick_Handler(void);
void TIMER0_Handler(void);

static volatile uint64_t systick_wraps; /* written by the interrupt only */

void SysTick_Handler(void)
{
    systick_wraps++;
    if (!cortex_m_stack_guard_intact()) {
        port_fault(PORT_FAULT_STACK, "stack guard overwritten: the stack outgrew its 4 KiB");
    }
}

void TIMER0_Handler(void)
{
    TIMER0_INTCLEAR = 1u; /* it woke the processor; and it looks at the guard often */
    if (!cortex_m_stack_guard_intact()) {
        port_fault(PORT_FAULT_STACK, "stack guard overwritten: the stack outgrew its 4 KiB");
    }
}

void cortex_m_clock_init(void)
{
    SYST_CSR = 0u;
    SYST_RVR = SYST_RELOAD;
    SYST_CVR = 0u; /* clears the counter: it reloads on the next tick */
    SCB_SHPR3 = SCB_SHPR3 & 0x00FFFFFFu; /* SysTick at the highest configurable priority */
    systick_wraps = 0u;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
    /* Wait for the first reload, so that the count starts from 0 and not from the reload's
     * jump (bounded: one tick). */
    for (uint32_t k = 0; k < 1000000u && SYST_CVR == 0u; ++k) {
    }

    TIMER0_CTRL = 0u;
    TIMER0_RELOAD = EXPLORE_CORE_CLOCK_HZ / IDLE_TICK_HZ - 1u;
    TIMER0_VALUE = EXPLORE_CORE_CLOCK_HZ / IDLE_TICK_HZ - 1u;
    TIMER0_INTCLEAR = 1u;
    NVIC_ICPR0 = 1u << CORTEX_M_TIMER0_IRQ;
    NVIC_ISER0 = 1u << CORTEX_M_TIMER0_IRQ;
    TIMER0_CTRL = TIMER_CTRL_ENABLE | TIMER_CTRL_IRQ_ENABLE;
}

uint64_t port_clock_ticks(void)
{
    uint32_t primask;
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    uint64_t wraps = systick_wraps;
    uint32_t value = SYST_CVR;
    if ((SCB_ICSR & SCB_ICSR_PENDSTSET) != 0u) {
        value = SYST_CVR;
        wraps++;
    }
    __asm volatile("msr primask, %0" ::"r"(primask) : "memory");
    if (value > SYST_RELOAD) {
        value = SYST_RELOAD;
    }
    return wraps * SYST_PERIOD + (uint64_t)(SYST_RELOAD - value);
}

uint32_t port_clock_hz(void)
{
    return EXPLORE_CORE_CLOCK_HZ;
}
