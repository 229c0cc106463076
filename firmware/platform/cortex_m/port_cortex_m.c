/*
 * port_cortex_m.c — the controller firmware's platform hooks (explore/port.h) on a bare-metal
 * Cortex-M: the link is UART0 (uart.c), the clock SysTick (clock.c), and a fault is reported
 * through semihosting and ends the run with the fault's exit status (semihost.c), which QEMU
 * passes through as its own.
 *
 * port_link_read never blocks for long: with nothing pending it polls a little, then sleeps
 * (WFI) until a byte comes or the next idle tick (10 ms), then returns what it has.
 *
 * The report is one line on the semihosting console:
 *     FAULT <code> <name>: <what>        (a fault, code = port_fault_code_t)
 *     STOP: <what>                       (PORT_FAULT_NONE, a clean stop)
 * followed by the stack's high-water mark and the UART's receive overruns on a line of its own.
 */
#include <stddef.h>
#include <stdint.h>

#include "cortex_m.h"
#include "explore/port.h"
#include "semihost.h"
#include "uart.h"

/// Polls of the UART before port_link_read sleeps: with them a FRAME crosses QEMU's UART about
/// twice as fast as when every gap between two bytes is a sleep and a wake-up.
#define PORT_RX_SPIN_POLLS 1000u

extern uint8_t _snapshot_start[];
extern uint8_t _snapshot_end[];

static uint32_t snapshot_cap(void)
{
    /* cppcheck-suppress comparePointers ; the linker's two ends of one region, one array to it */
    return (uint32_t)(_snapshot_end - _snapshot_start);
}

const uint8_t *port_snapshot_area(uint32_t *cap)
{
    *cap = snapshot_cap();
    return _snapshot_start;
}

int port_snapshot_write(uint32_t offset, const uint8_t *buf, uint32_t n)
{
    const uint32_t cap = snapshot_cap();
    if (offset > cap || n > cap - offset) {
        return -1;
    }
    /* Under QEMU the region is memory a reset leaves alone; on the STM32F405 this is where its
     * flash controller erases sectors 10 and 11 (at offset 0) and programs the words. */
    uint32_t k = 0;
    if (((offset | (uint32_t)(uintptr_t)buf) & 3u) == 0u) { /* aligned: by words, as flash is programmed */
        volatile uint32_t *to = (volatile uint32_t *)(void *)(_snapshot_start + offset);
        const uint32_t *from = (const uint32_t *)(const void *)buf;
        for (; k + 4u <= n; k += 4u) {
            to[k / 4u] = from[k / 4u];
        }
    }
    volatile uint8_t *rest = _snapshot_start + offset;
    for (; k < n; ++k) {
        rest[k] = buf[k];
    }
    return 0;
}

int port_init(void)
{
    cortex_m_clock_init();
    return uart_init(port_clock_hz());
}

int port_link_read(uint8_t *buf, size_t max)
{
    if (!cortex_m_stack_guard_intact()) {
        port_fault(PORT_FAULT_STACK, "stack guard overwritten: the stack outgrew its 4 KiB");
    }
    /* At most INT32_MAX bytes a call, so the count always fits the return type. */
    const size_t cap = max < (size_t)INT32_MAX ? max : (size_t)INT32_MAX;
    size_t n = uart_read(buf, cap);
    /* Nothing pending: look again a little while (the next byte of a packet is usually on its
     * way), then sleep until a byte or the next idle tick (10 ms) instead of spinning, so an
     * idle emulator leaves the host's processor alone and, under -icount, its virtual time
     * follows the host's while it sleeps. */
    for (uint32_t k = 0; n == 0u && cap > 0u && k < PORT_RX_SPIN_POLLS; ++k) {
        n = uart_read(buf, cap);
    }
    if (n == 0u && cap > 0u) {
        uart_idle();
        n = uart_read(buf, cap);
    }
    return (int)n;
}

int port_link_write(const uint8_t *buf, size_t n)
{
    uart_write(buf, n);
    return 0;
}

static const char *fault_name(port_fault_code_t code)
{
    switch (code) {
    case PORT_FAULT_NONE: return "none";
    case PORT_FAULT_HARD: return "hard";
    case PORT_FAULT_MEMMANAGE: return "memmanage";
    case PORT_FAULT_BUS: return "bus";
    case PORT_FAULT_USAGE: return "usage";
    case PORT_FAULT_NMI: return "nmi";
    case PORT_FAULT_ASSERT: return "assert";
    case PORT_FAULT_PLATFORM: return "platform";
    case PORT_FAULT_INIT: return "init";
    case PORT_FAULT_STACK: return "stack";
    }
    return "unknown";
}

void port_fault(port_fault_code_t code, const char *what)
{
    __asm volatile("cpsid i" ::: "memory"); /* nothing else runs from here on */
    if (code == PORT_FAULT_NONE) {
        semihost_write("STOP: ");
    } else {
        semihost_write("FAULT ");
        semihost_write_u32((uint32_t)code);
        semihost_write(" ");
        semihost_write(fault_name(code));
        semihost_write(": ");
    }
    semihost_write(what != NULL ? what : "(no reason given)");
    semihost_write("\nstack: ");
    semihost_write_u32((uint32_t)((uintptr_t)_stack_top - (uintptr_t)_stack_bottom) -
                       cortex_m_stack_unused_bytes());
    semihost_write(" of ");
    semihost_write_u32((uint32_t)((uintptr_t)_stack_top - (uintptr_t)_stack_bottom));
    semihost_write(" bytes used; uart rx overruns: ");
    semihost_write_u32(uart_rx_overruns());
    semihost_write("\n");
    semihost_exit((int)code);
}
