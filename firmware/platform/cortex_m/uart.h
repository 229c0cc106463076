/*
 * uart.h — the Arm CMSDK APB UART (Cortex-M System Design Kit TRM, DDI 0479, 4.3): UART0 of
 * QEMU's MPS2 boards at 0x40004000, the controller's link to the computer beside it.
 *
 * Polled, both ways. The UART holds one received byte; under QEMU the next byte is not delivered
 * until that one is read (the emulated line waits), so reading it whenever the application polls
 * loses nothing. On hardware a byte that arrives while one is still held is lost: the UART
 * flags an overrun, which uart_rx_overruns counts (the damaged packet is then refused, and
 * counted, by the link's receiver).
 *
 * The receive interrupt (UART0 RX, IRQ 0 of the MPS2 boards) only wakes the processor from
 * uart_idle's WFI: its handler clears it and leaves the byte in the UART for uart_read.
 */
#ifndef EXPLORE_UART_H
#define EXPLORE_UART_H

#include <stddef.h>
#include <stdint.h>

/// UART0's registers.
#define UART0_BASE 0x40004000u

/// Line rate, bits per second; BAUDDIV = clock / this (QEMU refuses to run below 16).
#define UART_BAUD 115200u

/// Set the UART up: BAUDDIV for UART_BAUD at `clock_hz`, transmitter and receiver on, overrun
/// flags cleared. 0, or -1 when the divider is out of the UART's range (16 .. 2^20 - 1).
int uart_init(uint32_t clock_hz);

/// Move the bytes received so far (at most `max`) into `buf`, without waiting. Returns their
/// number.
size_t uart_read(uint8_t *buf, size_t max);

/// Sleep (WFI) until a byte is pending or any interrupt comes (the idle tick: within 10 ms);
/// returns at once when a byte is already pending.
void uart_idle(void);

/// The UART0 RX interrupt's handler (vector 16 + UART0_RX_IRQ).
void UART0_RX_Handler(void);

/// UART0's receive interrupt on the MPS2 boards.
#define UART0_RX_IRQ 0u

/// Send `n` bytes, waiting while the transmit buffer is full.
void uart_write(const uint8_t *buf, size_t n);

/// Receive overruns the UART flagged since uart_init (bytes lost on the line).
uint32_t uart_rx_overruns(void);

#endif /* EXPLORE_UART_H */
