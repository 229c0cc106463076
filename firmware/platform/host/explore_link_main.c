/*
 * explore_link_main.c — explore-link: LCM on one side, the controller on the serial link on the
 * other (docs/LINK.md), in lockstep. The same LCM contract as explore-firmware (commands for
 * the same frames are the same bytes; docs/DESIGN.md, Lockstep and its timeout), with the core
 * on the controller: a Cortex-M board, QEMU emulating one, or explore-controller on this host.
 *
 * The session (link.h): connect (a tty or pty, or a socket of QEMU's or explore-controller's),
 * wait for the controller's HELLO, send CONFIG with the explorer_def_t the options give (the
 * same options as explore-firmware's: options.h), wait for the STATUS that accepts it (a TEXT
 * instead is its refusal: printed, exit 2), print the ready line. Then every LCM packet on the
 * sensor channel goes through link_bridge.c: refused packets are answered at once, good frames
 * cross the link and their CMD is published, STATUS packets become explorer_status_t, TEXT
 * lines go to stderr, and a frame not answered within --reply-timeout-ms gets a stop.
 *
 * --replay LOG feeds a recorded run's frames instead of LCM, in log order and in lockstep, and
 * compares each answer with the command the log recorded for that seq (link_replay.c).
 *
 * --costs FILE writes one line per CMD (seq, state, result, work, step ticks) for the
 * instruction-count report (explore-stepcost). SIGINT and SIGTERM end the run cleanly: the
 * frame waiting gets its stop, the costs file and the exit line are written, exit status 0.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "explore/link.h"
#include "explore_channels.h"
#include "explore_control_t.h"
#include "link_bridge.h"
#include "link_device.h"
#include "link_replay.h"
#include "options.h"

#define STR(x) OPTIONS_STR(x)

/* Defaults and limits of the options. */
#define REPLY_TIMEOUT_DEFAULT_MS 2000
#define REPLY_TIMEOUT_MAX_MS 600000
#define CONNECT_TIMEOUT_DEFAULT_S 10.0
#define HELLO_TIMEOUT_DEFAULT_S 10.0
/* Longest single wait, so that signals and deadlines are noticed promptly, ms. */
#define POLL_MS 100
/* A CONFIG is sent again when a HELLO still comes this long after it, s (the controller sends
 * HELLO every second until it has a CONFIG: the first one was lost). */
#define CONFIG_RESEND_S 1.5
/* Bytes read from the link at once. */
#define READ_CHUNK 4096

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig)
{
    stop_signal = sig;
}

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "explore-link: assertion failed: %s (%s:%d)\n", expr, file, line);
    fflush(stderr);
    abort();
}

typedef struct options {
    link_device_tty_options_t tty; ///< --device PATH, --baud N
    const char *socket_spec;     ///< --socket unix:PATH | tcp:HOST:PORT
    link_device_socket_t socket;
    double connect_timeout_s;
    double hello_timeout_s;
    uint32_t reply_timeout_ms;
    const char *lcm_url;
    const char *sensor_channel;
    const char *cmd_channel;
    const char *status_channel;
    const char *control_channel; ///< operator commands in (control_t), forwarded as CONTROL
    const char *control_source;  ///< the one control_t.source taken
    const char *costs;           ///< --costs FILE
    const char *replay;          ///< --replay LOG
    unsigned long long max_frames;
    double exit_after_idle_s;
    bool quiet;
    bool reconfigure;            ///< --reconfigure: a controller that starts again gets its CONFIG again
    explorer_def_t explorer;
} options_t;

static void usage(FILE *out)
{
    fprintf(out,
        "Usage: explore-link (--device PATH | --socket unix:PATH | --socket tcp:HOST:PORT) [OPTIONS]\n"
        "\n"
        "Bridge LCM and a controller running the exploration core on the serial link (COBS,\n"
        "CRC-32, docs/LINK.md): answer every explore.sensor_frame_t with the explore.motion_cmd_t\n"
        "the controller computes for it (the same bytes explore-firmware publishes for the same\n"
        "frames), publish the controller's status as explore.explorer_status_t, print its text\n"
        "lines on stderr. Bad packets are counted and, when their seq is readable, answered\n"
        "with a stop without crossing the link; a frame the controller does not answer in time\n"
        "is answered with a stop (frame_status FRAME_LINK_FAILED).\n"
        "\n"
        "The link:\n"
        "  --device PATH           a tty or pty: opened read-write, raw (cfmakeraw)\n"
        "  --baud N                the tty's speed, bits/s (default " STR(LINK_DEVICE_DEFAULT_BAUD)
        "; a pty ignores it)\n"
        "  --socket unix:PATH      connect to a unix socket (QEMU's -chardev socket,server=on,\n"
        "                          explore-controller --listen)\n"
        "  --socket tcp:HOST:PORT  connect to a TCP socket on this machine's loopback (127.0.0.1,\n"
        "                          ::1 or localhost; any other address is refused)\n"
        "  --connect-timeout S     keep trying to connect for S seconds (default 10)\n"
        "  --hello-timeout S       wait S seconds for the controller's HELLO, and as long again\n"
        "                          for its answer to CONFIG (default 10)\n"
        "  --reply-timeout-ms MS   a frame not answered within MS ms gets a stop (default "
        STR(REPLY_TIMEOUT_DEFAULT_MS) ",\n"
        "                          1.." STR(REPLY_TIMEOUT_MAX_MS) ")\n"
        "\n"
        "LCM:\n"
        "  --lcm-url URL           LCM provider (default: LCM's own default, $LCM_DEFAULT_URL or\n"
        "                          udpm://239.255.76.67:7667?ttl=0)\n"
        "  --sensor-channel NAME   sensor frames in        (default " EXPLORE_CHANNEL_SENSOR ")\n"
        "  --control-channel NAME  operator commands in (explore.control_t), passed to the\n"
        "                          controller as CONTROL packets (default " EXPLORE_CHANNEL_CONTROL ")\n"
        "  --control-source NAME   take commands only from this control_t.source (default\n"
        "                          explore-ctl)\n"
        "  --cmd-channel NAME      motion commands out     (default " EXPLORE_CHANNEL_CMD ")\n"
        "  --status-channel NAME   explorer status out     (default " EXPLORE_CHANNEL_STATUS ")\n"
        "\n"
        "The controller's explorer (sent in CONFIG; the same options as explore-firmware's):\n");
    options_explorer_usage(out);
    fprintf(out,
        "\n"
        "Runs:\n"
        "  --costs FILE            write one CSV line per command from the controller:\n"
        "                          seq,state,result,work,step_ticks (result: 0 stepped, 1 refused\n"
        "                          by the core, 2 watchdog stop, 3 unreadable frame; work: the\n"
        "                          explorer_step_work bits; step_ticks: the controller's clock)\n"
        "  --replay LOG            no LCM: send the sensor frames of the LCM log LOG in log order,\n"
        "                          in lockstep, and compare each command with the first one the\n"
        "                          log recorded for its seq; prints 'explore-link: replay: N\n"
        "                          frames, all commands identical' or the first difference\n"
        "  --max-frames N          exit after answering N frames (default 0: no limit)\n"
        "  --exit-after-idle S     exit when no packet arrived for S seconds (default 0: never)\n"
        "  --reconfigure           when the controller starts again (a HELLO after its CONFIG was\n"
        "                          accepted: a reset), send the CONFIG again and go on (it resumes\n"
        "                          from its stored snapshot); without it, that ends the run\n"
        "  --quiet                 no reports of refused packets (the hello, ready and exit lines\n"
        "                          are still printed)\n"
        "  -h, --help              this text\n"
        "\n"
        "Once the controller accepted its CONFIG, one line goes to stdout:\n"
        "  explore-link: ready link=... cpu=... clock_hz=N ...\n"
        "and at exit (SIGINT, SIGTERM, --max-frames, --exit-after-idle, end of the replay) one more:\n"
        "  explore-link: exit reason=R packets=N frames=N commands=N watchdog=N no_answer=N ...\n"
        "Exit status: 0 on a clean end (and a replay with every command identical), 1 when the\n"
        "link or LCM fails (also another link protocol version, a controller that restarts, a\n"
        "replay that differs), 2 on bad usage (also a CONFIG the controller refuses).\n");
}

static options_t parse_options(int argc, char **argv)
{
    options_t o;
    memset(&o, 0, sizeof o);
    o.tty = link_device_tty_options_default();
    o.connect_timeout_s = CONNECT_TIMEOUT_DEFAULT_S;
    o.hello_timeout_s = HELLO_TIMEOUT_DEFAULT_S;
    o.reply_timeout_ms = REPLY_TIMEOUT_DEFAULT_MS;
    o.sensor_channel = EXPLORE_CHANNEL_SENSOR;
    o.control_channel = EXPLORE_CHANNEL_CONTROL;
    o.control_source = "explore-ctl";
    o.cmd_channel = EXPLORE_CHANNEL_CMD;
    o.status_channel = EXPLORE_CHANNEL_STATUS;
    options_explorer_t ex = options_explorer_default();
    options_parser_t p = options_parser("explore-link", argc, argv);
    for (p.i = 1; p.i < argc; ++p.i) {
        const char *v;
        if (strcmp(argv[p.i], "-h") == 0 || strcmp(argv[p.i], "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(argv[p.i], "--reconfigure") == 0) {
            o.reconfigure = true;
        } else if (strcmp(argv[p.i], "--quiet") == 0) {
            o.quiet = true;
        } else if (options_explorer_arg(&p, &ex) || link_device_tty_arg(&p, &o.tty)) {
            continue; /* an option of the explorer's or of the tty, taken */
        } else if ((v = options_value(&p, "--socket")) != NULL) {
            if (link_device_parse_socket("explore-link", "--socket", v, &o.socket) != 0) {
                exit(2);
            }
            o.socket_spec = v;
        } else if ((v = options_value(&p, "--connect-timeout")) != NULL) {
            o.connect_timeout_s = options_seconds(&p, "--connect-timeout", v);
        } else if ((v = options_value(&p, "--hello-timeout")) != NULL) {
            o.hello_timeout_s = options_seconds(&p, "--hello-timeout", v);
        } else if ((v = options_value(&p, "--reply-timeout-ms")) != NULL) {
            o.reply_timeout_ms = (uint32_t)options_setting(&p, "--reply-timeout-ms", v, 1,
                                                           REPLY_TIMEOUT_MAX_MS, "ms");
        } else if ((v = options_value(&p, "--lcm-url")) != NULL) {
            o.lcm_url = v;
        } else if ((v = options_value(&p, "--control-channel")) != NULL) {
            o.control_channel = options_name(&p, "--control-channel", v);
        } else if ((v = options_value(&p, "--control-source")) != NULL) {
            o.control_source = options_name(&p, "--control-source", v);
        } else if ((v = options_value(&p, "--sensor-channel")) != NULL) {
            o.sensor_channel = options_name(&p, "--sensor-channel", v);
        } else if ((v = options_value(&p, "--cmd-channel")) != NULL) {
            o.cmd_channel = options_name(&p, "--cmd-channel", v);
        } else if ((v = options_value(&p, "--status-channel")) != NULL) {
            o.status_channel = options_name(&p, "--status-channel", v);
        } else if ((v = options_value(&p, "--costs")) != NULL) {
            o.costs = options_name(&p, "--costs", v);
        } else if ((v = options_value(&p, "--replay")) != NULL) {
            o.replay = options_name(&p, "--replay", v);
        } else if ((v = options_value(&p, "--max-frames")) != NULL) {
            o.max_frames = options_count(&p, "--max-frames", v, UINT64_MAX);
        } else if ((v = options_value(&p, "--exit-after-idle")) != NULL) {
            o.exit_after_idle_s = options_seconds(&p, "--exit-after-idle", v);
        } else {
            options_unknown(&p);
        }
    }
    options_explorer_finish(&p, &ex);
    o.explorer = ex.def;
    if ((o.tty.device == NULL) == (o.socket_spec == NULL)) {
        fprintf(stderr, "explore-link: want exactly one link: --device PATH or --socket "
                        "unix:PATH|tcp:HOST:PORT (see --help)\n");
        exit(2);
    }
    if (o.tty.baud_given && o.tty.device == NULL) {
        fprintf(stderr, "explore-link: --baud applies to --device only (a socket has no speed)\n");
        exit(2);
    }
    explorer_t probe;
    if (explorer_init(&probe, &o.explorer) != EXPLORE_OK) {
        fprintf(stderr, "explore-link: the core refuses these settings (mode %d, search target "
                        "%u, robot radius %" PRId32 " mm, standoff %" PRId32 " mm, cruise %" PRId32
                        " mm/s)\n",
                (int)o.explorer.mode, (unsigned)o.explorer.search_target,
                o.explorer.robot_radius_mm, o.explorer.standoff_mm, o.explorer.cruise_mm_s);
        exit(2);
    }
    return o;
}

/* ---- the program's state ---------------------------------------------------------------- */

typedef struct link_main {
    options_t opt;
    int fd;                      ///< the link
    bool link_closed;            ///< the link is gone (EOF, EIO)
    bool configured;             ///< the controller accepted its CONFIG
    const char *fatal;           ///< why the run must end with exit status 1, or NULL
    int fatal_code;              ///< its exit status
    lcm_t *lcm;
    FILE *costs;
    uint64_t costs_lines;
    link_bridge_t bridge;
    bool timeout_reported;       ///< a reply timeout was reported (once)
    uint64_t control_malformed;  ///< control packets refused: not a control_t, or seq out of range
    uint64_t control_foreign;    ///< control_t from another source than opt.control_source, refused
    bool status_seen;            ///< a STATUS came since the flag was cleared (control's answer)
    bool watchdog_reported;      ///< the controller's watchdog stop was reported for this silence
    uint8_t tx[LINK_MAX_WIRE];
    /* --replay */
    link_replay_t replay;
    uint64_t replay_index;       ///< frame being replayed (0-based, log order)
    uint64_t replay_compared;
    uint64_t replay_differing;
    uint64_t replay_unrecorded;
    uint64_t replay_watchdog;
    bool replay_have_first;
    link_replay_diff_t replay_first;
    uint64_t replay_first_index;
    int64_t replay_first_seq;
} link_main_t;

static link_main_t link_main;

static const char *link_name(const options_t *o, char *buf, size_t size)
{
    if (o->tty.device != NULL) {
        (void)snprintf(buf, size, "%s", o->tty.device);
    } else {
        (void)snprintf(buf, size, "%s", o->socket_spec);
    }
    return buf;
}

/* ---- the bridge's callbacks ------------------------------------------------------------- */

static int io_write(void *user, const uint8_t *bytes, size_t n)
{
    link_main_t *a = user;
    if (a->link_closed) {
        return -1;
    }
    if (link_device_write_all(a->fd, bytes, n, &stop_signal) != 0) {
        if (!stop_signal) {
            a->link_closed = true;
        }
        return -1;
    }
    return 0;
}

static int publish(link_main_t *a, const char *channel, const uint8_t *bytes, int n)
{
    if (a->lcm == NULL || n <= 0) {
        return -1;
    }
    return lcm_publish(a->lcm, channel, bytes, (unsigned int)n) == 0 ? 0 : -1;
}

static void replay_compare(link_main_t *a, const explore_motion_cmd_t *cmd)
{
    const link_replay_cmd_t *rec = link_replay_find(&a->replay, cmd->seq);
    if (rec == NULL) {
        a->replay_unrecorded++;
        return;
    }
    a->replay_compared++;
    link_replay_diff_t d;
    if (!link_replay_compare(rec->bytes, cmd, &d)) {
        a->replay_differing++;
        if (!a->replay_have_first) {
            a->replay_have_first = true;
            a->replay_first = d;
            a->replay_first_index = a->replay_index;
            a->replay_first_seq = cmd->seq;
        }
    }
}

static int io_publish_cmd(void *user, link_bridge_cmd_kind_t kind, const explore_motion_cmd_t *cmd)
{
    link_main_t *a = user;
    if (kind == LINK_BRIDGE_CMD_WATCHDOG && !a->watchdog_reported) {
        a->watchdog_reported = true;
        printf("explore-link: controller watchdog: no frame for %" PRIu32 " ms, robot stopped\n",
               a->bridge.hello.watchdog_ms);
    }
    if (a->opt.replay != NULL) {
        if (kind == LINK_BRIDGE_CMD_WATCHDOG) {
            a->replay_watchdog++; /* not an answer: nothing recorded to compare with */
        } else {
            replay_compare(a, cmd);
        }
        return 0;
    }
    if (kind == LINK_BRIDGE_CMD_ANSWER) {
        a->watchdog_reported = false; /* a fresh answer: the next silence is reported again */
    }
    uint8_t buf[64];
    int n = explore_motion_cmd_t_encode(buf, 0, (int)sizeof buf, cmd);
    return publish(a, a->opt.cmd_channel, buf, n);
}

static int io_publish_status(void *user, const explore_explorer_status_t *status)
{
    link_main_t *a = user;
    if (a->opt.replay != NULL) {
        return 0;
    }
    static uint8_t buf[4096]; /* fixed arrays only: < 1 KiB */
    explore_explorer_status_t s = *status;
    s.control_malformed = (int64_t)a->control_malformed; /* this bridge's own refusals */
    s.control_foreign = (int64_t)a->control_foreign;
    a->status_seen = true;
    int n = explore_explorer_status_t_encode(buf, 0, (int)sizeof buf, &s);
    return publish(a, a->opt.status_channel, buf, n);
}

static void io_cmd_cost(void *user, const link_cmd_t *c)
{
    link_main_t *a = user;
    if (a->costs == NULL) {
        return;
    }
    fprintf(a->costs, "%" PRIu32 ",%u,%u,%" PRIu32 ",%" PRIu32 "\n", c->cmd.seq,
            (unsigned)c->cmd.state, (unsigned)c->result, c->work, c->step_ticks);
    a->costs_lines++;
}

/* ---- reading the link ------------------------------------------------------------------- */

static void fail(link_main_t *a, int code, const char *why)
{
    if (a->fatal == NULL) {
        a->fatal = why;
        a->fatal_code = code;
    }
}

/* What main does with an event beyond what the bridge did. */
static void on_event(link_main_t *a, link_bridge_event_t ev)
{
    link_bridge_t *b = &a->bridge;
    switch (ev) {
    case LINK_BRIDGE_TEXT:
        fprintf(stderr, "explore-link: controller: %s\n", b->text);
        break;
    case LINK_BRIDGE_HELLO:
        if (a->configured && a->opt.reconfigure) {
            fprintf(stderr, "explore-link: the controller started again: CONFIG sent again\n");
            if (link_bridge_send_config(b) != 0) {
                fail(a, 1, "link-closed");
            }
            break;
        }
        if (a->configured) {
            fprintf(stderr, "explore-link: the controller started again (a HELLO after it "
                            "accepted its CONFIG): its explorer has lost its state\n");
            fail(a, 1, "controller-restarted");
        }
        break;
    case LINK_BRIDGE_REFUSED:
        if (b->refused == LINK_ERR_VERSION && b->peer_version >= 0 && !a->configured) {
            fprintf(stderr, "explore-link: the controller speaks link protocol version %d; this "
                            "explore-link speaks version %u\n", b->peer_version, LINK_VERSION);
            fail(a, 1, "link-version");
        }
        break;
    case LINK_BRIDGE_ANSWER:
    case LINK_BRIDGE_NONE:
    case LINK_BRIDGE_WATCHDOG:
    case LINK_BRIDGE_LATE:
    case LINK_BRIDGE_STATUS:
    case LINK_BRIDGE_UNEXPECTED:
        break;
    }
}

/* Wait up to `timeout_ms` for bytes from the link and feed every one to the bridge, in order,
 * handling each event (and calling `each`, when not NULL, with it). 1 when bytes came, 0 when
 * none, -1 when the link is gone. */
static int pump_link(link_main_t *a, int timeout_ms, void (*each)(link_main_t *, link_bridge_event_t))
{
    if (a->link_closed) {
        return -1;
    }
    struct pollfd p = {a->fd, POLLIN, 0};
    int r = poll(&p, 1, timeout_ms);
    if (r < 0) {
        return errno == EINTR ? 0 : -1;
    }
    if (r == 0) {
        return 0;
    }
    uint8_t buf[READ_CHUNK];
    ssize_t n = read(a->fd, buf, sizeof buf);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return 0;
        }
        a->link_closed = true; /* EIO: a pty whose other side closed */
        return -1;
    }
    if (n == 0) {
        a->link_closed = true;
        return -1;
    }
    for (ssize_t k = 0; k < n; ++k) {
        link_bridge_event_t ev = link_bridge_byte(&a->bridge, buf[k]);
        if (ev != LINK_BRIDGE_NONE) {
            on_event(a, ev);
            if (each != NULL) {
                each(a, ev);
            }
        }
    }
    return 1;
}

/* ---- the session ------------------------------------------------------------------------ */

typedef struct session {
    bool hello;                  ///< a HELLO came
    bool config_sent;
    double config_sent_s;
    bool accepted;               ///< the STATUS after CONFIG came
    bool refused;                ///< a TEXT after CONFIG came
    bool resend;                 ///< a HELLO came long after the CONFIG: send it again
} session_t;

static session_t session;

static void on_session_event(link_main_t *a, link_bridge_event_t ev)
{
    (void)a;
    switch (ev) {
    case LINK_BRIDGE_HELLO:
        if (!session.hello) {
            session.hello = true;
        } else if (session.config_sent &&
                   link_device_now_s() - session.config_sent_s >= CONFIG_RESEND_S) {
            session.resend = true;
        }
        break;
    case LINK_BRIDGE_STATUS:
        if (session.config_sent) {
            session.accepted = true;
        }
        break;
    case LINK_BRIDGE_TEXT:
        if (session.config_sent) {
            session.refused = true;
        }
        break;
    default:
        break;
    }
}

/* HELLO, CONFIG, its STATUS. 0 when configured; else the exit status. */
static int run_session(link_main_t *a)
{
    link_bridge_t *b = &a->bridge;
    memset(&session, 0, sizeof session);
    double deadline = link_device_now_s() + a->opt.hello_timeout_s;
    while (!session.hello) {
        if (stop_signal) {
            return 0;
        }
        if (pump_link(a, POLL_MS, on_session_event) < 0) {
            fprintf(stderr, "explore-link: the link closed before the controller said HELLO\n");
            return 1;
        }
        if (a->fatal != NULL) {
            return a->fatal_code;
        }
        if (!session.hello && link_device_now_s() >= deadline) {
            fprintf(stderr, "explore-link: no HELLO from the controller within %g s (is it "
                            "running, on this link, at this speed?); see --hello-timeout\n",
                    a->opt.hello_timeout_s);
            return 1;
        }
    }
    const link_hello_t *h = &b->hello;
    printf("explore-link: hello: link protocol %u, cpu %s, clock_hz=%" PRIu32 ", state %" PRIu32
           " bytes, watchdog %" PRIu32 " ms\n",
           (unsigned)h->version, link_bridge_cpu_name(h->cpu), h->clock_hz, h->state_bytes,
           h->watchdog_ms);
    if (h->version != LINK_VERSION) {
        fprintf(stderr, "explore-link: the controller speaks link protocol version %u; this "
                        "explore-link speaks version %u\n", (unsigned)h->version, LINK_VERSION);
        return 1;
    }
    deadline = link_device_now_s() + a->opt.hello_timeout_s;
    while (!session.accepted) {
        if (!session.config_sent || session.resend) {
            if (link_bridge_send_config(b) != 0) {
                fprintf(stderr, "explore-link: the link closed while sending CONFIG\n");
                return 1;
            }
            session.config_sent = true;
            session.resend = false;
            session.config_sent_s = link_device_now_s();
        }
        if (stop_signal) {
            return 0;
        }
        if (pump_link(a, POLL_MS, on_session_event) < 0) {
            fprintf(stderr, "explore-link: the link closed before the controller answered "
                            "CONFIG\n");
            return 1;
        }
        if (a->fatal != NULL) {
            return a->fatal_code;
        }
        if (session.refused) {
            fprintf(stderr, "explore-link: the controller refused its CONFIG: %s\n", b->text);
            return 2;
        }
        if (!session.accepted && link_device_now_s() >= deadline) {
            fprintf(stderr, "explore-link: the controller did not answer CONFIG within %g s; "
                            "see --hello-timeout\n", a->opt.hello_timeout_s);
            return 1;
        }
    }
    a->configured = true;
    return 0;
}

/* ---- lockstep --------------------------------------------------------------------------- */

/* After a frame went out: feed the link until its answer came, its time is up, the link
 * closed or a signal came; in the last three cases the frame gets a stop. */
static void wait_answer(link_main_t *a)
{
    link_bridge_t *b = &a->bridge;
    const double deadline = link_device_now_s() + (double)a->opt.reply_timeout_ms / 1000.0;
    while (link_bridge_waiting(b)) {
        if (stop_signal || a->fatal != NULL) {
            link_bridge_no_answer(b);
            break;
        }
        double left_ms = (deadline - link_device_now_s()) * 1000.0;
        if (left_ms <= 0.0) {
            link_bridge_no_answer(b);
            if (!a->timeout_reported) {
                a->timeout_reported = true;
                fprintf(stderr, "explore-link: the controller did not answer frame %" PRId64
                                " within %" PRIu32 " ms: answered with a stop (further ones "
                                "only counted: no_answer)\n", b->wait_seq, a->opt.reply_timeout_ms);
            }
            break;
        }
        int wait_ms = left_ms < (double)POLL_MS ? (int)left_ms + 1 : POLL_MS;
        if (pump_link(a, wait_ms, NULL) < 0) {
            link_bridge_no_answer(b);
            fprintf(stderr, "explore-link: the link closed (the controller is gone)\n");
            fail(a, 1, "link-closed");
            break;
        }
    }
}

static void on_sensor_packet(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    link_main_t *a = user;
    (void)channel;
    if (link_bridge_sensor_packet(&a->bridge, rbuf->data, rbuf->data_size) != 0) {
        if (!stop_signal) {
            fprintf(stderr, "explore-link: the link closed (the controller is gone)\n");
            fail(a, 1, "link-closed");
        }
        return;
    }
    wait_answer(a);
}

/* An operator's command: taken from the configured source only, passed to the controller as a
 * CONTROL, and its STATUS awaited (published as it comes) so that the answer is out before the
 * next frame. */
static void on_control_packet(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    link_main_t *a = user;
    (void)channel;
    explore_control_t c;
    const char *why = frame_codec_control(rbuf->data, rbuf->data_size, &c);
    if (why != NULL) {
        a->control_malformed++;
        fprintf(stderr, "explore-link: control packet refused: %s\n", why);
        return;
    }
    if (!frame_codec_control_from(&c, a->opt.control_source)) {
        a->control_foreign++;
        fprintf(stderr, "explore-link: control from '%s' refused (taken only from '%s')\n",
                c.source != NULL ? c.source : "", a->opt.control_source);
        explore_control_t_decode_cleanup(&c);
        return;
    }
    a->status_seen = false;
    const int sent = link_bridge_send_control(&a->bridge, (uint32_t)c.seq, (uint8_t)c.cmd, c.arg);
    explore_control_t_decode_cleanup(&c);
    if (sent != 0) {
        return;
    }
    const double deadline = link_device_now_s() + (double)a->opt.reply_timeout_ms / 1000.0;
    while (!a->status_seen && !stop_signal && a->fatal == NULL && link_device_now_s() < deadline) {
        if (pump_link(a, POLL_MS, NULL) < 0) {
            break;
        }
    }
}

static int run_lcm(link_main_t *a, const char **reason)
{
    lcm_subscription_t *sub = lcm_subscribe(a->lcm, a->opt.sensor_channel, on_sensor_packet, a);
    if (sub == NULL) {
        fprintf(stderr, "explore-link: cannot subscribe to %s\n", a->opt.sensor_channel);
        *reason = "lcm-error";
        return 1;
    }
    (void)lcm_subscription_set_queue_capacity(sub, 256);
    lcm_subscription_t *ctl = lcm_subscribe(a->lcm, a->opt.control_channel, on_control_packet, a);
    if (ctl == NULL) {
        fprintf(stderr, "explore-link: cannot subscribe to %s\n", a->opt.control_channel);
        *reason = "lcm-error";
        return 1;
    }
    const int lcm_fd = lcm_get_fileno(a->lcm);
    double last_packet_s = link_device_now_s();
    uint64_t seen_packets = 0;
    *reason = "signal";
    while (!stop_signal && a->fatal == NULL) {
        struct pollfd p[2] = {{lcm_fd, POLLIN, 0}, {a->fd, POLLIN, 0}};
        int r = poll(p, 2, POLL_MS);
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "explore-link: waiting for packets failed: %s\n", strerror(errno));
            *reason = "poll-error";
            return 1;
        }
        if (r > 0 && (p[1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
            if (pump_link(a, 0, NULL) < 0) {
                fprintf(stderr, "explore-link: the link closed (the controller is gone)\n");
                fail(a, 1, "link-closed");
                break;
            }
        }
        if (r > 0 && (p[0].revents & POLLIN) != 0) {
            if (lcm_handle(a->lcm) != 0 && !stop_signal) {
                fprintf(stderr, "explore-link: LCM failed while receiving\n");
                *reason = "lcm-error";
                return 1;
            }
        }
        const double now = link_device_now_s();
        if (a->bridge.intake.stats.packets != seen_packets) {
            seen_packets = a->bridge.intake.stats.packets;
            last_packet_s = now;
        }
        if (a->opt.max_frames != 0 && a->bridge.stats.commands >= a->opt.max_frames) {
            *reason = "max-frames";
            break;
        }
        if (a->opt.exit_after_idle_s > 0.0 && now - last_packet_s >= a->opt.exit_after_idle_s) {
            *reason = "idle";
            break;
        }
    }
    if (a->fatal != NULL) {
        *reason = a->fatal;
        return a->fatal_code;
    }
    (void)lcm_unsubscribe(a->lcm, ctl);
    (void)lcm_unsubscribe(a->lcm, sub);
    return 0;
}

static int run_replay(link_main_t *a, const char **reason)
{
    link_replay_t *r = &a->replay;
    const double start = link_device_now_s();
    uint64_t sent = 0;
    bool limited = false;
    lcm_eventlog_event_t *ev;
    *reason = "replay";
    while (!stop_signal && a->fatal == NULL && (ev = link_replay_next_frame(r)) != NULL) {
        int rc = link_bridge_sensor_packet(&a->bridge, ev->data, (size_t)ev->datalen);
        lcm_eventlog_free_event(ev);
        if (rc != 0) {
            if (!stop_signal) {
                fprintf(stderr, "explore-link: the link closed (the controller is gone)\n");
                fail(a, 1, "link-closed");
            }
            break;
        }
        wait_answer(a);
        sent++;
        a->replay_index++;
        if (a->opt.max_frames != 0 && a->bridge.stats.commands >= a->opt.max_frames) {
            limited = true;
            *reason = "max-frames";
            break;
        }
    }
    const double took = link_device_now_s() - start;
    if (stop_signal) {
        *reason = "signal";
    }
    if (a->fatal != NULL) {
        *reason = a->fatal;
    }
    printf("explore-link: replay: %" PRIu64 " of %" PRIu64 " frames sent in %.2f s (%.0f frames/s)"
           ", %" PRIu64 " commands compared, %" PRIu64 " without a recorded one, %" PRIu64
           " watchdog stops\n",
           sent, r->frames, took, took > 0.0 ? (double)sent / took : 0.0, a->replay_compared,
           a->replay_unrecorded, a->replay_watchdog);
    if (a->replay_differing > 0) {
        const link_replay_diff_t *d = &a->replay_first;
        printf("explore-link: replay: first difference at frame %" PRIu64 " (seq %" PRId64
               "): %s recorded %s, replayed %s\n",
               a->replay_first_index + 1u, a->replay_first_seq, d->field, d->recorded,
               d->replayed);
        printf("explore-link: replay: %" PRIu64 " frames, %" PRIu64 " commands differ\n", sent,
               a->replay_differing);
        return 1;
    }
    if (sent < r->frames) {
        printf("explore-link: replay: stopped after %" PRIu64 " of %" PRIu64 " frames, no "
               "difference so far\n", sent, r->frames);
        return a->fatal != NULL ? a->fatal_code : ((stop_signal || limited) ? 0 : 1);
    }
    if (a->bridge.stats.no_answer > 0) {
        printf("explore-link: replay: %" PRIu64 " frames, %" PRIu64 " without an answer\n", sent,
               a->bridge.stats.no_answer);
        return 1;
    }
    printf("explore-link: replay: %" PRIu64 " frames, all commands identical\n", sent);
    return a->fatal != NULL ? a->fatal_code : 0;
}

/* ---- main ------------------------------------------------------------------------------- */

static int open_link(link_main_t *a)
{
    if (a->opt.tty.device != NULL) {
        return link_device_open_tty("explore-link", a->opt.tty.device, a->opt.tty.baud);
    }
    return link_device_connect("explore-link", &a->opt.socket, a->opt.connect_timeout_s,
                               &stop_signal);
}

static int finish(link_main_t *a, const char *reason, int code)
{
    if (a->costs != NULL) {
        if (fclose(a->costs) != 0) {
            fprintf(stderr, "explore-link: writing %s failed: %s\n", a->opt.costs, strerror(errno));
            code = code == 0 ? 1 : code;
        }
        a->costs = NULL;
    }
    static char line[4096];
    link_bridge_format_stats(&a->bridge, line, sizeof line);
    printf("explore-link: exit reason=%s %s costs_lines=%" PRIu64 "\n", reason, line,
           a->costs_lines);
    fflush(stdout);
    if (a->lcm != NULL) {
        lcm_destroy(a->lcm);
        a->lcm = NULL;
    }
    if (a->opt.replay != NULL) {
        link_replay_close(&a->replay);
    }
    if (a->fd >= 0) {
        close(a->fd);
        a->fd = -1;
    }
    return code;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    link_main_t *a = &link_main;
    memset(a, 0, sizeof *a);
    a->fd = -1;
    a->opt = parse_options(argc, argv);

    options_catch_signals(on_signal, true);

    link_bridge_def_t def = link_bridge_default_def();
    def.sensor_channel = a->opt.sensor_channel;
    def.explorer = a->opt.explorer;
    if (a->opt.quiet) {
        def.reject_log_limit = 0;
    }
    link_bridge_io_t io = {a, io_write, io_publish_cmd, io_publish_status, io_cmd_cost};
    link_bridge_init(&a->bridge, &def, &io);

    if (a->opt.replay != NULL) {
        if (link_replay_open("explore-link", a->opt.replay, a->opt.sensor_channel,
                             a->opt.cmd_channel, &a->replay) != 0) {
            return 2;
        }
    }
    if (a->opt.costs != NULL) {
        a->costs = fopen(a->opt.costs, "w");
        if (a->costs == NULL) {
            fprintf(stderr, "explore-link: cannot write --costs %s: %s\n", a->opt.costs,
                    strerror(errno));
            return finish(a, "costs-file", 1);
        }
        static char costs_buf[1 << 16];
        setvbuf(a->costs, costs_buf, _IOFBF, sizeof costs_buf);
        fprintf(a->costs, "seq,state,result,work,step_ticks\n");
    }
    if (a->opt.replay == NULL) {
        a->lcm = lcm_create(a->opt.lcm_url);
        if (a->lcm == NULL) {
            fprintf(stderr, "explore-link: cannot join LCM at '%s' (for udpm on loopback: ip "
                            "route add 224.0.0.0/4 dev lo)\n",
                    a->opt.lcm_url != NULL ? a->opt.lcm_url : "(LCM default)");
            return finish(a, "lcm-error", 1);
        }
    }

    a->fd = open_link(a);
    if (a->fd < 0) {
        return finish(a, stop_signal ? "signal" : "link-error", stop_signal ? 0 : 1);
    }
    int rc = run_session(a);
    if (rc != 0 || stop_signal) {
        return finish(a, rc == 2 ? "config-refused" : (stop_signal ? "signal" : "session"), rc);
    }
    char name[LINK_DEVICE_PATH_MAX + 8];
    const explorer_def_t *d = &a->opt.explorer;
    printf("explore-link: ready link=%s cpu=%s clock_hz=%" PRIu32 " state_bytes=%" PRIu32
           " watchdog_ms=%" PRIu32 " reply_timeout_ms=%" PRIu32 " %s%s sensor=%s cmd=%s status=%s"
           " mode=%s odom=%" PRId32 "pm+%" PRId32 "mm,%" PRId32 "pm+%" PRId32 "bam/m+%" PRId32
           "bam\n",
           link_name(&a->opt, name, sizeof name), link_bridge_cpu_name(a->bridge.hello.cpu),
           a->bridge.hello.clock_hz, a->bridge.hello.state_bytes, a->bridge.hello.watchdog_ms,
           a->opt.reply_timeout_ms, a->opt.replay != NULL ? "replay=" : "url=",
           a->opt.replay != NULL ? a->opt.replay
                                 : (a->opt.lcm_url != NULL ? a->opt.lcm_url : "(default)"),
           a->opt.sensor_channel, a->opt.cmd_channel, a->opt.status_channel,
           options_mode_name(d->mode), d->odom.trans_permille, d->odom.trans_mm,
           d->odom.rot_permille, d->odom.rot_bam_per_m, d->odom.rot_bam);

    const char *reason = "signal";
    rc = a->opt.replay != NULL ? run_replay(a, &reason) : run_lcm(a, &reason);
    return finish(a, reason, rc);
}
