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

/* What the overlap tests of p against the places q[0 .. nq - 1] of one landmark have found so
 * far, one accumulator per q: the region's cells (region may be NULL), the footprints too wide,
 * and the sums of the region's cell centres (mm, p's frame). */
typedef struct overlap_acc {
    uint8_t *region;
    uint32_t cells;
    uint32_t too_wide;
    int64_t sum_x_mm;
    int64_t sum_y_mm;
} overlap_acc_t;

/* The overlap rule for cell c of p against every place of qs[0 .. nq - 1] (places of one
 * landmark, so disjoint), into acc[0 .. nq - 1]: the footprint of c is computed once and tested
 * against each q, with exactly the checks, in the order, of one place_graph_overlap_pct per q
 * (so each q's result and counts are those of its own test). */
/* The relation j←i of an overlap test with its angle's interval_cos and interval_sin, taken once
 * for all the cells (ipose_transform, bit for bit). */
typedef struct relation_cs {
    const ipose_t *pose;
    interval_t cos_q15;
    interval_t sin_q15;
} relation_cs_t;

static void overlap_cell(const polar_geometry_t *geom, uint32_t c, const place_t *const *qs, uint32_t nq,
                         const relation_cs_t *rel, uint32_t min_inside_pct, overlap_acc_t *acc)
{
    ivec2_t box;
    if (polar_cell_box(geom, (uint16_t)c, &box) != EXPLORE_OK) {
        return;
    }
    const ivec2_t turned = ivec2_rotate_cs(box, rel->cos_q15, rel->sin_q15);
    const ivec2_t footprint = ivec2_make(interval_add(rel->pose->x, turned.x), interval_add(rel->pose->y, turned.y));
    uint32_t cand = nq >= 32u ? UINT32_MAX : (1u << nq) - 1u; /* the places still tested, by bit */
    if (min_inside_pct < 100u) {
        /* the looser rule also wants the footprint's centre in q: a cheap test that turns away
         * most cells (those that land nowhere near q) before the full one */
        const geom_point_t mid = {interval_mid(footprint.x), interval_mid(footprint.y)};
        uint16_t mc;
        if (polar_point_to_cell(geom, mid, &mc) != EXPLORE_OK) {
            return;
        }
        for (uint32_t k = 0; k < nq; ++k) {
            if (!imath_bit_test(qs[k]->cells, mc)) {
                cand &= ~(1u << k);
            }
        }
        if (cand == 0u) {
            return;
        }
    }
    polar_cell_range_t rg;
    if (polar_box_cells_inside(geom, footprint, &rg) != EXPLORE_OK) {
        return; /* part of the footprint may lie outside q's grid */
    }
    const uint32_t span = (uint32_t)(rg.ring_hi - rg.ring_lo + 1u) * rg.sector_count;
    if (span > PLACE_GRAPH_MAX_FOOTPRINT_CELLS) {
        for (uint32_t k = 0; k < nq; ++k) {
            acc[k].too_wide += (cand >> k) & 1u;
        }
        return;
    }
    geom_point_t centre;
    bool have_centre = false;
    for (uint32_t k = 0; k < nq; ++k) {
        if (((cand >> k) & 1u) == 0u || !range_inside_place(&rg, span, qs[k], min_inside_pct)) {
            continue;
        }
        if (!have_centre) {
            if (polar_cell_center(geom, (uint16_t)c, &centre) != EXPLORE_OK) {
                return;
            }
            have_centre = true;
        }
        if (acc[k].region != NULL) {
            imath_bit_set(acc[k].region, c);
        }
        acc[k].cells++;
        acc[k].sum_x_mm += centre.x_mm;
        acc[k].sum_y_mm += centre.y_mm;
    }
}

/* The overlap tests of the cells of p from `cell` on, in index order, against qs[0 .. nq - 1],
 * into acc: at most `max_cells` cells of p (0: every one). Returns the cell to go on from
 * (EXPLORE_GRID_CELLS when p is done); *tested gets the cells of p tested. */
static uint32_t overlap_cells(const polar_geometry_t *geom, const place_t *p, const place_t *const *qs, uint32_t nq,
                              const ipose_t *j_from_i, uint32_t min_inside_pct, uint32_t cell, uint32_t max_cells,
                              overlap_acc_t *acc, uint32_t *tested)
{
    relation_cs_t rel = {j_from_i, interval_cos(j_from_i->theta), interval_sin(j_from_i->theta)};
    uint32_t n = 0;
    while (cell < EXPLORE_GRID_CELLS) {
        if (p->cells[cell >> 3] == 0u) {
            cell = (cell | 7u) + 1u; /* most of a grid is outside any one place */
            continue;
        }
        if (imath_bit_test(p->cells, cell)) {
            if (max_cells != 0u && n >= max_cells) {
                break;
            }
            overlap_cell(geom, cell, qs, nq, &rel, min_inside_pct, acc);
            n++;
        }
        cell++;
    }
    *tested = n;
    return cell < EXPLORE_GRID_CELLS ? cell : EXPLORE_GRID_CELLS;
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
    overlap_acc_t acc = {region, 0u, 0u, 0, 0};
    uint32_t tested;
    (void)overlap_cells(geom, p, &q, 1u, j_from_i, min_inside_pct, 0u, 0u, &acc, &tested);
    out->region_cells = (uint16_t)acc.cells;
    out->too_wide = (uint16_t)acc.too_wide;
    if (acc.cells > 0u) {
        out->region_centroid.x_mm = div_round(acc.sum_x_mm, acc.cells);
        out->region_centroid.y_mm = div_round(acc.sum_y_mm, acc.cells);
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
    if (graph->job.busy != 0u && (graph->job.slot[0] == slot || graph->job.slot[1] == slot)) {
        graph->job.busy = 0u; /* its edges are going: so is the rebuild of them */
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

/* Store the edge hp→hq from the region the pair job found (job.region[dir][i][k]) when it is
 * not empty: the first free slot of the pool, as the one-shot rebuild always did. */
static explore_status_t store_edge(place_graph_t *graph, const places_t *places, place_handle_t hp,
                                   place_handle_t hq, const ipose_t *j_from_i, const place_pair_region_t *rg)
{
    graph->counters.footprints_too_wide += rg->too_wide;
    if (rg->cells == 0u) {
        return EXPLORE_OK;
    }
    const place_t *p = NULL;
    const place_t *q = NULL;
    if (places_lookup(places, hp, &p) != EXPLORE_OK || places_lookup(places, hq, &q) != EXPLORE_OK) {
        return EXPLORE_ERR_STALE; /* not reached: the job checks its places before it commits */
    }
    uint32_t slot = EXPLORE_MAX_EDGES;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        if (graph->edge[k].used == 0u) {
            slot = k;
            break;
        }
    }
    if (slot == EXPLORE_MAX_EDGES) {
        graph->counters.edges_dropped_full++;
        return EXPLORE_ERR_FULL;
    }
    place_overlap_t ov;
    ov.region_cells = rg->cells;
    ov.too_wide = rg->too_wide;
    ov.region_centroid.x_mm = div_round(rg->sum_x_mm, rg->cells);
    ov.region_centroid.y_mm = div_round(rg->sum_y_mm, rg->cells);
    place_edge_t *e = &graph->edge[slot];
    memcpy(e->region, rg->region, sizeof e->region);
    e->from = hp;
    e->to = hq;
    e->from_landmark = p->landmark;
    e->to_landmark = q->landmark;
    e->used = 1u;
    e->blocked = 0u;
    e->region_cells = rg->cells;
    e->region_centroid = ov.region_centroid;
    const uint64_t cost = edge_cost_mm(p, &ov, j_from_i);
    e->cost_mm = cost > UINT32_MAX ? UINT32_MAX : (uint32_t)cost;
    graph->count++;
    return EXPLORE_OK;
}

/* Remove the edges between landmarks a and b, both ways. */
static void release_pair(place_graph_t *graph, uint8_t slot_a, uint8_t slot_b)
{
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph->edge[k];
        if (e->used != 0u && ((e->from_landmark == slot_a && e->to_landmark == slot_b) ||
                              (e->from_landmark == slot_b && e->to_landmark == slot_a))) {
            edge_release(graph, k);
        }
    }
}

explore_status_t place_graph_pair_begin(place_graph_t *graph, const places_t *places, const relmap_t *relmap,
                                        uint8_t slot_a, uint8_t slot_b)
{
    if (graph == NULL || places == NULL || relmap == NULL || slot_a == slot_b ||
        slot_a >= EXPLORE_MAX_LANDMARKS || slot_b >= EXPLORE_MAX_LANDMARKS) {
        return EXPLORE_ERR_ARG;
    }
    place_graph_job_t *job = &graph->job;
    job->busy = 0u;
    job->last_cells = 0u;
    ipose_t b_from_a;
    ipose_t a_from_b;
    if (relmap_find(relmap, slot_b, slot_a, &b_from_a) != EXPLORE_OK ||
        relmap_find(relmap, slot_a, slot_b, &a_from_b) != EXPLORE_OK) {
        release_pair(graph, slot_a, slot_b); /* not related: no edges between them */
        return EXPLORE_ERR_EMPTY;
    }
    uint32_t na = 0;
    uint32_t nb = 0;
    if (places_list(places, slot_a, job->place[0], EXPLORE_MAX_PLACES_PER_LANDMARK, &na) != EXPLORE_OK ||
        places_list(places, slot_b, job->place[1], EXPLORE_MAX_PLACES_PER_LANDMARK, &nb) != EXPLORE_OK) {
        return EXPLORE_ERR_ARG; /* a landmark never holds more than its cap */
    }
    job->slot[0] = slot_a;
    job->slot[1] = slot_b;
    job->count[0] = (uint8_t)na;
    job->count[1] = (uint8_t)nb;
    job->rel[0] = b_from_a;
    job->rel[1] = a_from_b;
    job->dir = 0u;
    job->src = 0u;
    job->cell = 0u;
    for (uint32_t d = 0; d < 2u; ++d) {
        for (uint32_t i = 0; i < job->count[d]; ++i) {
            for (uint32_t k = 0; k < job->count[1u - d]; ++k) {
                place_pair_region_t *rg = &job->region[d][i][k];
                memset(rg->region, 0, sizeof rg->region);
                rg->cells = 0u;
                rg->too_wide = 0u;
                rg->sum_x_mm = 0;
                rg->sum_y_mm = 0;
            }
        }
    }
    job->busy = 1u;
    return EXPLORE_OK;
}

bool place_graph_pair_busy(const place_graph_t *graph)
{
    return graph != NULL && graph->job.busy != 0u;
}

void place_graph_pair_cancel(place_graph_t *graph)
{
    if (graph != NULL) {
        graph->job.busy = 0u;
    }
}

/* Replace the pair's edges by those the job found, in the order of the one-shot rebuild: the old
 * edges first out, then for each place i of a and each place k of b, i→k and then k→i. */
static explore_status_t pair_commit(place_graph_t *graph, const places_t *places)
{
    place_graph_job_t *job = &graph->job;
    release_pair(graph, job->slot[0], job->slot[1]);
    explore_status_t result = EXPLORE_OK;
    for (uint32_t i = 0; i < job->count[0]; ++i) {
        for (uint32_t k = 0; k < job->count[1]; ++k) {
            explore_status_t s1 = store_edge(graph, places, job->place[0][i], job->place[1][k], &job->rel[0],
                                             &job->region[0][i][k]);
            explore_status_t s2 = store_edge(graph, places, job->place[1][k], job->place[0][i], &job->rel[1],
                                             &job->region[1][k][i]);
            if (s1 == EXPLORE_ERR_FULL || s2 == EXPLORE_ERR_FULL) {
                result = EXPLORE_ERR_FULL;
            }
        }
    }
    job->busy = 0u;
    return result;
}

explore_status_t place_graph_pair_step(place_graph_t *graph, const places_t *places, const polar_geometry_t *geom,
                                       uint32_t max_cells, bool *done)
{
    if (graph == NULL || places == NULL || geom == NULL || done == NULL || graph->job.busy == 0u) {
        return EXPLORE_ERR_ARG;
    }
    place_graph_job_t *job = &graph->job;
    *done = false;
    job->last_cells = 0u;
    /* every place of the pair as it was when the job began (else its regions mean nothing) */
    const place_t *pl[2][EXPLORE_MAX_PLACES_PER_LANDMARK];
    for (uint32_t d = 0; d < 2u; ++d) {
        for (uint32_t i = 0; i < job->count[d]; ++i) {
            if (places_lookup(places, job->place[d][i], &pl[d][i]) != EXPLORE_OK) {
                job->busy = 0u;
                *done = true;
                return EXPLORE_ERR_STALE;
            }
        }
    }
    while (job->dir < 2u) {
        const uint32_t d = job->dir;
        if (job->src >= job->count[d] || job->count[1u - d] == 0u) {
            job->dir++;
            job->src = 0u;
            job->cell = 0u;
            continue;
        }
        if (max_cells != 0u && job->last_cells >= max_cells) {
            return EXPLORE_OK; /* the budget is spent: on at the next call */
        }
        overlap_acc_t acc[EXPLORE_MAX_PLACES_PER_LANDMARK];
        const uint32_t nq = job->count[1u - d];
        for (uint32_t k = 0; k < nq; ++k) {
            place_pair_region_t *rg = &job->region[d][job->src][k];
            acc[k].region = rg->region;
            acc[k].cells = rg->cells;
            acc[k].too_wide = rg->too_wide;
            acc[k].sum_x_mm = rg->sum_x_mm;
            acc[k].sum_y_mm = rg->sum_y_mm;
        }
        uint32_t tested = 0;
        const uint32_t left = max_cells == 0u ? 0u : max_cells - job->last_cells;
        const uint32_t next = overlap_cells(geom, pl[d][job->src], pl[1u - d], nq, &job->rel[d],
                                            graph->min_inside_pct, job->cell, left, acc, &tested);
        for (uint32_t k = 0; k < nq; ++k) {
            place_pair_region_t *rg = &job->region[d][job->src][k];
            rg->cells = (uint16_t)acc[k].cells;
            rg->too_wide = (uint16_t)acc[k].too_wide;
            rg->sum_x_mm = acc[k].sum_x_mm;
            rg->sum_y_mm = acc[k].sum_y_mm;
        }
        job->last_cells += tested;
        job->cell = (uint16_t)next;
        if (next >= EXPLORE_GRID_CELLS) {
            job->src++;
            job->cell = 0u;
        }
    }
    *done = true;
    return pair_commit(graph, places);
}

explore_status_t place_graph_update_pair(place_graph_t *graph, const places_t *places,
                                         const polar_geometry_t *geom, const relmap_t *relmap,
                                         uint8_t slot_a, uint8_t slot_b)
{
    if (geom == NULL) {
        return EXPLORE_ERR_ARG;
    }
    explore_status_t st = place_graph_pair_begin(graph, places, relmap, slot_a, slot_b);
    if (st != EXPLORE_OK) {
        return st;
    }
    bool done = false;
    st = place_graph_pair_step(graph, places, geom, 0u, &done);
    EXPLORE_ASSERT(done);
    return st;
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

explore_status_t place_graph_view(place_graph_t *graph, const places_t *places, graph_plan_graph_t *g)
{
    if (graph == NULL || places == NULL || g == NULL) {
        return EXPLORE_ERR_ARG;
    }
    plan_graph(graph, places, g);
    return EXPLORE_OK;
}

explore_status_t place_graph_view_costs(const graph_plan_graph_t *g, const places_t *places,
                                        graph_plan_scratch_t *scratch, place_handle_t start, uint64_t *costs)
{
    if (g == NULL || places == NULL || scratch == NULL || costs == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const place_t *p = NULL;
    explore_status_t st = places_lookup(places, start, &p);
    if (st != EXPLORE_OK) {
        return st;
    }
    return graph_plan_all_costs(scratch, g, start.index, costs);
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
