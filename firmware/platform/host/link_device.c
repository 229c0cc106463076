/*
 * link_device.c — ttys, ptys and sockets as the host's end of the serial link (see
 * link_device.h).
 */
#define _DEFAULT_SOURCE /* cfmakeraw, the B* speeds above 38400 */
#define _POSIX_C_SOURCE 200809L

#include "link_device.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

/* Pause between two connection attempts, ms. */
#define CONNECT_RETRY_MS 50

double link_device_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static const struct {
    unsigned long baud;
    speed_t speed;
} SPEEDS[] = {
    {50, B50}, {75, B75}, {110, B110}, {134, B134}, {150, B150}, {200, B200}, {300, B300},
    {600, B600}, {1200, B1200}, {1800, B1800}, {2400, B2400}, {4800, B4800}, {9600, B9600},
    {19200, B19200}, {38400, B38400}, {57600, B57600}, {115200, B115200}, {230400, B230400},
    {460800, B460800}, {500000, B500000}, {576000, B576000}, {921600, B921600},
    {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000}, {2000000, B2000000},
    {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000},
};

static bool speed_of(unsigned long baud, speed_t *out)
{
    for (size_t k = 0; k < sizeof SPEEDS / sizeof SPEEDS[0]; ++k) {
        if (SPEEDS[k].baud == baud) {
            *out = SPEEDS[k].speed;
            return true;
        }
    }
    return false;
}

bool link_device_baud_ok(unsigned long baud)
{
    speed_t s;
    return speed_of(baud, &s);
}

link_device_tty_options_t link_device_tty_options_default(void)
{
    link_device_tty_options_t t;
    memset(&t, 0, sizeof t);
    t.baud = LINK_DEVICE_DEFAULT_BAUD;
    return t;
}

bool link_device_tty_arg(options_parser_t *p, link_device_tty_options_t *t)
{
    const char *v;
    if ((v = options_value(p, "--device")) != NULL) {
        t->device = options_name(p, "--device", v);
    } else if ((v = options_value(p, "--baud")) != NULL) {
        t->baud = (unsigned long)options_count(p, "--baud", v, 4000000ull);
        if (!link_device_baud_ok(t->baud)) {
            fprintf(stderr, "%s: --baud %s is not a speed a tty can be set to (9600, 19200, "
                            "38400, 57600, 115200, 230400, ... 4000000)\n", p->program, v);
            exit(2);
        }
        t->baud_given = true;
    } else {
        return false;
    }
    return true;
}

static int set_nonblocking(int fd)
{
    int flags = fcntl(fd, F_GETFL);
    return (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) ? -1 : 0;
}

int link_device_open_tty(const char *program, const char *path, unsigned long baud)
{
    speed_t speed;
    if (!speed_of(baud, &speed)) {
        fprintf(stderr, "%s: %lu bits/s is no speed a tty can be set to\n", program, baud);
        return -1;
    }
    int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        fprintf(stderr, "%s: cannot open the device %s: %s\n", program, path, strerror(errno));
        return -1;
    }
    if (!isatty(fd)) {
        fprintf(stderr, "%s: %s is not a tty or pty (for a socket use --socket)\n", program, path);
        close(fd);
        return -1;
    }
    struct termios t;
    if (tcgetattr(fd, &t) != 0) {
        fprintf(stderr, "%s: cannot read the settings of %s: %s\n", program, path, strerror(errno));
        close(fd);
        return -1;
    }
    cfmakeraw(&t);
    t.c_cflag |= (tcflag_t)(CLOCAL | CREAD);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    (void)cfsetispeed(&t, speed);
    (void)cfsetospeed(&t, speed);
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
        fprintf(stderr, "%s: cannot set %s to raw mode at %lu bits/s: %s\n", program, path, baud,
                strerror(errno));
        close(fd);
        return -1;
    }
    (void)tcflush(fd, TCIOFLUSH);
    return fd;
}

/* A numeric address (or "localhost") of HOST, resolved without any name service. */
static int resolve(const char *host, const char *port, struct addrinfo **out)
{
    struct addrinfo hints;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
    const char *numeric = strcmp(host, "localhost") == 0 ? "127.0.0.1" : host;
    return getaddrinfo(numeric, port, &hints, out);
}

static bool is_loopback(const struct sockaddr *sa)
{
    if (sa->sa_family == AF_INET) {
        const struct sockaddr_in *in = (const struct sockaddr_in *)(const void *)sa;
        return (ntohl(in->sin_addr.s_addr) >> 24) == 127u;
    }
    if (sa->sa_family == AF_INET6) {
        const struct sockaddr_in6 *in6 = (const struct sockaddr_in6 *)(const void *)sa;
        return IN6_IS_ADDR_LOOPBACK(&in6->sin6_addr) != 0;
    }
    return false;
}

int link_device_parse_socket(const char *program, const char *option, const char *spec,
                             link_device_socket_t *out)
{
    memset(out, 0, sizeof *out);
    if (strncmp(spec, "unix:", 5) == 0) {
        const char *path = spec + 5;
        const size_t max = sizeof(((struct sockaddr_un *)0)->sun_path) - 1u;
        if (*path == '\0' || strlen(path) > max) {
            fprintf(stderr, "%s: bad value '%s' for %s: want unix:PATH with a path of 1..%zu "
                            "bytes\n", program, spec, option, max);
            return -1;
        }
        memcpy(out->path, path, strlen(path) + 1u);
        return 0;
    }
    if (strncmp(spec, "tcp:", 4) != 0) {
        fprintf(stderr, "%s: bad value '%s' for %s: want unix:PATH or tcp:HOST:PORT\n", program,
                spec, option);
        return -1;
    }
    const char *hp = spec + 4;
    const char *colon = strrchr(hp, ':');
    if (colon == NULL || colon == hp) {
        fprintf(stderr, "%s: bad value '%s' for %s: want tcp:HOST:PORT\n", program, spec, option);
        return -1;
    }
    size_t host_len = (size_t)(colon - hp);
    const char *host = hp;
    if (host[0] == '[' && host_len >= 2 && host[host_len - 1] == ']') {
        host++;
        host_len -= 2;
    }
    char *end = NULL;
    errno = 0;
    long port = strtol(colon + 1, &end, 10);
    if (host_len == 0 || host_len >= sizeof out->path || errno != 0 || end == colon + 1 ||
        *end != '\0' || port < 1 || port > 65535) {
        fprintf(stderr, "%s: bad value '%s' for %s: want tcp:HOST:PORT, PORT 1..65535\n", program,
                spec, option);
        return -1;
    }
    out->tcp = true;
    memcpy(out->path, host, host_len);
    out->path[host_len] = '\0';
    (void)snprintf(out->port, sizeof out->port, "%ld", port);
    struct addrinfo *ai = NULL;
    if (resolve(out->path, out->port, &ai) != 0 || ai == NULL) {
        fprintf(stderr, "%s: %s: '%s' is not a loopback address (127.0.0.1, ::1 or localhost): "
                        "the link must not leave this machine\n", program, option, out->path);
        return -1;
    }
    bool loopback = true;
    for (const struct addrinfo *a = ai; a != NULL; a = a->ai_next) {
        loopback = loopback && is_loopback(a->ai_addr);
    }
    freeaddrinfo(ai);
    if (!loopback) {
        fprintf(stderr, "%s: %s: %s is not a loopback address (127.0.0.0/8 or ::1): refused, the "
                        "link must not leave this machine\n", program, option, out->path);
        return -1;
    }
    return 0;
}

/* One attempt to connect; the fd, or -1 with errno. */
static int connect_once(const link_device_socket_t *s)
{
    if (!s->tcp) {
        struct sockaddr_un addr;
        memset(&addr, 0, sizeof addr);
        addr.sun_family = AF_UNIX;
        memcpy(addr.sun_path, s->path, strlen(s->path) + 1u);
        int fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd < 0) {
            return -1;
        }
        if (connect(fd, (const struct sockaddr *)(const void *)&addr, sizeof addr) != 0) {
            int e = errno;
            close(fd);
            errno = e;
            return -1;
        }
        return fd;
    }
    struct addrinfo *ai = NULL;
    if (resolve(s->path, s->port, &ai) != 0 || ai == NULL) {
        errno = EINVAL;
        return -1;
    }
    int fd = -1;
    int e = ECONNREFUSED;
    for (const struct addrinfo *a = ai; a != NULL && fd < 0; a = a->ai_next) {
        if (!is_loopback(a->ai_addr)) {
            e = EINVAL; /* checked when parsed; never connect anywhere else */
            continue;
        }
        fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
        if (fd < 0) {
            e = errno;
            continue;
        }
        if (connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
            e = errno;
            close(fd);
            fd = -1;
        }
    }
    freeaddrinfo(ai);
    if (fd < 0) {
        errno = e;
    }
    return fd;
}

static void sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    (void)nanosleep(&ts, NULL);
}

int link_device_connect(const char *program, const link_device_socket_t *s, double timeout_s,
                        volatile sig_atomic_t *stop)
{
    const double deadline = link_device_now_s() + timeout_s;
    for (;;) {
        int fd = connect_once(s);
        if (fd >= 0) {
            if (set_nonblocking(fd) != 0) {
                fprintf(stderr, "%s: cannot set the socket non-blocking: %s\n", program,
                        strerror(errno));
                close(fd);
                return -1;
            }
            return fd;
        }
        const int e = errno;
        const bool retry = e == ENOENT || e == ECONNREFUSED || e == EAGAIN || e == EINTR;
        if (!retry || link_device_now_s() >= deadline || (stop != NULL && *stop)) {
            fprintf(stderr, "%s: cannot connect to %s:%s%s%s: %s%s\n", program,
                    s->tcp ? "tcp" : "unix", s->path, s->tcp ? ":" : "", s->tcp ? s->port : "",
                    strerror(e), retry ? " (gave up waiting; see --connect-timeout)" : "");
            return -1;
        }
        sleep_ms(CONNECT_RETRY_MS);
    }
}

int link_device_accept_unix(const char *program, const char *path, volatile sig_atomic_t *stop)
{
    struct sockaddr_un addr;
    memset(&addr, 0, sizeof addr);
    addr.sun_family = AF_UNIX;
    if (*path == '\0' || strlen(path) >= sizeof addr.sun_path) {
        fprintf(stderr, "%s: the socket path '%s' is empty or too long (at most %zu bytes)\n",
                program, path, sizeof addr.sun_path - 1u);
        return -1;
    }
    memcpy(addr.sun_path, path, strlen(path) + 1u);
    struct stat sb;
    if (lstat(path, &sb) == 0) {
        if (!S_ISSOCK(sb.st_mode)) {
            fprintf(stderr, "%s: %s exists and is not a socket; not replacing it\n", program, path);
            return -1;
        }
        (void)unlink(path); /* a stale socket of an earlier run */
    }
    int ls = socket(AF_UNIX, SOCK_STREAM, 0);
    if (ls < 0 || bind(ls, (const struct sockaddr *)(const void *)&addr, sizeof addr) != 0 ||
        listen(ls, 1) != 0) {
        fprintf(stderr, "%s: cannot listen on unix:%s: %s\n", program, path, strerror(errno));
        if (ls >= 0) {
            close(ls);
        }
        return -1;
    }
    int fd = -1;
    while (fd < 0) {
        struct pollfd p = {ls, POLLIN, 0};
        int r = poll(&p, 1, 100);
        if (stop != NULL && *stop) {
            break;
        }
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "%s: waiting on unix:%s failed: %s\n", program, path, strerror(errno));
            break;
        }
        if (r > 0) {
            fd = accept(ls, NULL, NULL);
            if (fd < 0 && errno != EINTR && errno != EAGAIN && errno != ECONNABORTED) {
                fprintf(stderr, "%s: accepting on unix:%s failed: %s\n", program, path,
                        strerror(errno));
                break;
            }
        }
    }
    close(ls);
    (void)unlink(path);
    if (fd >= 0 && set_nonblocking(fd) != 0) {
        fprintf(stderr, "%s: cannot set the socket non-blocking: %s\n", program, strerror(errno));
        close(fd);
        fd = -1;
    }
    return fd;
}

int link_device_write_all(int fd, const uint8_t *bytes, size_t n, volatile sig_atomic_t *stop)
{
    size_t done = 0;
    while (done < n) {
        ssize_t w = write(fd, bytes + done, n - done);
        if (w > 0) {
            done += (size_t)w;
            continue;
        }
        if (w < 0 && errno == EINTR) {
            if (stop != NULL && *stop) {
                return -1;
            }
            continue;
        }
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            struct pollfd p = {fd, POLLOUT, 0};
            (void)poll(&p, 1, 100);
            if (stop != NULL && *stop) {
                return -1;
            }
            continue;
        }
        return -1; /* EPIPE, EIO: the peer is gone */
    }
    return 0;
}
