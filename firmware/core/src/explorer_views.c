/*
 * explorer_views.c — the read-only views of explorer_views.h: what the world model holds,
 * copied out. The place and edge numbers are positions among the pools' used slots, so they are
 * found by a scan of the pool (at most EXPLORE_MAX_PLACES or EXPLORE_MAX_EDGES slots).
 */
#include <stddef.h>
#include <string.h>

#include "explore/explorer_views.h"
#include "explorer_impl.h"

/* The public constants are the core's. */
typedef char views_check_unbounded[(EXPLORER_VIEW_UNBOUNDED == INTERVAL_INF) ? 1 : -1];
typedef char views_check_occupied[(EXPLORER_GRID_OCCUPIED_MIN == POLAR_OCCUPIED_MIN) ? 1 : -1];
typedef char views_check_visible[(EXPLORER_GRID_VISIBLE_MIN == POLAR_VISIBLE_MIN) ? 1 : -1];
typedef char views_check_cell_bytes[(EXPLORER_PLACE_CELL_BYTES == PLACES_CELL_BYTES) ? 1 : -1];

/* A pool slot holds a place. */
static bool place_used(const place_t *p)
{
    return p->landmark != PLACES_NO_LANDMARK && p->landmark < (uint8_t)EXPLORE_MAX_LANDMARKS;
}

/* The pool slot of place k (k-th used slot), or -1. */
static int32_t place_slot(const places_t *places, uint32_t k)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < (uint32_t)EXPLORE_MAX_PLACES; ++i) {
        if (place_used(&places->place[i])) {
            if (n == k) {
                return (int32_t)i;
            }
            n++;
        }
    }
    return -1;
}

/* The place number of the place `h` refers to, or -1 when it was replaced. */
static int32_t place_number(const places_t *places, place_handle_t h)
{
    const place_t *p = NULL;
    if (places_lookup(places, h, &p) != EXPLORE_OK || !place_used(p)) {
        return -1;
    }
    int32_t n = 0;
    for (uint32_t i = 0; i < (uint32_t)h.index; ++i) {
        n += place_used(&places->place[i]) ? 1 : 0;
    }
    return n;
}

uint32_t explorer_map_count(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? 0u : ex->maps.landmark_count;
}

explore_status_t explorer_grid_geometry(const explorer_t *handle, explorer_grid_geometry_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memcpy(out->edge_mm, ex->maps.geom.edge_mm, sizeof out->edge_mm);
    return EXPLORE_OK;
}

explore_status_t explorer_grid_cells(const explorer_t *handle, uint32_t slot,
                                     int8_t occ[EXPLORE_GRID_CELLS], int8_t vis[EXPLORE_GRID_CELLS])
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || slot >= ex->maps.landmark_count) {
        return EXPLORE_ERR_ARG;
    }
    const polar_grid_t *grid = &ex->maps.grid[slot];
    if (occ != NULL) {
        memcpy(occ, grid->occ, sizeof grid->occ);
    }
    if (vis != NULL) {
        memcpy(vis, grid->vis, sizeof grid->vis);
    }
    return EXPLORE_OK;
}

uint32_t explorer_place_count(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL) {
        return 0;
    }
    uint32_t n = 0;
    for (uint32_t i = 0; i < (uint32_t)EXPLORE_MAX_PLACES; ++i) {
        n += place_used(&ex->maps.places.place[i]) ? 1u : 0u;
    }
    return n;
}

explore_status_t explorer_place(const explorer_t *handle, uint32_t k, explorer_place_view_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const places_t *places = &ex->maps.places;
    const int32_t slot = place_slot(places, k);
    if (slot < 0) {
        return EXPLORE_ERR_ARG;
    }
    const place_t *p = &places->place[slot];
    uint32_t index = 0;
    for (int32_t i = 0; i < slot; ++i) {
        index += places->place[i].landmark == p->landmark ? 1u : 0u;
    }
    out->landmark = p->landmark;
    out->landmark_id = maps_landmark_id(&ex->maps, p->landmark);
    out->index = index;
    out->centroid_x_mm = p->centroid.x_mm;
    out->centroid_y_mm = p->centroid.y_mm;
    out->cell_count = p->cell_count;
    memcpy(out->cells, p->cells, sizeof out->cells);
    return EXPLORE_OK;
}

uint32_t explorer_edge_count(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL) {
        return 0;
    }
    uint32_t n = 0;
    for (uint32_t e = 0; e < (uint32_t)EXPLORE_MAX_EDGES; ++e) {
        n += ex->maps.graph.edge[e].used ? 1u : 0u;
    }
    return n;
}

explore_status_t explorer_edge(const explorer_t *handle, uint32_t k, explorer_edge_view_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    uint32_t n = 0;
    for (uint32_t e = 0; e < (uint32_t)EXPLORE_MAX_EDGES; ++e) {
        const place_edge_t *w = &ex->maps.graph.edge[e];
        if (!w->used) {
            continue;
        }
        if (n++ != k) {
            continue;
        }
        out->from = place_number(&ex->maps.places, w->from);
        out->to = place_number(&ex->maps.places, w->to);
        out->cost_mm = w->cost_mm;
        out->region_cells = w->region_cells;
        out->blocked = w->blocked;
        return EXPLORE_OK;
    }
    return EXPLORE_ERR_ARG;
}

explore_status_t explorer_plan_places(const explorer_t *handle, uint16_t place[EXPLORE_MAX_PLAN_STEPS],
                                      uint32_t *count)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || place == NULL || count == NULL) {
        return EXPLORE_ERR_ARG;
    }
    *count = 0;
    const explorer_route_t *r = &ex->route;
    if (ex->state != EXPLORER_STATE_TRAVEL || r->mode != EXPLORER_TRAVEL_PLANNED || r->reach) {
        return EXPLORE_OK;
    }
    /* the stages' places and the one the last stage leads to */
    for (uint32_t k = 0; k <= r->stage_count && k < (uint32_t)EXPLORE_MAX_PLAN_STEPS; ++k) {
        const int32_t n = place_number(&ex->maps.places, r->place[k]);
        if (n >= 0) {
            place[(*count)++] = (uint16_t)n;
        }
    }
    return EXPLORE_OK;
}

uint32_t explorer_relation_count(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? 0u : relmap_count(&ex->maps.relmap);
}

explore_status_t explorer_relation(const explorer_t *handle, uint32_t k, explorer_relation_view_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL || k > UINT16_MAX) {
        return EXPLORE_ERR_ARG;
    }
    const relmap_relation_t *r = relmap_relation_at(&ex->maps.relmap, (uint16_t)k);
    if (r == NULL) {
        return EXPLORE_ERR_ARG;
    }
    out->from_id = maps_landmark_id(&ex->maps, r->slot_lo);
    out->to_id = maps_landmark_id(&ex->maps, r->slot_hi);
    out->x_lo_mm = r->pose.x.lo;
    out->x_hi_mm = r->pose.x.hi;
    out->y_lo_mm = r->pose.y.lo;
    out->y_hi_mm = r->pose.y.hi;
    out->theta_lo_bam = r->pose.theta.lo;
    out->theta_hi_bam = r->pose.theta.hi;
    out->fused = r->fused;
    out->inconsistencies = r->inconsistencies;
    return EXPLORE_OK;
}

explore_status_t explorer_map_counters(const explorer_t *handle, explorer_map_counters_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const relmap_counters_t *rc = relmap_counters(&ex->maps.relmap);
    out->landmarks_refused = ex->maps.counters.landmarks_refused;
    out->relations_full = rc != NULL ? rc->full : 0u;
    out->places_dropped_full = ex->maps.places.dropped_pool_full;
    out->edges_dropped_full = ex->maps.graph.counters.edges_dropped_full;
    out->inconsistencies = rc != NULL ? rc->inconsistencies : 0u;
    return EXPLORE_OK;
}

const explorer_def_t *explorer_definition(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? NULL : &ex->def;
}
