/*
 * port_host.c — explore/port.h on a host: the link is a file descriptor (a tty or pty, a
 * socket, or stdin and stdout), the clock CLOCK_MONOTONIC in microseconds, a fault a line on
 * stderr and the process's exit status.
 *
 * One departure from the letter of port_link_read ("without waiting"): when no byte is pending,
 * the host waits for one up to IDLE_WAIT_MS before answering 0. The application polls in a
 * loop (app_run); on a controller that loop owns its core, on a shared host it would spin a
 * whole CPU for nothing. A byte that arrives ends the wait at once, so frames are not delayed;
 * only the timed work (HELLO every second, the watchdog) runs up to IDLE_WAIT_MS late.
 */
#define _POSIX_C_SOURCE 200809L

#include "explore/port.h"
#include "port_host.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "link_device.h"

/* Longest wait for a byte when none is pending, ms (see the file comment). */
#define IDLE_WAIT_MS 1

/* The clock: microseconds, so that a second's worth of ticks (port_clock_hz) fits uint32. */
#define TICKS_PER_S 1000000u

static int link_in = -1;
static int link_out = -1;
static uint64_t clock_base_us;
static volatile sig_atomic_t stop_requested = 0;

static uint64_t monotonic_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

void port_host_use(int read_fd, int write_fd)
{
    link_in = read_fd;
    link_out = write_fd;
}

void port_host_request_stop(void)
{
    stop_requested = 1;
}

/* The host build of the controller keeps no snapshot: explore-firmware's --snapshot FILE is the
 * host's store. */
const uint8_t *port_snapshot_area(uint32_t *cap)
{
    *cap = 0;
    return NULL;
}

int port_snapshot_write(uint32_t offset, const uint8_t *buf, uint32_t n)
{
    (void)offset;
    (void)buf;
    (void)n;
    return -1;
}

int port_init(void)
{
    if (link_in < 0 || link_out < 0) {
        return -1;
    }
    int flags = fcntl(link_in, F_GETFL);
    if (flags < 0 || fcntl(link_in, F_SETFL, flags | O_NONBLOCK) < 0) {
        return -1;
    }
    clock_base_us = monotonic_us();
    return 0;
}

int port_link_read(uint8_t *buf, size_t max)
{
    if (stop_requested) {
        port_fault(PORT_FAULT_NONE, "signal");
    }
    ssize_t n = read(link_in, buf, max);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
        struct pollfd p = {link_in, POLLIN, 0};
        if (poll(&p, 1, IDLE_WAIT_MS) <= 0) {
            return 0;
        }
        n = read(link_in, buf, max);
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            return 0;
        }
    }
    if (n <= 0) {
        return -1; /* end of file (the peer closed), or EIO (a pty whose other side closed) */
    }
    return (int)n;
}

int port_link_write(const uint8_t *buf, size_t n)
{
    return link_device_write_all(link_out, buf, n, NULL);
}

uint64_t port_clock_ticks(void)
{
    return monotonic_us() - clock_base_us;
}

uint32_t port_clock_hz(void)
{
    return TICKS_PER_S;
}

void port_fault(port_fault_code_t code, const char *what)
{
    if (code == PORT_FAULT_NONE) {
        fprintf(stderr, "explore-controller: stopped: %s\n", what);
    } else {
        fprintf(stderr, "explore-controller: fault: %s (exit status %d)\n", what, (int)code);
    }
    fflush(stderr);
    exit((int)code);
}
