/*
 * startup.c — reset and exception vectors of the controller firmware and the target test images
 * (ARMv7-M Architecture Reference Manual, B1.5: the vector table, exception entry and the fault
 * status registers).
 *
 * Reset: enable the FPU on the M4F, copy .data from flash, clear .bss, paint the stack, set its
 * guard and the MPU band below it (cortex_m.h), make MemManage, BusFault and UsageFault faults of
 * their own (SHCSR) instead of HardFaults, trap integer division by zero (CCR.DIV_0_TRP), and run
 * main().
 *
 * Each fault has its own handler, which reports which fault it was, the PC and LR the exception
 * stacked, CFSR, HFSR, MMFAR and BFAR, and stops with its port.h code (PORT_FAULT_HARD ...
 * PORT_FAULT_NMI) as the exit status: under QEMU a crash ends the run with a status that says
 * what happened, instead of hanging it. The handlers never return; they report on a small stack
 * of their own, so a fault taken because the stack overflowed can still report. A fault whose
 * stacked frame lies outside the stack (the stack ran past its bottom) or with the stack guard
 * overwritten is reported as PORT_FAULT_STACK.
 */
#include <stdint.h>
#include <string.h>

#include "cortex_m.h"
#include "explore/port.h"
#include "semihost.h"
#include "uart.h"

extern uint32_t _data_load[], _data_start[], _data_end[], _bss_start[], _bss_end[];
int main(void);

void Reset_Handler(void);
void NMI_Handler(void);
void HardFault_Handler(void);
void MemManage_Handler(void);
void BusFault_Handler(void);
void UsageFault_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void);
void cortex_m_fault_entry(void);
void cortex_m_fault_report(uint32_t kind, const uint32_t *frame, uint32_t exc_return);

bool cortex_m_stack_guard_intact(void)
{
    return CORTEX_M_STACK_GUARD_WORD == CORTEX_M_STACK_GUARD;
}

uint32_t cortex_m_stack_unused_bytes(void)
{
    /* cppcheck-suppress comparePointers ; the linker's two ends of one region, one array to it */
    const uint32_t words = (uint32_t)(_stack_top - _stack_bottom);
    const uint32_t first = 1u; /* above the guard */
    uint32_t k = first;
    while (k < words && _stack_bottom[k] == CORTEX_M_STACK_PAINT) {
        ++k;
    }
    return (k - first) * 4u;
}

/* The band: MPU region 0 over the CORTEX_M_STACK_BAND_BYTES below the stack (and RAM), no
 * access, execute never; the default memory map everywhere else (PRIVDEFENA: everything here
 * runs privileged). Nothing to do on a part without an MPU. */
static void stack_band_init(void)
{
    if (((MPU_TYPE >> 8) & 0xFFu) == 0u) {
        return;
    }
    MPU_CTRL = 0u;
    MPU_RNR = 0u;
    /* The base is aligned to the size: _stack_bottom is at the start of RAM (controller.ld). */
    MPU_RBAR = (uint32_t)(uintptr_t)_stack_bottom - CORTEX_M_STACK_BAND_BYTES;
    /* SIZE = log2(64 KiB) - 1 = 15 in bits 5:1; AP = 000 (no access) in bits 26:24. */
    MPU_RASR = MPU_RASR_XN | (15u << 1) | MPU_RASR_ENABLE;
    MPU_CTRL = MPU_CTRL_PRIVDEFENA | MPU_CTRL_ENABLE;
}

void Reset_Handler(void)
{
#if defined(__ARM_FP)
    /* CPACR: full access to CP10 and CP11 (the FPU) before any code may use it (the C library's
     * memcpy included). */
    SCB_CPACR |= (0xFu << 20);
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    memcpy(_data_start, _data_load, (size_t)((uintptr_t)_data_end - (uintptr_t)_data_start));
    memset(_bss_start, 0, (size_t)((uintptr_t)_bss_end - (uintptr_t)_bss_start));

    /* Paint the stack below the running frame (nothing lives there yet; no interrupt is
     * enabled), set the guard at its bottom, then close the band below it. */
    uintptr_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t *w = _stack_bottom; (uintptr_t)w < sp - 16u; ++w) {
        *w = CORTEX_M_STACK_PAINT;
    }
    CORTEX_M_STACK_GUARD_WORD = CORTEX_M_STACK_GUARD;
    stack_band_init();

    SCB_VTOR = 0x00000000u; /* the table at the start of flash (controller.ld) */
    SCB_SHCSR |= SCB_SHCSR_MEMFAULTENA | SCB_SHCSR_BUSFAULTENA | SCB_SHCSR_USGFAULTENA;
    SCB_CCR |= SCB_CCR_DIV_0_TRP;
    __asm volatile("dsb\n\tisb" ::: "memory");

    /* The firmware's main never returns; a test image's does, with its result. */
    const int status = main();
    semihost_write(status == 0 ? "main returned 0\n" : "main returned a failure\n");
    semihost_exit(status);
}

/* ---- faults ------------------------------------------------------------------------------ */

/* The kinds of fault, as the handlers pass them (plain numbers: they go into assembly text). */
#define FAULT_NMI 0
#define FAULT_HARD 1
#define FAULT_MEMMANAGE 2
#define FAULT_BUS 3
#define FAULT_USAGE 4
#define FAULT_OTHER 5
#define FAULT_STR(x) #x
#define FAULT_XSTR(x) FAULT_STR(x)

/* The stack the fault report runs on: its own, so that neither an overflowed stack nor the
 * frame the exception stacked (which the report reads) is in the way. */
#define FAULT_STACK_BYTES 512
__attribute__((aligned(8), used)) static uint32_t fault_stack[FAULT_STACK_BYTES / 4];

/* Every handler: r0 = its kind, then cortex_m_fault_entry, which takes the stacked frame's address
 * from the stack pointer the exception used (EXC_RETURN bit 2: 0 = MSP, 1 = PSP), moves MSP to
 * the fault stack (the handler never returns) and calls cortex_m_fault_report(kind, frame,
 * EXC_RETURN). */
__attribute__((naked, noreturn, used)) void cortex_m_fault_entry(void)
{
    __asm volatile("tst lr, #4\n\t"
                   "ite eq\n\t"
                   "mrseq r1, msp\n\t"
                   "mrsne r1, psp\n\t"
                   "mov r2, lr\n\t"
                   "ldr r3, =fault_stack + " FAULT_XSTR(FAULT_STACK_BYTES) "\n\t"
                   "mov sp, r3\n\t"
                   "b cortex_m_fault_report\n\t"
                   ".ltorg");
}

#define FAULT_HANDLER(name, kind)                                              \
    __attribute__((naked)) void name(void)                                     \
    {                                                                          \
        __asm volatile("movs r0, #" FAULT_XSTR(kind) "\n\tb cortex_m_fault_entry");    \
    }

FAULT_HANDLER(NMI_Handler, FAULT_NMI)
FAULT_HANDLER(HardFault_Handler, FAULT_HARD)
FAULT_HANDLER(MemManage_Handler, FAULT_MEMMANAGE)
FAULT_HANDLER(BusFault_Handler, FAULT_BUS)
FAULT_HANDLER(UsageFault_Handler, FAULT_USAGE)
FAULT_HANDLER(Default_Handler, FAULT_OTHER)

/* One line of report, built without the C library's formatting (which the firmware does not
 * link). */
typedef struct fault_line {
    char text[224];
    uint32_t len;
} fault_line_t;

static void line_put(fault_line_t *l, const char *s)
{
    while (*s != '\0' && l->len + 1u < sizeof l->text) {
        l->text[l->len++] = *s++;
    }
    l->text[l->len] = '\0';
}

static void line_hex(fault_line_t *l, const char *label, uint32_t value)
{
    char buf[9];
    semihost_format_hex(buf, value);
    line_put(l, label);
    line_put(l, "0x");
    line_put(l, buf);
}

static void line_dec(fault_line_t *l, uint32_t value)
{
    char buf[11];
    line_put(l, semihost_format_u32(buf, value));
}

static fault_line_t fault_text;

void cortex_m_fault_report(uint32_t kind, const uint32_t *frame, uint32_t exc_return)
{
    static const char *const names[] = {"NMI", "HardFault", "MemManage", "BusFault",
                                        "UsageFault", "exception"};
    static const port_fault_code_t codes[] = {PORT_FAULT_NMI, PORT_FAULT_HARD,
                                              PORT_FAULT_MEMMANAGE, PORT_FAULT_BUS,
                                              PORT_FAULT_USAGE, PORT_FAULT_HARD};
    if (kind > (uint32_t)FAULT_OTHER) {
        kind = FAULT_OTHER;
    }
    fault_line_t *l = &fault_text;
    l->len = 0;
    line_put(l, names[kind]);
    if (kind == FAULT_OTHER) {
        line_put(l, " ");
        line_dec(l, SCB_ICSR & SCB_ICSR_VECTACTIVE_MASK);
        line_put(l, " (no handler)");
    }
    port_fault_code_t code = codes[kind];
    const uintptr_t at = (uintptr_t)frame;
    if (at < (uintptr_t)_stack_bottom || at + 32u > (uintptr_t)_stack_top) {
        /* The frame could not be pushed where the stack is: the stack ran past its bottom. */
        line_put(l, " with the stack pointer outside the stack (overflow):");
        line_hex(l, " sp=", (uint32_t)at);
        code = PORT_FAULT_STACK;
    } else {
        line_hex(l, " pc=", frame[6]);
        line_hex(l, " lr=", frame[5]);
        if (!cortex_m_stack_guard_intact()) {
            line_put(l, ", stack guard overwritten (overflow)");
            code = PORT_FAULT_STACK;
        }
    }
    const uint32_t cfsr = SCB_CFSR;
    line_hex(l, " cfsr=", cfsr);
    line_hex(l, " hfsr=", SCB_HFSR);
    line_hex(l, " mmfar=", SCB_MMFAR);
    line_hex(l, " bfar=", SCB_BFAR);
    line_hex(l, " exc_return=", exc_return);
    port_fault(code, l->text);
}

/* ---- the vector table ---------------------------------------------------------------------- */

/// External interrupts of QEMU's MPS2 boards (AN385, AN386): 32. UART0 RX (IRQ 0) and timer 0
/// (IRQ 8) wake the idle loop (uart.c, clock.c); every other goes to Default_Handler, which
/// reports it.
#define VECTOR_IRQS 32

typedef void (*vector_t)(void);

__attribute__((section(".vectors"), used)) static const vector_t vectors[16 + VECTOR_IRQS] = {
    [0] = (vector_t)(uintptr_t)_stack_top,
    [1] = Reset_Handler,
    [2] = NMI_Handler,
    [3] = HardFault_Handler,
    [4] = MemManage_Handler,
    [5] = BusFault_Handler,
    [6] = UsageFault_Handler,
    [7] = Default_Handler, /* reserved */
    [8] = Default_Handler,
    [9] = Default_Handler,
    [10] = Default_Handler,
    [11] = Default_Handler, /* SVCall */
    [12] = Default_Handler, /* DebugMonitor */
    [13] = Default_Handler, /* reserved */
    [14] = Default_Handler, /* PendSV */
    [15] = SysTick_Handler,
#define IRQ_DEFAULT(n) [16 + (n)] = Default_Handler
    [16 + UART0_RX_IRQ] = UART0_RX_Handler, IRQ_DEFAULT(1), IRQ_DEFAULT(2), IRQ_DEFAULT(3), IRQ_DEFAULT(4),
    IRQ_DEFAULT(5), IRQ_DEFAULT(6), IRQ_DEFAULT(7), [16 + CORTEX_M_TIMER0_IRQ] = TIMER0_Handler, IRQ_DEFAULT(9),
    IRQ_DEFAULT(10), IRQ_DEFAULT(11), IRQ_DEFAULT(12), IRQ_DEFAULT(13), IRQ_DEFAULT(14),
    IRQ_DEFAULT(15), IRQ_DEFAULT(16), IRQ_DEFAULT(17), IRQ_DEFAULT(18), IRQ_DEFAULT(19),
    IRQ_DEFAULT(20), IRQ_DEFAULT(21), IRQ_DEFAULT(22), IRQ_DEFAULT(23), IRQ_DEFAULT(24),
    IRQ_DEFAULT(25), IRQ_DEFAULT(26), IRQ_DEFAULT(27), IRQ_DEFAULT(28), IRQ_DEFAULT(29),
    IRQ_DEFAULT(30), IRQ_DEFAULT(31),
#undef IRQ_DEFAULT
};
