/*
 * status.c — the STATUS payload (docs/LINK.md, STATUS) and link_status_from_explorer, which
 * fills it from an explorer through the core's public API alone.
 *
 * link_status_from_explorer reports what firmware/platform/host/telemetry.c reports in
 * explorer_status_t, computed the same way: the inconsistencies are the map counters'; pool_full
 * is the sum of the four "pool full" map counters (relations, landmarks, places, edges),
 * saturated; the landmark list stops at the first entry the explorer will not give; a travel
 * report the explorer will not give reads as no travel with target -1. The host's
 * explorer_status_t is to be made from link_status_t, so the two must not drift apart.
 *
 * The payload is variable in two places, each sent up to its count: the sensor plan
 * (travel.stage_count landmark ids) and the landmark list (landmark_count entries). Both counts
 * are in the fixed part, ahead of the lists.
 */
#include <string.h>

#include "explore/explorer_views.h"
#include "explore/link.h"

#include "link_wire.h"

/* The fixed part, in order: utime i64, seq i64, state u8, mode u8, search_result u8,
 * landmark_count u8, search_target i32, 4 counters, inconsistencies, pool_full,
 * 12 travel counters, 4 controller counters, the receiver's packets, bytes, refused,
 * refused_by[1 .. LINK_ERR_COUNT - 1], gaps, lost (u32 each), then the travel report's mode u8,
 * stage u8, stage_count u8, waypoint u16, waypoint_count u16, target_id i32, plan_cost_mm u32,
 * then the 7 counters of the core's frame rule (u32 each), then the control channel's status
 * (explorer_control_status_t): last_seq u32, last_cmd u8, last_result u8, flags u8 (bit 0
 * paused, 1 estop, 2 stopped, 3 home_known), home u8, home_id u16, accepted u32, refused u32,
 * home_dist_mm i32, home_bound_mm i32. */
#define STATUS_REFUSED_BY 8u
#define STATUS_RULE_COUNTERS 7u
#define STATUS_CONTROL_BYTES 26u
#define STATUS_FIXED_BYTES \
    (24u + 4u * (4u + 2u + 12u + 4u + 3u + STATUS_REFUSED_BY + 2u) + 15u + 4u * STATUS_RULE_COUNTERS + STATUS_CONTROL_BYTES)
#define STATUS_OFFSET_LANDMARK_COUNT 19u
#define STATUS_OFFSET_STAGE_COUNT (STATUS_FIXED_BYTES - 13u - 4u * STATUS_RULE_COUNTERS - STATUS_CONTROL_BYTES)
#define STATUS_PLAN_BYTES 2u
/* id u16, state u8, reason u8, inside_of i32, closest_mm i32, travels u8, looks u8, circuits u8,
 * travel_frames u32 */
#define STATUS_LANDMARK_BYTES 19u
#define STATUS_MAX_BYTES \
    (STATUS_FIXED_BYTES + STATUS_PLAN_BYTES * EXPLORE_MAX_PLAN_STEPS + STATUS_LANDMARK_BYTES * EXPLORE_MAX_LANDMARKS)

#if STATUS_MAX_BYTES > LINK_MAX_PAYLOAD
#error "LINK_MAX_PAYLOAD is too small for a STATUS at these capacities (EXPLORE_MAX_LANDMARKS, EXPLORE_MAX_PLAN_STEPS)"
#endif
#if EXPLORE_MAX_LANDMARKS > 255 || EXPLORE_MAX_PLAN_STEPS > 255
#error "a STATUS's counts are one byte: EXPLORE_MAX_LANDMARKS and EXPLORE_MAX_PLAN_STEPS must be at most 255"
#endif
typedef char link_check_status_fixed[(STATUS_FIXED_BYTES == 233u) ? 1 : -1];
/* A new refusal reason changes the layout (and so the protocol version). */
typedef char link_check_status_refused_by[(STATUS_REFUSED_BY == (unsigned)LINK_ERR_COUNT - 1u) ? 1 : -1];

static size_t status_bytes(size_t stages, size_t landmarks)
{
    return STATUS_FIXED_BYTES + STATUS_PLAN_BYTES * stages + STATUS_LANDMARK_BYTES * landmarks;
}

static uint32_t saturate_u32(uint64_t v)
{
    return v > UINT32_MAX ? UINT32_MAX : (uint32_t)v;
}

/* As telemetry.c's pool_full_total: every "a fixed pool was full" counter of the maps. */
static uint64_t pool_full_total(const explorer_map_counters_t *mc)
{
    uint64_t n = 0;
    n += mc->relations_full;
    n += mc->landmarks_refused;
    n += mc->places_dropped_full;
    n += mc->edges_dropped_full;
    return n;
}

void link_status_from_explorer(const explorer_t *ex, link_status_t *st)
{
    if (ex == NULL || st == NULL) {
        return;
    }
    st->state = (uint8_t)explorer_state(ex);
    st->search_result = (uint8_t)explorer_search_result(ex);
    st->counters = *explorer_counters(ex);

    explorer_map_counters_t mc;
    st->inconsistencies = 0;
    st->pool_full = 0;
    if (explorer_map_counters(ex, &mc) == EXPLORE_OK) {
        st->inconsistencies = mc.inconsistencies;
        st->pool_full = saturate_u32(pool_full_total(&mc));
    }

    uint32_t count = explorer_landmark_count(ex);
    if (count > (uint32_t)EXPLORE_MAX_LANDMARKS) {
        count = (uint32_t)EXPLORE_MAX_LANDMARKS; /* not at these capacities */
    }
    memset(st->landmarks, 0, sizeof st->landmarks);
    uint32_t used = 0;
    for (uint32_t k = 0; k < count; ++k) {
        if (explorer_landmark(ex, k, &st->landmarks[used]) != EXPLORE_OK) {
            memset(&st->landmarks[used], 0, sizeof st->landmarks[used]);
            break; /* the list is shorter than its count said: report what there is */
        }
        used++;
    }
    st->landmark_count = (uint8_t)used;

    memset(&st->travel, 0, sizeof st->travel);
    if (explorer_travel(ex, &st->travel) == EXPLORE_OK) {
        if (st->travel.stage_count > EXPLORE_MAX_PLAN_STEPS) {
            st->travel.stage_count = EXPLORE_MAX_PLAN_STEPS; /* not at these capacities */
        }
        for (uint32_t k = st->travel.stage_count; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
            st->travel.landmark_id[k] = 0; /* only the plan's stages are sent */
        }
    } else {
        memset(&st->travel, 0, sizeof st->travel);
        st->travel.target_id = -1; /* not at a valid explorer: report no travel */
    }
    st->travel_counters = *explorer_travel_counters(ex);
    st->control = *explorer_control_status(ex);
}

static void put_control(link_writer_t *w, const explorer_control_status_t *c)
{
    link_put_u32(w, c->last_seq);
    link_put_u8(w, c->last_cmd);
    link_put_u8(w, c->last_result);
    link_put_u8(w, (uint8_t)((c->paused ? 1u : 0u) | (c->estop ? 2u : 0u) | (c->stopped ? 4u : 0u) |
                             (c->home_known ? 8u : 0u)));
    link_put_u8(w, c->home);
    link_put_u16(w, c->home_id);
    link_put_u32(w, c->accepted);
    link_put_u32(w, c->refused);
    link_put_i32(w, c->home_dist_mm);
    link_put_i32(w, c->home_bound_mm);
}

/* False when the flags byte holds a bit beyond the four flags (a value outside its set). */
static bool get_control(link_reader_t *r, explorer_control_status_t *c)
{
    c->last_seq = link_get_u32(r);
    c->last_cmd = link_get_u8(r);
    c->last_result = link_get_u8(r);
    const uint8_t flags = link_get_u8(r);
    c->paused = (uint8_t)(flags & 1u);
    c->estop = (uint8_t)((flags >> 1) & 1u);
    c->stopped = (uint8_t)((flags >> 2) & 1u);
    c->home_known = (uint8_t)((flags >> 3) & 1u);
    c->home = link_get_u8(r);
    c->home_id = link_get_u16(r);
    c->accepted = link_get_u32(r);
    c->refused = link_get_u32(r);
    c->home_dist_mm = link_get_i32(r);
    c->home_bound_mm = link_get_i32(r);
    return (flags & ~0x0Fu) == 0u;
}

static void put_counters(link_writer_t *w, const explorer_counters_t *c)
{
    link_put_u32(w, c->frames);
    link_put_u32(w, c->frames_rejected);
    link_put_u32(w, c->obs_rejected);
    link_put_u32(w, c->beams_rejected);
}

static void get_counters(link_reader_t *r, explorer_counters_t *c)
{
    c->frames = link_get_u32(r);
    c->frames_rejected = link_get_u32(r);
    c->obs_rejected = link_get_u32(r);
    c->beams_rejected = link_get_u32(r);
}

/* The frame rule's counters (explorer_counters_t, frame.h), after the fixed part's travel report. */
static void put_rule_counters(link_writer_t *w, const explorer_counters_t *c)
{
    link_put_u32(w, c->frames_repeated);
    link_put_u32(w, c->frames_out_of_sequence);
    link_put_u32(w, c->frames_time_backwards);
    link_put_u32(w, c->seq_gaps);
    link_put_u32(w, c->frames_missed);
    link_put_u32(w, c->seq_resyncs);
    link_put_u32(w, c->obs_repeated);
}

static void get_rule_counters(link_reader_t *r, explorer_counters_t *c)
{
    c->frames_repeated = link_get_u32(r);
    c->frames_out_of_sequence = link_get_u32(r);
    c->frames_time_backwards = link_get_u32(r);
    c->seq_gaps = link_get_u32(r);
    c->frames_missed = link_get_u32(r);
    c->seq_resyncs = link_get_u32(r);
    c->obs_repeated = link_get_u32(r);
}

static void put_travel_counters(link_writer_t *w, const explorer_travel_counters_t *t)
{
    link_put_u32(w, t->selections);
    link_put_u32(w, t->selected_by_graph);
    link_put_u32(w, t->global_plans);
    link_put_u32(w, t->global_replans);
    link_put_u32(w, t->local_plans);
    link_put_u32(w, t->local_replans);
    link_put_u32(w, t->stages_done);
    link_put_u32(w, t->reactive_fallbacks);
    link_put_u32(w, t->out_of_view);
    link_put_u32(w, t->out_of_view_planned);
    link_put_u32(w, t->blind_travels);
    link_put_u32(w, t->frontier_trips);
}

static void get_travel_counters(link_reader_t *r, explorer_travel_counters_t *t)
{
    t->selections = link_get_u32(r);
    t->selected_by_graph = link_get_u32(r);
    t->global_plans = link_get_u32(r);
    t->global_replans = link_get_u32(r);
    t->local_plans = link_get_u32(r);
    t->local_replans = link_get_u32(r);
    t->stages_done = link_get_u32(r);
    t->reactive_fallbacks = link_get_u32(r);
    t->out_of_view = link_get_u32(r);
    t->out_of_view_planned = link_get_u32(r);
    t->blind_travels = link_get_u32(r);
    t->frontier_trips = link_get_u32(r);
}

static void put_controller(link_writer_t *w, const link_controller_stats_t *c)
{
    link_put_u32(w, c->frames_in);
    link_put_u32(w, c->commands_out);
    link_put_u32(w, c->watchdog_stops);
    link_put_u32(w, c->bad_frames);
    link_put_u32(w, c->rx.packets);
    link_put_u32(w, c->rx.bytes);
    link_put_u32(w, c->rx.refused);
    for (uint32_t k = 1; k < LINK_ERR_COUNT; ++k) {
        link_put_u32(w, c->rx.refused_by[k]);
    }
    link_put_u32(w, c->rx.gaps);
    link_put_u32(w, c->rx.lost);
}

static void get_controller(link_reader_t *r, link_controller_stats_t *c)
{
    c->frames_in = link_get_u32(r);
    c->commands_out = link_get_u32(r);
    c->watchdog_stops = link_get_u32(r);
    c->bad_frames = link_get_u32(r);
    c->rx.packets = link_get_u32(r);
    c->rx.bytes = link_get_u32(r);
    c->rx.refused = link_get_u32(r);
    for (uint32_t k = 1; k < LINK_ERR_COUNT; ++k) {
        c->rx.refused_by[k] = link_get_u32(r);
    }
    c->rx.gaps = link_get_u32(r);
    c->rx.lost = link_get_u32(r);
}

size_t link_status_put(const link_status_t *s, uint8_t *out, size_t cap)
{
    if (s == NULL || s->landmark_count > EXPLORE_MAX_LANDMARKS ||
        s->travel.stage_count > EXPLORE_MAX_PLAN_STEPS) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_i64(&w, s->utime);
    link_put_i64(&w, s->seq);
    link_put_u8(&w, s->state);
    link_put_u8(&w, s->mode);
    link_put_u8(&w, s->search_result);
    link_put_u8(&w, s->landmark_count);
    link_put_i32(&w, s->search_target);
    put_counters(&w, &s->counters);
    link_put_u32(&w, s->inconsistencies);
    link_put_u32(&w, s->pool_full);
    put_travel_counters(&w, &s->travel_counters);
    put_controller(&w, &s->controller);

    const explorer_travel_report_t *t = &s->travel;
    link_put_u8(&w, t->mode);
    link_put_u8(&w, t->stage);
    link_put_u8(&w, t->stage_count);
    link_put_u16(&w, t->waypoint);
    link_put_u16(&w, t->waypoint_count);
    link_put_i32(&w, t->target_id);
    link_put_u32(&w, t->plan_cost_mm);
    put_rule_counters(&w, &s->counters);
    put_control(&w, &s->control);
    for (uint32_t k = 0; k < t->stage_count; ++k) {
        link_put_u16(&w, t->landmark_id[k]);
    }

    for (uint32_t k = 0; k < s->landmark_count; ++k) {
        const explorer_landmark_report_t *l = &s->landmarks[k];
        link_put_u16(&w, l->id);
        link_put_u8(&w, l->state);
        link_put_u8(&w, l->reason);
        link_put_i32(&w, l->inside_of);
        link_put_i32(&w, l->closest_mm);
        link_put_u8(&w, l->travels);
        link_put_u8(&w, l->looks);
        link_put_u8(&w, l->circuits);
        link_put_u32(&w, l->travel_frames);
    }
    return link_writer_done(&w);
}

/* The codes of a status, each within its enum. */
static bool status_codes_ok(const link_status_t *s)
{
    if (s->state > (uint8_t)EXPLORER_STATE_FAULT || s->mode > (uint8_t)EXPLORER_MODE_HOLD ||
        s->search_result > (uint8_t)EXPLORER_SEARCH_ABSENT ||
        s->travel.mode > (uint8_t)EXPLORER_TRAVEL_HOME || s->control.last_cmd > (uint8_t)EXPLORER_CTL_RESET ||
        s->control.last_result > (uint8_t)EXPLORER_CTL_REFUSED_NO_HOME || s->control.home > (uint8_t)EXPLORER_HOME_FAILED) {
        return false;
    }
    for (uint32_t k = 0; k < s->landmark_count; ++k) {
        if (s->landmarks[k].state > (uint8_t)EXPLORER_LANDMARK_LOST ||
            s->landmarks[k].reason > (uint8_t)EXPLORER_REASON_STOPPED) {
            return false;
        }
    }
    return true;
}

link_error_t link_status_get(const uint8_t *in, size_t n, link_status_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n < STATUS_FIXED_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    const uint8_t landmarks = in[STATUS_OFFSET_LANDMARK_COUNT];
    const uint8_t stages = in[STATUS_OFFSET_STAGE_COUNT];
    if (landmarks > EXPLORE_MAX_LANDMARKS || stages > EXPLORE_MAX_PLAN_STEPS ||
        n != status_bytes(stages, landmarks)) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    out->utime = link_get_i64(&r);
    out->seq = link_get_i64(&r);
    out->state = link_get_u8(&r);
    out->mode = link_get_u8(&r);
    out->search_result = link_get_u8(&r);
    out->landmark_count = link_get_u8(&r);
    out->search_target = link_get_i32(&r);
    get_counters(&r, &out->counters);
    out->inconsistencies = link_get_u32(&r);
    out->pool_full = link_get_u32(&r);
    get_travel_counters(&r, &out->travel_counters);
    get_controller(&r, &out->controller);

    explorer_travel_report_t *t = &out->travel;
    t->mode = link_get_u8(&r);
    t->stage = link_get_u8(&r);
    t->stage_count = link_get_u8(&r);
    t->waypoint = link_get_u16(&r);
    t->waypoint_count = link_get_u16(&r);
    t->target_id = link_get_i32(&r);
    t->plan_cost_mm = link_get_u32(&r);
    get_rule_counters(&r, &out->counters);
    const bool control_ok = get_control(&r, &out->control);
    for (uint32_t k = 0; k < stages; ++k) {
        t->landmark_id[k] = link_get_u16(&r);
    }

    for (uint32_t k = 0; k < landmarks; ++k) {
        explorer_landmark_report_t *l = &out->landmarks[k];
        l->id = link_get_u16(&r);
        l->state = link_get_u8(&r);
        l->reason = link_get_u8(&r);
        l->inside_of = link_get_i32(&r);
        l->closest_mm = link_get_i32(&r);
        l->travels = link_get_u8(&r);
        l->looks = link_get_u8(&r);
        l->circuits = link_get_u8(&r);
        l->travel_frames = link_get_u32(&r);
    }
    if (!link_reader_done(&r) || !control_ok || !status_codes_ok(out)) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    return LINK_OK;
}
