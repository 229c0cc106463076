/*
 * explorer_frontier.c — looking for landmarks not seen yet, once every landmark seen is done.
 *
 * The paper's loop (Taylor & Kriegman 1993, §3) visits the landmarks it has recognised; a
 * landmark that can only be seen from somewhere the robot never went (inside the mouth of a U,
 * in a room behind a doorway) is never on its list. Before exploration ends, the robot
 * therefore makes frontier trips (after Yamauchi's frontier-based exploration): in the local
 * map (§4.1) of a landmark whose pose it knows, the frontier is the unknown cells (the range ring
 * never said free or occupied) next to free ones, within frontier_range_mm of the landmark and at
 * least frontier_min_mm from the robot: the edge of the mapped free space, where vision gets
 * views it never had from the path so far, and the range ring maps further. The local planner
 * (§4.3) finds the cheapest path to one of them through that grid, and the robot follows it
 * while the range ring goes into that grid. A trip ends when the robot gets there, when a
 * landmark to visit shows up (back to selection), or when it cannot go on (local replans,
 * time); its goal is remembered so that it is not tried again. When no grid near has a way to
 * a frontier (the landmarks known are far, or their grids are mapped out), the trip is a wander
 * trip instead: straight ahead until blocked, then along that boundary, for
 * frontier_trip_max_frames; in open ground it leads to the walls and along them, past what the
 * grids never reached. Exploration ends after frontier_max_trips trips in a row found no new
 * landmark.
 *
 * Work: choosing a trip takes one step that scans at most FRONTIER_GRIDS grids (one pass over
 * EXPLORE_GRID_CELLS cells each: the cell, its four neighbours and, for a frontier cell, its
 * centre and the tried goals) and then one step per local plan, in the grid with the most
 * frontier cells first, then, when there is no way there, in the next (at most FRONTIER_GRIDS
 * steps of one local plan each); a step of a trip is a waypoint update and, on a blocked way or
 * at the end of a path cut short, one scan of its grid and one local replan.
 */
#include <string.h>

#include "explore/explorer.h"
#include "geom.h"
#include "trig.h"
#include "explorer_internal.h"

/* True when point p of slot k's frame lies within frontier_tried_mm of a goal already tried. */
static bool tried_near(const explorer_impl_t *ex, uint8_t k, geom_point_t p)
{
    const int64_t r = ex->def.tuning.frontier_tried_mm;
    for (uint32_t i = 0; i < ex->frontier_tried_count; ++i) {
        if (ex->frontier_tried_slot[i] != k) {
            continue;
        }
        const int64_t dx = (int64_t)p.x_mm - ex->frontier_tried[i].x_mm;
        const int64_t dy = (int64_t)p.y_mm - ex->frontier_tried[i].y_mm;
        if (dx * dx + dy * dy <= r * r) {
            return true;
        }
    }
    return false;
}

/* Remember the goal of the current trip (the end of its path) as tried; the oldest goes first. */
static void remember_goal(explorer_impl_t *ex)
{
    const explorer_route_t *r = &ex->route;
    if (ex->frontier_slot == MAPS_NO_SLOT || r->path.count == 0u) {
        return;
    }
    if (ex->frontier_tried_count >= EXPLORE_MAX_FRONTIER_TRIED) {
        memmove(&ex->frontier_tried[0], &ex->frontier_tried[1],
                sizeof ex->frontier_tried[0] * (EXPLORE_MAX_FRONTIER_TRIED - 1u));
        memmove(&ex->frontier_tried_slot[0], &ex->frontier_tried_slot[1], EXPLORE_MAX_FRONTIER_TRIED - 1u);
        ex->frontier_tried_count--;
    }
    ex->frontier_tried[ex->frontier_tried_count] = r->path.points[r->path.count - 1u];
    ex->frontier_tried_slot[ex->frontier_tried_count] = ex->frontier_slot;
    ex->frontier_tried_count++;
}

/* The frontier of slot k's grid into goal (GRID_PLAN_CELL_BYTES), for a robot at `robot` (k's
 * frame, mm): unknown cells (neither free nor occupied) with a free 4-neighbour, starting within
 * frontier_range_mm of the landmark, at least frontier_min_mm from the robot, and not near a
 * goal already tried. Returns how many. One pass over the grid's cells, reading the occupancy
 * log-odds directly (polar_grid_is_free / _is_occupied) and the neighbours by index; only a
 * frontier cell costs its centre and the tried goals. */
static uint32_t frontier_cells(const explorer_impl_t *ex, uint8_t k, geom_point_t robot, uint8_t *goal)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const int8_t *occ = ex->maps.grid[k].occ;
    const int64_t near = tu->frontier_min_mm;
    const uint32_t sectors = (uint32_t)EXPLORE_GRID_SECTORS;
    uint32_t n = 0;
    memset(goal, 0, GRID_PLAN_CELL_BYTES);
    for (uint32_t ring = 0; ring < (uint32_t)EXPLORE_GRID_RINGS; ++ring) {
        if (ex->maps.geom.edge_mm[ring] >= tu->frontier_range_mm) {
            break; /* the ring starts beyond frontier_range_mm, and every later one */
        }
        const uint32_t base = ring * sectors;
        for (uint32_t s = 0; s < sectors; ++s) {
            const uint32_t c = base + s;
            if (occ[c] <= POLAR_FREE_MAX || occ[c] >= POLAR_OCCUPIED_MIN) {
                continue; /* known: free or occupied */
            }
            const bool edge = occ[base + ((s + 1u) & (sectors - 1u))] <= POLAR_FREE_MAX ||
                              occ[base + ((s + sectors - 1u) & (sectors - 1u))] <= POLAR_FREE_MAX ||
                              (ring > 0u && occ[c - sectors] <= POLAR_FREE_MAX) ||
                              (ring + 1u < (uint32_t)EXPLORE_GRID_RINGS && occ[c + sectors] <= POLAR_FREE_MAX);
            geom_point_t centre;
            if (!edge || polar_cell_center(&ex->maps.geom, (uint16_t)c, &centre) != EXPLORE_OK ||
                tried_near(ex, k, centre)) {
                continue;
            }
            const int64_t dx = (int64_t)centre.x_mm - robot.x_mm, dy = (int64_t)centre.y_mm - robot.y_mm;
            if (dx * dx + dy * dy < near * near) {
                continue;
            }
            imath_bit_set(goal, c);
            n++;
        }
    }
    return n;
}

/* A local path through slot k's grid from the robot to its frontier, into ex->route (goal and
 * path). False when the robot is off the grid, there is no frontier, or no way to it. */
static bool plan_to_frontier(explorer_impl_t *ex, uint8_t k)
{
    explorer_route_t *r = &ex->route;
    geom_point_t pt;
    uint16_t cell;
    ex_ring_due_for(ex, k); /* the frontier as this frame's ring leaves it */
    if (!ex_robot_cell(ex, k, &pt, &cell) || frontier_cells(ex, k, pt, r->goal) == 0u) {
        return false;
    }
    return ex_local_plan(ex, k, cell, r->goal);
}

/* Enter TRAVEL on a frontier trip planned in slot k's grid, or a wander trip (k MAPS_NO_SLOT). */
static void begin_trip(explorer_impl_t *ex, uint8_t k)
{
    ex->route.mode = EXPLORER_TRAVEL_FRONTIER;
    ex->frontier_slot = k;
    ex->frontier_dry++;
    ex->travel_counters.frontier_trips++;
    ex->target = MAPS_NO_SLOT;
    ex->travel_frames = 0;
    explorer_set_state(ex, EXPLORER_STATE_TRAVEL);
}

/* Choose a trip's grid, first step: scan the grids of the landmarks whose pose is known (those
 * in view first, at most FRONTIER_GRIDS) and count their frontier cells. */
static void scan_candidates(explorer_impl_t *ex)
{
    uint8_t scratch_goal[GRID_PLAN_CELL_BYTES];
    uint32_t nc = 0;
    for (uint32_t pass = 0; pass < 2u; ++pass) {
        for (uint32_t k = 0; k < ex->maps.landmark_count && nc < FRONTIER_GRIDS; ++k) {
            const explorer_landmark_t *l = &ex->lm[k];
            if (l->track.valid && (pass == 0u ? l->in_view != 0u : l->in_view == 0u)) {
                ex->frontier_cand[nc++] = (uint8_t)k;
            }
        }
    }
    for (uint32_t i = 0; i < nc; ++i) {
        geom_point_t pt;
        uint16_t cell;
        ex_ring_due_for(ex, ex->frontier_cand[i]);
        ex->frontier_cand_cells[i] = (uint16_t)(ex_robot_cell(ex, ex->frontier_cand[i], &pt, &cell)
                                                    ? frontier_cells(ex, ex->frontier_cand[i], pt, scratch_goal)
                                                    : 0u);
    }
    ex->frontier_cand_n = (uint8_t)nc;
}

/* The candidate with the most frontier cells still to be tried, or FRONTIER_GRIDS for none. */
static uint32_t best_candidate(const explorer_impl_t *ex)
{
    uint32_t best = FRONTIER_GRIDS;
    for (uint32_t i = 0; i < ex->frontier_cand_n; ++i) {
        if (ex->frontier_cand_cells[i] > 0u &&
            (best == FRONTIER_GRIDS || ex->frontier_cand_cells[i] > ex->frontier_cand_cells[best])) {
            best = i;
        }
    }
    return best;
}

bool explorer_frontier_begin(explorer_impl_t *ex)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    ex->work |= EXPLORER_WORK_FRONTIER;
    if (ex->maps.landmark_count != ex->frontier_known) {
        ex->frontier_known = (uint8_t)ex->maps.landmark_count; /* something new since: a new dry spell */
        ex->frontier_dry = 0;
    }
    if ((int32_t)ex->frontier_dry >= tu->frontier_max_trips) {
        return false;
    }
    /* The choice of a trip takes several steps, each within the step's budget: one step scans
     * the grids near (no plan), then each step makes one local plan, in the grid with the most
     * frontier cells first and, when there is no way there, in the next one at the next step.
     * It goes on only from the step just before (in SELECT all along, the robot stopped). */
    const uint32_t frame = ex->counters.frames;
    if (!ex->frontier_choosing || ex->frontier_choice_frame + 1u != frame) {
        scan_candidates(ex);
        ex->frontier_choosing = 1;
        ex->frontier_choice_frame = frame;
        return true; /* the plans from the next step on */
    }
    ex->frontier_choice_frame = frame;
    const uint32_t best = best_candidate(ex);
    if (best < FRONTIER_GRIDS) {
        ex->frontier_cand_cells[best] = 0;
        memset(&ex->route, 0, sizeof ex->route);
        if (plan_to_frontier(ex, ex->frontier_cand[best])) {
            ex->frontier_choosing = 0;
            begin_trip(ex, ex->frontier_cand[best]);
            return true;
        }
        if (best_candidate(ex) < FRONTIER_GRIDS) {
            return true; /* no way there: the next grid at the next step */
        }
    }
    /* no way to a frontier in any grid near (or none left there): a wander trip, straight ahead
     * until blocked and then along that boundary, which in open ground leads to the walls and
     * along them past what the grids never reached */
    ex->frontier_choosing = 0;
    memset(&ex->route, 0, sizeof ex->route);
    ex->bug_following = 0;
    begin_trip(ex, MAPS_NO_SLOT);
    return true;
}

/* End the trip: remember its goal, back to selection. */
static nav_cmd_t end_trip(explorer_impl_t *ex)
{
    const nav_cmd_t stop = {0, 0};
    remember_goal(ex);
    ex->route.mode = EXPLORER_TRAVEL_NONE;
    ex->route.have_path = 0;
    ex->frontier_slot = MAPS_NO_SLOT;
    explorer_set_state(ex, EXPLORER_STATE_SELECT);
    return stop;
}

nav_cmd_t explorer_frontier_step(explorer_impl_t *ex, const sensor_frame_t *f)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    explorer_route_t *r = &ex->route;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        if (ex->lm[k].state == EXPLORER_LANDMARK_SEEN) {
            return end_trip(ex); /* a landmark to visit: the trip has done its job */
        }
    }
    const uint8_t k = ex->frontier_slot;
    if (k == MAPS_NO_SLOT) { /* a wander trip, for frontier_trip_max_frames */
        if (++ex->travel_frames > (uint32_t)tu->frontier_trip_max_frames) {
            return end_trip(ex);
        }
        return explorer_wander(ex, f);
    }
    if (!ex->lm[k].track.valid) {
        ex_carry_track(ex, k);
    }
    geom_point_t pt;
    uint16_t cell;
    if (++ex->travel_frames > (uint32_t)tu->frontier_trip_max_frames || !ex_robot_cell(ex, k, &pt, &cell)) {
        return end_trip(ex);
    }
    uint16_t wp = r->waypoint;
    (void)grid_plan_next_waypoint(&r->path, r->waypoint, pt, (uint32_t)tu->waypoint_reach_mm, &wp);
    r->waypoint = wp;
    if (imath_bit_test(r->goal, cell) || (wp >= r->path.count && r->path.count == r->path.path_cells)) {
        return end_trip(ex); /* there: what lies beyond is being mapped now */
    }
    if (wp >= r->path.count) {
        /* the end of a path cut short at EXPLORE_MAX_WAYPOINTS: the rest from here */
        if (!plan_to_frontier(ex, k) || r->waypoint >= r->path.count) {
            return end_trip(ex);
        }
        wp = r->waypoint;
    }
    const geom_point_t w = r->path.points[wp];
    if (ex_waypoint_blocked(ex, f, k, pt, w)) {
        /* something in the way that the grid did not know: plan again, with this frame's ring
         * in the grid (plan_to_frontier) */
        ex->travel_counters.local_replans++;
        if ((int32_t)++r->local_tries > tu->local_tries_max || !plan_to_frontier(ex, k)) {
            return end_trip(ex);
        }
        return nav_follow_right(&ex->nav, f); /* step away from it meanwhile */
    }
    return ex_go_to_point(ex, k, w);
}
