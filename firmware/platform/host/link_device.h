/*
 * link_device.h — the host's end of the serial link (docs/LINK.md): a tty or pty, a unix
 * socket, or a TCP socket on this machine's loopback, as one file descriptor. Used by
 * explore-link (the computer's side: it connects) and explore-controller (the controller's
 * side on the host: it listens).
 *
 * A tty is put in raw mode (cfmakeraw: no echo, no line editing, no translation of bytes, 8N1)
 * at the speed asked for; a pty takes the settings and ignores the speed. A TCP address must
 * be a loopback one (127.0.0.0/8 or ::1): nothing of the link may leave the machine.
 *
 * Every failure is reported on stderr as one line "PROGRAM: ..." naming the device and why.
 */
#ifndef EXPLORE_HOST_LINK_DEVICE_H
#define EXPLORE_HOST_LINK_DEVICE_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "options.h"

/// Longest device or socket path accepted, bytes (a unix socket's is shorter: sun_path).
#define LINK_DEVICE_PATH_MAX 1024

/// Default speed of a tty, bits per second.
#define LINK_DEVICE_DEFAULT_BAUD 115200

/// A socket to connect to or listen on.
typedef struct link_device_socket {
    bool tcp;                    ///< tcp:HOST:PORT (else unix:PATH)
    char path[LINK_DEVICE_PATH_MAX]; ///< unix: the socket's path; tcp: the host
    char port[8];                ///< tcp: the port, decimal
} link_device_socket_t;

/// Parse "unix:PATH" or "tcp:HOST:PORT" (HOST may be [v6-address]). 0 on success; -1 with a
/// message naming `option` when it is neither, PATH is empty or too long for a unix socket,
/// PORT is not 1..65535, or HOST is not a loopback address (resolved without DNS beyond
/// /etc/hosts: "localhost", 127.x.y.z and ::1 are; anything else is refused).
int link_device_parse_socket(const char *program, const char *option, const char *spec,
                             link_device_socket_t *out);

/// true when `baud` is a speed termios can set (50 .. 4000000, the standard rates).
bool link_device_baud_ok(unsigned long baud);

/// A tty link's options: --device PATH and --baud N.
typedef struct link_device_tty_options {
    const char *device;          ///< --device PATH, or NULL
    unsigned long baud;          ///< --baud N, or LINK_DEVICE_DEFAULT_BAUD
    bool baud_given;             ///< --baud was given
} link_device_tty_options_t;

/// No device, the default speed.
link_device_tty_options_t link_device_tty_options_default(void);

/// Take argv[p->i] when it is --device PATH (any non-empty path) or --baud N (a speed
/// link_device_baud_ok accepts): true then (a bad value exits 2); false when it is neither.
bool link_device_tty_arg(options_parser_t *p, link_device_tty_options_t *t);

/// Open a tty or pty: O_RDWR | O_NOCTTY, raw mode at `baud` (a pty ignores the speed), and
/// non-blocking reads. The fd, or -1 (reported).
int link_device_open_tty(const char *program, const char *path, unsigned long baud);

/// Connect to a socket, trying again every 50 ms while it does not exist yet or refuses, for
/// up to `timeout_s` seconds or until *stop becomes non-zero. The fd (non-blocking reads), or
/// -1 (reported).
int link_device_connect(const char *program, const link_device_socket_t *s, double timeout_s,
                        volatile sig_atomic_t *stop);

/// Listen on a unix socket (a stale socket file at the path is replaced; any other file is not)
/// and accept one peer. The peer's fd (non-blocking reads), or -1 (reported; also when *stop
/// became non-zero while waiting). The socket file is removed once the peer is accepted.
int link_device_accept_unix(const char *program, const char *path, volatile sig_atomic_t *stop);

/// Write all `n` bytes to `fd`, waiting for room. 0, or -1 when the peer is gone (or on a
/// signal when *stop is non-zero; `stop` may be NULL).
int link_device_write_all(int fd, const uint8_t *bytes, size_t n, volatile sig_atomic_t *stop);

/// Seconds of CLOCK_MONOTONIC.
double link_device_now_s(void);

#endif /* EXPLORE_HOST_LINK_DEVICE_H */
