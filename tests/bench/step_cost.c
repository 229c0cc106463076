/*
 * step_cost.c — explorer_step frame by frame over a recorded run, for per-step instruction
 * counts (tests/bench/step_cost.py runs it under callgrind and reports the figures).
 *
 *     step_cost LOG.lcm [--mode explore|search] [--search ID] [--odom-trans-permille N]
 *               [--odom-trans-mm N] [--odom-rot-permille N] [--odom-rot-bam-per-m N]
 *               [--odom-rot-bam N] [--frames-out FILE] [--quiet]
 *
 * Reads every EXPLORE_SENSOR frame of LOG.lcm in log order, converts it as explore-firmware
 * does (frame_codec_to_core), steps one explorer made from the same definition, and compares
 * each answer with the first EXPLORE_CMD recorded for its seq (v, ω and state, exactly, as
 * explore-replay does): the core is deterministic, so when the log was recorded by this build
 * every step here is the step of the run. Under callgrind (--collect-atstart=no) collection is
 * on inside explorer_step only, and one dump follows every step, named
 * "step seq=N work=W state=S" (W: the explorer_step_work bits), so each dump's total is that
 * step's instruction count. Without valgrind the requests do nothing. --frames-out writes the
 * frames and this build's answers for step_cost_target, which steps them on the emulated
 * controller (step_frames.h).
 *
 * Prints one line: frames stepped, refused, commands compared and the first difference.
 * Exit status: 0 every recorded command reproduced, 1 a difference or a failure, 2 bad usage.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <valgrind/callgrind.h>

#include "explore/explorer.h"
#include "explore_channels.h"
#include "explore_motion_cmd_t.h"
#include "explore_sensor_frame_t.h"
#include "frame_codec.h"
#include "step_frames.h"

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "step_cost: core assertion failed: %s at %s:%d\n", expr, file, line);
    abort();
}

static explorer_t ex;

/* The first command recorded for each seq (seq is the frame's index in a lockstep run). */
typedef struct recorded {
    int64_t seq;
    double v_m_s;
    double omega_rad_s;
    int8_t state;
} recorded_t;

#define MAX_FRAMES 200000u

static recorded_t rec[MAX_FRAMES];
static uint32_t rec_count;

static void usage(FILE *to)
{
    fputs("usage: step_cost LOG.lcm [--mode explore|search] [--search ID] [--odom-trans-permille N]\n"
          "                 [--odom-trans-mm N] [--odom-rot-permille N] [--odom-rot-bam-per-m N]\n"
          "                 [--odom-rot-bam N] [--frames-out FILE] [--quiet]\n",
          to);
}

/* --frames-out: the frames in core units and the commands this build answered, for
 * step_cost_target (the same steps on the emulated controller). Little-endian 32-bit words:
 * a header of STEP_FRAMES_HEADER_WORDS (magic, version, frames, mode, search target, the five
 * odometry bounds, the beam and observation capacities), then per frame STEP_FRAMES_RECORD_WORDS:
 * seq, utime low and high, dx, dy, dθ, range_count, range_max_mm, bumper, obs_count, the
 * EXPLORE_MAX_RANGE_BEAMS ranges, EXPLORE_MAX_OBSERVATIONS × (id, range, range bound, bearing,
 * bearing bound, heading, heading bound), and the command: v, ω, state. */

static void put_word(FILE *f, int64_t v)
{
    const uint32_t w = (uint32_t)v;
    const uint8_t b[4] = {(uint8_t)w, (uint8_t)(w >> 8), (uint8_t)(w >> 16), (uint8_t)(w >> 24)};
    fwrite(b, 1, sizeof b, f);
}

static void put_header(FILE *f, const explorer_def_t *def, uint32_t frames)
{
    const int64_t h[STEP_FRAMES_HEADER_WORDS] = {
        STEP_FRAMES_MAGIC, STEP_FRAMES_VERSION, frames, def->mode, def->search_target,
        def->odom.trans_permille, def->odom.trans_mm, def->odom.rot_permille, def->odom.rot_bam_per_m,
        def->odom.rot_bam, EXPLORE_MAX_RANGE_BEAMS, EXPLORE_MAX_OBSERVATIONS};
    for (uint32_t k = 0; k < STEP_FRAMES_HEADER_WORDS; ++k) {
        put_word(f, h[k]);
    }
}

static void put_frame(FILE *f, const sensor_frame_t *fr, const motion_cmd_t *cmd)
{
    put_word(f, fr->seq);
    put_word(f, (int64_t)((uint64_t)fr->utime & 0xFFFFFFFFu));
    put_word(f, (int64_t)((uint64_t)fr->utime >> 32));
    put_word(f, fr->odom_dx_mm);
    put_word(f, fr->odom_dy_mm);
    put_word(f, fr->odom_dtheta_bam);
    put_word(f, fr->range_count);
    put_word(f, fr->range_max_mm);
    put_word(f, fr->bumper ? 1 : 0);
    put_word(f, fr->obs_count);
    for (uint32_t k = 0; k < EXPLORE_MAX_RANGE_BEAMS; ++k) {
        put_word(f, fr->range_mm[k]);
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_OBSERVATIONS; ++k) {
        const landmark_obs_t *o = &fr->obs[k];
        put_word(f, o->id);
        put_word(f, o->range_mm);
        put_word(f, o->range_bound_mm);
        put_word(f, o->bearing_bam);
        put_word(f, o->bearing_bound_bam);
        put_word(f, o->heading_bam);
        put_word(f, o->heading_bound_bam);
    }
    put_word(f, cmd->v_mm_s);
    put_word(f, cmd->omega_bam_s);
    put_word(f, cmd->state);
}

static int32_t number(const char *name, const char *v)
{
    char *end = NULL;
    long n = strtol(v, &end, 10);
    if (end == v || *end != '\0' || n < INT32_MIN || n > INT32_MAX) {
        fprintf(stderr, "step_cost: bad value '%s' for %s\n", v, name);
        exit(2);
    }
    return (int32_t)n;
}

/* Read the commands of the log, indexed by seq. */
static bool load_commands(const char *path)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (log == NULL) {
        return false;
    }
    for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log)) != NULL; lcm_eventlog_free_event(ev)) {
        if (strcmp(ev->channel, EXPLORE_CHANNEL_CMD) != 0) {
            continue;
        }
        explore_motion_cmd_t c;
        if (explore_motion_cmd_t_decode(ev->data, 0, (int)ev->datalen, &c) < 0) {
            continue;
        }
        if (c.seq >= 0 && (uint64_t)c.seq < MAX_FRAMES && rec[c.seq].seq == 0) {
            rec[c.seq].seq = c.seq == 0 ? -1 : c.seq; /* 0 marks "none recorded" */
            rec[c.seq].v_m_s = c.v_m_s;
            rec[c.seq].omega_rad_s = c.omega_rad_s;
            rec[c.seq].state = c.state;
            rec_count++;
        }
        explore_motion_cmd_t_decode_cleanup(&c);
    }
    lcm_eventlog_destroy(log);
    return true;
}

int main(int argc, char **argv)
{
    explorer_def_t def = explorer_default_def();
    const char *path = NULL;
    const char *frames_out = NULL;
    bool quiet = false;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = true;
            continue;
        } else if (a[0] != '-') {
            path = a;
            continue;
        }
        if (v == NULL) {
            fprintf(stderr, "step_cost: %s needs a value\n", a);
            return 2;
        }
        ++i;
        if (strcmp(a, "--mode") == 0) {
            if (strcmp(v, "explore") == 0) {
                def.mode = EXPLORER_MODE_EXPLORE;
            } else if (strcmp(v, "search") == 0) {
                def.mode = EXPLORER_MODE_SEARCH;
            } else {
                fprintf(stderr, "step_cost: bad mode '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--search") == 0) {
            def.mode = EXPLORER_MODE_SEARCH;
            def.search_target = (uint16_t)number(a, v);
        } else if (strcmp(a, "--odom-trans-permille") == 0) {
            def.odom.trans_permille = number(a, v);
        } else if (strcmp(a, "--odom-trans-mm") == 0) {
            def.odom.trans_mm = number(a, v);
        } else if (strcmp(a, "--odom-rot-permille") == 0) {
            def.odom.rot_permille = number(a, v);
        } else if (strcmp(a, "--odom-rot-bam-per-m") == 0) {
            def.odom.rot_bam_per_m = number(a, v);
        } else if (strcmp(a, "--odom-rot-bam") == 0) {
            def.odom.rot_bam = number(a, v);
        } else if (strcmp(a, "--frames-out") == 0) {
            frames_out = v;
        } else {
            fprintf(stderr, "step_cost: unknown option %s\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (path == NULL) {
        usage(stderr);
        return 2;
    }
    if (explorer_init(&ex, &def) != EXPLORE_OK) {
        fprintf(stderr, "step_cost: the explorer refused the definition\n");
        return 2;
    }
    if (!load_commands(path)) {
        fprintf(stderr, "step_cost: cannot read %s\n", path);
        return 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (log == NULL) {
        fprintf(stderr, "step_cost: cannot read %s\n", path);
        return 2;
    }
    FILE *out_frames = NULL;
    if (frames_out != NULL) {
        out_frames = fopen(frames_out, "wb");
        if (out_frames == NULL) {
            fprintf(stderr, "step_cost: cannot write %s\n", frames_out);
            return 2;
        }
        put_header(out_frames, &def, 0u); /* the count is written at the end */
    }
    uint32_t written = 0;
    uint32_t stepped = 0, refused = 0, compared = 0, differ = 0;
    int64_t first_diff = -1;
    for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log)) != NULL; lcm_eventlog_free_event(ev)) {
        if (strcmp(ev->channel, EXPLORE_CHANNEL_SENSOR) != 0) {
            continue;
        }
        explore_sensor_frame_t wire;
        if (explore_sensor_frame_t_decode(ev->data, 0, (int)ev->datalen, &wire) < 0) {
            refused++;
            continue;
        }
        sensor_frame_t frame;
        const frame_codec_result_t r = frame_codec_to_core(&wire, &frame);
        explore_sensor_frame_t_decode_cleanup(&wire);
        if (r != FRAME_CODEC_OK) {
            refused++;
            continue;
        }
        motion_cmd_t out;
        CALLGRIND_TOGGLE_COLLECT;
        const explore_status_t st = explorer_step(&ex, &frame, &out);
        CALLGRIND_TOGGLE_COLLECT;
        char label[96];
        snprintf(label, sizeof label, "step seq=%lu work=%lu state=%u", (unsigned long)frame.seq,
                 (unsigned long)explorer_step_work(&ex), (unsigned)out.state);
        CALLGRIND_DUMP_STATS_AT(label);
        if (out_frames != NULL) {
            put_frame(out_frames, &frame, &out);
            written++;
        }
        if (st != EXPLORE_OK) {
            refused++;
            continue;
        }
        stepped++;
        if (frame.seq >= MAX_FRAMES || rec[frame.seq].seq == 0) {
            continue;
        }
        explore_motion_cmd_t cmd;
        frame_codec_cmd_to_wire(&out, frame.utime, &cmd);
        const recorded_t *want = &rec[frame.seq];
        compared++;
        if (cmd.v_m_s != want->v_m_s || cmd.omega_rad_s != want->omega_rad_s || cmd.state != want->state) {
            if (differ++ == 0u) {
                first_diff = (int64_t)frame.seq;
            }
        }
    }
    lcm_eventlog_destroy(log);
    if (out_frames != NULL) {
        rewind(out_frames);
        put_header(out_frames, &def, written);
        if (fclose(out_frames) != 0) {
            fprintf(stderr, "step_cost: cannot write %s\n", frames_out);
            return 2;
        }
    }
    if (!quiet || differ > 0u) {
        printf("step_cost: %lu frames stepped, %lu refused, %lu commands compared, %lu differ", (unsigned long)stepped,
               (unsigned long)refused, (unsigned long)compared, (unsigned long)differ);
        if (differ > 0u) {
            printf(" (first at seq %lld)", (long long)first_diff);
        }
        printf("\n");
    }
    return differ > 0u || stepped == 0u ? 1 : 0;
}
