/*
 * test_grid_plan.c — the local planner (grid_plan.h) against brute force, and on hand-built
 * scenes.
 *
 * The reference is written here from the cost model of grid_plan.h alone, without the module's
 * code: its own neighbour relation, its own step costs read from the geometry's edges and arcs,
 * its own near-obstacle test (every ring, every sector, no window scan), and Bellman-Ford —
 * relax every move of every cell, sweeping forward and backward, until nothing changes — for the
 * optimum. Random grids are seeded (splitmix64; set EXPLORE_TEST_SEED to replay another seed).
 * Every returned path is checked move by move: neighbours, never an occupied cell, start first, a
 * target last and nowhere before, the step costs summing to cost_mm, waypoints the cell centres.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#define TEST_RNG_DEFAULT_SEED UINT64_C(0x5EED1993)
#include "test_rng.h"

#include "grid_plan.h"
#include "polar_grid.h"

#define RINGS ((uint32_t)EXPLORE_GRID_RINGS)
#define SECTORS ((uint32_t)EXPLORE_GRID_SECTORS)
#define CELLS ((uint32_t)EXPLORE_GRID_CELLS)
#define RANDOM_GRIDS 400L
#define REF_INF UINT64_MAX
#define REF_BLOCKED UINT32_MAX
#define GOLDEN_TIE_HASH_1 UINT64_C(0xb83702fa27b5f509)
#define GOLDEN_TIE_HASH_2 UINT64_C(0x0df507fe2356d02f)

/* ---- generator -------------------------------------------------------------------------- */


static int32_t rnd_range(int32_t lo, int32_t hi)
{
    return lo + (int32_t)rnd_below((uint32_t)(hi - lo + 1));
}

/* ---- scenes ----------------------------------------------------------------------------- */

typedef struct scene {
    polar_geometry_t geom;
    polar_grid_t grid;
    grid_plan_def_t def;
    uint8_t target[GRID_PLAN_CELL_BYTES];
    uint16_t start;
} scene_t;

static scene_t g_sc;
static grid_plan_scratch_t g_scratch;
static grid_plan_path_t g_path;

static uint16_t cell_of(uint32_t ring, uint32_t sector)
{
    return (uint16_t)(ring * SECTORS + sector % SECTORS);
}

static void set_target(scene_t *sc, uint32_t cell)
{
    sc->target[cell / 8u] = (uint8_t)(sc->target[cell / 8u] | (1u << (cell % 8u)));
}

static int in_target(const scene_t *sc, uint32_t cell)
{
    return (sc->target[cell / 8u] >> (cell % 8u)) & 1;
}

static int8_t occ_free(void)
{
    return (int8_t)rnd_range(POLAR_LOGODDS_MIN, POLAR_FREE_MAX);
}

static int8_t occ_occupied(void)
{
    return (int8_t)rnd_range(POLAR_OCCUPIED_MIN, POLAR_LOGODDS_MAX);
}

static int8_t occ_unknown(void)
{
    return (int8_t)rnd_range(POLAR_FREE_MAX + 1, POLAR_OCCUPIED_MIN - 1);
}

/* A scene on the default geometry: every cell free, no target, start 0, default cost model. */
static void scene_free(scene_t *sc)
{
    polar_geometry_def_t gd = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&sc->geom, &gd), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&sc->grid), EXPLORE_OK);
    memset(sc->grid.occ, -20, sizeof sc->grid.occ);
    memset(sc->target, 0, sizeof sc->target);
    sc->def = grid_plan_default_def();
    sc->start = 0u;
}

/* ---- the reference model (grid_plan.h, written out independently) ------------------------ */

static int ref_occupied(const scene_t *sc, uint32_t c)
{
    return sc->grid.occ[c] >= POLAR_OCCUPIED_MIN;
}

static int ref_free(const scene_t *sc, uint32_t c)
{
    return sc->grid.occ[c] <= POLAR_FREE_MAX;
}

/* dir: 0 out (ring + 1), 1 ccw (sector + 1), 2 in (ring - 1), 3 cw (sector - 1). */
static int ref_neighbor(uint32_t c, uint32_t dir, uint32_t *out)
{
    uint32_t k = c / SECTORS;
    uint32_t s = c % SECTORS;
    switch (dir) {
    case 0: if (k + 1u >= RINGS) return 0; *out = (k + 1u) * SECTORS + s; return 1;
    case 1: *out = k * SECTORS + (s + 1u) % SECTORS; return 1;
    case 2: if (k == 0u) return 0; *out = (k - 1u) * SECTORS + s; return 1;
    default: *out = k * SECTORS + (s + SECTORS - 1u) % SECTORS; return 1;
    }
}

static int ref_adjacent(uint32_t a, uint32_t b)
{
    for (uint32_t dir = 0u; dir < 4u; ++dir) {
        uint32_t n;
        if (ref_neighbor(a, dir, &n) && n == b) {
            return 1;
        }
    }
    return 0;
}

/* Free-space length of the move a -> b (neighbours), mm. */
static uint32_t ref_base(const scene_t *sc, uint32_t a, uint32_t b)
{
    uint32_t ka = a / SECTORS;
    uint32_t kb = b / SECTORS;
    if (ka == kb) {
        return (uint32_t)sc->geom.arc_mm[ka];
    }
    uint32_t k = ka < kb ? ka : kb; /* rings k and k + 1: mid radii (e_k + e_k+1)/2, (e_k+1 + e_k+2)/2 */
    return (uint32_t)((sc->geom.edge_mm[k + 2u] - sc->geom.edge_mm[k] + 1) / 2);
}

static uint32_t circ_dist(uint32_t s, uint32_t t)
{
    uint32_t d = s > t ? s - t : t - s;
    return d < SECTORS - d ? d : SECTORS - d;
}

static int ref_ring_reached(const scene_t *sc, uint32_t k, uint32_t j, int64_t r)
{
    const int32_t *e = sc->geom.edge_mm;
    if (j == k) {
        return 1;
    }
    int64_t mid2 = (int64_t)e[k] + e[k + 1u];
    if (j > k) {
        return 2 * (int64_t)e[j] - mid2 < 2 * r;
    }
    return mid2 - 2 * (int64_t)e[j + 1u] < 2 * r;
}

static uint32_t ref_window(const scene_t *sc, uint32_t k, uint32_t j, int64_t r)
{
    int64_t a = sc->geom.arc_mm[k] < sc->geom.arc_mm[j] ? sc->geom.arc_mm[k] : sc->geom.arc_mm[j];
    uint32_t d = 0u;
    while (d + 1u <= SECTORS / 2u && (2 * (int64_t)(d + 1u) - 1) * a < 2 * r) {
        ++d;
    }
    return d;
}

/* The near-obstacle test of grid_plan.h, by looking at every sector of every ring. */
static int ref_near(const scene_t *sc, uint32_t c)
{
    int64_t r = sc->def.clearance_mm;
    if (r <= 0) {
        return 0;
    }
    uint32_t k = c / SECTORS;
    uint32_t s = c % SECTORS;
    for (uint32_t j = 0u; j < RINGS; ++j) {
        int reached = ref_ring_reached(sc, k, j, r);
        uint32_t n = reached ? ref_window(sc, k, j, r) : 0u;
        uint32_t dk = j > k ? j - k : k - j;
        if (!reached && dk != 1u) {
            continue;
        }
        for (uint32_t t = 0u; t < SECTORS; ++t) {
            uint32_t o = j * SECTORS + t;
            if (o == c || !ref_occupied(sc, o)) {
                continue;
            }
            uint32_t d = circ_dist(s, t);
            if ((dk == 0u && d == 1u) || (dk == 1u && d == 0u)) {
                return 1; /* (A) */
            }
            if (reached && d <= n) {
                return 1; /* (B) */
            }
        }
    }
    return 0;
}

typedef struct ref {
    uint8_t near[EXPLORE_GRID_CELLS];
    uint32_t w[EXPLORE_GRID_CELLS][4];  /* cost of the move, or REF_BLOCKED */
    uint64_t dist[EXPLORE_GRID_CELLS];
    uint64_t best;                       /* least cost over the target cells */
} ref_t;

static ref_t g_ref;

/* Cost of the move a -> b under the scene's cost model (b not occupied). */
static uint32_t ref_step(const scene_t *sc, const ref_t *ref, uint32_t a, uint32_t b)
{
    uint32_t f = 100u;
    if (!ref_free(sc, b)) {
        f += sc->def.unknown_cost_pct - 100u;
    }
    if (ref->near[b]) {
        f += sc->def.clearance_cost_pct - 100u;
    }
    return (uint32_t)(((uint64_t)ref_base(sc, a, b) * f + 50u) / 100u);
}

/* Bellman-Ford from the scene's start. */
static void ref_solve(const scene_t *sc, ref_t *ref)
{
    for (uint32_t c = 0u; c < CELLS; ++c) {
        ref->near[c] = (uint8_t)ref_near(sc, c);
    }
    for (uint32_t c = 0u; c < CELLS; ++c) {
        for (uint32_t dir = 0u; dir < 4u; ++dir) {
            uint32_t n;
            ref->w[c][dir] = REF_BLOCKED;
            if (ref_neighbor(c, dir, &n) && !ref_occupied(sc, n)) {
                ref->w[c][dir] = ref_step(sc, ref, c, n);
            }
        }
        ref->dist[c] = REF_INF;
    }
    ref->dist[sc->start] = 0u;
    int changed = 1;
    for (uint32_t sweep = 0u; sweep <= CELLS && changed; ++sweep) {
        changed = 0;
        for (uint32_t i = 0u; i < CELLS; ++i) {
            uint32_t c = (sweep & 1u) ? CELLS - 1u - i : i;
            if (ref->dist[c] == REF_INF) {
                continue;
            }
            for (uint32_t dir = 0u; dir < 4u; ++dir) {
                uint32_t n;
                if (ref->w[c][dir] == REF_BLOCKED || !ref_neighbor(c, dir, &n)) {
                    continue;
                }
                uint64_t d = ref->dist[c] + ref->w[c][dir];
                if (d < ref->dist[n]) {
                    ref->dist[n] = d;
                    changed = 1;
                }
            }
        }
    }
    assert_false(changed);
    ref->best = REF_INF;
    for (uint32_t c = 0u; c < CELLS; ++c) {
        if (in_target(sc, c) && ref->dist[c] < ref->best) {
            ref->best = ref->dist[c];
        }
    }
}

/* ---- checking a result ------------------------------------------------------------------ */

static explore_status_t plan(const scene_t *sc, uint32_t budget, grid_plan_path_t *out)
{
    return grid_plan_shortest(&g_scratch, &sc->def, &sc->geom, &sc->grid, sc->start, sc->target,
                              budget, out);
}

/* Check a path (EXPLORE_OK or the prefix of EXPLORE_ERR_FULL) against the scene and the
 * reference; returns the cost of the waypoints given. */
static uint64_t check_path(const scene_t *sc, const ref_t *ref, explore_status_t st,
                           const grid_plan_path_t *p)
{
    assert_true(p->count >= 1u && p->count <= EXPLORE_MAX_WAYPOINTS);
    if (st == EXPLORE_OK) {
        assert_int_equal(p->path_cells, p->count);
        assert_true(in_target(sc, p->cells[p->count - 1u]));
    } else {
        assert_int_equal(st, EXPLORE_ERR_FULL);
        assert_int_equal(p->count, EXPLORE_MAX_WAYPOINTS);
        assert_true(p->path_cells > EXPLORE_MAX_WAYPOINTS);
    }
    assert_int_equal(p->cells[0], sc->start);
    uint64_t cost = 0u;
    uint64_t length = 0u;
    for (uint32_t i = 0u; i < p->count; ++i) {
        uint32_t c = p->cells[i];
        assert_true(c < CELLS);
        geom_point_t centre;
        assert_int_equal(polar_cell_center(&sc->geom, (uint16_t)c, &centre), EXPLORE_OK);
        assert_int_equal(p->points[i].x_mm, centre.x_mm);
        assert_int_equal(p->points[i].y_mm, centre.y_mm);
        if (sc->geom.edge_mm[1] == POLAR_DEFAULT_FIRST_RING_MM) {
            /* Only where the rounded centre is far enough from the landmark to stay inside its
             * sector (with a first ring below ~22 mm, ring 0's centres at <= 10 mm do not). */
            uint16_t back = POLAR_NO_CELL;
            assert_int_equal(polar_point_to_cell(&sc->geom, p->points[i], &back), EXPLORE_OK);
            assert_int_equal(back, c);
        }
        if (i + 1u < p->count || st != EXPLORE_OK) {
            assert_false(in_target(sc, c)); /* the search stops at the first target cell */
        }
        if (i > 0u) {
            uint32_t prev = p->cells[i - 1u];
            assert_true(ref_adjacent(prev, c));
            assert_false(ref_occupied(sc, c));
            cost += ref_step(sc, ref, prev, c);
            length += ref_base(sc, prev, c);
            assert_true(cost == ref->dist[c]); /* every prefix of a cheapest path is cheapest */
        }
    }
    assert_true(p->cost_mm == ref->best);
    if (st == EXPLORE_OK) {
        assert_true(cost == p->cost_mm);
        assert_true(length == p->length_mm);
    } else {
        assert_true(cost <= p->cost_mm && length <= p->length_mm);
    }
    return cost;
}

static int path_has(const grid_plan_path_t *p, uint32_t cell)
{
    for (uint32_t i = 0u; i < p->count; ++i) {
        if (p->cells[i] == cell) {
            return 1;
        }
    }
    return 0;
}

/* ---- random scenes ---------------------------------------------------------------------- */

static void random_geometry(scene_t *sc)
{
    polar_geometry_def_t gd = polar_geometry_default_def();
    if (rnd_below(6) == 0u) {
        gd.first_ring_mm = rnd_range(POLAR_MIN_FIRST_RING_MM, 400);
        gd.outer_radius_mm = gd.first_ring_mm * (int32_t)RINGS + rnd_range(0, 20000);
    }
    assert_int_equal(polar_geometry_init(&sc->geom, &gd), EXPLORE_OK);
}

static uint16_t pct(void)
{
    switch (rnd_below(4)) {
    case 0: return 100u;
    case 1: return 200u;
    case 2: return GRID_PLAN_MAX_COST_PCT;
    default: return (uint16_t)rnd_range(GRID_PLAN_MIN_COST_PCT, GRID_PLAN_MAX_COST_PCT);
    }
}

static void random_grid(scene_t *sc)
{
    uint32_t p_occ = rnd_below(45);
    uint32_t p_unk = rnd_below(60);
    for (uint32_t c = 0u; c < CELLS; ++c) {
        uint32_t r = rnd_below(100);
        sc->grid.occ[c] = r < p_occ ? occ_occupied() : r < p_occ + p_unk ? occ_unknown() : occ_free();
        sc->grid.vis[c] = 0;
    }
    /* A few walls, radial or angular. */
    uint32_t walls = rnd_below(5);
    for (uint32_t w = 0u; w < walls; ++w) {
        uint32_t k = rnd_below(RINGS);
        uint32_t s = rnd_below(SECTORS);
        uint32_t len = 1u + rnd_below(20);
        int radial = (int)rnd_below(2);
        for (uint32_t i = 0u; i < len; ++i) {
            uint32_t kk = radial ? k + i : k;
            if (kk >= RINGS) {
                break;
            }
            sc->grid.occ[cell_of(kk, radial ? s : s + i)] = occ_occupied();
        }
    }
}

/* A rectangle of rings [k0, k0 + h) by sectors [s0, s0 + w) (wrapping), as the target. */
static void target_region(scene_t *sc, uint32_t k0, uint32_t h, uint32_t s0, uint32_t w)
{
    for (uint32_t k = k0; k < k0 + h && k < RINGS; ++k) {
        for (uint32_t s = 0u; s < w; ++s) {
            set_target(sc, cell_of(k, s0 + s));
        }
    }
}

static void random_target(scene_t *sc, int *enclosed)
{
    memset(sc->target, 0, sizeof sc->target);
    *enclosed = 0;
    switch (rnd_below(6)) {
    case 0:
        set_target(sc, rnd_below(CELLS));
        break;
    case 1: {
        uint32_t n = 1u + rnd_below(12);
        for (uint32_t i = 0u; i < n; ++i) {
            set_target(sc, rnd_below(CELLS));
        }
        break;
    }
    case 2:
    case 3: /* an intersection region: a block of cells */
        target_region(sc, rnd_below(RINGS), 1u + rnd_below(4), rnd_below(SECTORS), 1u + rnd_below(8));
        break;
    case 4: { /* a block walled in by occupied cells: unreachable unless the start is inside */
        uint32_t k0 = 2u + rnd_below(RINGS - 6u);
        uint32_t h = 1u + rnd_below(3);
        uint32_t s0 = rnd_below(SECTORS);
        uint32_t w = 1u + rnd_below(10);
        for (uint32_t k = k0 - 1u; k <= k0 + h; ++k) {
            for (uint32_t s = 0u; s < w + 2u; ++s) {
                sc->grid.occ[cell_of(k, s0 + SECTORS - 1u + s)] = occ_occupied();
            }
        }
        target_region(sc, k0, h, s0, w);
        for (uint32_t k = k0; k < k0 + h; ++k) {
            for (uint32_t s = 0u; s < w; ++s) {
                sc->grid.occ[cell_of(k, s0 + s)] = occ_free();
            }
        }
        /* start outside the block and its wall */
        uint32_t st;
        do {
            st = rnd_below(CELLS);
        } while (st / SECTORS + 1u >= k0 && st / SECTORS <= k0 + h &&
                 circ_dist(st % SECTORS, (s0 + w / 2u) % SECTORS) <= w / 2u + 2u);
        sc->start = (uint16_t)st;
        *enclosed = 1;
        return;
    }
    default: /* the start inside the target */
        target_region(sc, rnd_below(RINGS), 1u + rnd_below(3), rnd_below(SECTORS), 1u + rnd_below(6));
        break;
    }
    sc->start = (uint16_t)rnd_below(CELLS);
    if (rnd_below(8) == 0u) {
        set_target(sc, sc->start);
    }
}

static void test_random_grids_match_bellman_ford(void **state)
{
    (void)state;
    rng_start(__func__);
    long counts[8] = {0};
    long budget_checks = 0;
    for (long t = 0; t < RANDOM_GRIDS; ++t) {
        scene_t *sc = &g_sc;
        random_geometry(sc);
        random_grid(sc);
        int enclosed;
        random_target(sc, &enclosed);
        sc->def.unknown_cost_pct = pct();
        sc->def.clearance_cost_pct = pct();
        switch (rnd_below(4)) {
        case 0: sc->def.clearance_mm = 0; break;
        case 1: sc->def.clearance_mm = GRID_PLAN_DEFAULT_CLEARANCE_MM; break;
        default: sc->def.clearance_mm = rnd_range(1, 1500); break;
        }
        ref_solve(sc, &g_ref);

        memset(&g_path, 0xA5, sizeof g_path);
        explore_status_t st = plan(sc, 0u, &g_path);
        uint32_t settled = g_scratch.settled;
        counts[-st] += 1;
        if (g_ref.best == REF_INF) {
            assert_int_equal(st, EXPLORE_ERR_EMPTY);
        } else {
            assert_true(st == EXPLORE_OK || st == EXPLORE_ERR_FULL);
            check_path(sc, &g_ref, st, &g_path);
        }
        if (enclosed && !in_target(sc, sc->start)) {
            assert_int_equal(st, EXPLORE_ERR_EMPTY);
        }
        assert_true(settled >= 1u && settled <= CELLS);

        /* The budget: exactly the cells that were settled gives the same answer; one fewer
         * runs out (the next cell to settle is still in the heap). */
        if (rnd_below(3) == 0u) {
            static grid_plan_path_t again;
            memset(&again, 0xA5, sizeof again);
            assert_int_equal(plan(sc, settled, &again), st);
            assert_int_equal(g_scratch.settled, settled);
            if (st != EXPLORE_ERR_EMPTY) {
                assert_memory_equal(&again, &g_path, sizeof again);
            }
            if (settled > 1u) {
                memset(&again, 0x5A, sizeof again);
                static grid_plan_path_t untouched;
                memcpy(&untouched, &again, sizeof again);
                assert_int_equal(plan(sc, settled - 1u, &again), EXPLORE_ERR_OVERFLOW);
                assert_int_equal(g_scratch.settled, settled - 1u);
                assert_memory_equal(&again, &untouched, sizeof again);
            }
            ++budget_checks;
        }
    }
    print_message("random grids: %ld ok, %ld full, %ld empty; %ld budget checks\n",
                  counts[0], counts[-EXPLORE_ERR_FULL], counts[-EXPLORE_ERR_EMPTY], budget_checks);
    assert_true(counts[0] >= RANDOM_GRIDS / 3);
    assert_true(counts[-EXPLORE_ERR_EMPTY] >= RANDOM_GRIDS / 20);
    assert_int_equal(counts[0] + counts[-EXPLORE_ERR_FULL] + counts[-EXPLORE_ERR_EMPTY], RANDOM_GRIDS);
}

/* ---- hand-built scenes ------------------------------------------------------------------ */

/* Sum of the radial steps from ring k0 out to ring k1 in one sector, free cells. */
static uint32_t radial_cost(const scene_t *sc, uint32_t k0, uint32_t k1)
{
    uint32_t sum = 0u;
    for (uint32_t k = k0; k < k1; ++k) {
        sum += (uint32_t)((sc->geom.edge_mm[k + 2u] - sc->geom.edge_mm[k] + 1) / 2);
    }
    return sum;
}

static void test_wall_forces_detour(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->def.clearance_mm = 0;
    sc->start = cell_of(4, 15);
    set_target(sc, cell_of(12, 15));

    /* No wall: straight out along sector 15. */
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_int_equal(g_path.count, 9);
    assert_int_equal(g_path.cost_mm, radial_cost(sc, 4, 12));
    for (uint32_t i = 0u; i < g_path.count; ++i) {
        assert_int_equal(g_path.cells[i], cell_of(4u + i, 15));
    }

    /* A wall two rings thick across sectors 10..20: the path goes round one end of it. */
    for (uint32_t k = 8u; k <= 9u; ++k) {
        for (uint32_t s = 10u; s <= 20u; ++s) {
            sc->grid.occ[cell_of(k, s)] = 40;
        }
    }
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_true(g_path.cost_mm > radial_cost(sc, 4, 12));
    int crossed = 0;
    for (uint32_t i = 0u; i < g_path.count; ++i) {
        uint32_t k = g_path.cells[i] / SECTORS;
        uint32_t s = g_path.cells[i] % SECTORS;
        if (k == 8u || k == 9u) {
            assert_true(s < 10u || s > 20u);
            crossed = 1;
        }
    }
    assert_true(crossed);

    /* The same wall with clearance on: still round it, never into the wall. */
    sc->def = grid_plan_default_def();
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
}

static void test_seam_is_crossed_when_shorter(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->def.clearance_mm = 0;
    sc->start = cell_of(10, 2);
    set_target(sc, cell_of(10, 61));
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    static const uint32_t want[] = {2, 1, 0, 63, 62, 61};
    assert_int_equal(g_path.count, 6);
    for (uint32_t i = 0u; i < 6u; ++i) {
        assert_int_equal(g_path.cells[i], cell_of(10, want[i]));
    }
    assert_int_equal(g_path.cost_mm, 5u * (uint32_t)sc->geom.arc_mm[10]);

    /* And the other way round. */
    memset(sc->target, 0, sizeof sc->target);
    sc->start = cell_of(10, 61);
    set_target(sc, cell_of(10, 2));
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    for (uint32_t i = 0u; i < 6u; ++i) {
        assert_int_equal(g_path.cells[i], cell_of(10, want[5u - i]));
    }

    /* Blocking the seam sends the path the long way (or inwards), at a higher cost. */
    for (uint32_t k = 0u; k < RINGS; ++k) {
        sc->grid.occ[cell_of(k, 0)] = 40;
    }
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_true(g_path.cost_mm > 5u * (uint32_t)sc->geom.arc_mm[10]);
    for (uint32_t k = 0u; k < RINGS; ++k) {
        assert_false(path_has(&g_path, cell_of(k, 0)));
    }
}

static void test_unknown_cells_cost_their_penalty(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->def.clearance_mm = 0;
    sc->start = cell_of(4, 15);
    set_target(sc, cell_of(11, 15));
    for (uint32_t k = 6u; k <= 9u; ++k) {
        for (uint32_t s = 5u; s <= 25u; ++s) {
            sc->grid.occ[cell_of(k, s)] = 0; /* never seen */
        }
    }
    /* At 100 % unknown costs like free: straight through. */
    sc->def.unknown_cost_pct = 100u;
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_int_equal(g_path.cost_mm, radial_cost(sc, 4, 11));
    assert_int_equal(g_path.length_mm, radial_cost(sc, 4, 11));

    /* At the default 200 % the straight path costs the 5 unknown steps twice. */
    sc->def.unknown_cost_pct = 200u;
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_true(g_path.cost_mm > radial_cost(sc, 4, 11));

    /* At 2000 % the path goes round the unknown block on known free cells. */
    sc->def.unknown_cost_pct = GRID_PLAN_MAX_COST_PCT;
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    for (uint32_t i = 0u; i < g_path.count; ++i) {
        assert_true(sc->grid.occ[g_path.cells[i]] <= POLAR_FREE_MAX);
    }
    assert_true(g_path.length_mm > radial_cost(sc, 4, 11));
}

static void test_clearance_keeps_away_from_obstacles(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    uint32_t obstacle = cell_of(12, 20);
    sc->grid.occ[obstacle] = 40;
    sc->start = cell_of(12, 16);
    set_target(sc, cell_of(12, 24));

    /* Without clearance the cheapest path hugs the obstacle. */
    sc->def.clearance_mm = 0;
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    int hugs = 0;
    for (uint32_t i = 0u; i < g_path.count; ++i) {
        hugs |= ref_adjacent(g_path.cells[i], obstacle);
    }
    assert_true(hugs);

    /* In ring 12 (arc 543 mm, width 650 mm) a 200 mm robot reaches no other cell: only the four
     * 4-neighbours of the obstacle are near it. With a high penalty none of them is used. */
    sc->def.clearance_mm = 200;
    sc->def.clearance_cost_pct = GRID_PLAN_MAX_COST_PCT;
    ref_solve(sc, &g_ref);
    uint32_t near = 0u;
    for (uint32_t c = 0u; c < CELLS; ++c) {
        near += g_ref.near[c];
        assert_int_equal(g_ref.near[c], c != obstacle && ref_adjacent(c, obstacle));
    }
    assert_int_equal(near, 4u);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    for (uint32_t i = 0u; i < g_path.count; ++i) {
        assert_false(g_ref.near[g_path.cells[i]]);
    }

    /* Nearer the landmark the window spans several sectors: in ring 3 (arc 101 mm) two sectors
     * either side, and rings 2 and 4 (gaps 175 mm < 200 mm) are reached too. */
    scene_free(sc);
    sc->grid.occ[cell_of(3, 30)] = 40;
    sc->def.clearance_mm = 200;
    sc->start = cell_of(3, 20);
    set_target(sc, cell_of(3, 40));
    ref_solve(sc, &g_ref);
    assert_true(g_ref.near[cell_of(3, 28)] && g_ref.near[cell_of(3, 32)]);
    assert_false(g_ref.near[cell_of(3, 27)] || g_ref.near[cell_of(3, 33)]);
    assert_true(g_ref.near[cell_of(4, 30)] && g_ref.near[cell_of(2, 30)]);
    assert_false(g_ref.near[cell_of(5, 30)]);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
}

static void test_long_path_is_full_with_a_prefix(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->def.clearance_mm = 0;
    /* A serpentine: ring 15 sectors 0..62, ring 14 sector 62, ring 13 sectors 62..0; the rest
     * occupied. From (15, 0) to (13, 0) that is 63 + 1 + 63 = 127 cells. */
    memset(sc->grid.occ, 40, sizeof sc->grid.occ);
    for (uint32_t s = 0u; s <= 62u; ++s) {
        sc->grid.occ[cell_of(15, s)] = -20;
        sc->grid.occ[cell_of(13, s)] = -20;
    }
    sc->grid.occ[cell_of(14, 62)] = -20;
    sc->start = cell_of(15, 0);
    set_target(sc, cell_of(13, 0));
    ref_solve(sc, &g_ref);
    memset(&g_path, 0, sizeof g_path);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_FULL);
    check_path(sc, &g_ref, EXPLORE_ERR_FULL, &g_path);
    assert_int_equal(g_path.path_cells, 127);
    assert_int_equal(g_path.count, EXPLORE_MAX_WAYPOINTS);
    for (uint32_t i = 0u; i < 63u && i < g_path.count; ++i) {
        assert_int_equal(g_path.cells[i], cell_of(15, i));
    }
    assert_int_equal(g_path.cells[63], cell_of(14, 62));
    assert_int_equal(g_path.cost_mm, 62u * (uint32_t)sc->geom.arc_mm[15] +
                                         62u * (uint32_t)sc->geom.arc_mm[13] +
                                         radial_cost(sc, 13, 15));
}

static void test_unreachable_targets_are_empty(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->start = cell_of(3, 3);
    static grid_plan_path_t untouched;
    memset(&g_path, 0x77, sizeof g_path);
    memcpy(&untouched, &g_path, sizeof g_path);

    /* Empty target set. */
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_EMPTY);
    assert_int_equal(g_scratch.settled, 0u);

    /* An occupied target cell. */
    set_target(sc, cell_of(9, 40));
    sc->grid.occ[cell_of(9, 40)] = 10;
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_EMPTY);
    assert_int_equal(g_scratch.settled, CELLS - 1u); /* every other cell was searched */

    /* A free target walled in. */
    sc->grid.occ[cell_of(9, 40)] = -20;
    for (uint32_t k = 8u; k <= 10u; ++k) {
        for (uint32_t s = 39u; s <= 41u; ++s) {
            if (k != 9u || s != 40u) {
                sc->grid.occ[cell_of(k, s)] = 64;
            }
        }
    }
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_EMPTY);
    /* A start walled in, the target outside. */
    sc->start = cell_of(9, 40);
    memset(sc->target, 0, sizeof sc->target);
    set_target(sc, cell_of(3, 3));
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_EMPTY);
    assert_int_equal(g_scratch.settled, 1u);
    assert_memory_equal(&g_path, &untouched, sizeof g_path);

    /* Ring 0 does not connect across the centre: with sector 10 walled off on both sides from
     * ring 0 outwards, cell (0, 10) cannot reach (0, 42) the short way through the landmark. */
    scene_free(sc);
    for (uint32_t k = 0u; k < RINGS; ++k) {
        sc->grid.occ[cell_of(k, 9)] = 40;
        sc->grid.occ[cell_of(k, 11)] = 40;
    }
    sc->grid.occ[cell_of(1, 10)] = 40;
    sc->start = cell_of(0, 10);
    set_target(sc, cell_of(0, 42));
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_ERR_EMPTY);
}

static void test_start_cell(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);

    /* Start in the target: the one-cell path, whatever the start cell holds. */
    static const int8_t values[] = {-40, 0, 9, 10, 64};
    for (uint32_t i = 0u; i < sizeof values; ++i) {
        memset(sc->target, 0, sizeof sc->target);
        sc->start = cell_of(7, 33);
        sc->grid.occ[sc->start] = values[i];
        set_target(sc, sc->start);
        set_target(sc, cell_of(7, 34));
        assert_int_equal(plan(sc, 1u, &g_path), EXPLORE_OK);
        assert_int_equal(g_path.count, 1);
        assert_int_equal(g_path.path_cells, 1);
        assert_int_equal(g_path.cells[0], sc->start);
        assert_int_equal(g_path.cost_mm, 0);
        assert_int_equal(g_path.length_mm, 0);
        assert_int_equal(g_scratch.settled, 1u);
        geom_point_t centre;
        assert_int_equal(polar_cell_center(&sc->geom, sc->start, &centre), EXPLORE_OK);
        assert_int_equal(g_path.points[0].x_mm, centre.x_mm);
        assert_int_equal(g_path.points[0].y_mm, centre.y_mm);
    }

    /* An occupied start (the robot bumped into what it now marks occupied) is left normally. */
    memset(sc->target, 0, sizeof sc->target);
    sc->grid.occ[sc->start] = 64;
    set_target(sc, cell_of(7, 36));
    ref_solve(sc, &g_ref);
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    check_path(sc, &g_ref, EXPLORE_OK, &g_path);
    assert_int_equal(g_path.count, 4);
}

static void test_budget_stops_early(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->start = cell_of(2, 0);
    set_target(sc, cell_of(15, 32));
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    uint32_t full = g_scratch.settled;
    assert_true(full > 100u);

    static grid_plan_path_t untouched;
    memset(&g_path, 0x3C, sizeof g_path);
    memcpy(&untouched, &g_path, sizeof g_path);
    for (uint32_t budget = 1u; budget < full; budget += 37u) {
        assert_int_equal(plan(sc, budget, &g_path), EXPLORE_ERR_OVERFLOW);
        assert_int_equal(g_scratch.settled, budget);
        assert_memory_equal(&g_path, &untouched, sizeof g_path);
    }
    assert_int_equal(plan(sc, full, &g_path), EXPLORE_OK);
    assert_int_equal(plan(sc, CELLS * 4u, &g_path), EXPLORE_OK);
    assert_int_equal(g_scratch.settled, full);

    /* A budget that runs out just as the reachable cells do: nothing left, so EMPTY. */
    scene_free(sc);
    memset(sc->grid.occ, 40, sizeof sc->grid.occ);
    sc->grid.occ[cell_of(5, 5)] = -20;
    sc->grid.occ[cell_of(5, 6)] = -20;
    sc->start = cell_of(5, 5);
    set_target(sc, cell_of(9, 9));
    assert_int_equal(plan(sc, 2u, &g_path), EXPLORE_ERR_EMPTY);
    assert_int_equal(plan(sc, 1u, &g_path), EXPLORE_ERR_OVERFLOW);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    set_target(sc, 5u);
    grid_plan_def_t d = grid_plan_default_def();
    assert_int_equal(d.unknown_cost_pct, GRID_PLAN_DEFAULT_UNKNOWN_COST_PCT);
    assert_int_equal(d.clearance_cost_pct, GRID_PLAN_DEFAULT_CLEARANCE_COST_PCT);
    assert_int_equal(d.clearance_mm, GRID_PLAN_DEFAULT_CLEARANCE_MM);

    grid_plan_scratch_t *s = &g_scratch;
    grid_plan_path_t *p = &g_path;
    const polar_geometry_t *g = &sc->geom;
    const polar_grid_t *gr = &sc->grid;
    const uint8_t *t = sc->target;
    s->settled = 1234u;
    assert_int_equal(grid_plan_shortest(NULL, &d, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, NULL, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, NULL, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, g, NULL, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, g, gr, 0u, NULL, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, g, gr, 0u, t, 0u, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, g, gr, (uint16_t)CELLS, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_shortest(s, &d, g, gr, POLAR_NO_CELL, t, 0u, p), EXPLORE_ERR_ARG);
    grid_plan_def_t bad = d;
    bad.unknown_cost_pct = 99u;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    bad = d;
    bad.unknown_cost_pct = GRID_PLAN_MAX_COST_PCT + 1u;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    bad = d;
    bad.clearance_cost_pct = 0u;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    bad = d;
    bad.clearance_mm = -1;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    bad = d;
    bad.clearance_mm = POLAR_MAX_OUTER_RADIUS_MM + 1;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    polar_geometry_t zero;
    memset(&zero, 0, sizeof zero);
    assert_int_equal(grid_plan_shortest(s, &d, &zero, gr, 0u, t, 0u, p), EXPLORE_ERR_ARG);
    assert_int_equal(s->settled, 1234u); /* argument errors leave the scratch alone */

    /* The limits themselves are accepted. */
    bad = d;
    bad.unknown_cost_pct = GRID_PLAN_MAX_COST_PCT;
    bad.clearance_cost_pct = GRID_PLAN_MIN_COST_PCT;
    bad.clearance_mm = POLAR_MAX_OUTER_RADIUS_MM;
    assert_int_equal(grid_plan_shortest(s, &bad, g, gr, 0u, t, 0u, p), EXPLORE_OK);
}

static void test_next_waypoint(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->def.clearance_mm = 0;
    sc->start = cell_of(10, 2);
    set_target(sc, cell_of(10, 61));
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    assert_int_equal(g_path.count, 6);
    uint16_t next = 999u;
    const geom_point_t *w = g_path.points;

    /* Away from every waypoint: keep heading for the current one. */
    geom_point_t far = {0, 0};
    assert_int_equal(grid_plan_next_waypoint(&g_path, 0u, far, 100u, &next), EXPLORE_OK);
    assert_int_equal(next, 0);
    assert_int_equal(grid_plan_next_waypoint(&g_path, 3u, far, 100u, &next), EXPLORE_OK);
    assert_int_equal(next, 3);

    /* On waypoint 1, heading for 1: the next is 2. Exactly at the reach radius counts. */
    geom_point_t at1 = {w[1].x_mm + 30, w[1].y_mm - 40}; /* 50 mm away */
    assert_int_equal(grid_plan_next_waypoint(&g_path, 1u, at1, 50u, &next), EXPLORE_OK);
    assert_int_equal(next, 2);
    assert_int_equal(grid_plan_next_waypoint(&g_path, 1u, at1, 49u, &next), EXPLORE_OK);
    assert_int_equal(next, 1);
    /* Heading for 0 but already on 1: 0 is not reached, so 0 it stays (in order only). */
    assert_int_equal(grid_plan_next_waypoint(&g_path, 0u, at1, 50u, &next), EXPLORE_OK);
    assert_int_equal(next, 0);

    /* A reach radius wider than the spacing passes several at once, in order. */
    assert_int_equal(grid_plan_next_waypoint(&g_path, 1u, w[2], 500u, &next), EXPLORE_OK);
    assert_int_equal(next, 4); /* 1, 2, 3 within 500 mm of waypoint 2 (arc 422 mm), 4 not */

    /* On the goal: count, the path is done; a current beyond count gives count. */
    assert_int_equal(grid_plan_next_waypoint(&g_path, 5u, w[5], 0u, &next), EXPLORE_OK);
    assert_int_equal(next, 6);
    assert_int_equal(grid_plan_next_waypoint(&g_path, 40u, far, 0u, &next), EXPLORE_OK);
    assert_int_equal(next, 6);

    /* Extreme coordinates do not overflow. */
    geom_point_t corner = {INT32_MIN, INT32_MAX};
    assert_int_equal(grid_plan_next_waypoint(&g_path, 0u, corner, UINT32_MAX, &next), EXPLORE_OK);
    assert_int_equal(next, 6);
    assert_int_equal(grid_plan_next_waypoint(&g_path, 0u, corner, 1000u, &next), EXPLORE_OK);
    assert_int_equal(next, 0);

    next = 999u;
    assert_int_equal(grid_plan_next_waypoint(NULL, 0u, far, 1u, &next), EXPLORE_ERR_ARG);
    assert_int_equal(grid_plan_next_waypoint(&g_path, 0u, far, 1u, NULL), EXPLORE_ERR_ARG);
    grid_plan_path_t empty = g_path;
    empty.count = 0u;
    assert_int_equal(grid_plan_next_waypoint(&empty, 0u, far, 1u, &next), EXPLORE_ERR_ARG);
    empty.count = EXPLORE_MAX_WAYPOINTS + 1u;
    assert_int_equal(grid_plan_next_waypoint(&empty, 0u, far, 1u, &next), EXPLORE_ERR_ARG);
    assert_int_equal(next, 999u);
}

static uint64_t path_hash(const grid_plan_path_t *p)
{
    uint64_t h = UINT64_C(1469598103934665603);
    for (uint32_t i = 0u; i < p->count; ++i) {
        h = (h ^ p->cells[i]) * UINT64_C(1099511628211);
    }
    return (h ^ p->cost_mm) * UINT64_C(1099511628211);
}

/* Among equally cheap paths the rule of grid_plan.h picks one, the same on every platform: pinned
 * here by hash. (2, 0) -> (15, 32) is symmetric: clockwise and counter-clockwise cost the same. */
static void test_ties_are_deterministic(void **state)
{
    (void)state;
    scene_t *sc = &g_sc;
    scene_free(sc);
    sc->start = cell_of(2, 0);
    set_target(sc, cell_of(15, 32));
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    uint64_t h1 = path_hash(&g_path);
    uint32_t first_sector = g_path.cells[1] % SECTORS;

    /* Its mirror image (sector s -> -s) is another path of the same cost: the tie is real. */
    ref_solve(sc, &g_ref);
    assert_true(g_ref.best == g_path.cost_mm);
    uint64_t mirror_cost = 0u;
    int differs = 0;
    for (uint32_t i = 1u; i < g_path.count; ++i) {
        uint32_t a = g_path.cells[i - 1u];
        uint32_t b = g_path.cells[i];
        uint32_t ma = cell_of(a / SECTORS, SECTORS - a % SECTORS);
        uint32_t mb = cell_of(b / SECTORS, SECTORS - b % SECTORS);
        assert_true(ref_adjacent(ma, mb));
        mirror_cost += ref_step(sc, &g_ref, ma, mb);
        differs |= mb != b;
    }
    assert_true(mirror_cost == g_path.cost_mm);
    assert_true(differs);

    /* A random scene from a fixed seed. */
    g_rng = UINT64_C(0x1993);
    random_grid(sc);
    sc->grid.occ[sc->start] = -20;
    assert_int_equal(plan(sc, 0u, &g_path), EXPLORE_OK);
    uint64_t h2 = path_hash(&g_path);
    print_message("tie hashes 0x%016llx (first step to sector %u), 0x%016llx\n",
                  (unsigned long long)h1, first_sector, (unsigned long long)h2);
    assert_true(h1 == GOLDEN_TIE_HASH_1);
    assert_true(h2 == GOLDEN_TIE_HASH_2);
}

static void test_sizes(void **state)
{
    (void)state;
    print_message("sizeof(grid_plan_scratch_t) = %zu, sizeof(grid_plan_path_t) = %zu\n",
                  sizeof(grid_plan_scratch_t), sizeof(grid_plan_path_t));
    assert_true(sizeof(grid_plan_scratch_t) <= 9u * 1024u);
    assert_true(sizeof(grid_plan_scratch_t) >= 8u * CELLS); /* dist + heap + pos, no less */
}

int main(void)
{
    rng_seed_from_env();
    printf("seed 0x%llx\n", (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_grids_match_bellman_ford),
        cmocka_unit_test(test_wall_forces_detour),
        cmocka_unit_test(test_seam_is_crossed_when_shorter),
        cmocka_unit_test(test_unknown_cells_cost_their_penalty),
        cmocka_unit_test(test_clearance_keeps_away_from_obstacles),
        cmocka_unit_test(test_long_path_is_full_with_a_prefix),
        cmocka_unit_test(test_unreachable_targets_are_empty),
        cmocka_unit_test(test_start_cell),
        cmocka_unit_test(test_budget_stops_early),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_next_waypoint),
        cmocka_unit_test(test_ties_are_deterministic),
        cmocka_unit_test(test_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
