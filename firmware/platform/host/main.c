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

/* Time between status messages while no frame arrives, s. */
#define STATUS_PERIOD_S 1.0
/* Longest single wait for a packet, so signals and deadlines are noticed promptly, ms. */
#define POLL_MS 100
/* Watchdog default and limits, ms; 0 switches it off. */
#define WATCHDOG_DEFAULT_MS 500
#define WATCHDOG_MAX_MS 600000
/* Explorer settings accepted on the command line: the ranges explorer_init accepts. */
#define ROBOT_RADIUS_MIN_MM 50
#define ROBOT_RADIUS_MAX_MM 2000
#define STANDOFF_MIN_MM 50
#define STANDOFF_MAX_MM 2000
#define CRUISE_MIN_MM_S 50
#define CRUISE_MAX_MM_S 3000

/* Two-level stringification, for limits in the --help text. */
#define STR_(x) #x
#define STR(x) STR_(x)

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
    const explorer_def_t d = explorer_default_def();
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
        "  --mode MODE             explore | search | hold (default explore)\n"
        "  --search ID             search for landmark ID (implies --mode search)\n"
        "  --robot-radius-mm MM    the robot's radius, " STR(ROBOT_RADIUS_MIN_MM) ".."
        STR(ROBOT_RADIUS_MAX_MM) " mm (default %" PRId32 ")\n"
        "  --standoff-mm MM        clearance kept from an obstacle's boundary, "
        STR(STANDOFF_MIN_MM) ".." STR(STANDOFF_MAX_MM) " mm\n"
        "                          (default %" PRId32 ")\n"
        "  --cruise-mm-s MM_S      travelling speed, " STR(CRUISE_MIN_MM_S) ".." STR(CRUISE_MAX_MM_S)
        " mm/s (default %" PRId32 ")\n"
        "  --odom-trans-permille N odometry bounds (the error one frame's odometry may have; the\n"
        "                          core's pose boxes are sound only within them): translation,\n"
        "                          per distance travelled, 0.." STR(EXPLORER_ODOM_PERMILLE_MAX)
        " per mille (default %" PRId32 ")\n"
        "  --odom-trans-mm MM      ... translation on top, per frame, 1.." STR(EXPLORER_ODOM_TRANS_MM_MAX)
        " mm (default %" PRId32 ")\n"
        "  --odom-rot-permille N   ... rotation, per angle turned, 0.." STR(EXPLORER_ODOM_PERMILLE_MAX)
        " per mille (default %" PRId32 ")\n"
        "  --odom-rot-bam-per-m N  ... rotation, per metre travelled, 0.."
        STR(EXPLORER_ODOM_ROT_BAM_PER_M_MAX) " BAM/m\n"
        "                          (65536 BAM = one turn; default %" PRId32 ", about 0.0096 rad/m)\n"
        "  --odom-rot-bam N        ... rotation on top, per frame, 1.." STR(EXPLORER_ODOM_ROT_BAM_MAX)
        " BAM (default %" PRId32 ")\n"
        "                          A frame's dx and dy may each be off by d*trans/1000 + trans-mm,\n"
        "                          its dtheta by |dtheta|*rot/1000 + d*rot-bam-per-m/1000 + rot-bam\n"
        "                          (d = |(dx, dy)| in mm); tools/explore derives them from the\n"
        "                          world's noise block.\n"
        "  --status-every N        publish status and relations every N frames stepped and on\n"
        "                          every change of state, before that frame's command (default\n"
        "                          10; 0: only on changes, once a second while no frame arrives,\n"
        "                          and at exit)\n"
        "  --map-every N           send a local map and the place graph with every Nth of those\n"
        "                          publications (default %" PRIu32 "; 0: only once a second while\n"
        "                          no frame arrives, and at exit)\n"
        "  --watchdog-ms MS        after a frame, if none is answered for MS ms publish one stop\n"
        "                          (v = 0, omega = 0, seq of the last frame) and print\n"
        "                          'explore-firmware: watchdog: ...'; re-armed by the next frame\n"
        "                          (default " STR(WATCHDOG_DEFAULT_MS) ", 0: off, at most "
        STR(WATCHDOG_MAX_MS) ")\n"
        "  --max-frames N          exit after answering N frames (default 0: no limit)\n"
        "  --exit-after-idle S     exit when no packet arrived for S seconds (default 0: never)\n"
        "  --quiet                 no start-up line, no reports of refused packets (the exit and\n"
        "                          watchdog lines are still printed)\n"
        "  -h, --help              this text\n"
        "\n"
        "At exit (SIGINT, SIGTERM, --max-frames, --exit-after-idle) one line goes to stdout:\n"
        "  explore-firmware: exit reason=R packets=N frames=N commands=N watchdog=N rejected=N ...\n"
        "(commands: answers to packets; watchdog: stops sent by the watchdog).\n"
        "Exit status: 0 on a clean end, 1 if LCM fails, 2 on bad usage (also a setting the core\n"
        "refuses).\n",
        d.robot_radius_mm, d.standoff_mm, d.cruise_mm_s, d.odom.trans_permille, d.odom.trans_mm,
        d.odom.rot_permille, d.odom.rot_bam_per_m, d.odom.rot_bam, b.map_every);
}

/* Parse a whole non-negative decimal number no larger than `max`. */
static int parse_count(const char *text, unsigned long long max, unsigned long long *out)
{
    if (text == NULL || *text == '\0' || *text == '-') {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (errno != 0 || end == NULL || *end != '\0' || v > max) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_seconds(const char *text, double *out)
{
    if (text == NULL || *text == '\0') {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (errno != 0 || end == NULL || *end != '\0' || !(v >= 0.0) || v > 1e9) {
        return -1;
    }
    *out = v;
    return 0;
}

/* Parse a whole decimal number within [min, max] for option `name`, or exit 2 naming the
 * range and the unit. */
static int32_t parse_setting(const char *name, const char *text, long min, long max,
                             const char *unit)
{
    char *end = NULL;
    errno = 0;
    long v = (text != NULL && *text != '\0') ? strtol(text, &end, 10) : 0;
    if (text == NULL || *text == '\0' || errno != 0 || end == NULL || *end != '\0') {
        fprintf(stderr, "explore-firmware: bad value '%s' for %s: want a whole number of %s "
                        "(see --help)\n", text != NULL ? text : "", name, unit);
        exit(2);
    }
    if (v < min || v > max) {
        fprintf(stderr, "explore-firmware: %s %ld is out of range: want %ld..%ld %s\n", name, v,
                min, max, unit);
        exit(2);
    }
    return (int32_t)v;
}

typedef struct options {
    lcm_bridge_def_t bridge;
    unsigned long long max_frames;
    uint32_t watchdog_ms;
    double exit_after_idle_s;
    int quiet;
    int mode_given;
    int search_given;
} options_t;

/* Take the value of option `name` from "--name VALUE" or "--name=VALUE". */
static const char *option_value(int argc, char **argv, int *i, const char *name)
{
    const char *arg = argv[*i];
    size_t len = strlen(name);
    if (strncmp(arg, name, len) != 0) {
        return NULL;
    }
    if (arg[len] == '=') {
        return arg + len + 1;
    }
    if (arg[len] == '\0') {
        if (*i + 1 >= argc) {
            fprintf(stderr, "explore-firmware: %s needs a value (see --help)\n", name);
            exit(2);
        }
        *i += 1;
        return argv[*i];
    }
    return NULL;
}

static void bad_value(const char *name, const char *value)
{
    fprintf(stderr, "explore-firmware: bad value '%s' for %s (see --help)\n", value, name);
    exit(2);
}

static options_t parse_options(int argc, char **argv)
{
    options_t o;
    memset(&o, 0, sizeof o);
    o.bridge = lcm_bridge_default_def();
    o.watchdog_ms = WATCHDOG_DEFAULT_MS;
    for (int i = 1; i < argc; ++i) {
        const char *v;
        unsigned long long n;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(argv[i], "--quiet") == 0) {
            o.quiet = 1;
        } else if ((v = option_value(argc, argv, &i, "--lcm-url")) != NULL) {
            o.bridge.lcm_url = v;
        } else if ((v = option_value(argc, argv, &i, "--sensor-channel")) != NULL) {
            if (*v == '\0') bad_value("--sensor-channel", v);
            o.bridge.sensor_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--cmd-channel")) != NULL) {
            if (*v == '\0') bad_value("--cmd-channel", v);
            o.bridge.cmd_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--status-channel")) != NULL) {
            if (*v == '\0') bad_value("--status-channel", v);
            o.bridge.status_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--relations-channel")) != NULL) {
            if (*v == '\0') bad_value("--relations-channel", v);
            o.bridge.relations_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--map-channel")) != NULL) {
            if (*v == '\0') bad_value("--map-channel", v);
            o.bridge.map_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--graph-channel")) != NULL) {
            if (*v == '\0') bad_value("--graph-channel", v);
            o.bridge.graph_channel = v;
        } else if ((v = option_value(argc, argv, &i, "--robot-radius-mm")) != NULL) {
            o.bridge.explorer.robot_radius_mm = parse_setting(
                "--robot-radius-mm", v, ROBOT_RADIUS_MIN_MM, ROBOT_RADIUS_MAX_MM, "mm");
        } else if ((v = option_value(argc, argv, &i, "--standoff-mm")) != NULL) {
            o.bridge.explorer.standoff_mm =
                parse_setting("--standoff-mm", v, STANDOFF_MIN_MM, STANDOFF_MAX_MM, "mm");
        } else if ((v = option_value(argc, argv, &i, "--cruise-mm-s")) != NULL) {
            o.bridge.explorer.cruise_mm_s =
                parse_setting("--cruise-mm-s", v, CRUISE_MIN_MM_S, CRUISE_MAX_MM_S, "mm/s");
        } else if ((v = option_value(argc, argv, &i, "--odom-trans-permille")) != NULL) {
            o.bridge.explorer.odom.trans_permille = parse_setting(
                "--odom-trans-permille", v, 0, EXPLORER_ODOM_PERMILLE_MAX, "per mille");
        } else if ((v = option_value(argc, argv, &i, "--odom-trans-mm")) != NULL) {
            o.bridge.explorer.odom.trans_mm =
                parse_setting("--odom-trans-mm", v, 1, EXPLORER_ODOM_TRANS_MM_MAX, "mm");
        } else if ((v = option_value(argc, argv, &i, "--odom-rot-permille")) != NULL) {
            o.bridge.explorer.odom.rot_permille = parse_setting(
                "--odom-rot-permille", v, 0, EXPLORER_ODOM_PERMILLE_MAX, "per mille");
        } else if ((v = option_value(argc, argv, &i, "--odom-rot-bam-per-m")) != NULL) {
            o.bridge.explorer.odom.rot_bam_per_m = parse_setting(
                "--odom-rot-bam-per-m", v, 0, EXPLORER_ODOM_ROT_BAM_PER_M_MAX, "BAM/m");
        } else if ((v = option_value(argc, argv, &i, "--odom-rot-bam")) != NULL) {
            o.bridge.explorer.odom.rot_bam =
                parse_setting("--odom-rot-bam", v, 1, EXPLORER_ODOM_ROT_BAM_MAX, "BAM");
        } else if ((v = option_value(argc, argv, &i, "--watchdog-ms")) != NULL) {
            o.watchdog_ms = (uint32_t)parse_setting("--watchdog-ms", v, 0, WATCHDOG_MAX_MS, "ms");
        } else if ((v = option_value(argc, argv, &i, "--mode")) != NULL) {
            if (strcmp(v, "explore") == 0) {
                o.bridge.explorer.mode = EXPLORER_MODE_EXPLORE;
            } else if (strcmp(v, "search") == 0) {
                o.bridge.explorer.mode = EXPLORER_MODE_SEARCH;
            } else if (strcmp(v, "hold") == 0) {
                o.bridge.explorer.mode = EXPLORER_MODE_HOLD;
            } else {
                bad_value("--mode", v);
            }
            o.mode_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--search")) != NULL) {
            if (parse_count(v, EXPLORE_MAX_LANDMARK_ID, &n) != 0) bad_value("--search", v);
            o.bridge.explorer.search_target = (uint16_t)n;
            o.search_given = 1;
        } else if ((v = option_value(argc, argv, &i, "--status-every")) != NULL) {
            if (parse_count(v, UINT32_MAX, &n) != 0) bad_value("--status-every", v);
            o.bridge.status_every_frames = (uint32_t)n;
        } else if ((v = option_value(argc, argv, &i, "--map-every")) != NULL) {
            if (parse_count(v, UINT32_MAX, &n) != 0) bad_value("--map-every", v);
            o.bridge.map_every = (uint32_t)n;
        } else if ((v = option_value(argc, argv, &i, "--max-frames")) != NULL) {
            if (parse_count(v, UINT64_MAX, &n) != 0) bad_value("--max-frames", v);
            o.max_frames = n;
        } else if ((v = option_value(argc, argv, &i, "--exit-after-idle")) != NULL) {
            if (parse_seconds(v, &o.exit_after_idle_s) != 0) bad_value("--exit-after-idle", v);
        } else {
            fprintf(stderr, "explore-firmware: unknown argument '%s' (see --help)\n", argv[i]);
            exit(2);
        }
    }
    if (o.search_given) {
        if (o.mode_given && o.bridge.explorer.mode != EXPLORER_MODE_SEARCH) {
            fprintf(stderr, "explore-firmware: --search needs --mode search (or no --mode)\n");
            exit(2);
        }
        o.bridge.explorer.mode = EXPLORER_MODE_SEARCH;
    } else if (o.bridge.explorer.mode == EXPLORER_MODE_SEARCH) {
        fprintf(stderr, "explore-firmware: --mode search needs --search ID\n");
        exit(2);
    }
    if (o.quiet) {
        o.bridge.reject_log_limit = 0;
    }
    return o;
}

static const char *mode_name(explorer_mode_t mode)
{
    switch (mode) {
    case EXPLORER_MODE_EXPLORE: return "explore";
    case EXPLORER_MODE_SEARCH: return "search";
    case EXPLORER_MODE_HOLD: return "hold";
    }
    return "unknown";
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    options_t opt = parse_options(argc, argv);

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: a signal ends the current wait */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    int init = lcm_bridge_init(&bridge, &opt.bridge);
    if (init != 0) {
        return init == -2 ? 2 : 1; /* -2: the core refused the settings (a usage error) */
    }
    if (!opt.quiet) {
        printf("explore-firmware: ready url=%s sensor=%s cmd=%s status=%s relations=%s map=%s "
               "graph=%s mode=%s watchdog_ms=%" PRIu32 " odom=%" PRId32 "pm+%" PRId32 "mm,%" PRId32
               "pm+%" PRId32 "bam/m+%" PRId32 "bam\n",
               opt.bridge.lcm_url != NULL ? opt.bridge.lcm_url : "(default)",
               opt.bridge.sensor_channel, opt.bridge.cmd_channel, opt.bridge.status_channel,
               opt.bridge.relations_channel, opt.bridge.map_channel, opt.bridge.graph_channel,
               mode_name(opt.bridge.explorer.mode), opt.watchdog_ms, opt.bridge.explorer.odom.trans_permille,
               opt.bridge.explorer.odom.trans_mm, opt.bridge.explorer.odom.rot_permille,
               opt.bridge.explorer.odom.rot_bam_per_m, opt.bridge.explorer.odom.rot_bam);
    }
    (void)lcm_bridge_publish_telemetry(&bridge);

    const char *reason = "signal";
    int exit_code = 0;
    const double watchdog_s = (double)opt.watchdog_ms / 1000.0;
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
        if (bridge.stats.packets != seen_packets) {
            seen_packets = bridge.stats.packets;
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
    char line[1024];
    lcm_bridge_format_stats(&bridge, line, sizeof line);
    printf("explore-firmware: exit reason=%s %s\n", reason, line);
    lcm_bridge_close(&bridge);
    return exit_code;
}
