/*
 * explorer_impl.h — the explorer's state, private to firmware/core/src (and to tests that look
 * inside). The public explorer_t (explorer.h) is storage of a fixed size; explorer_impl_t is
 * what the core keeps in it. explorer_impl() turns the one into the other; nothing outside the
 * core reads the fields.
 */
#ifndef EXPLORE_EXPLORER_IMPL_H
#define EXPLORE_EXPLORER_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "grid_plan.h"
#include "maps.h"
#include "nav.h"

/// Grids scanned for a frontier when a frontier trip is chosen (those in view first).
#define FRONTIER_GRIDS 8u

/// explorer_impl_t.bug_following: the side a boundary in the way is held on.
#define EXPLORER_BUG_RIGHT 1u
#define EXPLORER_BUG_LEFT 2u

/// What the explorer remembers of one landmark slot (paper §3's landmark list).
typedef struct explorer_landmark {
    uint8_t state;               ///< explorer_landmark_state_t
    uint8_t reason;              ///< explorer_reason_t
    uint8_t attempts;            ///< circuits made for it without finding it inside
    uint8_t in_view;             ///< recognised in the current frame
    int32_t inside_of;           ///< id of the landmark whose circuit found it inside, or -1
    int32_t closest_mm;          ///< closest approach in the current or last circuit, mm, or -1
    uint8_t closest_inside;      ///< at that closest approach the boundary lay between robot and landmark
    int32_t closest_turn_bam;    ///< the circuit's heading turned at that closest approach, BAM (signed)
    uint16_t sightings;          ///< frames it was recognised in (saturating)
    uint8_t travels;             ///< times selected as the travel target
    uint8_t looks;               ///< lookouts reached by the point estimate without seeing it
    uint16_t travel_frames;      ///< frames spent travelling to it, over all travels (saturating)
    nav_track_t track;           ///< the robot's pose in its frame
} explorer_landmark_t;

/// The travel plan being followed: global stages (places) and the local path of the current one.
typedef struct explorer_route {
    uint8_t mode;                ///< explorer_travel_mode_t
    uint8_t stage;               ///< current stage, index into place/landmark
    uint8_t stage_count;         ///< places in the plan, 0 = none
    uint8_t global_tries;        ///< global plans made for the current target
    uint8_t local_tries;         ///< local plans made for the current stage
    uint8_t have_path;           ///< 1 while `path` is being followed
    uint8_t reach;               ///< the last stage is a local plan through the target's grid to its places
    uint8_t replan_due;          ///< the current stage cannot be completed: a global replan is owed (made at the next step when this one has planned already)
    uint16_t waypoint;           ///< next waypoint of `path`
    uint32_t stage_frames;       ///< frames spent in the current stage
    uint32_t cost_mm;            ///< cost of the global plan, mm
    uint8_t landmark[EXPLORE_MAX_PLAN_STEPS];          ///< slot watched at each stage
    place_handle_t place[EXPLORE_MAX_PLAN_STEPS];      ///< place of each stage
    place_edge_handle_t edge[EXPLORE_MAX_PLAN_STEPS];  ///< edge from stage k to k + 1
    grid_plan_path_t path;       ///< local path through the current stage's grid
    uint8_t goal[GRID_PLAN_CELL_BYTES]; ///< the current stage's goal cells in its grid
} explorer_route_t;

/// The whole state of one explorer, held in the storage of an explorer_t.
typedef struct explorer_impl {
    explorer_def_t def;
    explorer_state_t state;
    explorer_counters_t counters;
    uint32_t last_seq;
    int64_t last_utime;          ///< utime of the last frame stepped, µs (the frame rule, frame.h)
    uint32_t resync_seq;         ///< the frame rule: seq of the last frame refused by its sequence or time
    int64_t resync_utime;        ///< ... its utime, µs
    uint8_t resync_count;        ///< ... refused frames in a row that agree as one new sequence (0: none)
    uint32_t work;               ///< explorer_work_t bits of the current (last) step
    uint8_t upkeep_due;          ///< the step's upkeep is still to do (explorer_step_finish)
    uint8_t ring_slot;           ///< the step's range ring is still to go into this slot's grid, MAPS_NO_SLOT when none
    uint8_t ring_count;          ///< ... its beams
    uint16_t ring_max_mm;        ///< ... its range_max_mm
    uint16_t ring_mm[EXPLORE_MAX_RANGE_BEAMS]; ///< ... its ranges
    ipose_t ring_pose;           ///< ... the robot's pose in that slot's frame when it was read
    uint8_t have_frame;
    uint8_t search_result;       ///< explorer_search_result_t
    uint8_t target;              ///< slot travelled to / circled for, MAPS_NO_SLOT when none
    uint8_t bug_following;       ///< travel: following a boundary round an obstacle in the way on EXPLORER_BUG_RIGHT / _LEFT (0: not)
    int32_t bug_hit_dist_mm;     ///< travel: distance to the target where the obstacle was met
    int32_t bug_path_mm;         ///< travel: distance followed along the boundary since then, mm
    uint8_t bug_hits;            ///< travel: obstacles met on the way to the current target
    uint32_t state_frames;       ///< frames spent in the current state
    uint32_t travel_frames;      ///< frames spent travelling to the current target
    int32_t circuit_turn_bam;    ///< circuit: heading turned since it began, BAM (signed)
    int32_t circuit_path_mm;     ///< circuit: distance travelled since it began, mm
    int32_t circuit_x_mm;        ///< circuit: odometry position relative to its start, mm
    int32_t circuit_y_mm;
    int32_t circuit_th_bam;
    uint32_t circuit_wall_frames; ///< circuit: frames with a boundary beside or ahead of the robot
    uint8_t anchor;              ///< circuit: the landmark seen at its start (closure in its frame)
    geom_point_t anchor_start;   ///< circuit: the start, in the anchor's frame, mm
    int32_t anchor_start_width_mm; ///< circuit: w(x) + w(y) of the start's pose box, mm
    uint32_t place_cursor;       ///< round-robin slot for the budgeted map work
    uint32_t pair_cursor;        ///< round-robin relation for the place-graph updates
    uint8_t grid_dirty[EXPLORE_MAX_LANDMARKS];  ///< the grid changed since its places were computed
    uint8_t edges_todo[EXPLORE_MAX_LANDMARKS];  ///< its places changed: its pairs' edges are to be rebuilt
    uint8_t places_next;         ///< the landmark whose places come next when changed (round robin)
    uint8_t edges_slot;          ///< the landmark whose pairs are being rebuilt, MAPS_NO_SLOT when none
    uint16_t edges_cursor;       ///< the next relation to look at for edges_slot
    nav_def_t nav;               ///< motion primitive settings (from def)
    explorer_route_t route;      ///< travel: the plan being followed
    uint8_t frontier_slot;       ///< frontier trip: the landmark whose grid it is planned in, MAPS_NO_SLOT when none
    uint8_t frontier_dry;        ///< frontier trips in a row that found no new landmark
    uint8_t frontier_known;      ///< landmarks known when the dry spell began
    uint8_t frontier_tried_count; ///< goals of frontier trips tried, entries of frontier_tried
    uint8_t frontier_tried_slot[EXPLORE_MAX_FRONTIER_TRIED]; ///< landmark frame of each tried goal
    geom_point_t frontier_tried[EXPLORE_MAX_FRONTIER_TRIED]; ///< tried goals, in that frame, mm
    uint8_t frontier_choosing;   ///< a frontier trip is being chosen (explorer_frontier_begin, over several steps)
    uint8_t frontier_cand_n;     ///< ... grids scanned, entries of frontier_cand
    uint32_t frontier_choice_frame; ///< ... the frame of its last step
    uint8_t frontier_cand[FRONTIER_GRIDS];         ///< ... the landmark of each grid scanned
    uint16_t frontier_cand_cells[FRONTIER_GRIDS];  ///< ... its frontier cells, 0 once tried
    uint32_t carry_work;         ///< compositions of carries in this step (ex_carry_track; EXPLORE_CARRY_WORK_PER_STEP)
    uint8_t carry_next[EXPLORE_MAX_LANDMARKS]; ///< a carry stopped for the step's work: the slot it goes on from
    uint8_t carry_renewed[(EXPLORE_MAX_LANDMARKS + 7) / 8]; ///< ... and it has renewed the point estimate (bit per slot)
    uint8_t select_later;        ///< the selection of the last step ran out of carry work: it goes on
    uint32_t select_frame;       ///< ... the frame of that step
    uint8_t select_carried[(EXPLORE_MAX_LANDMARKS + 7) / 8]; ///< ... the landmarks it carried (bit per slot)
    uint8_t graph_costs_fresh;   ///< graph_cost was computed by this step's selection (explorer_plan_route may reuse it)
    uint64_t graph_cost[EXPLORE_MAX_LANDMARKS];     ///< place-graph path cost to each landmark, mm (UINT64_MAX: none)
    place_handle_t graph_start[EXPLORE_MAX_LANDMARKS]; ///< ... its start place (one the robot is in)
    place_handle_t graph_goal[EXPLORE_MAX_LANDMARKS];  ///< ... its goal place (one of the landmark's)
    explorer_travel_counters_t travel_counters; ///< planning and replanning, counted
    explorer_control_status_t ctl; ///< the control channel (explorer_control.c)
    uint8_t home_slot;           ///< the landmark whose frame holds the start, MAPS_NO_SLOT before it is placed
    geom_point_t home_pt;        ///< the start in home_slot's frame, mm
    int32_t home_pt_bound_mm;    ///< ... how far off it may be (the half diagonal of the box it was placed from), mm
    int32_t start_x_mm;          ///< dead reckoning from the start (its frame), until the start is placed, mm
    int32_t start_y_mm;
    int32_t start_th_bam;        ///< ... heading, BAM
    explorer_landmark_t lm[EXPLORE_MAX_LANDMARKS]; ///< the landmark list, by slot
    explore_maps_t maps;         ///< the world model: landmarks, local maps, places, relations
} explorer_impl_t;

/* The state fits explorer_t's storage (EXPLORE_STATE_BUDGET_BYTES, config.h), and its alignment
 * is no stricter than the storage's (alignment is a power of two, so the padding before a member
 * that follows one char is alignment - 1). */
typedef char explorer_fits_state_budget[(sizeof(explorer_impl_t) <= sizeof(explorer_t)) ? 1 : -1];
typedef struct explorer_align_impl { char c; explorer_impl_t x; } explorer_align_impl_t;
typedef struct explorer_align_storage { char c; explorer_t x; } explorer_align_storage_t;
typedef char explorer_fits_storage_alignment[
    (offsetof(explorer_align_impl_t, x) <= offsetof(explorer_align_storage_t, x)) ? 1 : -1];

/// The state kept in `ex`'s storage.
static inline explorer_impl_t *explorer_impl(explorer_t *ex)
{
    return (explorer_impl_t *)(void *)ex;
}

/// The state kept in `ex`'s storage, read-only.
static inline const explorer_impl_t *explorer_impl_const(const explorer_t *ex)
{
    return (const explorer_impl_t *)(const void *)ex;
}

#endif /* EXPLORE_EXPLORER_IMPL_H */
