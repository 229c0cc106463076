/*
 * explorer.c — the exploration algorithm of Taylor & Kriegman 1993, §3, on the maps of §4:
 * the entry points (definition, init, step), the frame checks, and the state machine.
 *
 * "The algorithm repeatedly selects unvisited landmarks from this list, directs the robot
 * toward the obstacle containing the landmark, and then circumnavigates this obstacle using
 * sonar and tactile sensors." Each step:
 *   1. check the frame (the core never trusts a frame it did not check itself): its counts, and
 *      its seq and utime against the last frame stepped (the rule in frame.h: a gap of lost frames
 *      widens every pose box, a refused frame changes nothing, a run of refused frames that agree
 *      starts a new sequence);
 *   2. perceive (explorer_perceive.c, §4.1–§4.2): carry every pose track over the odometry,
 *      take every sighting, fuse every pair seen together into the relational map, choose the
 *      local map the range ring goes into (it goes in at step 5, or at once for a plan or a
 *      frontier scan in that grid or a places recompute), update the visibility, and the
 *      budgeted upkeep of places and place-graph edges;
 *   3. run the state machine (think, below): SELECT the nearest landmark still to visit and
 *      plan the way (explorer_travel.c, §4.3), TRAVEL along the plan or directly/reactively
 *      (explorer_reactive.c), APPROACH its obstacle and CIRCUMNAVIGATE it, classifying every
 *      landmark inside or not on closing the circuit (explorer_circuit.c, §3, Figure 2);
 *   4. answer with (v, ω) and the state;
 *   5. finish: the range ring into the local map chosen for it (unless it went in already), and
 *      the upkeep (explorer_upkeep): a slice of the place-graph pair rebuild under way, unless
 *      the state machine has done a costly part of its own in this step (a plan, a selection,
 *      a frontier scan). Nothing of it goes into the step's command, so a caller may do it after
 *      sending the command (explorer_step_command, then explorer_step_finish).
 * Every part's work is bounded per step (explorer.h, explorer_step: "Work"): what does not fit
 * one step is spread over several.
 * Every threshold of the behaviour is a field of explorer_def_t.tuning, checked by
 * explorer_init against the range documented in explorer.h.
 */
#include <stddef.h>
#include <string.h>

#include "explore/explorer.h"
#include "explorer_internal.h"
#include "imath.h"

/* The whole state of an explorer must fit the controller's budget (config.h): explorer_impl.h
 * checks it against explorer_t's storage, which is that budget. */

/* The public layout of the local maps is the polar geometry's. */
static polar_geometry_def_t geometry_def(const explorer_geometry_def_t *g)
{
    polar_geometry_def_t d;
    d.outer_radius_mm = g->outer_radius_mm;
    d.first_ring_mm = g->first_ring_mm;
    return d;
}

#define DEG(d) ((int32_t)((d) * 65536 / 360))

/* A landmark id within the configured range. Taken as uint32_t so that the check stays
 * meaningful (and warning-free) whatever EXPLORE_MAX_LANDMARK_ID is. */
bool ex_landmark_id_ok(uint32_t id)
{
    return id <= (uint32_t)EXPLORE_MAX_LANDMARK_ID;
}

explorer_def_t explorer_default_def(void)
{
    explorer_def_t def;
    memset(&def, 0, sizeof def);
    def.mode = EXPLORER_MODE_EXPLORE;
    def.search_target = 0;
    const maps_def_t md = maps_default_def();
    def.maps.geometry.outer_radius_mm = md.geometry.outer_radius_mm;
    def.maps.geometry.first_ring_mm = md.geometry.first_ring_mm;
    def.robot_radius_mm = 200;
    def.standoff_mm = 150;
    def.cruise_mm_s = 350;
    def.period_us = 100000u;
    explorer_tuning_t *t = &def.tuning;
    t->places_every_frames = 40;
    t->pairs_every_frames = 20;
    t->overlap_pct = 50;
    t->start_place_near_mm = 1500;
    t->unplanned_scale_pct = 150;
    t->unplanned_charge_mm = 1000;
    t->travel_max_tries = 6;
    t->travel_max_frames = 3000;
    t->travel_total_max_frames = 9000;
    t->global_tries_max = 4;
    t->local_tries_max = 4;
    t->stage_max_frames = 600;
    t->waypoint_reach_mm = 300;
    t->blocked_gap_mm = 100;
    t->blocked_half_angle_bam = DEG(20);
    t->blocked_ahead_extra_mm = 150;
    t->bug_leave_margin_mm = 200;
    t->bug_leave_path_mm = 1500;
    t->bug_clear_ahead_mm = 1500;
    t->bug_leave_bearing_bam = DEG(100);
    t->wander_ahead_mm = 1000;
    t->blind_charge_mm = 2000;
    t->carry_every_frames = 10;
    t->frontier_max_trips = 12;
    t->frontier_trip_max_frames = 900;
    t->frontier_range_mm = 8000;
    t->frontier_tried_mm = 1000;
    t->frontier_min_mm = 3000;
    t->lookout_mm = 1500;
    t->lookout_step_mm = 1000;
    t->lookout_reach_mm = 600;
    t->looks_max = 4;
    t->approach_extra_mm = 450;
    t->approach_max_frames = 300;
    t->approach_contact_extra_mm = 100;
    t->circuit_min_path_mm = 1500;
    t->circuit_max_path_mm = 200000;
    t->circuit_close_mm = 700;
    t->circuit_min_turn_bam = DEG(330);
    t->circuit_sure_turn_bam = DEG(690);
    t->circuit_wall_from_bam = -DEG(135);
    t->circuit_wall_to_bam = DEG(30);
    t->circuit_wall_range_pct = 200;
    t->circuit_wall_share_pct = 50;
    t->circuit_lap_bam = DEG(540);
    t->circuit_max_attempts = 2;
    t->inside_side_min_bam = DEG(20);
    t->inside_side_max_bam = DEG(160);
    t->inside_beam_margin_mm = 300;
    t->inside_beam_follow_pct = 200;
    t->search_confirm = 3;
    def.odom.trans_permille = 30;
    def.odom.trans_mm = 5;
    def.odom.rot_permille = 30;
    def.odom.rot_bam_per_m = 100;
    def.odom.rot_bam = 20;
    return def;
}

/* The range of every tunable, as documented in explorer.h (inclusive). */
typedef struct tuning_range {
    size_t offset;               /* of the int32_t field in explorer_tuning_t */
    int32_t lo, hi;
} tuning_range_t;

#define RANGE(field, lo, hi) {offsetof(explorer_tuning_t, field), (lo), (hi)}
static const tuning_range_t tuning_ranges[] = {
    RANGE(places_every_frames, 1, 1000),
    RANGE(pairs_every_frames, 1, 1000),
    RANGE(overlap_pct, (int32_t)PLACE_GRAPH_MIN_INSIDE_PCT, 100),
    RANGE(start_place_near_mm, 0, 20000),
    RANGE(unplanned_scale_pct, 100, 1000),
    RANGE(unplanned_charge_mm, 0, 100000),
    RANGE(travel_max_tries, 1, 255),
    RANGE(travel_max_frames, 1, 60000),
    RANGE(travel_total_max_frames, 1, 60000),
    RANGE(global_tries_max, 1, 255),
    RANGE(local_tries_max, 1, 255),
    RANGE(stage_max_frames, 1, 100000),
    RANGE(waypoint_reach_mm, 1, 5000),
    RANGE(blocked_gap_mm, 0, 2000),
    RANGE(blocked_half_angle_bam, 0, 16384),
    RANGE(blocked_ahead_extra_mm, 0, 2000),
    RANGE(bug_leave_margin_mm, 0, 5000),
    RANGE(bug_leave_path_mm, 0, 100000),
    RANGE(bug_clear_ahead_mm, 0, 20000),
    RANGE(bug_leave_bearing_bam, 0, 32768),
    RANGE(wander_ahead_mm, 100, 10000),
    RANGE(blind_charge_mm, 0, 100000),
    RANGE(carry_every_frames, 1, 1000),
    RANGE(frontier_max_trips, 0, 255),
    RANGE(frontier_trip_max_frames, 1, 60000),
    RANGE(frontier_range_mm, 500, 20000),
    RANGE(frontier_tried_mm, 0, 10000),
    RANGE(frontier_min_mm, 0, 10000),
    RANGE(lookout_mm, 0, 10000),
    RANGE(lookout_step_mm, 0, 10000),
    RANGE(lookout_reach_mm, 100, 5000),
    RANGE(looks_max, 1, 255),
    RANGE(approach_extra_mm, 0, 5000),
    RANGE(approach_max_frames, 1, 100000),
    RANGE(approach_contact_extra_mm, 0, 2000),
    RANGE(circuit_min_path_mm, 0, 100000),
    RANGE(circuit_max_path_mm, 1000, 1000000),
    RANGE(circuit_close_mm, 1, 10000),
    RANGE(circuit_min_turn_bam, 32768, 196608),
    RANGE(circuit_sure_turn_bam, 32768, 327680),
    RANGE(circuit_wall_from_bam, -32768, 32767),
    RANGE(circuit_wall_to_bam, -32768, 32767),
    RANGE(circuit_wall_range_pct, 50, 1000),
    RANGE(circuit_wall_share_pct, 0, 100),
    RANGE(circuit_lap_bam, 32768, 327680),
    RANGE(circuit_max_attempts, 1, 255),
    RANGE(inside_side_min_bam, 0, 32768),
    RANGE(inside_side_max_bam, 0, 32768),
    RANGE(inside_beam_margin_mm, 0, 5000),
    RANGE(inside_beam_follow_pct, 50, 1000),
    RANGE(search_confirm, 1, 65535),
};
#undef RANGE

/* Every odometry bound within its range (explorer.h). */
static bool odometry_bounds_ok(const explorer_odometry_bounds_t *o)
{
    return o->trans_permille >= 0 && o->trans_permille <= EXPLORER_ODOM_PERMILLE_MAX && o->trans_mm >= 1 &&
           o->trans_mm <= EXPLORER_ODOM_TRANS_MM_MAX && o->rot_permille >= 0 &&
           o->rot_permille <= EXPLORER_ODOM_PERMILLE_MAX && o->rot_bam_per_m >= 0 &&
           o->rot_bam_per_m <= EXPLORER_ODOM_ROT_BAM_PER_M_MAX && o->rot_bam >= 1 &&
           o->rot_bam <= EXPLORER_ODOM_ROT_BAM_MAX;
}

/* Every tunable within its range, and the pairs that bound each other in order. */
static bool tuning_ok(const explorer_tuning_t *t)
{
    for (size_t i = 0; i < sizeof tuning_ranges / sizeof tuning_ranges[0]; ++i) {
        int32_t v;
        memcpy(&v, (const uint8_t *)t + tuning_ranges[i].offset, sizeof v);
        if (v < tuning_ranges[i].lo || v > tuning_ranges[i].hi) {
            return false;
        }
    }
    return t->circuit_min_turn_bam <= t->circuit_sure_turn_bam &&
           t->circuit_wall_from_bam <= t->circuit_wall_to_bam &&
           t->inside_side_min_bam < t->inside_side_max_bam;
}

explore_status_t explorer_init(explorer_t *handle, const explorer_def_t *def)
{
    explorer_impl_t *ex = explorer_impl(handle);
    if (ex == NULL || def == NULL) {
        return EXPLORE_ERR_ARG;
    }
    if (def->mode != EXPLORER_MODE_EXPLORE && def->mode != EXPLORER_MODE_SEARCH &&
        def->mode != EXPLORER_MODE_HOLD) {
        return EXPLORE_ERR_ARG;
    }
    if (!ex_landmark_id_ok(def->search_target) || def->robot_radius_mm < 50 || def->robot_radius_mm > 2000 ||
        def->standoff_mm < 50 || def->standoff_mm > 2000 || def->cruise_mm_s < 50 ||
        def->cruise_mm_s > 3000 || def->period_us < 1000u || def->period_us > 1000000u ||
        !tuning_ok(&def->tuning) || !odometry_bounds_ok(&def->odom)) {
        return EXPLORE_ERR_ARG;
    }
    memset(ex, 0, sizeof *ex);
    ex->def = *def;
    ex->state = EXPLORER_STATE_IDLE;
    ex->target = MAPS_NO_SLOT;
    ex->anchor = MAPS_NO_SLOT;
    ex->ring_slot = MAPS_NO_SLOT;
    ex->edges_slot = MAPS_NO_SLOT;
    ex->frontier_slot = MAPS_NO_SLOT;
    ex->home_slot = MAPS_NO_SLOT;
    ex->ctl.home_dist_mm = -1;
    ex->nav.follow_mm = def->robot_radius_mm + def->standoff_mm;
    ex->nav.cruise_mm_s = def->cruise_mm_s;
    for (uint32_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        ex->lm[k].inside_of = -1;
        ex->lm[k].closest_mm = -1;
    }
    maps_def_t md;
    md.geometry = geometry_def(&def->maps.geometry);
    explore_status_t st = maps_init(&ex->maps, &md);
    ex->maps.graph.min_inside_pct = (uint8_t)def->tuning.overlap_pct;
    return st;
}

/* ---- the frame rule (frame.h, "The sequence and time rule") ------------------------------ */

/* What the rule makes of a frame, against the last one stepped. */
typedef enum frame_verdict {
    FRAME_NEXT = 0,              /* ahead within the window, time not going back: stepped */
    FRAME_BAD_COUNTS,            /* range_count or obs_count beyond capacity: refused */
    FRAME_REPEATED,              /* seq equal, or behind within the window: refused */
    FRAME_OUT_OF_SEQUENCE,       /* seq farther than the window either way: refused */
    FRAME_TIME_BACKWARDS,        /* seq ahead, utime earlier: refused */
} frame_verdict_t;

/* The window's edges: d = seq - last mod 2^32 is ahead for 1..MAX_STEP, behind for
 * 2^32 - MAX_STEP .. 2^32 - 1. */
#define SEQ_AHEAD_MAX ((uint32_t)EXPLORE_SEQ_MAX_STEP)
#define SEQ_BEHIND_MIN ((uint32_t)(UINT32_MAX - (uint32_t)EXPLORE_SEQ_MAX_STEP + 1u))

static frame_verdict_t frame_verdict(const explorer_impl_t *ex, const sensor_frame_t *f)
{
    if (f->range_count > EXPLORE_MAX_RANGE_BEAMS || f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        return FRAME_BAD_COUNTS;
    }
    if (!ex->have_frame) {
        return FRAME_NEXT; /* the first frame starts the sequence */
    }
    const uint32_t d = f->seq - ex->last_seq; /* modulo 2^32: a wrap is a step forward */
    if (d == 0u || d >= SEQ_BEHIND_MIN) {
        return FRAME_REPEATED;
    }
    if (d > SEQ_AHEAD_MAX) {
        return FRAME_OUT_OF_SEQUENCE;
    }
    if (f->utime < ex->last_utime) {
        return FRAME_TIME_BACKWARDS;
    }
    return FRAME_NEXT;
}

/* A frame refused by its sequence or time: one more of a run of refused frames that agree as
 * one new sequence (each ahead of the one before within the window, utime not going back), or
 * the first of a new run. True when the run has EXPLORE_SEQ_RESYNC_FRAMES frames: this one
 * starts the new sequence. A copy of the run's last frame neither lengthens nor breaks it. */
static bool resync_run(explorer_impl_t *ex, const sensor_frame_t *f)
{
    if (ex->resync_count > 0u) {
        const uint32_t d = f->seq - ex->resync_seq;
        if (d == 0u) {
            return false;
        }
        if (d <= SEQ_AHEAD_MAX && f->utime >= ex->resync_utime) {
            ex->resync_count++;
        } else {
            ex->resync_count = 1u;
        }
    } else {
        ex->resync_count = 1u;
    }
    ex->resync_seq = f->seq;
    ex->resync_utime = f->utime;
    return ex->resync_count >= (uint32_t)EXPLORE_SEQ_RESYNC_FRAMES;
}

static void count_refusal(explorer_impl_t *ex, frame_verdict_t v)
{
    explorer_counters_t *c = &ex->counters;
    c->frames_rejected++;
    switch (v) {
    case FRAME_REPEATED: c->frames_repeated++; break;
    case FRAME_OUT_OF_SEQUENCE: c->frames_out_of_sequence++; break;
    case FRAME_TIME_BACKWARDS: c->frames_time_backwards++; break;
    case FRAME_NEXT:
    case FRAME_BAD_COUNTS:
    default: break;
    }
}

/* The motion of `lost` frames the core never stepped (a gap before this frame): every pose box
 * widened by the most the robot can have moved and turned in the time they took,
 * max(lost · period, dt - period) with dt the utime since the last frame stepped (the frame's own
 * period is in its odometry). Before the frame's odometry: the lost motion came first. */
static void carry_lost_motion(explorer_impl_t *ex, uint32_t lost, uint64_t dt_us)
{
    const uint64_t period = ex->def.period_us;
    uint64_t missing_us = (uint64_t)lost * period;
    if (dt_us > period && dt_us - period > missing_us) {
        missing_us = dt_us - period;
    }
    uint32_t dist_mm, turn_bam;
    nav_unseen_motion(&ex->nav, missing_us, (uint32_t)EXPLORE_LOST_MOTION_MARGIN_PCT, &dist_mm, &turn_bam);
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        nav_track_unseen_motion(&ex->lm[k].track, dist_mm, turn_bam);
    }
}

/* A new sequence: the motion since the last frame stepped is unknown. Every pose box goes (the
 * point estimates stay: they carry no bound), and whatever was under way that needs a pose
 * starts again from selection. */
static void begin_new_sequence(explorer_impl_t *ex)
{
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        ex->lm[k].track.valid = 0;
    }
    if (ex->state == EXPLORER_STATE_TRAVEL || ex->state == EXPLORER_STATE_APPROACH ||
        ex->state == EXPLORER_STATE_CIRCUMNAVIGATE) {
        explorer_set_state(ex, EXPLORER_STATE_SELECT);
    }
}

bool ex_obs_ok(const landmark_obs_t *o)
{
    return ex_landmark_id_ok(o->id) && o->range_mm >= 0 && o->range_bound_mm >= 0;
}

/* Per-element problems drop that element only, counted: a bad observation, an observation of
 * an id the frame reports more than once (frame.h, sensor_frame_obs_repeated), a beam beyond
 * range_max_mm. */
static void count_bad_elements(explorer_impl_t *ex, const sensor_frame_t *f)
{
    for (uint8_t i = 0; i < f->obs_count; ++i) {
        if (!ex_obs_ok(&f->obs[i])) {
            ex->counters.obs_rejected++;
        } else if (sensor_frame_obs_repeated(f, i)) {
            ex->counters.obs_rejected++;
            ex->counters.obs_repeated++;
        }
    }
    for (uint8_t i = 0; i < f->range_count; ++i) {
        if (f->range_mm[i] > f->range_max_mm) {
            ex->counters.beams_rejected++;
        }
    }
}

/* ---- the state machine ------------------------------------------------------------------ */

void explorer_set_state(explorer_impl_t *ex, explorer_state_t s)
{
    ex->state = s;
    ex->state_frames = 0;
}

static bool search_decided(explorer_impl_t *ex)
{
    if (ex->def.mode != EXPLORER_MODE_SEARCH) {
        return false;
    }
    uint8_t slot;
    if (maps_landmark_find(&ex->maps, ex->def.search_target, &slot) == EXPLORE_OK &&
        (uint32_t)ex->lm[slot].sightings >= (uint32_t)ex->def.tuning.search_confirm) {
        ex->search_result = EXPLORER_SEARCH_FOUND;
        return true;
    }
    return false;
}

/* One step of the §3 loop's decisions: the transitions between the states are all here; the
 * work of each state is in the part named beside it. */
static nav_cmd_t think(explorer_impl_t *ex, const sensor_frame_t *f)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    nav_cmd_t stop = {0, 0};
    ex->state_frames++;
    if (ex->ctl.home == EXPLORER_HOME_GOING) {
        return explorer_home_step(ex, f); /* an operator's return home (explorer_control.c) */
    }
    if (search_decided(ex)) {
        explorer_set_state(ex, EXPLORER_STATE_DONE);
    }
    switch (ex->state) {
    case EXPLORER_STATE_IDLE:
    case EXPLORER_STATE_STOPPED:
    case EXPLORER_STATE_SELECT: {
        ex->target = explorer_select_target(ex);
        ex->work |= EXPLORER_WORK_SELECT;
        if (ex->select_later) {
            return stop; /* the selection goes on at the next step (its carries ran out) */
        }
        ex->bug_following = 0;
        ex->bug_hits = 0;
        ex->travel_frames = 0;
        if (ex->target != MAPS_NO_SLOT) {
            explorer_set_state(ex, EXPLORER_STATE_TRAVEL);
            ex->route.global_tries = 0;
            explorer_plan_route(ex);
            const explorer_landmark_t *t = &ex->lm[ex->target];
            if (!t->in_view) {
                ex->travel_counters.out_of_view++;
                ex->travel_counters.out_of_view_planned +=
                    (ex->route.mode == EXPLORER_TRAVEL_PLANNED && !ex->route.reach) ? 1u : 0u;
            }
            ex->travel_counters.blind_travels += t->track.valid ? 0u : 1u;
        } else if (ex->maps.landmark_count == 0u) {
            explorer_set_state(ex, EXPLORER_STATE_APPROACH); /* nothing seen yet: wander to the nearest boundary */
        } else if (explorer_frontier_begin(ex)) {
            /* nothing left to visit: a frontier trip (explorer_frontier.c) to look for more */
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
            explorer_set_state(ex, EXPLORER_STATE_DONE);
        }
        return stop;
    }
    case EXPLORER_STATE_APPROACH:
        if (ex->target != MAPS_NO_SLOT) {
            /* head for the landmark until the boundary of its obstacle is right ahead
             * (explorer_circuit.c), then CIRCUMNAVIGATE */
            if (!ex->lm[ex->target].track.valid || ex->state_frames > (uint32_t)tu->approach_max_frames) {
                explorer_set_state(ex, EXPLORER_STATE_SELECT);
                return stop;
            }
            return explorer_approach(ex, f);
        }
        /* nothing seen yet: wander (explorer_reactive.c) until a landmark shows */
        if (ex->maps.landmark_count > 0u) {
            explorer_set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        return explorer_wander(ex, f);
    case EXPLORER_STATE_TRAVEL: {
        if (ex->route.mode == EXPLORER_TRAVEL_FRONTIER) {
            return explorer_frontier_step(ex, f);
        }
        explorer_landmark_t *t = &ex->lm[ex->target];
        if (t->state == EXPLORER_LANDMARK_SEEN && !t->track.valid &&
            ex->travel_frames % (uint32_t)tu->carry_every_frames == 0u) {
            ex_carry_track(ex, ex->target); /* its pose grew too wide: carry it again from one in view */
        }
        if (t->state != EXPLORER_LANDMARK_SEEN || (!t->track.valid && !t->track.est.valid)) {
            explorer_set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        if (t->travel_frames < UINT16_MAX) {
            t->travel_frames++;
        }
        if (t->travel_frames > (uint32_t)tu->travel_total_max_frames) {
            t->state = EXPLORER_LANDMARK_UNREACHABLE; /* every way tried took too long */
            t->reason = EXPLORER_REASON_NO_PATH;
            explorer_set_state(ex, EXPLORER_STATE_SELECT);
            return stop;
        }
        if (++ex->travel_frames > (uint32_t)tu->travel_max_frames) {
            explorer_set_state(ex, EXPLORER_STATE_SELECT); /* this way took too long: try it again later, from elsewhere */
            return stop;
        }
        int32_t d, b;
        if (t->track.valid) {
            nav_track_landmark(&t->track, &d, &b);
            if (d < ex->nav.follow_mm + tu->approach_extra_mm) {
                explorer_set_state(ex, EXPLORER_STATE_APPROACH); /* close in until its obstacle is ahead */
                return stop;
            }
        } else if (!explorer_blind_goal(ex, t, &d, &b)) {
            explorer_set_state(ex, EXPLORER_STATE_SELECT); /* at its lookout, and not seen there */
            return stop;
        }
        /* along the plan (explorer_travel.c), else directly or reactively (explorer_reactive.c) */
        nav_cmd_t planned;
        if (ex->route.mode == EXPLORER_TRAVEL_PLANNED && explorer_follow_route(ex, f, &planned)) {
            return planned;
        }
        return explorer_reactive_travel(ex, f, d, b);
    }
    case EXPLORER_STATE_CIRCUMNAVIGATE:
        return explorer_circumnavigate(ex, f);
    case EXPLORER_STATE_DONE:
    case EXPLORER_STATE_FAULT:
    default:
        return stop;
    }
}

/* The rest of the last step, when it is still to do: its range ring into the grid chosen for
 * it, and its upkeep. */
static void finish_step(explorer_impl_t *ex)
{
    ex_ring_due(ex);
    if (ex->upkeep_due) {
        ex->upkeep_due = 0;
        explorer_upkeep(ex);
    }
}

explore_status_t explorer_step_command(explorer_t *handle, const sensor_frame_t *frame, motion_cmd_t *out)
{
    explorer_impl_t *ex = explorer_impl(handle);
    if (ex == NULL || frame == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    finish_step(ex); /* the last step's, when its caller did not finish it */
    out->seq = frame->seq;
    out->v_mm_s = 0;
    out->omega_bam_s = 0;
    ex->work = 0u;
    ex->carry_work = 0u;
    ex->graph_costs_fresh = 0;
    const frame_verdict_t verdict = frame_verdict(ex, frame);
    bool resync = false;
    if (verdict != FRAME_NEXT) {
        /* refused, unless it completes a run of refused frames that agree as a new sequence */
        resync = verdict != FRAME_BAD_COUNTS && resync_run(ex, frame);
        if (!resync) {
            count_refusal(ex, verdict);
            out->state = (uint8_t)ex->state;
            return EXPLORE_ERR_BAD_INPUT;
        }
        ex->counters.seq_resyncs++;
    }
    ex->resync_count = 0u;
    /* frames lost before this one (none at the first frame or a new sequence) and the time since
     * the last frame stepped (utime does not go back here) */
    const bool follows = ex->have_frame && !resync;
    const uint32_t lost = follows ? frame->seq - ex->last_seq - 1u : 0u;
    const uint64_t dt_us = follows ? (uint64_t)frame->utime - (uint64_t)ex->last_utime : 0u;
    if (lost > 0u) {
        ex->counters.seq_gaps++;
        ex->counters.frames_missed += lost;
    }
    ex->counters.frames++;
    ex->last_seq = frame->seq;
    ex->last_utime = frame->utime;
    ex->have_frame = 1;
    count_bad_elements(ex, frame);
    if (ex->def.mode == EXPLORER_MODE_HOLD) {
        ex->state = EXPLORER_STATE_STOPPED;
        out->state = (uint8_t)ex->state;
        return EXPLORE_OK;
    }
    if (resync) {
        begin_new_sequence(ex);
    } else if (lost > 0u) {
        carry_lost_motion(ex, lost, dt_us);
    }
    explorer_perceive(ex, frame);
    ex_home_track(ex, frame);
    if (ex_control_holds(ex)) {
        /* paused or estopped: still, perception going on, the state as it was */
        ex->upkeep_due = 1;
        out->state = (uint8_t)EXPLORER_STATE_STOPPED;
        return EXPLORE_OK;
    }
    const nav_cmd_t c = think(ex, frame);
    ex->upkeep_due = 1; /* explorer_step_finish: nothing of it goes into this command */
    /* never faster than nav's largest speed and turn rate: the bound of what lost frames hide */
    const int32_t v_max = nav_max_speed_mm_s(&ex->nav);
    out->v_mm_s = imath_clamp_i32(c.v_mm_s, -v_max, v_max);
    out->omega_bam_s = imath_clamp_i32(c.omega_bam_s, -NAV_MAX_TURN_BAM_S, NAV_MAX_TURN_BAM_S);
    out->state = (uint8_t)ex->state;
    return EXPLORE_OK;
}

void explorer_step_finish(explorer_t *handle)
{
    explorer_impl_t *ex = explorer_impl(handle);
    if (ex != NULL) {
        finish_step(ex);
    }
}

explore_status_t explorer_step(explorer_t *handle, const sensor_frame_t *frame, motion_cmd_t *out)
{
    const explore_status_t st = explorer_step_command(handle, frame, out);
    explorer_step_finish(handle);
    return st;
}

uint32_t explorer_step_work(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? 0u : ex->work;
}

const explorer_counters_t *explorer_counters(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return &ex->counters;
}

uint32_t explorer_landmark_count(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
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

explore_status_t explorer_landmark(const explorer_t *handle, uint32_t k, explorer_landmark_report_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL || k >= explorer_landmark_count(handle)) {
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
    out->travels = l->travels;
    out->looks = l->looks;
    out->circuits = l->attempts;
    out->travel_frames = l->travel_frames;
    return EXPLORE_OK;
}

explorer_search_result_t explorer_search_result(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? EXPLORER_SEARCH_NONE : (explorer_search_result_t)ex->search_result;
}

explorer_state_t explorer_state(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? EXPLORER_STATE_FAULT : ex->state;
}

const explorer_travel_counters_t *explorer_travel_counters(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return &ex->travel_counters;
}

explore_status_t explorer_travel(const explorer_t *handle, explorer_travel_report_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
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
