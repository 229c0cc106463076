/*
 * explore_controller_main.c — explore-controller: the controller firmware (firmware/app's
 * app_run, the same application as explore-controller.elf on a Cortex-M) built for this host on
 * port_host.c, its serial link a tty or pty, a unix socket it listens on, a pty it makes, or
 * stdin and stdout. explore-link talks to it exactly as to a board or to QEMU, so the link and
 * the bridge can be tested without an emulator.
 *
 * Every message goes to stderr (stdout may be the link). SIGINT and SIGTERM end it cleanly
 * (exit status 0), as does the link closing; a fault exits with its port_fault_code_t.
 */
#define _DEFAULT_SOURCE /* posix_openpt, grantpt, unlockpt, ptsname, cfmakeraw */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 600

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include "explore/app.h"
#include "explore/link.h"
#include "explore/port.h"
#include "link_device.h"
#include "options.h"
#include "port_host.h"

#define STR(x) OPTIONS_STR(x)

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig)
{
    stop_signal = sig;
    port_host_request_stop();
}

static void usage(FILE *out)
{
    const app_def_t d = app_default_def();
    fprintf(out,
        "Usage: explore-controller [--device PATH [--baud N] | --listen unix:PATH | --pty] [OPTIONS]\n"
        "\n"
        "Run the controller firmware (the exploration core behind the serial link of\n"
        "docs/LINK.md, the application the Cortex-M image runs) on this host: say HELLO, take\n"
        "the CONFIG, answer every FRAME with one CMD, send STATUS and TEXT packets, stop the\n"
        "robot when the link goes silent. explore-link is its other end.\n"
        "\n"
        "The link (default: stdin and stdout):\n"
        "  --device PATH           a tty or pty: opened read-write, raw (cfmakeraw)\n"
        "  --baud N                the tty's speed, bits/s (default " STR(LINK_DEVICE_DEFAULT_BAUD)
        "; a pty ignores it)\n"
        "  --listen unix:PATH      listen on a unix socket and serve the first peer\n"
        "                          (explore-link --socket unix:PATH)\n"
        "  --pty                   make a pty and print 'explore-controller: pty PATH' (for\n"
        "                          explore-link --device PATH)\n"
        "\n"
        "Options:\n"
        "  --watchdog-ms MS        a stop after MS ms without a frame (default %u, 0: none, at\n"
        "                          most " STR(APP_WATCHDOG_MS_MAX) ")\n"
        "  --status-every N        a STATUS before every Nth frame's command and on every change\n"
        "                          of state (default %u; 0: on changes only)\n"
        "  -h, --help              this text\n"
        "\n"
        "Messages go to stderr: 'explore-controller: listening on unix:PATH' or 'pty PATH' at\n"
        "start, 'explore-controller: stopped: WHY' at a clean end (the link closed, a signal),\n"
        "'explore-controller: fault: WHAT' at a fault.\n"
        "Exit status: 0 on a clean end, 2 on bad usage, 16 when the link cannot be set up, the\n"
        "port_fault_code_t of any other fault (firmware/app/include/explore/port.h).\n",
        (unsigned)d.watchdog_ms, (unsigned)d.status_every_frames);
}

typedef struct options {
    link_device_tty_options_t tty; ///< --device, --baud
    const char *listen;          ///< the path of --listen unix:PATH
    bool pty;
    app_def_t app;
} options_t;

static options_t parse_options(int argc, char **argv)
{
    options_t o;
    memset(&o, 0, sizeof o);
    o.tty = link_device_tty_options_default();
    o.app = app_default_def();
    o.app.cpu = (uint8_t)LINK_CPU_HOST;
    options_parser_t p = options_parser("explore-controller", argc, argv);
    for (p.i = 1; p.i < argc; ++p.i) {
        const char *v;
        if (strcmp(argv[p.i], "-h") == 0 || strcmp(argv[p.i], "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(argv[p.i], "--pty") == 0) {
            o.pty = true;
        } else if (link_device_tty_arg(&p, &o.tty)) {
            continue;
        } else if ((v = options_value(&p, "--listen")) != NULL) {
            link_device_socket_t s;
            if (link_device_parse_socket("explore-controller", "--listen", v, &s) != 0) {
                exit(2);
            }
            if (s.tcp) {
                fprintf(stderr, "explore-controller: --listen takes unix:PATH only\n");
                exit(2);
            }
            o.listen = v + strlen("unix:");
        } else if ((v = options_value(&p, "--watchdog-ms")) != NULL) {
            o.app.watchdog_ms = (uint32_t)options_setting(&p, "--watchdog-ms", v, 0,
                                                          (long)APP_WATCHDOG_MS_MAX, "ms");
        } else if ((v = options_value(&p, "--status-every")) != NULL) {
            o.app.status_every_frames =
                (uint32_t)options_count(&p, "--status-every", v, UINT32_MAX);
        } else {
            options_unknown(&p);
        }
    }
    const int links = (o.tty.device != NULL) + (o.listen != NULL) + (o.pty ? 1 : 0);
    if (links > 1) {
        fprintf(stderr, "explore-controller: --device, --listen and --pty exclude each other\n");
        exit(2);
    }
    if (o.tty.baud_given && o.tty.device == NULL) {
        fprintf(stderr, "explore-controller: --baud applies to --device only\n");
        exit(2);
    }
    return o;
}

/* A pty of our own: the master is the link; the slave is set raw here, before anything is
 * written, so that no byte is echoed or held for a line end, and kept open, so that the
 * master reads no EIO while no one has the slave open yet. */
static int open_pty(int *slave_out)
{
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
        fprintf(stderr, "explore-controller: cannot make a pty: %s\n", strerror(errno));
        return -1;
    }
    const char *name = ptsname(m);
    int s = name != NULL ? open(name, O_RDWR | O_NOCTTY) : -1;
    struct termios t;
    if (s < 0 || tcgetattr(s, &t) != 0) {
        fprintf(stderr, "explore-controller: cannot open the pty's other side: %s\n",
                strerror(errno));
        close(m);
        return -1;
    }
    cfmakeraw(&t);
    (void)tcsetattr(s, TCSANOW, &t);
    fprintf(stderr, "explore-controller: pty %s\n", name);
    *slave_out = s;
    return m;
}

int main(int argc, char **argv)
{
    options_t o = parse_options(argc, argv);

    options_catch_signals(on_signal, true); /* a peer that is gone: the link closed */

    int in = STDIN_FILENO;
    int out = STDOUT_FILENO;
    int pty_slave = -1;
    if (o.tty.device != NULL) {
        in = out = link_device_open_tty("explore-controller", o.tty.device, o.tty.baud);
    } else if (o.listen != NULL) {
        fprintf(stderr, "explore-controller: listening on unix:%s\n", o.listen);
        in = out = link_device_accept_unix("explore-controller", o.listen, &stop_signal);
        if (in < 0 && stop_signal) {
            fprintf(stderr, "explore-controller: stopped: signal\n");
            return 0;
        }
    } else if (o.pty) {
        in = out = open_pty(&pty_slave);
    }
    if (in < 0) {
        return (int)PORT_FAULT_PLATFORM;
    }
    (void)pty_slave; /* held open for the life of the process */
    port_host_use(in, out);
    app_run(&o.app);
}
