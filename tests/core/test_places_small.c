/*
 * test_places_small.c — the place pool running full, at the small test configuration
 * (tests/core/test_config.h: 6 rings × 16 sectors, 2 places per landmark, a pool of 5,
 * 4 landmarks), so that "full" takes a few hand-built grids.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "places.h"
#include "polar_grid.h"

#define S EXPLORE_GRID_SECTORS
#define R EXPLORE_GRID_RINGS

/* The pool between two guards, to catch a write past either end. */
static struct {
    uint8_t before[64];
    places_t places;
    uint8_t after[64];
} g_box;

#define g_places (g_box.places)

static polar_geometry_t g_geom;

static void guards_set(void)
{
    memset(g_box.before, 0x5A, sizeof g_box.before);
    memset(g_box.after, 0xA5, sizeof g_box.after);
}

static void guards_check(void)
{
    for (size_t i = 0; i < sizeof g_box.before; ++i) {
        assert_int_equal(g_box.before[i], 0x5A);
        assert_int_equal(g_box.after[i], 0xA5);
    }
}

static int setup(void **state)
{
    (void)state;
    polar_geometry_def_t d = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&g_geom, &d), EXPLORE_OK);
    assert_int_equal(places_init(&g_places), EXPLORE_OK);
    guards_set();
    return 0;
}

static void set_run(polar_grid_t *g, uint32_t ring, uint32_t s0, uint32_t n)
{
    for (uint32_t s = s0; s < s0 + n; ++s) {
        uint16_t c = polar_cell_make(ring, s % S);
        g->occ[c] = -30;
        g->vis[c] = 30;
    }
}

/* A grid with runs in distinct rings (so they never touch), sizes as given, 0 ends. */
static void make_grid(polar_grid_t *g, const uint32_t *sizes)
{
    assert_int_equal(polar_grid_init(g), EXPLORE_OK);
    for (uint32_t i = 0; sizes[i] != 0u; ++i) {
        assert_true(2u * i < R);
        set_run(g, 2u * i, 3u, sizes[i]);
    }
}

static uint32_t sizes_of(uint8_t lm, uint32_t *out)
{
    place_handle_t h[EXPLORE_MAX_PLACES];
    uint32_t n = 0;
    assert_int_equal(places_list(&g_places, lm, h, EXPLORE_MAX_PLACES, &n), EXPLORE_OK);
    for (uint32_t i = 0; i < n; ++i) {
        const place_t *p;
        assert_int_equal(places_lookup(&g_places, h[i], &p), EXPLORE_OK);
        out[i] = p->cell_count;
    }
    return n;
}

static void test_pool_runs_full_and_recovers(void **state)
{
    (void)state;
    polar_grid_t g;
    uint32_t sz[EXPLORE_MAX_PLACES];

    /* Landmark 0: three components, the cap keeps the two largest. */
    const uint32_t a[] = {6, 4, 2, 0};
    make_grid(&g, a);
    assert_int_equal(places_recompute(&g_places, 0, &g, &g_geom), EXPLORE_OK);
    assert_int_equal(g_places.dropped_over_cap, 1);
    assert_int_equal(places_count(&g_places, 0), 2);
    /* Landmark 1: two components. */
    const uint32_t b[] = {3, 5, 0};
    make_grid(&g, b);
    assert_int_equal(places_recompute(&g_places, 1, &g, &g_geom), EXPLORE_OK);
    assert_int_equal(places_used(&g_places), 4);
    place_handle_t keep;
    assert_int_equal(places_find_cell(&g_places, 1, polar_cell_make(2, 4), &keep), EXPLORE_OK);

    /* Landmark 2: two components but one slot left. The smaller one comes first (ring 0) and is
     * displaced by the larger; the call says FULL and counts the drop. */
    places_t snapshot = g_places;
    const uint32_t c[] = {2, 7, 0};
    make_grid(&g, c);
    assert_int_equal(places_recompute(&g_places, 2, &g, &g_geom), EXPLORE_ERR_FULL);
    assert_int_equal(g_places.dropped_pool_full, 1);
    assert_int_equal(g_places.dropped_over_cap, 1);
    assert_int_equal(places_used(&g_places), EXPLORE_MAX_PLACES);
    assert_int_equal(sizes_of(2, sz), 1);
    assert_int_equal(sz[0], 7);
    /* Nothing of the other landmarks changed, not even a generation. */
    for (uint32_t i = 0; i < EXPLORE_MAX_PLACES; ++i) {
        if (snapshot.place[i].landmark != PLACES_NO_LANDMARK) {
            assert_memory_equal(&g_places.place[i], &snapshot.place[i], sizeof(place_t));
        }
    }
    const place_t *p;
    assert_int_equal(places_lookup(&g_places, keep, &p), EXPLORE_OK);
    guards_check();

    /* Landmark 3: nothing fits at all. */
    const uint32_t d[] = {1, 1, 1, 0};
    make_grid(&g, d);
    assert_int_equal(places_recompute(&g_places, 3, &g, &g_geom), EXPLORE_ERR_FULL);
    assert_int_equal(places_count(&g_places, 3), 0);
    assert_int_equal(g_places.dropped_pool_full, 1 + 2); /* two would fit the cap, none the pool */
    assert_int_equal(g_places.dropped_over_cap, 1 + 1);
    guards_check();

    /* Freeing landmark 1 makes room for landmark 3. */
    assert_int_equal(places_clear_landmark(&g_places, 1), EXPLORE_OK);
    assert_int_equal(places_lookup(&g_places, keep, &p), EXPLORE_ERR_STALE);
    assert_int_equal(places_used(&g_places), 3);
    const uint32_t e[] = {4, 2, 0};
    make_grid(&g, e);
    assert_int_equal(places_recompute(&g_places, 3, &g, &g_geom), EXPLORE_OK);
    assert_int_equal(sizes_of(3, sz), 2);
    assert_int_equal(places_used(&g_places), EXPLORE_MAX_PLACES);
    /* Landmark 2 again: its own slot is released first, so it still gets one. */
    make_grid(&g, c);
    assert_int_equal(places_recompute(&g_places, 2, &g, &g_geom), EXPLORE_ERR_FULL);
    assert_int_equal(sizes_of(2, sz), 1);
    assert_int_equal(sz[0], 7);
    /* And with one component only, it fits: OK. */
    const uint32_t f[] = {9, 0};
    make_grid(&g, f);
    assert_int_equal(places_recompute(&g_places, 2, &g, &g_geom), EXPLORE_OK);
    assert_int_equal(sizes_of(2, sz), 1);
    assert_int_equal(sz[0], 9);
    /* Landmark 0 was never touched. */
    assert_int_equal(sizes_of(0, sz), 2);
    assert_int_equal(sz[0] + sz[1], 10);
    guards_check();
}

/* Every landmark slot; the pool's slots all cycle; the cell bitsets never mix landmarks. */
static void test_pool_churn_keeps_its_invariants(void **state)
{
    (void)state;
    polar_grid_t g;
    uint32_t x = 12345u;
    for (int round = 0; round < 400; ++round) {
        x = x * 1103515245u + 12345u;
        uint8_t lm = (uint8_t)((x >> 16) % EXPLORE_MAX_LANDMARKS);
        assert_int_equal(polar_grid_init(&g), EXPLORE_OK);
        uint32_t cells = (x >> 8) % (EXPLORE_GRID_CELLS / 2);
        for (uint32_t k = 0; k < cells; ++k) {
            x = x * 1103515245u + 12345u;
            uint16_t c = (uint16_t)((x >> 10) % EXPLORE_GRID_CELLS);
            g.occ[c] = -30;
            g.vis[c] = 30;
        }
        explore_status_t st = places_recompute(&g_places, lm, &g, &g_geom);
        assert_true(st == EXPLORE_OK || st == EXPLORE_ERR_FULL);
        assert_true(places_count(&g_places, lm) <= EXPLORE_MAX_PLACES_PER_LANDMARK);
        assert_true(places_used(&g_places) <= EXPLORE_MAX_PLACES);
        uint32_t total = 0;
        for (uint8_t l = 0; l < EXPLORE_MAX_LANDMARKS; ++l) {
            total += places_count(&g_places, l);
        }
        assert_int_equal(total, places_used(&g_places));
        /* The places just computed hold only free-and-visible cells of their grid, each its
         * cell_count of them, and no two hold the same cell. */
        uint8_t owner[EXPLORE_GRID_CELLS];
        memset(owner, 0xFF, sizeof owner);
        for (uint32_t i = 0; i < EXPLORE_MAX_PLACES; ++i) {
            const place_t *p = &g_places.place[i];
            if (p->landmark != lm) {
                continue;
            }
            uint32_t n = 0;
            for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
                if (place_has_cell(p, (uint16_t)c)) {
                    ++n;
                    assert_true(g.occ[c] <= POLAR_FREE_MAX && g.vis[c] >= POLAR_VISIBLE_MIN);
                    assert_int_equal(owner[c], 0xFF);
                    owner[c] = (uint8_t)i;
                }
            }
            assert_int_equal(n, p->cell_count);
            assert_true(n >= 1);
        }
        if (round % 50 == 49) {
            for (uint8_t l = 0; l < EXPLORE_MAX_LANDMARKS; ++l) {
                assert_int_equal(places_clear_landmark(&g_places, l), EXPLORE_OK);
            }
            assert_int_equal(places_used(&g_places), 0);
        }
        guards_check();
    }
    printf("churn: dropped %u over the cap, %u for a full pool\n", g_places.dropped_over_cap,
           g_places.dropped_pool_full);
    assert_true(g_places.dropped_pool_full > 0);
}

int main(void)
{
    printf("small config: sizeof(places_t) %zu, sizeof(polar_grid_t) %zu\n", sizeof(places_t),
           sizeof(polar_grid_t));
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_pool_runs_full_and_recovers, setup),
        cmocka_unit_test_setup(test_pool_churn_keeps_its_invariants, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
