/*
 * explorer.h — the one entry point of the exploration core.
 *
 *     static explorer_t ex;
 *     explorer_def_t def = explorer_default_def();
 *     explorer_init(&ex, &def);
 *     for (;;) { read frame; explorer_step(&ex, &frame, &cmd); send cmd; }
 *
 * or, with the step's upkeep after the command is on its way (explorer_step_command):
 *
 *     for (;;) { read frame; explorer_step_command(&ex, &frame, &cmd); send cmd; explorer_step_finish(&ex); }
 *
 * The core is pure: no I/O, no heap, no clock. Everything it remembers lives in explorer_t,
 * which the caller owns (usually one static object) and reads only through these functions and
 * the read-only views of explorer_views.h.
 */
#ifndef EXPLORE_EXPLORER_H
#define EXPLORE_EXPLORER_H

#include <stdint.h>

#include "explore/config.h"
#include "explore/frame.h"
#include "explore/status.h"

/// Exploration mode.
typedef enum explorer_mode {
    EXPLORER_MODE_EXPLORE = 0,   ///< visit every reachable landmark
    EXPLORER_MODE_SEARCH = 1,    ///< stop when search_target is found, or report it absent
    EXPLORER_MODE_HOLD = 2,      ///< answer every frame with a stop (bring-up, tests)
} explorer_mode_t;

/// The explorer's behavioural tunables: thresholds, limits and budgets of the §3 loop and the
/// §4 map upkeep. Each line gives the unit, the default (explorer_default_def) and the range
/// explorer_init accepts (inclusive; EXPLORE_ERR_ARG outside it). Angles are BAM (65536 = one
/// turn); "follow" is the boundary-following distance, robot_radius_mm + standoff_mm.
/// Capacities are not here: they are in config.h.
typedef struct explorer_tuning {
    /* perception upkeep (§4.1, §4.2) */
    int32_t places_every_frames;     ///< frames between two place recomputations, frames (default 40, 1..1000)
    int32_t pairs_every_frames;      ///< frames between the starts of two place-graph pair rebuilds (each done in slices over some steps), frames (default 20, 1..1000)
    int32_t overlap_pct;             ///< place-graph overlap rule: share of a cell's footprint inside the place, % (default 50, 50..100)
    int32_t start_place_near_mm;     ///< a plan may start from a place whose centre is this near the robot, mm (default 1500, 0..20000)
    /* target selection (§3) */
    int32_t unplanned_scale_pct;     ///< selection: straight distance to a landmark the graph does not reach, weighed by this, % (default 150, 100..1000)
    int32_t unplanned_charge_mm;     ///< selection: added to that weighed distance, mm (default 1000, 0..100000)
    int32_t travel_max_tries;        ///< travels to one landmark before it is unreachable (no way there), count (default 6, 1..255)
    int32_t travel_max_frames;       ///< frames of one travel before it is broken off (the landmark stays to visit), frames (default 3000, 1..60000)
    int32_t travel_total_max_frames; ///< frames travelling to one landmark over all its travels before it is unreachable, frames (default 9000, 1..60000)
    /* planned travel (§4.3) */
    int32_t global_tries_max;        ///< global plans for one target before travelling reactively, count (default 4, 1..255)
    int32_t local_tries_max;         ///< local plans for one stage before replanning globally, count (default 4, 1..255)
    int32_t stage_max_frames;        ///< frames for one stage of a plan before replanning globally, frames (default 600, 1..100000)
    int32_t waypoint_reach_mm;       ///< a waypoint of a local path counts as reached this near, mm (default 300, 1..5000)
    int32_t blocked_gap_mm;          ///< a local path is blocked when an obstacle is within robot_radius_mm + this, mm (default 100, 0..2000)
    int32_t blocked_half_angle_bam;  ///< the blocked test looks this far either side of the waypoint's bearing, BAM (default 3640 = 20°, 0..16384)
    /* direct and reactive travel, bug-style (§3) */
    int32_t blocked_ahead_extra_mm;  ///< the way ahead is blocked within follow + this, mm (default 150, 0..2000)
    int32_t bug_leave_margin_mm;     ///< a boundary may be left once the target is this much nearer than where it was met, mm (default 200, 0..5000)
    int32_t bug_leave_path_mm;       ///< ... or, at the first obstacle met on the way, once this much boundary has been followed, mm (default 1500, 0..100000)
    int32_t bug_clear_ahead_mm;      ///< ... and the beam towards the target reads at least its distance or this, mm (default 1500, 0..20000)
    int32_t bug_leave_bearing_bam;   ///< ... and the target lies within this of the heading, BAM (default 18204 = 100°, 0..32768)
    int32_t wander_ahead_mm;         ///< nothing seen yet: head for the point this far straight ahead, mm (default 1000, 100..10000)
    /* blind travel: to a landmark known by its point estimate alone (nav_estimate_t) */
    int32_t blind_charge_mm;         ///< selection: added to the weighed distance of such a landmark, mm (default 2000, 0..100000)
    int32_t carry_every_frames;      ///< frames between two carries of its pose through the relational map, frames (default 10, 1..1000)
    int32_t lookout_mm;              ///< its lookout lies this far in front of it (along its facing), mm (default 1500, 0..10000)
    int32_t lookout_step_mm;         ///< ... the second this much farther, then 45° to either side of the facing, farther by this at each pair, mm (default 1000, 0..10000)
    int32_t lookout_reach_mm;        ///< a lookout counts as reached this near, mm (default 600, 100..5000)
    int32_t looks_max;               ///< lookouts reached without seeing it before it is lost, count (default 4, 1..255)
    /* frontier trips: looking for landmarks not yet seen, once none is left to visit */
    int32_t frontier_max_trips;      ///< trips in a row that find no new landmark before exploration ends, count (default 12, 0..255; 0: none)
    int32_t frontier_trip_max_frames; ///< frames of one trip before it is given up, frames (default 900, 1..60000)
    int32_t frontier_range_mm;       ///< frontier cells lie at most this far from their landmark, mm (default 8000, 500..20000)
    int32_t frontier_tried_mm;       ///< a cell this near a goal already tried is not a frontier any more, mm (default 1000, 0..10000)
    int32_t frontier_min_mm;         ///< frontier cells lie at least this far from the robot, mm (default 3000, 0..10000)
    /* approach and circumnavigation (§3) */
    int32_t approach_extra_mm;       ///< travel ends and the approach begins this far beyond follow from the landmark, mm (default 450, 0..5000)
    int32_t approach_max_frames;     ///< frames of approach before selecting again, frames (default 300, 1..100000)
    int32_t approach_contact_extra_mm; ///< the circuit starts when the landmark is within robot_radius_mm + this, mm (default 100, 0..2000)
    int32_t circuit_min_path_mm;     ///< a circuit is at least this long, mm (default 1500, 0..100000)
    int32_t circuit_max_path_mm;     ///< a circuit is given up (unreachable, blocked) after this much travel, mm (default 200000, 1000..1000000)
    int32_t circuit_close_mm;        ///< back within this of its start closes a circuit (plus the pose boxes' widths / 4), mm (default 700, 1..10000)
    int32_t circuit_min_turn_bam;    ///< heading turned, either way, before a circuit can close, BAM (default 60074 = 330°, 32768..196608)
    int32_t circuit_sure_turn_bam;   ///< heading turned that closes a circuit whatever the positions say, BAM (default 125610 = 690°, circuit_min_turn_bam..327680)
    int32_t circuit_wall_from_bam;   ///< a boundary counts as beside the robot when a beam from here ... BAM (default -24576 = -135°, -32768..circuit_wall_to_bam)
    int32_t circuit_wall_to_bam;     ///< ... to here (relative to the heading), BAM (default 5461 = 30°, circuit_wall_from_bam..32767)
    int32_t circuit_wall_range_pct;  ///< ... reads less than this share of follow, % (default 200, 50..1000)
    int32_t circuit_wall_share_pct;  ///< a circuit closes only with a boundary beside it in at least this share of its frames, % (default 50, 0..100)
    int32_t circuit_lap_bam;         ///< a circuit closed by circuit_sure_turn_bam counts a landmark only when its closest approach came within this much turning of the end (its last lap), BAM (default 98304 = 540°, 32768..327680)
    int32_t circuit_max_attempts;    ///< circuits for a landmark not found inside before it is unreachable (gave up), count (default 2, 1..255)
    /* the inside test (§3, Figure 2) */
    int32_t inside_side_min_bam;     ///< boundary side: the landmark lies between -this ... BAM (default 3640 = 20°, 0..inside_side_max_bam - 1)
    int32_t inside_side_max_bam;     ///< ... and -this from the heading (the right), BAM (default 29127 = 160°, inside_side_min_bam + 1..32768)
    int32_t inside_beam_margin_mm;   ///< the beam towards the landmark may read this much beyond it, mm (default 300, 0..5000)
    int32_t inside_beam_follow_pct;  ///< ... and at most this share of follow, plus the margin, %  (default 200, 50..1000)
    /* search mode */
    int32_t search_confirm;          ///< sightings that confirm the search target, count (default 3, 1..65535)
} explorer_tuning_t;

/// Ring layout of every landmark's local map, a polar grid centred on the landmark (paper §4.1):
/// EXPLORE_GRID_RINGS rings whose width grows linearly from first_ring_mm to the outer radius.
typedef struct explorer_geometry_def {
    int32_t outer_radius_mm;     ///< outer edge of the last ring, mm (default 8000, first_ring_mm × EXPLORE_GRID_RINGS .. 32767)
    int32_t first_ring_mm;       ///< width of ring 0, mm (default 250, at least 10)
} explorer_geometry_def_t;

/// Layout of the local maps.
typedef struct explorer_maps_def {
    explorer_geometry_def_t geometry; ///< ring layout of every local map
} explorer_maps_def_t;

/// Odometry error bounds: how far one frame's odometry increment (dx, dy mm, dθ BAM, with
/// d = |(dx, dy)|) may lie from the true motion. Pose boxes carried by odometry grow by
///   dx and dy each:  ± (d · trans_permille / 1000 + trans_mm) mm,
///   dθ:              ± (|dθ| · rot_permille / 1000 + d · rot_bam_per_m / 1000 + rot_bam) BAM
/// (each term rounded down). The core's boxes are sound only while the real odometry error
/// stays within these bounds for every frame: they are the contract with the robot (the
/// simulator refuses a world whose odometry noise they do not cover). Ranges are inclusive;
/// explorer_init answers EXPLORE_ERR_ARG outside them.
typedef struct explorer_odometry_bounds {
    int32_t trans_permille;      ///< translation error per distance travelled, ‰ (default 30 = 3 %, 0..EXPLORER_ODOM_PERMILLE_MAX)
    int32_t trans_mm;            ///< translation error on top, per frame, mm (default 5, 1..EXPLORER_ODOM_TRANS_MM_MAX)
    int32_t rot_permille;        ///< rotation error per angle turned, ‰ (default 30 = 3 %, 0..EXPLORER_ODOM_PERMILLE_MAX)
    int32_t rot_bam_per_m;       ///< rotation error per metre travelled, BAM/m (default 100 ≈ 0.0096 rad/m, 0..EXPLORER_ODOM_ROT_BAM_PER_M_MAX)
    int32_t rot_bam;             ///< rotation error on top, per frame, BAM (default 20 ≈ 0.0019 rad, 1..EXPLORER_ODOM_ROT_BAM_MAX)
} explorer_odometry_bounds_t;

/// Upper limits of explorer_odometry_bounds_t's fields (the lower ones are 0 for the
/// proportional terms, 1 for the constant terms, which also cover the rounding to mm and BAM).
#define EXPLORER_ODOM_PERMILLE_MAX 990
#define EXPLORER_ODOM_TRANS_MM_MAX 1000
#define EXPLORER_ODOM_ROT_BAM_PER_M_MAX 65536
#define EXPLORER_ODOM_ROT_BAM_MAX 16384

/// Settings of an explorer; start from explorer_default_def().
typedef struct explorer_def {
    explorer_mode_t mode;        ///< what to do
    uint16_t search_target;      ///< landmark id searched for in EXPLORER_MODE_SEARCH
    explorer_maps_def_t maps;    ///< layout of the local maps
    int32_t robot_radius_mm;     ///< the robot's radius, mm (default 200, 50..2000)
    int32_t standoff_mm;         ///< boundary following: clearance kept from the obstacle, mm (default 150, 50..2000)
    int32_t cruise_mm_s;         ///< travelling speed, mm/s (default 350, 50..3000)
    uint32_t period_us;          ///< control period, µs (default 100000: 10 Hz; 1000..1000000)
    explorer_tuning_t tuning;    ///< behavioural tunables (explorer_tuning_t)
    explorer_odometry_bounds_t odom; ///< the odometry error bounds (explorer_odometry_bounds_t)
} explorer_def_t;

/// A landmark's state in the explorer's list (paper §3), as reported in telemetry.
typedef enum explorer_landmark_state {
    EXPLORER_LANDMARK_UNSEEN = 0,     ///< expected but never recognised (a search target)
    EXPLORER_LANDMARK_SEEN = 1,       ///< recognised, its obstacle not yet circumnavigated
    EXPLORER_LANDMARK_VISITED = 2,    ///< found inside a circumnavigated obstacle
    EXPLORER_LANDMARK_UNREACHABLE = 3,///< given up on (see the reason)
    EXPLORER_LANDMARK_LOST = 4,       ///< no longer recognised where expected
} explorer_landmark_state_t;

/// Why a landmark is in the state it is (values as landmark_report_t's REASON_*).
typedef enum explorer_reason {
    EXPLORER_REASON_NONE = 0,
    EXPLORER_REASON_NO_PATH = 1,      ///< no way there: the travels to it ran out of tries or time
    EXPLORER_REASON_BLOCKED = 2,      ///< boundary following could not close the circuit
    EXPLORER_REASON_NOT_REACQUIRED = 3,///< not recognised again from where it was expected
    EXPLORER_REASON_CAPACITY = 4,     ///< a fixed pool of the core ran out
    EXPLORER_REASON_INCONSISTENT = 5, ///< its relations were inconsistent
    EXPLORER_REASON_GAVE_UP = 6,      ///< circumnavigated without finding it inside, too often
    EXPLORER_REASON_STOPPED = 7,      ///< still to visit when the operator stopped the run
} explorer_reason_t;

/// One entry of the landmark list.
typedef struct explorer_landmark_report {
    uint16_t id;                 ///< vision id
    uint8_t state;               ///< explorer_landmark_state_t
    uint8_t reason;              ///< explorer_reason_t
    int32_t inside_of;           ///< id of the landmark whose obstacle was circled when this one was found inside, or -1
    int32_t closest_mm;          ///< closest approach during the last circuit, mm, or -1
    uint8_t travels;             ///< what was tried: times travelled to
    uint8_t looks;               ///< ... lookouts reached by its point estimate without seeing it
    uint8_t circuits;            ///< ... circuits round its obstacle that did not find it inside
    uint32_t travel_frames;      ///< ... frames spent travelling to it, over all travels
} explorer_landmark_report_t;

/// Search outcome (values as explorer_status_t's SEARCH_*).
typedef enum explorer_search_result {
    EXPLORER_SEARCH_NONE = 0,    ///< not searching, or not decided
    EXPLORER_SEARCH_FOUND = 1,   ///< the target was recognised and confirmed
    EXPLORER_SEARCH_ABSENT = 2,  ///< everything reachable visited, the target never seen
} explorer_search_result_t;

/// Counters of everything the core rejected, lost or ran out of; never reset by explorer_step.
/// The frame rule they count is frame.h's ("The sequence and time rule").
typedef struct explorer_counters {
    uint32_t frames;             ///< frames stepped
    uint32_t frames_rejected;    ///< frames refused whole: the three below, and counts beyond capacity
    uint32_t obs_rejected;       ///< landmark observations dropped (bad id, bad bounds, an id reported twice)
    uint32_t beams_rejected;     ///< range beams dropped (beyond range_max_mm)
    uint32_t frames_repeated;    ///< of frames_rejected: seq equal to the last stepped one's or behind it within EXPLORE_SEQ_MAX_STEP (a duplicate, a replay, a late packet)
    uint32_t frames_out_of_sequence; ///< of frames_rejected: seq more than EXPLORE_SEQ_MAX_STEP from the last stepped one's, either way (another sequence: a restarted sender, a forged frame)
    uint32_t frames_time_backwards; ///< of frames_rejected: seq ahead, utime earlier than the last stepped frame's
    uint32_t seq_gaps;           ///< frames stepped whose seq skipped ahead of the last one's + 1
    uint32_t frames_missed;      ///< frames missing in those gaps (lost, or refused): their motion widened every pose box
    uint32_t seq_resyncs;        ///< new sequences taken after EXPLORE_SEQ_RESYNC_FRAMES refused frames agreed (every pose box dropped)
    uint32_t obs_repeated;       ///< of obs_rejected: observations of a landmark id reported more than once in their frame (all of them dropped)
} explorer_counters_t;

/// How the explorer is travelling to its target (values as explorer_status_t's TRAVEL_*).
typedef enum explorer_travel_mode {
    EXPLORER_TRAVEL_NONE = 0,     ///< not travelling
    EXPLORER_TRAVEL_PLANNED = 1,  ///< along a global place-graph plan, each stage by the local grid planner
    EXPLORER_TRAVEL_DIRECT = 2,   ///< in sight of the target: straight for it, round anything in the way
    EXPLORER_TRAVEL_REACTIVE = 3, ///< no plan could be made or kept: heading for the target, bug-style
    EXPLORER_TRAVEL_FRONTIER = 4, ///< no landmark left to visit: along a local plan to the edge of the known map, to find more
    EXPLORER_TRAVEL_HOME = 5,     ///< returning home: along a local plan through the home landmark's grid to the start
} explorer_travel_mode_t;

/// Counters of planning and replanning (paper §4.3); never reset by explorer_step.
typedef struct explorer_travel_counters {
    uint32_t selections;         ///< targets selected
    uint32_t selected_by_graph;  ///< of those, chosen by place-graph path cost
    uint32_t global_plans;       ///< place-graph plans made (first plans and replans)
    uint32_t global_replans;     ///< of those, replans: a stage could not be completed
    uint32_t local_plans;        ///< local grid plans made (first plans and replans)
    uint32_t local_replans;      ///< of those, replans: an obstacle in the way, or the path left
    uint32_t stages_done;        ///< plan stages completed (the robot reached the next place)
    uint32_t reactive_fallbacks; ///< travels that fell back to reactive (no plan possible)
    uint32_t out_of_view;        ///< travels begun with the target out of view
    uint32_t out_of_view_planned; ///< of those, begun along a place-graph plan of two or more places
    uint32_t blind_travels;      ///< travels begun to a target known by its point estimate alone
    uint32_t frontier_trips;     ///< trips to the edge of the known map (no landmark was left to visit)
} explorer_travel_counters_t;

/// The current plan, as reported in telemetry: the sensor plan (which landmark to watch at
/// each stage, paper §4.3) and where along it the robot is.
typedef struct explorer_travel_report {
    uint8_t mode;                ///< explorer_travel_mode_t
    uint8_t stage;               ///< stage being travelled, 0 .. stage_count - 1
    uint8_t stage_count;         ///< places in the plan, 0 when there is none
    uint16_t landmark_id[EXPLORE_MAX_PLAN_STEPS]; ///< landmark watched at each stage
    uint16_t waypoint;           ///< local path: waypoint being headed for
    uint16_t waypoint_count;     ///< local path: waypoints, 0 when there is none
    int32_t target_id;           ///< landmark travelled to, or -1
    uint32_t plan_cost_mm;       ///< cost of the global plan, mm (0 without one)
} explorer_travel_report_t;

/// Words of explorer_t's storage: EXPLORE_STATE_BUDGET_BYTES, rounded up to whole uint64_t.
#define EXPLORER_STORAGE_WORDS ((EXPLORE_STATE_BUDGET_BYTES + 7) / 8)

/// The whole state of one explorer, as storage of a fixed size (EXPLORE_STATE_BUDGET_BYTES) that
/// the caller owns, usually one static object. Its contents are the core's: read them through
/// the functions below and those of explorer_views.h. The core checks at compile time that its
/// state fits this storage and its alignment; explore-sizes prints how much of it is used.
typedef struct explorer {
    uint64_t storage[EXPLORER_STORAGE_WORDS]; ///< the core's, never read or written by the caller
} explorer_t;

/// Defaults: explore mode, no search target.
explorer_def_t explorer_default_def(void);

/// Fill `ex` from `def`. EXPLORE_ERR_ARG on NULL or a bad definition; `ex` is then unusable.
explore_status_t explorer_init(explorer_t *ex, const explorer_def_t *def);

/// Run one control step: take `frame`, write the answer to `out` (always, also on error:
/// then a stop for frame->seq). EXPLORE_ERR_BAD_INPUT when the frame was refused (counted):
/// counts beyond capacity, or its seq or utime against the sequence and time rule of frame.h
/// (a duplicate or replay, another sequence, time going backwards; a gap of lost frames is
/// stepped, counted, and widens every pose box for the motion not seen). Every command has
/// |v| <= max(cruise_mm_s, 100) mm/s and |ω| <= 10430 BAM/s (1 rad/s): what that widening assumes.
///
/// Work: every part of a step is bounded, and what does not fit one step is spread over several
/// (explorer_step_work tells which parts a step ran). At most, in one step:
///   - perception: the odometry of every landmark slot; each observation (at most
///     EXPLORE_MAX_OBSERVATIONS) as a sighting, and every pair of them fused into the relational
///     map (at most EXPLORE_MAX_OBSERVATIONS · (EXPLORE_MAX_OBSERVATIONS - 1) / 2 compositions and
///     intersections); the range ring into one local map (EXPLORE_MAX_RANGE_BEAMS beams of at
///     most POLAR_BEAM_MAX_SAMPLES samples each; once more in a step whose planned stage is
///     blocked); the visibility of every landmark with a pose (one
///     sector of its grid each); and every places_every_frames frames the places of one landmark
///     (PLACES_RECOMPUTE_BUDGET flood-fill steps) and the pruning of the place graph;
///   - the state machine, one of: a selection (the place-graph costs from every place the robot
///     is in: one Dijkstra over EXPLORE_MAX_PLACES places per landmark in view, the planner's view
///     of the graph built once; and the global plan, which reuses them); one plan of a planned
///     route, local (grid_plan_shortest, at most EXPLORE_GRID_CELLS cells settled) or global (as
///     in a selection), another one waiting for the next step; a frontier trip's choice, one step
///     scanning at most 8 grids and then one local plan a step, or one step of a
///     trip (a scan of its grid and one local plan); or a step of travel, approach or circuit;
///   - pose carries through the relational map: at most EXPLORE_CARRY_WORK_PER_STEP compositions
///     (a selection with more to carry takes more steps, the robot stopped);
///   - upkeep: one slice of the place-graph pair rebuild under way (at most
///     PLACE_GRAPH_PAIR_STEP_CELLS cell tests), not in a step that made a plan, a selection or a
///     frontier scan.
/// Measured on 11 whole runs (tests/bench/step_cost.py; docs/acceptance/README.md, "Instructions
/// per step"): at most 648 000 instructions a step on the host (x86-64), 737 000 on a Cortex-M4
/// (Thumb-2, -Os); the median step 75 000 and 86 000.
explore_status_t explorer_step(explorer_t *ex, const sensor_frame_t *frame, motion_cmd_t *out);

/// explorer_step in two halves, for a caller that sends the command before the rest of the step:
/// explorer_step_command does all of the step up to its command (same arguments, same answer),
/// explorer_step_finish the rest, which nothing of that command depends on (the next step uses
/// it): the frame's range ring into the local map chosen for it, when no plan, frontier scan or
/// places recompute of the step put it in already, and the place-graph upkeep. Call it after
/// sending the command and before the next step or anything that reads the maps: then
/// explorer_step_command followed by explorer_step_finish is explorer_step, bit for bit. A step
/// not finished is finished at the start of the next explorer_step_command (its work bits then
/// lost from explorer_step_work); explorer_step_finish with nothing to finish, or `ex` NULL, does
/// nothing.
explore_status_t explorer_step_command(explorer_t *ex, const sensor_frame_t *frame, motion_cmd_t *out);
void explorer_step_finish(explorer_t *ex);

/// The counters of `ex`.
const explorer_counters_t *explorer_counters(const explorer_t *ex);

/// Landmarks in the list (seen, or the search target), 0..EXPLORE_MAX_LANDMARKS.
uint32_t explorer_landmark_count(const explorer_t *ex);

/// Entry `k` (0 .. explorer_landmark_count - 1) of the landmark list into *out.
/// EXPLORE_ERR_ARG on NULL or k out of range.
explore_status_t explorer_landmark(const explorer_t *ex, uint32_t k, explorer_landmark_report_t *out);

/// The search outcome so far.
explorer_search_result_t explorer_search_result(const explorer_t *ex);

/// The explorer's current state.
explorer_state_t explorer_state(const explorer_t *ex);

/// The planning and replanning counters of `ex`.
const explorer_travel_counters_t *explorer_travel_counters(const explorer_t *ex);

/// The current travel plan into *out. EXPLORE_ERR_ARG on NULL.
explore_status_t explorer_travel(const explorer_t *ex, explorer_travel_report_t *out);

/// Operator commands (explorer_control; values as control_t's CMD_*).
typedef enum explorer_control_cmd {
    EXPLORER_CTL_EXPLORE = 1,     ///< explore (again): every reachable landmark; leaves a search, goes on after stop
    EXPLORER_CTL_SEARCH = 2,      ///< search for landmark `arg` (1..EXPLORE_MAX_LANDMARK_ID)
    EXPLORER_CTL_PAUSE = 3,       ///< hold still, keep everything; resume goes on where it was
    EXPLORER_CTL_RESUME = 4,      ///< go on after pause
    EXPLORER_CTL_STOP = 5,        ///< finish now: DONE, with what is left still to visit reported as stopped
    EXPLORER_CTL_RETURN_HOME = 6, ///< travel back to the start (through the place graph and the local maps), then DONE
    EXPLORER_CTL_ESTOP = 7,       ///< halt at once; everything but RESET is refused until then (latched)
    EXPLORER_CTL_RESET = 8,       ///< clear an estop: hold still, as after pause
} explorer_control_cmd_t;

/// The answer to one command (values as explorer_status_t's CTL_*).
typedef enum explorer_control_result {
    EXPLORER_CTL_NONE = 0,            ///< no command yet
    EXPLORER_CTL_ACCEPTED = 1,
    EXPLORER_CTL_REFUSED_UNKNOWN = 2, ///< not a command
    EXPLORER_CTL_REFUSED_ESTOP = 3,   ///< estop is latched: only reset is taken
    EXPLORER_CTL_REFUSED_STATE = 4,   ///< not now: resume when not paused, reset without an estop, anything before the first frame
    EXPLORER_CTL_REFUSED_ARG = 5,     ///< a search id out of range
    EXPLORER_CTL_REFUSED_SEQ = 6,     ///< its seq is not after the last command's (a replay or a duplicate)
    EXPLORER_CTL_REFUSED_NO_HOME = 7, ///< return home before the start was placed (no landmark seen yet)
} explorer_control_result_t;

/// Where the robot is with a return home (values as explorer_status_t's HOME_*).
typedef enum explorer_home_state {
    EXPLORER_HOME_NONE = 0,       ///< not asked to
    EXPLORER_HOME_GOING = 1,      ///< on its way
    EXPLORER_HOME_ARRIVED = 2,    ///< within lookout_reach_mm of the start by the relational map
    EXPLORER_HOME_FAILED = 3,     ///< no way back within travel_total_max_frames
} explorer_home_state_t;

/// The control channel as the core sees it.
typedef struct explorer_control_status {
    uint32_t last_seq;           ///< seq of the last command answered (accepted or refused)
    uint8_t last_cmd;            ///< its explorer_control_cmd_t (0: none yet)
    uint8_t last_result;         ///< its explorer_control_result_t
    uint8_t paused;              ///< holding still after pause (or reset), until resume
    uint8_t estop;               ///< estop latched, until reset
    uint8_t stopped;             ///< finished by stop
    uint8_t home;                ///< explorer_home_state_t
    uint8_t home_known;          ///< the start is placed: home_slot's frame holds it
    uint16_t home_id;            ///< the landmark whose frame holds the start
    uint32_t accepted;           ///< commands accepted, ever
    uint32_t refused;            ///< commands refused, ever
    int32_t home_dist_mm;        ///< the robot's distance from the start by the relational map, mm (-1: not known)
    int32_t home_bound_mm;       ///< ... and how far off that can be (the pose box's half diagonal), mm
} explorer_control_status_t;

/// Take operator command `cmd` (explorer_control_cmd_t) with argument `arg` (the landmark id of a
/// search) and sequence number `seq`, which must come after the last command's (as frame.h's
/// rule: (seq - last) mod 2^32 in 1 .. 2^31 - 1; the first command any). The answer goes into
/// *result and explorer_control_status; refused commands change nothing else. Takes effect from
/// the next explorer_step. EXPLORE_ERR_ARG on NULL; otherwise EXPLORE_OK, accepted or refused.
explore_status_t explorer_control(explorer_t *ex, uint32_t seq, uint32_t cmd, int32_t arg,
                                  explorer_control_result_t *result);

/// The control channel's state of `ex` (NULL on NULL).
const explorer_control_status_t *explorer_control_status(const explorer_t *ex);

/// Snapshots: the whole state of an explorer as bytes, to survive a restart of the controller.
/// Layout: a 24-byte header (magic "EXSN", format version u16, header bytes u16, layout u32: a
/// digest of the core's capacities and state size, state bytes u32, frames stepped u32, flags
/// u32 reserved 0), the state, and a CRC-32 (IEEE 802.3, reflected, of the header and state),
/// every integer little-endian. EXPLORER_SNAPSHOT_BYTES in all.
#define EXPLORER_SNAPSHOT_VERSION 1u
#define EXPLORER_SNAPSHOT_HEADER_BYTES 24u
#define EXPLORER_SNAPSHOT_BYTES (EXPLORER_SNAPSHOT_HEADER_BYTES + (uint32_t)sizeof(explorer_t) + 4u)

/// Why a snapshot was refused (explorer_snapshot_load); explorer_snapshot_error_name names them.
typedef enum explorer_snapshot_error {
    EXPLORER_SNAPSHOT_OK = 0,
    EXPLORER_SNAPSHOT_TRUNCATED = 1,  ///< fewer bytes than a snapshot (or more)
    EXPLORER_SNAPSHOT_MAGIC = 2,      ///< not a snapshot
    EXPLORER_SNAPSHOT_VERSION_MISMATCH = 3, ///< another format version
    EXPLORER_SNAPSHOT_LAYOUT = 4,     ///< a core of other capacities or state layout
    EXPLORER_SNAPSHOT_CRC = 5,        ///< corrupt: the CRC does not match
    EXPLORER_SNAPSHOT_DEF = 6,        ///< made with other settings (explorer_def_t) than the ones given
} explorer_snapshot_error_t;

/// The state of `ex` as a snapshot into buf (cap >= EXPLORER_SNAPSHOT_BYTES bytes).
/// EXPLORE_ERR_ARG on NULL or a buffer too small.
explore_status_t explorer_snapshot_save(const explorer_t *ex, uint8_t *buf, uint32_t cap);

/// Restore `ex` from snapshot `buf` of `len` bytes made with settings `def`. Checked whole first:
/// on any error *why says which (when why is not NULL), EXPLORE_ERR_BAD_INPUT is returned and
/// `ex` is untouched, never half-loaded. EXPLORE_ERR_ARG on NULL.
explore_status_t explorer_snapshot_load(explorer_t *ex, const explorer_def_t *def, const uint8_t *buf, uint32_t len,
                                        explorer_snapshot_error_t *why);

/// The header of a snapshot of `ex` into out (EXPLORER_SNAPSHOT_HEADER_BYTES bytes): for a
/// platform that writes a snapshot in pieces (a flash region), header, then the explorer_t's
/// bytes, then explorer_crc32 of both, as explorer_snapshot_save lays them out.
void explorer_snapshot_header(const explorer_t *ex, uint8_t *out);

/// A short name of a snapshot error ("truncated", "crc", ...).
const char *explorer_snapshot_error_name(explorer_snapshot_error_t e);

/// CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF) of n bytes, chained from `crc`
/// (0 to start): what snapshots carry.
uint32_t explorer_crc32(uint32_t crc, const uint8_t *p, uint32_t n);

/// What one explorer_step did of the costly work (bits of explorer_step_work): for the
/// instruction-count report (tools: explore-stepcost), which names the work of the costliest
/// steps.
typedef enum explorer_work {
    EXPLORER_WORK_GRID = 1u << 0,       ///< the range ring went into a local map in view (in the step or its finish)
    EXPLORER_WORK_RELATIONS = 1u << 1,  ///< a pair of landmarks seen together was fused into the relational map
    EXPLORER_WORK_PLACES = 1u << 2,     ///< a landmark's places were recomputed (and the graph pruned)
    EXPLORER_WORK_PAIRS = 1u << 3,      ///< the place-graph edges of a related pair were updated
    EXPLORER_WORK_CARRY = 1u << 4,      ///< a pose was carried through the relational map
    EXPLORER_WORK_SELECT = 1u << 5,     ///< the next target was selected (place-graph costs to every landmark)
    EXPLORER_WORK_GRAPH_PLAN = 1u << 6, ///< a global plan was made (or tried) through the place graph
    EXPLORER_WORK_GRID_PLAN = 1u << 7,  ///< a local plan was made through a polar grid
    EXPLORER_WORK_FRONTIER = 1u << 8,   ///< frontier cells were searched for a trip to the edge of the map
} explorer_work_t;

/// The explorer_work_t bits of the last explorer_step (0 before any, and after a refused frame).
uint32_t explorer_step_work(const explorer_t *ex);

#endif /* EXPLORE_EXPLORER_H */
