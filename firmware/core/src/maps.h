/*
 * maps.h — everything the explorer knows of the world, in one caller-owned struct
 * (Taylor & Kriegman 1993, §4; docs/DESIGN.md, Parts).
 *
 *   the landmark list     vision ids mapped onto EXPLORE_MAX_LANDMARKS slots, in order of first
 *                         sighting; a new id when every slot is taken is counted and ignored
 *   one local map a slot  polar_grid_t, all on one polar_geometry_t
 *   the places            places_t, one pool for all landmarks
 *   the relational map    relmap_t
 *   the place graph       place_graph_t
 *   planner scratch       one union: the global and the local planner never run at once
 *
 * Nothing here allocates; the whole of it is a member of explorer_t, and its size at the
 * default capacities is checked against EXPLORE_STATE_BUDGET_BYTES at compile time.
 */
#ifndef EXPLORE_MAPS_H
#define EXPLORE_MAPS_H

#include <stdint.h>

#include "explore/config.h"
#include "graph_plan.h"
#include "grid_plan.h"
#include "place_graph.h"
#include "places.h"
#include "polar_grid.h"
#include "relmap.h"
#include "explore/status.h"

/// Slot value meaning "no landmark".
#define MAPS_NO_SLOT UINT8_C(0xFF)

/// Settings of the maps; start from maps_default_def().
typedef struct maps_def {
    polar_geometry_def_t geometry; ///< ring layout of every local map
} maps_def_t;

/// Counters of the maps; never reset but by maps_init.
typedef struct maps_counters {
    uint32_t landmarks_refused;  ///< sightings of a new id while every slot was taken
} maps_counters_t;

/// The world model of one explorer.
typedef struct explore_maps {
    polar_geometry_t geom;                       ///< shared ring layout
    uint16_t landmark_id[EXPLORE_MAX_LANDMARKS]; ///< vision id of each slot in use
    uint8_t landmark_count;                      ///< slots in use, 0..EXPLORE_MAX_LANDMARKS
    maps_counters_t counters;                    ///< what was refused
    polar_grid_t grid[EXPLORE_MAX_LANDMARKS];    ///< the local map of each slot
    places_t places;                             ///< places of every landmark
    relmap_t relmap;                             ///< relations between landmark frames
    place_graph_t graph;                         ///< the place graph
    union {
        graph_plan_scratch_t global;             ///< Dijkstra over the place graph
        grid_plan_scratch_t local;               ///< Dijkstra through one grid
    } scratch;                                   ///< planner working memory
} explore_maps_t;

/// Defaults: polar_geometry_default_def().
maps_def_t maps_default_def(void);

/// Fill `maps` from `def`: no landmarks, every grid unknown. EXPLORE_ERR_ARG on NULL or a bad
/// geometry (then `maps` is unusable).
explore_status_t maps_init(explore_maps_t *maps, const maps_def_t *def);

/// The slot of landmark `id` into *slot. With `create`, an id not seen before takes the next
/// free slot; EXPLORE_ERR_FULL (counted) when none is left. Without `create`, EXPLORE_ERR_EMPTY
/// for an unknown id. EXPLORE_ERR_ARG on NULL or an id above EXPLORE_MAX_LANDMARK_ID.
explore_status_t maps_landmark_slot(explore_maps_t *maps, uint32_t id, bool create, uint8_t *slot);

/// The slot of landmark `id` into *slot, without adding it: EXPLORE_ERR_EMPTY for an id not
/// seen before; EXPLORE_ERR_ARG on NULL or an id above EXPLORE_MAX_LANDMARK_ID.
explore_status_t maps_landmark_find(const explore_maps_t *maps, uint32_t id, uint8_t *slot);

/// The vision id of slot `slot`, or -1 when the slot is not in use.
int32_t maps_landmark_id(const explore_maps_t *maps, uint8_t slot);

#endif /* EXPLORE_MAPS_H */
