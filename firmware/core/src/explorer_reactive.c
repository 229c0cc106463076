/*
 * explorer_reactive.c — travel without a plan, Taylor & Kriegman 1993 §3: "directs the robot
 * toward the obstacle containing the landmark". Used when the target is in sight (DIRECT) and
 * when no plan can be made or kept (REACTIVE): head straight for it and, when something is in
 * the way, follow that boundary, bug-style, on the side the target is on (on the left when it
 * lies to the right of the nearest return ahead, else on the right), until the target is nearer than where
 * the obstacle was met (or, at the first obstacle of a travel, enough boundary has been
 * followed: the travel may have begun beside it) and the way to it is clear. A target known by
 * its point estimate alone (its pose box grew too wide) is travelled to the same way, heading
 * for a lookout in front of it (explorer_blind_goal). Before any landmark is seen, wander: straight ahead until
 * blocked, then round whatever it is, until a landmark shows.
 */
#include "explore/explorer.h"
#include "geom.h"
#include "imath.h"
#include "trig.h"
#include "explorer_internal.h"

bool ex_blocked_ahead(const explorer_impl_t *ex, const sensor_frame_t *f)
{
    return nav_blocked_ahead(f, ex->nav.follow_mm + ex->def.tuning.blocked_ahead_extra_mm);
}

nav_cmd_t explorer_reactive_travel(explorer_impl_t *ex, const sensor_frame_t *f, int32_t dist_mm, int32_t bearing_bam)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const int32_t d = dist_mm, b = bearing_bam;
    const int32_t ahead = nav_range_toward(f, b);
    if (ex->bug_following) {
        ex->bug_path_mm = imath_add_sat_i32(ex->bug_path_mm, imath_hypot_mm(f->odom_dx_mm, f->odom_dy_mm));
    }
    if (!ex->bug_following && ex_blocked_ahead(ex, f) && d > ex->nav.follow_mm + tu->approach_extra_mm) {
        /* something in the way: round it, bug-style, on the side the target is on: past the
         * obstacle's near end when the target lies to the right of its nearest point (the
         * boundary then on the left), else to the left of it (the boundary on the right). On a
         * wall that holds the target, this goes along the wall towards it, not round the room. */
        ex->bug_following = trig_wrap_bam(b - nav_nearest_front_bearing(f)) < 0 ? EXPLORER_BUG_LEFT
                                                                                  : EXPLORER_BUG_RIGHT;
        ex->bug_hit_dist_mm = d;
        ex->bug_path_mm = 0;
        if (ex->bug_hits < UINT8_MAX) {
            ex->bug_hits++;
        }
    } else if (ex->bug_following &&
               (d < ex->bug_hit_dist_mm - tu->bug_leave_margin_mm ||
                (ex->bug_hits <= 1u && ex->bug_path_mm > tu->bug_leave_path_mm)) &&
               (ahead >= d || ahead >= tu->bug_clear_ahead_mm) && b > -tu->bug_leave_bearing_bam &&
               b < tu->bug_leave_bearing_bam) {
        /* the way to it is clear, and it is nearer than where the obstacle was met, or, at the
         * first obstacle of this travel, the boundary has been followed for a while (the travel
         * may have begun beside it). At a later obstacle only nearer will do: leaving early
         * there sends the robot back and forth against a wall between it and the target,
         * where following on takes it round the wall's end or through the doorway. */
        ex->bug_following = 0;
    }
    if (ex->bug_following) {
        return ex->bug_following == EXPLORER_BUG_LEFT ? nav_follow_left(&ex->nav, f)
                                                      : nav_follow_right(&ex->nav, f);
    }
    return nav_go_toward(&ex->nav, d, b);
}

nav_cmd_t explorer_wander(explorer_impl_t *ex, const sensor_frame_t *f)
{
    if (ex->bug_following || ex_blocked_ahead(ex, f)) {
        ex->bug_following = EXPLORER_BUG_RIGHT;
        return nav_follow_right(&ex->nav, f);
    }
    return nav_go_to(&ex->nav, ex->def.tuning.wander_ahead_mm, 0);
}
