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
#define PLACES_EVERY 25u            /* frames between two places_recompute calls */
#define APPROACH_EXTRA_MM 450       /* start the circuit this far beyond the follow distance */
#define CIRCUIT_MIN_PATH_MM 1500    /* a circuit is at least this long */
#define CIRCUIT_CLOSE_MM 700        /* back within this of the start closes it */
#define CIRCUIT_MAX_PATH_MM 200000  /* give up a circuit after this much travel */
#define TRAVEL_MAX_FRAMES 3000u     /* give up travelling to one landmark after this (300 s) */
#define MAX_ATTEMPTS 2u             /* circuits for a landmark that did not find it inside */
#define SEARCH_CONFIRM 3u           /* sightings that confirm the search target */
#define INSIDE_BEAM_MARGIN_MM 300   /* the beam towards the landmark may read this much beyond it */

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
    ex->nav.follow_mm = def->robot_radius_mm + def->standoff_mm;
    ex->nav.cruise_mm_s = def->cruise_mm_s;
    for (uint32_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        ex->lm[k].inside_of = -1;
        ex->lm[k].closest_mm = -1;
    }
    return maps_init(&ex->maps, &def->maps);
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
        for (uint32_t b = 0; b < f->range_count; ++b) {
            const int32_t angle = (int32_t)((b * 65536u) / f->range_count);
            const int32_t r = f->range_mm[b] > f->range_max_mm ? f->range_max_mm : f->range_mm[b];
            polar_update_result_t res;
            (void)polar_grid_update_beam(&m->grid[k], &m->geom, &ex->lm[k].track.pose, angle, r,
                                         r < f->range_max_mm, &res);
        }
        break;
    }
    /* visibility: recognised here, or not recognised where the pose is known (§4.1) */
    for (uint32_t k = 0; k < n; ++k) {
        if (ex->lm[k].track.valid) {
            polar_update_result_t res;
            (void)polar_grid_mark_visibility(&m->grid[k], &m->geom, &ex->lm[k].track.pose,
                                             ex->lm[k].in_view != 0u, &res);
        }
    }
    /* places of one landmark every PLACES_EVERY frames, and in between the place-graph edges
     * of one related pair (§4.2), round robin over the relations */
    if (frame % PLACES_EVERY == 0u) {
        const uint8_t k = (uint8_t)(ex->place_cursor % n);
        (void)places_recompute(&m->places, k, &m->grid[k], &m->geom);
        (void)place_graph_prune(&m->graph, &m->places);
    } else if (frame % PLACES_EVERY == PLACES_EVERY / 2u && relmap_count(&m->relmap) > 0u) {
        const relmap_relation_t *r = relmap_relation_at(&m->relmap,
                                                        (uint16_t)(ex->pair_cursor++ % relmap_count(&m->relmap)));
        if (r != NULL) {
            (void)place_graph_update_pair(&m->graph, &m->places, &m->geom, &m->relmap, r->slot_lo, r->slot_hi);
        }
    }
    ex->place_cursor++;
}

/* ---- the state machine ------------------------------------------------------------------ */

static void set_state(explorer_t *ex, explorer_state_t s)
{
    ex->state = s;
    ex->state_frames = 0;
}

/* Nearest landmark still to visit, by the distance its track gives; MAPS_NO_SLOT when none. */
static uint8_t select_target(explorer_t *ex)
{
    uint8_t best = MAPS_NO_SLOT;
    int32_t best_d = INT32_MAX;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (l->state != EXPLORER_LANDMARK_SEEN) {
            continue;
        }
        if (!l->track.valid) {
            /* carry a pose over from a landmark whose pose is known, through the relations */
            for (uint32_t j = 0; j < ex->maps.landmark_count && !l->track.valid; ++j) {
                ipose_t carried;
                if (j != k && ex->lm[j].track.valid &&
                    relmap_carry_pose(&ex->maps.relmap, (uint8_t)j, &ex->lm[j].track.pose, (uint8_t)k,
                                      &carried) == EXPLORE_OK &&
                    interval_width(carried.x) < NAV_TRACK_MAX_WIDTH_MM &&
                    interval_width(carried.y) < NAV_TRACK_MAX_WIDTH_MM) {
                    l->track.pose = carried;
                    l->track.valid = 1;
                }
            }
        }
        if (!l->track.valid) {
            continue;
        }
        int32_t d, b;
        nav_track_landmark(&l->track, &d, &b);
        if (d < best_d) {
            best_d = d;
            best = (uint8_t)k;
        }
    }
    return best;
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
        const bool beam_meets_it = nav_range_toward(f, a) <= o->range_mm + INSIDE_BEAM_MARGIN_MM;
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
        if (t->state != EXPLORER_LANDMARK_SEEN || !t->track.valid) {
            set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        if (++ex->travel_frames > TRAVEL_MAX_FRAMES) {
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
        const int32_t ahead = nav_range_toward(f, b);
        if (!ex->bug_following && nav_blocked_ahead(f, ex->nav.follow_mm + 150) && d > ex->nav.follow_mm + APPROACH_EXTRA_MM) {
            ex->bug_following = 1; /* something in the way: round it, bug-style */
            ex->bug_hit_dist_mm = d;
        } else if (ex->bug_following && d < ex->bug_hit_dist_mm - 200 &&
                   (ahead >= d || ahead >= 1500) && b > -DEG(100) && b < DEG(100)) {
            ex->bug_following = 0; /* the way to it is clear and it is nearer than where we met the obstacle */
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
