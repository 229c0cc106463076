/*
 * telemetry.c — explorer_status_t, relation_set_t, local_map_t and place_graph_t from an
 * explorer (docs/DESIGN.md, Data flow of one frame; paper §3 for the landmark list, §4.1 for the
 * local maps and places, §4.2 for the relational map and the place graph). See telemetry.h for the
 * contract.
 *
 * Outward rounding of a relation's box. The core's box is exact in integers (mm, BAM) and
 * sound; converting it to doubles must not shrink it, or a consumer checking "does the box hold
 * the true transform" (hostsim's relation_containment) could see a sound box fail by one ulp.
 *   - mm → m: q = mm / 1000.0 is the correctly rounded quotient; fma(q, 1000, −mm) is the sign-
 *     exact residual q·1000 − mm (fma rounds once, and rounding keeps the sign), so one
 *     nextafter step fixes q onto the wanted side when it landed on the other.
 *   - BAM → rad: π is not a double. With π_lo = M_PI < π < π_hi = nextafter(M_PI, 4), the
 *     product bam·π_lo (bam ≥ 0) or bam·π_hi (bam < 0) is below the real bam·π; it is rounded
 *     down the same way (fma residual), and the division by 32768 is exact. Upper ends mirror.
 * C99's fma and nextafter are correctly rounded (glibc implements fma exactly in software
 * where the CPU has no fused multiply-add), so the result is the same on every host.
 *
 * Local maps and the place graph are pictures for people and tools, not intervals, so their
 * lengths (ring edges, centroids, costs) are plainly rounded to float metres. Places carry one
 * numbering in both messages: a landmark's k-th place in pool order is place k of its
 * local_map_t and node_place k of its place_graph_t node, so a consumer joins them on
 * (landmark id, place index) without knowing the pool.
 */
#include "telemetry.h"

#include <math.h>
#include <string.h>

#include "explore/explorer_views.h"
#include "explore/link.h"

/* Telemetry capacity: the status message carries the whole landmark list. */
typedef char telemetry_check_landmarks[(EXPLORE_MAX_LANDMARKS <=
                                        EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS) ? 1 : -1];
typedef char telemetry_check_landmarks_array[
    (sizeof(((explore_explorer_status_t *)0)->landmarks) / sizeof(explore_landmark_report_t) ==
     EXPLORE_EXPLORER_STATUS_T_MAX_LANDMARKS) ? 1 : -1];
/* ... and the whole sensor plan (explorer_travel_report_t.landmark_id). */
typedef char telemetry_check_plan_steps[(EXPLORE_MAX_PLAN_STEPS ==
                                         EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS) ? 1 : -1];
typedef char telemetry_check_plan_steps_array[
    (sizeof(((explore_explorer_status_t *)0)->plan_landmarks) / sizeof(int32_t) ==
     EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS) ? 1 : -1];
typedef char telemetry_check_reasons[
    (FRAME_CODEC_RESULT_COUNT <= EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS &&
     sizeof(((explore_explorer_status_t *)0)->packets_rejected_by_reason) / sizeof(int64_t) ==
         (size_t)EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS) ? 1 : -1];

/* The core's enums carry the wire's values (explorer.h says so; checked here). */
#define TELEMETRY_CHECK(name, cond) typedef char telemetry_check_##name[(cond) ? 1 : -1]
TELEMETRY_CHECK(mode_explore, EXPLORER_MODE_EXPLORE == EXPLORE_EXPLORER_STATUS_T_MODE_EXPLORE);
TELEMETRY_CHECK(mode_search, EXPLORER_MODE_SEARCH == EXPLORE_EXPLORER_STATUS_T_MODE_SEARCH);
TELEMETRY_CHECK(mode_hold, EXPLORER_MODE_HOLD == EXPLORE_EXPLORER_STATUS_T_MODE_HOLD);
TELEMETRY_CHECK(search_none, EXPLORER_SEARCH_NONE == EXPLORE_EXPLORER_STATUS_T_SEARCH_NONE);
TELEMETRY_CHECK(search_found, EXPLORER_SEARCH_FOUND == EXPLORE_EXPLORER_STATUS_T_SEARCH_FOUND);
TELEMETRY_CHECK(search_absent, EXPLORER_SEARCH_ABSENT == EXPLORE_EXPLORER_STATUS_T_SEARCH_ABSENT);
TELEMETRY_CHECK(lm_unseen, EXPLORER_LANDMARK_UNSEEN == EXPLORE_LANDMARK_REPORT_T_STATE_UNSEEN);
TELEMETRY_CHECK(lm_seen, EXPLORER_LANDMARK_SEEN == EXPLORE_LANDMARK_REPORT_T_STATE_SEEN);
TELEMETRY_CHECK(lm_visited, EXPLORER_LANDMARK_VISITED == EXPLORE_LANDMARK_REPORT_T_STATE_VISITED);
TELEMETRY_CHECK(lm_unreachable,
                EXPLORER_LANDMARK_UNREACHABLE == EXPLORE_LANDMARK_REPORT_T_STATE_UNREACHABLE);
TELEMETRY_CHECK(lm_lost, EXPLORER_LANDMARK_LOST == EXPLORE_LANDMARK_REPORT_T_STATE_LOST);
TELEMETRY_CHECK(reason_none, EXPLORER_REASON_NONE == EXPLORE_LANDMARK_REPORT_T_REASON_NONE);
TELEMETRY_CHECK(reason_no_path, EXPLORER_REASON_NO_PATH == EXPLORE_LANDMARK_REPORT_T_REASON_NO_PATH);
TELEMETRY_CHECK(reason_blocked, EXPLORER_REASON_BLOCKED == EXPLORE_LANDMARK_REPORT_T_REASON_BLOCKED);
TELEMETRY_CHECK(reason_not_reacquired,
                EXPLORER_REASON_NOT_REACQUIRED == EXPLORE_LANDMARK_REPORT_T_REASON_NOT_REACQUIRED);
TELEMETRY_CHECK(reason_capacity, EXPLORER_REASON_CAPACITY == EXPLORE_LANDMARK_REPORT_T_REASON_CAPACITY);
TELEMETRY_CHECK(reason_inconsistent,
                EXPLORER_REASON_INCONSISTENT == EXPLORE_LANDMARK_REPORT_T_REASON_INCONSISTENT);
TELEMETRY_CHECK(reason_gave_up, EXPLORER_REASON_GAVE_UP == EXPLORE_LANDMARK_REPORT_T_REASON_GAVE_UP);
TELEMETRY_CHECK(travel_none, EXPLORER_TRAVEL_NONE == EXPLORE_EXPLORER_STATUS_T_TRAVEL_NONE);
TELEMETRY_CHECK(travel_planned, EXPLORER_TRAVEL_PLANNED == EXPLORE_EXPLORER_STATUS_T_TRAVEL_PLANNED);
TELEMETRY_CHECK(travel_direct, EXPLORER_TRAVEL_DIRECT == EXPLORE_EXPLORER_STATUS_T_TRAVEL_DIRECT);
TELEMETRY_CHECK(travel_reactive, EXPLORER_TRAVEL_REACTIVE == EXPLORE_EXPLORER_STATUS_T_TRAVEL_REACTIVE);
TELEMETRY_CHECK(travel_frontier, EXPLORER_TRAVEL_FRONTIER == EXPLORE_EXPLORER_STATUS_T_TRAVEL_FRONTIER);

/* The wire types' integers hold the core's capacities (local_map_t, place_graph_t). */
TELEMETRY_CHECK(map_rings, EXPLORE_GRID_RINGS + 1 <= INT16_MAX && EXPLORE_GRID_SECTORS <= INT16_MAX);
TELEMETRY_CHECK(map_places, EXPLORE_MAX_PLACES_PER_LANDMARK <= INT8_MAX); /* place_of_cell, place_count */
TELEMETRY_CHECK(graph_nodes, EXPLORE_MAX_PLACES <= INT16_MAX);             /* node_count, edge ends */
TELEMETRY_CHECK(graph_edges, EXPLORE_MAX_EDGES <= INT16_MAX);              /* edge_count */
TELEMETRY_CHECK(graph_plan, EXPLORE_MAX_PLAN_STEPS <= INT16_MAX);          /* plan_count */
TELEMETRY_CHECK(status_plan, EXPLORE_MAX_PLAN_STEPS <= INT8_MAX);         /* plan_stage, plan_count */
TELEMETRY_CHECK(status_waypoints, EXPLORE_MAX_WAYPOINTS <= INT16_MAX);     /* waypoint, waypoint_count */

/* One scale for both layers (telemetry_log_odds_scale): it needs their thresholds equal. */
TELEMETRY_CHECK(thresholds_equal, EXPLORER_GRID_OCCUPIED_MIN == EXPLORER_GRID_VISIBLE_MIN);

/* Marks "no node" in the pool-slot → node table of telemetry_fill_place_graph. */
#define NO_NODE INT16_C(-1)

static const double MM_PER_M = 1000.0;
/* M_PI is not C99; this literal rounds to the same double, the one just below π. */
static const double PI_BELOW = 3.14159265358979323846;
static const double BAM_PER_HALF_TURN = 32768.0;

static int64_t saturate_i64(uint64_t v)
{
    return v > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)v;
}

static int32_t saturate_i32(uint64_t v)
{
    return v > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)v;
}

double telemetry_mm_to_m_lo(int32_t mm)
{
    if (mm <= -EXPLORER_VIEW_UNBOUNDED) {
        return -INFINITY;
    }
    double a = (double)mm;
    double q = a / MM_PER_M;
    if (fma(q, MM_PER_M, -a) > 0.0) {
        q = nextafter(q, -INFINITY); /* q·1000 > mm: q is above the real quotient */
    }
    return q;
}

double telemetry_mm_to_m_hi(int32_t mm)
{
    if (mm >= EXPLORER_VIEW_UNBOUNDED) {
        return INFINITY;
    }
    double a = (double)mm;
    double q = a / MM_PER_M;
    if (fma(q, MM_PER_M, -a) < 0.0) {
        q = nextafter(q, INFINITY);
    }
    return q;
}

/* a·b rounded towards −∞ (sign-exact residual by fma). */
static double mul_down(double a, double b)
{
    double p = a * b;
    if (fma(a, b, -p) < 0.0) {
        p = nextafter(p, -INFINITY); /* the exact product is below p */
    }
    return p;
}

/* a·b rounded towards +∞. */
static double mul_up(double a, double b)
{
    double p = a * b;
    if (fma(a, b, -p) > 0.0) {
        p = nextafter(p, INFINITY);
    }
    return p;
}

double telemetry_bam_to_rad_lo(int32_t bam)
{
    const double pi_above = nextafter(PI_BELOW, 4.0);
    double b = (double)bam;
    return mul_down(b, bam >= 0 ? PI_BELOW : pi_above) / BAM_PER_HALF_TURN;
}

double telemetry_bam_to_rad_hi(int32_t bam)
{
    const double pi_above = nextafter(PI_BELOW, 4.0);
    double b = (double)bam;
    return mul_up(b, bam >= 0 ? pi_above : PI_BELOW) / BAM_PER_HALF_TURN;
}

void telemetry_status_from_link(const link_status_t *st, const telemetry_host_t *host,
                                explore_explorer_status_t *msg)
{
    memset(msg, 0, sizeof *msg);
    const explorer_control_status_t *cs = &st->control;
    msg->control_seq = (int64_t)cs->last_seq;
    msg->control_cmd = (int8_t)cs->last_cmd;
    msg->control_result = (int8_t)cs->last_result;
    msg->control_accepted = (int64_t)cs->accepted;
    msg->control_refused = (int64_t)cs->refused;
    msg->paused = cs->paused != 0u;
    msg->estop = cs->estop != 0u;
    msg->stopped = cs->stopped != 0u;
    msg->home_state = (int8_t)cs->home;
    msg->home_id = cs->home_known ? (int32_t)cs->home_id : -1;
    msg->home_dist_m = cs->home_dist_mm >= 0 ? cs->home_dist_mm / 1000.0 : -1.0;
    msg->home_bound_m = cs->home_dist_mm >= 0 ? cs->home_bound_mm / 1000.0 : -1.0;
    msg->utime = st->utime;
    msg->seq = st->seq;
    msg->state = (int8_t)st->state;
    msg->mode = (int8_t)st->mode;
    msg->search_target = st->search_target;
    msg->search_result = (int8_t)st->search_result;

    msg->packets = saturate_i64(host->packets);
    msg->commands = saturate_i64(host->commands);
    msg->packets_rejected = saturate_i64(host->rejected);
    for (int i = 0; i < FRAME_CODEC_RESULT_COUNT; ++i) {
        msg->packets_rejected_by_reason[i] = saturate_i64(host->rejected_by_reason[i]);
    }

    msg->frames = (int64_t)st->counters.frames;
    msg->frames_rejected = (int64_t)st->counters.frames_rejected;
    msg->obs_rejected = (int64_t)st->counters.obs_rejected;
    msg->beams_rejected = (int64_t)st->counters.beams_rejected;
    msg->frames_repeated = (int64_t)st->counters.frames_repeated;
    msg->frames_out_of_sequence = (int64_t)st->counters.frames_out_of_sequence;
    msg->frames_time_backwards = (int64_t)st->counters.frames_time_backwards;
    msg->seq_gaps = (int64_t)st->counters.seq_gaps;
    msg->frames_missed = (int64_t)st->counters.frames_missed;
    msg->seq_resyncs = (int64_t)st->counters.seq_resyncs;
    msg->obs_repeated = (int64_t)st->counters.obs_repeated;
    msg->inconsistencies = (int64_t)st->inconsistencies;
    msg->pool_full = (int64_t)st->pool_full;

    const double period_us = (double)host->period_us;
    uint32_t count = st->landmark_count;
    if (count > (uint32_t)EXPLORE_MAX_LANDMARKS) {
        count = (uint32_t)EXPLORE_MAX_LANDMARKS; /* a decoded status never says more */
    }
    for (uint32_t k = 0; k < count; ++k) {
        const explorer_landmark_report_t *r = &st->landmarks[k];
        explore_landmark_report_t *w = &msg->landmarks[k];
        w->id = (int32_t)r->id;
        w->state = (int8_t)r->state;
        w->reason = (int8_t)r->reason;
        w->inside_obstacle_landmark = r->inside_of;
        w->closest_approach_m =
            r->closest_mm >= 0 ? (float)((double)r->closest_mm / MM_PER_M) : -1.0f;
        w->travels = (int16_t)r->travels;
        w->travel_s = (float)((double)r->travel_frames * period_us / 1e6);
        w->looks = (int16_t)r->looks;
        w->circuits = (int16_t)r->circuits;
    }
    msg->landmark_count = (int16_t)count;

    const explorer_travel_report_t *t = &st->travel;
    uint32_t stages = t->stage_count;
    if (stages > (uint32_t)EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS) {
        stages = (uint32_t)EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS; /* not at these capacities */
    }
    msg->travel_mode = (int8_t)t->mode;
    msg->travel_target = t->target_id;
    msg->plan_stage = (int8_t)t->stage;
    msg->plan_count = (int8_t)stages;
    for (uint32_t k = 0; k < stages; ++k) {
        msg->plan_landmarks[k] = (int32_t)t->landmark_id[k];
    }
    msg->plan_cost_mm = saturate_i32(t->plan_cost_mm);
    msg->waypoint = (int16_t)t->waypoint;
    msg->waypoint_count = (int16_t)t->waypoint_count;

    const explorer_travel_counters_t *tc = &st->travel_counters;
    msg->selections = (int64_t)tc->selections;
    msg->selected_by_graph = (int64_t)tc->selected_by_graph;
    msg->global_plans = (int64_t)tc->global_plans;
    msg->global_replans = (int64_t)tc->global_replans;
    msg->local_plans = (int64_t)tc->local_plans;
    msg->local_replans = (int64_t)tc->local_replans;
    msg->stages_done = (int64_t)tc->stages_done;
    msg->reactive_fallbacks = (int64_t)tc->reactive_fallbacks;
    msg->out_of_view = (int64_t)tc->out_of_view;
    msg->out_of_view_planned = (int64_t)tc->out_of_view_planned;
    msg->blind_travels = (int64_t)tc->blind_travels;
    msg->frontier_trips = (int64_t)tc->frontier_trips;
}

void telemetry_fill_status(const explorer_t *ex, const telemetry_host_t *host,
                           explore_explorer_status_t *msg)
{
    /* One conversion for both programs: explore-firmware's status goes through the same
     * link_status_t that a controller sends explore-link. */
    link_status_t st;
    memset(&st, 0, sizeof st);
    link_status_from_explorer(ex, &st);
    st.utime = host->utime;
    st.seq = host->seq;
    st.mode = (uint8_t)host->mode;
    st.search_target = host->search_target;
    telemetry_host_t h = *host;
    const explorer_def_t *def = explorer_definition(ex);
    h.period_us = def != NULL ? def->period_us : 0u;
    telemetry_status_from_link(&st, &h, msg);
}

void telemetry_fill_relations(const explorer_t *ex, int64_t utime, explore_relation_t *storage,
                              uint32_t capacity, explore_relation_set_t *msg)
{
    const uint32_t n = explorer_relation_count(ex);
    uint32_t used = 0;
    for (uint32_t k = 0; k < n && used < capacity; ++k) {
        explorer_relation_view_t r;
        if (explorer_relation(ex, k, &r) != EXPLORE_OK) {
            break;
        }
        if (r.from_id < 0 || r.to_id < 0) {
            continue; /* a relation of a slot without a landmark: nothing to name it by */
        }
        explore_relation_t *w = &storage[used];
        memset(w, 0, sizeof *w);
        /* the view is from←to: p_from = R(θ)·p_to + t, exactly relation_t's from←to. */
        w->from_id = r.from_id;
        w->to_id = r.to_id;
        w->tx_lo_m = telemetry_mm_to_m_lo(r.x_lo_mm);
        w->tx_hi_m = telemetry_mm_to_m_hi(r.x_hi_mm);
        w->ty_lo_m = telemetry_mm_to_m_lo(r.y_lo_mm);
        w->ty_hi_m = telemetry_mm_to_m_hi(r.y_hi_mm);
        w->theta_lo_rad = telemetry_bam_to_rad_lo(r.theta_lo_bam);
        w->theta_hi_rad = telemetry_bam_to_rad_hi(r.theta_hi_bam);
        w->fused_count = saturate_i32(r.fused);
        w->inconsistent_count = (int32_t)r.inconsistencies;
        used++;
    }
    msg->utime = utime;
    msg->count = (int32_t)used;
    msg->relations = storage;
}

double telemetry_log_odds_scale(void)
{
    return log(9.0) / (double)EXPLORER_GRID_OCCUPIED_MIN;
}

static float mm_to_m_f(int32_t mm)
{
    return (float)((double)mm / MM_PER_M);
}

explore_status_t telemetry_fill_local_map(const explorer_t *ex, uint8_t slot, int64_t utime,
                                          telemetry_map_storage_t *storage,
                                          explore_local_map_t *msg)
{
    if (ex == NULL || storage == NULL || msg == NULL) {
        return EXPLORE_ERR_ARG;
    }
    explorer_landmark_report_t lm;
    if (slot >= explorer_map_count(ex) || explorer_landmark(ex, slot, &lm) != EXPLORE_OK) {
        return EXPLORE_ERR_ARG;
    }
    const int32_t id = (int32_t)lm.id;

    explorer_grid_geometry_t geom;
    if (explorer_grid_geometry(ex, &geom) != EXPLORE_OK ||
        explorer_grid_cells(ex, slot, storage->occupied, storage->visible) != EXPLORE_OK) {
        return EXPLORE_ERR_ARG;
    }
    for (uint32_t k = 0; k <= (uint32_t)EXPLORE_GRID_RINGS; ++k) {
        storage->ring_edge_m[k] = mm_to_m_f(geom.edge_mm[k]);
    }

    /* Places of this landmark, numbered in pool order; a landmark's places are disjoint (the
     * connected components of one grid), so each cell is written at most once. */
    memset(storage->place_of_cell, -1, sizeof storage->place_of_cell);
    const uint32_t places = explorer_place_count(ex);
    int8_t place_count = 0;
    for (uint32_t i = 0; i < places; ++i) {
        explorer_place_view_t p;
        if (explorer_place(ex, i, &p) != EXPLORE_OK) {
            break;
        }
        if (p.landmark != slot) {
            continue;
        }
        if (place_count >= (int8_t)EXPLORE_MAX_PLACES_PER_LANDMARK) {
            break; /* more than the cap places_recompute keeps: not at any valid state */
        }
        for (uint32_t b = 0; b < (uint32_t)EXPLORER_PLACE_CELL_BYTES; ++b) {
            const uint8_t bits = p.cells[b];
            if (bits == 0u) {
                continue;
            }
            for (uint32_t bit = 0; bit < 8u; ++bit) {
                if ((bits >> bit) & 1u) {
                    storage->place_of_cell[b * 8u + bit] = place_count;
                }
            }
        }
        place_count++;
    }

    memset(msg, 0, sizeof *msg);
    msg->utime = utime;
    msg->landmark_id = id;
    msg->rings = (int16_t)EXPLORE_GRID_RINGS;
    msg->sectors = (int16_t)EXPLORE_GRID_SECTORS;
    msg->ring_edge_count = (int16_t)(EXPLORE_GRID_RINGS + 1);
    msg->ring_edge_m = storage->ring_edge_m;
    msg->cell_count = (int32_t)EXPLORE_GRID_CELLS;
    msg->log_odds_scale = (float)telemetry_log_odds_scale();
    msg->occupied = storage->occupied;
    msg->visible = storage->visible;
    msg->place_of_cell = storage->place_of_cell;
    msg->place_count = place_count;
    return EXPLORE_OK;
}

explore_status_t telemetry_fill_place_graph(const explorer_t *ex, int64_t utime,
                                            telemetry_graph_storage_t *storage,
                                            explore_place_graph_t *msg)
{
    if (ex == NULL || storage == NULL || msg == NULL) {
        return EXPLORE_ERR_ARG;
    }

    /* Nodes: the places in pool order, each numbered within its landmark in that same order
     * (so node_place matches local_map_t's place_of_cell). */
    int16_t node_of_place[EXPLORE_MAX_PLACES];
    const uint32_t places = explorer_place_count(ex);
    int16_t nodes = 0;
    for (uint32_t i = 0; i < places && i < (uint32_t)EXPLORE_MAX_PLACES; ++i) {
        node_of_place[i] = NO_NODE;
        explorer_place_view_t p;
        if (explorer_place(ex, i, &p) != EXPLORE_OK) {
            continue;
        }
        if (p.landmark_id < 0 || p.index >= (uint32_t)EXPLORE_MAX_PLACES_PER_LANDMARK) {
            continue; /* a slot without a landmark (nothing to name it by), or beyond the cap
                       * that places_recompute keeps (telemetry_fill_local_map stops there too) */
        }
        storage->node_landmark_id[nodes] = p.landmark_id;
        storage->node_place[nodes] = (int8_t)p.index;
        storage->node_centroid_x_m[nodes] = mm_to_m_f(p.centroid_x_mm);
        storage->node_centroid_y_m[nodes] = mm_to_m_f(p.centroid_y_mm);
        node_of_place[i] = nodes;
        nodes++;
    }

    /* Edges: those whose places are still the ones they were made between. */
    const uint32_t edge_count = explorer_edge_count(ex);
    int16_t edges = 0;
    for (uint32_t e = 0; e < edge_count; ++e) {
        explorer_edge_view_t w;
        if (explorer_edge(ex, e, &w) != EXPLORE_OK) {
            break;
        }
        if (w.from < 0 || w.to < 0 || (uint32_t)w.from >= places || (uint32_t)w.to >= places) {
            continue; /* stale: a place it joined was replaced, the core will prune it */
        }
        const int16_t a = node_of_place[w.from];
        const int16_t b = node_of_place[w.to];
        if (a == NO_NODE || b == NO_NODE) {
            continue;
        }
        storage->edge_from[edges] = a;
        storage->edge_to[edges] = b;
        storage->edge_cost_m[edges] = (float)((double)w.cost_mm / MM_PER_M);
        storage->edge_region_cells[edges] = (int32_t)w.region_cells;
        edges++;
    }

    memset(msg, 0, sizeof *msg);
    msg->utime = utime;
    msg->node_count = nodes;
    msg->node_landmark_id = storage->node_landmark_id;
    msg->node_place = storage->node_place;
    msg->node_centroid_x_m = storage->node_centroid_x_m;
    msg->node_centroid_y_m = storage->node_centroid_y_m;
    msg->edge_count = edges;
    msg->edge_from = storage->edge_from;
    msg->edge_to = storage->edge_to;
    msg->edge_cost_m = storage->edge_cost_m;
    msg->edge_region_cells = storage->edge_region_cells;
    /* The global plan being followed, as nodes: its places that are still current. */
    uint16_t plan_place[EXPLORE_MAX_PLAN_STEPS];
    uint32_t plan_places = 0;
    int16_t plan = 0;
    if (explorer_plan_places(ex, plan_place, &plan_places) == EXPLORE_OK) {
        for (uint32_t k = 0; k < plan_places; ++k) {
            if (plan_place[k] < places && node_of_place[plan_place[k]] != NO_NODE) {
                storage->plan_nodes[plan++] = node_of_place[plan_place[k]];
            }
        }
    }
    msg->plan_count = plan;
    msg->plan_nodes = storage->plan_nodes;
    return EXPLORE_OK;
}
