/*
 * test_place_graph.c — the place graph on hand-built scenes with known answers: the overlap
 * test is sound (every point of a region cell, carried by any relation inside the interval,
 * lands in the other place), complete enough (deep interior cells are found), shrinks as the
 * relation widens; edges both ways with their cost; stale places pruned; Dijkstra over a chain.
 * The looser overlap rule (place_graph_overlap_pct) on hand-built places whose footprints are
 * partly in q; costs to every place and blocked edges (place_graph_costs, place_graph_block_edge)
 * over two and three landmarks.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "place_graph.h"
#include "ref_trig.h"

static polar_geometry_t geom;
static polar_grid_t grid_a, grid_b, grid_c;
static places_t places;
static relmap_t relmap;
static place_graph_t graph;
static graph_plan_scratch_t scratch;

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rng_next(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static bool region_has(const uint8_t *region, uint32_t c)
{
    return ((uint32_t)region[c / 8u] >> (c % 8u) & 1u) != 0u;
}
static long double rng_unit(void) { return (long double)(rng_next() >> 11) / 9007199254740992.0L; }

/* Mark free and visible every cell whose centre lies within radius_mm of (cx, cy). */
static void paint_disc(polar_grid_t *g, int32_t cx, int32_t cy, int32_t radius_mm)
{
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        geom_point_t p;
        assert_int_equal(polar_cell_center(&geom, (uint16_t)c, &p), EXPLORE_OK);
        int64_t dx = (int64_t)p.x_mm - cx;
        int64_t dy = (int64_t)p.y_mm - cy;
        if (dx * dx + dy * dy <= (int64_t)radius_mm * radius_mm) {
            g->occ[c] = POLAR_LOGODDS_MIN;
            g->vis[c] = POLAR_LOGODDS_MAX;
        }
    }
}

static const place_t *only_place(uint8_t slot, place_handle_t *h)
{
    uint32_t n = 0;
    assert_int_equal(places_list(&places, slot, h, 1, &n), EXPLORE_OK);
    assert_int_equal(n, 1);
    const place_t *p = NULL;
    assert_int_equal(places_lookup(&places, *h, &p), EXPLORE_OK);
    return p;
}

/* Landmark A at the origin; B at (3000, 0) in A's frame, turned by 180°: B's (1500, 0) is A's
 * (1500, 0). Place of A: a disc of 900 mm about (1500, 0); place of B: 1300 mm about its
 * (1500, 0). */
static void build_two_landmarks_with(int32_t radius_a_mm, int32_t radius_b_mm)
{
    polar_geometry_def_t gd = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&geom, &gd), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&grid_a), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&grid_b), EXPLORE_OK);
    paint_disc(&grid_a, 1500, 0, radius_a_mm);
    paint_disc(&grid_b, 1500, 0, radius_b_mm);
    assert_int_equal(places_init(&places), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 0, &grid_a, &geom), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 1, &grid_b, &geom), EXPLORE_OK);
    assert_int_equal(place_graph_init(&graph), EXPLORE_OK);
}

static void build_two_landmarks(void)
{
    build_two_landmarks_with(900, 1300);
}

static ipose_t b_in_a(uint32_t half_width_mm, uint32_t half_width_bam)
{
    return ipose_make(interval_around(3000, half_width_mm), interval_around(0, half_width_mm),
                      interval_angle_around(32768, half_width_bam));
}

/* A random point strictly inside cell c (2 mm and 2 BAM from its edges), long double mm. */
static void random_point_in_cell(uint16_t c, long double *x, long double *y)
{
    uint32_t ring = polar_cell_ring(c);
    uint32_t sector = polar_cell_sector(c);
    long double r0 = (long double)geom.edge_mm[ring] + 2.0L;
    long double r1 = (long double)geom.edge_mm[ring + 1] - 2.0L;
    long double r = r0 + (r1 - r0) * rng_unit();
    long double b = (long double)(sector * POLAR_SECTOR_BAM) + 2.0L +
                    (long double)(POLAR_SECTOR_BAM - 4) * rng_unit();
    long double s, co;
    ref_sincos_bam(b, &s, &co);
    *x = r * co;
    *y = r * s;
}

static void test_overlap_is_sound_for_every_relation_in_the_box(void **state)
{
    (void)state;
    /* q smaller than p, so that the region is a proper part of p and its edge is tested */
    build_two_landmarks_with(1300, 800);
    place_handle_t ha, hb;
    const place_t *p = only_place(0, &ha);
    const place_t *q = only_place(1, &hb);
    const uint32_t half_mm = 60, half_bam = 150; /* ±6 cm, ±0.8° */
    ipose_t a_from_b = b_in_a(half_mm, half_bam);
    ipose_t b_from_a = ipose_invert(a_from_b);
    uint8_t region[PLACES_CELL_BYTES];
    place_overlap_t ov;
    assert_int_equal(place_graph_overlap(&geom, p, q, &b_from_a, region, &ov), EXPLORE_OK);
    assert_true(ov.region_cells > 0);
    assert_true(ov.region_cells <= p->cell_count);
    /* Soundness: sample true relations in the box and points in region cells. */
    uint32_t samples = 0;
    for (uint32_t trial = 0; trial < 20000; ++trial) {
        uint16_t c;
        do {
            c = (uint16_t)(rng_next() % EXPLORE_GRID_CELLS);
        } while (!region_has(region, c));
        long double x, y;
        random_point_in_cell(c, &x, &y);
        long double tx = 3000.0L + ((long double)half_mm * (2.0L * rng_unit() - 1.0L));
        long double ty = (long double)half_mm * (2.0L * rng_unit() - 1.0L);
        long double th = 32768.0L + (long double)half_bam * (2.0L * rng_unit() - 1.0L);
        long double s, co;
        ref_sincos_bam(th, &s, &co);
        /* point in A's frame → B's frame: p_B = R(-θ)(p_A - t) */
        long double dx = x - tx, dy = y - ty;
        long double xb = co * dx + s * dy;
        long double yb = -s * dx + co * dy;
        geom_point_t pb = {(int32_t)(xb >= 0 ? xb + 0.5L : xb - 0.5L),
                           (int32_t)(yb >= 0 ? yb + 0.5L : yb - 0.5L)};
        uint16_t cb;
        assert_int_equal(polar_point_to_cell(&geom, pb, &cb), EXPLORE_OK);
        if (!place_has_cell(q, cb)) {
            fail_msg("region cell %u maps to cell %u outside place q", c, cb);
        }
        samples++;
    }
    printf("place_graph_overlap: %u cells of %u in region, %u sampled points all inside q\n",
           ov.region_cells, p->cell_count, samples);
    assert_true(ov.region_cells < p->cell_count);
    /* Completeness on the deep interior: a cell whose centre lies within 300 mm of (1500, 0)
     * is far inside q (radius 800) and must be found with this narrow relation. */
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        geom_point_t ctr;
        assert_int_equal(polar_cell_center(&geom, (uint16_t)c, &ctr), EXPLORE_OK);
        int64_t dx = (int64_t)ctr.x_mm - 1500, dy = ctr.y_mm;
        if (place_has_cell(p, (uint16_t)c) && dx * dx + dy * dy <= 300 * 300) {
            assert_true(region_has(region, c));
        }
    }
}

static void test_wider_relation_shrinks_the_region(void **state)
{
    (void)state;
    build_two_landmarks();
    place_handle_t ha, hb;
    const place_t *p = only_place(0, &ha);
    const place_t *q = only_place(1, &hb);
    uint32_t last = UINT32_MAX;
    uint8_t prev[PLACES_CELL_BYTES];
    for (uint32_t k = 0; k < 6; ++k) {
        ipose_t b_from_a = ipose_invert(b_in_a(20u + 80u * k, 50u + 200u * k));
        uint8_t region[PLACES_CELL_BYTES];
        place_overlap_t ov;
        assert_int_equal(place_graph_overlap(&geom, p, q, &b_from_a, region, &ov), EXPLORE_OK);
        assert_true(ov.region_cells <= last);
        if (k > 0) {
            for (uint32_t b = 0; b < PLACES_CELL_BYTES; ++b) {
                assert_int_equal(region[b] & (uint8_t)~prev[b], 0); /* a subset of the narrower one */
            }
        }
        memcpy(prev, region, sizeof prev);
        last = ov.region_cells;
    }
    assert_true(last < p->cell_count);
    /* A relation that misplaces B by 5 m leaves no overlap at all. */
    ipose_t far = ipose_invert(ipose_make(interval_around(8000, 10), interval_around(0, 10),
                                          interval_angle_around(32768, 10)));
    place_overlap_t ov;
    assert_int_equal(place_graph_overlap(&geom, p, q, &far, NULL, &ov), EXPLORE_OK);
    assert_int_equal(ov.region_cells, 0);
}

/* Feed relmap one exact joint sighting: robot at A's (1500, 0) heading 0, i.e. B's (1500, 0)
 * heading 180°, with small bounds. */
static void relate(uint8_t sa, uint8_t sb, int32_t ra_mm, int32_t rb_mm)
{
    ipose_t in_a, in_b;
    assert_int_equal(relmap_robot_in_landmark(ra_mm, 10, 0, 20, 0, 20, &in_a), EXPLORE_OK);
    assert_int_equal(relmap_robot_in_landmark(rb_mm, 10, 0, 20, -32768, 20, &in_b), EXPLORE_OK);
    explore_status_t st = relmap_observe_pair(&relmap, sa, &in_a, sb, &in_b);
    assert_true(st == EXPLORE_OK);
}

static void test_update_pair_makes_edges_both_ways_with_their_cost(void **state)
{
    (void)state;
    build_two_landmarks();
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_ERR_EMPTY);
    assert_int_equal(graph.count, 0);
    relate(0, 1, 1500, 1500);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(graph.count, 2);
    uint32_t seen = 0;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph.edge[k];
        if (!e->used) {
            continue;
        }
        seen |= 1u << e->from_landmark;
        assert_int_not_equal(e->from_landmark, e->to_landmark);
        const place_t *p = NULL;
        assert_int_equal(places_lookup(&places, e->from, &p), EXPLORE_OK);
        int64_t dx = e->region_centroid.x_mm - p->centroid.x_mm;
        int64_t dy = e->region_centroid.y_mm - p->centroid.y_mm;
        assert_true(e->cost_mm >= PLACE_GRAPH_HANDOVER_MM + imath_isqrt64((uint64_t)(dx * dx + dy * dy)));
        assert_true(e->region_cells > 0);
    }
    assert_int_equal(seen, 3u); /* one edge from each landmark */
    /* Rebuilding replaces, never duplicates. */
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 1, 0), EXPLORE_OK);
    assert_int_equal(graph.count, 2);
}

static void test_recomputed_places_make_edges_stale(void **state)
{
    (void)state;
    build_two_landmarks();
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 1500, 1500);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    place_edge_handle_t h = {0, graph.edge[0].generation};
    const place_edge_t *e = NULL;
    assert_int_equal(place_graph_lookup(&graph, h, &e), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 0, &grid_a, &geom), EXPLORE_OK);
    assert_int_equal(place_graph_prune(&graph, &places), 2);
    assert_int_equal(graph.count, 0);
    assert_int_equal(graph.counters.edges_pruned, 2);
    assert_int_equal(place_graph_lookup(&graph, h, &e), EXPLORE_ERR_STALE);
}

static void test_plan_follows_the_chain_of_places(void **state)
{
    (void)state;
    /* A, B as before; C at (6000, 0) in A's frame, facing like A: its place a disc about its
     * (-1500, 0), which is B's (-1500, 0) too. */
    build_two_landmarks();
    /* B's place: one band along its x axis through the landmark, so it joins both sides. */
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        geom_point_t p;
        assert_int_equal(polar_cell_center(&geom, (uint16_t)c, &p), EXPLORE_OK);
        if (p.x_mm >= -2800 && p.x_mm <= 2800 && p.y_mm >= -1000 && p.y_mm <= 1000) {
            grid_b.occ[c] = POLAR_LOGODDS_MIN;
            grid_b.vis[c] = POLAR_LOGODDS_MAX;
        }
    }
    assert_int_equal(polar_grid_init(&grid_c), EXPLORE_OK);
    paint_disc(&grid_c, -1500, 0, 900);
    assert_int_equal(places_recompute(&places, 1, &grid_b, &geom), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 2, &grid_c, &geom), EXPLORE_OK);
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 1500, 1500);
    /* The robot at A's (4500, 0), heading 0: B's (-1500, 0) heading 180°, C's (-1500, 0) heading 0. */
    ipose_t in_b, in_c;
    assert_int_equal(relmap_robot_in_landmark(1500, 10, -32768, 20, -32768, 20, &in_b), EXPLORE_OK);
    assert_int_equal(relmap_robot_in_landmark(1500, 10, -32768, 20, 0, 20, &in_c), EXPLORE_OK);
    assert_int_equal(relmap_observe_pair(&relmap, 1, &in_b, 2, &in_c), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 1, 2), EXPLORE_OK);
    /* A and C are related only through B; their places do not meet (no edge, no error). */
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 2), EXPLORE_OK);
    place_handle_t ha, hc;
    (void)only_place(0, &ha);
    (void)only_place(2, &hc);
    graph_plan_path_t path;
    place_edge_handle_t steps[EXPLORE_MAX_PLAN_STEPS];
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hc, &path, steps), EXPLORE_OK);
    assert_true(path.count >= 3);
    assert_int_equal(path.node[0], ha.index);
    assert_int_equal(path.node[path.count - 1], hc.index);
    const place_t *mid = NULL;
    assert_int_equal(places_lookup(&places, (place_handle_t){path.node[1],
                                   places.place[path.node[1]].generation}, &mid), EXPLORE_OK);
    assert_int_equal(mid->landmark, 1); /* through B */
    for (uint32_t k = 0; k + 1 < path.count; ++k) {
        const place_edge_t *e = NULL;
        assert_int_equal(place_graph_lookup(&graph, steps[k], &e), EXPLORE_OK);
        assert_int_equal(e->from.index, path.node[k]);
        assert_int_equal(e->to.index, path.node[k + 1]);
    }
    /* A stale start handle is refused. */
    assert_int_equal(places_recompute(&places, 0, &grid_a, &geom), EXPLORE_OK);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hc, &path, steps), EXPLORE_ERR_STALE);
}

/* ---- the looser overlap rule ------------------------------------------------------------ */

static void place_set_cell(place_t *pl, uint16_t c)
{
    if (!place_has_cell(pl, c)) {
        pl->cells[c / 8u] = (uint8_t)(pl->cells[c / 8u] | (1u << (c % 8u)));
        pl->cell_count++;
    }
}

/* An empty hand-built place of landmark `landmark` (centroid unused by the overlap test). */
static void place_clear(place_t *pl, uint8_t landmark)
{
    memset(pl, 0, sizeof *pl);
    pl->landmark = landmark;
}

/* The cells of c's footprint under rel (polar_box_cells(ipose_transform(rel, polar_cell_box(c))),
 * the definition of place_graph.h) into list; returns how many. The cell holding the footprint's
 * centre comes first, the others follow in ring-then-sector order, so that every non-empty
 * prefix of the list holds the centre's cell (the subsets below are then judged by the count
 * alone, whether or not the rule also asks for the centre's cell). The footprint must lie inside
 * the grid (its farthest point short of the outer radius). */
static uint32_t footprint_cells(uint16_t c, const ipose_t *rel, uint16_t *list, uint32_t max)
{
    ivec2_t box;
    assert_int_equal(polar_cell_box(&geom, c, &box), EXPLORE_OK);
    const ivec2_t f = ipose_transform(*rel, box);
    assert_true(geom_box_range(f).hi < polar_outer_radius_mm(&geom));
    polar_cell_range_t rg;
    assert_int_equal(polar_box_cells(&geom, f, &rg), EXPLORE_OK);
    const geom_point_t mid = {interval_mid(f.x), interval_mid(f.y)};
    uint16_t centre_cell;
    assert_int_equal(polar_point_to_cell(&geom, mid, &centre_cell), EXPLORE_OK);
    assert_true(polar_cell_range_contains(&rg, centre_cell));
    assert_true(max >= 1);
    uint32_t n = 0;
    list[n++] = centre_cell;
    for (uint32_t ring = rg.ring_lo; ring <= rg.ring_hi; ++ring) {
        for (uint32_t k = 0; k < rg.sector_count; ++k) {
            const uint16_t cell = polar_cell_make(ring, (rg.sector_first + k) % EXPLORE_GRID_SECTORS);
            if (cell != centre_cell) {
                assert_true(n < max);
                list[n++] = cell;
            }
        }
    }
    return n;
}

static void assert_same_overlap(const uint8_t *ra, const place_overlap_t *a, const uint8_t *rb,
                                const place_overlap_t *b)
{
    assert_memory_equal(ra, rb, PLACES_CELL_BYTES);
    assert_int_equal(a->region_cells, b->region_cells);
    assert_int_equal(a->too_wide, b->too_wide);
    assert_int_equal(a->region_centroid.x_mm, b->region_centroid.x_mm);
    assert_int_equal(a->region_centroid.y_mm, b->region_centroid.y_mm);
}

/* One cell of p whose footprint in q's grid spans n cells; q holds m of them (the centre's cell
 * and then the next m - 1 cells forwards or backwards in ring-sector order, plus a cell far
 * outside the footprint, which must not count). With the centre's cell in q, the cell is in the
 * region exactly when 100·m >= pct·n, for every pct of 50..100; at 100 that is
 * place_graph_overlap's all-or-nothing rule. Without the centre's cell it is never in. */
static void test_overlap_pct_counts_the_footprint_cells_in_q(void **state)
{
    (void)state;
    polar_geometry_def_t gd = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&geom, &gd), EXPLORE_OK);
    /* B at A's (3000, 0) turned by 180°, known to ±60 mm, ±1°: A's cells near (1500, 0) land
     * near B's (1500, 0), each footprint spanning a few rings and sectors of B's grid. */
    const ipose_t b_from_a = ipose_invert(b_in_a(60, 180));
    static place_t p, q;
    uint16_t cells_p[2];
    geom_point_t at = {1500, 200};
    assert_int_equal(polar_point_to_cell(&geom, at, &cells_p[0]), EXPLORE_OK);
    at.y_mm = -600;
    assert_int_equal(polar_point_to_cell(&geom, at, &cells_p[1]), EXPLORE_OK);
    uint16_t fp[2][PLACE_GRAPH_MAX_FOOTPRINT_CELLS];
    uint32_t n[2];
    for (int i = 0; i < 2; ++i) {
        n[i] = footprint_cells(cells_p[i], &b_from_a, fp[i], PLACE_GRAPH_MAX_FOOTPRINT_CELLS);
        assert_true(n[i] >= 4); /* a footprint worth splitting */
    }
    for (uint32_t a = 0; a < n[0]; ++a) { /* the two footprints are disjoint */
        for (uint32_t b = 0; b < n[1]; ++b) {
            assert_int_not_equal(fp[0][a], fp[1][b]);
        }
    }
    printf("place_graph_overlap_pct: footprints of %u and %u cells\n", n[0], n[1]);
    const uint16_t far_cell = polar_cell_make(2, 20); /* in q, far from both footprints */
    for (uint32_t a = 0; a < n[0]; ++a) {
        assert_int_not_equal(fp[0][a], far_cell);
    }
    geom_point_t centre0;
    assert_int_equal(polar_cell_center(&geom, cells_p[0], &centre0), EXPLORE_OK);

    /* p = the first cell alone. */
    place_clear(&p, 0);
    place_set_cell(&p, cells_p[0]);
    const uint32_t n0 = n[0];
    uint32_t checked = 0;
    for (int from_end = 0; from_end < 2; ++from_end) {
        for (uint32_t m = 0; m <= n0; ++m) {
            place_clear(&q, 1);
            place_set_cell(&q, far_cell);
            for (uint32_t k = 0; k < m; ++k) {
                place_set_cell(&q, fp[0][(from_end && k > 0u) ? n0 - k : k]);
            }
            uint8_t region_all[PLACES_CELL_BYTES];
            place_overlap_t ov_all;
            assert_int_equal(place_graph_overlap(&geom, &p, &q, &b_from_a, region_all, &ov_all), EXPLORE_OK);
            assert_int_equal(ov_all.region_cells, m == n0 ? 1 : 0);
            for (uint32_t pct = PLACE_GRAPH_MIN_INSIDE_PCT; pct <= 100u; ++pct) {
                uint8_t region[PLACES_CELL_BYTES];
                memset(region, 0xEE, sizeof region);
                place_overlap_t ov;
                memset(&ov, 0xEE, sizeof ov);
                assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, pct, region, &ov),
                                 EXPLORE_OK);
                const bool in = 100u * m >= pct * n0;
                if (ov.region_cells != (in ? 1 : 0)) {
                    fail_msg("%u of %u footprint cells in q at %u%%: region_cells %u, expected %u",
                             m, n0, pct, ov.region_cells, in ? 1u : 0u);
                }
                assert_int_equal(ov.too_wide, 0);
                for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
                    assert_int_equal(region_has(region, c), in && c == cells_p[0]);
                }
                if (in) {
                    assert_int_equal(ov.region_centroid.x_mm, centre0.x_mm);
                    assert_int_equal(ov.region_centroid.y_mm, centre0.y_mm);
                }
                if (pct == 100u) {
                    assert_same_overlap(region_all, &ov_all, region, &ov);
                }
                /* NULL region: the same counts. */
                place_overlap_t ov_null;
                assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, pct, NULL, &ov_null),
                                 EXPLORE_OK);
                assert_int_equal(ov_null.region_cells, ov.region_cells);
                checked++;
            }
            /* The two cases the rule is made of, spelt out. */
            place_overlap_t ov;
            assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, 100, NULL, &ov), EXPLORE_OK);
            assert_int_equal(ov.region_cells, m == n0 ? 1 : 0); /* all of it, or not in */
            assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, 50, NULL, &ov), EXPLORE_OK);
            assert_int_equal(ov.region_cells, 2u * m >= n0 ? 1 : 0); /* at least half */
        }
    }
    assert_int_equal(checked, 2u * (n0 + 1u) * (101u - PLACE_GRAPH_MIN_INSIDE_PCT));
    /* Every footprint cell but the centre's in q: n - 1 of n is enough by count for the lower
     * percentages, but the looser rule also wants the centre's cell in q, and 100 wants all. */
    place_clear(&q, 1);
    for (uint32_t k = 1; k < n0; ++k) {
        place_set_cell(&q, fp[0][k]);
    }
    assert_true(100u * (n0 - 1u) >= PLACE_GRAPH_MIN_INSIDE_PCT * n0); /* the count alone would do */
    for (uint32_t pct = PLACE_GRAPH_MIN_INSIDE_PCT; pct <= 100u; ++pct) {
        place_overlap_t ov;
        assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, pct, NULL, &ov), EXPLORE_OK);
        assert_int_equal(ov.region_cells, 0);
    }
    /* With the centre's cell added back: in at every percentage. */
    place_set_cell(&q, fp[0][0]);
    for (uint32_t pct = PLACE_GRAPH_MIN_INSIDE_PCT; pct <= 100u; ++pct) {
        place_overlap_t ov;
        assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, pct, NULL, &ov), EXPLORE_OK);
        assert_int_equal(ov.region_cells, 1);
    }

    /* p = both cells; q = all of the first footprint, half (rounded up, the centre's cell among
     * them) of the second: at 100 the region is the first cell, at 50 both, the centroid their
     * centres' mean. */
    place_set_cell(&p, cells_p[1]);
    place_clear(&q, 1);
    for (uint32_t k = 0; k < n[0]; ++k) {
        place_set_cell(&q, fp[0][k]);
    }
    const uint32_t half1 = (n[1] + 1u) / 2u;
    for (uint32_t k = 0; k < half1; ++k) {
        place_set_cell(&q, fp[1][k]);
    }
    geom_point_t centre1;
    assert_int_equal(polar_cell_center(&geom, cells_p[1], &centre1), EXPLORE_OK);
    uint8_t region[PLACES_CELL_BYTES];
    place_overlap_t ov;
    assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, 100, region, &ov), EXPLORE_OK);
    assert_int_equal(ov.region_cells, 1);
    assert_true(region_has(region, cells_p[0]));
    assert_false(region_has(region, cells_p[1]));
    assert_int_equal(ov.region_centroid.x_mm, centre0.x_mm);
    assert_int_equal(ov.region_centroid.y_mm, centre0.y_mm);
    assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, 50, region, &ov), EXPLORE_OK);
    assert_int_equal(ov.region_cells, 2);
    assert_true(region_has(region, cells_p[0]));
    assert_true(region_has(region, cells_p[1]));
    const int64_t sx = (int64_t)centre0.x_mm + centre1.x_mm;
    const int64_t sy = (int64_t)centre0.y_mm + centre1.y_mm;
    const int64_t ex = 2 * (int64_t)ov.region_centroid.x_mm - sx; /* the mean, rounded */
    const int64_t ey = 2 * (int64_t)ov.region_centroid.y_mm - sy;
    assert_true(ex >= -1 && ex <= 1);
    assert_true(ey >= -1 && ey <= 1);
    /* A percentage between the second cell's share and 100: only the first again. */
    const uint32_t share1 = (100u * half1) / n[1]; /* floor: at or below the true share */
    if (share1 + 1u <= 100u && 100u * half1 < (share1 + 1u) * n[1]) {
        assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, share1 + 1u, region, &ov),
                         EXPLORE_OK);
        assert_int_equal(ov.region_cells, 1);
        assert_false(region_has(region, cells_p[1]));
    }

    /* Percentages out of range, and NULLs. */
    static const uint32_t bad_pct[] = {0, 1, 49, 101, 200, UINT32_MAX};
    for (size_t i = 0; i < sizeof bad_pct / sizeof bad_pct[0]; ++i) {
        assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, bad_pct[i], region, &ov),
                         EXPLORE_ERR_ARG);
    }
    assert_int_equal(PLACE_GRAPH_MIN_INSIDE_PCT, 50);
    assert_int_equal(place_graph_overlap_pct(NULL, &p, &q, &b_from_a, 75, region, &ov), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_overlap_pct(&geom, NULL, &q, &b_from_a, 75, region, &ov), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_overlap_pct(&geom, &p, NULL, &b_from_a, 75, region, &ov), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_overlap_pct(&geom, &p, &q, &b_from_a, 75, region, NULL), EXPLORE_ERR_ARG);
}

/* On painted scenes: place_graph_overlap is place_graph_overlap_pct at 100, and a lower
 * percentage only ever adds cells (a cell with pct1 percent inside has every pct2 < pct1). */
static void test_overlap_pct_100_is_overlap_and_lower_only_adds(void **state)
{
    (void)state;
    static const int32_t radii[][2] = {{900, 1300}, {1300, 800}, {1000, 1000}};
    uint32_t grew = 0;
    for (size_t s = 0; s < sizeof radii / sizeof radii[0]; ++s) {
        build_two_landmarks_with(radii[s][0], radii[s][1]);
        place_handle_t ha, hb;
        const place_t *pa = only_place(0, &ha);
        const place_t *pb = only_place(1, &hb);
        for (uint32_t k = 0; k < 4; ++k) {
            const ipose_t a_from_b = b_in_a(20u + 100u * k, 50u + 250u * k);
            const ipose_t b_from_a = ipose_invert(a_from_b);
            for (int dir = 0; dir < 2; ++dir) {
                const place_t *p = dir == 0 ? pa : pb;
                const place_t *q = dir == 0 ? pb : pa;
                const ipose_t *rel = dir == 0 ? &b_from_a : &a_from_b;
                uint8_t r_all[PLACES_CELL_BYTES], r_pct[PLACES_CELL_BYTES], prev[PLACES_CELL_BYTES];
                place_overlap_t o_all, o_pct;
                assert_int_equal(place_graph_overlap(&geom, p, q, rel, r_all, &o_all), EXPLORE_OK);
                assert_int_equal(place_graph_overlap_pct(&geom, p, q, rel, 100, r_pct, &o_pct), EXPLORE_OK);
                assert_same_overlap(r_all, &o_all, r_pct, &o_pct);
                memcpy(prev, r_pct, sizeof prev);
                uint16_t prev_cells = o_pct.region_cells;
                for (uint32_t pct = 95; pct >= PLACE_GRAPH_MIN_INSIDE_PCT; pct -= 5u) {
                    assert_int_equal(place_graph_overlap_pct(&geom, p, q, rel, pct, r_pct, &o_pct), EXPLORE_OK);
                    assert_true(o_pct.region_cells >= prev_cells);
                    for (uint32_t b = 0; b < PLACES_CELL_BYTES; ++b) {
                        assert_int_equal(prev[b] & (uint8_t)~r_pct[b], 0); /* a superset */
                        assert_int_equal(r_pct[b] & (uint8_t)~p->cells[b], 0); /* within p */
                    }
                    memcpy(prev, r_pct, sizeof prev);
                    prev_cells = o_pct.region_cells;
                }
                grew += prev_cells > o_all.region_cells;
            }
        }
    }
    assert_true(grew > 0); /* the looser rule did find more somewhere */
}

/* place_graph_init sets the rule to 100; place_graph_update_pair builds its regions with the
 * graph's rule. */
static void test_graph_rule_starts_at_100_and_is_used(void **state)
{
    (void)state;
    static place_graph_t fresh;
    memset(&fresh, 0xA7, sizeof fresh);
    assert_int_equal(place_graph_init(&fresh), EXPLORE_OK);
    assert_int_equal(fresh.min_inside_pct, 100);
    assert_int_equal(fresh.count, 0);
    assert_int_equal(fresh.counters.edges_blocked, 0);
    assert_int_equal(place_graph_init(NULL), EXPLORE_ERR_ARG);

    build_two_landmarks();
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 1500, 1500);
    ipose_t b_from_a;
    assert_int_equal(relmap_find(&relmap, 1, 0, &b_from_a), EXPLORE_OK);
    place_handle_t ha, hb;
    const place_t *pa = only_place(0, &ha);
    const place_t *pb = only_place(1, &hb);
    static const uint8_t rules[] = {100, 50};
    uint16_t cells_at[2] = {0, 0};
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; ++i) {
        assert_int_equal(place_graph_init(&graph), EXPLORE_OK);
        graph.min_inside_pct = rules[i];
        assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
        uint8_t region[PLACES_CELL_BYTES];
        place_overlap_t ov;
        assert_int_equal(place_graph_overlap_pct(&geom, pa, pb, &b_from_a, rules[i], region, &ov), EXPLORE_OK);
        bool found = false;
        for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
            const place_edge_t *e = &graph.edge[k];
            if (e->used && e->from_landmark == 0) {
                assert_false(found);
                found = true;
                assert_int_equal(e->region_cells, ov.region_cells);
                assert_memory_equal(e->region, region, PLACES_CELL_BYTES);
                cells_at[i] = e->region_cells;
            }
        }
        assert_true(found);
    }
    assert_true(cells_at[1] > cells_at[0]); /* the rules differ on this scene */
}

/* ---- costs and blocked edges ------------------------------------------------------------ */

/* The handle of the live edge from place `from` to place `to` (exactly one). */
static place_edge_handle_t edge_between(place_handle_t from, place_handle_t to)
{
    place_edge_handle_t h = {EXPLORE_MAX_EDGES, 0};
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &graph.edge[k];
        if (e->used && e->from.index == from.index && e->from.generation == from.generation &&
            e->to.index == to.index && e->to.generation == to.generation) {
            assert_int_equal(h.index, EXPLORE_MAX_EDGES);
            h.index = (uint16_t)k;
            h.generation = e->generation;
        }
    }
    assert_int_not_equal(h.index, EXPLORE_MAX_EDGES);
    return h;
}

static uint32_t edge_cost(place_edge_handle_t h)
{
    const place_edge_t *e = NULL;
    assert_int_equal(place_graph_lookup(&graph, h, &e), EXPLORE_OK);
    return e->cost_mm;
}

/* costs[] from `start`: filled for every slot (a sentinel is overwritten). */
static void costs_from(place_handle_t start, uint64_t *costs)
{
    for (uint32_t i = 0; i < EXPLORE_MAX_PLACES; ++i) {
        costs[i] = 0x5A5A5A5Au;
    }
    assert_int_equal(place_graph_costs(&graph, &places, &scratch, start, costs), EXPLORE_OK);
}

/* Every place other than those listed is unreachable (the unused pool slots among them). */
static void assert_only_reached(const uint64_t *costs, const place_handle_t *reached, uint32_t n)
{
    for (uint32_t i = 0; i < EXPLORE_MAX_PLACES; ++i) {
        bool listed = false;
        for (uint32_t k = 0; k < n; ++k) {
            listed = listed || reached[k].index == i;
        }
        if (listed) {
            assert_true(costs[i] != GRAPH_PLAN_UNREACHABLE);
        } else {
            assert_true(costs[i] == GRAPH_PLAN_UNREACHABLE);
        }
    }
}

/* Two landmarks, one place each, an edge each way: the costs are the edges', the plan's cost the
 * same; blocking A→B makes B unreachable from A in both, leaves B→A; rebuilding the pair brings
 * a fresh, unblocked edge back and the old handle goes stale. */
static void test_costs_and_a_blocked_edge(void **state)
{
    (void)state;
    build_two_landmarks();
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 1500, 1500);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(graph.count, 2);
    place_handle_t ha, hb;
    (void)only_place(0, &ha);
    (void)only_place(1, &hb);
    const place_edge_handle_t ab = edge_between(ha, hb);
    const place_edge_handle_t ba = edge_between(hb, ha);
    const uint32_t cost_ab = edge_cost(ab);
    const uint32_t cost_ba = edge_cost(ba);

    uint64_t costs[EXPLORE_MAX_PLACES];
    const place_handle_t both[2] = {ha, hb};
    costs_from(ha, costs);
    assert_true(costs[ha.index] == 0);
    assert_true(costs[hb.index] == cost_ab);
    assert_only_reached(costs, both, 2);
    graph_plan_path_t path;
    place_edge_handle_t steps[EXPLORE_MAX_PLAN_STEPS];
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_OK);
    assert_true(path.cost == costs[hb.index]);
    assert_int_equal(path.count, 2);
    assert_int_equal(steps[0].index, ab.index);
    assert_int_equal(steps[0].generation, ab.generation);
    costs_from(hb, costs);
    assert_true(costs[hb.index] == 0);
    assert_true(costs[ha.index] == cost_ba);

    /* Block A→B. */
    assert_int_equal(graph.counters.edges_blocked, 0);
    assert_int_equal(place_graph_block_edge(&graph, ab), EXPLORE_OK);
    assert_int_equal(graph.counters.edges_blocked, 1);
    assert_int_equal(place_graph_block_edge(&graph, ab), EXPLORE_OK); /* again: counted once */
    assert_int_equal(graph.counters.edges_blocked, 1);
    const place_edge_t *e = NULL;
    assert_int_equal(place_graph_lookup(&graph, ab, &e), EXPLORE_OK); /* still an edge */
    assert_int_equal(e->blocked, 1);
    assert_int_equal(graph.count, 2);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_ERR_EMPTY);
    costs_from(ha, costs);
    assert_true(costs[ha.index] == 0);
    assert_true(costs[hb.index] == GRAPH_PLAN_UNREACHABLE);
    assert_only_reached(costs, both, 1);
    /* The other direction is not blocked. */
    costs_from(hb, costs);
    assert_true(costs[ha.index] == cost_ba);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, hb, ha, &path, steps), EXPLORE_OK);
    assert_true(path.cost == cost_ba);
    /* Start == goal is still the one-node path of cost 0. */
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, ha, &path, steps), EXPLORE_OK);
    assert_true(path.cost == 0);

    /* Rebuilding the pair: the old handles are stale, the new A→B edge is not blocked. */
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(graph.count, 2);
    assert_int_equal(place_graph_lookup(&graph, ab, &e), EXPLORE_ERR_STALE);
    assert_int_equal(place_graph_lookup(&graph, ba, &e), EXPLORE_ERR_STALE);
    assert_int_equal(place_graph_block_edge(&graph, ab), EXPLORE_ERR_STALE);
    assert_int_equal(place_graph_block_edge(&graph, ba), EXPLORE_ERR_STALE);
    assert_int_equal(graph.counters.edges_blocked, 1); /* never reset but by init; stale not counted */
    const place_edge_handle_t ab2 = edge_between(ha, hb);
    assert_int_equal(place_graph_lookup(&graph, ab2, &e), EXPLORE_OK);
    assert_int_equal(e->blocked, 0);
    assert_int_equal(e->cost_mm, cost_ab); /* same data, same edge */
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        assert_int_equal(graph.edge[k].blocked != 0 && graph.edge[k].used != 0, 0);
    }
    costs_from(ha, costs);
    assert_true(costs[hb.index] == cost_ab);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_OK);
    assert_true(path.cost == cost_ab);
    assert_int_equal(steps[0].index, ab2.index);
    assert_int_equal(steps[0].generation, ab2.generation);

    /* Handles of an empty slot, out of range; NULLs. */
    place_edge_handle_t empty = {EXPLORE_MAX_EDGES - 1, graph.edge[EXPLORE_MAX_EDGES - 1].generation};
    assert_int_equal(graph.edge[EXPLORE_MAX_EDGES - 1].used, 0);
    assert_int_equal(place_graph_block_edge(&graph, empty), EXPLORE_ERR_STALE);
    place_edge_handle_t out_of_range = {EXPLORE_MAX_EDGES, 0};
    assert_int_equal(place_graph_block_edge(&graph, out_of_range), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_block_edge(NULL, ab2), EXPLORE_ERR_ARG);
    assert_int_equal(graph.counters.edges_blocked, 1);
    assert_int_equal(place_graph_costs(NULL, &places, &scratch, ha, costs), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_costs(&graph, NULL, &scratch, ha, costs), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_costs(&graph, &places, NULL, ha, costs), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_costs(&graph, &places, &scratch, ha, NULL), EXPLORE_ERR_ARG);
    /* A stale start. */
    assert_int_equal(places_recompute(&places, 0, &grid_a, &geom), EXPLORE_OK);
    assert_int_equal(place_graph_costs(&graph, &places, &scratch, ha, costs), EXPLORE_ERR_STALE);
    /* The edges of the replaced place are skipped from the new one (not pruned yet). */
    place_handle_t ha2;
    (void)only_place(0, &ha2);
    costs_from(ha2, costs);
    assert_true(costs[ha2.index] == 0);
    assert_only_reached(costs, &ha2, 1);
}

/* Three landmarks whose places all meet about A's (1500, 0): A→B directly, or A→C→B. Blocking
 * the cheaper route makes the plan and the costs take the other; blocking both leaves B
 * unreachable; rebuilding one pair unblocks that pair's edges only. */
static void test_blocking_the_cheaper_route_takes_the_other(void **state)
{
    (void)state;
    build_two_landmarks();
    /* C at A's (1500, 3000), its x axis along A's -y: A's (1500, 0) is C's (3000, 0). */
    assert_int_equal(polar_grid_init(&grid_c), EXPLORE_OK);
    paint_disc(&grid_c, 3000, 0, 1100);
    assert_int_equal(places_recompute(&places, 2, &grid_c, &geom), EXPLORE_OK);
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 1500, 1500);
    /* The robot at A's (1500, 0) heading 0: B's (1500, 0) heading 180°, C's (3000, 0) heading 90°. */
    ipose_t in_a, in_b, in_c;
    assert_int_equal(relmap_robot_in_landmark(1500, 10, 0, 20, 0, 20, &in_a), EXPLORE_OK);
    assert_int_equal(relmap_robot_in_landmark(1500, 10, 0, 20, -32768, 20, &in_b), EXPLORE_OK);
    assert_int_equal(relmap_robot_in_landmark(3000, 10, 0, 20, 16384, 20, &in_c), EXPLORE_OK);
    assert_int_equal(relmap_observe_pair(&relmap, 0, &in_a, 2, &in_c), EXPLORE_OK);
    assert_int_equal(relmap_observe_pair(&relmap, 1, &in_b, 2, &in_c), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 2), EXPLORE_OK);
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 1, 2), EXPLORE_OK);
    assert_int_equal(graph.count, 6); /* every pair, both ways */
    place_handle_t ha, hb, hc;
    (void)only_place(0, &ha);
    (void)only_place(1, &hb);
    (void)only_place(2, &hc);
    const place_edge_handle_t ab = edge_between(ha, hb);
    const place_edge_handle_t ac = edge_between(ha, hc);
    const place_edge_handle_t cb = edge_between(hc, hb);
    const uint64_t direct = edge_cost(ab);
    const uint64_t via_c = (uint64_t)edge_cost(ac) + edge_cost(cb);
    printf("routes A->B: direct %lu mm, via C %lu mm\n", (unsigned long)direct, (unsigned long)via_c);
    assert_true(direct != via_c);
    const bool direct_cheaper = direct < via_c;
    const uint64_t cheap = direct_cheaper ? direct : via_c;
    const uint64_t dear = direct_cheaper ? via_c : direct;

    uint64_t costs[EXPLORE_MAX_PLACES];
    const place_handle_t all[3] = {ha, hb, hc};
    graph_plan_path_t path;
    place_edge_handle_t steps[EXPLORE_MAX_PLAN_STEPS];
    costs_from(ha, costs);
    assert_true(costs[hb.index] == cheap);
    assert_true(costs[ha.index] == 0);
    assert_only_reached(costs, all, 3);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_OK);
    assert_true(path.cost == cheap);
    assert_int_equal(path.count, direct_cheaper ? 2 : 3);
    /* costs[] agrees with the plan to every place. */
    for (uint32_t k = 0; k < 3; ++k) {
        graph_plan_path_t pk;
        assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, all[k], &pk, NULL), EXPLORE_OK);
        assert_true(pk.cost == costs[all[k].index]);
    }

    /* Block the first edge of the cheaper route. */
    const place_edge_handle_t first = direct_cheaper ? ab : ac;
    assert_int_equal(place_graph_block_edge(&graph, first), EXPLORE_OK);
    assert_int_equal(graph.counters.edges_blocked, 1);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_OK);
    assert_true(path.cost == dear);
    costs_from(ha, costs);
    assert_true(costs[hb.index] == dear);
    if (direct_cheaper) {
        assert_int_equal(path.count, 3);
        assert_int_equal(path.node[1], hc.index);
        assert_int_equal(steps[0].index, ac.index);
        assert_int_equal(steps[1].index, cb.index);
    } else {
        assert_int_equal(path.count, 2);
        assert_int_equal(steps[0].index, ab.index);
    }
    for (uint32_t k = 0; k + 1u < path.count; ++k) {
        assert_int_not_equal(steps[k].index, first.index); /* never the blocked edge */
    }

    /* Block the other route as well (its edge out of A or into B). */
    const place_edge_handle_t second = direct_cheaper ? cb : ab;
    assert_int_equal(place_graph_block_edge(&graph, second), EXPLORE_OK);
    assert_int_equal(graph.counters.edges_blocked, 2);
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_ERR_EMPTY);
    costs_from(ha, costs);
    assert_true(costs[hb.index] == GRAPH_PLAN_UNREACHABLE);

    /* Rebuilding the pair of the direct edge (0, 1) unblocks only its edges. */
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    const place_edge_handle_t ab2 = edge_between(ha, hb);
    const place_edge_t *e = NULL;
    assert_int_equal(place_graph_lookup(&graph, ab, &e), EXPLORE_ERR_STALE);
    assert_int_equal(place_graph_lookup(&graph, ab2, &e), EXPLORE_OK);
    assert_int_equal(e->blocked, 0);
    const place_edge_handle_t still = direct_cheaper ? cb : ac;
    assert_int_equal(place_graph_lookup(&graph, still, &e), EXPLORE_OK);
    assert_int_equal(e->blocked, 1); /* the other pair's edge stays blocked */
    assert_int_equal(place_graph_plan(&graph, &places, &scratch, ha, hb, &path, steps), EXPLORE_OK);
    assert_true(path.cost == direct);
    assert_int_equal(path.count, 2);
    costs_from(ha, costs);
    assert_true(costs[hb.index] == direct);
}

/* ---- pair jobs: the rebuild of a pair in slices ------------------------------------------ */

/* Three places in each of A's and B's grids (discs far enough apart not to join), B at A's
 * (6000, 0) turned by 180° (relate at 3000 mm from each): B's (x, y) is A's (6000 - x, -y). */
static void build_three_places_each(void)
{
    polar_geometry_def_t gd = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&geom, &gd), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&grid_a), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&grid_b), EXPLORE_OK);
    paint_disc(&grid_a, 3000, 0, 1000);
    paint_disc(&grid_a, 3100, 2600, 900);
    paint_disc(&grid_a, 2900, -2600, 900);
    paint_disc(&grid_b, 3000, 0, 1200);
    paint_disc(&grid_b, 3000, 2700, 1100);
    paint_disc(&grid_b, 3000, -2700, 1100);
    assert_int_equal(places_init(&places), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 0, &grid_a, &geom), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 1, &grid_b, &geom), EXPLORE_OK);
    assert_int_equal(places_count(&places, 0), 3);
    assert_int_equal(places_count(&places, 1), 3);
    assert_int_equal(place_graph_init(&graph), EXPLORE_OK);
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    relate(0, 1, 3000, 3000);
}

/* Cells in the places of landmark `slot`. */
static uint32_t places_cells_of(uint8_t slot)
{
    uint32_t n = 0;
    for (uint32_t k = 0; k < EXPLORE_MAX_PLACES; ++k) {
        n += places.place[k].landmark == slot ? places.place[k].cell_count : 0u;
    }
    return n;
}

/* The live edge from place `from` to place `to`, or NULL. */
static const place_edge_t *find_edge(const place_graph_t *g, place_handle_t from, place_handle_t to)
{
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *e = &g->edge[k];
        if (e->used && e->from.index == from.index && e->from.generation == from.generation &&
            e->to.index == to.index && e->to.generation == to.generation) {
            return e;
        }
    }
    return NULL;
}

/* A pair's rebuild tests each cell of p once against all of B's places; every edge it makes is
 * the one an overlap test of that p and q alone gives (region, count, centroid), under either
 * rule, and every pair of places that overlap gets its edge. */
static void test_update_pair_gives_each_overlap_test(void **state)
{
    (void)state;
    static const uint8_t rules[] = {100, 50};
    for (size_t r = 0; r < sizeof rules / sizeof rules[0]; ++r) {
        build_three_places_each();
        graph.min_inside_pct = rules[r];
        assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
        place_handle_t h[2][EXPLORE_MAX_PLACES_PER_LANDMARK];
        uint32_t n[2];
        assert_int_equal(places_list(&places, 0, h[0], EXPLORE_MAX_PLACES_PER_LANDMARK, &n[0]), EXPLORE_OK);
        assert_int_equal(places_list(&places, 1, h[1], EXPLORE_MAX_PLACES_PER_LANDMARK, &n[1]), EXPLORE_OK);
        ipose_t rel[2];
        assert_int_equal(relmap_find(&relmap, 1, 0, &rel[0]), EXPLORE_OK); /* B←A */
        assert_int_equal(relmap_find(&relmap, 0, 1, &rel[1]), EXPLORE_OK); /* A←B */
        uint32_t edges = 0, too_wide = 0;
        for (uint32_t d = 0; d < 2; ++d) {
            for (uint32_t i = 0; i < n[d]; ++i) {
                for (uint32_t k = 0; k < n[1 - d]; ++k) {
                    const place_t *p = NULL, *q = NULL;
                    assert_int_equal(places_lookup(&places, h[d][i], &p), EXPLORE_OK);
                    assert_int_equal(places_lookup(&places, h[1 - d][k], &q), EXPLORE_OK);
                    uint8_t region[PLACES_CELL_BYTES];
                    place_overlap_t ov;
                    assert_int_equal(place_graph_overlap_pct(&geom, p, q, &rel[d], rules[r], region, &ov), EXPLORE_OK);
                    too_wide += ov.too_wide;
                    const place_edge_t *e = find_edge(&graph, h[d][i], h[1 - d][k]);
                    if (ov.region_cells == 0) {
                        assert_null(e);
                        continue;
                    }
                    assert_non_null(e);
                    edges++;
                    assert_int_equal(e->region_cells, ov.region_cells);
                    assert_memory_equal(e->region, region, PLACES_CELL_BYTES);
                    assert_int_equal(e->region_centroid.x_mm, ov.region_centroid.x_mm);
                    assert_int_equal(e->region_centroid.y_mm, ov.region_centroid.y_mm);
                }
            }
        }
        assert_int_equal(graph.count, edges);
        assert_int_equal(graph.counters.footprints_too_wide, too_wide);
        /* the middle discs meet both ways, and each of A's side discs meets its own of B (under
         * the looser rule B's meet A's too) */
        assert_true(edges >= (rules[r] == 100 ? 4u : 6u));
    }
}

/* Edge pool and counters of two graphs, equal. */
static void assert_same_edges(const place_graph_t *a, const place_graph_t *b)
{
    assert_int_equal(a->count, b->count);
    assert_memory_equal(&a->counters, &b->counters, sizeof a->counters);
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        const place_edge_t *x = &a->edge[k], *y = &b->edge[k];
        assert_int_equal(x->used, y->used);
        assert_int_equal(x->generation, y->generation);
        if (!x->used) {
            continue;
        }
        assert_memory_equal(&x->from, &y->from, sizeof x->from);
        assert_memory_equal(&x->to, &y->to, sizeof x->to);
        assert_int_equal(x->blocked, y->blocked);
        assert_int_equal(x->region_cells, y->region_cells);
        assert_int_equal(x->cost_mm, y->cost_mm);
        assert_int_equal(x->region_centroid.x_mm, y->region_centroid.x_mm);
        assert_int_equal(x->region_centroid.y_mm, y->region_centroid.y_mm);
        assert_memory_equal(x->region, y->region, PLACES_CELL_BYTES);
    }
}

/* A job of many small slices: each slice makes at most its budget of cell tests, the graph stays
 * as it was (old edges, a blocked one included) until the last slice, the slices test every cell
 * of every place once per direction, and the edges it leaves are those of the one-shot rebuild,
 * in the same pool slots. */
static void test_pair_job_in_slices_gives_the_one_shot_edges(void **state)
{
    (void)state;
    static place_graph_t one_shot, before;
    static const uint32_t budgets[] = {1, 7, 64, 5000};
    for (size_t b = 0; b < sizeof budgets / sizeof budgets[0]; ++b) {
        for (uint32_t rule = 50; rule <= 100; rule += 50) {
            build_three_places_each();
            graph.min_inside_pct = (uint8_t)rule;
            /* old edges of the pair, from a wider relation, one of them blocked */
            ipose_t wide_in_a, wide_in_b;
            assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
            place_edge_handle_t blocked = {0, graph.edge[0].generation};
            assert_true(graph.edge[0].used);
            assert_int_equal(place_graph_block_edge(&graph, blocked), EXPLORE_OK);
            assert_int_equal(relmap_robot_in_landmark(3000, 8, 0, 15, 0, 15, &wide_in_a), EXPLORE_OK);
            assert_int_equal(relmap_robot_in_landmark(3000, 8, 0, 15, -32768, 15, &wide_in_b), EXPLORE_OK);
            assert_int_equal(relmap_observe_pair(&relmap, 0, &wide_in_a, 1, &wide_in_b), EXPLORE_OK);

            one_shot = graph;
            assert_int_equal(place_graph_update_pair(&one_shot, &places, &geom, &relmap, 0, 1), EXPLORE_OK);

            before = graph;
            assert_false(place_graph_pair_busy(&graph));
            assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 0, 1), EXPLORE_OK);
            assert_true(place_graph_pair_busy(&graph));
            uint32_t tests = 0, slices = 0;
            bool done = false;
            while (!done) {
                assert_true(slices < 10000u);
                assert_int_equal(place_graph_pair_step(&graph, &places, &geom, budgets[b], &done), EXPLORE_OK);
                assert_true(graph.job.last_cells <= budgets[b]);
                tests += graph.job.last_cells;
                slices++;
                if (!done) {
                    assert_true(place_graph_pair_busy(&graph));
                    assert_int_equal(graph.job.last_cells, budgets[b]); /* a slice stops only at its budget */
                    assert_same_edges(&graph, &before); /* nothing changes before the end */
                }
            }
            assert_false(place_graph_pair_busy(&graph));
            const uint32_t cells = 0u + places_cells_of(0) + places_cells_of(1);
            assert_int_equal(tests, cells);
            assert_int_equal(slices, (cells + budgets[b] - 1u) / budgets[b]);
            assert_same_edges(&graph, &one_shot);
            const place_edge_t *e = NULL;
            assert_int_equal(place_graph_lookup(&graph, blocked, &e), EXPLORE_ERR_STALE); /* replaced */
            assert_int_equal(place_graph_pair_step(&graph, &places, &geom, 1u, &done), EXPLORE_ERR_ARG); /* no job */
        }
    }
}

/* A place of the pair replaced while the job runs ends it (stale), without touching an edge; so
 * does removing the landmark, and a new job replaces the one under way. A pair that is not
 * related loses its edges, as with the one-shot rebuild. */
static void test_pair_job_stops_on_stale_places(void **state)
{
    (void)state;
    static place_graph_t before;
    build_three_places_each();
    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 0, 1), EXPLORE_OK);
    bool done = true;
    assert_int_equal(place_graph_pair_step(&graph, &places, &geom, 5u, &done), EXPLORE_OK);
    assert_false(done);
    before = graph;
    assert_int_equal(places_recompute(&places, 1, &grid_b, &geom), EXPLORE_OK);
    assert_int_equal(place_graph_pair_step(&graph, &places, &geom, 5u, &done), EXPLORE_ERR_STALE);
    assert_true(done);
    assert_false(place_graph_pair_busy(&graph));
    assert_same_edges(&graph, &before);

    assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 0, 1), EXPLORE_OK);
    const uint32_t edges = graph.count; /* every edge joins A and B */
    assert_true(edges > 0u);
    assert_int_equal(place_graph_remove_landmark(&graph, 1), edges);
    assert_false(place_graph_pair_busy(&graph));
    assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 0, 1), EXPLORE_OK);
    place_graph_pair_cancel(&graph);
    assert_false(place_graph_pair_busy(&graph));
    place_graph_pair_cancel(NULL);
    assert_false(place_graph_pair_busy(NULL));

    assert_int_equal(place_graph_update_pair(&graph, &places, &geom, &relmap, 0, 1), EXPLORE_OK);
    assert_true(graph.count > 0);
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 0, 1), EXPLORE_ERR_EMPTY);
    assert_int_equal(graph.count, 0);
    assert_false(place_graph_pair_busy(&graph));
    assert_int_equal(place_graph_pair_begin(NULL, &places, &relmap, 0, 1), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_pair_begin(&graph, &places, &relmap, 1, 1), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_pair_step(&graph, &places, &geom, 1u, NULL), EXPLORE_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overlap_is_sound_for_every_relation_in_the_box),
        cmocka_unit_test(test_wider_relation_shrinks_the_region),
        cmocka_unit_test(test_update_pair_makes_edges_both_ways_with_their_cost),
        cmocka_unit_test(test_recomputed_places_make_edges_stale),
        cmocka_unit_test(test_plan_follows_the_chain_of_places),
        cmocka_unit_test(test_overlap_pct_counts_the_footprint_cells_in_q),
        cmocka_unit_test(test_overlap_pct_100_is_overlap_and_lower_only_adds),
        cmocka_unit_test(test_graph_rule_starts_at_100_and_is_used),
        cmocka_unit_test(test_costs_and_a_blocked_edge),
        cmocka_unit_test(test_blocking_the_cheaper_route_takes_the_other),
        cmocka_unit_test(test_update_pair_gives_each_overlap_test),
        cmocka_unit_test(test_pair_job_in_slices_gives_the_one_shot_edges),
        cmocka_unit_test(test_pair_job_stops_on_stale_places),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
