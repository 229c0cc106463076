/*
 * test_place_graph.c — the place graph on hand-built scenes with known answers: the overlap
 * test is sound (every point of a region cell, carried by any relation inside the interval,
 * lands in the other place), complete enough (deep interior cells are found), shrinks as the
 * relation widens; edges both ways with their cost; stale places pruned; Dijkstra over a chain.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "explore/place_graph.h"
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
        assert_true(e->cost_mm >= PLACE_GRAPH_HANDOVER_MM + geom_isqrt64((uint64_t)(dx * dx + dy * dy)));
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overlap_is_sound_for_every_relation_in_the_box),
        cmocka_unit_test(test_wider_relation_shrinks_the_region),
        cmocka_unit_test(test_update_pair_makes_edges_both_ways_with_their_cost),
        cmocka_unit_test(test_recomputed_places_make_edges_stale),
        cmocka_unit_test(test_plan_follows_the_chain_of_places),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
