/*
 * fuzz_explorer_step.c — explorer_step over arbitrary frame sequences (docs/DESIGN.md,
 * Contracts: explorer_step), with the explorer's invariants checked after every step.
 *
 * The input is a frame stream (frame_stream.h): a definition, then frames in the core's units;
 * every value sensor_frame_t can hold can be written, and the seed corpus holds windows of
 * recorded runs, so the fuzzer starts from real exploration and bends it. After each step:
 *   - the result is EXPLORE_OK or EXPLORE_ERR_BAD_INPUT, exactly as a model of frame.h's
 *     sequence and time rule, written here from its text, says (counts beyond capacity; seq
 *     modulo 2^32 within the window, a duplicate or replay, another sequence, time going
 *     backwards; a gap stepped; three agreeing refused frames starting a new sequence), and
 *     every counter of that rule (frames_rejected by reason, seq_gaps, frames_missed,
 *     seq_resyncs) is the model's; the command answers frame->seq with the explorer's state;
 *   - a refused frame gets a stop and changes nothing else that the views show;
 *   - a stepped frame counts one frame, and obs_rejected, obs_repeated and beams_rejected grow
 *     by exactly the bad, the repeated observations and the bad beams it held; hold mode answers
 *     every frame with a stop;
 *   - the command is within explorer.h's bound: |v| <= max(cruise_mm_s, 100) mm/s,
 *     |ω| <= 10430 BAM/s (1 rad/s);
 *   - no counter ever goes down (explorer, travel, map counters); DONE is final; a visited
 *     landmark stays visited; a search outcome comes with DONE, and only in search mode;
 *   - the views agree with each other and with the capacities: the landmark list (distinct ids,
 *     states and reasons within their enums, inside_of naming a listed landmark), the travel
 *     report, places (their landmark slot, cell count = bits set), edges (their places),
 *     relations (slot pairs in order, boxes not empty), the plan's places, one local map's cells
 *     a step (log-odds within ±64);
 *   - with the header's twin option, a second explorer (its storage filled with garbage before
 *     explorer_init) gets the same frames and must answer every one the same, bit for bit.
 * With the header's wire option every frame is first clamped to what the host bridge can deliver
 * (frame_stream_wire_range); FUZZ_WIRE_ONLY=1 in the environment skips every input without it,
 * so a long run can explore past a bug that needs values beyond the wire's.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "explore/explorer.h"
#include "explore/explorer_views.h"
#include "frame_stream.h"
#include "fuzz_support.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "fuzz: core assertion failed at %s:%d: %s\n", file, line, expr);
    fflush(stderr);
    abort();
}

/* The command's bound (explorer.h, explorer_step): |v| <= max(cruise_mm_s, this) mm/s (the
 * bumper's back-off speed), |ω| <= FUZZ_MAX_OMEGA_BAM_S (1 rad/s). */
#define FUZZ_MIN_SPEED_BOUND_MM_S 100
#define FUZZ_MAX_OMEGA_BAM_S 10430

/* ---- the sequence and time rule of frame.h, as its text says ---------------------------- */

typedef enum rule_verdict {
    RULE_STEP = 0,               /* stepped: the next frame, a gap, the first, or a new sequence */
    RULE_COUNTS,                 /* refused: a count beyond capacity */
    RULE_REPEATED,               /* refused: seq equal or behind within the window */
    RULE_OUT_OF_SEQUENCE,        /* refused: seq farther than the window either way */
    RULE_TIME_BACKWARDS,         /* refused: seq ahead, utime earlier */
} rule_verdict_t;

typedef struct rule {
    bool have;                   /* a frame has been stepped */
    uint32_t s0;                 /* seq of the last frame stepped */
    int64_t t0;                  /* its utime */
    uint32_t run;                /* refused frames in a row that agree as one new sequence */
    uint32_t run_seq;            /* the run's last seq and utime */
    int64_t run_utime;
    explorer_counters_t expect;  /* the rule's counters, as the core must have them */
} rule_t;

/* One frame through the rule: the verdict, the counters updated; *resync when it starts a new
 * sequence, *lost the frames missing before it. */
static rule_verdict_t rule_frame(rule_t *m, const sensor_frame_t *f, bool *resync, uint32_t *lost)
{
    *resync = false;
    *lost = 0;
    rule_verdict_t v = RULE_STEP;
    if (f->range_count > EXPLORE_MAX_RANGE_BEAMS || f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        m->expect.frames_rejected++; /* neither lengthens nor breaks a run */
        return RULE_COUNTS;
    }
    if (m->have) {
        const uint32_t d = f->seq - m->s0;
        if (d == 0u || d > UINT32_MAX - EXPLORE_SEQ_MAX_STEP) {
            v = RULE_REPEATED;
        } else if (d > EXPLORE_SEQ_MAX_STEP) {
            v = RULE_OUT_OF_SEQUENCE;
        } else if (f->utime < m->t0) {
            v = RULE_TIME_BACKWARDS;
        }
    }
    if (v != RULE_STEP) {
        /* one more of a run that agrees (each ahead of the one before within the window, utime
         * not going back; a copy of the run's last frame changes nothing), or a new run */
        const uint32_t d = f->seq - m->run_seq;
        if (m->run > 0u && d == 0u) {
            /* a copy */
        } else {
            m->run = (m->run > 0u && d <= EXPLORE_SEQ_MAX_STEP && f->utime >= m->run_utime) ? m->run + 1u : 1u;
            m->run_seq = f->seq;
            m->run_utime = f->utime;
        }
        if (m->run < EXPLORE_SEQ_RESYNC_FRAMES) {
            m->expect.frames_rejected++;
            m->expect.frames_repeated += v == RULE_REPEATED ? 1u : 0u;
            m->expect.frames_out_of_sequence += v == RULE_OUT_OF_SEQUENCE ? 1u : 0u;
            m->expect.frames_time_backwards += v == RULE_TIME_BACKWARDS ? 1u : 0u;
            return v;
        }
        *resync = true;
        m->expect.seq_resyncs++;
    }
    m->run = 0;
    if (m->have && !*resync) {
        *lost = f->seq - m->s0 - 1u;
        if (*lost > 0u) {
            m->expect.seq_gaps++;
            m->expect.frames_missed += *lost;
        }
    }
    m->have = true;
    m->s0 = f->seq;
    m->t0 = f->utime;
    m->expect.frames++;
    return RULE_STEP;
}

static explorer_t g_ex;
static explorer_t g_twin;

/* What the views show of an explorer: compared before and after each step. */
typedef struct snapshot {
    explorer_state_t state;
    explorer_search_result_t search;
    explorer_counters_t counters;
    explorer_travel_counters_t travel_counters;
    explorer_map_counters_t map_counters;
    explorer_travel_report_t travel;
    uint32_t landmark_count;
    explorer_landmark_report_t landmarks[EXPLORE_MAX_LANDMARKS];
    uint32_t map_count;
    uint32_t place_count;
    uint32_t edge_count;
    uint32_t relation_count;
} snapshot_t;

static void take_snapshot(const explorer_t *ex, snapshot_t *s)
{
    memset(s, 0, sizeof *s);
    s->state = explorer_state(ex);
    s->search = explorer_search_result(ex);
    s->counters = *explorer_counters(ex);
    s->travel_counters = *explorer_travel_counters(ex);
    FUZZ_CHECK(explorer_map_counters(ex, &s->map_counters) == EXPLORE_OK);
    FUZZ_CHECK(explorer_travel(ex, &s->travel) == EXPLORE_OK);
    s->landmark_count = explorer_landmark_count(ex);
    FUZZ_CHECK(s->landmark_count <= EXPLORE_MAX_LANDMARKS);
    for (uint32_t k = 0; k < s->landmark_count; ++k) {
        FUZZ_CHECK(explorer_landmark(ex, k, &s->landmarks[k]) == EXPLORE_OK);
    }
    s->map_count = explorer_map_count(ex);
    s->place_count = explorer_place_count(ex);
    s->edge_count = explorer_edge_count(ex);
    s->relation_count = explorer_relation_count(ex);
}

/* Field by field (the structs have padding, which copies need not keep). */
static bool landmark_equal(const explorer_landmark_report_t *a, const explorer_landmark_report_t *b)
{
    return a->id == b->id && a->state == b->state && a->reason == b->reason &&
           a->inside_of == b->inside_of && a->closest_mm == b->closest_mm &&
           a->travels == b->travels && a->looks == b->looks && a->circuits == b->circuits &&
           a->travel_frames == b->travel_frames;
}

static bool travel_equal(const explorer_travel_report_t *a, const explorer_travel_report_t *b)
{
    return a->mode == b->mode && a->stage == b->stage && a->stage_count == b->stage_count &&
           memcmp(a->landmark_id, b->landmark_id, sizeof a->landmark_id) == 0 &&
           a->waypoint == b->waypoint && a->waypoint_count == b->waypoint_count &&
           a->target_id == b->target_id && a->plan_cost_mm == b->plan_cost_mm;
}

static bool snapshot_equal(const snapshot_t *a, const snapshot_t *b)
{
    if (a->state != b->state || a->search != b->search ||
        memcmp(&a->counters, &b->counters, sizeof a->counters) != 0 ||
        memcmp(&a->travel_counters, &b->travel_counters, sizeof a->travel_counters) != 0 ||
        memcmp(&a->map_counters, &b->map_counters, sizeof a->map_counters) != 0 ||
        !travel_equal(&a->travel, &b->travel) || a->landmark_count != b->landmark_count ||
        a->map_count != b->map_count || a->place_count != b->place_count ||
        a->edge_count != b->edge_count || a->relation_count != b->relation_count) {
        return false;
    }
    for (uint32_t k = 0; k < a->landmark_count; ++k) {
        if (!landmark_equal(&a->landmarks[k], &b->landmarks[k])) {
            return false;
        }
    }
    return true;
}

/* Entry of the landmark list with vision id `id`, or -1. */
static int list_index(const snapshot_t *s, int32_t id)
{
    for (uint32_t k = 0; k < s->landmark_count; ++k) {
        if ((int32_t)s->landmarks[k].id == id) {
            return (int)k;
        }
    }
    return -1;
}

static uint32_t popcount8(uint8_t b)
{
    uint32_t n = 0;
    for (; b != 0u; b = (uint8_t)(b & (b - 1u))) {
        n++;
    }
    return n;
}

/* Everything one snapshot must satisfy on its own, with the views behind it. */
static void check_views(const explorer_t *ex, const snapshot_t *s, const explorer_def_t *def, uint32_t step)
{
    FUZZ_CHECK((uint32_t)s->state <= (uint32_t)EXPLORER_STATE_FAULT);
    FUZZ_CHECK(s->state != EXPLORER_STATE_FAULT);
    FUZZ_CHECK((uint32_t)s->search <= (uint32_t)EXPLORER_SEARCH_ABSENT);
    if (def->mode != EXPLORER_MODE_SEARCH) {
        FUZZ_CHECK(s->search == EXPLORER_SEARCH_NONE);
    }
    if (s->search != EXPLORER_SEARCH_NONE) {
        FUZZ_CHECK(s->state == EXPLORER_STATE_DONE);
    }

    /* the landmark list */
    explorer_landmark_report_t extra;
    FUZZ_CHECK(explorer_landmark(ex, s->landmark_count, &extra) == EXPLORE_ERR_ARG);
    for (uint32_t k = 0; k < s->landmark_count; ++k) {
        const explorer_landmark_report_t *l = &s->landmarks[k];
        FUZZ_CHECK(l->state <= EXPLORER_LANDMARK_LOST);
        FUZZ_CHECK(l->reason <= EXPLORER_REASON_GAVE_UP);
        FUZZ_CHECK(l->inside_of == -1 || list_index(s, l->inside_of) >= 0);
        FUZZ_CHECK(l->closest_mm >= -1);
        for (uint32_t j = 0; j < k; ++j) {
            FUZZ_CHECK(s->landmarks[j].id != l->id);
        }
    }
    FUZZ_CHECK(s->map_count <= s->landmark_count);

    /* the travel report */
    const explorer_travel_report_t *t = &s->travel;
    FUZZ_CHECK(t->mode <= EXPLORER_TRAVEL_FRONTIER);
    FUZZ_CHECK(t->stage_count <= EXPLORE_MAX_PLAN_STEPS);
    FUZZ_CHECK(t->stage_count == 0u || t->stage < t->stage_count);
    FUZZ_CHECK(t->waypoint_count <= EXPLORE_MAX_WAYPOINTS);
    FUZZ_CHECK(t->waypoint <= t->waypoint_count);
    FUZZ_CHECK(t->target_id == -1 || list_index(s, t->target_id) >= 0);

    /* places, edges, the plan's places */
    FUZZ_CHECK(s->place_count <= EXPLORE_MAX_PLACES);
    static explorer_place_view_t place;
    for (uint32_t k = 0; k < s->place_count; ++k) {
        FUZZ_CHECK(explorer_place(ex, k, &place) == EXPLORE_OK);
        FUZZ_CHECK(place.landmark < s->map_count);
        FUZZ_CHECK(place.landmark_id == (int32_t)s->landmarks[place.landmark].id);
        uint32_t bits = 0;
        for (uint32_t b = 0; b < EXPLORER_PLACE_CELL_BYTES; ++b) {
            bits += popcount8(place.cells[b]);
        }
        FUZZ_CHECK(place.cell_count >= 1u && place.cell_count == bits);
    }
    FUZZ_CHECK(explorer_place(ex, s->place_count, &place) == EXPLORE_ERR_ARG);
    FUZZ_CHECK(s->edge_count <= EXPLORE_MAX_EDGES);
    for (uint32_t k = 0; k < s->edge_count; ++k) {
        explorer_edge_view_t e;
        FUZZ_CHECK(explorer_edge(ex, k, &e) == EXPLORE_OK);
        FUZZ_CHECK(e.from >= -1 && e.from < (int32_t)s->place_count);
        FUZZ_CHECK(e.to >= -1 && e.to < (int32_t)s->place_count);
        FUZZ_CHECK(e.region_cells <= EXPLORE_GRID_CELLS);
        FUZZ_CHECK(e.blocked <= 1u);
    }
    uint16_t plan[EXPLORE_MAX_PLAN_STEPS];
    uint32_t plan_count = 0;
    FUZZ_CHECK(explorer_plan_places(ex, plan, &plan_count) == EXPLORE_OK);
    FUZZ_CHECK(plan_count <= EXPLORE_MAX_PLAN_STEPS);
    FUZZ_CHECK(plan_count == 0u || t->mode == EXPLORER_TRAVEL_PLANNED);
    for (uint32_t k = 0; k < plan_count; ++k) {
        FUZZ_CHECK(plan[k] < s->place_count);
    }

    /* the relational map: slot pairs in order, boxes not empty */
    FUZZ_CHECK(s->relation_count <= EXPLORE_MAX_RELATIONS);
    int prev_a = -1, prev_b = -1;
    for (uint32_t k = 0; k < s->relation_count; ++k) {
        explorer_relation_view_t r;
        FUZZ_CHECK(explorer_relation(ex, k, &r) == EXPLORE_OK);
        const int a = list_index(s, r.from_id), b = list_index(s, r.to_id);
        FUZZ_CHECK(a >= 0 && b >= 0 && a < b);
        FUZZ_CHECK((uint32_t)b < s->map_count);
        FUZZ_CHECK(a > prev_a || (a == prev_a && b > prev_b));
        prev_a = a;
        prev_b = b;
        FUZZ_CHECK(r.x_lo_mm <= r.x_hi_mm && r.y_lo_mm <= r.y_hi_mm && r.theta_lo_bam <= r.theta_hi_bam);
    }

    /* one local map a step, round robin */
    if (s->map_count > 0u) {
        static int8_t occ[EXPLORE_GRID_CELLS], vis[EXPLORE_GRID_CELLS];
        const uint32_t slot = step % s->map_count;
        FUZZ_CHECK(explorer_grid_cells(ex, slot, occ, vis) == EXPLORE_OK);
        for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
            FUZZ_CHECK(occ[c] >= -64 && occ[c] <= 64 && vis[c] >= -64 && vis[c] <= 64);
        }
        FUZZ_CHECK(explorer_grid_cells(ex, s->map_count, occ, vis) == EXPLORE_ERR_ARG);
    }
}

/* A landmark id the core takes (EXPLORE_MAX_LANDMARK_ID may be the whole of uint16_t). */
static bool id_ok(uint32_t id)
{
    return id <= (uint32_t)EXPLORE_MAX_LANDMARK_ID;
}

/* What must hold between the snapshot before a step and the one after it. */
static void check_step(const snapshot_t *b, const snapshot_t *a, const explorer_def_t *def,
                       const sensor_frame_t *f, rule_t *rule, explore_status_t rc,
                       const motion_cmd_t *cmd, uint32_t work)
{
    FUZZ_CHECK(rc == EXPLORE_OK || rc == EXPLORE_ERR_BAD_INPUT);
    FUZZ_CHECK(cmd->seq == f->seq);
    FUZZ_CHECK(cmd->state == (uint8_t)a->state);
    bool resync;
    uint32_t lost;
    const rule_verdict_t v = rule_frame(rule, f, &resync, &lost);
    FUZZ_CHECK((v != RULE_STEP) == (rc == EXPLORE_ERR_BAD_INPUT));
    const explorer_counters_t *c = &a->counters, *e = &rule->expect;
    FUZZ_CHECK(c->frames == e->frames && c->frames_rejected == e->frames_rejected);
    FUZZ_CHECK(c->frames_repeated == e->frames_repeated);
    FUZZ_CHECK(c->frames_out_of_sequence == e->frames_out_of_sequence);
    FUZZ_CHECK(c->frames_time_backwards == e->frames_time_backwards);
    FUZZ_CHECK(c->seq_gaps == e->seq_gaps && c->frames_missed == e->frames_missed);
    FUZZ_CHECK(c->seq_resyncs == e->seq_resyncs);

    /* counters never go down */
    FUZZ_CHECK(a->counters.frames >= b->counters.frames);
    FUZZ_CHECK(a->counters.frames_rejected >= b->counters.frames_rejected);
    FUZZ_CHECK(a->counters.obs_rejected >= b->counters.obs_rejected);
    FUZZ_CHECK(a->counters.beams_rejected >= b->counters.beams_rejected);
    FUZZ_CHECK(a->counters.obs_repeated >= b->counters.obs_repeated);
    const uint32_t *tb = (const uint32_t *)&b->travel_counters, *ta = (const uint32_t *)&a->travel_counters;
    for (size_t k = 0; k < sizeof b->travel_counters / sizeof(uint32_t); ++k) {
        FUZZ_CHECK(ta[k] >= tb[k]);
    }
    FUZZ_CHECK(a->map_counters.landmarks_refused >= b->map_counters.landmarks_refused);
    FUZZ_CHECK(a->map_counters.relations_full >= b->map_counters.relations_full);
    FUZZ_CHECK(a->map_counters.places_dropped_full >= b->map_counters.places_dropped_full);
    FUZZ_CHECK(a->map_counters.edges_dropped_full >= b->map_counters.edges_dropped_full);
    FUZZ_CHECK(a->map_counters.inconsistencies >= b->map_counters.inconsistencies);

    if (rc == EXPLORE_ERR_BAD_INPUT) {
        /* a stop, and nothing changed but the rule's counters */
        FUZZ_CHECK(cmd->v_mm_s == 0 && cmd->omega_bam_s == 0);
        FUZZ_CHECK(work == 0u);
        snapshot_t expect = *b;
        expect.counters = a->counters; /* the rule's counters are checked above */
        FUZZ_CHECK(snapshot_equal(&expect, a));
        FUZZ_CHECK(c->obs_rejected == b->counters.obs_rejected && c->obs_repeated == b->counters.obs_repeated &&
                   c->beams_rejected == b->counters.beams_rejected);
        return;
    }

    /* a stepped frame: its bad and repeated elements counted exactly */
    uint32_t bad_obs = 0, repeated = 0, bad_beams = 0;
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        if (!id_ok(o->id) || o->range_mm < 0 || o->range_bound_mm < 0) {
            bad_obs++;
            continue;
        }
        for (uint32_t j = 0; j < f->obs_count; ++j) {
            if (j != i && f->obs[j].id == o->id) {
                repeated++;
                break;
            }
        }
    }
    for (uint32_t i = 0; i < f->range_count; ++i) {
        bad_beams += f->range_mm[i] > f->range_max_mm ? 1u : 0u;
    }
    FUZZ_CHECK(a->counters.obs_rejected == b->counters.obs_rejected + bad_obs + repeated);
    FUZZ_CHECK(a->counters.obs_repeated == b->counters.obs_repeated + repeated);
    FUZZ_CHECK(a->counters.beams_rejected == b->counters.beams_rejected + bad_beams);
    FUZZ_CHECK((work & ~0x1FFu) == 0u);

    /* the command */
    const int32_t v_max = def->cruise_mm_s > FUZZ_MIN_SPEED_BOUND_MM_S ? def->cruise_mm_s : FUZZ_MIN_SPEED_BOUND_MM_S;
    FUZZ_CHECK(cmd->v_mm_s >= -v_max && cmd->v_mm_s <= v_max);
    FUZZ_CHECK(cmd->omega_bam_s >= -FUZZ_MAX_OMEGA_BAM_S && cmd->omega_bam_s <= FUZZ_MAX_OMEGA_BAM_S);
    if (def->mode == EXPLORER_MODE_HOLD) {
        FUZZ_CHECK(cmd->v_mm_s == 0 && cmd->omega_bam_s == 0);
        FUZZ_CHECK(a->state == EXPLORER_STATE_STOPPED);
    }

    /* what is final stays so */
    if (b->state == EXPLORER_STATE_DONE) {
        FUZZ_CHECK(a->state == EXPLORER_STATE_DONE);
        FUZZ_CHECK(cmd->v_mm_s == 0 && cmd->omega_bam_s == 0);
    }
    if (b->search != EXPLORER_SEARCH_NONE) {
        FUZZ_CHECK(a->search == b->search);
    }
    for (uint32_t k = 0; k < b->landmark_count; ++k) {
        if (b->landmarks[k].state == EXPLORER_LANDMARK_VISITED) {
            const int j = list_index(a, b->landmarks[k].id);
            FUZZ_CHECK(j >= 0 && a->landmarks[j].state == EXPLORER_LANDMARK_VISITED);
        }
    }
}

/* FUZZ_TRACE=1 in the environment: every frame and its answer on stderr (to read a finding). */
static void trace_frame(uint32_t step, const sensor_frame_t *f, explore_status_t rc, const motion_cmd_t *cmd)
{
    fprintf(stderr, "step %u: seq %u utime %lld odom (%d, %d, %d) bumper %d ring %u/%u max %u:", step, f->seq,
            (long long)f->utime, f->odom_dx_mm, f->odom_dy_mm, f->odom_dtheta_bam, f->bumper ? 1 : 0,
            f->range_count, EXPLORE_MAX_RANGE_BEAMS, f->range_max_mm);
    for (uint32_t i = 0; i < f->range_count && i < EXPLORE_MAX_RANGE_BEAMS; ++i) {
        fprintf(stderr, " %u", f->range_mm[i]);
    }
    fprintf(stderr, "; %u obs", f->obs_count);
    for (uint32_t i = 0; i < f->obs_count && i < EXPLORE_MAX_OBSERVATIONS; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        fprintf(stderr, " [id %u r %d±%d b %d±%u h %d±%u]", o->id, o->range_mm, o->range_bound_mm, o->bearing_bam,
                o->bearing_bound_bam, o->heading_bam, o->heading_bound_bam);
    }
    fprintf(stderr, " -> %s v %d w %d state %u\n", explore_status_name(rc), cmd->v_mm_s, cmd->omega_bam_s, cmd->state);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int trace = -1, wire_only = -1;
    if (trace < 0) {
        const char *t = getenv("FUZZ_TRACE");
        const char *w = getenv("FUZZ_WIRE_ONLY");
        trace = t != NULL && t[0] == '1';
        wire_only = w != NULL && w[0] == '1';
    }
    fuzz_reader_t r = fuzz_reader_init(data, size);
    const frame_stream_header_t h = frame_stream_read_header(&r);
    const explorer_def_t def = frame_stream_def(&h);
    const bool twin = (h.options & FRAME_STREAM_OPT_TWIN) != 0u;
    const bool wire = (h.options & FRAME_STREAM_OPT_WIRE) != 0u;
    if (wire_only && !wire) {
        return -1; /* FUZZ_WIRE_ONLY: only what the host bridge can deliver */
    }
    memset(&g_ex, 0, sizeof g_ex);
    if (trace) {
        fprintf(stderr, "definition: mode %d search_target %u cruise %d mm/s radius %d mm standoff %d mm period %u us%s%s\n",
                (int)def.mode, def.search_target, def.cruise_mm_s, def.robot_radius_mm, def.standoff_mm,
                def.period_us, twin ? ", twin" : "", wire ? ", wire range" : "");
    }
    if (explorer_init(&g_ex, &def) != EXPLORE_OK) {
        return -1; /* a definition init refuses: not worth keeping in the corpus */
    }
    if (twin) {
        memset(&g_twin, 0xA5, sizeof g_twin);
        FUZZ_CHECK(explorer_init(&g_twin, &def) == EXPLORE_OK);
    }
    frame_stream_t stream = frame_stream_start(&def);
    static snapshot_t before, after;
    take_snapshot(&g_ex, &before);
    FUZZ_CHECK(before.state == EXPLORER_STATE_IDLE);
    FUZZ_CHECK(before.counters.frames == 0u && before.landmark_count <= 1u);
    check_views(&g_ex, &before, &def, 0);
    static rule_t rule;
    memset(&rule, 0, sizeof rule);
    for (uint32_t step = 1; fuzz_left(&r) > 0u; ++step) {
        sensor_frame_t f;
        frame_stream_read_frame(&r, &stream, &f);
        if (wire) {
            frame_stream_wire_range(&f);
        }
        motion_cmd_t cmd;
        memset(&cmd, 0x5A, sizeof cmd);
        const explore_status_t rc = explorer_step(&g_ex, &f, &cmd);
        if (trace) {
            trace_frame(step, &f, rc, &cmd);
        }
        take_snapshot(&g_ex, &after);
        check_step(&before, &after, &def, &f, &rule, rc, &cmd, explorer_step_work(&g_ex));
        check_views(&g_ex, &after, &def, step);
        if (twin) {
            motion_cmd_t cmd2;
            memset(&cmd2, 0x3C, sizeof cmd2);
            FUZZ_CHECK(explorer_step(&g_twin, &f, &cmd2) == rc);
            FUZZ_CHECK(cmd2.seq == cmd.seq && cmd2.v_mm_s == cmd.v_mm_s &&
                       cmd2.omega_bam_s == cmd.omega_bam_s && cmd2.state == cmd.state);
            static snapshot_t other;
            take_snapshot(&g_twin, &other);
            FUZZ_CHECK(snapshot_equal(&other, &after));
        }
        before = after;
    }
    return 0;
}
