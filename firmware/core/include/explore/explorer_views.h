/*
 * explorer_views.h — read-only views of an explorer's world model, for telemetry and tools.
 *
 * The platform never reads explorer_t's storage. What it shows of the maps it asks for here, one
 * value at a time, copied out into small structs the caller owns (the way Box2D's
 * b2Body_GetPosition answers for a body, or a cFS housekeeping packet for an application): the
 * landmark slots and their local maps (paper §4.1), the places and the place-graph edges between
 * them (§4.2), the relational map (§4.2), the places of the plan being followed (§4.3), the pool
 * counters, and what each part of the state costs in RAM. Nothing here changes the explorer, and
 * every answer reflects the state after the last explorer_step.
 *
 * Numbering. A landmark slot k (0 .. explorer_map_count - 1) is entry k of explorer_landmark.
 * Places are numbered 0 .. explorer_place_count - 1 in the order of the core's place pool; within
 * one landmark, its places are numbered in that same order (explorer_place_view_t.index). Edges
 * are numbered 0 .. explorer_edge_count - 1 in the order of the edge pool. The numbers hold until
 * the next explorer_step.
 *
 * Units as everywhere in the core: mm, BAM (65536 = one turn), the grids' uncalibrated log-odds.
 * Every function answers EXPLORE_ERR_ARG (nothing written) on NULL or an index out of range.
 */
#ifndef EXPLORE_EXPLORER_VIEWS_H
#define EXPLORE_EXPLORER_VIEWS_H

#include <stddef.h>
#include <stdint.h>

#include "explore/config.h"
#include "explore/explorer.h"
#include "explore/status.h"

/// An unbounded end of a relation's box is ±this (mm or BAM).
#define EXPLORER_VIEW_UNBOUNDED INT32_MAX

/// A grid cell is occupied when its occupancy log-odds is at least this.
#define EXPLORER_GRID_OCCUPIED_MIN 10

/// The landmark counts as visible from a grid cell when its visibility log-odds is at least this.
#define EXPLORER_GRID_VISIBLE_MIN 10

/// Bytes of a place's cell bitset: bit (c % 8) of byte c / 8 is cell c.
#define EXPLORER_PLACE_CELL_BYTES (EXPLORE_GRID_CELLS / 8)

/* ---- landmark slots and their local maps ------------------------------------------------ */

/// Landmark slots in use (each with a local map), 0 .. EXPLORE_MAX_LANDMARKS. Unlike
/// explorer_landmark_count, a search target never seen has no slot.
uint32_t explorer_map_count(const explorer_t *ex);

/// The ring layout shared by every local map: ring k holds the distances edge_mm[k] <= r <
/// edge_mm[k + 1] from the landmark; edge_mm[0] = 0, edge_mm[EXPLORE_GRID_RINGS] the outer radius.
typedef struct explorer_grid_geometry {
    int32_t edge_mm[EXPLORE_GRID_RINGS + 1]; ///< ring edges, mm
} explorer_grid_geometry_t;

/// The ring layout into *out.
explore_status_t explorer_grid_geometry(const explorer_t *ex, explorer_grid_geometry_t *out);

/// Both log-odds layers of slot `slot`'s local map (0 .. explorer_map_count - 1), cell index
/// ring × EXPLORE_GRID_SECTORS + sector: occupancy into occ, landmark visibility into vis (either
/// may be NULL when not wanted). 0 is unknown; see EXPLORER_GRID_OCCUPIED_MIN, _VISIBLE_MIN.
explore_status_t explorer_grid_cells(const explorer_t *ex, uint32_t slot,
                                     int8_t occ[EXPLORE_GRID_CELLS], int8_t vis[EXPLORE_GRID_CELLS]);

/* ---- places and the place graph ---------------------------------------------------------- */

/// One place: a connected free-and-visible region of one landmark's grid.
typedef struct explorer_place_view {
    uint32_t landmark;           ///< its landmark slot
    int32_t landmark_id;         ///< that landmark's vision id, or -1 when the slot has none
    uint32_t index;              ///< its number among its landmark's places (pool order), 0 ..
    int32_t centroid_x_mm;       ///< mean of its cells' centres, mm, landmark frame
    int32_t centroid_y_mm;
    uint32_t cell_count;         ///< cells in it, >= 1
    uint8_t cells[EXPLORER_PLACE_CELL_BYTES]; ///< its cells (bit c % 8 of cells[c / 8])
} explorer_place_view_t;

/// Places in use over all landmarks, 0 .. EXPLORE_MAX_PLACES.
uint32_t explorer_place_count(const explorer_t *ex);

/// Place k (0 .. explorer_place_count - 1) into *out.
explore_status_t explorer_place(const explorer_t *ex, uint32_t k, explorer_place_view_t *out);

/// One directed edge of the place graph: the robot can pass from place `from` to place `to`.
typedef struct explorer_edge_view {
    int32_t from;                ///< its source place (explorer_place number), or -1 when that
                                 ///< place was replaced since the edge was made (a stale edge)
    int32_t to;                  ///< its target place, or -1 likewise
    uint32_t cost_mm;            ///< planning cost, mm
    uint32_t region_cells;       ///< cells of the source's grid in the overlap of both places
    uint8_t blocked;             ///< 1 when travel along it failed (planning skips it)
} explorer_edge_view_t;

/// Edges in use, 0 .. EXPLORE_MAX_EDGES.
uint32_t explorer_edge_count(const explorer_t *ex);

/// Edge k (0 .. explorer_edge_count - 1) into *out.
explore_status_t explorer_edge(const explorer_t *ex, uint32_t k, explorer_edge_view_t *out);

/// The places of the global plan being followed, in plan order, as explorer_place numbers into
/// place[], their number into *count (0 .. EXPLORE_MAX_PLAN_STEPS). Only while travelling along
/// a place-graph plan (explorer_travel's mode EXPLORER_TRAVEL_PLANNED, not the last stage through
/// the target's own grid), and only the plan's places that are still current; else none.
explore_status_t explorer_plan_places(const explorer_t *ex, uint16_t place[EXPLORE_MAX_PLAN_STEPS],
                                      uint32_t *count);

/* ---- the relational map ------------------------------------------------------------------ */

/// One relation: the box of landmark to_id's frame in landmark from_id's frame,
/// p_from = R(θ)·p_to + t, sound (it holds the true transform when the inputs' bounds did).
typedef struct explorer_relation_view {
    int32_t from_id;             ///< vision id of the lower slot of the pair, or -1 when none
    int32_t to_id;               ///< vision id of the higher slot, or -1 when none
    int32_t x_lo_mm;             ///< t.x, mm: [x_lo_mm, x_hi_mm] (±EXPLORER_VIEW_UNBOUNDED: unbounded)
    int32_t x_hi_mm;
    int32_t y_lo_mm;             ///< t.y, mm
    int32_t y_hi_mm;
    int32_t theta_lo_bam;        ///< θ, BAM
    int32_t theta_hi_bam;
    uint32_t fused;              ///< measurements intersected into it since it was last set
    uint32_t inconsistencies;    ///< empty intersections on this pair (each reset it)
} explorer_relation_view_t;

/// Relations in the relational map, 0 .. EXPLORE_MAX_RELATIONS.
uint32_t explorer_relation_count(const explorer_t *ex);

/// Relation k (0 .. explorer_relation_count - 1, sorted by slot pair) into *out.
explore_status_t explorer_relation(const explorer_t *ex, uint32_t k, explorer_relation_view_t *out);

/* ---- counters, definition, memory -------------------------------------------------------- */

/// What the world model ran out of or found inconsistent; never reset by explorer_step.
typedef struct explorer_map_counters {
    uint32_t landmarks_refused;  ///< sightings of a new id while every landmark slot was taken
    uint32_t relations_full;     ///< measurements of a new pair refused: the relation pool was full
    uint32_t places_dropped_full;///< places dropped because the place pool was full
    uint32_t edges_dropped_full; ///< place-graph edges dropped because the edge pool was full
    uint32_t inconsistencies;    ///< relation updates whose intersection came out empty
} explorer_map_counters_t;

/// The world model's counters into *out.
explore_status_t explorer_map_counters(const explorer_t *ex, explorer_map_counters_t *out);

/// The definition `ex` was initialised with (NULL for NULL).
const explorer_def_t *explorer_definition(const explorer_t *ex);

/// RAM of one explorer at this build's capacities, part by part, bytes.
typedef struct explorer_memory {
    size_t grids;                ///< the local maps, one per landmark slot
    size_t places;               ///< the place pool
    size_t relmap;               ///< the relational map
    size_t graph;                ///< the place graph
    size_t scratch;              ///< the planners' working memory
    size_t state;                ///< the whole state, these parts included
    size_t storage;              ///< sizeof(explorer_t): EXPLORE_STATE_BUDGET_BYTES, the state's room
} explorer_memory_t;

/// The RAM of one explorer, part by part.
explorer_memory_t explorer_memory(void);

#endif /* EXPLORE_EXPLORER_VIEWS_H */
