/* uart.c — the CMSDK APB UART, polled (uart.h). */
#include "uart.h"

#include "cortex_m.h"

#define UART_DATA CORTEX_M_REG(UART0_BASE + 0x00u)
#define UART_STATE CORTEX_M_REG(UART0_BASE + 0x04u)
#define UART_CTRL CORTEX_M_REG(UART0_BASE + 0x08u)
#define UART_INTCLEAR CORTEX_M_REG(UART0_BASE + 0x0Cu)
#define UART_BAUDDIV CORTEX_M_REG(UART0_BASE + 0x10u)

#define UART_STATE_TX_FULL (1u << 0)
#define UART_STATE_RX_FULL (1u << 1)
#define UART_STATE_TX_OVERRUN (1u << 2)
#define UART_STATE_RX_OVERRUN (1u << 3)
#define UART_CTRL_TX_EN (1u << 0)
#define UART_CTRL_RX_EN (1u << 1)
#define UART_CTRL_RX_INTEN (1u << 3)
#define UART_INT_RX (1u << 1)

#define NVIC_ISER0 CORTEX_M_REG(0xE000E100u)
#define NVIC_ICPR0 CORTEX_M_REG(0xE000E280u)

#define UART_BAUDDIV_MIN 16u
#define UART_BAUDDIV_MAX 0xFFFFFu

static uint32_t rx_overruns;

int uart_init(uint32_t clock_hz)
{
    const uint32_t div = clock_hz / UART_BAUD;
    if (div < UART_BAUDDIV_MIN || div > UART_BAUDDIV_MAX) {
        return -1;
    }
    UART_CTRL = 0u;
    UART_BAUDDIV = div;
    UART_STATE = UART_STATE_TX_OVERRUN | UART_STATE_RX_OVERRUN; /* write 1 to clear */
    UART_INTCLEAR = 0xFu;
    rx_overruns = 0u;
    /* Polled; the receive interrupt only wakes uart_idle. */
    UART_CTRL = UART_CTRL_TX_EN | UART_CTRL_RX_EN | UART_CTRL_RX_INTEN;
    NVIC_ICPR0 = 1u << UART0_RX_IRQ;
    NVIC_ISER0 = 1u << UART0_RX_IRQ;
    return 0;
}

size_t uart_read(uint8_t *buf, size_t max)
{
    size_t n = 0;
    while (n < max) {
        const uint32_t state = UART_STATE;
        if ((state & UART_STATE_RX_OVERRUN) != 0u) {
            rx_overruns++;
            UART_STATE = UART_STATE_RX_OVERRUN;
        }
        if ((state & UART_STATE_RX_FULL) == 0u) {
            break;
        }
        buf[n++] = (uint8_t)(UART_DATA & 0xFFu);
    }
    return n;
}

void UART0_RX_Handler(void)
{
    UART_INTCLEAR = UART_INT_RX;
}

void uart_idle(void)
{
    /* With interrupts masked, a byte that arrives after the test still pends its interrupt, and
     * a pending interrupt ends WFI at once: no byte waits for the next tick. */
    __asm volatile("cpsid i" ::: "memory");
    if ((UART_STATE & UART_STATE_RX_FULL) == 0u) {
        __asm volatile("dsb\n\twfi" ::: "memory");
    }
    __asm volatile("cpsie i" ::: "memory");
}

void uart_write(const uint8_t *buf, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        while ((UART_STATE & UART_STATE_TX_FULL) != 0u) {
        }
        UART_DATA = buf[k];
    }
}

uint32_t uart_rx_overruns(void)
{
    return rx_overruns;
}
