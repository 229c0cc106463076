/*
 * port.h — the hooks a platform gives the controller firmware (firmware/app): the whole of what
 * the application needs from the machine it runs on, in the manner of lwIP's sys_arch or
 * TinyUSB's portable/ layer.
 *
 * Four hooks: read and write bytes on the link to the computer beside the controller (the
 * serial line of docs/LINK.md), a monotonic clock, and the fault hook; and two for the snapshot
 * store, a region kept across a reset (flash), which a platform may leave out (none). Each platform implements
 * all of them once:
 *   firmware/platform/cortex_m/port_cortex_m.c  CMSDK UART, SysTick, semihosting report + exit
 *   firmware/platform/host/port_host.c          a file descriptor (tty, pty, socket), CLOCK_MONOTONIC,
 *                                               stderr + exit
 * Nothing else of the platform is visible to the application, and the application calls nothing
 * of the platform but these.
 */
#ifndef EXPLORE_PORT_H
#define EXPLORE_PORT_H

#include <stddef.h>
#include <stdint.h>

/// Set the platform up (clock, link device). Called once, first. 0 on success; any other value
/// is a platform failure the application reports through port_fault.
int port_init(void);

/// Read at most `max` bytes that have arrived on the link into `buf`, without waiting. Returns
/// the number of bytes read (0: none pending), or -1 when the link is gone for good (host: the
/// peer closed the device).
int port_link_read(uint8_t *buf, size_t max);

/// Write all `n` bytes of `buf` to the link, waiting for room as needed. 0 on success, -1 when
/// the link is gone for good.
int port_link_write(const uint8_t *buf, size_t n);

/// Monotonic clock: ticks since port_init, at port_clock_hz() ticks per second. Never wraps in
/// practice (64 bits).
uint64_t port_clock_ticks(void);

/// Ticks per second of port_clock_ticks().
uint32_t port_clock_hz(void);

/// The snapshot store: a region kept across a reset, read as memory (flash is memory-mapped for
/// reads), of *cap bytes; NULL (and *cap 0) when the platform keeps none.
const uint8_t *port_snapshot_area(uint32_t *cap);

/// Write n bytes of buf at `offset` of the snapshot store (programming it as the medium needs:
/// on the part, sector erase before the first write at offset 0, then word programming). 0, or -1
/// when it does not fit or the medium failed.
int port_snapshot_write(uint32_t offset, const uint8_t *buf, uint32_t n);

/// Why the firmware stops: the fault classes and the exit status each gives (distinct, so that
/// a test can tell them apart; 0 is a clean stop).
typedef enum port_fault_code {
    PORT_FAULT_NONE = 0,         ///< a clean stop (the link closed, the host ended the run)
    PORT_FAULT_HARD = 10,        ///< HardFault
    PORT_FAULT_MEMMANAGE = 11,   ///< MemManage fault (MPU)
    PORT_FAULT_BUS = 12,         ///< BusFault
    PORT_FAULT_USAGE = 13,       ///< UsageFault (undefined instruction, divide by zero, ...)
    PORT_FAULT_NMI = 14,         ///< NMI
    PORT_FAULT_ASSERT = 15,      ///< a core assertion (explore_assert_fail)
    PORT_FAULT_PLATFORM = 16,    ///< the platform could not be set up (port_init failed)
    PORT_FAULT_INIT = 17,        ///< the explorer refused its definition (explorer_init)
    PORT_FAULT_STACK = 18,       ///< the stack guard was found overwritten
} port_fault_code_t;

/// Report `what` (one line of text, no newline needed) and stop with `code` as the exit status
/// (under QEMU, through semihosting; on the host, the process's). Never returns.
__attribute__((noreturn)) void port_fault(port_fault_code_t code, const char *what);

#endif /* EXPLORE_PORT_H */
