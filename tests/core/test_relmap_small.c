/*
 * test_relmap_small.c — the relational map at its capacities, in the small test configuration
 * (tests/core/test_config.h: EXPLORE_MAX_LANDMARKS 4, EXPLORE_MAX_RELATIONS 4, of the 6 pairs
 * four landmarks can form): a full pool refuses new pairs with EXPLORE_ERR_FULL, counts them,
 * writes nothing (guard bytes on both sides of the map stay intact) and keeps fusing the pairs it
 * has; slots beyond the configuration are refused; chains still link the pairs it could not keep.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "relmap.h"

#if EXPLORE_MAX_LANDMARKS != 4 || EXPLORE_MAX_RELATIONS != 4
#error "test_relmap_small.c expects tests/core/test_config.h"
#endif

#define GUARD 0xC5

/* The map between two guard zones: an out-of-bounds write would show up in them. */
static struct {
    uint8_t before[64];
    relmap_t map;
    uint8_t after[64];
} g_box;

static void guards_set(void)
{
    memset(g_box.before, GUARD, sizeof g_box.before);
    memset(g_box.after, GUARD, sizeof g_box.after);
}

static void guards_check(void)
{
    for (size_t k = 0; k < sizeof g_box.before; ++k) {
        assert_int_equal(g_box.before[k], GUARD);
        assert_int_equal(g_box.after[k], GUARD);
    }
}

/* Landmark b's frame at (dx_mm, 0) in a's, both axis-aligned: the robot at b's origin. */
static explore_status_t link_pair(relmap_t *map, uint8_t a, uint8_t b, int32_t dx_mm)
{
    ipose_t in_a = ipose_make(interval_around(dx_mm, 30), interval_around(0, 30),
                              interval_angle_around(0, 50));
    ipose_t in_b = ipose_make(interval_around(0, 30), interval_around(0, 30),
                              interval_angle_around(0, 50));
    return relmap_observe_pair(map, a, &in_a, b, &in_b);
}

static void test_full_pool(void **state)
{
    (void)state;
    relmap_t *map = &g_box.map;
    guards_set();
    assert_int_equal(relmap_init(map), EXPLORE_OK);
    /* Fill the pool in an order that inserts at the front, the back and the middle. */
    assert_int_equal(link_pair(map, 2, 3, 1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 1, 0, -1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 3, 1, -2000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 0, 3, 3000), EXPLORE_OK);
    assert_int_equal(relmap_count(map), EXPLORE_MAX_RELATIONS);
    guards_check();

    relmap_t snapshot = *map;
    assert_int_equal(link_pair(map, 0, 2, 2000), EXPLORE_ERR_FULL);
    assert_int_equal(link_pair(map, 2, 1, -1000), EXPLORE_ERR_FULL);
    assert_int_equal(relmap_counters(map)->full, 2);
    assert_int_equal(relmap_count(map), EXPLORE_MAX_RELATIONS);
    /* Nothing but the counter changed. */
    snapshot.counters.full = 2;
    assert_memory_equal(&snapshot, map, sizeof snapshot);
    guards_check();

    /* Known pairs keep fusing. */
    assert_int_equal(link_pair(map, 3, 2, -1000), EXPLORE_OK);
    assert_int_equal(relmap_relation(map, 2, 3)->fused, 2);
    assert_int_equal(relmap_counters(map)->measurements, 5);

    /* The pairs refused are still linked through the ones kept: 0→1→2 needs (0,1), (1,2); (1,2)
     * was refused, so 0←2 goes 0→3→2 instead. */
    uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
    uint8_t n = 0;
    assert_int_equal(relmap_best_chain(map, 0, 2, chain, sizeof chain, &n), EXPLORE_OK);
    assert_int_equal(n, 3);
    assert_int_equal(chain[1], 3);
    ipose_t p;
    assert_int_equal(relmap_find(map, 0, 2, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, 2000));
    assert_int_equal(relmap_find(map, 2, 0, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, -2000));
    ipose_t robot_in_0 = ipose_make(interval_around(500, 10), interval_around(0, 10),
                                    interval_angle_around(0, 10));
    assert_int_equal(relmap_carry_pose(map, 0, &robot_in_0, 2, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, -1500));

    /* Slots beyond the configuration are bad arguments, and write nothing. */
    snapshot = *map;
    assert_int_equal(link_pair(map, 0, EXPLORE_MAX_LANDMARKS, 100), EXPLORE_ERR_ARG);
    assert_int_equal(link_pair(map, EXPLORE_MAX_LANDMARKS, 1, 100), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_get(map, EXPLORE_MAX_LANDMARKS, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_find(map, 255, 1, &p), EXPLORE_ERR_ARG);
    assert_null(relmap_relation(map, 3, EXPLORE_MAX_LANDMARKS));
    assert_memory_equal(&snapshot, map, sizeof snapshot);
    guards_check();

    /* Relations stay sorted after the middle and front inserts. */
    static const uint8_t expect[EXPLORE_MAX_RELATIONS][2] = {{0, 1}, {0, 3}, {1, 3}, {2, 3}};
    for (uint16_t k = 0; k < EXPLORE_MAX_RELATIONS; ++k) {
        assert_int_equal(relmap_relation_at(map, k)->slot_lo, expect[k][0]);
        assert_int_equal(relmap_relation_at(map, k)->slot_hi, expect[k][1]);
    }
    printf("  sizeof(relmap_t) = %zu bytes in the small configuration\n", sizeof(relmap_t));
}

/* The same inconsistency recovery holds at capacity: a reset never needs a new slot. */
static void test_inconsistency_when_full(void **state)
{
    (void)state;
    relmap_t *map = &g_box.map;
    guards_set();
    assert_int_equal(relmap_init(map), EXPLORE_OK);
    assert_int_equal(link_pair(map, 0, 1, 1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 0, 2, 1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 0, 3, 1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 1, 2, 1000), EXPLORE_OK);
    assert_int_equal(link_pair(map, 1, 2, 5000), EXPLORE_ERR_EMPTY);
    assert_int_equal(relmap_relation(map, 1, 2)->inconsistencies, 1);
    assert_int_equal(relmap_relation(map, 1, 2)->fused, 1);
    assert_true(interval_contains(relmap_relation(map, 1, 2)->pose.x, 5000));
    assert_int_equal(relmap_counters(map)->inconsistencies, 1);
    assert_int_equal(relmap_last_inconsistency(map)->slot_lo, 1);
    assert_int_equal(relmap_last_inconsistency(map)->slot_hi, 2);
    assert_int_equal(relmap_count(map), EXPLORE_MAX_RELATIONS);
    guards_check();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_full_pool),
        cmocka_unit_test(test_inconsistency_when_full),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
