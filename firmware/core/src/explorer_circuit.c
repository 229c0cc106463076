/*
 * explorer_circuit.c — approaching a landmark's obstacle and circumnavigating it, Taylor &
 * Kriegman 1993 §3 (Figure 2). The approach heads for the landmark until the boundary of its
 * obstacle is right ahead; the circuit then follows that boundary on the right, keeping every
 * landmark's closest approach and, there, the inside test: a landmark is inside the circled
 * obstacle when it lay on the boundary side of the robot and the range beam towards it met the
 * boundary no farther than the landmark, and near the robot (the boundary followed, not another
 * obstacle across a gap), and the landmark lay not far beyond where the beam met it (not on
 * another obstacle seen through a transparent one). Closure is decided in the frame of the landmark seen at the circuit's
 * start (its track, corrected by every sighting), with odometry alone as the fallback when that
 * landmark is out of view; a full turn of heading is required either way, and two full turns
 * close a circuit whatever the position estimates say.
 */
#include "explore/explorer.h"
#include "geom.h"
#include "imath.h"
#include "trig.h"
#include "explorer_internal.h"

static const nav_cmd_t stop = {0, 0};

static int32_t obs_landmark_bearing(const landmark_obs_t *o)
{
    /* the landmark seen from the robot: direction (β + 180°) - φ in the robot frame */
    return trig_wrap_bam((int32_t)o->bearing_bam + 32768 - (int32_t)o->heading_bam);
}

static void integrate_circuit_odometry(explorer_impl_t *ex, const sensor_frame_t *f)
{
    const int32_t c = trig_cos(ex->circuit_th_bam), s = trig_sin(ex->circuit_th_bam);
    int64_t dx, dy;
    imath_rotate_q15(c, s, f->odom_dx_mm, f->odom_dy_mm, &dx, &dy);
    /* sums of increments, saturated: a real circuit ends far from the limits, any frame may not */
    ex->circuit_x_mm = imath_add_sat_i32(ex->circuit_x_mm, dx);
    ex->circuit_y_mm = imath_add_sat_i32(ex->circuit_y_mm, dy);
    ex->circuit_th_bam = trig_wrap_bam(ex->circuit_th_bam + f->odom_dtheta_bam);
    ex->circuit_turn_bam = imath_add_sat_i32(ex->circuit_turn_bam, f->odom_dtheta_bam);
    ex->circuit_path_mm = imath_add_sat_i32(ex->circuit_path_mm, imath_hypot_mm(f->odom_dx_mm, f->odom_dy_mm));
}

nav_cmd_t explorer_approach(explorer_impl_t *ex, const sensor_frame_t *f)
{
    /* the circuit then starts by turning left, which puts the boundary on the right */
    int32_t d, b;
    nav_track_landmark(&ex->lm[ex->target].track, &d, &b);
    if (ex_blocked_ahead(ex, f) || d < ex->def.robot_radius_mm + ex->def.tuning.approach_contact_extra_mm) {
        explorer_begin_circuit(ex);
        return nav_follow_right(&ex->nav, f);
    }
    return nav_go_toward(&ex->nav, d, b);
}

void explorer_begin_circuit(explorer_impl_t *ex)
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
    explorer_set_state(ex, EXPLORER_STATE_CIRCUMNAVIGATE);
}

/* The range ring towards angle a (robot frame, BAM): the nearest reading of the beam closest to a
 * and its two neighbours. A landmark at the corner of what is followed lies between beams; the
 * one beam nearest its direction may pass the corner by and read open space. */
static int32_t beam_near(const sensor_frame_t *f, int32_t a)
{
    int32_t beam = nav_range_toward(f, a);
    if (f->range_count > 0u) {
        const int32_t step = (int32_t)(65536u / f->range_count);
        const int32_t left = nav_range_toward(f, a + step), right = nav_range_toward(f, a - step);
        beam = left < beam ? left : beam;
        beam = right < beam ? right : beam;
    }
    return beam;
}

bool explorer_landmark_inside(const explorer_impl_t *ex, const sensor_frame_t *f, const landmark_obs_t *o)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const int32_t a = obs_landmark_bearing(o);
    const bool on_boundary_side = a <= -tu->inside_side_min_bam && a >= -tu->inside_side_max_bam; /* the right: the followed side */
    /* the beam towards it ends at the landmark (on the boundary it lies on), and that
     * boundary is the one followed: near the robot, not another obstacle across a gap */
    const int32_t beam = beam_near(f, a);
    const bool beam_meets_it = beam <= o->range_mm + tu->inside_beam_margin_mm &&
                               beam <= ex->nav.follow_mm * tu->inside_beam_follow_pct / 100 + tu->inside_beam_margin_mm;
    /* ... and the landmark lies on that boundary, not far behind it: vision sees through a
     * transparent obstacle, the range ring does not, and a landmark on another obstacle across
     * the room then lies beyond the boundary the beam met (a pocket too narrow for the ring's
     * beam keeps its landmark within the same share) */
    const bool on_that_boundary = (int64_t)o->range_mm <=
                                  (int64_t)beam * tu->inside_beam_follow_pct / 100 + tu->inside_beam_margin_mm;
    return on_boundary_side && beam_meets_it && on_that_boundary;
}

/* True when landmark l's closest approach came in the circuit's last lap: within
 * circuit_lap_bam of turning of where the circuit is now. A circuit that began on one boundary
 * and went on along another (a piece of furniture near the wall, then the wall through every
 * room) never comes back to its start, and closes by circuit_sure_turn_bam round the second;
 * what was passed on the first is not inside what was circled. The window is wider than one
 * turn: a circuit begins with a left turn, and concave boundaries swing the heading back and
 * forth. */
static bool in_last_lap(const explorer_impl_t *ex, const explorer_landmark_t *l)
{
    const int64_t d = (int64_t)ex->circuit_turn_bam - l->closest_turn_bam;
    return (d < 0 ? -d : d) <= (int64_t)ex->def.tuning.circuit_lap_bam;
}

/* Keep each landmark in view's closest approach, whether the boundary lay between (§3), and
 * how far the circuit had turned then. */
void explorer_record_closest(explorer_impl_t *ex, const sensor_frame_t *f)
{
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        uint8_t slot;
        if (!ex_obs_ok(o) || maps_landmark_find(&ex->maps, o->id, &slot) != EXPLORE_OK) {
            continue;
        }
        explorer_landmark_t *l = &ex->lm[slot];
        /* a closer approach, or one about as close (within a quarter) a lap later: a circuit
         * whose closure was not seen on its first lap passes its landmarks again, and the last
         * lap is the one that counts */
        const int64_t lapped = (int64_t)ex->circuit_turn_bam - l->closest_turn_bam;
        const bool again = (lapped < 0 ? -lapped : lapped) > (int64_t)ex->def.tuning.circuit_lap_bam / 2 &&
                           (int64_t)o->range_mm <= (int64_t)l->closest_mm + l->closest_mm / 4;
        if (l->closest_mm >= 0 && o->range_mm >= l->closest_mm && !again) {
            continue;
        }
        const bool inside = explorer_landmark_inside(ex, f, o);
        l->closest_mm = o->range_mm;
        l->closest_inside = (uint8_t)inside;
        l->closest_turn_bam = ex->circuit_turn_bam;
    }
}

/* Landmark l was found inside the circled obstacle: at its closest approach in the last lap,
 * the boundary lay between it and the robot. */
static bool counts_inside(const explorer_impl_t *ex, const explorer_landmark_t *l)
{
    const int32_t turn = ex->circuit_turn_bam < 0 ? -ex->circuit_turn_bam : ex->circuit_turn_bam;
    const bool sure_closed = turn >= ex->def.tuning.circuit_sure_turn_bam;
    return l->closest_mm >= 0 && l->closest_inside && (!sure_closed || in_last_lap(ex, l));
}

/* The landmark that names the circled obstacle: the target when it was found inside, else the
 * inside landmark the robot passed nearest (the one most surely on the boundary followed). */
static int32_t circuit_reference(const explorer_impl_t *ex)
{
    if (ex->target != MAPS_NO_SLOT && counts_inside(ex, &ex->lm[ex->target])) {
        return maps_landmark_id(&ex->maps, ex->target);
    }
    int32_t best = -1, best_mm = INT32_MAX;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        const explorer_landmark_t *l = &ex->lm[k];
        if (counts_inside(ex, l) && l->closest_mm < best_mm) {
            best_mm = l->closest_mm;
            best = maps_landmark_id(&ex->maps, (uint8_t)k);
        }
    }
    return best;
}

void explorer_finish_circuit(explorer_impl_t *ex, bool closed)
{
    const int32_t reference = circuit_reference(ex);
    bool target_inside = false;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        explorer_landmark_t *l = &ex->lm[k];
        if (closed && counts_inside(ex, l) && l->state != EXPLORER_LANDMARK_VISITED) {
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
        } else if ((uint32_t)t->attempts >= (uint32_t)ex->def.tuning.circuit_max_attempts) {
            t->state = EXPLORER_LANDMARK_UNREACHABLE;
            t->reason = EXPLORER_REASON_GAVE_UP;
        }
    }
    ex->target = MAPS_NO_SLOT;
    explorer_set_state(ex, EXPLORER_STATE_SELECT);
}

bool explorer_circuit_closed(const explorer_impl_t *ex)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    if (ex->circuit_path_mm < tu->circuit_min_path_mm ||
        (uint64_t)ex->circuit_wall_frames * 100u < (uint64_t)ex->state_frames * (uint64_t)tu->circuit_wall_share_pct) {
        return false; /* not long enough, or not along a boundary for most of the way */
    }
    const int32_t turn = ex->circuit_turn_bam < 0 ? -ex->circuit_turn_bam : ex->circuit_turn_bam;
    if (turn < tu->circuit_min_turn_bam) {
        return false;
    }
    if (turn >= tu->circuit_sure_turn_bam) {
        return true; /* two full turns of heading along a boundary: round it, whatever the estimates say */
    }
    if (ex->anchor != MAPS_NO_SLOT && ex->lm[ex->anchor].in_view) {
        /* in the frame of the landmark seen at the start; the tolerance grows with how well
         * the two positions are known (half the mean width of each box) */
        const nav_track_t *t = &ex->lm[ex->anchor].track;
        const int64_t dx = (int64_t)interval_mid(t->pose.x) - ex->anchor_start.x_mm;
        const int64_t dy = (int64_t)interval_mid(t->pose.y) - ex->anchor_start.y_mm;
        const int64_t tol = tu->circuit_close_mm + ex->anchor_start_width_mm / 4 +
                            ((int64_t)interval_width(t->pose.x) + interval_width(t->pose.y)) / 4;
        return dx * dx + dy * dy <= tol * tol;
    }
    /* fallback: odometry alone */
    const int64_t dx = ex->circuit_x_mm, dy = ex->circuit_y_mm;
    return dx * dx + dy * dy <= (int64_t)tu->circuit_close_mm * tu->circuit_close_mm;
}

nav_cmd_t explorer_circumnavigate(explorer_impl_t *ex, const sensor_frame_t *f)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    integrate_circuit_odometry(ex, f);
    if (nav_min_range(f, tu->circuit_wall_from_bam, tu->circuit_wall_to_bam) <
        ex->nav.follow_mm * tu->circuit_wall_range_pct / 100) {
        ex->circuit_wall_frames++;
    }
    explorer_record_closest(ex, f);
    if (explorer_circuit_closed(ex)) {
        explorer_finish_circuit(ex, true);
        return stop;
    }
    if (ex->circuit_path_mm > tu->circuit_max_path_mm) {
        explorer_finish_circuit(ex, false);
        return stop;
    }
    return nav_follow_right(&ex->nav, f);
}
