/*
 * explorer.c — the exploration algorithm of Taylor & Kriegman 1993, §3, on the maps of §4
 * (DESIGN §4).
 *
 * "The algorithm repeatedly selects unvisited landmarks from this list, directs the robot
 * toward the obstacle containing the landmark, and then circumnavigates this obstacle using
 * sonar and tactile sensors." Each step:
 *   1. check the frame (the core never trusts a frame it did not check itself);
 *   2. carry every pose track over the odometry increment, take every sighting, fuse every
 *      pair seen together into the relational map, update one local map with the range ring
 *      and the visibility of every landmark whose pose is known (budgeted: one grid's beams a
 *      step, one landmark's places every PLACES_EVERY frames, and half-way between, the
 *      place-graph edges of one related pair);
 *   3. run the state machine: SELECT the nearest unvisited landmark, TRAVEL to it (heading
 *      for it, following the boundary of anything in the way, bug-style), CIRCUMNAVIGATE its
 *      obstacle with the boundary on the right, keeping every landmark's closest approach, and
 *      on closing the circuit classify them: a landmark is inside the circled obstacle when, at
 *      its closest approach, it lay on the boundary side of the robot and the range beam towards
 *      it met the boundary no farther than the landmark (§3, Figure 2);
 *   4. answer with (v, ω) and the state.
 * Circuit closure is decided in the frame of the landmark seen at the circuit's start (its
 * track, corrected by every sighting), with odometry alone as the fallback when that landmark
 * is out of view; a full turn of heading is required either way, and two full turns close a
 * circuit whatever the position estimates say.
 */
#include <string.h>

#include "explore/explorer.h"
#include "explore/geom.h"
#include "explore/trig.h"

/* The whole state of an explorer must fit the controller's budget (config.h). */
typedef char explorer_fits_state_budget[(sizeof(explorer_t) <= EXPLORE_STATE_BUDGET_BYTES) ? 1 : -1];

#define DEG(d) ((int32_t)((d) * 65536 / 360))
#define PLACES_EVERY 40u            /* frames between two places_recompute calls */
#define PAIRS_EVERY 20u             /* frames between two place-graph pair updates */
#define APPROACH_EXTRA_MM 450       /* start the circuit this far beyond the follow distance */
#define CIRCUIT_MIN_PATH_MM 1500    /* a circuit is at least this long */
#define CIRCUIT_CLOSE_MM 700        /* back within this of the start closes it */
#define CIRCUIT_MAX_PATH_MM 200000  /* give up a circuit after this much travel */
#define TRAVEL_MAX_FRAMES 3000u     /* give up travelling to one landmark after this (300 s) */
#define TRAVEL_MAX_TRIES 6u         /* travels to one landmark before it is given up as unreachable */
#define MAX_ATTEMPTS 2u             /* circuits for a landmark that did not find it inside */
#define UNPLANNED_CHARGE_MM 1000    /* selection: charge on a landmark the place graph does not reach */
#define GLOBAL_TRIES_MAX 4u         /* global plans for one target before travelling reactively */
#define LOCAL_TRIES_MAX 4u          /* local plans for one stage before replanning globally */
#define STAGE_MAX_FRAMES 600u       /* frames for one stage of a plan (60 s) before replanning */
#define START_PLACE_NEAR_MM 1500    /* a plan may start from a place whose centre is this near */
#define BLOCKED_GAP_MM 100          /* a local path is blocked when an obstacle is this near ahead */
#define BUG_LEAVE_PATH_MM 1500      /* travel: along a boundary this far, it may be left for a clear way */
#define WAYPOINT_REACH_MM 300       /* a waypoint of a local path counts as reached this near */
#define SEARCH_CONFIRM 3u           /* sightings that confirm the search target */
#define INSIDE_BEAM_MARGIN_MM 300   /* the beam towards the landmark may read this much beyond it */
#define EXPLORER_OVERLAP_PCT 50u    /* place-graph overlap: a majority of a cell's footprint in q */

/* A landmark id within the configured range. Taken as uint32_t so that the check stays
 * meaningful (and warning-free) whatever EXPLORE_MAX_LANDMARK_ID is. */
static bool landmark_id_ok(uint32_t id)
{
    return id <= (uint32_t)EXPLORE_MAX_LANDMARK_ID;
}

explorer_def_t explorer_default_def(void)
{
    explorer_def_t def;
    memset(&def, 0, sizeof def);
    def.mode = EXPLORER_MODE_EXPLORE;
    def.search_target = 0;
    def.maps = maps_default_def();
    def.robot_radius_mm = 200;
    def.standoff_mm = 150;
    def.cruise_mm_s = 350;
    def.period_us = 100000u;
    return def;
}

explore_status_t explorer_init(explorer_t *ex, const explorer_def_t *def)
{
    if (ex == NULL || def == NULL) {
        return EXPLORE_ERR_ARG;
    }
    if (def->mode != EXPLORER_MODE_EXPLORE && def->mode != EXPLORER_MODE_SEARCH &&
        def->mode != EXPLORER_MODE_HOLD) {
        return EXPLORE_ERR_ARG;
    }
    if (!landmark_id_ok(def->search_target) || def->robot_radius_mm < 50 || def->robot_radius_mm > 2000 ||
        def->standoff_mm < 50 || def->standoff_mm > 2000 || def->cruise_mm_s < 50 ||
        def->cruise_mm_s > 3000 || def->period_us < 1000u || def->period_us > 1000000u) {
        return EXPLORE_ERR_ARG;
    }
    memset(ex, 0, sizeof *ex);
    ex->def = *def;
    ex->state = EXPLORER_STATE_IDLE;
    ex->target = MAPS_NO_SLOT;
    ex->anchor = MAPS_NO_SLOT;
    ex->edges_slot = MAPS_NO_SLOT;
    ex->nav.follow_mm = def->robot_radius_mm + def->standoff_mm;
    ex->nav.cruise_mm_s = def->cruise_mm_s;
    for (uint32_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        ex->lm[k].inside_of = -1;
        ex->lm[k].closest_mm = -1;
    }
    explore_status_t st = maps_init(&ex->maps, &def->maps);
    ex->maps.graph.min_inside_pct = EXPLORER_OVERLAP_PCT;
    return st;
}

/* Check a frame's shape: counts within capacity, sequence moving on. Per-element problems
 * (one bad observation or beam) drop that element only; they are counted. */
static bool frame_is_sane(const explorer_t *ex, const sensor_frame_t *f)
{
    if (f->range_count > EXPLORE_MAX_RANGE_BEAMS || f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        return false;
    }
    if (ex->have_frame && f->seq <= ex->last_seq) {
        return false; /* repeated or out of order */
    }
    return true;
}

static bool obs_ok(const landmark_obs_t *o)
{
    return landmark_id_ok(o->id) && o->range_mm >= 0 && o->range_bound_mm >= 0;
}

static void count_bad_elements(explorer_t *ex, const sensor_frame_t *f)
{
    for (uint8_t i = 0; i < f->obs_count; ++i) {
        if (!obs_ok(&f->obs[i])) {
            ex->counters.obs_rejected++;
        }
    }
    for (uint8_t i = 0; i < f->range_count; ++i) {
        if (f->range_mm[i] > f->range_max_mm) {
            ex->counters.beams_rejected++;
        }
    }
}

/* ---- perception: tracks, relations, local maps ------------------------------------------ */

static int32_t obs_landmark_bearing(const landmark_obs_t *o)
{
    /* the landmark seen from the robot: direction (β + 180°) - φ in the robot frame */
    return trig_wrap_bam((int32_t)o->bearing_bam + 32768 - (int32_t)o->heading_bam);
}

/* Rebuild the place-graph edges of one related pair: the next pair of a landmark whose places
 * changed, or, when none did, the next relation round robin. */
static void update_one_pair(explorer_t *ex)
{
    explore_maps_t *m = &ex->maps;
    const uint32_t count = relmap_count(&m->relmap);
    if (ex->edges_slot == MAPS_NO_SLOT) {
        for (uint32_t k = 0; k < m->landmark_count; ++k) {
            if (ex->edges_todo[k]) {
                ex->edges_todo[k] = 0;
                ex->edges_slot = (uint8_t)k;
                ex->edges_cursor = 0;
                break;
            }
        }
    }
    if (ex->edges_slot != MAPS_NO_SLOT) {
        while (ex->edges_cursor < count) {
            const relmap_relation_t *r = relmap_relation_at(&m->relmap, ex->edges_cursor++);
            if (r != NULL && (r->slot_lo == ex->edges_slot || r->slot_hi == ex->edges_slot)) {
                (void)place_graph_update_pair(&m->graph, &m->places, &m->geom, &m->relmap, r->slot_lo, r->slot_hi);
                return;
            }
        }
        ex->edges_slot = MAPS_NO_SLOT; /* every pair of it done */
    }
    const relmap_relation_t *r = relmap_relation_at(&m->relmap, (uint16_t)(ex->pair_cursor++ % count));
    if (r != NULL) {
        (void)place_graph_update_pair(&m->graph, &m->places, &m->geom, &m->relmap, r->slot_lo, r->slot_hi);
    }
}

/* Apply the frame's range ring to slot k's grid from the robot's pose there; the grid counts
 * as changed when any cell was updated. */
static void map_ring(explorer_t *ex, const sensor_frame_t *f, uint8_t k)
{
    explore_maps_t *m = &ex->maps;
    for (uint32_t b = 0; b < f->range_count; ++b) {
        const int32_t angle = (int32_t)((b * 65536u) / f->range_count);
        const int32_t r = f->range_mm[b] > f->range_max_mm ? f->range_max_mm : f->range_mm[b];
        polar_update_result_t res;
        (void)polar_grid_update_beam(&m->grid[k], &m->geom, &ex->lm[k].track.pose, angle, r,
                                     r < f->range_max_mm, &res);
        if (res.full + res.half > 0u) {
            ex->grid_dirty[k] = 1;
        }
    }
}

static void perceive(explorer_t *ex, const sensor_frame_t *f)
{
    explore_maps_t *m = &ex->maps;
    const uint32_t frame = ex->counters.frames;
    for (uint32_t k = 0; k < m->landmark_count; ++k) {
        ex->lm[k].in_view = 0;
        nav_track_odometry(&ex->lm[k].track, f->odom_dx_mm, f->odom_dy_mm, f->odom_dtheta_bam);
    }
    uint8_t seen_slot[EXPLORE_MAX_OBSERVATIONS];
    ipose_t seen_pose[EXPLORE_MAX_OBSERVATIONS];
    uint32_t seen = 0;
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        uint8_t slot;
        ipose_t meas;
        if (!obs_ok(o) || maps_landmark_slot(m, o->id, true, &slot) != EXPLORE_OK ||
            relmap_robot_in_landmark(o->range_mm, o->range_bound_mm, o->bearing_bam, o->bearing_bound_bam,
                                     o->heading_bam, o->heading_bound_bam, &meas) != EXPLORE_OK) {
            continue; /* a full landmark list is counted by maps */
        }
        explorer_landmark_t *l = &ex->lm[slot];
        if (l->state == EXPLORER_LANDMARK_UNSEEN || l->state == EXPLORER_LANDMARK_LOST) {
            l->state = EXPLORER_LANDMARK_SEEN;
            l->reason = EXPLORER_REASON_NONE;
        }
        l->in_view = 1;
        if (l->sightings < UINT16_MAX) {
            l->sightings++;
        }
        nav_track_sighting(&l->track, &meas, frame);
        seen_slot[seen] = slot;
        seen_pose[seen] = meas;
        seen++;
    }
    /* relations between every pair seen together (§4.2) */
    for (uint32_t a = 0; a < seen; ++a) {
        for (uint32_t b = a + 1u; b < seen; ++b) {
            if (seen_slot[a] != seen_slot[b]) {
                (void)relmap_observe_pair(&m->relmap, seen_slot[a], &seen_pose[a], seen_slot[b], &seen_pose[b]);
            }
        }
    }
    if (m->landmark_count == 0u) {
        return;
    }
    /* one local map a step gets the range ring, round robin over the landmarks in view */
    const uint32_t n = m->landmark_count;
    for (uint32_t step = 0; step < n; ++step) {
        const uint32_t k = (ex->place_cursor + step) % n;
        if (!ex->lm[k].in_view) {
            continue;
        }
        map_ring(ex, f, (uint8_t)k);
        break;
    }
    /* visibility: recognised here, or not recognised where the pose is known (§4.1) */
    for (uint32_t k = 0; k < n; ++k) {
        if (ex->lm[k].track.valid) {
            polar_update_result_t res;
            if (ex->lm[k].in_view) {
                (void)polar_grid_mark_sightline(&m->grid[k], &m->geom, &ex->lm[k].track.pose, &res);
            } else {
                (void)polar_grid_mark_visibility(&m->grid[k], &m->geom, &ex->lm[k].track.pose, false, &res);
            }
            if (res.full + res.half > 0u) {
                ex->grid_dirty[k] = 1;
            }
        }
    }
    /* places of one changed landmark every PLACES_EVERY frames; every PAIRS_EVERY frames in
     * between, the place-graph edges of one related pair (§4.2): first the pairs of landmarks
     * whose places changed (their old edges were pruned), else round robin over the relations */
    if (frame % PLACES_EVERY == 0u) {
        for (uint32_t step = 0; step < n; ++step) {
            const uint8_t k = (uint8_t)((ex->places_next + step) % n);
            if (ex->grid_dirty[k]) {
                ex->places_next = (uint8_t)((k + 1u) % n); /* round robin over the changed ones */
                ex->grid_dirty[k] = 0;
                (void)places_recompute(&m->places, k, &m->grid[k], &m->geom);
                (void)place_graph_prune(&m->graph, &m->places);
                ex->edges_todo[k] = 1;
                break;
            }
        }
    } else if (frame % PAIRS_EVERY == 0u && relmap_count(&m->relmap) > 0u) {
        update_one_pair(ex);
    }
    ex->place_cursor++;
}

/* ---- the state machine ------------------------------------------------------------------ */

static void set_state(explorer_t *ex, explorer_state_t s)
{
    ex->state = s;
    ex->state_frames = 0;
}

/* Give landmark k a pose track carried from one whose pose is known, through the relations. */
static void carry_track(explorer_t *ex, uint32_t k)
{
    explorer_landmark_t *l = &ex->lm[k];
    for (uint32_t j = 0; j < ex->maps.landmark_count && !l->track.valid; ++j) {
        ipose_t carried;
        if (j != k && ex->lm[j].track.valid &&
            relmap_carry_pose(&ex->maps.relmap, (uint8_t)j, &ex->lm[j].track.pose, (uint8_t)k, &carried) == EXPLORE_OK &&
            interval_width(carried.x) < NAV_TRACK_MAX_WIDTH_MM && interval_width(carried.y) < NAV_TRACK_MAX_WIDTH_MM) {
            l->track.pose = carried;
            l->track.valid = 1;
        }
    }
}

/* The robot's position in slot k's frame (the middle of its track) and its cell there. */
static bool robot_cell(const explorer_t *ex, uint8_t k, geom_point_t *pt, uint16_t *cell)
{
    const nav_track_t *t = &ex->lm[k].track;
    if (!t->valid) {
        return false;
    }
    pt->x_mm = interval_mid(t->pose.x);
    pt->y_mm = interval_mid(t->pose.y);
    return polar_point_to_cell(&ex->maps.geom, *pt, cell) == EXPLORE_OK;
}

/* The place of slot k's grid the robot is in: the one holding its cell, or else one of the
 * cell's four neighbours (the robot's own cell may still be undecided). */
static bool robot_place(const explorer_t *ex, uint8_t k, place_handle_t *out)
{
    geom_point_t pt;
    uint16_t cell;
    if (!ex->lm[k].in_view || !robot_cell(ex, k, &pt, &cell)) {
        return false;
    }
    if (places_find_cell(&ex->maps.places, k, cell, out) == EXPLORE_OK) {
        return true;
    }
    for (uint32_t d = 0; d < 4u; ++d) {
        uint16_t nb;
        if (polar_cell_neighbor(cell, (polar_dir_t)d, &nb) &&
            places_find_cell(&ex->maps.places, k, nb, out) == EXPLORE_OK) {
            return true;
        }
    }
    /* not in one yet (places lag the map): the place of k whose centre is nearest, when near */
    int64_t best = (int64_t)START_PLACE_NEAR_MM * START_PLACE_NEAR_MM;
    bool found = false;
    for (uint32_t q = 0; q < EXPLORE_MAX_PLACES; ++q) {
        const place_t *pl = &ex->maps.places.place[q];
        if (pl->landmark != k) {
            continue;
        }
        const int64_t dx = (int64_t)pl->centroid.x_mm - pt.x_mm, dy = (int64_t)pl->centroid.y_mm - pt.y_mm;
        if (dx * dx + dy * dy < best) {
            best = dx * dx + dy * dy;
            out->index = (uint8_t)q;
            out->generation = pl->generation;
            found = true;
        }
    }
    return found;
}

/* Distance from a place's centroid to its landmark, mm: the last walk of a plan ending there. */
static uint64_t place_reach_mm(const place_t *q)
{
    return geom_isqrt64((uint64_t)((int64_t)q->centroid.x_mm * q->centroid.x_mm +
                                   (int64_t)q->centroid.y_mm * q->centroid.y_mm));
}

/* Place-graph path costs (§4.3) from every place the robot is in to every landmark still to
 * visit, into cost[slot] (UINT64_MAX where no path is known), and the best start and goal place
 * for `target` into *start / *goal (false when there is none; MAPS_NO_SLOT asks for costs only). */
static bool graph_costs(explorer_t *ex, uint64_t *cost, uint8_t target, place_handle_t *start,
                        place_handle_t *goal)
{
    explore_maps_t *m = &ex->maps;
    uint64_t best = UINT64_MAX;
    uint64_t pc[EXPLORE_MAX_PLACES];
    for (uint32_t k = 0; k < m->landmark_count; ++k) {
        cost[k] = UINT64_MAX;
    }
    for (uint32_t s = 0; s < m->landmark_count; ++s) {
        place_handle_t hs;
        if (!robot_place(ex, (uint8_t)s, &hs) ||
            place_graph_costs(&m->graph, &m->places, &m->scratch.global, hs, pc) != EXPLORE_OK) {
            continue;
        }
        for (uint32_t q = 0; q < EXPLORE_MAX_PLACES; ++q) {
            const place_t *pl = &m->places.place[q];
            if (pc[q] == GRAPH_PLAN_UNREACHABLE || pl->landmark == PLACES_NO_LANDMARK) {
                continue;
            }
            const uint8_t t = pl->landmark;
            uint64_t c = pc[q] + place_reach_mm(pl);
            if (t == s) {
                int32_t d, b;
                nav_track_landmark(&ex->lm[t].track, &d, &b); /* in its own place: as the crow flies */
                c = (uint64_t)d;
            }
            if (c < cost[t]) {
                cost[t] = c;
            }
            if (t == target && c < best) {
                best = c;
                *start = hs;
                goal->index = (uint8_t)q;
                goal->generation = pl->generation;
            }
        }
    }
    return best != UINT64_MAX;
}

/* The landmark still to visit that is nearest by place-graph path cost; those the graph does not
 * reach yet are weighed by the distance their track gives, half again, plus a charge.
 * MAPS_NO_SLOT when none is left. */
static uint8_t select_target(explorer_t *ex)
{
    uint64_t cost[EXPLORE_MAX_LANDMARKS];
    place_handle_t hs, hg;
    (void)graph_costs(ex, cost, MAPS_NO_SLOT, &hs, &hg);
    uint8_t best = MAPS_NO_SLOT;
    uint64_t best_c = UINT64_MAX;
    bool by_graph = false;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (l->state != EXPLORER_LANDMARK_SEEN) {
            continue;
        }
        if (l->travels >= TRAVEL_MAX_TRIES) {
            l->state = EXPLORER_LANDMARK_UNREACHABLE; /* travelled for often, never got there */
            l->reason = EXPLORER_REASON_NO_PATH;
            continue;
        }
        if (!l->track.valid) {
            carry_track(ex, k);
        }
        if (!l->track.valid) {
            continue;
        }
        uint64_t c = cost[k];
        const bool graph = c != UINT64_MAX;
        if (!graph) {
            int32_t d, b;
            nav_track_landmark(&l->track, &d, &b);
            c = (uint64_t)d * 3u / 2u + UNPLANNED_CHARGE_MM;
        }
        if (c < best_c) {
            best_c = c;
            best = (uint8_t)k;
            by_graph = graph;
        }
    }
    if (best != MAPS_NO_SLOT) {
        ex->lm[best].travels++;
        ex->travel_counters.selections++;
        ex->travel_counters.selected_by_graph += by_graph ? 1u : 0u;
    }
    return best;
}

/* ---- travel: global plan over the place graph, local plans through the grids (§4.3) ------- */

/* Set up stage `k` of the route: its grid's goal cells. For a hand-over stage, the intersection
 * region of the edge to the next place; for the last stage of a route that the place graph could
 * not plan (`reach`), every place cell of the target's grid: where the target is in sight.
 * False when the edge is gone or the target has no place. */
static bool begin_stage(explorer_t *ex, uint8_t k)
{
    explore_maps_t *m = &ex->maps;
    explorer_route_t *r = &ex->route;
    r->stage = k;
    r->have_path = 0;
    r->local_tries = 0;
    r->stage_frames = 0;
    memset(r->goal, 0, sizeof r->goal);
    if (r->reach && k + 1u == r->stage_count) {
        bool any = false;
        for (uint32_t q = 0; q < EXPLORE_MAX_PLACES; ++q) {
            const place_t *pl = &m->places.place[q];
            if (pl->landmark == r->landmark[k]) {
                for (uint32_t byte = 0; byte < GRID_PLAN_CELL_BYTES; ++byte) {
                    r->goal[byte] = (uint8_t)(r->goal[byte] | pl->cells[byte]);
                }
                any = true;
            }
        }
        return any;
    }
    const place_edge_t *e = NULL;
    if (place_graph_lookup(&m->graph, r->edge[k], &e) != EXPLORE_OK) {
        return false;
    }
    memcpy(r->goal, e->region, sizeof r->goal);
    return true;
}

/* Plan the way to the target from where the robot is (§4.3). PLANNED when the place graph gives
 * a chain of two or more places (the sensor plan), or, when it gives none, a local plan through
 * the target's own grid to where it is in sight; DIRECT when the robot is in a place of the
 * target already; REACTIVE (counted) when no plan can be made, or after GLOBAL_TRIES_MAX. */
static void plan_route(explorer_t *ex)
{
    explore_maps_t *m = &ex->maps;
    explorer_route_t *r = &ex->route;
    uint64_t cost[EXPLORE_MAX_LANDMARKS];
    place_handle_t hs, hg;
    graph_plan_path_t path;
    place_edge_handle_t edges[EXPLORE_MAX_PLAN_STEPS];
    r->stage = 0;
    r->stage_count = 0;
    r->have_path = 0;
    r->reach = 0;
    r->cost_mm = 0;
    if (r->global_tries >= GLOBAL_TRIES_MAX) {
        r->mode = EXPLORER_TRAVEL_REACTIVE;
        ex->travel_counters.reactive_fallbacks++;
        return;
    }
    if (r->global_tries > 0u) {
        ex->travel_counters.global_replans++;
    }
    r->global_tries++;
    const uint8_t t = ex->target;
    if (ex->lm[t].in_view) {
        r->mode = EXPLORER_TRAVEL_DIRECT; /* in sight of it */
        return;
    }
    if (graph_costs(ex, cost, t, &hs, &hg) &&
        place_graph_plan(&m->graph, &m->places, &m->scratch.global, hs, hg, &path, edges) == EXPLORE_OK) {
        ex->travel_counters.global_plans++;
        if (path.count < 2u) {
            r->mode = EXPLORER_TRAVEL_DIRECT;
            return;
        }
        r->stage_count = path.count;
        r->cost_mm = path.cost > UINT32_MAX ? UINT32_MAX : (uint32_t)path.cost;
        for (uint32_t k = 0; k < path.count; ++k) {
            r->place[k].index = path.node[k];
            r->place[k].generation = m->places.place[path.node[k]].generation;
            r->landmark[k] = m->places.place[path.node[k]].landmark;
            if (k + 1u < path.count) {
                r->edge[k] = edges[k];
            }
        }
        r->stage_count = (uint8_t)(path.count - 1u); /* the last place is the target's: DIRECT there */
    } else {
        /* the place graph does not reach it yet: plan through its own grid to its places */
        r->reach = 1;
        r->stage_count = 1;
        r->landmark[0] = t;
    }
    r->mode = EXPLORER_TRAVEL_PLANNED;
    if (!begin_stage(ex, 0)) {
        r->mode = EXPLORER_TRAVEL_REACTIVE;
        ex->travel_counters.reactive_fallbacks++;
    }
}

/* The current stage cannot be completed: mark its edge blocked and plan again. */
static void replan_global(explorer_t *ex)
{
    explorer_route_t *r = &ex->route;
    if (!r->reach || r->stage + 1u < r->stage_count) {
        (void)place_graph_block_edge(&ex->maps.graph, r->edge[r->stage]);
    }
    plan_route(ex);
}

/* Head for point `p` (slot k's frame, mm) from the robot's pose there. */
static nav_cmd_t go_to_point(const explorer_t *ex, uint8_t k, geom_point_t p)
{
    const ipose_t *pose = &ex->lm[k].track.pose;
    const int64_t vx = (int64_t)p.x_mm - interval_mid(pose->x);
    const int64_t vy = (int64_t)p.y_mm - interval_mid(pose->y);
    const int32_t th = interval_mid(pose->theta);
    const int64_t c = trig_cos(th), sn = trig_sin(th);
    const int32_t dx = (int32_t)interval_shr_floor(c * vx + sn * vy, TRIG_SHIFT);
    const int32_t dy = (int32_t)interval_shr_floor(c * vy - sn * vx, TRIG_SHIFT);
    return nav_go_to(&ex->nav, dx, dy);
}

/* One step along the current stage of a PLANNED route: the local plan through the stage's grid
 * to its goal cells, replanned locally when something blocks the way and globally when the stage
 * cannot be completed. Returns false when the route has just left PLANNED (the caller then
 * travels directly or reactively this step). */
static bool follow_route(explorer_t *ex, const sensor_frame_t *f, nav_cmd_t *out)
{
    explore_maps_t *m = &ex->maps;
    explorer_route_t *r = &ex->route;
    while (r->mode == EXPLORER_TRAVEL_PLANNED) {
        if (ex->lm[ex->target].in_view) {
            r->mode = EXPLORER_TRAVEL_DIRECT; /* in sight of it: straight there */
            return false;
        }
        const uint8_t k = r->landmark[r->stage];
        if (!ex->lm[k].track.valid) {
            carry_track(ex, k);
        }
        geom_point_t pt;
        uint16_t cell;
        if (!robot_cell(ex, k, &pt, &cell) || ++r->stage_frames > STAGE_MAX_FRAMES) {
            replan_global(ex);
            continue;
        }
        bool at_end = false;
        if (r->have_path) {
            uint16_t wp = r->waypoint;
            (void)grid_plan_next_waypoint(&r->path, r->waypoint, pt, WAYPOINT_REACH_MM, &wp);
            r->waypoint = wp;
            at_end = wp >= r->path.count && r->path.count == r->path.path_cells; /* a whole path, done */
        }
        place_handle_t next;
        const bool last = r->stage + 1u >= r->stage_count;
        const bool in_next = !last && robot_place(ex, r->landmark[r->stage + 1u], &next) &&
                             next.index == r->place[r->stage + 1u].index;
        if (at_end || in_next || (r->goal[cell >> 3] & (uint8_t)(1u << (cell & 7u))) != 0u) {
            ex->travel_counters.stages_done++; /* at the hand-over: watch the next landmark */
            if (last) {
                r->mode = EXPLORER_TRAVEL_DIRECT;
                return false;
            }
            if (!begin_stage(ex, (uint8_t)(r->stage + 1u))) {
                plan_route(ex);
            }
            continue;
        }
        if (r->have_path && r->waypoint < r->path.count) {
            const geom_point_t w = r->path.points[r->waypoint];
            const int64_t dx = (int64_t)w.x_mm - pt.x_mm, dy = (int64_t)w.y_mm - pt.y_mm;
            const int32_t dist = (int32_t)geom_isqrt64((uint64_t)(dx * dx + dy * dy));
            const int32_t bearing = trig_wrap_bam(geom_atan2_bam((int32_t)dy, (int32_t)dx) -
                                                  interval_mid(ex->lm[k].track.pose.theta));
            const int32_t clear = nav_min_range(f, bearing - DEG(20), bearing + DEG(20));
            if (f->bumper || (clear < ex->def.robot_radius_mm + BLOCKED_GAP_MM && clear < dist)) {
                r->have_path = 0; /* a new obstacle on the way: replan locally */
                ex->travel_counters.local_replans++;
                map_ring(ex, f, k); /* the obstacle must be in the grid the planner searches */
                ex->grid_dirty[k] = 1;
                *out = nav_follow_right(&ex->nav, f); /* step away from it meanwhile */
                return true;
            }
            *out = go_to_point(ex, k, w);
            return true;
        }
        if (r->local_tries >= LOCAL_TRIES_MAX) {
            replan_global(ex);
            continue;
        }
        r->local_tries++;
        grid_plan_def_t def = grid_plan_default_def();
        def.clearance_mm = ex->def.robot_radius_mm;
        const explore_status_t st = grid_plan_shortest(&m->scratch.local, &def, &m->geom, &m->grid[k], cell,
                                                       r->goal, 0u, &r->path);
        ex->travel_counters.local_plans++;
        if (st != EXPLORE_OK && st != EXPLORE_ERR_FULL) {
            replan_global(ex); /* no way through this grid to the hand-over */
            continue;
        }
        r->have_path = 1;
        r->waypoint = 1;
    }
    return false;
}

static void begin_circuit(explorer_t *ex)
{
    ex->circuit_turn_bam = 0;
    ex->circuit_path_mm = 0;
    ex->circuit_x_mm = 0;
    ex->circuit_y_mm = 0;
    ex->circuit_th_bam = 0;
    ex->circuit_wall_frames = 0;
    ex->anchor = ex->target;
    if (ex->anchor != MAPS_NO_SLOT && ex->lm[ex->anchor].track.valid) {
        ex->anchor_start.x_mm = interval_mid(ex->lm[ex->anchor].track.pose.x);
        ex->anchor_start.y_mm = interval_mid(ex->lm[ex->anchor].track.pose.y);
        ex->anchor_start_width_mm = (int32_t)(interval_width(ex->lm[ex->anchor].track.pose.x) +
                                              interval_width(ex->lm[ex->anchor].track.pose.y));
    }
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        ex->lm[k].closest_mm = -1;
        ex->lm[k].closest_inside = 0;
    }
    set_state(ex, EXPLORER_STATE_CIRCUMNAVIGATE);
}

/* Keep each landmark in view's closest approach and whether the boundary lay between (§3). */
static void record_closest(explorer_t *ex, const sensor_frame_t *f)
{
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        uint8_t slot;
        if (!obs_ok(o) || maps_landmark_find(&ex->maps, o->id, &slot) != EXPLORE_OK) {
            continue;
        }
        explorer_landmark_t *l = &ex->lm[slot];
        if (l->closest_mm >= 0 && o->range_mm >= l->closest_mm) {
            continue;
        }
        const int32_t a = obs_landmark_bearing(o);
        const bool on_boundary_side = a <= -DEG(20) && a >= -DEG(160); /* the right: the followed side */
        /* the beam towards it ends at the landmark (on the boundary it lies on), and that
         * boundary is the one followed: near the robot, not another obstacle across a gap */
        const int32_t beam = nav_range_toward(f, a);
        const bool beam_meets_it = beam <= o->range_mm + INSIDE_BEAM_MARGIN_MM &&
                                   beam <= 2 * ex->nav.follow_mm + INSIDE_BEAM_MARGIN_MM;
        l->closest_mm = o->range_mm;
        l->closest_inside = (uint8_t)(on_boundary_side && beam_meets_it);
    }
}

/* The landmark that names the circled obstacle: the target when it was found inside, else the
 * inside landmark the robot passed nearest (the one most surely on the boundary followed). */
static int32_t circuit_reference(const explorer_t *ex)
{
    if (ex->target != MAPS_NO_SLOT && ex->lm[ex->target].closest_mm >= 0 && ex->lm[ex->target].closest_inside) {
        return maps_landmark_id(&ex->maps, ex->target);
    }
    int32_t best = -1, best_mm = INT32_MAX;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        const explorer_landmark_t *l = &ex->lm[k];
        if (l->closest_mm >= 0 && l->closest_inside && l->closest_mm < best_mm) {
            best_mm = l->closest_mm;
            best = maps_landmark_id(&ex->maps, (uint8_t)k);
        }
    }
    return best;
}

static void finish_circuit(explorer_t *ex, bool closed)
{
    const int32_t reference = circuit_reference(ex);
    bool target_inside = false;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (closed && l->closest_mm >= 0 && l->closest_inside && l->state != EXPLORER_LANDMARK_VISITED) {
            l->state = EXPLORER_LANDMARK_VISITED;
            l->reason = EXPLORER_REASON_NONE;
            l->inside_of = reference;
        }
        if (k == ex->target && l->state == EXPLORER_LANDMARK_VISITED) {
            target_inside = true;
        }
    }
    if (ex->target != MAPS_NO_SLOT && !target_inside) {
        explorer_landmark_t *t = &ex->lm[ex->target];
        t->attempts++;
        if (!closed) {
            t->state = EXPLORER_LANDMARK_UNREACHABLE;
            t->reason = EXPLORER_REASON_BLOCKED;
        } else if (t->attempts >= MAX_ATTEMPTS) {
            t->state = EXPLORER_LANDMARK_UNREACHABLE;
            t->reason = EXPLORER_REASON_GAVE_UP;
        }
    }
    ex->target = MAPS_NO_SLOT;
    set_state(ex, EXPLORER_STATE_SELECT);
}

static bool circuit_closed(const explorer_t *ex)
{
    if (ex->circuit_path_mm < CIRCUIT_MIN_PATH_MM ||
        ex->circuit_wall_frames * 2u < ex->state_frames) {
        return false; /* not long enough, or not along a boundary for most of the way */
    }
    const int32_t turn = ex->circuit_turn_bam < 0 ? -ex->circuit_turn_bam : ex->circuit_turn_bam;
    if (turn < DEG(330)) {
        return false;
    }
    if (turn >= DEG(690)) {
        return true; /* two full turns of heading along a boundary: round it, whatever the estimates say */
    }
    if (ex->anchor != MAPS_NO_SLOT && ex->lm[ex->anchor].in_view) {
        /* in the frame of the landmark seen at the start; the tolerance grows with how well
         * the two positions are known (half the mean width of each box) */
        const nav_track_t *t = &ex->lm[ex->anchor].track;
        const int64_t dx = (int64_t)interval_mid(t->pose.x) - ex->anchor_start.x_mm;
        const int64_t dy = (int64_t)interval_mid(t->pose.y) - ex->anchor_start.y_mm;
        const int64_t tol = CIRCUIT_CLOSE_MM + ex->anchor_start_width_mm / 4 +
                            ((int64_t)interval_width(t->pose.x) + interval_width(t->pose.y)) / 4;
        return dx * dx + dy * dy <= tol * tol;
    }
    /* fallback: odometry alone */
    const int64_t dx = ex->circuit_x_mm, dy = ex->circuit_y_mm;
    return dx * dx + dy * dy <= (int64_t)CIRCUIT_CLOSE_MM * CIRCUIT_CLOSE_MM;
}

static void integrate_circuit_odometry(explorer_t *ex, const sensor_frame_t *f)
{
    const int32_t c = trig_cos(ex->circuit_th_bam), s = trig_sin(ex->circuit_th_bam);
    ex->circuit_x_mm += (int32_t)interval_shr_floor((int64_t)c * f->odom_dx_mm - (int64_t)s * f->odom_dy_mm, TRIG_SHIFT);
    ex->circuit_y_mm += (int32_t)interval_shr_floor((int64_t)s * f->odom_dx_mm + (int64_t)c * f->odom_dy_mm, TRIG_SHIFT);
    ex->circuit_th_bam = trig_wrap_bam(ex->circuit_th_bam + f->odom_dtheta_bam);
    ex->circuit_turn_bam += f->odom_dtheta_bam;
    ex->circuit_path_mm += (int32_t)geom_isqrt64((uint64_t)((int64_t)f->odom_dx_mm * f->odom_dx_mm +
                                                            (int64_t)f->odom_dy_mm * f->odom_dy_mm));
}

static bool search_decided(explorer_t *ex)
{
    if (ex->def.mode != EXPLORER_MODE_SEARCH) {
        return false;
    }
    uint8_t slot;
    if (maps_landmark_find(&ex->maps, ex->def.search_target, &slot) == EXPLORE_OK &&
        ex->lm[slot].sightings >= SEARCH_CONFIRM) {
        ex->search_result = EXPLORER_SEARCH_FOUND;
        return true;
    }
    return false;
}

static nav_cmd_t think(explorer_t *ex, const sensor_frame_t *f)
{
    nav_cmd_t stop = {0, 0};
    ex->state_frames++;
    if (search_decided(ex)) {
        set_state(ex, EXPLORER_STATE_DONE);
    }
    switch (ex->state) {
    case EXPLORER_STATE_IDLE:
    case EXPLORER_STATE_STOPPED:
    case EXPLORER_STATE_SELECT: {
        ex->target = select_target(ex);
        ex->bug_following = 0;
        ex->travel_frames = 0;
        if (ex->target != MAPS_NO_SLOT) {
            set_state(ex, EXPLORER_STATE_TRAVEL);
            ex->route.global_tries = 0;
            plan_route(ex);
        } else if (ex->maps.landmark_count == 0u) {
            set_state(ex, EXPLORER_STATE_APPROACH); /* nothing seen yet: wander to the nearest boundary */
        } else {
            for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
                if (ex->lm[k].state == EXPLORER_LANDMARK_SEEN) {
                    ex->lm[k].state = EXPLORER_LANDMARK_LOST;
                    ex->lm[k].reason = EXPLORER_REASON_NOT_REACQUIRED;
                }
            }
            if (ex->def.mode == EXPLORER_MODE_SEARCH) {
                ex->search_result = EXPLORER_SEARCH_ABSENT;
            }
            set_state(ex, EXPLORER_STATE_DONE);
        }
        return stop;
    }
    case EXPLORER_STATE_APPROACH:
        if (ex->target != MAPS_NO_SLOT) {
            /* head for the landmark until the boundary of its obstacle is right ahead; the
             * circuit then starts by turning left, which puts the boundary on the right */
            explorer_landmark_t *t = &ex->lm[ex->target];
            if (!t->track.valid || ex->state_frames > 300u) {
                set_state(ex, EXPLORER_STATE_SELECT);
                return stop;
            }
            int32_t d, b;
            nav_track_landmark(&t->track, &d, &b);
            if (nav_blocked_ahead(f, ex->nav.follow_mm + 150) || d < ex->def.robot_radius_mm + 100) {
                begin_circuit(ex);
                return nav_follow_right(&ex->nav, f);
            }
            return nav_go_toward(&ex->nav, d, b);
        }
        /* wander: straight ahead until blocked, then round whatever it is, until a landmark shows */
        if (ex->maps.landmark_count > 0u) {
            set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        if (ex->bug_following || nav_blocked_ahead(f, ex->nav.follow_mm + 150)) {
            ex->bug_following = 1;
            return nav_follow_right(&ex->nav, f);
        }
        return nav_go_to(&ex->nav, 1000, 0);
    case EXPLORER_STATE_TRAVEL: {
        explorer_landmark_t *t = &ex->lm[ex->target];
        if (t->state == EXPLORER_LANDMARK_SEEN && !t->track.valid) {
            carry_track(ex, ex->target); /* its pose grew too wide: carry it again from one in view */
        }
        if (t->state != EXPLORER_LANDMARK_SEEN || !t->track.valid) {
            set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        if (t->travel_frames < UINT16_MAX) {
            t->travel_frames++;
        }
        if (++ex->travel_frames > TRAVEL_MAX_FRAMES || t->travel_frames > TRAVEL_MAX_FRAMES) {
            t->state = EXPLORER_LANDMARK_UNREACHABLE;
            t->reason = EXPLORER_REASON_NO_PATH;
            set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        int32_t d, b;
        nav_track_landmark(&t->track, &d, &b);
        if (d < ex->nav.follow_mm + APPROACH_EXTRA_MM) {
            set_state(ex, EXPLORER_STATE_APPROACH); /* close in until its obstacle is ahead */
            return stop;
        }
        nav_cmd_t planned;
        if (ex->route.mode == EXPLORER_TRAVEL_PLANNED && follow_route(ex, f, &planned)) {
            return planned;
        }
        const int32_t ahead = nav_range_toward(f, b);
        if (ex->bug_following) {
            ex->bug_path_mm += (int32_t)geom_isqrt64((uint64_t)((int64_t)f->odom_dx_mm * f->odom_dx_mm +
                                                                (int64_t)f->odom_dy_mm * f->odom_dy_mm));
        }
        if (!ex->bug_following && nav_blocked_ahead(f, ex->nav.follow_mm + 150) && d > ex->nav.follow_mm + APPROACH_EXTRA_MM) {
            ex->bug_following = 1; /* something in the way: round it, bug-style */
            ex->bug_hit_dist_mm = d;
            ex->bug_path_mm = 0;
        } else if (ex->bug_following && (d < ex->bug_hit_dist_mm - 200 || ex->bug_path_mm > BUG_LEAVE_PATH_MM) &&
                   (ahead >= d || ahead >= 1500) && b > -DEG(100) && b < DEG(100)) {
            /* the way to it is clear, and it is nearer than where the obstacle was met, or the
             * boundary has been followed for a while (the travel may have begun beside it) */
            ex->bug_following = 0;
        }
        if (ex->bug_following) {
            return nav_follow_right(&ex->nav, f);
        }
        return nav_go_toward(&ex->nav, d, b);
    }
    case EXPLORER_STATE_CIRCUMNAVIGATE:
        integrate_circuit_odometry(ex, f);
        if (nav_min_range(f, -DEG(135), DEG(30)) < 2 * ex->nav.follow_mm) {
            ex->circuit_wall_frames++;
        }
        record_closest(ex, f);
        if (circuit_closed(ex)) {
            finish_circuit(ex, true);
            return stop;
        }
        if (ex->circuit_path_mm > CIRCUIT_MAX_PATH_MM) {
            finish_circuit(ex, false);
            return stop;
        }
        return nav_follow_right(&ex->nav, f);
    case EXPLORER_STATE_DONE:
    case EXPLORER_STATE_FAULT:
    default:
        return stop;
    }
}

explore_status_t explorer_step(explorer_t *ex, const sensor_frame_t *frame, motion_cmd_t *out)
{
    if (ex == NULL || frame == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    out->seq = frame->seq;
    out->v_mm_s = 0;
    out->omega_bam_s = 0;
    if (!frame_is_sane(ex, frame)) {
        ex->counters.frames_rejected++;
        out->state = (uint8_t)ex->state;
        return EXPLORE_ERR_BAD_INPUT;
    }
    ex->counters.frames++;
    ex->last_seq = frame->seq;
    ex->have_frame = 1;
    count_bad_elements(ex, frame);
    if (ex->def.mode == EXPLORER_MODE_HOLD) {
        ex->state = EXPLORER_STATE_STOPPED;
        out->state = (uint8_t)ex->state;
        return EXPLORE_OK;
    }
    perceive(ex, frame);
    const nav_cmd_t c = think(ex, frame);
    out->v_mm_s = c.v_mm_s;
    out->omega_bam_s = c.omega_bam_s;
    out->state = (uint8_t)ex->state;
    return EXPLORE_OK;
}

const explorer_counters_t *explorer_counters(const explorer_t *ex)
{
    return &ex->counters;
}

uint32_t explorer_landmark_count(const explorer_t *ex)
{
    if (ex == NULL) {
        return 0;
    }
    uint32_t n = ex->maps.landmark_count;
    uint8_t slot;
    if (ex->def.mode == EXPLORER_MODE_SEARCH &&
        maps_landmark_find(&ex->maps, ex->def.search_target, &slot) != EXPLORE_OK &&
        n < EXPLORE_MAX_LANDMARKS) {
        n++; /* the search target, never seen */
    }
    return n;
}

explore_status_t explorer_landmark(const explorer_t *ex, uint32_t k, explorer_landmark_report_t *out)
{
    if (ex == NULL || out == NULL || k >= explorer_landmark_count(ex)) {
        return EXPLORE_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    if (k >= ex->maps.landmark_count) {
        out->id = ex->def.search_target;
        out->state = EXPLORER_LANDMARK_UNSEEN;
        out->inside_of = -1;
        out->closest_mm = -1;
        return EXPLORE_OK;
    }
    const explorer_landmark_t *l = &ex->lm[k];
    out->id = (uint16_t)maps_landmark_id(&ex->maps, (uint8_t)k);
    out->state = l->state;
    out->reason = l->reason;
    out->inside_of = l->inside_of;
    out->closest_mm = l->closest_mm;
    return EXPLORE_OK;
}

explorer_search_result_t explorer_search_result(const explorer_t *ex)
{
    return ex == NULL ? EXPLORER_SEARCH_NONE : (explorer_search_result_t)ex->search_result;
}

explorer_state_t explorer_state(const explorer_t *ex)
{
    return ex == NULL ? EXPLORER_STATE_FAULT : ex->state;
}

const explorer_travel_counters_t *explorer_travel_counters(const explorer_t *ex)
{
    return &ex->travel_counters;
}

explore_status_t explorer_travel(const explorer_t *ex, explorer_travel_report_t *out)
{
    if (ex == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    const explorer_route_t *r = &ex->route;
    const bool travelling = ex->state == EXPLORER_STATE_TRAVEL;
    out->mode = travelling ? r->mode : (uint8_t)EXPLORER_TRAVEL_NONE;
    out->target_id = ex->target == MAPS_NO_SLOT ? -1 : maps_landmark_id(&ex->maps, ex->target);
    if (travelling && r->mode == EXPLORER_TRAVEL_PLANNED) {
        out->stage = r->stage;
        out->stage_count = r->stage_count;
        for (uint32_t k = 0; k < r->stage_count; ++k) {
            out->landmark_id[k] = (uint16_t)maps_landmark_id(&ex->maps, r->landmark[k]);
        }
        out->plan_cost_mm = r->cost_mm;
        if (r->have_path) {
            out->waypoint = r->waypoint;
            out->waypoint_count = r->path.count;
        }
    }
    return EXPLORE_OK;
}
