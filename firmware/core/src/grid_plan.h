/*
 * grid_plan.h — the local planner: the cheapest path through one landmark's polar grid from the
 * robot's cell to any cell of a target set (Taylor & Kriegman 1993, §4.3 and §5).
 *
 * "The local planner is responsible for getting the robot between consecutive places in the
 * global plan. It does this by planning a path through the occupancy grid of the current landmark
 * to the intersection region of the two places." The target set is therefore a cell bitset (the
 * intersection region of a place-graph edge, a place, or any other set) in the same layout as a
 * place's cells: cell c is in the set when bit (c % 8) of target[c / 8] is set. "The generated
 * local path is always between the centers of the cells, and no path smoothing has been
 * performed": the waypoints are cell centres (polar_cell_center), in the landmark's frame, mm,
 * and nothing here smooths them.
 *
 * Moves: 4-connectivity, as polar_cell_neighbor: ring ± 1 in the same sector, sector ± 1 in the
 * same ring (the sector index wraps from EXPLORE_GRID_SECTORS - 1 to 0). Ring 0 does NOT connect
 * across the centre: the centre is the landmark, which sits on an obstacle's boundary.
 *
 * Cost of a move from cell a into its neighbour b, mm (every number an integer):
 *     step(a, b) = (base · factor(b) + 50) / 100
 *   base, the free-space length of the move, mm:
 *     radial, ring k <-> k + 1:  (width(k) + width(k + 1) + 1) / 2, the distance between the two
 *                                cells' mid radii rounded to nearest (polar_ring_width_mm);
 *     angular, in ring k:        polar_ring_arc_mm(k), the sector's arc at ring k's mid radius.
 *   factor(b), percent, from what the grid says of the cell entered:
 *     100                                  a free cell (polar_grid_is_free) with clearance;
 *     + (unknown_cost_pct - 100)           when b is unknown: neither free nor occupied;
 *     + (clearance_cost_pct - 100)         when b is near an obstacle (below);
 *     never entered                        when b is occupied (polar_grid_is_occupied).
 *   The start cell is never entered, so it may be anything, occupied included (the robot is
 *   there). An occupied target cell cannot be reached, unless it is the start.
 *   Unknown cells are allowed because the robot explores: a path may cross what it has not seen
 *   yet, and the explorer replans (locally, then globally) when a beam finds an obstacle there.
 *
 * Near an obstacle (clearance_mm = R > 0; R = 0 turns the test off): cell b = (k, s) is near when
 * an occupied cell o = (j, t) other than b
 *     (A) is one of b's 4-neighbours, or
 *     (B) lies in a ring j that a disc of radius R about b's centre reaches, and within n(k, j)
 *         sectors of s (circular sector distance).
 *   (B) is a polar-window approximation of the disc: ring j is reached when j = k or the gap from
 *   b's mid radius to ring j's near edge is below R, that is 2·edge_j - (edge_k + edge_k+1) < 2R
 *   for j > k and (edge_k + edge_k+1) - 2·edge_j+1 < 2R for j < k; and n(k, j) is the largest d
 *   with d = 0 or (2d - 1)·a < 2R, a = min(arc(k), arc(j)) (the gap from b's centre bearing to
 *   the near edge of a sector d away is d - 1/2 sectors, measured along the narrower ring), at
 *   most EXPLORE_GRID_SECTORS / 2 (the whole ring). (A) adds a margin for the robot's pose
 *   uncertainty where cells are much wider than the robot. Near the landmark, where a sector's
 *   arc is a small fraction of R, the window underestimates the disc; the robot rarely goes
 *   there, since the landmark sits on an obstacle.
 *
 * Search: Dijkstra with a binary min-heap and decrease-key (a position per cell), keys
 * (cost, cell index) compared lexicographically, so the settling order is a total order fixed by
 * the costs and the cell indices alone; a cell's predecessor is the first cell, in that order,
 * that reached it at its final cost. Among equally cheap paths the choice is thus fixed by the
 * rule, not by how the heap arranges equal costs, and the same on every platform (integers only;
 * pinned by hash in tests/core/test_grid_plan.c). The search stops when the first target cell is
 * settled, so no cell before the last of a path is a target cell. Each cell is settled at most
 * once and pushed at most once: O(C log C) work with C = EXPLORE_GRID_CELLS, plus, with clearance
 * on, one pass over the grid for a bitset of its occupied cells and one near-obstacle test per
 * cell reached (the rings of its window, each tested on the bitset a byte at a time).
 * All memory is the caller's grid_plan_scratch_t.
 *
 * Results (grid_plan_shortest):
 *   EXPLORE_OK          the path is in *out, start first (waypoint 0 is the start cell's
 *                       centre), a target cell last;
 *   EXPLORE_ERR_FULL    the cheapest path has more than EXPLORE_MAX_WAYPOINTS cells: *out holds
 *                       its first EXPLORE_MAX_WAYPOINTS cells (a prefix of the cheapest path,
 *                       which the robot may follow before replanning), with path_cells and
 *                       cost_mm those of the whole path;
 *   EXPLORE_ERR_EMPTY   no target cell can be reached (the target set is empty, every target
 *                       cell is occupied or walled off, or reaching one would cost more than
 *                       GRID_PLAN_MAX_COST_MM); *out untouched;
 *   EXPLORE_ERR_OVERFLOW  the work budget ran out: max_settled cells were settled, none was a
 *                       target cell, and reachable cells were left unsearched; *out untouched
 *                       (plan again with a larger budget, or on a later step). When the budget
 *                       and the reachable cells run out together, the answer is EXPLORE_ERR_EMPTY;
 *   EXPLORE_ERR_ARG     NULL, a start cell out of range, a definition outside its limits, or a
 *                       geometry with a step outside [1, GRID_PLAN_MAX_STEP_MM]; *out and the
 *                       scratch untouched.
 */
#ifndef EXPLORE_GRID_PLAN_H
#define EXPLORE_GRID_PLAN_H

#include <stdint.h>

#include "explore/config.h"
#include "geom.h"
#include "polar_grid.h"
#include "explore/status.h"

/// Bytes of a target-set bitset (the layout of a place's cells: bit c % 8 of byte c / 8).
#define GRID_PLAN_CELL_BYTES (EXPLORE_GRID_CELLS / 8)

/// Default cost of a step into an unknown cell, percent of the free step (2×).
#define GRID_PLAN_DEFAULT_UNKNOWN_COST_PCT 200

/// Default cost of a step into a cell near an obstacle, percent of the free step (2×).
#define GRID_PLAN_DEFAULT_CLEARANCE_COST_PCT 200

/// Default clearance radius: the robot's radius, mm (explorer_def_t.robot_radius_mm, 0.2 m by
/// default).
#define GRID_PLAN_DEFAULT_CLEARANCE_MM 200

/// Smallest cost percentage a definition accepts (a penalty never makes a step cheaper).
#define GRID_PLAN_MIN_COST_PCT 100

/// Largest cost percentage a definition accepts, each of unknown and clearance (20×).
#define GRID_PLAN_MAX_COST_PCT 2000

/// Largest base step a geometry may have, mm (polar_geometry_init guarantees it: widths and
/// arcs stay below POLAR_MAX_OUTER_RADIUS_MM); with the cost limits, base · factor fits 32 bits.
#define GRID_PLAN_MAX_STEP_MM (UINT32_C(1) << 20)

/// Largest path cost, mm; a cell that would cost more counts as unreachable (only possible in
/// geometries near every limit at once).
#define GRID_PLAN_MAX_COST_MM (UINT32_MAX - 1u)

/// Cost of a cell not reached, in grid_plan_scratch_t.dist, mm.
#define GRID_PLAN_UNREACHED UINT32_MAX

/// The planner's cost model; start from grid_plan_default_def().
typedef struct grid_plan_def {
    uint16_t unknown_cost_pct;   ///< step into an unknown cell, % of the free step; 100..2000
    uint16_t clearance_cost_pct; ///< step into a cell near an obstacle, % of the free step; 100..2000
    int32_t clearance_mm;        ///< radius of the near-obstacle test, mm; 0 = off; 0..POLAR_MAX_OUTER_RADIUS_MM
} grid_plan_def_t;

/// A local path: cells[0] = the start ... cells[count - 1] = a target cell (EXPLORE_OK).
typedef struct grid_plan_path {
    uint32_t cost_mm;            ///< cost of the whole path, penalties included (file comment), mm
    uint32_t length_mm;          ///< free-space length of the whole path: the sum of its base steps, mm
    uint16_t count;              ///< waypoints written, 1..EXPLORE_MAX_WAYPOINTS
    uint16_t path_cells;         ///< cells of the whole path (> count only with EXPLORE_ERR_FULL)
    uint16_t cells[EXPLORE_MAX_WAYPOINTS];     ///< cell of each waypoint, consecutive ones 4-neighbours
    geom_point_t points[EXPLORE_MAX_WAYPOINTS]; ///< centre of each cell, landmark frame, mm
} grid_plan_path_t;

/// Working memory of one search, owned by the caller (stack or a static explorer_t); about
/// 8.8 KiB at the default 16 × 64 grid (8968 bytes). Treat as opaque, except `settled`.
typedef struct grid_plan_scratch {
    uint32_t dist[EXPLORE_GRID_CELLS];         ///< best cost from the start so far, mm; GRID_PLAN_UNREACHED = none
    uint16_t heap[EXPLORE_GRID_CELLS];         ///< binary min-heap of cells keyed by (dist, cell)
    uint16_t pos[EXPLORE_GRID_CELLS];          ///< heap index of a cell, or not-in-heap / settled
    uint8_t prev_dir[EXPLORE_GRID_CELLS / 4];  ///< 2 bits per cell: polar_dir_t of the move into it
    uint8_t near[EXPLORE_GRID_CELLS / 4];      ///< 2 bits per cell: near-obstacle test (0 not yet, 1 clear, 2 near)
    uint8_t occupied[EXPLORE_GRID_CELLS / 8];  ///< 1 bit per cell: polar_grid_is_occupied, for the near-obstacle test
    uint32_t radial_mm[EXPLORE_GRID_RINGS];    ///< free step ring k <-> k + 1, mm (last entry unused)
    uint32_t arc_mm[EXPLORE_GRID_RINGS];       ///< free step along ring k, mm
    uint32_t settled;                          ///< cells settled by the last call (its work)
    uint16_t heap_count;                       ///< cells in the heap
} grid_plan_scratch_t;

/// The default cost model: unknown 200 %, near an obstacle 200 %, clearance 200 mm.
grid_plan_def_t grid_plan_default_def(void);

/// The cheapest path in `grid` (cell geometry `geom`) from cell `start` to any cell of `target`
/// (GRID_PLAN_CELL_BYTES bytes, bit c % 8 of byte c / 8), under the cost model `def`, into *out.
///   `max_settled` is a work budget: at most that many cells are settled (the start counts as
///   one); 0 means no limit (at most EXPLORE_GRID_CELLS). Start in the target set: the one-cell
///   path of cost 0. Results as in the file comment: EXPLORE_OK, EXPLORE_ERR_FULL (a prefix in
///   *out), EXPLORE_ERR_EMPTY, EXPLORE_ERR_OVERFLOW (budget), EXPLORE_ERR_ARG.
///   scratch->settled holds the cells settled, on every result but EXPLORE_ERR_ARG.
explore_status_t grid_plan_shortest(grid_plan_scratch_t *scratch, const grid_plan_def_t *def,
                                    const polar_geometry_t *geom, const polar_grid_t *grid,
                                    uint16_t start, const uint8_t *target, uint32_t max_settled,
                                    grid_plan_path_t *out);

/// The index of the first waypoint of `path` not yet reached, into *next, for a robot at `robot`
/// (landmark frame, mm) that was heading for waypoint `current`: starting at `current`, every
/// waypoint within `reach_mm` of the robot (distance <= reach_mm) counts as reached and the next
/// one is tried, in order only (never skipping ahead past one not reached, so a path that folds
/// back on itself around a wall is not cut short). *next is in [current, count]; count means the
/// goal has been reached. Start with current = 0 to go to the start cell's centre first, or 1 to
/// leave the start cell straight away. EXPLORE_ERR_ARG (next untouched) on NULL, or a path with
/// a count outside 1..EXPLORE_MAX_WAYPOINTS. A `current` beyond count gives count.
explore_status_t grid_plan_next_waypoint(const grid_plan_path_t *path, uint16_t current,
                                         geom_point_t robot, uint32_t reach_mm, uint16_t *next);

#endif /* EXPLORE_GRID_PLAN_H */
