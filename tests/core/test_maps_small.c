/*
 * test_maps_small.c — the landmark list with the small test configuration (4 slots): ids map
 * to slots in order of first sighting, a fifth id is refused and counted, bad ids are refused.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "explore/explorer.h"
#include "explorer_impl.h"

static explorer_t ex;

static void test_landmark_slots_fill_and_refuse(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    explore_maps_t *m = &explorer_impl(&ex)->maps;
    uint8_t slot = 0;
    assert_int_equal(maps_landmark_slot(m, 7, false, &slot), EXPLORE_ERR_EMPTY);
    const uint32_t ids[EXPLORE_MAX_LANDMARKS] = {7, 3, 99, 0};
    for (uint8_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        assert_int_equal(maps_landmark_slot(m, ids[k], true, &slot), EXPLORE_OK);
        assert_int_equal(slot, k);
        assert_int_equal(maps_landmark_id(m, k), (int32_t)ids[k]);
    }
    /* known ids keep their slots */
    assert_int_equal(maps_landmark_slot(m, 99, true, &slot), EXPLORE_OK);
    assert_int_equal(slot, 2);
    /* full: refused and counted, nothing changed */
    slot = 0xAB;
    assert_int_equal(maps_landmark_slot(m, 42, true, &slot), EXPLORE_ERR_FULL);
    assert_int_equal(slot, 0xAB);
    assert_int_equal(m->counters.landmarks_refused, 1);
    assert_int_equal(m->landmark_count, EXPLORE_MAX_LANDMARKS);
    assert_int_equal(maps_landmark_id(m, EXPLORE_MAX_LANDMARKS), -1);
    /* ids beyond the configured range are bad input */
    assert_int_equal(maps_landmark_slot(m, EXPLORE_MAX_LANDMARK_ID + 1, true, &slot), EXPLORE_ERR_ARG);
    assert_int_equal(maps_landmark_slot(NULL, 1, true, &slot), EXPLORE_ERR_ARG);
}

static void test_init_leaves_every_map_empty(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    for (uint32_t k = 0; k < EXPLORE_MAX_LANDMARKS; ++k) {
        for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
            assert_int_equal(explorer_impl(&ex)->maps.grid[k].occ[c], 0);
            assert_int_equal(explorer_impl(&ex)->maps.grid[k].vis[c], 0);
        }
        assert_int_equal(places_count(&explorer_impl(&ex)->maps.places, (uint8_t)k), 0);
    }
    assert_int_equal(relmap_count(&explorer_impl(&ex)->maps.relmap), 0);
    assert_int_equal(explorer_impl(&ex)->maps.graph.count, 0);
    /* a bad geometry is refused */
    def.maps.geometry.outer_radius_mm = 0;
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_landmark_slots_fill_and_refuse),
        cmocka_unit_test(test_init_leaves_every_map_empty),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
