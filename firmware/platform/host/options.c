/*
 * options.c — the command-line options shared by explore-firmware and explore-link (see
 * options.h): one place for the explorer's settings, their ranges and the messages a bad value
 * gets, so that both programs accept exactly the same command lines for them.
 */
#define _POSIX_C_SOURCE 200809L /* sigaction */

#include "options.h"

#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "explore/config.h"

options_parser_t options_parser(const char *program, int argc, char **argv)
{
    options_parser_t p;
    p.program = program;
    p.argc = argc;
    p.argv = argv;
    p.i = 1;
    return p;
}

const char *options_value(options_parser_t *p, const char *name)
{
    const char *arg = p->argv[p->i];
    size_t len = strlen(name);
    if (strncmp(arg, name, len) != 0) {
        return NULL;
    }
    if (arg[len] == '=') {
        return arg + len + 1;
    }
    if (arg[len] == '\0') {
        if (p->i + 1 >= p->argc) {
            fprintf(stderr, "%s: %s needs a value (see --help)\n", p->program, name);
            exit(2);
        }
        p->i += 1;
        return p->argv[p->i];
    }
    return NULL;
}

void options_bad_value(const options_parser_t *p, const char *name, const char *value)
{
    fprintf(stderr, "%s: bad value '%s' for %s (see --help)\n", p->program, value, name);
    exit(2);
}

void options_unknown(const options_parser_t *p)
{
    fprintf(stderr, "%s: unknown argument '%s' (see --help)\n", p->program, p->argv[p->i]);
    exit(2);
}

const char *options_name(const options_parser_t *p, const char *name, const char *value)
{
    if (*value == '\0') {
        options_bad_value(p, name, value);
    }
    return value;
}

unsigned long long options_count(const options_parser_t *p, const char *name, const char *value,
                                 unsigned long long max)
{
    if (value == NULL || *value == '\0' || *value == '-') {
        options_bad_value(p, name, value != NULL ? value : "");
    }
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(value, &end, 10);
    if (errno != 0 || end == NULL || *end != '\0' || v > max) {
        options_bad_value(p, name, value);
    }
    return v;
}

double options_seconds(const options_parser_t *p, const char *name, const char *value)
{
    if (value == NULL || *value == '\0') {
        options_bad_value(p, name, value != NULL ? value : "");
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(value, &end);
    if (errno != 0 || end == NULL || *end != '\0' || !(v >= 0.0) || v > 1e9) {
        options_bad_value(p, name, value);
    }
    return v;
}

int32_t options_setting(const options_parser_t *p, const char *name, const char *value, long min,
                        long max, const char *unit)
{
    char *end = NULL;
    errno = 0;
    long v = (value != NULL && *value != '\0') ? strtol(value, &end, 10) : 0;
    if (value == NULL || *value == '\0' || errno != 0 || end == NULL || *end != '\0') {
        fprintf(stderr, "%s: bad value '%s' for %s: want a whole number of %s (see --help)\n",
                p->program, value != NULL ? value : "", name, unit);
        exit(2);
    }
    if (v < min || v > max) {
        fprintf(stderr, "%s: %s %ld is out of range: want %ld..%ld %s\n", p->program, name, v, min,
                max, unit);
        exit(2);
    }
    return (int32_t)v;
}

options_explorer_t options_explorer_default(void)
{
    options_explorer_t o;
    memset(&o, 0, sizeof o);
    o.def = explorer_default_def();
    return o;
}

bool options_explorer_arg(options_parser_t *p, options_explorer_t *o)
{
    explorer_def_t *d = &o->def;
    const char *v;
    if ((v = options_value(p, "--robot-radius-mm")) != NULL) {
        d->robot_radius_mm = options_setting(p, "--robot-radius-mm", v,
                                             OPTIONS_ROBOT_RADIUS_MIN_MM,
                                             OPTIONS_ROBOT_RADIUS_MAX_MM, "mm");
    } else if ((v = options_value(p, "--standoff-mm")) != NULL) {
        d->standoff_mm = options_setting(p, "--standoff-mm", v, OPTIONS_STANDOFF_MIN_MM,
                                         OPTIONS_STANDOFF_MAX_MM, "mm");
    } else if ((v = options_value(p, "--cruise-mm-s")) != NULL) {
        d->cruise_mm_s = options_setting(p, "--cruise-mm-s", v, OPTIONS_CRUISE_MIN_MM_S,
                                         OPTIONS_CRUISE_MAX_MM_S, "mm/s");
    } else if ((v = options_value(p, "--odom-trans-permille")) != NULL) {
        d->odom.trans_permille = options_setting(p, "--odom-trans-permille", v, 0,
                                                 EXPLORER_ODOM_PERMILLE_MAX, "per mille");
    } else if ((v = options_value(p, "--odom-trans-mm")) != NULL) {
        d->odom.trans_mm =
            options_setting(p, "--odom-trans-mm", v, 1, EXPLORER_ODOM_TRANS_MM_MAX, "mm");
    } else if ((v = options_value(p, "--odom-rot-permille")) != NULL) {
        d->odom.rot_permille = options_setting(p, "--odom-rot-permille", v, 0,
                                               EXPLORER_ODOM_PERMILLE_MAX, "per mille");
    } else if ((v = options_value(p, "--odom-rot-bam-per-m")) != NULL) {
        d->odom.rot_bam_per_m = options_setting(p, "--odom-rot-bam-per-m", v, 0,
                                                EXPLORER_ODOM_ROT_BAM_PER_M_MAX, "BAM/m");
    } else if ((v = options_value(p, "--odom-rot-bam")) != NULL) {
        d->odom.rot_bam =
            options_setting(p, "--odom-rot-bam", v, 1, EXPLORER_ODOM_ROT_BAM_MAX, "BAM");
    } else if ((v = options_value(p, "--mode")) != NULL) {
        if (strcmp(v, "explore") == 0) {
            d->mode = EXPLORER_MODE_EXPLORE;
        } else if (strcmp(v, "search") == 0) {
            d->mode = EXPLORER_MODE_SEARCH;
        } else if (strcmp(v, "hold") == 0) {
            d->mode = EXPLORER_MODE_HOLD;
        } else {
            options_bad_value(p, "--mode", v);
        }
        o->mode_given = true;
    } else if ((v = options_value(p, "--search")) != NULL) {
        d->search_target = (uint16_t)options_count(p, "--search", v, EXPLORE_MAX_LANDMARK_ID);
        o->search_given = true;
    } else {
        return false;
    }
    return true;
}

void options_explorer_finish(const options_parser_t *p, options_explorer_t *o)
{
    if (o->search_given) {
        if (o->mode_given && o->def.mode != EXPLORER_MODE_SEARCH) {
            fprintf(stderr, "%s: --search needs --mode search (or no --mode)\n", p->program);
            exit(2);
        }
        o->def.mode = EXPLORER_MODE_SEARCH;
    } else if (o->def.mode == EXPLORER_MODE_SEARCH) {
        fprintf(stderr, "%s: --mode search needs --search ID\n", p->program);
        exit(2);
    }
}

void options_explorer_usage(FILE *out)
{
    const explorer_def_t d = explorer_default_def();
    fprintf(out,
        "  --mode MODE             explore | search | hold (default explore)\n"
        "  --search ID             search for landmark ID (implies --mode search)\n"
        "  --robot-radius-mm MM    the robot's radius, " OPTIONS_STR(OPTIONS_ROBOT_RADIUS_MIN_MM)
        ".." OPTIONS_STR(OPTIONS_ROBOT_RADIUS_MAX_MM) " mm (default %" PRId32 ")\n"
        "  --standoff-mm MM        clearance kept from an obstacle's boundary, "
        OPTIONS_STR(OPTIONS_STANDOFF_MIN_MM) ".." OPTIONS_STR(OPTIONS_STANDOFF_MAX_MM) " mm\n"
        "                          (default %" PRId32 ")\n"
        "  --cruise-mm-s MM_S      travelling speed, " OPTIONS_STR(OPTIONS_CRUISE_MIN_MM_S) ".."
        OPTIONS_STR(OPTIONS_CRUISE_MAX_MM_S) " mm/s (default %" PRId32 ")\n"
        "  --odom-trans-permille N odometry bounds (the error one frame's odometry may have; the\n"
        "                          core's pose boxes are sound only within them): translation,\n"
        "                          per distance travelled, 0.." OPTIONS_STR(EXPLORER_ODOM_PERMILLE_MAX)
        " per mille (default %" PRId32 ")\n"
        "  --odom-trans-mm MM      ... translation on top, per frame, 1.."
        OPTIONS_STR(EXPLORER_ODOM_TRANS_MM_MAX) " mm (default %" PRId32 ")\n"
        "  --odom-rot-permille N   ... rotation, per angle turned, 0.."
        OPTIONS_STR(EXPLORER_ODOM_PERMILLE_MAX) " per mille (default %" PRId32 ")\n"
        "  --odom-rot-bam-per-m N  ... rotation, per metre travelled, 0.."
        OPTIONS_STR(EXPLORER_ODOM_ROT_BAM_PER_M_MAX) " BAM/m\n"
        "                          (65536 BAM = one turn; default %" PRId32 ", about 0.0096 rad/m)\n"
        "  --odom-rot-bam N        ... rotation on top, per frame, 1.."
        OPTIONS_STR(EXPLORER_ODOM_ROT_BAM_MAX) " BAM (default %" PRId32 ")\n"
        "                          A frame's dx and dy may each be off by d*trans/1000 + trans-mm,\n"
        "                          its dtheta by |dtheta|*rot/1000 + d*rot-bam-per-m/1000 + rot-bam\n"
        "                          (d = |(dx, dy)| in mm); tools/explore derives them from the\n"
        "                          world's noise block.\n",
        d.robot_radius_mm, d.standoff_mm, d.cruise_mm_s, d.odom.trans_permille, d.odom.trans_mm,
        d.odom.rot_permille, d.odom.rot_bam_per_m, d.odom.rot_bam);
}

void options_catch_signals(void (*on_signal)(int), bool ignore_sigpipe)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: a signal ends the current wait */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (ignore_sigpipe) {
        signal(SIGPIPE, SIG_IGN);
    }
}

const char *options_mode_name(explorer_mode_t mode)
{
    switch (mode) {
    case EXPLORER_MODE_EXPLORE: return "explore";
    case EXPLORER_MODE_SEARCH: return "search";
    case EXPLORER_MODE_HOLD: return "hold";
    }
    return "unknown";
}
