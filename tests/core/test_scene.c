/*
 * test_scene.c — the two-landmark room of scene.c builds: both grids mapped, places found,
 * the relation contains the true pose of B in A, the place graph has edges both ways, and the
 * digest is a function of the scene alone: a second scene built from scratch, in an explorer
 * whose storage held garbage before explorer_init, gives the same digest, and one changed cell
 * of that copy changes it.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "explorer_impl.h"
#include "scene.h"

static explorer_t ex;
static explorer_t ex_again;

static void test_scene_builds_maps_places_relation_and_edges(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    assert_int_equal(scene_build(&ex), EXPLORE_OK);
    explore_maps_t *m = &explorer_impl(&ex)->maps;
    uint32_t free_cells = 0, occupied = 0;
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        free_cells += polar_grid_is_free(&m->grid[0], (uint16_t)c);
        occupied += polar_grid_is_occupied(&m->grid[0], (uint16_t)c);
    }
    assert_true(free_cells > 100);
    assert_true(occupied > 10);
    assert_true(places_count(&m->places, 0) >= 1);
    assert_true(places_count(&m->places, 1) >= 1);
    ipose_t rel;
    assert_int_equal(relmap_get(&m->relmap, 0, 1, &rel), EXPLORE_OK);
    assert_true(interval_contains(rel.x, 5000));
    assert_true(interval_contains(rel.y, 0));
    assert_true(interval_angle_contains(rel.theta, -32768));
    uint32_t from_a = 0, from_b = 0;
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        if (m->graph.edge[k].used) {
            from_a += m->graph.edge[k].from_landmark == 0;
            from_b += m->graph.edge[k].from_landmark == 1;
        }
    }
    assert_true(from_a >= 1 && from_b >= 1);
    const uint32_t d1 = scene_digest(&ex);

    /* the expectation, computed independently: the same scene built again from scratch in
     * storage that held garbage (a read of state the core never wrote would show here) */
    memset(&ex_again, 0xA5, sizeof ex_again);
    assert_int_equal(explorer_init(&ex_again, &def), EXPLORE_OK);
    assert_int_equal(scene_build(&ex_again), EXPLORE_OK);
    const uint32_t d2 = scene_digest(&ex_again);
    assert_int_equal(d1, d2);
    /* and the digest sees the maps: one cell of A's grid changed in the copy changes it */
    explore_maps_t *m2 = &explorer_impl(&ex_again)->maps;
    uint8_t *cell = (uint8_t *)&m2->grid[0];
    cell[sizeof m2->grid[0] / 2] ^= 0x01u;
    assert_true(scene_digest(&ex_again) != d1);
    printf("scene: %u free, %u occupied cells in A; %u + %u places; %u edges; relation x [%d, %d] mm;"
           " digest %08x\n", free_cells, occupied, places_count(&m->places, 0),
           places_count(&m->places, 1), m->graph.count, rel.x.lo, rel.x.hi, d1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_builds_maps_places_relation_and_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
