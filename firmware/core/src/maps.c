/*
 * maps.c — the explorer's world model: the landmark list and the maps built on it
 * (Taylor & Kriegman 1993, §3: "The proposed exploration algorithm maintains a list of all
 * landmarks that the robot has seen"; §4: one local map per landmark and their relations).
 */
#include <string.h>

#include "maps.h"

maps_def_t maps_default_def(void)
{
    maps_def_t def;
    memset(&def, 0, sizeof def);
    def.geometry = polar_geometry_default_def();
    return def;
}

explore_status_t maps_init(explore_maps_t *maps, const maps_def_t *def)
{
    if (maps == NULL || def == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(maps, 0, sizeof *maps);
    explore_status_t st = polar_geometry_init(&maps->geom, &def->geometry);
    for (uint32_t k = 0; st == EXPLORE_OK && k < EXPLORE_MAX_LANDMARKS; ++k) {
        st = polar_grid_init(&maps->grid[k]);
    }
    if (st == EXPLORE_OK) {
        st = places_init(&maps->places);
    }
    if (st == EXPLORE_OK) {
        st = relmap_init(&maps->relmap);
    }
    if (st == EXPLORE_OK) {
        st = place_graph_init(&maps->graph);
    }
    return st == EXPLORE_OK ? EXPLORE_OK : EXPLORE_ERR_ARG;
}

explore_status_t maps_landmark_find(const explore_maps_t *maps, uint32_t id, uint8_t *slot)
{
    if (maps == NULL || slot == NULL || id > (uint32_t)EXPLORE_MAX_LANDMARK_ID) {
        return EXPLORE_ERR_ARG;
    }
    for (uint8_t k = 0; k < maps->landmark_count; ++k) {
        if (maps->landmark_id[k] == id) {
            *slot = k;
            return EXPLORE_OK;
        }
    }
    return EXPLORE_ERR_EMPTY;
}

explore_status_t maps_landmark_slot(explore_maps_t *maps, uint32_t id, bool create, uint8_t *slot)
{
    explore_status_t st = maps_landmark_find(maps, id, slot);
    if (st != EXPLORE_ERR_EMPTY || !create) {
        return st;
    }
    if (maps->landmark_count >= EXPLORE_MAX_LANDMARKS) {
        maps->counters.landmarks_refused++;
        return EXPLORE_ERR_FULL;
    }
    *slot = maps->landmark_count;
    maps->landmark_id[maps->landmark_count++] = (uint16_t)id;
    return EXPLORE_OK;
}

int32_t maps_landmark_id(const explore_maps_t *maps, uint8_t slot)
{
    if (maps == NULL || slot >= maps->landmark_count) {
        return -1;
    }
    return maps->landmark_id[slot];
}
