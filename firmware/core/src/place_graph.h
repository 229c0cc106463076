/*
 * place_graph.h — the directed graph of places (Taylor & Kriegman 1993, §4.2).
 *
 * "If the robot determines that a place in the local map of landmark 1 overlaps a place in the
 * local map of landmark 2, it records the cells in the local map of landmark 1 that lie in the
 * intersection of the two places and creates a connection between the two places."
 *
 * The overlap test, made sound with the interval relation. For place p of landmark i and place q
 * of landmark j, with j←i the pose of i's frame in j's frame (relmap_find), a cell c of p is in
 * the intersection region when its WHOLE uncertain footprint falls inside q:
 *     F(c) = ipose_transform(j←i, polar_cell_box(c))        (a box in j's frame, mm)
 *     c ∈ region(p→q)  ⇔  F(c) lies inside j's grid (its farthest point short of the outer
 *                          radius) and every cell of polar_box_cells(F(c)) belongs to q.
 * So a robot anywhere in a region cell is, whatever the true relation inside its interval box,
 * inside q — the hand-over the global plan relies on is certain, not merely likely. A footprint
 * that spans more than PLACE_GRAPH_MAX_FOOTPRINT_CELLS cells is taken as not inside q (counted):
 * this bounds the work of one test and only ever removes edges, never adds a false one.
 * The edge p→q exists when its region is not empty; q→p is tested on its own (the regions lie in
 * different grids).
 *
 * Edge cost (mm), used by the global planner (graph_plan):
 *     cost = |centroid(p) - centroid(region)|                  (walk within p to the hand-over)
 *          + (w(tx) + w(ty)) / 2 of j←i                         (how uncertain the hand-over is)
 *          + PLACE_GRAPH_HANDOVER_MM                            (a charge per change of landmark)
 * so plans prefer short walks, well-known relations and few changes of the landmark watched.
 *
 * Work: one overlap test p→q visits every cell of p once (at most EXPLORE_GRID_CELLS) and at most
 * PLACE_GRAPH_MAX_FOOTPRINT_CELLS cells of q per cell of p. Rebuilding a pair's edges computes the
 * footprint of each cell of p once and tests it against every place q of the other landmark, so
 * the work of a pair is one cell test per cell in a place of either landmark: places of one
 * landmark are disjoint, so at most 2 · EXPLORE_GRID_CELLS cell tests, each at most one footprint
 * and PLACE_GRAPH_MAX_FOOTPRINT_CELLS bit tests per place q (one place q under the looser rule).
 * A pair job (place_graph_pair_begin, place_graph_pair_step) does that work in slices of at most
 * a given number of cell tests, resuming where the last slice stopped, and replaces the pair's
 * edges in one go when it completes: until then the old edges stand, so the graph is whole at
 * every step, and the new edges are exactly those place_graph_update_pair would have made at
 * the job's start (the relation is taken then; a place replaced meanwhile ends the job).
 * Edges live in a fixed pool of EXPLORE_MAX_EDGES; each refers to its places by handle, so an
 * edge whose place was recomputed is detected (EXPLORE_ERR_STALE) and removed by
 * place_graph_prune.
 */
#ifndef EXPLORE_PLACE_GRAPH_H
#define EXPLORE_PLACE_GRAPH_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/config.h"
#include "geom.h"
#include "graph_plan.h"
#include "interval.h"
#include "places.h"
#include "polar_grid.h"
#include "relmap.h"
#include "explore/status.h"

/// Smallest min_inside_pct the overlap rule accepts (a majority of the footprint).
#define PLACE_GRAPH_MIN_INSIDE_PCT 50u

/// Largest footprint (cells of q) one cell of p may span and still count as inside q.
#define PLACE_GRAPH_MAX_FOOTPRINT_CELLS 48u

/// Fixed cost of an edge, for the change of landmark it implies, mm.
#define PLACE_GRAPH_HANDOVER_MM 300u

/// One directed edge p→q between places of different landmarks.
typedef struct place_edge {
    place_handle_t from;         ///< place p (landmark i)
    place_handle_t to;           ///< place q (landmark j)
    uint8_t from_landmark;       ///< i, landmark slot of p
    uint8_t to_landmark;         ///< j, landmark slot of q
    uint8_t used;                ///< 1 when the pool slot holds an edge
    uint8_t generation;          ///< changes whenever the slot is reused (stale edge handles)
    uint8_t blocked;             ///< 1 when travel along it failed (place_graph_block_edge); planning skips it
    uint16_t region_cells;       ///< cells in region, >= 1 when used
    uint32_t cost_mm;            ///< planning cost (see the file comment), mm
    geom_point_t region_centroid;///< mean of the region's cell centres, mm, frame of landmark i
    uint8_t region[PLACES_CELL_BYTES]; ///< cells of i's grid in the intersection (bit c % 8 of [c / 8])
} place_edge_t;

/// A reference to one edge that detects its replacement.
typedef struct place_edge_handle {
    uint16_t index;              ///< slot in place_graph_t.edge
    uint8_t generation;          ///< the slot's generation when the handle was taken
} place_edge_handle_t;

/// Counters of the place graph; never reset but by place_graph_init.
typedef struct place_graph_counters {
    uint32_t edges_dropped_full; ///< edges not stored because the pool was full
    uint32_t footprints_too_wide;///< cells whose footprint spanned too many cells of q
    uint32_t edges_pruned;       ///< edges removed because a place they joined was replaced
    uint32_t edges_blocked;      ///< edges marked blocked by place_graph_block_edge
} place_graph_counters_t;

/// One edge a pair job is building: its intersection region so far.
typedef struct place_pair_region {
    uint8_t region[PLACES_CELL_BYTES]; ///< cells of the source grid found inside (bit c % 8 of [c / 8])
    uint16_t cells;              ///< cells in region
    uint16_t too_wide;           ///< cells whose footprint spanned too many cells of the destination place
    int64_t sum_x_mm;            ///< sum of the region's cell centres, mm, source landmark's frame
    int64_t sum_y_mm;
} place_pair_region_t;

/// A rebuild of one pair's edges, done in slices (place_graph_pair_step). Treat as opaque.
typedef struct place_graph_job {
    uint8_t busy;                ///< 1 while a job is under way
    uint8_t slot[2];             ///< the pair: landmark a, landmark b
    uint8_t count[2];            ///< places of a, of b, when the job began
    uint8_t dir;                 ///< cursor: 0 tests a's places against b's, 1 b's against a's
    uint8_t src;                 ///< cursor: the source place (index into place[dir])
    uint16_t cell;               ///< cursor: the next cell of the source place to test
    uint32_t last_cells;         ///< cell tests made by the last place_graph_pair_step
    place_handle_t place[2][EXPLORE_MAX_PLACES_PER_LANDMARK]; ///< places of a, of b
    ipose_t rel[2];              ///< b←a, a←b (mm, BAM), from the relational map at the start
    place_pair_region_t region[2][EXPLORE_MAX_PLACES_PER_LANDMARK][EXPLORE_MAX_PLACES_PER_LANDMARK];
                                 ///< [dir][source place][destination place]
} place_graph_job_t;

/// The place graph: the edge pool and the arrays the global planner reads.
typedef struct place_graph {
    place_edge_t edge[EXPLORE_MAX_EDGES];          ///< the pool; unused slots have used = 0
    place_graph_counters_t counters;               ///< what was dropped, and why
    place_graph_job_t job;                         ///< the pair rebuild under way, if any
    graph_plan_edge_t plan_edge[EXPLORE_MAX_EDGES];///< scratch: the edges as graph_plan reads them
    uint16_t plan_edge_slot[EXPLORE_MAX_EDGES];    ///< scratch: pool slot of each plan_edge
    uint16_t count;                                ///< edges in use
    uint8_t min_inside_pct;                        ///< overlap rule (place_graph_overlap_pct); 100 after init
} place_graph_t;

/// The result of one overlap test.
typedef struct place_overlap {
    uint16_t region_cells;       ///< cells of p whose footprint lies inside q
    uint16_t too_wide;           ///< cells of p whose footprint spanned too many cells (below 100 %, of those whose footprint centre lies in q)
    geom_point_t region_centroid;///< mean of the region's cell centres, mm, frame of p's landmark
} place_overlap_t;

/// Empty the graph, zero the counters. EXPLORE_ERR_ARG on NULL.
explore_status_t place_graph_init(place_graph_t *graph);

/// The overlap test p→q (see the file comment): region[] (PLACES_CELL_BYTES, may be NULL) gets
/// the cells of p whose footprint under `j_from_i` (pose of p's landmark frame in q's, mm, BAM)
/// lies inside q, *out the counts and centroid. EXPLORE_ERR_ARG on NULL p, q, geom or out.
explore_status_t place_graph_overlap(const polar_geometry_t *geom, const place_t *p, const place_t *q,
                                     const ipose_t *j_from_i, uint8_t *region, place_overlap_t *out);

/// The overlap test with a looser rule: a cell of p is in the region when the cell holding the
/// centre of its footprint belongs to q and at least `min_inside_pct` percent
/// (PLACE_GRAPH_MIN_INSIDE_PCT..100) of the cells of its footprint do (at 100 the first condition
/// follows from the second). 100 is place_graph_overlap's certain rule; below it the hand-over is likely rather than
/// certain (the robot in a region cell is in q for most relations inside the interval box), which
/// the explorer makes up for by replanning when a stage fails. EXPLORE_ERR_ARG also for a
/// percentage out of range.
explore_status_t place_graph_overlap_pct(const polar_geometry_t *geom, const place_t *p, const place_t *q,
                                         const ipose_t *j_from_i, uint32_t min_inside_pct,
                                         uint8_t *region, place_overlap_t *out);

/// Rebuild the edges between the places of landmarks slot_a and slot_b, both directions, from
/// their current places and relmap_find's relation: old edges between them are removed first.
/// EXPLORE_ERR_EMPTY when the landmarks are not related (no edges then); EXPLORE_ERR_FULL when
/// the pool ran out (the edges that fit are stored, the rest counted); EXPLORE_ERR_ARG on NULL,
/// equal slots or a slot out of range. It is a pair job run to its end in one call (it ends any
/// job under way). Work: at most 2 · EXPLORE_GRID_CELLS cell tests (see the file comment).
explore_status_t place_graph_update_pair(place_graph_t *graph, const places_t *places,
                                         const polar_geometry_t *geom, const relmap_t *relmap,
                                         uint8_t slot_a, uint8_t slot_b);

/// Begin a pair job: the rebuild of place_graph_update_pair(slot_a, slot_b), done by
/// place_graph_pair_step in slices. The relation (relmap_find, both ways) and the landmarks'
/// places are taken now; the old edges stay until the job completes. Any job under way is
/// dropped. EXPLORE_ERR_EMPTY when the landmarks are not related (their old edges are removed,
/// as place_graph_update_pair does, and no job begins); EXPLORE_ERR_ARG as place_graph_update_pair.
explore_status_t place_graph_pair_begin(place_graph_t *graph, const places_t *places, const relmap_t *relmap,
                                        uint8_t slot_a, uint8_t slot_b);

/// One slice of the job under way: at most `max_cells` cell tests (0: no limit), each one cell of
/// a source place against every place of the other landmark, in the order place_graph_update_pair
/// makes them, resuming where the last slice stopped (job.last_cells gets the tests made). When
/// the last cell is tested the pair's old edges are replaced by the new ones, in the pool slots
/// place_graph_update_pair would have used, and *done is set. EXPLORE_OK (done or not), or
/// EXPLORE_ERR_FULL (done; the pool ran out, as place_graph_update_pair); EXPLORE_ERR_STALE when
/// a place of the pair was replaced since the job began: the job is dropped (*done set) and no
/// edge changes (place_graph_prune removes those of the replaced place); EXPLORE_ERR_ARG on NULL
/// or when no job is under way.
explore_status_t place_graph_pair_step(place_graph_t *graph, const places_t *places, const polar_geometry_t *geom,
                                       uint32_t max_cells, bool *done);

/// True while a pair job is under way (false on NULL).
bool place_graph_pair_busy(const place_graph_t *graph);

/// Drop the job under way, if any (no edge changes).
void place_graph_pair_cancel(place_graph_t *graph);

/// Remove every edge whose place was released or replaced since the edge was made (counted).
/// Returns the number of edges removed.
uint32_t place_graph_prune(place_graph_t *graph, const places_t *places);

/// Remove every edge to or from landmark `slot`'s places (and drop a pair job of it). Returns the
/// number removed.
uint32_t place_graph_remove_landmark(place_graph_t *graph, uint8_t slot);

/// The edge `handle` refers to, into *out. EXPLORE_ERR_STALE when its slot was emptied or reused
/// since; EXPLORE_ERR_ARG on NULL or an index out of range.
explore_status_t place_graph_lookup(const place_graph_t *graph, place_edge_handle_t handle,
                                    const place_edge_t **out);

/// The cheapest chain of places from `start` to `goal` (graph_plan_shortest over the live edges;
/// nodes are place pool slots), into *path; edge_of_step[k] (may be NULL) gets the handle of the
/// edge from path->node[k] to path->node[k+1]. Errors as graph_plan_shortest, and
/// EXPLORE_ERR_STALE when a handle is stale.
explore_status_t place_graph_plan(place_graph_t *graph, const places_t *places,
                                  graph_plan_scratch_t *scratch, place_handle_t start,
                                  place_handle_t goal, graph_plan_path_t *path,
                                  place_edge_handle_t *edge_of_step);

/// The cheapest cost from `start` to every place (graph_plan_all_costs over the live, unblocked
/// edges; index = place pool slot) into costs[0 .. EXPLORE_MAX_PLACES - 1], GRAPH_PLAN_UNREACHABLE
/// where none. EXPLORE_ERR_STALE for a stale start; EXPLORE_ERR_ARG on NULL.
explore_status_t place_graph_costs(place_graph_t *graph, const places_t *places,
                                   graph_plan_scratch_t *scratch, place_handle_t start, uint64_t *costs);

/// The planner's view of the graph, as place_graph_plan and place_graph_costs build it for each
/// call (the live, unblocked edges, nodes the place pool slots), into *g; it points into the
/// graph's scratch arrays and holds until the graph changes or is viewed again. EXPLORE_ERR_ARG
/// on NULL.
explore_status_t place_graph_view(place_graph_t *graph, const places_t *places, graph_plan_graph_t *g);

/// place_graph_costs on a view from place_graph_view, the same costs: for costs from several
/// starts, the view is built once. Errors as place_graph_costs.
explore_status_t place_graph_view_costs(const graph_plan_graph_t *g, const places_t *places,
                                        graph_plan_scratch_t *scratch, place_handle_t start, uint64_t *costs);

/// Mark the edge `handle` refers to as blocked: travel along it failed, so planning skips it until
/// place_graph_update_pair rebuilds the edges of its pair from new map data (counted once per edge:
/// blocking a blocked edge changes nothing).
/// EXPLORE_ERR_STALE / EXPLORE_ERR_ARG as place_graph_lookup.
explore_status_t place_graph_block_edge(place_graph_t *graph, place_edge_handle_t handle);

#endif /* EXPLORE_PLACE_GRAPH_H */
