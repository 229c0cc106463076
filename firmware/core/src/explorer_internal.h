/*
 * explorer_internal.h — what the explorer's parts share, private to firmware/core/src.
 *
 *   explorer.c           entry points, frame checks, the state machine (§3 loop)
 *   explorer_perceive.c  pose tracks, sightings, relations, local maps, budgeted places/edges
 *   explorer_travel.c    target selection by place-graph cost, route planning and following
 *   explorer_circuit.c   approach, circumnavigation, closest approach, inside test, closure
 *   explorer_reactive.c  bug-style direct/reactive travel and wandering
 *   explorer_frontier.c  frontier trips: looking for landmarks not seen yet
 *
 * Every function here works on the one explorer_impl_t and reads its tunables from
 * ex->def.tuning (explorer.h); none keeps state of its own.
 */
#ifndef EXPLORE_EXPLORER_INTERNAL_H
#define EXPLORE_EXPLORER_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "explorer_impl.h"

/* ---- explorer.c ------------------------------------------------------------------------- */

/// Enter state `s` and restart its frame count (ex->state_frames = 0).
void explorer_set_state(explorer_impl_t *ex, explorer_state_t s);

/// True when `id` is a landmark id within EXPLORE_MAX_LANDMARK_ID.
bool ex_landmark_id_ok(uint32_t id);

/// True when an observation is usable: id in range, range and its bound not negative.
bool ex_obs_ok(const landmark_obs_t *o);

/* ---- explorer_perceive.c (§4.1, §4.2) ---------------------------------------------------- */

/// One frame's perception: carry every track over the odometry, take every sighting (an
/// UNSEEN or LOST landmark becomes SEEN), fuse every pair seen together into the relational
/// map, choose the local map the range ring goes into (the frontier trip's grid, else one in
/// view; the ring goes in after the command, ex_ring_due), mark visibility, and every
/// places_every_frames frames recompute one changed landmark's places (else every
/// pairs_every_frames frames, when none is under way, begin the rebuild of one pair's
/// place-graph edges: explorer_upkeep does it in slices).
void explorer_perceive(explorer_impl_t *ex, const sensor_frame_t *f);

/// After the state machine: one slice (at most PLACE_GRAPH_PAIR_STEP_CELLS cell tests) of the
/// place-graph pair job under way, unless this step made a local or global plan, a selection or
/// a frontier scan (then at the next step).
void explorer_upkeep(explorer_impl_t *ex);

/// Apply the frame's range ring to slot k's grid from the robot's pose there (k's track must
/// be valid); marks the grid dirty when any cell changed.
void ex_map_ring(explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k);

/// The step's range ring for slot k's grid, put off until after the command (explorer_perceive):
/// the ring and the robot's pose in k's frame now, which ex_ring_due applies.
void ex_ring_later(explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k);

/// The ring put off by ex_ring_later into its grid, now (nothing when none is due).
void ex_ring_due(explorer_impl_t *ex);

/// The same, when it is due for slot k only: for a plan in k's grid that must see this frame's
/// ring.
void ex_ring_due_for(explorer_impl_t *ex, uint8_t k);

/// When slot k has no valid track, give it one carried through the relational map from the
/// first slot with a valid track whose carried box is narrower than NAV_TRACK_MAX_WIDTH_MM (the
/// first one in view with a wider box renews k's point estimate). At most
/// EXPLORE_CARRY_WORK_PER_STEP compositions a step: false when the attempt stopped for that (the
/// next call goes on where it stopped), true when it is done (carried or not).
bool ex_carry_track(explorer_impl_t *ex, uint32_t k);

/// The robot in slot k's frame: the middle of its track into *pt (mm) and that point's cell
/// into *cell. False when the track is not valid or the point is off the grid.
bool ex_robot_cell(const explorer_impl_t *ex, uint8_t k, geom_point_t *pt, uint16_t *cell);

/// The place of slot k's grid the robot is in (k in view): the place holding its cell, else
/// one of the cell's four neighbours', else k's place whose centre is nearest within
/// start_place_near_mm. False when there is none.
bool ex_robot_place(const explorer_impl_t *ex, uint8_t k, place_handle_t *out);

/* ---- explorer_travel.c (§3 selection, §4.3 planning) ------------------------------------- */

/// The SEEN landmark nearest by place-graph path cost (unreached ones by their straight
/// distance × unplanned_scale_pct / 100 + unplanned_charge_mm); counts the selection and the
/// landmark's travels. Marks SEEN landmarks travelled to travel_max_tries times UNREACHABLE
/// (no way there). MAPS_NO_SLOT when none is left. A landmark without a valid track is first
/// carried (ex_carry_track) once per selection; when this step's carry work runs out before
/// every one was, MAPS_NO_SLOT with ex->select_later set: the selection goes on at the next step.
uint8_t explorer_select_target(explorer_impl_t *ex);

/// Blind travel to `t`, a landmark known by its point estimate alone: distance (mm) and bearing
/// (BAM, robot frame) of its lookout, lookout_mm in front of it along its facing and
/// lookout_step_mm farther at each look, into *dist_mm, *bearing_bam; true while it is to be
/// travelled to. At the lookout (within lookout_reach_mm) without seeing it, the look is counted
/// and false returned; after looks_max looks it is LOST (not recognised again where expected).
bool explorer_blind_goal(explorer_impl_t *ex, explorer_landmark_t *t, int32_t *dist_mm, int32_t *bearing_bam);

/// Plan the way to ex->target (one global try): DIRECT when it is in view or its place is
/// the only one left, PLANNED along a place-graph chain (or one stage through its own grid
/// when the graph does not reach it), REACTIVE (counted) after global_tries_max tries or
/// when no stage can be set up.
void explorer_plan_route(explorer_impl_t *ex);

/// One step along a PLANNED route into *out: local plans through each stage's grid, a local
/// replan when the way is blocked, a global replan after local_tries_max local plans or
/// stage_max_frames frames. False (nothing written) when the route left PLANNED.
bool explorer_follow_route(explorer_impl_t *ex, const sensor_frame_t *f, nav_cmd_t *out);

/// True when the way from the robot at `pt` to waypoint `w` (both slot k's frame, mm) is
/// blocked: a bump, or a beam within blocked_half_angle_bam of the waypoint's bearing reading
/// less than robot_radius_mm + blocked_gap_mm and less than the waypoint's distance.
bool ex_waypoint_blocked(const explorer_impl_t *ex, const sensor_frame_t *f, uint8_t k, geom_point_t pt,
                         geom_point_t w);

/// Head for point `p` (slot k's frame, mm) from the middle of the robot's pose box there.
nav_cmd_t ex_go_to_point(const explorer_impl_t *ex, uint8_t k, geom_point_t p);

/// A local plan through slot k's grid from cell `from` to the goal cells into ex->route.path
/// (counted, and marked as this step's grid-plan work): true when there is a path (also one cut
/// short at EXPLORE_MAX_WAYPOINTS), and then route.have_path set and its first waypoint next.
bool ex_local_plan(explorer_impl_t *ex, uint8_t k, uint16_t from, const uint8_t *goal);

/* ---- explorer_circuit.c (§3: approach, circumnavigation, Figure 2) ----------------------- */

/// APPROACH with a target whose track is valid: head for it until its obstacle is ahead
/// (blocked within follow + blocked_ahead_extra_mm) or it is within robot_radius_mm +
/// approach_contact_extra_mm; then begin the circuit and start following the boundary.
nav_cmd_t explorer_approach(explorer_impl_t *ex, const sensor_frame_t *f);

/// Begin a circuit round ex->target's obstacle: reset the circuit's odometry, anchor it in
/// the target's frame, forget every closest approach, enter CIRCUMNAVIGATE.
void explorer_begin_circuit(explorer_impl_t *ex);

/// One CIRCUMNAVIGATE step: integrate odometry, count boundary frames, record closest
/// approaches; finish the circuit when it closed (or grew past circuit_max_path_mm, as not
/// closed) and stop, else follow the boundary on the right.
nav_cmd_t explorer_circumnavigate(explorer_impl_t *ex, const sensor_frame_t *f);

/// The inside test for observation `o` of frame `f` (§3): the landmark lies on the boundary
/// side (the right, between -inside_side_max_bam and -inside_side_min_bam) and the beam
/// towards it (the nearest reading of the beam closest to its direction and that beam's two
/// neighbours) reads no more than its range + inside_beam_margin_mm and no more than
/// follow × inside_beam_follow_pct / 100 + inside_beam_margin_mm, and the landmark lies no
/// farther than beam × inside_beam_follow_pct / 100 + inside_beam_margin_mm (on the boundary the
/// beam met, not far behind it: seen through a transparent obstacle).
bool explorer_landmark_inside(const explorer_impl_t *ex, const sensor_frame_t *f, const landmark_obs_t *o);

/// Keep, for every known landmark in view, its closest approach this circuit and the inside
/// test's answer there; a pass about as close (within a quarter) more than half of
/// circuit_lap_bam later takes its place, so that the last lap's pass is the one kept.
void explorer_record_closest(explorer_impl_t *ex, const sensor_frame_t *f);

/// True when the circuit has closed: long enough, along a boundary for enough of its frames,
/// turned at least circuit_min_turn_bam, and back near its start (in the anchor's frame when
/// it is in view, else by odometry) — or turned circuit_sure_turn_bam.
bool explorer_circuit_closed(const explorer_impl_t *ex);

/// End the circuit: when closed, every landmark found inside becomes VISITED (inside the
/// circled obstacle); a target not found inside counts an attempt and becomes UNREACHABLE
/// when the circuit did not close or after circuit_max_attempts. Then SELECT.
void explorer_finish_circuit(explorer_impl_t *ex, bool closed);

/* ---- explorer_reactive.c (§3 bug-style travel) ------------------------------------------- */

/// True when the way ahead is blocked within follow + blocked_ahead_extra_mm (or a bump).
bool ex_blocked_ahead(const explorer_impl_t *ex, const sensor_frame_t *f);

/// One step of direct/reactive travel to the target at `dist_mm`, `bearing_bam` (robot
/// frame): straight for it, or round the boundary of whatever is in the way, bug-style,
/// until it is nearer by bug_leave_margin_mm (or, at the first obstacle of the travel,
/// bug_leave_path_mm were followed) and the way to it is clear.
nav_cmd_t explorer_reactive_travel(explorer_impl_t *ex, const sensor_frame_t *f, int32_t dist_mm, int32_t bearing_bam);

/// Nothing seen yet: straight ahead until blocked, then round whatever it is.
nav_cmd_t explorer_wander(explorer_impl_t *ex, const sensor_frame_t *f);

/* ---- explorer_frontier.c (looking for landmarks not seen yet) ----------------------------- */
/// No landmark is left to visit: plan a frontier trip (a local path to the unknown edge of the
/// known map of a landmark whose pose is known; when no grid near has a way to one, a wander
/// trip: straight ahead, then along what blocks the way) and enter TRAVEL with the FRONTIER
/// travel mode. The choice takes several steps in SELECT: the first scans the grids near, each
/// next one makes one local plan; true while it goes on or once the trip has begun. False when
/// frontier_max_trips trips in a row found no new landmark: exploration is over.
bool explorer_frontier_begin(explorer_impl_t *ex);

/// True while an estop or a pause holds the robot still (explorer_control.c): the step perceives
/// and answers with a stop.
bool ex_control_holds(const explorer_impl_t *ex);

/// Keep the start (home): carried by odometry until a landmark with a pose box is in view, then
/// placed in its frame once; afterwards the robot's distance from it and the bound, for the
/// control status. Every stepped frame, after perception.
void ex_home_track(explorer_impl_t *ex, const sensor_frame_t *f);

/// One step of a return home (ctl.home GOING): to within lookout_reach_mm of the start, then DONE.
nav_cmd_t explorer_home_step(explorer_impl_t *ex, const sensor_frame_t *f);

/// One step of a frontier trip: follow the path, replanning when the way is blocked; back to
/// SELECT (stop) when a landmark to visit shows up, at the goal, or when the trip cannot go on
/// (then its goal is not tried again).
nav_cmd_t explorer_frontier_step(explorer_impl_t *ex, const sensor_frame_t *f);

#endif /* EXPLORE_EXPLORER_INTERNAL_H */
