/*
 * test_place_graph_small.c — the place graph with the small test configuration
 * (tests/core/test_config.h: 6 rings x 16 sectors, 2 places per landmark, 6 edges): the edge
 * pool driven to full is a counted status, nothing is written past it, and pruning frees room.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "place_graph.h"

static polar_geometry_t geom;
static polar_grid_t grid[2];
static places_t places;
static relmap_t relmap;
static struct {
    place_graph_t graph;
    uint8_t guard[64];
} g;

/* Free and visible everywhere but two opposite walls of occupied sectors: two half-planes. */
static void paint_halves(polar_grid_t *grid_out, uint32_t wall_sector)
{
    assert_int_equal(polar_grid_init(grid_out), EXPLORE_OK);
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        uint32_t s = polar_cell_sector((uint16_t)c);
        bool wall = s == wall_sector || s == (wall_sector + EXPLORE_GRID_SECTORS / 2) % EXPLORE_GRID_SECTORS;
        grid_out->occ[c] = wall ? POLAR_LOGODDS_MAX : POLAR_LOGODDS_MIN;
        grid_out->vis[c] = POLAR_LOGODDS_MAX;
    }
}

static void test_edge_pool_full_is_a_counted_status(void **state)
{
    (void)state;
    polar_geometry_def_t gd = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&geom, &gd), EXPLORE_OK);
    /* A split along sectors 0 / 8, B (same pose) along 4 / 12: each half of A meets each half
     * of B in a quadrant, 4 pairs x 2 directions = 8 edges for a pool of 6. */
    paint_halves(&grid[0], 0);
    paint_halves(&grid[1], 4);
    assert_int_equal(places_init(&places), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 0, &grid[0], &geom), EXPLORE_OK);
    assert_int_equal(places_recompute(&places, 1, &grid[1], &geom), EXPLORE_OK);
    assert_int_equal(places_count(&places, 0), 2);
    assert_int_equal(places_count(&places, 1), 2);
    assert_int_equal(relmap_init(&relmap), EXPLORE_OK);
    ipose_t r;
    assert_int_equal(relmap_robot_in_landmark(2000, 5, 4096, 5, 0, 5, &r), EXPLORE_OK);
    assert_int_equal(relmap_observe_pair(&relmap, 0, &r, 1, &r), EXPLORE_OK);

    assert_int_equal(place_graph_init(&g.graph), EXPLORE_OK);
    memset(g.guard, 0x5A, sizeof g.guard);
    assert_int_equal(place_graph_update_pair(&g.graph, &places, &geom, &relmap, 0, 1), EXPLORE_ERR_FULL);
    assert_int_equal(g.graph.count, EXPLORE_MAX_EDGES);
    assert_int_equal(g.graph.counters.edges_dropped_full, 8 - EXPLORE_MAX_EDGES);
    for (size_t k = 0; k < sizeof g.guard; ++k) {
        assert_int_equal(g.guard[k], 0x5A);
    }
    /* Replacing A's places makes its edges stale; pruning frees the whole pool. */
    assert_int_equal(places_recompute(&places, 0, &grid[0], &geom), EXPLORE_OK);
    assert_int_equal(place_graph_prune(&g.graph, &places), EXPLORE_MAX_EDGES);
    assert_int_equal(g.graph.count, 0);
    /* Removing one landmark's edges leaves room for the other pairs. */
    assert_int_equal(place_graph_update_pair(&g.graph, &places, &geom, &relmap, 0, 1), EXPLORE_ERR_FULL);
    assert_int_equal(place_graph_remove_landmark(&g.graph, 1), EXPLORE_MAX_EDGES);
    assert_int_equal(g.graph.count, 0);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    assert_int_equal(place_graph_init(NULL), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_update_pair(&g.graph, &places, &geom, &relmap, 1, 1), EXPLORE_ERR_ARG);
    assert_int_equal(place_graph_update_pair(&g.graph, &places, &geom, &relmap, 0, EXPLORE_MAX_LANDMARKS),
                     EXPLORE_ERR_ARG);
    const place_edge_t *e = NULL;
    assert_int_equal(place_graph_lookup(&g.graph, (place_edge_handle_t){EXPLORE_MAX_EDGES, 0}, &e),
                     EXPLORE_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_pool_full_is_a_counted_status),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
