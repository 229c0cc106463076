/*
 * test_places.c — places as connected free-and-visible components, on hand-built grids at the
 * default configuration (16 rings × 64 sectors, 4 places per landmark, a pool of 64).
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

static polar_geometry_t g_geom;
static polar_grid_t g_grid;
static places_t g_places;

static int setup(void **state)
{
    (void)state;
    polar_geometry_def_t d = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&g_geom, &d), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    assert_int_equal(places_init(&g_places), EXPLORE_OK);
    return 0;
}

static uint16_t cell(uint32_t ring, uint32_t sector)
{
    return polar_cell_make(ring, sector % S);
}

/* Free and visible: a place cell. */
static void set_place(uint32_t ring, uint32_t sector)
{
    g_grid.occ[cell(ring, sector)] = -20;
    g_grid.vis[cell(ring, sector)] = 20;
}

static void set_block(uint32_t r0, uint32_t r1, uint32_t s0, uint32_t s1)
{
    for (uint32_t r = r0; r <= r1; ++r) {
        for (uint32_t s = s0; s <= s1; ++s) {
            set_place(r, s);
        }
    }
}

/* The single place of landmark `lm` holding `c`. */
static const place_t *place_at(uint8_t lm, uint16_t c)
{
    place_handle_t h;
    assert_int_equal(places_find_cell(&g_places, lm, c, &h), EXPLORE_OK);
    const place_t *p = NULL;
    assert_int_equal(places_lookup(&g_places, h, &p), EXPLORE_OK);
    assert_non_null(p);
    assert_int_equal(p->landmark, lm);
    return p;
}

/* Mean of the cell centres of place p, in long double, against the stored centroid. */
static void check_centroid(const place_t *p)
{
    long double sx = 0.0L;
    long double sy = 0.0L;
    int n = 0;
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        if (place_has_cell(p, (uint16_t)c)) {
            geom_point_t q;
            assert_int_equal(polar_cell_center(&g_geom, (uint16_t)c, &q), EXPLORE_OK);
            sx += q.x_mm;
            sy += q.y_mm;
            ++n;
        }
    }
    assert_int_equal(n, p->cell_count);
    long double mx = sx / n;
    long double my = sy / n;
    assert_true((long double)p->centroid.x_mm - mx <= 1.0L && mx - (long double)p->centroid.x_mm <= 1.0L);
    assert_true((long double)p->centroid.y_mm - my <= 1.0L && my - (long double)p->centroid.y_mm <= 1.0L);
}

static void test_one_region_is_one_place(void **state)
{
    (void)state;
    set_block(3, 5, 10, 14);
    assert_int_equal(places_recompute(&g_places, 0, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 0), 1);
    assert_int_equal(places_used(&g_places), 1);
    const place_t *p = place_at(0, cell(4, 12));
    assert_int_equal(p->cell_count, 15);
    for (uint32_t r = 0; r < R; ++r) {
        for (uint32_t s = 0; s < S; ++s) {
            bool in = r >= 3 && r <= 5 && s >= 10 && s <= 14;
            assert_int_equal(place_has_cell(p, cell(r, s)), in);
        }
    }
    check_centroid(p);
    /* The block is symmetric about sector 12's mid bearing, 12.5 sectors = 70.3°, at ~1.2 m. */
    geom_point_t mid;
    assert_int_equal(polar_cell_center(&g_geom, cell(4, 12), &mid), EXPLORE_OK);
    assert_true(p->centroid.x_mm > 0 && p->centroid.y_mm > p->centroid.x_mm);
    place_handle_t h;
    assert_int_equal(places_find_cell(&g_places, 0, cell(6, 12), &h), EXPLORE_ERR_EMPTY);
    assert_int_equal(places_find_cell(&g_places, 1, cell(4, 12), &h), EXPLORE_ERR_EMPTY);
}

static void test_region_across_the_sector_seam_is_one_place(void **state)
{
    (void)state;
    set_block(7, 8, S - 3, S - 1);
    set_block(7, 8, 0, 2);
    assert_int_equal(places_recompute(&g_places, 2, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 2), 1);
    const place_t *p = place_at(2, cell(7, 0));
    assert_int_equal(p->cell_count, 12);
    assert_true(place_has_cell(p, cell(8, S - 1)));
    check_centroid(p);
    /* Centred on the 0° ray: y about 0, x about the mid radius of rings 7-8. */
    assert_true(p->centroid.y_mm >= -1 && p->centroid.y_mm <= 1);
    assert_true(p->centroid.x_mm > 2450 && p->centroid.x_mm < 3450);
    /* A single ring all the way round is one place too. */
    set_block(12, 12, 0, S - 1);
    assert_int_equal(places_recompute(&g_places, 2, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 2), 2);
    assert_int_equal(place_at(2, cell(12, 33))->cell_count, S);
}

static void test_obstacle_splits_a_region_in_two(void **state)
{
    (void)state;
    set_block(2, 8, 20, 30);
    for (uint32_t r = 0; r < R; ++r) {
        g_grid.occ[cell(r, 25)] = 30; /* a radial wall of occupied cells */
    }
    assert_int_equal(places_recompute(&g_places, 1, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 1), 2);
    const place_t *a = place_at(1, cell(5, 21));
    const place_t *b = place_at(1, cell(5, 29));
    assert_ptr_not_equal(a, b);
    assert_int_equal(a->cell_count, 35);
    assert_int_equal(b->cell_count, 35);
    assert_false(place_has_cell(a, cell(5, 25)));
    check_centroid(a);
    check_centroid(b);
    /* A diagonal touch is not a connection (4-connectivity). */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    set_place(4, 4);
    set_place(5, 5);
    assert_int_equal(places_recompute(&g_places, 1, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 1), 2);
    /* Ring 0 cells meet at the landmark, but only sector neighbours connect. */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    set_place(0, 0);
    set_place(0, S / 2);
    assert_int_equal(places_recompute(&g_places, 1, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 1), 2);
}

static void test_free_but_not_visible_is_no_place(void **state)
{
    (void)state;
    set_block(3, 6, 40, 45);
    for (uint32_t r = 3; r <= 6; ++r) {
        for (uint32_t s = 40; s <= 45; ++s) {
            g_grid.vis[cell(r, s)] = (int8_t)(s < 43 ? POLAR_VISIBLE_MIN - 1 : -30);
        }
    }
    /* Visible but not free (unknown, undecided, occupied) is no place either. */
    g_grid.vis[cell(10, 10)] = 30;
    g_grid.vis[cell(10, 11)] = 30;
    g_grid.occ[cell(10, 11)] = POLAR_FREE_MAX + 1;
    g_grid.vis[cell(10, 12)] = 30;
    g_grid.occ[cell(10, 12)] = 30;
    assert_int_equal(places_recompute(&g_places, 0, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 0), 0);
    /* The thresholds themselves count. */
    g_grid.vis[cell(4, 41)] = POLAR_VISIBLE_MIN;
    g_grid.occ[cell(4, 41)] = POLAR_FREE_MAX;
    assert_int_equal(places_recompute(&g_places, 0, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 0), 1);
    assert_int_equal(place_at(0, cell(4, 41))->cell_count, 1);
}

static void test_more_components_than_the_cap_keeps_the_largest(void **state)
{
    (void)state;
    /* Seven components in ring 6, sizes 1..7, laid out in an order unlike their sizes; two
     * more of size 5 in ring 10 to test ties (the one with the smaller cell index wins). */
    static const uint32_t sizes[7] = {3, 7, 1, 5, 2, 6, 4};
    uint32_t s = 0;
    uint32_t first[7];
    for (int i = 0; i < 7; ++i) {
        first[i] = s;
        set_block(6, 6, s, s + sizes[i] - 1);
        s += sizes[i] + 1;
    }
    set_block(10, 10, 40, 44); /* size 5, seed cell(10, 40) */
    set_block(11, 11, 0, 4);   /* size 5, seed cell(11, 0): a larger index, loses the tie */
    uint32_t cap_before = g_places.dropped_over_cap;
    assert_int_equal(places_recompute(&g_places, 5, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 5), EXPLORE_MAX_PLACES_PER_LANDMARK);
    assert_int_equal(g_places.dropped_over_cap - cap_before, 9 - EXPLORE_MAX_PLACES_PER_LANDMARK);
    assert_int_equal(g_places.dropped_pool_full, 0);
    /* Kept: 7, 6, 5 (ring 6), 5 (ring 10). */
    place_handle_t h;
    assert_int_equal(places_find_cell(&g_places, 5, cell(6, first[1]), &h), EXPLORE_OK);
    assert_int_equal(places_find_cell(&g_places, 5, cell(6, first[5]), &h), EXPLORE_OK);
    assert_int_equal(places_find_cell(&g_places, 5, cell(6, first[3]), &h), EXPLORE_OK);
    assert_int_equal(places_find_cell(&g_places, 5, cell(10, 42), &h), EXPLORE_OK);
    assert_int_equal(places_find_cell(&g_places, 5, cell(11, 2), &h), EXPLORE_ERR_EMPTY);
    assert_int_equal(places_find_cell(&g_places, 5, cell(6, first[6]), &h), EXPLORE_ERR_EMPTY);
    assert_int_equal(places_find_cell(&g_places, 5, cell(6, first[2]), &h), EXPLORE_ERR_EMPTY);
    place_handle_t list[8];
    uint32_t n = 0;
    assert_int_equal(places_list(&g_places, 5, list, 8, &n), EXPLORE_OK);
    assert_int_equal(n, EXPLORE_MAX_PLACES_PER_LANDMARK);
    uint32_t total = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const place_t *p;
        assert_int_equal(places_lookup(&g_places, list[i], &p), EXPLORE_OK);
        total += p->cell_count;
        check_centroid(p);
    }
    assert_int_equal(total, 7 + 6 + 5 + 5);
    assert_int_equal(places_list(&g_places, 5, list, 2, &n), EXPLORE_ERR_FULL);
    assert_int_equal(n, 2);
    /* The same grid gives the same places again. */
    place_t before[EXPLORE_MAX_PLACES];
    memcpy(before, g_places.place, sizeof before);
    assert_int_equal(places_recompute(&g_places, 5, &g_grid, &g_geom), EXPLORE_OK);
    for (uint32_t i = 0; i < EXPLORE_MAX_PLACES; ++i) {
        assert_int_equal(g_places.place[i].landmark, before[i].landmark);
        assert_int_equal(g_places.place[i].cell_count, before[i].cell_count);
        assert_memory_equal(g_places.place[i].cells, before[i].cells, PLACES_CELL_BYTES);
    }
}

static void test_handles_go_stale(void **state)
{
    (void)state;
    set_block(4, 4, 0, 3);
    assert_int_equal(places_recompute(&g_places, 3, &g_grid, &g_geom), EXPLORE_OK);
    place_handle_t h;
    assert_int_equal(places_find_cell(&g_places, 3, cell(4, 1), &h), EXPLORE_OK);
    const place_t *p = NULL;
    assert_int_equal(places_lookup(&g_places, h, &p), EXPLORE_OK);
    /* Recomputing replaces the place, even an identical one. */
    assert_int_equal(places_recompute(&g_places, 3, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_lookup(&g_places, h, &p), EXPLORE_ERR_STALE);
    place_handle_t h2;
    assert_int_equal(places_find_cell(&g_places, 3, cell(4, 1), &h2), EXPLORE_OK);
    assert_int_equal(places_lookup(&g_places, h2, &p), EXPLORE_OK);
    assert_int_equal(places_clear_landmark(&g_places, 3), EXPLORE_OK);
    assert_int_equal(places_lookup(&g_places, h2, &p), EXPLORE_ERR_STALE);
    assert_int_equal(places_used(&g_places), 0);
    h2.index = EXPLORE_MAX_PLACES;
    assert_int_equal(places_lookup(&g_places, h2, &p), EXPLORE_ERR_ARG);
    assert_int_equal(places_lookup(NULL, h, &p), EXPLORE_ERR_ARG);
    assert_int_equal(places_lookup(&g_places, h, NULL), EXPLORE_ERR_ARG);
}

static void test_landmarks_share_the_pool(void **state)
{
    (void)state;
    set_block(2, 3, 0, 5);
    assert_int_equal(places_recompute(&g_places, 0, &g_grid, &g_geom), EXPLORE_OK);
    set_block(9, 9, 30, 33);
    assert_int_equal(places_recompute(&g_places, 1, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 0), 1);
    assert_int_equal(places_count(&g_places, 1), 2);
    assert_int_equal(places_used(&g_places), 3);
    /* Recomputing landmark 1 from an empty grid leaves landmark 0 alone. */
    polar_grid_t empty;
    assert_int_equal(polar_grid_init(&empty), EXPLORE_OK);
    assert_int_equal(places_recompute(&g_places, 1, &empty, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 1), 0);
    assert_int_equal(places_count(&g_places, 0), 1);
    assert_int_equal(place_at(0, cell(3, 5))->cell_count, 12);
    assert_int_equal(places_recompute(&g_places, EXPLORE_MAX_LANDMARKS, &g_grid, &g_geom), EXPLORE_ERR_ARG);
    assert_int_equal(places_recompute(NULL, 0, &g_grid, &g_geom), EXPLORE_ERR_ARG);
    assert_int_equal(places_recompute(&g_places, 0, NULL, &g_geom), EXPLORE_ERR_ARG);
    assert_int_equal(places_recompute(&g_places, 0, &g_grid, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(places_count(&g_places, 0), 1); /* nothing changed */
    assert_int_equal(places_clear_landmark(&g_places, EXPLORE_MAX_LANDMARKS), EXPLORE_ERR_ARG);
    assert_int_equal(places_init(NULL), EXPLORE_ERR_ARG);
}

/* The whole grid one place; a checkerboard (every cell its own component) within the budget. */
static void test_extreme_grids(void **state)
{
    (void)state;
    set_block(0, R - 1, 0, S - 1);
    assert_int_equal(places_recompute(&g_places, 7, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 7), 1);
    const place_t *p = place_at(7, 0);
    assert_int_equal(p->cell_count, EXPLORE_GRID_CELLS);
    assert_true(p->centroid.x_mm >= -1 && p->centroid.x_mm <= 1);
    assert_true(p->centroid.y_mm >= -1 && p->centroid.y_mm <= 1);
    /* A winding path: a serpentine through every ring, one component of maximal depth. */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    for (uint32_t r = 0; r < R; r += 2) {
        set_block(r, r, 0, S - 2);
        if (r + 1 < R) {
            set_place(r + 1, (r / 2) % 2 == 0 ? S - 2 : 0);
        }
    }
    assert_int_equal(places_recompute(&g_places, 7, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 7), 1);
    assert_int_equal(place_at(7, cell(R - 2, 3))->cell_count, (R / 2) * (S - 1) + (R / 2 - 1) + 1);
    /* Checkerboard. */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    for (uint32_t r = 0; r < R; ++r) {
        for (uint32_t s = 0; s < S; ++s) {
            if ((r + s) % 2 == 0) {
                set_place(r, s);
            }
        }
    }
    uint32_t cap_before = g_places.dropped_over_cap;
    assert_int_equal(places_recompute(&g_places, 7, &g_grid, &g_geom), EXPLORE_OK);
    assert_int_equal(places_count(&g_places, 7), EXPLORE_MAX_PLACES_PER_LANDMARK);
    assert_int_equal(g_places.dropped_over_cap - cap_before,
                     EXPLORE_GRID_CELLS / 2 - EXPLORE_MAX_PLACES_PER_LANDMARK);
    /* Ties everywhere: the smallest cell indices win. */
    for (uint32_t i = 0; i < EXPLORE_MAX_PLACES_PER_LANDMARK; ++i) {
        place_handle_t h;
        assert_int_equal(places_find_cell(&g_places, 7, (uint16_t)(2 * i), &h), EXPLORE_OK);
    }
}

int main(void)
{
    printf("sizeof(places_t) %zu (place_t %zu), sizeof(polar_grid_t) %zu\n", sizeof(places_t),
           sizeof(place_t), sizeof(polar_grid_t));
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_one_region_is_one_place, setup),
        cmocka_unit_test_setup(test_region_across_the_sector_seam_is_one_place, setup),
        cmocka_unit_test_setup(test_obstacle_splits_a_region_in_two, setup),
        cmocka_unit_test_setup(test_free_but_not_visible_is_no_place, setup),
        cmocka_unit_test_setup(test_more_components_than_the_cap_keeps_the_largest, setup),
        cmocka_unit_test_setup(test_handles_go_stale, setup),
        cmocka_unit_test_setup(test_landmarks_share_the_pool, setup),
        cmocka_unit_test_setup(test_extreme_grids, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
