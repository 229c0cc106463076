/*
 * cortex_m.h — what the Cortex-M platform's parts share: the System Control Block registers
 * they touch (ARMv7-M Architecture Reference Manual, B3.2), the stack's layout and guard, and
 * the few platform calls the test images use besides port.h.
 *
 * The stack (controller.ld): 4 KiB at the very start of RAM, from _stack_bottom (0x20000000) up
 * to _stack_top, growing down towards the bottom of RAM. At reset
 *   - the 64 KiB below RAM become a no-access region of the MPU (the band): a stack that runs
 *     past its bottom writes there, a MemManage fault, whose handler sees the stack pointer
 *     outside the stack and reports a stack overflow (PORT_FAULT_STACK) instead of reading the
 *     frame it could not push. (Below RAM is reserved on the reference part, and on QEMU's MPS2
 *     boards a region that ignores writes: without the band an overflow there would go unseen.
 *     64 KiB is far more than the largest stack frame, so no frame can step over it.)
 *   - the bottom word is the guard word: the tick handlers (clock.c), port_link_read and every
 *     fault handler check it (PORT_FAULT_STACK), which also covers a part without an MPU;
 *   - the rest is painted with CORTEX_M_STACK_PAINT, so that the words still intact tell how
 *     deep the stack has ever been (cortex_m_stack_unused_bytes, a debugger, the QEMU monitor).
 */
#ifndef EXPLORE_CORTEX_M_H
#define EXPLORE_CORTEX_M_H

#include <stdbool.h>
#include <stdint.h>

#define CORTEX_M_REG(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* System Control Block. */
#define SCB_ICSR CORTEX_M_REG(0xE000ED04u)   ///< interrupt control and state
#define SCB_VTOR CORTEX_M_REG(0xE000ED08u)   ///< vector table offset
#define SCB_CCR CORTEX_M_REG(0xE000ED14u)    ///< configuration and control
#define SCB_SHPR3 CORTEX_M_REG(0xE000ED20u)  ///< system handler priorities 12-15 (SysTick: 31:24)
#define SCB_SHCSR CORTEX_M_REG(0xE000ED24u)  ///< system handler control and state
#define SCB_CFSR CORTEX_M_REG(0xE000ED28u)   ///< configurable fault status (MMFSR | BFSR | UFSR)
#define SCB_HFSR CORTEX_M_REG(0xE000ED2Cu)   ///< HardFault status
#define SCB_MMFAR CORTEX_M_REG(0xE000ED34u)  ///< MemManage fault address (valid: CFSR.MMARVALID)
#define SCB_BFAR CORTEX_M_REG(0xE000ED38u)   ///< BusFault address (valid: CFSR.BFARVALID)
#define SCB_CPACR CORTEX_M_REG(0xE000ED88u)  ///< coprocessor access (CP10, CP11: the FPU)

#define SCB_ICSR_NMIPENDSET (1u << 31)
#define SCB_ICSR_PENDSTSET (1u << 26)
#define SCB_ICSR_VECTACTIVE_MASK 0x1FFu
#define SCB_CCR_DIV_0_TRP (1u << 4)
#define SCB_SHCSR_MEMFAULTENA (1u << 16)
#define SCB_SHCSR_BUSFAULTENA (1u << 17)
#define SCB_SHCSR_USGFAULTENA (1u << 18)
#define SCB_CFSR_MMARVALID (1u << 7)
#define SCB_CFSR_BFARVALID (1u << 15)

/* Memory protection unit (PMSAv7). */
#define MPU_TYPE CORTEX_M_REG(0xE000ED90u)   ///< DREGION (15:8): regions, 0 without an MPU
#define MPU_CTRL CORTEX_M_REG(0xE000ED94u)
#define MPU_RNR CORTEX_M_REG(0xE000ED98u)
#define MPU_RBAR CORTEX_M_REG(0xE000ED9Cu)
#define MPU_RASR CORTEX_M_REG(0xE000EDA0u)
#define MPU_CTRL_ENABLE (1u << 0)
#define MPU_CTRL_PRIVDEFENA (1u << 2)       ///< the default memory map beneath the regions
#define MPU_RASR_ENABLE (1u << 0)
#define MPU_RASR_XN (1u << 28)

/// The no-access band below RAM (and the stack), bytes: a power of two, the MPU region's size.
#define CORTEX_M_STACK_BAND_BYTES 0x10000u
/// The guard word at the stack's bottom, and the paint of the rest of the stack.
#define CORTEX_M_STACK_GUARD 0x57ACC0DEu
#define CORTEX_M_STACK_PAINT 0xA5A5A5A5u

/// The linker script's symbols (controller.ld): addresses only, never objects of their own.
extern uint32_t _stack_bottom[], _stack_top[];

/// The guard word is still there.
bool cortex_m_stack_guard_intact(void);

/// The guard word's place.
#define CORTEX_M_STACK_GUARD_WORD (_stack_bottom[0])

/// Bytes of the stack never used since reset (painted words still intact above the guard).
uint32_t cortex_m_stack_unused_bytes(void);

/// Start the clock (SysTick, port_clock_ticks) and the idle tick (timer 0); called by port_init.
void cortex_m_clock_init(void);

/// The idle tick's interrupt (CMSDK APB timer 0) on the MPS2 boards, and its handler.
#define CORTEX_M_TIMER0_IRQ 8u
void TIMER0_Handler(void);

#endif /* EXPLORE_CORTEX_M_H */
