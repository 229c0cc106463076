/*
 * places.h — places: connected regions of a landmark's local map that are free and from which
 * the landmark is visible (Taylor & Kriegman 1993, §4.1 and Figure 4).
 *
 * "A place is defined as a set of connected cells that are both in freespace and in the
 * visibility region of a particular landmark": the robot can go from any point of a place to any
 * other without losing sight of the landmark. Here a cell is in a place when
 * polar_grid_is_free() and polar_grid_is_visible() both hold, and two such cells are connected
 * when they are 4-neighbours (ring ± 1 in the same sector, or sector ± 1 in the same ring, the
 * sector index wrapping from EXPLORE_GRID_SECTORS - 1 to 0; see polar_cell_neighbor).
 *
 * Memory: one pool of EXPLORE_MAX_PLACES places shared by all landmarks, inside places_t, which
 * the caller owns (it sits in the explorer). Each place holds a bitset of its landmark's cells.
 * places_t also holds the scratch of places_recompute: one byte per cell (the flood fill's state,
 * so that it needs no stack and no recursion) and one bitset (the component being filled), about
 * 1.1 KB at the default configuration.
 *
 * Handles: the place graph refers to places by place_handle_t {index, generation}. A slot's
 * generation changes whenever its contents do (filled, replaced or emptied), so a handle to a
 * place that places_recompute or places_clear_landmark has replaced is detected as stale
 * (EXPLORE_ERR_STALE). The generation is 8 bits: a handle kept across 256 refills of its slot
 * is not detected; the place graph rebuilds a landmark's edges whenever its places change.
 */
#ifndef EXPLORE_PLACES_H
#define EXPLORE_PLACES_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/config.h"
#include "geom.h"
#include "polar_grid.h"
#include "explore/status.h"

/// Landmark slot of an unused place.
#define PLACES_NO_LANDMARK UINT8_C(0xFF)

/// Bytes of one place's cell bitset.
#define PLACES_CELL_BYTES (EXPLORE_GRID_CELLS / 8)

/* PLACES_RECOMPUTE_BUDGET, the flood-fill steps of one places_recompute, is in config.h. */

/// One place: a connected free-and-visible region of one landmark's grid.
typedef struct place {
    uint8_t landmark;            ///< owning landmark slot; PLACES_NO_LANDMARK when unused
    uint8_t generation;          ///< changes whenever the slot's contents do (stale handles)
    uint16_t cell_count;         ///< cells in the place, >= 1 when used
    geom_point_t centroid;       ///< mean of its cells' centres, rounded once, mm, landmark frame
    uint8_t cells[PLACES_CELL_BYTES]; ///< cell c is in it when bit (c % 8) of cells[c / 8] is set
} place_t;

/// The place pool and the scratch of places_recompute; treat as opaque except for reading.
typedef struct places {
    place_t place[EXPLORE_MAX_PLACES]; ///< the pool; unused slots have landmark PLACES_NO_LANDMARK
    uint32_t dropped_over_cap;   ///< components dropped beyond the per-landmark cap, ever
    uint32_t dropped_pool_full;  ///< components dropped because the pool was full, ever
    uint8_t walk[EXPLORE_GRID_CELLS];   ///< scratch: flood-fill state per cell
    uint8_t comp[PLACES_CELL_BYTES];    ///< scratch: cells of the component being filled
} places_t;

/// A reference to one place that detects its replacement.
typedef struct place_handle {
    uint8_t index;               ///< slot in places_t.place
    uint8_t generation;          ///< the slot's generation when the handle was taken
} place_handle_t;

/// Empty the pool, zero the counters. EXPLORE_ERR_ARG on NULL.
explore_status_t places_init(places_t *places);

/// Replace the places of landmark `landmark_slot` by the connected free-and-visible components
/// of `grid` (cell centres from `geom`, for the centroids).
///   The landmark's old places are released first (their handles become stale). Components are
///   ranked by size, larger first, ties by the smallest cell index (so the result depends only on
///   the grid); at most EXPLORE_MAX_PLACES_PER_LANDMARK best are kept, the rest counted in
///   dropped_over_cap. When the pool runs out of free slots, the best components that fit are
///   kept, the others counted in dropped_pool_full, and the call returns EXPLORE_ERR_FULL; places
///   of other landmarks are never touched.
///   Work: at most PLACES_RECOMPUTE_BUDGET flood-fill steps, plus one pass over the bitset of
///   each kept place; no recursion, no stack beyond a few words.
/// EXPLORE_ERR_ARG (nothing changed) on NULL or landmark_slot >= EXPLORE_MAX_LANDMARKS.
explore_status_t places_recompute(places_t *places, uint8_t landmark_slot, const polar_grid_t *grid,
                                  const polar_geometry_t *geom);

/// Release every place of landmark `landmark_slot` (their handles become stale).
/// EXPLORE_ERR_ARG on NULL or a landmark slot out of range.
explore_status_t places_clear_landmark(places_t *places, uint8_t landmark_slot);

/// Places the pool holds, over all landmarks.
uint32_t places_used(const places_t *places);

/// Places landmark `landmark_slot` holds.
uint32_t places_count(const places_t *places, uint8_t landmark_slot);

/// Handles of landmark `landmark_slot`'s places, in slot order, into out[0 .. *count - 1], at most
/// `max`. EXPLORE_ERR_ARG on NULL; EXPLORE_ERR_FULL when the landmark holds more than `max`
/// (the first `max` are written).
explore_status_t places_list(const places_t *places, uint8_t landmark_slot, place_handle_t *out,
                             uint32_t max, uint32_t *count);

/// The place of landmark `landmark_slot` that holds cell `cell`, as a handle into *out.
/// EXPLORE_ERR_EMPTY (out untouched) when no place of that landmark holds it; EXPLORE_ERR_ARG on
/// NULL or an argument out of range.
explore_status_t places_find_cell(const places_t *places, uint8_t landmark_slot, uint16_t cell,
                                  place_handle_t *out);

/// The place `handle` refers to, into *out. EXPLORE_ERR_STALE when its slot has been emptied or
/// refilled since the handle was taken; EXPLORE_ERR_ARG on NULL or an index out of range.
explore_status_t places_lookup(const places_t *places, place_handle_t handle, const place_t **out);

/// True when place `place` holds cell `cell` (false for NULL or a cell out of range).
bool place_has_cell(const place_t *place, uint16_t cell);

#endif /* EXPLORE_PLACES_H */
