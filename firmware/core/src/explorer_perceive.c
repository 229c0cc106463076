/*
 * explorer_perceive.c — the explorer's perception, Taylor & Kriegman 1993 §4.1–§4.2: every
 * landmark slot's pose track (carried by odometry, corrected by sightings), the relational map
 * fed with every pair seen together, the local maps fed with the range ring and with
 * visibility, and the budgeted upkeep of places and place-graph edges (one landmark's places
 * every places_every_frames frames; every pairs_every_frames frames in between, the rebuild of
 * one related pair's edges begins, a job that explorer_upkeep does in slices of at most
 * PLACE_GRAPH_PAIR_STEP_CELLS cell tests a step: the expensive work is spread so that one step
 * stays within its budget). Also the pose carries through the relational map (within
 * EXPLORE_CARRY_WORK_PER_STEP a step), and where the robot is in a landmark's frame: its cell
 * and its place (what §4.3's planning starts from).
 */
#include <string.h>

#include "explore/explorer.h"
#include "geom.h"
#include "imath.h"
#include "explorer_internal.h"

/* Begin the rebuild of one related pair's place-graph edges (a pair job, done in slices by
 * explorer_upkeep): the next pair of a landmark whose places changed, or, when none did, the next
 * relation round robin. */
static void begin_one_pair(explorer_impl_t *ex)
{
    explore_maps_t *m = &ex->maps;
    const uint32_t count = relmap_count(&m->relmap);
    if (count == 0u) {
        return; /* no relation, no pair (the caller asks only when there is one) */
    }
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
                (void)place_graph_pair_begin(&m->graph, &m->places, &m->relmap, r->slot_lo, r->slot_hi);
                return;
            }
        }
        ex->edges_slot = MAPS_NO_SLOT; /* every pair of it done */
    }
    const relmap_relation_t *r = relmap_relation_at(&m->relmap, (uint16_t)(ex->pair_cursor++ % count));
    if (r != NULL) {
        (void)place_graph_pair_begin(&m->graph, &m->places, &m->relmap, r->slot_lo, r->slot_hi);
    }
}

/* The work of a step after which the pair job waits for the next one: a local plan, a frontier
 * scan, a selection or a global plan (each of them, with the step's perception, near the step's
 * budget on its own). */
#define UPKEEP_WAITS_FOR (EXPLORER_WORK_GRID_PLAN | EXPLORER_WORK_FRONTIER | EXPLORER_WORK_SELECT | EXPLORER_WORK_GRAPH_PLAN)

void explorer_upkeep(explorer_impl_t *ex)
{
    explore_maps_t *m = &ex->maps;
    if (!place_graph_pair_busy(&m->graph) || (ex->work & UPKEEP_WAITS_FOR) != 0u) {
        return; /* nothing under way, or this step has done its share: on at the next step */
    }
    bool done = false;
    (void)place_graph_pair_step(&m->graph, &m->places, &m->geom, PLACE_GRAPH_PAIR_STEP_CELLS, &done);
    ex->work |= EXPLORER_WORK_PAIRS;
}

/* A range ring into slot k's grid from the robot's pose `pose` there; the grid counts as changed
 * when any cell was updated. */
static void ring_into(explorer_impl_t *ex, uint8_t k, const ipose_t *pose, const uint16_t *range_mm,
                      uint32_t count, uint16_t range_max_mm)
{
    polar_update_result_t res = {0u, 0u, 0u, 0u}; /* left as is when the update is refused */
    (void)polar_grid_update_ring(&ex->maps.grid[k], &ex->maps.geom, pose, range_mm, count, range_max_mm, &res);
    if (res.full + res.half > 0u) {
        ex->grid_dirty[k] = 1;
    }
}

void ex_map_ring(explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k)
{
    ring_into(ex, k, &ex->lm[k].track.pose, f->range_mm, f->range_count, f->range_max_mm);
    if (f->range_count > 0u) {
        ex->work |= EXPLORER_WORK_GRID;
    }
}

void ex_ring_later(explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k)
{
    const uint32_t n = f->range_count <= (uint32_t)EXPLORE_MAX_RANGE_BEAMS ? f->range_count : 0u;
    ex->ring_slot = k;
    ex->ring_count = (uint8_t)n;
    ex->ring_max_mm = f->range_max_mm;
    memcpy(ex->ring_mm, f->range_mm, sizeof ex->ring_mm[0] * n);
    ex->ring_pose = ex->lm[k].track.pose;
    if (n > 0u) {
        ex->work |= EXPLORER_WORK_GRID;
    }
}

void ex_ring_due(explorer_impl_t *ex)
{
    const uint8_t k = ex->ring_slot;
    if (k == MAPS_NO_SLOT) {
        return;
    }
    ex->ring_slot = MAPS_NO_SLOT;
    ring_into(ex, k, &ex->ring_pose, ex->ring_mm, ex->ring_count, ex->ring_max_mm);
}

void ex_ring_due_for(explorer_impl_t *ex, uint8_t k)
{
    if (ex->ring_slot == k) {
        ex_ring_due(ex);
    }
}

void explorer_perceive(explorer_impl_t *ex, const sensor_frame_t *f)
{
    explore_maps_t *m = &ex->maps;
    const uint32_t frame = ex->counters.frames;
    const nav_odometry_t odo = nav_odometry(&ex->def.odom, f->odom_dx_mm, f->odom_dy_mm, f->odom_dtheta_bam);
    for (uint32_t k = 0; k < m->landmark_count; ++k) {
        ex->lm[k].in_view = 0;
        nav_track_odometry_by(&ex->lm[k].track, &odo);
    }
    uint8_t seen_slot[EXPLORE_MAX_OBSERVATIONS];
    ipose_t seen_pose[EXPLORE_MAX_OBSERVATIONS];
    uint32_t seen = 0;
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        uint8_t slot;
        ipose_t meas;
        if (!ex_obs_ok(o) || sensor_frame_obs_repeated(f, i) || /* counted by explorer_step */
            maps_landmark_slot(m, o->id, true, &slot) != EXPLORE_OK ||
            relmap_robot_in_landmark(o->range_mm, o->range_bound_mm, o->bearing_bam, o->bearing_bound_bam,
                                     o->heading_bam, o->heading_bound_bam, &meas) != EXPLORE_OK) {
            continue; /* a full landmark list is counted by maps */
        }
        explorer_landmark_t *l = &ex->lm[slot];
        if (l->state == EXPLORER_LANDMARK_UNSEEN || l->state == EXPLORER_LANDMARK_LOST) {
            l->state = EXPLORER_LANDMARK_SEEN;
            l->reason = EXPLORER_REASON_NONE;
        }
        l->looks = 0; /* seen: its point estimate is fresh, lookouts start again in front of it */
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
    if (relmap_observe_frame(&m->relmap, seen_slot, seen_pose, seen) > 0u) {
        ex->work |= EXPLORER_WORK_RELATIONS;
    }
    if (m->landmark_count == 0u) {
        return;
    }
    /* one local map a step gets the range ring: the grid a frontier trip is planned in, else
     * round robin over the landmarks in view. It goes in after the command (explorer_step_finish)
     * unless the step reads that grid for more than a glance: a local plan or a frontier scan
     * in it (ex_ring_due_for), or a places recompute (below), put it in first; the rest of the
     * step reads this frame's ring itself */
    const uint32_t n = m->landmark_count;
    const bool frontier = ex->state == EXPLORER_STATE_TRAVEL && ex->route.mode == EXPLORER_TRAVEL_FRONTIER &&
                          ex->frontier_slot != MAPS_NO_SLOT && ex->lm[ex->frontier_slot].track.valid;
    if (frontier) {
        ex_ring_later(ex, f, ex->frontier_slot);
    }
    for (uint32_t step = 0; step < n && !frontier; ++step) {
        const uint32_t k = (ex->place_cursor + step) % n;
        if (!ex->lm[k].in_view) {
            continue;
        }
        ex_ring_later(ex, f, (uint8_t)k);
        break;
    }
    /* visibility: recognised here, or not recognised where the pose is known (§4.1) */
    for (uint32_t k = 0; k < n; ++k) {
        if (ex->lm[k].track.valid) {
            polar_update_result_t res = {0u, 0u, 0u, 0u}; /* left as is when the update is refused (off the grid) */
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
    /* places of one changed landmark every places_every_frames; every pairs_every_frames in
     * between (when no rebuild is under way), the rebuild of one related pair's place-graph
     * edges begins (§4.2): first the pairs of landmarks whose places changed (their old edges
     * were pruned), else round robin over the relations */
    if (frame % (uint32_t)ex->def.tuning.places_every_frames == 0u) {
        ex_ring_due(ex); /* places from the grid with this frame's ring in it */
        for (uint32_t step = 0; step < n; ++step) {
            const uint8_t k = (uint8_t)((ex->places_next + step) % n);
            if (ex->grid_dirty[k]) {
                ex->places_next = (uint8_t)((k + 1u) % n); /* round robin over the changed ones */
                ex->grid_dirty[k] = 0;
                (void)places_recompute(&m->places, k, &m->grid[k], &m->geom);
                (void)place_graph_prune(&m->graph, &m->places);
                ex->work |= EXPLORER_WORK_PLACES;
                ex->edges_todo[k] = 1;
                break;
            }
        }
    } else if (frame % (uint32_t)ex->def.tuning.pairs_every_frames == 0u && relmap_count(&m->relmap) > 0u &&
               !place_graph_pair_busy(&m->graph)) {
        begin_one_pair(ex); /* its slices: explorer_upkeep, after the state machine */
    }
    ex->place_cursor++;
}

/* Give landmark k a pose track carried from one whose pose is known, through the relations:
 * robot in k = (k←j) ⊕ robot in j, with k←j the direct relation or the composition along the
 * cheapest chain (relmap_carry_pose), trying the landmarks j with a valid track in slot order
 * until one gives a box narrower than NAV_TRACK_MAX_WIDTH_MM; the first one in view whose box
 * is wider renews k's point estimate instead. The chains from k to every j are searched once,
 * when the first j without a direct relation is tried. Work: each composition counts one unit of
 * the step's EXPLORE_CARRY_WORK_PER_STEP (the chain search RELMAP_MAX_CHAIN_LINKS); when they run
 * out, the attempt stops and the next call goes on with the next j (carry_next[k]). */
bool ex_carry_track(explorer_impl_t *ex, uint32_t k)
{
    explorer_landmark_t *l = &ex->lm[k];
    const relmap_t *map = &ex->maps.relmap;
    const uint32_t budget = (uint32_t)EXPLORE_CARRY_WORK_PER_STEP;
    bool have_chains = false;
    relmap_chains_t chains;
    uint32_t j = ex->carry_next[k];
    for (; j < ex->maps.landmark_count && !l->track.valid; ++j) {
        ipose_t k_from_j;
        ex->work |= EXPLORER_WORK_CARRY;
        if (j == k || !ex->lm[j].track.valid) {
            continue;
        }
        uint32_t links = 1u;
        const bool direct = relmap_relation(map, (uint8_t)k, (uint8_t)j) != NULL;
        if (!direct) {
            if (!have_chains) {
                if (ex->carry_work + (uint32_t)RELMAP_MAX_CHAIN_LINKS > budget) {
                    break; /* this step's carry work is spent: on from j at the next call */
                }
                ex->carry_work += (uint32_t)RELMAP_MAX_CHAIN_LINKS;
                (void)relmap_chains_from(map, (uint8_t)k, &chains);
                have_chains = true;
            }
            uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
            uint8_t n = 0;
            if (relmap_chain_to(&chains, (uint8_t)j, chain, (uint8_t)sizeof chain, &n) != EXPLORE_OK) {
                continue;
            }
            links = n - 1u;
        }
        if (ex->carry_work + links + 1u > budget) {
            break; /* the compositions of this chain and the carry: at the next call */
        }
        ex->carry_work += links + 1u;
        if (direct) {
            (void)relmap_get(map, (uint8_t)k, (uint8_t)j, &k_from_j);
        } else if (relmap_find_from(map, &chains, (uint8_t)j, &k_from_j) != EXPLORE_OK) {
            continue;
        }
        const ipose_t carried = ipose_compose(k_from_j, ex->lm[j].track.pose);
        if (interval_width(carried.x) < NAV_TRACK_MAX_WIDTH_MM && interval_width(carried.y) < NAV_TRACK_MAX_WIDTH_MM) {
            l->track.pose = carried;
            l->track.valid = 1;
            nav_track_set_estimate(&l->track, &carried);
        } else if (!imath_bit_test(ex->carry_renewed, k) && ex->lm[j].in_view) {
            /* too wide to act on, but composed from a landmark in view through the relational
             * map: a better point estimate than dead reckoning since the last sighting */
            nav_track_set_estimate(&l->track, &carried);
            imath_bit_set(ex->carry_renewed, k);
        }
    }
    if (j < ex->maps.landmark_count && !l->track.valid) {
        ex->carry_next[k] = (uint8_t)j;
        return false; /* stopped for the step's work: goes on at the next call */
    }
    ex->carry_next[k] = 0; /* done: the next attempt starts from the first landmark again */
    imath_bit_clear(ex->carry_renewed, k);
    return true;
}

/* The robot's position in slot k's frame (the middle of its track) and its cell there. */
bool ex_robot_cell(const explorer_impl_t *ex, uint8_t k, geom_point_t *pt, uint16_t *cell)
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
bool ex_robot_place(const explorer_impl_t *ex, uint8_t k, place_handle_t *out)
{
    geom_point_t pt;
    uint16_t cell;
    if (!ex->lm[k].in_view || !ex_robot_cell(ex, k, &pt, &cell)) {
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
    const int64_t near_mm = ex->def.tuning.start_place_near_mm;
    int64_t best = near_mm * near_mm;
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
