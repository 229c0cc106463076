/*
 * place_graph.c — the directed graph of places and its overlap test (Taylor & Kriegman 1993,
 * §4.2: "calculating where each cell in the local map of landmark 1 would appear in the local
 * map of landmark 2 ... The robot takes into account the uncertainty in the estimate for the
 * relationship between the landmarks when it performs this computation").
 *
 * The uncertainty is taken into account soundly: a cell joins the intersection region only
 * when its whole footprint, carried through the interval relation, lies inside the other place
 * (see place_graph.h). The planner then runs Dijkstra (graph_plan) over the live edges.
 */
#include <string.h>

#include "imath.h"
#include "place_graph.h"

/* Nearest integer to num / den for den > 0, halves away from zero (deterministic on every
 * platform: no implementation-defined division of negatives). */
static int32_t div_round(int64_t num, int64_t den)
{
    int64_t q = num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
    return (int32_t)q;
}

explore_status_t place_graph_init(place_graph_t *graph)
{
    if (graph == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(graph, 0, sizeof *graph);
    graph->min_inside_pct = 100u;
    return EXPLORE_OK;
}

/* True when at least min_pct percent of the cells of range `rg` (span of them) belong to q;
 * at 100, every one (and the scan stops at the first cell outside q). */
static bool range_inside_place(const polar_cell_range_t *rg, uint32_t span, const place_t *q,
                               uint32_t min_pct)
{
    const uint32_t may_miss = span - (span * min_pct + 99u) / 100u;
    uint32_t missed = 0;
    for (uint32_t ring = rg->ring_lo; ring <= rg->ring_hi; ++ring) {
        for (uint32_t k = 0; k < rg->sector_count; ++k) {
            uint32_t sector = (rg->sector_first + k) & (uint32_t)(EXPLORE_GRID_SECTORS - 1);
            if (!imath_bit_test(q->cells, polar_cell_make(ring, sector)) && ++missed > may_miss) {
                return false;
            }
        }
    }
    return true;
}

explore_status_t place_graph_overlap(const polar_geometry_t *geom, const place_t *p, const place_t *q,
                                     const ipose_t *j_from_i, uint8_t *region, place_overlap_t *out)
{
    return place_graph_overlap_pct(geom, p, q, j_from_i, 100u, region, out);
}

explore_status_t place_graph_overlap_pct(const polar_geometry_t *geom, const place_t *p, const place_t *q,
                                         const ipose_t *j_from_i, uint32_t min_inside_pct,
                                         uint8_t *region, place_overlap_t *out)
{
    if (geom == NULL || p == NULL || q == NULL || j_from_i == NULL || out == NULL ||
        min_inside_pct < PLACE_GRAPH_MIN_INSIDE_PCT || min_inside_pct > 100u) {
        return EXPLORE_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    if (region != NULL) {
        memset(region, 0, PLACES_CELL_BYTES);
    }
    const int32_t outer_mm = polar_outer_radius_mm(geom);
    int64_t sum_x = 0;
    int64_t sum_y = 0;
    for (uint32_t byte = 0; byte < PLACES_CELL_BYTES; ++byte) {
        if (p->cells[byte] == 0u) {
            continue; /* most of a grid is outside any one place */
        }
        for (uint32_t bit = 0; bit < 8u; ++bit) {
            const uint32_t c = byte * 8u + bit;
            if (c >= EXPLORE_GRID_CELLS || !imath_bit_test(p->cells, c)) {
                continue;
            }
            ivec2_t box;
            if (polar_cell_box(geom, (uint16_t)c, &box) != EXPLORE_OK) {
                continue;
            }
            const ivec2_t footprint = ipose_transform(*j_from_i, box);
            if (min_inside_pct < 100u) {
                /* the looser rule also wants the footprint's centre in q: a cheap test that
                 * turns away most cells (those that land nowhere near q) before the full one */
                const geom_point_t mid = {interval_mid(footprint.x), interval_mid(footprint.y)};
                uint16_t mc;
                if (polar_point_to_cell(geom, mid, &mc) != EXPLORE_OK || !imath_bit_test(q->cells, mc)) {
                    continue;
                }
            }
            if (geom_box_range(footprint).hi >= outer_mm) {
                continue; /* part of the footprint may lie outside q's grid */
            }
            polar_cell_range_t rg;
            if (polar_box_cells(geom, footprint, &rg) != EXPLORE_OK) {
                continue;
            }
            const uint32_t span = (uint32_t)(rg.ring_hi - rg.ring_lo + 1u) * rg.sector_count;
            if (span > PLACE_GRAPH_MAX_FOOTPRINT_CELLS) {
                out->too_wide++;
                continue;
            }
            if (!range_inside_place(&rg, span, q, min_inside_pct)) {
                continue;
            }
            geom_point_t centre;
            if (polar_cell_center(geom, (uint16_t)c, &centre) != EXPLORE_OK) {
                continue;
            }
            if (region != NULL) {
                imath_bit_set(region, c);
            }
            out->region_cells++;
            sum_x += centre.x_mm;
            sum_y += centre.y_mm;
        }
    }
    if (out->region_cells > 0u) {
        out->region_centroid.x_mm = div_round(sum_x, out->region_cells);
        out->region_centroid.y_mm = div_round(sum_y, out->region_cells);
    }
    return EXPLORE_OK;
}

static void edge_release(place_graph_t *graph, uint32_t slot)
{
    place_edge_t *e = &graph->edge[slot];
    EXPLORE_ASSERT(e->used != 0u && graph->count > 0u);
    e->used = 0u;
    e->generation++;
    graph->count--;
}

uint32_t place_graph_remove_landmark(place_graph_t *graph, uint8_t slot)
{
    uint32_t removed = 0;
    if (graph == NULL) {
        return 0;
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph->edge[k];
        if (e->used != 0u && (e->from_landmark == slot || e->to_landmark == slot)) {
            edge_release(graph, k);
            removed++;
        }
    }
    return removed;
}

static uint64_t edge_cost_mm(const place_t *p, const place_overlap_t *ov, const ipose_t *j_from_i)
{
    const int64_t dx = (int64_t)ov->region_centroid.x_mm - p->centroid.x_mm;
    const int64_t dy = (int64_t)ov->region_centroid.y_mm - p->centroid.y_mm;
    uint64_t cost = imath_hypot_mm(dx, dy);
    cost += ((uint64_t)interval_width(j_from_i->x) + interval_width(j_from_i->y)) / 2u;
    cost += PLACE_GRAPH_HANDOVER_MM;
    return cost;
}

/* Test p→q and store the edge when its region is not empty. */
static explore_status_t add_if_overlapping(place_graph_t *graph, const places_t *places,
                                           const polar_geometry_t *geom, place_handle_t hp,
                                           place_handle_t hq, const ipose_t *j_from_i)
{
    const place_t *p = NULL;
    const place_t *q = NULL;
    if (places_lookup(places, hp, &p) != EXPLORE_OK || places_lookup(places, hq, &q) != EXPLORE_OK) {
        return EXPLORE_ERR_STALE;
    }
    uint32_t slot = EXPLORE_MAX_EDGES;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        if (graph->edge[k].used == 0u) {
            slot = k;
            break;
        }
    }
    place_overlap_t ov;
    /* Test into the free slot's region directly; without a free slot, test anyway so that a
     * dropped edge is counted only when it would have existed. */
    uint8_t *region = slot < EXPLORE_MAX_EDGES ? graph->edge[slot].region : NULL;
    explore_status_t st = place_graph_overlap_pct(geom, p, q, j_from_i, graph->min_inside_pct, region, &ov);
    if (st != EXPLORE_OK) {
        return st;
    }
    graph->counters.footprints_too_wide += ov.too_wide;
    if (ov.region_cells == 0u) {
        return EXPLORE_OK;
    }
    if (slot == EXPLORE_MAX_EDGES) {
        graph->counters.edges_dropped_full++;
        return EXPLORE_ERR_FULL;
    }
    place_edge_t *e = &graph->edge[slot];
    e->from = hp;
    e->to = hq;
    e->from_landmark = p->landmark;
    e->to_landmark = q->landmark;
    e->used = 1u;
    e->blocked = 0u;
    e->region_cells = ov.region_cells;
    e->region_centroid = ov.region_centroid;
    const uint64_t cost = edge_cost_mm(p, &ov, j_from_i);
    e->cost_mm = cost > UINT32_MAX ? UINT32_MAX : (uint32_t)cost;
    graph->count++;
    return EXPLORE_OK;
}

explore_status_t place_graph_update_pair(place_graph_t *graph, const places_t *places,
                                         const polar_geometry_t *geom, const relmap_t *relmap,
                                         uint8_t slot_a, uint8_t slot_b)
{
    if (graph == NULL || places == NULL || geom == NULL || relmap == NULL || slot_a == slot_b ||
        slot_a >= EXPLORE_MAX_LANDMARKS || slot_b >= EXPLORE_MAX_LANDMARKS) {
        return EXPLORE_ERR_ARG;
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph->edge[k];
        if (e->used != 0u && ((e->from_landmark == slot_a && e->to_landmark == slot_b) ||
                              (e->from_landmark == slot_b && e->to_landmark == slot_a))) {
            edge_release(graph, k);
        }
    }
    ipose_t b_from_a;
    ipose_t a_from_b;
    if (relmap_find(relmap, slot_b, slot_a, &b_from_a) != EXPLORE_OK ||
        relmap_find(relmap, slot_a, slot_b, &a_from_b) != EXPLORE_OK) {
        return EXPLORE_ERR_EMPTY;
    }
    place_handle_t pa[EXPLORE_MAX_PLACES_PER_LANDMARK];
    place_handle_t pb[EXPLORE_MAX_PLACES_PER_LANDMARK];
    uint32_t na = 0;
    uint32_t nb = 0;
    if (places_list(places, slot_a, pa, EXPLORE_MAX_PLACES_PER_LANDMARK, &na) != EXPLORE_OK ||
        places_list(places, slot_b, pb, EXPLORE_MAX_PLACES_PER_LANDMARK, &nb) != EXPLORE_OK) {
        return EXPLORE_ERR_ARG; /* a landmark never holds more than its cap */
    }
    explore_status_t result = EXPLORE_OK;
    for (uint32_t i = 0; i < na; ++i) {
        for (uint32_t j = 0; j < nb; ++j) {
            explore_status_t s1 = add_if_overlapping(graph, places, geom, pa[i], pb[j], &b_from_a);
            explore_status_t s2 = add_if_overlapping(graph, places, geom, pb[j], pa[i], &a_from_b);
            if (s1 == EXPLORE_ERR_FULL || s2 == EXPLORE_ERR_FULL) {
                result = EXPLORE_ERR_FULL;
            }
        }
    }
    return result;
}

uint32_t place_graph_prune(place_graph_t *graph, const places_t *places)
{
    uint32_t removed = 0;
    if (graph == NULL || places == NULL) {
        return 0;
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph->edge[k];
        const place_t *p = NULL;
        if (e->used != 0u && (places_lookup(places, e->from, &p) != EXPLORE_OK ||
                              places_lookup(places, e->to, &p) != EXPLORE_OK)) {
            edge_release(graph, k);
            removed++;
        }
    }
    graph->counters.edges_pruned += removed;
    return removed;
}

explore_status_t place_graph_lookup(const place_graph_t *graph, place_edge_handle_t handle,
                                    const place_edge_t **out)
{
    if (graph == NULL || out == NULL || handle.index >= EXPLORE_MAX_EDGES) {
        return EXPLORE_ERR_ARG;
    }
    const place_edge_t *e = &graph->edge[handle.index];
    if (e->used == 0u || e->generation != handle.generation) {
        return EXPLORE_ERR_STALE;
    }
    *out = e;
    return EXPLORE_OK;
}

/* The live, unblocked edges as graph_plan reads them, into graph->plan_edge; their count. */
static uint16_t plan_edges(place_graph_t *graph, const places_t *places);

/* The planner's view of the graph, into *g (nodes: the place pool slots). */
static void plan_graph(place_graph_t *graph, const places_t *places, graph_plan_graph_t *g)
{
    memset(g, 0, sizeof *g);
    g->edges = graph->plan_edge;
    g->edge_count = plan_edges(graph, places);
    g->node_count = EXPLORE_MAX_PLACES;
}

static uint16_t plan_edges(place_graph_t *graph, const places_t *places)
{
    uint16_t n = 0;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph->edge[k];
        const place_t *a = NULL;
        if (e->used == 0u || e->blocked != 0u || places_lookup(places, e->from, &a) != EXPLORE_OK ||
            places_lookup(places, e->to, &a) != EXPLORE_OK) {
            continue; /* stale edges are skipped here and removed by place_graph_prune */
        }
        graph->plan_edge[n].from = e->from.index;
        graph->plan_edge[n].to = e->to.index;
        graph->plan_edge[n].cost = e->cost_mm;
        graph->plan_edge_slot[n] = (uint16_t)k;
        n++;
    }
    return n;
}

explore_status_t place_graph_plan(place_graph_t *graph, const places_t *places,
                                  graph_plan_scratch_t *scratch, place_handle_t start,
                                  place_handle_t goal, graph_plan_path_t *path,
                                  place_edge_handle_t *edge_of_step)
{
    if (graph == NULL || places == NULL || scratch == NULL || path == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const place_t *p = NULL;
    explore_status_t st = places_lookup(places, start, &p);
    if (st == EXPLORE_OK) {
        st = places_lookup(places, goal, &p);
    }
    if (st != EXPLORE_OK) {
        return st;
    }
    graph_plan_graph_t g;
    plan_graph(graph, places, &g);
    st = graph_plan_shortest(scratch, &g, start.index, goal.index, path);
    if (st != EXPLORE_OK || edge_of_step == NULL) {
        return st;
    }
    for (uint32_t k = 0; k + 1u < path->count; ++k) {
        const uint16_t slot = graph->plan_edge_slot[path->edge[k]];
        edge_of_step[k].index = slot;
        edge_of_step[k].generation = graph->edge[slot].generation;
    }
    return EXPLORE_OK;
}

explore_status_t place_graph_costs(place_graph_t *graph, const places_t *places,
                                   graph_plan_scratch_t *scratch, place_handle_t start, uint64_t *costs)
{
    if (graph == NULL || places == NULL || scratch == NULL || costs == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const place_t *p = NULL;
    explore_status_t st = places_lookup(places, start, &p);
    if (st != EXPLORE_OK) {
        return st;
    }
    graph_plan_graph_t g;
    plan_graph(graph, places, &g);
    return graph_plan_all_costs(scratch, &g, start.index, costs);
}

explore_status_t place_graph_block_edge(place_graph_t *graph, place_edge_handle_t handle)
{
    const place_edge_t *e = NULL;
    explore_status_t st = place_graph_lookup(graph, handle, &e);
    if (st != EXPLORE_OK) {
        return st;
    }
    if (graph->edge[handle.index].blocked == 0u) {
        graph->edge[handle.index].blocked = 1u;
        graph->counters.edges_blocked++;
    }
    return EXPLORE_OK;
}
