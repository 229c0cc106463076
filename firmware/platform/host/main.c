/*
 * main.c — explore-firmware: the exploration core as an LCM process on a host (docs/DESIGN.md,
 * Parts).
 *
 * Parses the command line, runs the bridge until a signal, --max-frames or --exit-after-idle,
 * publishes telemetry (explorer_status_t, relation_set_t, and with every --map-every-th of
 * those one landmark's local_map_t and the place_graph_t) every few frames (lcm_bridge.c)
 * and, while no frame arrives, once a second of wall time, and prints one summary line at exit.
 * While frames arrive, nothing is published on a clock: a lockstep run's messages depend on its
 * frames alone, so the same run gives the same log. Supplies the core's assertion hook.
 *
 * Watchdog (the robot stops safely when its inputs fail): once a frame has been
 * answered, the robot moves on that answer until the next one. If no packet is answered for
 * --watchdog-ms, one stop goes out (lcm_bridge_publish_watchdog_stop) and a line says so; the
 * watchdog re-arms with the next answer. It stays far above a lockstep run's gaps (0.1 to
 * 100 ms), so a lockstep log never holds a watchdog stop.
 *
 * Peer timeout (a dead or stopped simulator ends the firmware too): once a packet has arrived on
 * the sensor channel, if none arrives for --peer-timeout-ms, one more stop goes out, a line on
 * stderr says so, and the process exits with status 3 (reason=peer-timeout in the exit line).
 * Before the first packet it waits for as long as it takes (the simulator may still be loading
 * its world; --exit-after-idle bounds that wait).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "explore/status.h"
#include "lcm_bridge.h"
#include "options.h"

/* Time between status messages while no frame arrives, s. */
#define STATUS_PERIOD_S 1.0
/* Longest single wait for a packet, so signals and deadlines are noticed promptly, ms. */
#define POLL_MS 100
/* Watchdog default and limits, ms; 0 switches it off. */
#define WATCHDOG_DEFAULT_MS 500
#define WATCHDOG_MAX_MS 600000
/* Peer timeout default and limits, ms; 0 switches it off. A lockstep simulator sends a frame
 * at least every --timeout-ms (1 s by default) while it runs. */
#define PEER_TIMEOUT_DEFAULT_MS 5000
#define PEER_TIMEOUT_MAX_MS 600000
/* Exit status when the simulator fell silent (0 clean, 1 LCM failed, 2 bad usage). */
#define EXIT_PEER_TIMEOUT 3
#define STR(x) OPTIONS_STR(x)

static volatile sig_atomic_t stop_signal = 0;

static lcm_bridge_t bridge;

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "explore-firmware: assertion failed: %s (%s:%d)\n", expr, file, line);
    fflush(stderr);
    abort();
}

static void on_signal(int sig)
{
    stop_signal = sig;
}

static double monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void usage(FILE *out)
{
    const lcm_bridge_def_t b = lcm_bridge_default_def();
    fprintf(out,
        "Usage: explore-firmware [OPTIONS]\n"
        "\n"
        "Run the exploration core (Taylor & Kriegman 1993) as an LCM process: answer every\n"
        "explore.sensor_frame_t with an explore.motion_cmd_t for the same seq, publish\n"
        "explore.explorer_status_t, explore.relation_set_t, explore.local_map_t and\n"
        "explore.place_graph_t telemetry. Bad packets are counted and, when their seq is\n"
        "readable, answered with a stop; they are never fatal. When frames stop coming, a\n"
        "watchdog stops the robot.\n"
        "\n"
        "Options:\n"
        "  --lcm-url URL           LCM provider (default: LCM's own default, $LCM_DEFAULT_URL or\n"
        "                          udpm://239.255.76.67:7667?ttl=0)\n"
        "  --sensor-channel NAME   sensor frames in        (default " EXPLORE_CHANNEL_SENSOR ")\n"
        "  --cmd-channel NAME      motion commands out     (default " EXPLORE_CHANNEL_CMD ")\n"
        "  --status-channel NAME   explorer status out     (default " EXPLORE_CHANNEL_STATUS ")\n"
        "  --relations-channel NAME\n"
        "                          relational map out, explore.relation_set_t, with every status\n"
        "                          (default " EXPLORE_CHANNEL_RELATIONS ")\n"
        "  --map-channel NAME      local maps out, explore.local_map_t: one landmark's map per\n"
        "                          publication, the landmarks in turn (default "
        EXPLORE_CHANNEL_MAP ")\n"
        "  --graph-channel NAME    place graph out, explore.place_graph_t, with each local map\n"
        "                          (default " EXPLORE_CHANNEL_GRAPH ")\n"
        "  --control-channel NAME  operator commands in, explore.control_t, each answered in the\n"
        "                          status at once (default " EXPLORE_CHANNEL_CONTROL ")\n"
        "  --control-source NAME   take commands only from this control_t.source; others are\n"
        "                          refused and counted (default explore-ctl)\n"
        "  --snapshot FILE         keep the core's state in FILE (versioned, CRC-checked; written\n"
        "                          whole to FILE.tmp, then renamed) every --snapshot-every frames\n"
        "                          stepped and at exit\n"
        "  --snapshot-every N      frames between snapshots (default 50, at least 1)\n"
        "  --resume FILE           start from the snapshot in FILE (a restart mid-run); one of\n"
        "                          another version, layout or settings, a corrupt or a truncated\n"
        "                          one is refused with its reason and exit status 2\n");
    options_explorer_usage(out);
    fprintf(out,
        "  --status-every N        publish status and relations every N frames stepped (after\n"
        "                          that frame's command) and on every change of state (before\n"
        "                          it) (default 10; 0: only on changes, once a second while no\n"
        "                          frame arrives, and at exit)\n"
        "  --map-every N           send a local map and the place graph with every Nth of those\n"
        "                          publications (default %" PRIu32 "; 0: only once a second while\n"
        "                          no frame arrives, and at exit)\n"
        "  --watchdog-ms MS        after a frame, if none is answered for MS ms publish one stop\n"
        "                          (v = 0, omega = 0, seq of the last frame) and print\n"
        "                          'explore-firmware: watchdog: ...'; re-armed by the next frame\n"
        "                          (default " STR(WATCHDOG_DEFAULT_MS) ", 0: off, at most "
        STR(WATCHDOG_MAX_MS) ")\n"
        "  --peer-timeout-ms MS    once a packet has arrived on the sensor channel, if none comes\n"
        "                          for MS ms: publish a stop, print 'explore-firmware: peer\n"
        "                          timeout: ...' on stderr and exit with status 3 (default "
        STR(PEER_TIMEOUT_DEFAULT_MS) ",\n"
        "                          0: never, at most " STR(PEER_TIMEOUT_MAX_MS) ")\n"
        "  --max-frames N          exit after answering N frames (default 0: no limit)\n"
        "  --exit-after-idle S     exit when no packet arrived for S seconds (default 0: never)\n"
        "  --quiet                 no start-up line, no reports of refused packets (the exit and\n"
        "                          watchdog lines are still printed)\n"
        "  -h, --help              this text\n"
        "\n"
        "At exit (SIGINT, SIGTERM, --max-frames, --exit-after-idle, --peer-timeout-ms) one line\n"
        "goes to stdout:\n"
        "  explore-firmware: exit reason=R packets=N frames=N commands=N watchdog=N rejected=N ...\n"
        "(R: signal, max-frames, idle, peer-timeout, lcm-error; commands: answers to packets;\n"
        "watchdog: stops sent by the watchdog and at a peer timeout; it ends with step_ns,\n"
        "finish_ns and handler_ns, the wall time spent in the core's step up to its command\n"
        "(explorer_step_command), in the rest of it after the command (explorer_step_finish)\n"
        "and in handling sensor packets).\n"
        "Exit status: 0 on a clean end, 1 if LCM fails, 2 on bad usage (also a setting the core\n"
        "refuses), 3 when the simulator fell silent (--peer-timeout-ms).\n",
        b.map_every);
}

typedef struct options {
    lcm_bridge_def_t bridge;
    const char *snapshot;
    const char *resume;
    unsigned long long snapshot_every;
    unsigned long long max_frames;
    uint32_t watchdog_ms;
    uint32_t peer_timeout_ms;
    double exit_after_idle_s;
    int quiet;
} options_t;

static options_t parse_options(int argc, char **argv)
{
    options_t o;
    memset(&o, 0, sizeof o);
    o.bridge = lcm_bridge_default_def();
    o.watchdog_ms = WATCHDOG_DEFAULT_MS;
    o.peer_timeout_ms = PEER_TIMEOUT_DEFAULT_MS;
    o.snapshot_every = 50;
    options_explorer_t ex = options_explorer_default();
    options_parser_t p = options_parser("explore-firmware", argc, argv);
    for (p.i = 1; p.i < argc; ++p.i) {
        const char *v;
        if (strcmp(argv[p.i], "-h") == 0 || strcmp(argv[p.i], "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(argv[p.i], "--quiet") == 0) {
            o.quiet = 1;
        } else if (options_explorer_arg(&p, &ex)) {
            continue;
        } else if ((v = options_value(&p, "--lcm-url")) != NULL) {
            o.bridge.lcm_url = v;
        } else if ((v = options_value(&p, "--sensor-channel")) != NULL) {
            o.bridge.sensor_channel = options_name(&p, "--sensor-channel", v);
        } else if ((v = options_value(&p, "--cmd-channel")) != NULL) {
            o.bridge.cmd_channel = options_name(&p, "--cmd-channel", v);
        } else if ((v = options_value(&p, "--status-channel")) != NULL) {
            o.bridge.status_channel = options_name(&p, "--status-channel", v);
        } else if ((v = options_value(&p, "--relations-channel")) != NULL) {
            o.bridge.relations_channel = options_name(&p, "--relations-channel", v);
        } else if ((v = options_value(&p, "--map-channel")) != NULL) {
            o.bridge.map_channel = options_name(&p, "--map-channel", v);
        } else if ((v = options_value(&p, "--graph-channel")) != NULL) {
            o.bridge.graph_channel = options_name(&p, "--graph-channel", v);
        } else if ((v = options_value(&p, "--control-channel")) != NULL) {
            o.bridge.control_channel = options_name(&p, "--control-channel", v);
        } else if ((v = options_value(&p, "--control-source")) != NULL) {
            o.bridge.control_source = options_name(&p, "--control-source", v);
        } else if ((v = options_value(&p, "--snapshot")) != NULL) {
            o.snapshot = v;
        } else if ((v = options_value(&p, "--snapshot-every")) != NULL) {
            o.snapshot_every = options_count(&p, "--snapshot-every", v, UINT32_MAX);
            if (o.snapshot_every == 0) {
                fprintf(stderr, "explore-firmware: --snapshot-every must be at least 1\n");
                exit(2);
            }
        } else if ((v = options_value(&p, "--resume")) != NULL) {
            o.resume = v;
        } else if ((v = options_value(&p, "--watchdog-ms")) != NULL) {
            o.watchdog_ms =
                (uint32_t)options_setting(&p, "--watchdog-ms", v, 0, WATCHDOG_MAX_MS, "ms");
        } else if ((v = options_value(&p, "--peer-timeout-ms")) != NULL) {
            o.peer_timeout_ms = (uint32_t)options_setting(&p, "--peer-timeout-ms", v, 0,
                                                          PEER_TIMEOUT_MAX_MS, "ms");
        } else if ((v = options_value(&p, "--status-every")) != NULL) {
            o.bridge.status_every_frames =
                (uint32_t)options_count(&p, "--status-every", v, UINT32_MAX);
        } else if ((v = options_value(&p, "--map-every")) != NULL) {
            o.bridge.map_every = (uint32_t)options_count(&p, "--map-every", v, UINT32_MAX);
        } else if ((v = options_value(&p, "--max-frames")) != NULL) {
            o.max_frames = options_count(&p, "--max-frames", v, UINT64_MAX);
        } else if ((v = options_value(&p, "--exit-after-idle")) != NULL) {
            o.exit_after_idle_s = options_seconds(&p, "--exit-after-idle", v);
        } else {
            options_unknown(&p);
        }
    }
    options_explorer_finish(&p, &ex);
    o.bridge.explorer = ex.def;
    if (o.quiet) {
        o.bridge.reject_log_limit = 0;
    }
    return o;
}

static uint8_t snapshot_buf[EXPLORER_SNAPSHOT_BYTES];

/* The core's state into `path`, whole or not at all: written to path.tmp, then renamed. */
static int save_snapshot(const char *path)
{
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp ||
        explorer_snapshot_save(&bridge.explorer, snapshot_buf, sizeof snapshot_buf) != EXPLORE_OK) {
        return -1;
    }
    FILE *f = fopen(tmp, "wb");
    if (f == NULL) {
        return -1;
    }
    const size_t n = fwrite(snapshot_buf, 1, sizeof snapshot_buf, f);
    const int closed = fclose(f);
    if (n != sizeof snapshot_buf || closed != 0 || rename(tmp, path) != 0) {
        (void)remove(tmp);
        return -1;
    }
    return 0;
}

/* Start from the snapshot in `path`: 0, or a message and -1 (nothing loaded). */
static int load_snapshot(const char *path, const explorer_def_t *def)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "explore-firmware: --resume %s: cannot open it: %s\n", path, strerror(errno));
        return -1;
    }
    static uint8_t buf[EXPLORER_SNAPSHOT_BYTES + 1u];
    const size_t n = fread(buf, 1, sizeof buf, f);
    (void)fclose(f);
    explorer_snapshot_error_t why = EXPLORER_SNAPSHOT_OK;
    if (explorer_snapshot_load(&bridge.explorer, def, buf, (uint32_t)n, &why) != EXPLORE_OK) {
        fprintf(stderr, "explore-firmware: --resume %s: snapshot refused: %s (%zu bytes; a snapshot of this "
                        "build has %u, format version %u); nothing was loaded\n",
                path, explorer_snapshot_error_name(why), n, (unsigned)EXPLORER_SNAPSHOT_BYTES,
                (unsigned)EXPLORER_SNAPSHOT_VERSION);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    options_t opt = parse_options(argc, argv);

    options_catch_signals(on_signal, false);

    int init = lcm_bridge_init(&bridge, &opt.bridge);
    if (init != 0) {
        return init == -2 ? 2 : 1; /* -2: the core refused the settings (a usage error) */
    }
    if (opt.resume != NULL) {
        if (load_snapshot(opt.resume, &opt.bridge.explorer) != 0) {
            lcm_bridge_close(&bridge);
            return 2;
        }
        const explorer_counters_t *c = explorer_counters(&bridge.explorer);
        printf("explore-firmware: resumed from %s: %" PRIu32 " frames stepped, %" PRIu32 " landmarks\n",
               opt.resume, c->frames, explorer_landmark_count(&bridge.explorer));
    }
    uint64_t snapshot_frames = 0;
    if (!opt.quiet) {
        printf("explore-firmware: ready url=%s sensor=%s cmd=%s status=%s relations=%s map=%s "
               "graph=%s mode=%s watchdog_ms=%" PRIu32 " peer_timeout_ms=%" PRIu32 " odom=%" PRId32
               "pm+%" PRId32 "mm,%" PRId32 "pm+%" PRId32 "bam/m+%" PRId32 "bam\n",
               opt.bridge.lcm_url != NULL ? opt.bridge.lcm_url : "(default)",
               opt.bridge.sensor_channel, opt.bridge.cmd_channel, opt.bridge.status_channel,
               opt.bridge.relations_channel, opt.bridge.map_channel, opt.bridge.graph_channel,
               options_mode_name(opt.bridge.explorer.mode), opt.watchdog_ms, opt.peer_timeout_ms,
               opt.bridge.explorer.odom.trans_permille,
               opt.bridge.explorer.odom.trans_mm, opt.bridge.explorer.odom.rot_permille,
               opt.bridge.explorer.odom.rot_bam_per_m, opt.bridge.explorer.odom.rot_bam);
    }
    (void)lcm_bridge_publish_telemetry(&bridge);

    const char *reason = "signal";
    int exit_code = 0;
    const double watchdog_s = (double)opt.watchdog_ms / 1000.0;
    const double peer_timeout_s = (double)opt.peer_timeout_ms / 1000.0;
    double now = monotonic_s();
    double last_packet_s = now;
    double last_status_s = now;
    double last_answer_s = now;
    uint64_t seen_packets = 0;
    uint64_t seen_commands = 0;
    bool watchdog_armed = false;
    while (!stop_signal) {
        /* Wait no longer than the watchdog's deadline, so it fires on time (not up to a whole
         * POLL_MS late). */
        int wait_ms = POLL_MS;
        if (watchdog_armed) {
            double left_ms = ceil((last_answer_s + watchdog_s - monotonic_s()) * 1000.0);
            wait_ms = left_ms <= 0.0 ? 0 : (left_ms < (double)POLL_MS ? (int)left_ms : POLL_MS);
        }
        int rc = lcm_bridge_handle(&bridge, wait_ms);
        if (rc < 0 && !stop_signal && errno != EINTR) {
            fprintf(stderr, "explore-firmware: LCM failed while waiting for packets\n");
            reason = "lcm-error";
            exit_code = 1;
            break;
        }
        now = monotonic_s();
        if (opt.snapshot != NULL && bridge.stats.frames - snapshot_frames >= opt.snapshot_every) {
            snapshot_frames = bridge.stats.frames;
            if (save_snapshot(opt.snapshot) != 0) {
                fprintf(stderr, "explore-firmware: snapshot to %s failed: %s\n", opt.snapshot, strerror(errno));
            }
        }
        if (bridge.intake.stats.packets != seen_packets) {
            seen_packets = bridge.intake.stats.packets;
            last_packet_s = now;
        }
        if (bridge.stats.commands != seen_commands) {
            /* A packet was answered: the robot acts on a fresh command. Armed once a frame has
             * been stepped (before that the robot was never told to move). */
            seen_commands = bridge.stats.commands;
            last_answer_s = now;
            watchdog_armed = opt.watchdog_ms != 0 && bridge.stats.frames > 0;
        }
        if (watchdog_armed && now - last_answer_s >= watchdog_s) {
            watchdog_armed = false; /* one stop per silence; the next answer re-arms */
            if (lcm_bridge_publish_watchdog_stop(&bridge) == 0) {
                printf("explore-firmware: watchdog: no frame for %" PRIu32 " ms, robot stopped\n",
                       opt.watchdog_ms);
            } else {
                fprintf(stderr, "explore-firmware: watchdog: no frame for %" PRIu32
                                " ms, and the stop could not be sent\n",
                        opt.watchdog_ms);
            }
        }
        if (now - last_packet_s >= STATUS_PERIOD_S && now - last_status_s >= STATUS_PERIOD_S) {
            (void)lcm_bridge_publish_telemetry(&bridge);
            last_status_s = now;
        }
        if (opt.peer_timeout_ms != 0 && seen_packets > 0 && now - last_packet_s >= peer_timeout_s) {
            /* the simulator spoke and then fell silent: it is gone (killed, stopped, crashed) */
            const bool stopped = lcm_bridge_publish_watchdog_stop(&bridge) == 0;
            fprintf(stderr, "explore-firmware: peer timeout: no packet on %s for %" PRIu32
                            " ms, the simulator is gone; %s, exiting with status %d\n",
                    opt.bridge.sensor_channel, opt.peer_timeout_ms,
                    stopped ? "robot stopped" : "no stop sent (no frame was stepped, or LCM failed)",
                    EXIT_PEER_TIMEOUT);
            fflush(stderr);
            reason = "peer-timeout";
            exit_code = EXIT_PEER_TIMEOUT;
            break;
        }
        if (opt.max_frames != 0 && bridge.stats.commands >= opt.max_frames) {
            reason = "max-frames";
            break;
        }
        if (opt.exit_after_idle_s > 0.0 && now - last_packet_s >= opt.exit_after_idle_s) {
            reason = "idle";
            break;
        }
    }

    (void)lcm_bridge_publish_telemetry(&bridge);
    if (opt.snapshot != NULL && save_snapshot(opt.snapshot) != 0) {
        fprintf(stderr, "explore-firmware: snapshot to %s failed at exit: %s\n", opt.snapshot, strerror(errno));
    }
    char line[1024];
    lcm_bridge_format_stats(&bridge, line, sizeof line);
    printf("explore-firmware: exit reason=%s %s\n", reason, line);
    lcm_bridge_close(&bridge);
    return exit_code;
}
