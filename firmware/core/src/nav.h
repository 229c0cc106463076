/*
 * nav.h — the explorer's motion primitives on the range ring and bumper (Taylor & Kriegman
 * 1993, §2–§3: "circumnavigates this obstacle using sonar and tactile sensors"), and the
 * robot's pose tracks in landmark frames (§4: positions are only ever known relative to
 * landmarks; between sightings odometry carries them, with bounds that grow).
 *
 * Units: mm, mm/s, BAM, BAM/s. The range ring: beam k of n points at k·65536/n BAM,
 * counter-clockwise from the heading, ranges measured from the robot's centre.
 */
#ifndef EXPLORE_NAV_H
#define EXPLORE_NAV_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/frame.h"
#include "interval.h"

/// One BAM/s per rad/s is 65536 / 2π ≈ 10430.
#define NAV_BAM_PER_RAD 10430

/// Speed of the bumper's back-off (forward or backward), mm/s.
#define NAV_BACKOFF_MM_S 100

/// The largest turn rate any motion primitive commands, BAM/s (1 rad/s).
#define NAV_MAX_TURN_BAM_S NAV_BAM_PER_RAD

/// Settings of the motion primitives.
typedef struct nav_def {
    int32_t follow_mm;           ///< boundary following: wanted range from the robot's centre to the wall, mm
    int32_t cruise_mm_s;         ///< speed on clear ground, mm/s
} nav_def_t;

/// A command of the motion primitives.
typedef struct nav_cmd {
    int32_t v_mm_s;              ///< forward speed, mm/s
    int32_t omega_bam_s;         ///< turn rate, counter-clockwise, BAM/s
} nav_cmd_t;

/// The largest forward speed any motion primitive commands, either way, mm/s: the cruise speed,
/// or the bumper's back-off when that is faster. explorer_step holds every command within it and
/// within NAV_MAX_TURN_BAM_S: the bound of the motion that lost frames hide (frame.h).
int32_t nav_max_speed_mm_s(const nav_def_t *def);

/// The smallest range of the beams pointing within [from_bam, to_bam] (relative to the heading,
/// from <= to, either may be negative), mm; range_max_mm when no beam points there.
int32_t nav_min_range(const sensor_frame_t *f, int32_t from_bam, int32_t to_bam);

/// The range of the beam pointing closest to `angle_bam` (relative to the heading), mm.
int32_t nav_range_toward(const sensor_frame_t *f, int32_t angle_bam);

/// Follow the boundary keeping it on the robot's right at def->follow_mm: the closest point of
/// the boundary on the right (beams from -160° round to +25°; two neighbouring hits less than
/// follow_mm apart are one stretch of boundary, hits farther apart have open space between
/// them) is held abeam at follow_mm. So the robot rounds convex corners, pillars and the ends
/// of thin slabs on a circle of about follow_mm, and follows the boundary through doorways and
/// gaps wider than about twice follow_mm instead of passing them by. It turns left on the spot
/// at a wall ahead (within follow_mm + 150), curves right when nothing is within twice
/// follow_mm on the right, and on a bump moves away from the nearest return.
nav_cmd_t nav_follow_right(const nav_def_t *def, const sensor_frame_t *f);

/// nav_follow_right's mirror image: the boundary held on the robot's left (the ring read with
/// beam k as beam -k, the turn reversed). It turns right on the spot at a wall ahead.
nav_cmd_t nav_follow_left(const nav_def_t *def, const sensor_frame_t *f);

/// The bearing of the nearest return of the ring's front half (-90° to +90°, relative to the
/// heading), BAM; 0 when the ring has no beams there.
int32_t nav_nearest_front_bearing(const sensor_frame_t *f);

/// Head for the point (dx, dy) mm in the robot's frame: turn on the spot when it lies more
/// than 60° off the heading, slow down near it.
nav_cmd_t nav_go_to(const nav_def_t *def, int32_t dx_mm, int32_t dy_mm);

/// nav_go_to for the point `dist_mm` away in direction `bearing_bam` (robot frame).
nav_cmd_t nav_go_toward(const nav_def_t *def, int32_t dist_mm, int32_t bearing_bam);

/// True when the way ahead is blocked within `clear_mm` (or the bumper is pressed).
bool nav_blocked_ahead(const sensor_frame_t *f, int32_t clear_mm);

/// A point estimate of the robot's pose in a landmark's frame: the middle of the last pose box,
/// carried by odometry as if it were exact. It has no bound and is never dropped, so it says
/// where to look for a landmark whose box grew too wide to act on; it never decides anything
/// that needs a bound (the inside test, circuit closure, map updates).
typedef struct nav_estimate {
    int32_t x_mm;                ///< robot in the landmark frame, mm
    int32_t y_mm;
    int32_t theta_bam;           ///< robot heading in the landmark frame, BAM
    int16_t x_frac;              ///< the part of a mm dead reckoning has added beyond x_mm, Q15 (0..32767)
    int16_t y_frac;              ///< ... beyond y_mm
    uint8_t valid;               ///< 1 once the landmark was seen or its pose carried
} nav_estimate_t;

/// The robot's pose in one landmark's frame, with bounds.
typedef struct nav_track {
    ipose_t pose;                ///< robot in the landmark frame: x, y mm; theta BAM
    uint32_t seen_frame;         ///< frame count of the last sighting
    uint8_t valid;               ///< 1 while the pose is known well enough to act on
    nav_estimate_t est;          ///< the unbounded point estimate (kept when `valid` drops)
} nav_track_t;

/// Farthest a point estimate may be from its landmark, mm (1000 km); one carried farther is
/// dropped, so no sum of increments overflows its `int32_t`.
#define NAV_ESTIMATE_LIMIT_MM 1000000000

/// Largest position width a track may grow to before it is dropped, mm.
#define NAV_TRACK_MAX_WIDTH_MM 6000

/// One frame's odometry increment with its bounded box (nav_odometry), for carrying many
/// tracks over it (nav_track_odometry_by).
typedef struct nav_odometry {
    int32_t dx_mm;               ///< the increment, mm (robot frame at the period's start)
    int32_t dy_mm;
    int32_t dtheta_bam;          ///< BAM
    ipose_t step;                ///< the increment's box under the odometry bounds (mm, BAM)
} nav_odometry_t;

/// The increment (dx, dy, dtheta) and its box under the bounds `b`, as nav_track_odometry takes
/// it: each of dx, dy within d·trans_permille/1000 + trans_mm, dtheta within
/// |dtheta|·rot_permille/1000 + d·rot_bam_per_m/1000 + rot_bam (each term rounded down).
nav_odometry_t nav_odometry(const explorer_odometry_bounds_t *b, int32_t dx_mm, int32_t dy_mm, int32_t dtheta_bam);

/// nav_track_odometry over an increment prepared once by nav_odometry (the same result).
void nav_track_odometry_by(nav_track_t *t, const nav_odometry_t *odometry);

/// Carry `t` over one odometry increment (dx, dy mm in the robot frame at the period's start,
/// dtheta BAM) with the odometry bounds `b` (explorer_odometry_bounds_t: each of dx, dy within
/// d·trans_permille/1000 + trans_mm, dtheta within |dtheta|·rot_permille/1000 +
/// d·rot_bam_per_m/1000 + rot_bam, d = |(dx, dy)|); drops it when it grew too wide. The point
/// estimate is carried too (exactly, without bounds), also when the box is no longer valid.
void nav_track_odometry(nav_track_t *t, const explorer_odometry_bounds_t *b, int32_t dx_mm, int32_t dy_mm,
                        int32_t dtheta_bam);

/// How far the robot may have travelled (*dist_mm, in any direction) and turned (*turn_bam,
/// either way) in `missing_us` µs of motion the core did not see (lost frames): the largest
/// speed and turn rate it commands (nav_max_speed_mm_s, NAV_MAX_TURN_BAM_S) times
/// (100 + margin_pct) / 100 (margin_pct at most 1000), times the time, each rounded up; 0 and 0
/// for no time. `missing_us` beyond NAV_UNSEEN_MAX_US counts as that much (every box is far wider
/// than NAV_TRACK_MAX_WIDTH_MM by then).
void nav_unseen_motion(const nav_def_t *def, uint64_t missing_us, uint32_t margin_pct, uint32_t *dist_mm,
                       uint32_t *turn_bam);

/// The longest unseen motion nav_unseen_motion works out exactly, µs (10^4 s).
#define NAV_UNSEEN_MAX_US 10000000000ull

/// Widen `t` for motion it did not see: any displacement of at most `dist_mm` in the robot frame
/// and any turn of at most `turn_bam` either way, composed onto the box before the next frame's
/// odometry (sound: the robot's path in that time is at most dist_mm long). The track is dropped
/// when it grew too wide, as by odometry. The point estimate is left as it is (it has no bound).
void nav_track_unseen_motion(nav_track_t *t, uint32_t dist_mm, uint32_t turn_bam);

/// Take a sighting: `meas` (relmap_robot_in_landmark) intersected with the carried pose, or
/// `meas` alone when they do not meet or the track was not valid. The point estimate becomes
/// the middle of the new box.
void nav_track_sighting(nav_track_t *t, const ipose_t *meas, uint32_t frame);

/// Set the point estimate to the middle of `pose` (a pose carried through the relational map,
/// however wide); the box and `valid` are left as they are.
void nav_track_set_estimate(nav_track_t *t, const ipose_t *pose);

/// The landmark seen from the robot by the point estimate: distance (mm) and direction in the
/// robot frame (BAM). False (outputs untouched) when there is no estimate.
bool nav_track_estimate_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam);

/// The point (x, y) mm of the landmark's frame in the robot frame by the point estimate, into
/// *dx_mm, *dy_mm. False (outputs untouched) when there is no estimate.
bool nav_track_estimate_to_robot(const nav_track_t *t, int32_t x_mm, int32_t y_mm, int32_t *dx_mm,
                                 int32_t *dy_mm);

/// The landmark seen from the robot: distance (mm) and direction in the robot frame (BAM),
/// from the middle of the track's pose box.
void nav_track_landmark(const nav_track_t *t, int32_t *dist_mm, int32_t *bearing_bam);

#endif /* EXPLORE_NAV_H */
