/*
 * explorer_travel.c — where to go next and how to get there, Taylor & Kriegman 1993 §3 and
 * §4.3. Selection: the landmark still to visit that is nearest by place-graph path cost
 * (Dijkstra from every place the robot is in), those the graph does not reach yet weighed by
 * their straight distance. Planning: a global plan is a chain of places, one landmark watched
 * per stage (the sensor plan); each stage is a local plan through that landmark's grid to the
 * intersection region of the next edge, followed waypoint by waypoint. An obstacle in the way
 * triggers a local replan; local_tries_max failed local plans, or a stage longer than
 * stage_max_frames, block the edge and trigger a global replan; global_tries_max global plans
 * fall back to reactive travel (explorer_reactive.c).
 */
#include <string.h>

#include "explore/explorer.h"
#include "geom.h"
#include "imath.h"
#include "trig.h"
#include "explorer_internal.h"

/* Distance from a place's centroid to its landmark, mm: the last walk of a plan ending there. */
static uint64_t place_reach_mm(const place_t *q)
{
    return imath_hypot_mm(q->centroid.x_mm, q->centroid.y_mm);
}

/* Place-graph path costs (§4.3) from every place the robot is in to every landmark, into
 * ex->graph_cost[slot] (UINT64_MAX where no path is known), with the start and goal places of
 * each one's cheapest (ex->graph_start, ex->graph_goal). Work: the planner's view of the graph
 * once, then one graph_plan_all_costs per landmark in view whose place the robot is in. */
static void graph_costs(explorer_impl_t *ex)
{
    explore_maps_t *m = &ex->maps;
    uint64_t pc[EXPLORE_MAX_PLACES];
    uint64_t *cost = ex->graph_cost;
    graph_plan_graph_t view;
    bool have_view = false;
    for (uint32_t k = 0; k < m->landmark_count; ++k) {
        cost[k] = UINT64_MAX;
    }
    for (uint32_t s = 0; s < m->landmark_count; ++s) {
        place_handle_t hs;
        if (!ex_robot_place(ex, (uint8_t)s, &hs)) {
            continue;
        }
        if (!have_view) {
            (void)place_graph_view(&m->graph, &m->places, &view);
            have_view = true;
        }
        if (place_graph_view_costs(&view, &m->places, &m->scratch.global, hs, pc) != EXPLORE_OK) {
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
                ex->graph_start[t] = hs;
                ex->graph_goal[t].index = (uint8_t)q;
                ex->graph_goal[t].generation = pl->generation;
            }
        }
    }
}

/* The landmark still to visit that is nearest by place-graph path cost; those the graph does not
 * reach yet are weighed by the distance their track gives, half again, plus a charge.
 * MAPS_NO_SLOT when none is left. */
uint8_t explorer_select_target(explorer_impl_t *ex)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    /* a selection that goes on from the step before (its carries ran out) carries only the
     * landmarks it has not carried yet */
    const uint32_t frame = ex->counters.frames;
    if (!ex->select_later || ex->select_frame + 1u != frame) {
        memset(ex->select_carried, 0, sizeof ex->select_carried);
    }
    ex->select_later = 0;
    ex->select_frame = frame;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (l->state != EXPLORER_LANDMARK_SEEN || l->track.valid || imath_bit_test(ex->select_carried, k) ||
            (uint32_t)l->travels >= (uint32_t)tu->travel_max_tries) {
            continue;
        }
        if (!ex_carry_track(ex, k)) {
            ex->select_later = 1; /* this step's carries are spent: the rest at the next step */
            return MAPS_NO_SLOT;
        }
        imath_bit_set(ex->select_carried, k);
    }
    graph_costs(ex);
    ex->graph_costs_fresh = 1; /* for explorer_plan_route in this step */
    const uint64_t *cost = ex->graph_cost;
    uint8_t best = MAPS_NO_SLOT;
    uint64_t best_c = UINT64_MAX;
    bool by_graph = false;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (l->state != EXPLORER_LANDMARK_SEEN) {
            continue;
        }
        if ((uint32_t)l->travels >= (uint32_t)tu->travel_max_tries) {
            l->state = EXPLORER_LANDMARK_UNREACHABLE; /* travelled for often, never got there */
            l->reason = EXPLORER_REASON_NO_PATH;
            continue;
        }
        if (!l->track.valid && !l->track.est.valid) {
            continue;
        }
        uint64_t c = cost[k];
        const bool graph = c != UINT64_MAX;
        if (!graph) {
            int32_t d, b;
            uint64_t charge = (uint64_t)tu->unplanned_charge_mm;
            if (l->track.valid) {
                nav_track_landmark(&l->track, &d, &b);
            } else { /* known by its point estimate alone: a blind travel to its lookout */
                (void)nav_track_estimate_landmark(&l->track, &d, &b);
                charge += (uint64_t)tu->blind_charge_mm;
            }
            c = (uint64_t)d * (uint64_t)tu->unplanned_scale_pct / 100u + charge;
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

/* Set up stage `k` of the route: its grid's goal cells. For a hand-over stage, the intersection
 * region of the edge to the next place; for the last stage of a route that the place graph could
 * not plan (`reach`), every place cell of the target's grid: where the target is in sight.
 * False when the edge is gone or the target has no place. */
static bool begin_stage(explorer_impl_t *ex, uint8_t k)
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
 * target already; REACTIVE (counted) when no plan can be made, or after global_tries_max. */
void explorer_plan_route(explorer_impl_t *ex)
{
    explore_maps_t *m = &ex->maps;
    explorer_route_t *r = &ex->route;
    graph_plan_path_t path;
    place_edge_handle_t edges[EXPLORE_MAX_PLAN_STEPS];
    r->stage = 0;
    r->stage_count = 0;
    r->have_path = 0;
    r->reach = 0;
    r->replan_due = 0;
    r->cost_mm = 0;
    if ((uint32_t)r->global_tries >= (uint32_t)ex->def.tuning.global_tries_max) {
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
    ex->work |= EXPLORER_WORK_GRAPH_PLAN; /* the costs from every place the robot is in, and Dijkstra */
    if (!ex->graph_costs_fresh) {
        graph_costs(ex); /* else the selection's of this very step, on the same graph */
    }
    ex->graph_costs_fresh = 0;
    if (ex->graph_cost[t] != UINT64_MAX &&
        place_graph_plan(&m->graph, &m->places, &m->scratch.global, ex->graph_start[t], ex->graph_goal[t], &path,
                         edges) == EXPLORE_OK) {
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
static void replan_global(explorer_impl_t *ex)
{
    explorer_route_t *r = &ex->route;
    if (!r->reach || r->stage + 1u < r->stage_count) {
        (void)place_graph_block_edge(&ex->maps.graph, r->edge[r->stage]);
    }
    explorer_plan_route(ex);
}

/* The way to a waypoint is blocked: a bump, or a beam towards it shorter than the robot's
 * radius + blocked_gap_mm and than the waypoint's distance. */
bool ex_waypoint_blocked(const explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k, geom_point_t pt,
                         geom_point_t w)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const int64_t dx = (int64_t)w.x_mm - pt.x_mm, dy = (int64_t)w.y_mm - pt.y_mm;
    const int32_t dist = (int32_t)imath_hypot_mm(dx, dy);
    const int32_t bearing = trig_wrap_bam(geom_atan2_bam((int32_t)dy, (int32_t)dx) -
                                          interval_mid(ex->lm[k].track.pose.theta));
    const int32_t clear = nav_min_range(f, bearing - tu->blocked_half_angle_bam, bearing + tu->blocked_half_angle_bam);
    return f->bumper || (clear < ex->def.robot_radius_mm + tu->blocked_gap_mm && clear < dist);
}

bool ex_local_plan(explorer_impl_t *ex, uint8_t k, uint16_t from, const uint8_t *goal)
{
    ex_ring_due_for(ex, k); /* a plan sees this frame's ring */
    explorer_route_t *r = &ex->route;
    grid_plan_def_t def = grid_plan_default_def();
    def.clearance_mm = ex->def.robot_radius_mm;
    const explore_status_t st = grid_plan_shortest(&ex->maps.scratch.local, &def, &ex->maps.geom, &ex->maps.grid[k],
                                                   from, goal, 0u, &r->path);
    ex->travel_counters.local_plans++;
    ex->work |= EXPLORER_WORK_GRID_PLAN;
    if (st != EXPLORE_OK && st != EXPLORE_ERR_FULL) {
        return false;
    }
    r->have_path = 1;
    r->waypoint = 1;
    return true;
}

/* Head for point `p` (slot k's frame, mm) from the robot's pose there. */
nav_cmd_t ex_go_to_point(const explorer_impl_t *ex, uint8_t k, geom_point_t p)
{
    const ipose_t *pose = &ex->lm[k].track.pose;
    const int64_t vx = (int64_t)p.x_mm - interval_mid(pose->x);
    const int64_t vy = (int64_t)p.y_mm - interval_mid(pose->y);
    const int32_t th = interval_mid(pose->theta);
    const int64_t c = trig_cos(th), sn = trig_sin(th);
    int64_t dx, dy;
    imath_rotate_q15(c, -sn, vx, vy, &dx, &dy); /* into the robot's frame */
    return nav_go_to(&ex->nav, (int32_t)dx, (int32_t)dy);
}

/* True when this step has made a plan already (local or global): a route makes at most one a
 * step, and holds still until the next step for another. */
static bool planned_this_step(const explorer_impl_t *ex)
{
    return (ex->work & (EXPLORER_WORK_GRID_PLAN | EXPLORER_WORK_GRAPH_PLAN)) != 0u;
}

/* One step along the current stage of a PLANNED route: the local plan through the stage's grid
 * to its goal cells, replanned locally when something blocks the way and globally when the stage
 * cannot be completed. At most one plan, local or global, a step: when a second one is due the
 * robot stops for this step (a global one owed is kept in route.replan_due). Returns false when
 * the route has just left PLANNED (the caller then travels directly or reactively this step). */
bool explorer_follow_route(explorer_impl_t *ex, const sensor_frame_t *f, nav_cmd_t *out)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const nav_cmd_t hold = {0, 0};
    explorer_route_t *r = &ex->route;
    while (r->mode == EXPLORER_TRAVEL_PLANNED) {
        if (ex->lm[ex->target].in_view) {
            r->mode = EXPLORER_TRAVEL_DIRECT; /* in sight of it: straight there */
            return false;
        }
        if (r->replan_due) {
            if (planned_this_step(ex)) {
                *out = hold; /* the global replan at the next step */
                return true;
            }
            r->replan_due = 0;
            replan_global(ex);
            continue;
        }
        const uint8_t k = r->landmark[r->stage];
        if (!ex->lm[k].track.valid) {
            ex_carry_track(ex, k);
        }
        geom_point_t pt;
        uint16_t cell;
        if (!ex_robot_cell(ex, k, &pt, &cell) || ++r->stage_frames > (uint32_t)tu->stage_max_frames) {
            r->replan_due = 1;
            continue;
        }
        bool at_end = false;
        if (r->have_path) {
            uint16_t wp = r->waypoint;
            (void)grid_plan_next_waypoint(&r->path, r->waypoint, pt, (uint32_t)tu->waypoint_reach_mm, &wp);
            r->waypoint = wp;
            at_end = wp >= r->path.count && r->path.count == r->path.path_cells; /* a whole path, done */
        }
        place_handle_t next;
        const bool last = r->stage + 1u >= r->stage_count;
        const bool in_next = !last && ex_robot_place(ex, r->landmark[r->stage + 1u], &next) &&
                             next.index == r->place[r->stage + 1u].index;
        if (at_end || in_next || imath_bit_test(r->goal, cell)) {
            ex->travel_counters.stages_done++; /* at the hand-over: watch the next landmark */
            if (last) {
                r->mode = EXPLORER_TRAVEL_DIRECT;
                return false;
            }
            if (!begin_stage(ex, (uint8_t)(r->stage + 1u))) {
                if (planned_this_step(ex)) {
                    r->replan_due = 1;
                    *out = hold;
                    return true;
                }
                explorer_plan_route(ex);
            }
            continue;
        }
        if (r->have_path && r->waypoint < r->path.count) {
            const geom_point_t w = r->path.points[r->waypoint];
            if (ex_waypoint_blocked(ex, f, k, pt, w)) {
                r->have_path = 0; /* a new obstacle on the way: replan locally */
                ex->travel_counters.local_replans++;
                ex_map_ring(ex, f, k); /* the obstacle must be in the grid the planner searches */
                ex->grid_dirty[k] = 1;
                *out = nav_follow_right(&ex->nav, f); /* step away from it meanwhile */
                return true;
            }
            *out = ex_go_to_point(ex, k, w);
            return true;
        }
        if ((uint32_t)r->local_tries >= (uint32_t)tu->local_tries_max) {
            r->replan_due = 1;
            continue;
        }
        if (planned_this_step(ex)) {
            *out = hold; /* the local plan at the next step */
            return true;
        }
        r->local_tries++;
        if (!ex_local_plan(ex, k, cell, r->goal)) {
            r->replan_due = 1; /* no way through this grid to the hand-over */
            continue;
        }
    }
    return false;
}

bool explorer_blind_goal(explorer_impl_t *ex, explorer_landmark_t *t, int32_t *dist_mm, int32_t *bearing_bam)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    int32_t dx = 0, dy = 0;
    /* The lookouts in turn: in front of it along its facing, then lookout_step_mm farther, then
     * to either side of the facing (45° left, 45° right, farther out by lookout_step_mm at each
     * pair): the one in front may lie behind a wall beside the landmark, or across a doorway. */
    int32_t lx, ly;
    if (t->looks < 2u) {
        lx = tu->lookout_mm + (int32_t)t->looks * tu->lookout_step_mm;
        ly = 0;
    } else {
        const int32_t out_mm = tu->lookout_mm + (int32_t)((t->looks - 2u) / 2u) * tu->lookout_step_mm;
        const int32_t side = (t->looks & 1u) == 0u ? 8192 : -8192; /* ±45°, BAM */
        lx = (int32_t)(((int64_t)out_mm * trig_cos(side)) >> 15);
        ly = (int32_t)(((int64_t)out_mm * trig_sin(side)) >> 15);
    }
    (void)nav_track_estimate_to_robot(&t->track, lx, ly, &dx, &dy);
    *dist_mm = (int32_t)imath_hypot_mm(dx, dy);
    *bearing_bam = geom_atan2_bam(dy, dx);
    if (*dist_mm >= tu->lookout_reach_mm) {
        return true;
    }
    if (++t->looks >= (uint32_t)tu->looks_max) {
        t->state = EXPLORER_LANDMARK_LOST; /* been where it should be seen, and not seen there */
        t->reason = EXPLORER_REASON_NOT_REACQUIRED;
    }
    return false;
}
