/*
 * test_polar_grid.c — the local map of one landmark: geometry, lookups, beam, visibility and
 * sight-line updates, on hand-built scenes at the default configuration (16 rings × 64 sectors, 8 m).
 *
 * The scenes put the robot at exact poses (or pose boxes of chosen widths) and check the exact
 * set of cells each update changes, and by how much, against the rule stated in polar_grid.h.
 * Lookup properties use seeded random points (EXPLORE_TEST_SEED replays another seed); the cells'
 * true regions are sampled in long double with the tests' reference trigonometry.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#define TEST_RNG_DEFAULT_SEED UINT64_C(0x9017A1993)
#include "test_rng.h"

#include "geom.h"
#include "interval.h"
#include "polar_grid.h"
#include "trig.h"

#define S EXPLORE_GRID_SECTORS
#define R EXPLORE_GRID_RINGS
#define INF INTERVAL_INF
#define CELLS_TOTAL EXPLORE_GRID_CELLS

/* ---- generator -------------------------------------------------------------------------- */


static int64_t rnd_range(int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)hi - (uint64_t)lo + 1u;
    return (int64_t)((uint64_t)lo + rnd() % span);
}

/* Reference sin / cos of a real BAM angle (tests/core/ref_trig.c is linked by test_geom only,
 * so this file carries its own short series: exact reduction to an eighth of a turn). */
static const long double k_pi = 3.141592653589793238462643383279502884L;

static void ref_sincos(long double t, long double *s, long double *c)
{
    long long q = (long long)(t / 8192.0L);
    if ((long double)q * 8192.0L > t) {
        --q;
    }
    long double r = (t - (long double)q * 8192.0L) * k_pi / 32768.0L; /* [0, π/4) */
    int oct = (int)(((q % 8) + 8) % 8);
    if (oct & 1) {
        r = k_pi / 4.0L - r; /* odd octants run backwards */
    }
    long double x2 = r * r;
    long double ts = r;
    long double tc = 1.0L;
    long double ss = 0.0L;
    long double cc = 0.0L;
    for (int n = 0; n < 14; ++n) {
        ss += ts;
        cc += tc;
        ts *= -x2 / (long double)((2 * n + 2) * (2 * n + 3));
        tc *= -x2 / (long double)((2 * n + 1) * (2 * n + 2));
    }
    /* Angle = oct·45° ± r: map (sin r, cos r) by the octant. */
    long double sv;
    long double cv;
    switch (oct) {
    case 0: sv = ss; cv = cc; break;
    case 1: sv = cc; cv = ss; break;      /* 90° - r */
    case 2: sv = cc; cv = -ss; break;     /* 90° + r */
    case 3: sv = ss; cv = -cc; break;     /* 180° - r */
    case 4: sv = -ss; cv = -cc; break;    /* 180° + r */
    case 5: sv = -cc; cv = -ss; break;    /* 270° - r */
    case 6: sv = -cc; cv = ss; break;     /* 270° + r */
    default: sv = -ss; cv = cc; break;    /* 360° - r */
    }
    *s = sv;
    *c = cv;
}

/* ---- helpers ---------------------------------------------------------------------------- */

static polar_geometry_t g_geom;
static polar_grid_t g_grid;
static polar_grid_t g_before;

static int setup(void **state)
{
    (void)state;
    polar_geometry_def_t d = polar_geometry_default_def();
    assert_int_equal(polar_geometry_init(&g_geom, &d), EXPLORE_OK);
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    g_before = g_grid;
    return 0;
}

static interval_t iv(int64_t lo, int64_t hi)
{
    interval_t a;
    a.lo = (int32_t)lo;
    a.hi = (int32_t)hi;
    return a;
}

/* A pose box centred on (x, y, theta) with full widths wx, wy (mm) and wt (BAM); widths even,
 * so that the midpoint is the centre exactly. */
static ipose_t pose_box(int32_t x, int32_t y, int32_t theta, int32_t wx, int32_t wy, int32_t wt)
{
    return ipose_make(iv(x - wx / 2, x + wx / 2), iv(y - wy / 2, y + wy / 2),
                      iv(theta - wt / 2, theta + wt / 2));
}

static ipose_t pose_exact(int32_t x, int32_t y, int32_t theta)
{
    return pose_box(x, y, theta, 0, 0, 0);
}

/* The point at distance r (mm) and bearing b (BAM) from the landmark, rounded to nearest. */
static geom_point_t polar_pt(int64_t r, int32_t b)
{
    geom_point_t p;
    p.x_mm = (int32_t)imath_shr_floor(r * trig_cos(b) + 16384, 15u);
    p.y_mm = (int32_t)imath_shr_floor(r * trig_sin(b) + 16384, 15u);
    return p;
}

static uint16_t cell_of(geom_point_t p)
{
    uint16_t c = POLAR_NO_CELL;
    assert_int_equal(polar_point_to_cell(&g_geom, p, &c), EXPLORE_OK);
    return c;
}

/* Cells changed since g_before, into list (at most max); returns how many. */
static int changed_cells(uint16_t *list, int max)
{
    int n = 0;
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        if (g_grid.occ[c] != g_before.occ[c] || g_grid.vis[c] != g_before.vis[c]) {
            if (n < max) {
                list[n] = (uint16_t)c;
            }
            ++n;
        }
    }
    return n;
}

static int occ_delta(uint32_t ring, uint32_t sector)
{
    uint16_t c = polar_cell_make(ring, sector);
    return (int)g_grid.occ[c] - (int)g_before.occ[c];
}

/* ---- geometry --------------------------------------------------------------------------- */

static void test_geometry_default_edges(void **state)
{
    (void)state;
    static const int32_t expect[R + 1] = {0,    250,  533,  850,  1200, 1583, 2000, 2450, 2933,
                                          3450, 4000, 4583, 5200, 5850, 6533, 7250, 8000};
    printf("ring edges, mm:");
    for (uint32_t k = 0; k <= R; ++k) {
        printf(" %d", g_geom.edge_mm[k]);
        assert_int_equal(g_geom.edge_mm[k], expect[k]);
    }
    printf("\nring widths / arcs / steps, mm:");
    for (uint32_t k = 0; k < R; ++k) {
        printf(" %d/%d/%d", polar_ring_width_mm(&g_geom, k), polar_ring_arc_mm(&g_geom, k),
               g_geom.step_mm[k]);
        assert_true(g_geom.step_mm[k] >= g_geom.min_step_mm);
        assert_true(g_geom.step_mm[k] <= polar_ring_width_mm(&g_geom, k) / 2 ||
                    g_geom.step_mm[k] == g_geom.min_step_mm);
        assert_int_equal(polar_cell_min_size_mm(&g_geom, k),
                         polar_ring_width_mm(&g_geom, k) < polar_ring_arc_mm(&g_geom, k)
                             ? polar_ring_width_mm(&g_geom, k)
                             : polar_ring_arc_mm(&g_geom, k));
        if (k > 0) {
            /* Ring widths grow with range (paper §4), and so do the arcs. */
            assert_true(polar_ring_width_mm(&g_geom, k) > polar_ring_width_mm(&g_geom, k - 1));
            assert_true(polar_ring_arc_mm(&g_geom, k) > polar_ring_arc_mm(&g_geom, k - 1));
        }
        /* The arc at the mid radius, rounded up: 2π·mid / S. */
        long double mid = ((long double)g_geom.edge_mm[k] + g_geom.edge_mm[k + 1]) / 2.0L;
        long double arc = 2.0L * k_pi * mid / (long double)S;
        assert_true((long double)polar_ring_arc_mm(&g_geom, k) >= arc);
        assert_true((long double)polar_ring_arc_mm(&g_geom, k) < arc + 1.0L);
    }
    printf("\n");
    assert_int_equal(polar_outer_radius_mm(&g_geom), 8000);
    assert_int_equal(polar_ring_width_mm(&g_geom, R), 0);
    assert_int_equal(polar_ring_arc_mm(&g_geom, R), 0);
    assert_int_equal(g_geom.min_step_mm, POLAR_BEAM_MIN_STEP_MM);
}

static void test_geometry_definitions(void **state)
{
    (void)state;
    polar_geometry_t g;
    polar_geometry_def_t d = polar_geometry_default_def();
    assert_int_equal(d.outer_radius_mm, 8000);
    assert_int_equal(d.first_ring_mm, 250);
    assert_int_equal(polar_geometry_init(NULL, &d), EXPLORE_ERR_ARG);
    assert_int_equal(polar_geometry_init(&g, NULL), EXPLORE_ERR_ARG);
    d.first_ring_mm = POLAR_MIN_FIRST_RING_MM - 1;
    assert_int_equal(polar_geometry_init(&g, &d), EXPLORE_ERR_ARG);
    d = polar_geometry_default_def();
    d.outer_radius_mm = 250 * R - 1; /* rings would shrink */
    assert_int_equal(polar_geometry_init(&g, &d), EXPLORE_ERR_ARG);
    d.outer_radius_mm = POLAR_MAX_OUTER_RADIUS_MM + 1;
    assert_int_equal(polar_geometry_init(&g, &d), EXPLORE_ERR_ARG);
    /* Uniform rings at the limit; the largest grid; a tiny one. */
    d.outer_radius_mm = 250 * R;
    assert_int_equal(polar_geometry_init(&g, &d), EXPLORE_OK);
    for (uint32_t k = 0; k < R; ++k) {
        assert_int_equal(polar_ring_width_mm(&g, k), 250);
    }
    d.outer_radius_mm = POLAR_MAX_OUTER_RADIUS_MM;
    d.first_ring_mm = POLAR_MIN_FIRST_RING_MM;
    assert_int_equal(polar_geometry_init(&g, &d), EXPLORE_OK);
    assert_int_equal(g.edge_mm[R], POLAR_MAX_OUTER_RADIUS_MM);
    assert_int_equal(g.edge_mm[1], POLAR_MIN_FIRST_RING_MM);
    for (uint32_t k = 1; k < R; ++k) {
        assert_true(polar_ring_width_mm(&g, k) >= polar_ring_width_mm(&g, k - 1));
    }
    assert_true(g.min_step_mm * (POLAR_BEAM_MAX_SAMPLES - 8) >= 2 * g.edge_mm[R] + 8);
}

/* ---- lookups ---------------------------------------------------------------------------- */

static void test_cells_and_neighbours(void **state)
{
    (void)state;
    uint16_t c = polar_cell_make(3, 5);
    assert_int_equal(c, 3 * S + 5);
    assert_int_equal(polar_cell_ring(c), 3);
    assert_int_equal(polar_cell_sector(c), 5);
    uint16_t n = 0;
    assert_true(polar_cell_neighbor(polar_cell_make(2, S - 1), POLAR_DIR_CCW, &n));
    assert_int_equal(n, polar_cell_make(2, 0)); /* the sector index wraps */
    assert_true(polar_cell_neighbor(polar_cell_make(2, 0), POLAR_DIR_CW, &n));
    assert_int_equal(n, polar_cell_make(2, S - 1));
    assert_true(polar_cell_neighbor(polar_cell_make(2, 7), POLAR_DIR_OUT, &n));
    assert_int_equal(n, polar_cell_make(3, 7));
    assert_true(polar_cell_neighbor(polar_cell_make(2, 7), POLAR_DIR_IN, &n));
    assert_int_equal(n, polar_cell_make(1, 7));
    n = 1234;
    assert_false(polar_cell_neighbor(polar_cell_make(0, 7), POLAR_DIR_IN, &n));
    assert_false(polar_cell_neighbor(polar_cell_make(R - 1, 7), POLAR_DIR_OUT, &n));
    assert_false(polar_cell_neighbor(EXPLORE_GRID_CELLS, POLAR_DIR_OUT, &n));
    assert_false(polar_cell_neighbor(0, (polar_dir_t)4, &n));
    assert_false(polar_cell_neighbor(0, POLAR_DIR_OUT, NULL));
    assert_int_equal(n, 1234);
    assert_int_equal(polar_sector_of_bearing(0), 0);
    assert_int_equal(polar_sector_of_bearing(-1), S - 1);
    assert_int_equal(polar_sector_of_bearing(-32768), S / 2);
    assert_int_equal(polar_sector_of_bearing(32767), S / 2 - 1);
    assert_int_equal(polar_sector_of_bearing(POLAR_SECTOR_BAM), 1);
    assert_int_equal(polar_sector_of_bearing(65536 + 5), 0);
}

static void test_point_lookup_edges(void **state)
{
    (void)state;
    geom_point_t p = {0, 0};
    assert_int_equal(cell_of(p), polar_cell_make(0, 0));
    for (uint32_t k = 1; k < R; ++k) {
        p.x_mm = g_geom.edge_mm[k];
        p.y_mm = 0;
        assert_int_equal(cell_of(p), polar_cell_make(k, 0)); /* an edge belongs to the outer ring */
        p.x_mm = g_geom.edge_mm[k] - 1;
        assert_int_equal(cell_of(p), polar_cell_make(k - 1, 0));
    }
    p.x_mm = 7999;
    assert_int_equal(cell_of(p), polar_cell_make(R - 1, 0));
    uint16_t c = 77;
    p.x_mm = 8000;
    assert_int_equal(polar_point_to_cell(&g_geom, p, &c), EXPLORE_ERR_EMPTY);
    p.x_mm = -5657; /* |(-5657, -5657)| = 8000.2 */
    p.y_mm = -5657;
    assert_int_equal(polar_point_to_cell(&g_geom, p, &c), EXPLORE_ERR_EMPTY);
    p.x_mm = INT32_MIN;
    p.y_mm = INT32_MAX;
    assert_int_equal(polar_point_to_cell(&g_geom, p, &c), EXPLORE_ERR_EMPTY);
    assert_int_equal(c, 77);
    p.x_mm = -5656;
    p.y_mm = -5656; /* 7998.9, bearing -135° */
    assert_int_equal(cell_of(p), polar_cell_make(R - 1, (65536 - 24576) / POLAR_SECTOR_BAM));
    assert_int_equal(polar_point_to_cell(NULL, p, &c), EXPLORE_ERR_ARG);
    assert_int_equal(polar_point_to_cell(&g_geom, p, NULL), EXPLORE_ERR_ARG);
    geom_point_t q;
    ivec2_t b;
    assert_int_equal(polar_cell_center(&g_geom, EXPLORE_GRID_CELLS, &q), EXPLORE_ERR_ARG);
    assert_int_equal(polar_cell_box(&g_geom, EXPLORE_GRID_CELLS, &b), EXPLORE_ERR_ARG);
}

static void test_center_round_trip(void **state)
{
    (void)state;
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        geom_point_t p;
        assert_int_equal(polar_cell_center(&g_geom, (uint16_t)c, &p), EXPLORE_OK);
        assert_int_equal(cell_of(p), c);
        ivec2_t b;
        assert_int_equal(polar_cell_box(&g_geom, (uint16_t)c, &b), EXPLORE_OK);
        assert_true(interval_contains(b.x, p.x_mm) && interval_contains(b.y, p.y_mm));
    }
    /* The outer ring's sector 0: mid radius 7625 at bearing W/2. */
    geom_point_t p;
    assert_int_equal(polar_cell_center(&g_geom, polar_cell_make(R - 1, 0), &p), EXPLORE_OK);
    long double s;
    long double co;
    ref_sincos((long double)POLAR_SECTOR_BAM / 2.0L, &s, &co);
    long double mid = (7250.0L + 8000.0L) / 2.0L;
    assert_true((long double)p.x_mm - mid * co < 0.51L && mid * co - (long double)p.x_mm < 0.51L);
    assert_true((long double)p.y_mm - mid * s < 0.51L && mid * s - (long double)p.y_mm < 0.51L);
}

/* Every real point of a cell lies in its box; every integer point lies in the box of the cell
 * polar_point_to_cell gives it. */
static void test_cell_box_holds_its_points(void **state)
{
    (void)state;
    rng_start("cell_box");
    for (long i = 0; i < 40000; ++i) {
        uint16_t c = (uint16_t)(rnd() % EXPLORE_GRID_CELLS);
        uint32_t k = polar_cell_ring(c);
        ivec2_t b;
        assert_int_equal(polar_cell_box(&g_geom, c, &b), EXPLORE_OK);
        long double r = (long double)g_geom.edge_mm[k] +
                        rnd_unit() * (long double)(g_geom.edge_mm[k + 1] - g_geom.edge_mm[k]);
        long double t = (long double)(polar_cell_sector(c) * POLAR_SECTOR_BAM) +
                        rnd_unit() * (long double)POLAR_SECTOR_BAM;
        if (i % 4 == 0) {
            t = (long double)(polar_cell_sector(c) * POLAR_SECTOR_BAM); /* on the edge ray */
        }
        long double s;
        long double co;
        ref_sincos(t, &s, &co);
        long double x = r * co;
        long double y = r * s;
        assert_true((long double)b.x.lo <= x && x <= (long double)b.x.hi);
        assert_true((long double)b.y.lo <= y && y <= (long double)b.y.hi);

        geom_point_t p = {(int32_t)rnd_range(-8000, 8000), (int32_t)rnd_range(-8000, 8000)};
        uint16_t pc;
        if (polar_point_to_cell(&g_geom, p, &pc) == EXPLORE_OK) {
            assert_int_equal(polar_cell_box(&g_geom, pc, &b), EXPLORE_OK);
            assert_true(interval_contains(b.x, p.x_mm) && interval_contains(b.y, p.y_mm));
        }
    }
}

/* The cell range of a box holds the cell of every point of the box (by lookup, and by the exact
 * polar coordinates of real points). */
static void test_box_cells_cover_the_box(void **state)
{
    (void)state;
    rng_start("box_cells");
    static const int64_t sizes[] = {0, 10, 300, 2000, 9000, 20000};
    for (long i = 0; i < 20000; ++i) {
        int64_t cx = rnd_range(-9000, 9000);
        int64_t cy = rnd_range(-9000, 9000);
        int64_t wx = rnd_range(0, sizes[rnd() % 6u]);
        int64_t wy = rnd_range(0, sizes[rnd() % 6u]);
        ivec2_t box = ivec2_make(iv(cx - wx / 2, cx + wx - wx / 2), iv(cy - wy / 2, cy + wy - wy / 2));
        polar_cell_range_t rg;
        explore_status_t st = polar_box_cells(&g_geom, box, &rg);
        if (st == EXPLORE_ERR_EMPTY) {
            interval_t r = geom_box_range(box);
            assert_true(r.lo >= 8000);
            continue;
        }
        assert_int_equal(st, EXPLORE_OK);
        assert_true(rg.ring_lo <= rg.ring_hi && rg.ring_hi < R);
        assert_true(rg.sector_first < S && rg.sector_count >= 1 && rg.sector_count <= S);
        for (int k = 0; k < 8; ++k) {
            geom_point_t p = {(int32_t)rnd_range(box.x.lo, box.x.hi),
                              (int32_t)rnd_range(box.y.lo, box.y.hi)};
            uint16_t c;
            if (polar_point_to_cell(&g_geom, p, &c) == EXPLORE_OK) {
                assert_true(polar_cell_range_contains(&rg, c));
            }
        }
    }
    polar_cell_range_t rg;
    assert_int_equal(polar_box_cells(&g_geom, ivec2_make(iv(-10, 10), iv(-10, 10)), &rg), EXPLORE_OK);
    assert_int_equal(rg.ring_lo, 0);
    assert_int_equal(rg.ring_hi, 0);
    assert_int_equal(rg.sector_count, S);
    /* Across the ±180° seam, at 3 m: sectors S/2 - 1 and S/2, ring 8 only. */
    assert_int_equal(polar_box_cells(&g_geom, ivec2_make(iv(-3010, -3000), iv(-50, 50)), &rg),
                     EXPLORE_OK);
    assert_int_equal(rg.ring_lo, 8);
    assert_int_equal(rg.ring_hi, 8);
    assert_int_equal(rg.sector_first, S / 2 - 1);
    assert_int_equal(rg.sector_count, 2);
    /* Across the 0° seam: sectors S - 1 and 0. */
    assert_int_equal(polar_box_cells(&g_geom, ivec2_make(iv(3000, 3010), iv(-50, 50)), &rg),
                     EXPLORE_OK);
    assert_int_equal(rg.sector_first, S - 1);
    assert_int_equal(rg.sector_count, 2);
    assert_true(polar_cell_range_contains(&rg, polar_cell_make(8, 0)));
    assert_true(polar_cell_range_contains(&rg, polar_cell_make(8, S - 1)));
    assert_false(polar_cell_range_contains(&rg, polar_cell_make(8, 1)));
    assert_false(polar_cell_range_contains(&rg, polar_cell_make(9, 0)));
    assert_int_equal(polar_box_cells(&g_geom, ivec2_make(iv(8000, 9000), iv(0, 10)), &rg),
                     EXPLORE_ERR_EMPTY);
    assert_int_equal(polar_box_cells(&g_geom, ivec2_make(iv(7000, 9000), iv(-INF, INF)), &rg),
                     EXPLORE_OK);
    assert_int_equal(rg.ring_hi, R - 1);
    assert_int_equal(rg.sector_count, S);
    assert_int_equal(polar_box_cells(NULL, ivec2_make(iv(0, 1), iv(0, 1)), &rg), EXPLORE_ERR_ARG);
}

/* ---- beams ------------------------------------------------------------------------------ */

/* The robot at distance r0 on sector s's mid bearing, looking straight out along it. */
static ipose_t radial_pose(int64_t r0, uint32_t sector, int32_t wx, int32_t wt)
{
    int32_t b = (int32_t)(sector * POLAR_SECTOR_BAM) + POLAR_SECTOR_BAM / 2;
    geom_point_t p = polar_pt(r0, b);
    return pose_box(p.x_mm, p.y_mm, b, wx, wx, wt);
}

/* The sectors by the rule of polar_box_cells' contract, with geom_atan2_bam at every corner
 * (geom_box_bearing), as a reference for its faster search of the sector edges. */
static polar_cell_range_t box_cells_by_atan2(ivec2_t box)
{
    interval_t range = geom_box_range(box);
    polar_cell_range_t r;
    uint32_t lo = 0u;
    while (lo + 1u < R && g_geom.edge_mm[lo + 1u] <= range.lo) {
        ++lo;
    }
    uint32_t hi = lo;
    while (hi + 1u < R && g_geom.edge_mm[hi + 1u] <= range.hi) {
        ++hi;
    }
    r.ring_lo = (uint16_t)lo;
    r.ring_hi = (uint16_t)hi;
    r.sector_first = 0u;
    r.sector_count = (uint16_t)S;
    interval_t b = interval_angle_widen(geom_box_bearing(box), GEOM_ATAN2_MAX_ERR_BAM);
    if (!interval_angle_is_full(b)) {
        uint32_t f = (uint32_t)(b.lo + 65536) / (uint32_t)POLAR_SECTOR_BAM;
        uint32_t l = (uint32_t)(b.hi + 65536) / (uint32_t)POLAR_SECTOR_BAM;
        if (l - f + 1u < S) {
            r.sector_first = (uint16_t)(f % S);
            r.sector_count = (uint16_t)(l - f + 1u);
        }
    }
    return r;
}

/* polar_box_cells finds the corners' sectors by cross products with the sector edges and falls
 * back to geom_atan2_bam near an edge: the range must be the one geom_atan2_bam gives, bit for
 * bit, for boxes anywhere (corners on and beside the edges included), and polar_point_to_cell
 * the sector of geom_atan2_bam for every point. */
static void test_box_cells_and_lookup_match_atan2(void **state)
{
    (void)state;
    const int32_t outer = g_geom.edge_mm[R];
    uint32_t compared = 0;
    for (uint32_t i = 0; i < 200000u; ++i) {
        ivec2_t box;
        int64_t x0, y0;
        if (i % 4u == 0u) {
            /* a corner within a few BAM of a sector edge, anywhere from 20 mm to far out */
            const int32_t edge = (int32_t)rnd_range(0, S - 1) * POLAR_SECTOR_BAM + (int32_t)rnd_range(-6, 6);
            const long double r = (long double)rnd_range(20, 3 * outer);
            long double sn, cs;
            ref_sincos((long double)edge + (long double)rnd_range(-1000, 1000) / 1000.0L, &sn, &cs);
            x0 = (int64_t)(r * cs);
            y0 = (int64_t)(r * sn);
        } else {
            x0 = rnd_range(-outer - 500, outer + 500);
            y0 = rnd_range(-outer - 500, outer + 500);
        }
        const int64_t wx = rnd_range(0, i % 3u == 0u ? 40 : 3000);
        const int64_t wy = rnd_range(0, i % 3u == 0u ? 40 : 3000);
        box.x = iv(x0, x0 + wx);
        box.y = iv(y0, y0 + wy);
        polar_cell_range_t got;
        const explore_status_t st = polar_box_cells(&g_geom, box, &got);
        if (geom_box_range(box).lo >= outer) {
            assert_int_equal(st, EXPLORE_ERR_EMPTY);
        } else {
            assert_int_equal(st, EXPLORE_OK);
            const polar_cell_range_t want = box_cells_by_atan2(box);
            assert_int_equal(got.ring_lo, want.ring_lo);
            assert_int_equal(got.ring_hi, want.ring_hi);
            assert_int_equal(got.sector_first, want.sector_first);
            assert_int_equal(got.sector_count, want.sector_count);
            compared++;
            polar_cell_range_t inside;
            const explore_status_t si = polar_box_cells_inside(&g_geom, box, &inside);
            if (geom_box_range(box).hi >= outer) {
                assert_int_equal(si, EXPLORE_ERR_EMPTY);
            } else {
                assert_int_equal(si, EXPLORE_OK);
                assert_memory_equal(&inside, &got, sizeof got);
            }
        }
        const geom_point_t pt = {(int32_t)x0, (int32_t)y0};
        uint16_t cell;
        if (polar_point_to_cell(&g_geom, pt, &cell) == EXPLORE_OK) {
            assert_int_equal(polar_cell_sector(cell), polar_sector_of_bearing(geom_atan2_bam(pt.y_mm, pt.x_mm)));
        }
    }
    assert_true(compared > 100000u);
}

/* A ring (polar_grid_update_ring) is its beams one by one (polar_grid_update_beam), bit for
 * bit; its counts are theirs summed; its errors change nothing. */
static void test_ring_is_its_beams(void **state)
{
    (void)state;
    static polar_grid_t by_ring, by_beams;
    for (uint32_t trial = 0; trial < 200u; ++trial) {
        const int32_t x = (int32_t)rnd_range(-9000, 9000), y = (int32_t)rnd_range(-9000, 9000);
        const ipose_t p = ipose_make(iv(x, x + rnd_range(0, 400)), iv(y, y + rnd_range(0, 400)),
                                     interval_angle_around((int32_t)rnd_range(-32768, 32767),
                                                           (uint32_t)rnd_range(0, 900)));
        uint16_t ranges[EXPLORE_MAX_RANGE_BEAMS];
        const uint32_t count = (uint32_t)rnd_range(4, EXPLORE_MAX_RANGE_BEAMS);
        const uint16_t range_max = (uint16_t)rnd_range(1000, 9000);
        for (uint32_t b = 0; b < count; ++b) {
            ranges[b] = (uint16_t)rnd_range(0, range_max + 500); /* some beyond range_max */
        }
        memset(&by_ring, 0, sizeof by_ring);
        for (uint32_t c = 0; c < CELLS_TOTAL; c += 7u) {
            by_ring.occ[c] = (int8_t)rnd_range(-64, 64);
        }
        by_beams = by_ring;
        polar_update_result_t ring;
        assert_int_equal(polar_grid_update_ring(&by_ring, &g_geom, &p, ranges, count, range_max, &ring), EXPLORE_OK);
        uint32_t full = 0, half = 0, skipped = 0;
        for (uint32_t b = 0; b < count; ++b) {
            const int32_t r = ranges[b] > range_max ? range_max : ranges[b];
            polar_update_result_t one;
            assert_int_equal(polar_grid_update_beam(&by_beams, &g_geom, &p, (int32_t)((b * 65536u) / count), r,
                                                    r < range_max, &one),
                             EXPLORE_OK);
            full += one.full;
            half += one.half;
            skipped += one.skipped;
        }
        assert_memory_equal(&by_ring, &by_beams, sizeof by_ring);
        assert_int_equal(ring.full, full);
        assert_int_equal(ring.half, half);
        assert_int_equal(ring.skipped, skipped);
    }
    polar_update_result_t r;
    const ipose_t ok = ipose_make(iv(1000, 1010), iv(0, 10), iv(0, 10));
    ipose_t bad = ok;
    bad.x.lo = bad.x.hi + 1;
    const uint16_t ranges[4] = {100, 200, 300, 400};
    by_beams = by_ring;
    assert_int_equal(polar_grid_update_ring(&by_ring, &g_geom, &bad, ranges, 4, 500, &r), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_update_ring(&by_ring, &g_geom, &ok, NULL, 4, 500, &r), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_update_ring(NULL, &g_geom, &ok, ranges, 4, 500, &r), EXPLORE_ERR_ARG);
    assert_memory_equal(&by_ring, &by_beams, sizeof by_ring);
}

static void test_beam_along_a_sector_frees_then_hits(void **state)
{
    (void)state;
    ipose_t pose = radial_pose(500, 0, 0, 0);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 3000, true, &res), EXPLORE_OK);
    /* From r = 500 (ring 1) to r = 3500 (ring 9): rings 1..8 crossed, ring 9 hit. */
    uint16_t list[64];
    assert_int_equal(changed_cells(list, 64), 9);
    for (uint32_t k = 1; k <= 8; ++k) {
        assert_int_equal(occ_delta(k, 0), POLAR_OCC_MISS);
    }
    assert_int_equal(occ_delta(9, 0), POLAR_OCC_HIT);
    assert_int_equal(res.full, 9);
    assert_int_equal(res.half, 0);
    assert_int_equal(res.skipped, 0);
    assert_true(polar_grid_is_occupied(&g_grid, polar_cell_make(9, 0)));
    assert_false(polar_grid_is_free(&g_grid, polar_cell_make(5, 0))); /* one miss is not enough */
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 3000, true, NULL), EXPLORE_OK);
    assert_true(polar_grid_is_free(&g_grid, polar_cell_make(5, 0)));
    /* Another sector, turned by the beam angle instead of the heading: the robot at sector 10
     * looking a quarter turn to the left of the ray, beam at -90°. */
    g_before = g_grid;
    int32_t b = 10 * POLAR_SECTOR_BAM + POLAR_SECTOR_BAM / 2;
    geom_point_t p = polar_pt(1000, b);
    pose = pose_exact(p.x_mm, p.y_mm, b + 16384);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, -16384, 1000, true, &res), EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 4); /* rings 3, 4, 5 crossed, ring 6 (2000) hit */
    assert_int_equal(occ_delta(3, 10), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(4, 10), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(5, 10), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(6, 10), POLAR_OCC_HIT);
}

static void test_beam_without_hit_frees_to_its_range(void **state)
{
    (void)state;
    ipose_t pose = radial_pose(500, 20, 0, 0);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 4000, false, &res), EXPLORE_OK);
    /* r = 500 .. 4500: rings 1..10, the end cell (ring 10) freed too, nothing occupied. */
    uint16_t list[64];
    assert_int_equal(changed_cells(list, 64), 10);
    for (uint32_t k = 1; k <= 10; ++k) {
        assert_int_equal(occ_delta(k, 20), POLAR_OCC_MISS);
    }
    assert_int_equal(res.full, 10);
    /* A reading far beyond the grid stops at the outer radius: rings 1..15, no hit recorded. */
    g_before = g_grid;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 2000000000, true, &res),
                     EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 15);
    for (uint32_t k = 1; k < R; ++k) {
        assert_int_equal(occ_delta(k, 20), POLAR_OCC_MISS);
    }
    assert_int_equal(res.full, 15);
    /* A zero-length hit marks the robot's own cell. */
    g_before = g_grid;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 0, true, &res), EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 1);
    assert_int_equal(occ_delta(1, 20), POLAR_OCC_HIT);
}

static void test_beam_from_outside_the_grid(void **state)
{
    (void)state;
    /* The robot 10 m out on sector 40's mid bearing, looking at the landmark: the beam enters
     * at ring 15 and hits at r = 3000 (ring 8). */
    int32_t b = 40 * POLAR_SECTOR_BAM + POLAR_SECTOR_BAM / 2;
    geom_point_t p = polar_pt(10000, b);
    ipose_t pose = pose_exact(p.x_mm, p.y_mm, b + 32768);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 7000, true, &res), EXPLORE_OK);
    uint16_t list[64];
    assert_int_equal(changed_cells(list, 64), 8);
    for (uint32_t k = 9; k < R; ++k) {
        assert_int_equal(occ_delta(k, 40), POLAR_OCC_MISS);
    }
    assert_int_equal(occ_delta(8, 40), POLAR_OCC_HIT);
    /* Looking away, or passing by outside the circle: nothing. */
    g_before = g_grid;
    pose = pose_exact(p.x_mm, p.y_mm, b);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 7000, true, &res), EXPLORE_OK);
    pose = pose_exact(9000, 0, 16384);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 20000, false, &res), EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 0);
    assert_int_equal(res.full + res.half + res.skipped, 0);
    assert_true(res.samples < 64); /* outside the grid the walk jumps */
    /* From 500 km away, looking at the landmark (the direction off by up to 2^-15 rad, 15 m at
     * that range, still well inside sector 40's 5.6°): the same cells, in a few samples. */
    g_before = g_grid;
    p = polar_pt(500000000, b);
    pose = pose_exact(p.x_mm, p.y_mm, b + 32768);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 500000000 - 3000, true, &res),
                     EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 8);
    for (uint32_t k = 9; k < R; ++k) {
        assert_int_equal(occ_delta(k, 40), POLAR_OCC_MISS);
    }
    assert_int_equal(occ_delta(8, 40), POLAR_OCC_HIT);
    printf("500 km beam: %u samples\n", res.samples);
    assert_true(res.samples < 200);
}

/* The worst cases of the walk's sample count: chords through the centre, beams grazing the outer
 * circle from inside and outside, beams from far away that pass by. */
static void test_beam_sample_counts_stay_small(void **state)
{
    (void)state;
    uint32_t worst = 0;
    polar_update_result_t res;
    for (int32_t b = 0; b < 65536; b += 97) {
        static const int32_t offsets[] = {0, 3, 300, 7990, 7999, 8000, 8001, 8020, 9000, 30000};
        for (size_t i = 0; i < sizeof offsets / sizeof offsets[0]; ++i) {
            /* A line `offset` from the landmark, square to bearing b, from 9 km before its
             * closest approach to 9 km after. */
            geom_point_t c = polar_pt(offsets[i], b);
            int32_t dir = b + 16384;
            int64_t sx = c.x_mm - imath_shr_floor(9000000 * (int64_t)trig_cos(dir), 15u);
            int64_t sy = c.y_mm - imath_shr_floor(9000000 * (int64_t)trig_sin(dir), 15u);
            ipose_t pose = pose_exact((int32_t)sx, (int32_t)sy, dir);
            assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 18000000, false, &res),
                             EXPLORE_OK);
            worst = res.samples > worst ? res.samples : worst;
            /* And from the centre of the grid outwards, far beyond it. */
            pose = pose_exact(c.x_mm / 1000, c.y_mm / 1000, b);
            assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, INT32_MAX, false, &res),
                             EXPLORE_OK);
            worst = res.samples > worst ? res.samples : worst;
        }
    }
    printf("largest sample count of one beam: %u (budget %d)\n", worst, POLAR_BEAM_MAX_SAMPLES);
    assert_true(worst < POLAR_BEAM_MAX_SAMPLES / 2);
}

/* Cells crossing the ±180° seam (sector S/2 - 1 to S/2: the bearing wraps) and the 0° seam
 * (sector S - 1 to 0: the index wraps), at r = 3000 (ring 8). */
static void test_beam_across_the_seams(void **state)
{
    (void)state;
    /* (-3000, 300) to (-3000, -300): bearings 174.3° .. -174.3°, sectors 30, 31 | 32, 33. */
    ipose_t pose = pose_exact(-3000, 300, -16384);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 600, true, &res), EXPLORE_OK);
    uint16_t list[64];
    assert_int_equal(changed_cells(list, 64), 4);
    assert_int_equal(occ_delta(8, S / 2 - 2), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, S / 2 - 1), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, S / 2), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, S / 2 + 1), POLAR_OCC_HIT);
    /* (3000, -300) to (3000, 300): sectors 62, 63 | 0, 1. */
    g_before = g_grid;
    pose = pose_exact(3000, -300, 16384);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 600, true, &res), EXPLORE_OK);
    assert_int_equal(changed_cells(list, 64), 4);
    assert_int_equal(occ_delta(8, S - 2), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, S - 1), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, 0), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(8, 1), POLAR_OCC_HIT);
}

/* A chord that dips into ring 9 and comes back into the same cell of ring 10 updates that cell
 * once. The line runs 3996 mm from the landmark, square to sector 0's mid bearing: it is inside
 * ring 9 for ±179 mm about the tangent point and stays in sector 0 for ±196 mm. */
static void test_beam_updates_a_cell_once(void **state)
{
    (void)state;
    int32_t mid = POLAR_SECTOR_BAM / 2;
    geom_point_t t = polar_pt(3996, mid);
    int32_t dir = mid + 16384;
    int32_t sx = t.x_mm - (int32_t)imath_shr_floor(190 * (int64_t)trig_cos(dir) + 16384, 15u);
    int32_t sy = t.y_mm - (int32_t)imath_shr_floor(190 * (int64_t)trig_sin(dir) + 16384, 15u);
    geom_point_t start = {sx, sy};
    assert_int_equal(cell_of(start), polar_cell_make(10, 0));
    assert_int_equal(cell_of(t), polar_cell_make(9, 0));
    ipose_t pose = pose_exact(sx, sy, dir);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 380, false, &res), EXPLORE_OK);
    uint16_t list[64];
    assert_int_equal(changed_cells(list, 64), 2);
    assert_int_equal(occ_delta(10, 0), POLAR_OCC_MISS);
    assert_int_equal(occ_delta(9, 0), POLAR_OCC_MISS);
    assert_int_equal(res.full, 2);
}

static void test_repeated_updates_saturate(void **state)
{
    (void)state;
    ipose_t pose = radial_pose(500, 3, 0, 0);
    uint16_t hit = polar_cell_make(9, 3);
    uint16_t crossed = polar_cell_make(4, 3);
    int last = 0;
    for (int i = 0; i < 300; ++i) {
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 3000, true, NULL), EXPLORE_OK);
        assert_true(g_grid.occ[hit] >= last); /* never wraps */
        last = g_grid.occ[hit];
        assert_true(g_grid.occ[crossed] >= POLAR_LOGODDS_MIN && g_grid.occ[crossed] <= 0);
    }
    assert_int_equal(g_grid.occ[hit], POLAR_LOGODDS_MAX);
    assert_int_equal(g_grid.occ[crossed], POLAR_LOGODDS_MIN);
    /* And back: a long beam through the hit cell frees it, down to the lower limit. */
    for (int i = 0; i < 300; ++i) {
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 6000, false, NULL), EXPLORE_OK);
        assert_true(g_grid.occ[hit] <= last);
        last = g_grid.occ[hit];
    }
    assert_int_equal(g_grid.occ[hit], POLAR_LOGODDS_MIN);
    geom_point_t p = polar_pt(500, 3 * POLAR_SECTOR_BAM + POLAR_SECTOR_BAM / 2);
    for (int i = 0; i < 300; ++i) {
        assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, true, NULL), EXPLORE_OK);
    }
    assert_int_equal(g_grid.vis[cell_of(p)], POLAR_LOGODDS_MAX);
    for (int i = 0; i < 300; ++i) {
        assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, NULL), EXPLORE_OK);
    }
    assert_int_equal(g_grid.vis[cell_of(p)], POLAR_LOGODDS_MIN);
}

/* What the rule of polar_grid.h gives a cell of ring k with positional half-width u. */
static int rule_class(uint32_t k, uint64_t u)
{
    uint64_t m = (uint64_t)polar_cell_min_size_mm(&g_geom, k);
    return 2 * u <= m ? 2 : (u <= m ? 1 : 0); /* 2 full, 1 half, 0 skipped */
}

static int expected_delta(int cls, int inc)
{
    return cls == 2 ? inc : (cls == 1 ? inc / 2 : 0);
}

/* A positional box only: u = ceil(w / 2) along the whole beam, so the rule is exact per ring. */
static void test_wide_pose_box_weakens_and_skips(void **state)
{
    (void)state;
    static const int32_t widths[] = {0, 40, 120, 300, 600, 1000, 1600};
    for (size_t i = 0; i < sizeof widths / sizeof widths[0]; ++i) {
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_before = g_grid;
        int32_t w = widths[i];
        ipose_t pose = radial_pose(500, 12, w, 0);
        pose.y = iv(pose.y.lo + w / 4, pose.y.hi - w / 4); /* only max(w(x), w(y)) counts */
        polar_update_result_t res;
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 5000, true, &res),
                         EXPLORE_OK);
        uint64_t u = (uint64_t)(w + 1) / 2;
        int full = 0;
        int half = 0;
        int skip = 0;
        for (uint32_t k = 1; k <= 12; ++k) { /* r = 500 .. 5500: rings 1..11, hit in 12 */
            int cls = rule_class(k, u);
            full += cls == 2;
            half += cls == 1;
            skip += cls == 0;
            int inc = k == 12 ? POLAR_OCC_HIT : POLAR_OCC_MISS;
            assert_int_equal(occ_delta(k, 12), expected_delta(cls, inc));
        }
        assert_int_equal(res.full, full);
        assert_int_equal(res.half, half);
        assert_int_equal(res.skipped, skip);
        uint16_t list[64];
        assert_int_equal(changed_cells(list, 64), full + half);
        if (w == 300) {
            /* u = 150: rings 1-4 (m <= 137) skipped, 5-7 (m 176..265) half, 8+ (m >= 314) full. */
            assert_int_equal(skip, 4);
            assert_int_equal(half, 3);
            assert_int_equal(full, 5);
        }
    }
}

/* A heading box: u grows with the distance d along the beam; d is the first sample past a cell,
 * between where the beam leaves it and one step further. A cell whose class is the same at both
 * ends of that span must have it. */
static void test_heading_box_weakens_with_distance(void **state)
{
    (void)state;
    static const int32_t wts[] = {64, 256, 1024, 3000};
    for (size_t i = 0; i < sizeof wts / sizeof wts[0]; ++i) {
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_before = g_grid;
        ipose_t pose = radial_pose(500, 50, 0, wts[i]);
        polar_update_result_t res;
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, 7000, false, &res),
                         EXPLORE_OK);
        uint64_t wt = (uint64_t)interval_width(pose.theta);
        int seen_skip = 0;
        for (uint32_t k = 1; k < R; ++k) {
            int64_t exit_d = g_geom.edge_mm[k + 1] - 500;
            int64_t d_lo = exit_d - 2;
            int64_t d_hi = exit_d + g_geom.step_mm[k < R - 1 ? k + 1 : k] + 2;
            if (k == R - 1) {
                d_lo = d_hi = 7000 - 1; /* the end cell: d = the clipped range */
                d_hi = 7000;
            }
            uint64_t u_lo = ((uint64_t)d_lo * wt * 205888u + (UINT64_C(1) << 32) - 1u) >> 32;
            uint64_t u_hi = ((uint64_t)d_hi * wt * 205888u + (UINT64_C(1) << 32) - 1u) >> 32;
            int c_lo = rule_class(k, u_lo);
            int c_hi = rule_class(k, u_hi);
            int got = occ_delta(k, 50);
            if (c_lo == c_hi) {
                assert_int_equal(got, expected_delta(c_lo, POLAR_OCC_MISS));
            } else {
                assert_true(got == expected_delta(c_lo, POLAR_OCC_MISS) ||
                            got == expected_delta(c_hi, POLAR_OCC_MISS));
            }
            seen_skip += got == 0;
        }
        assert_int_equal(res.full + res.half + res.skipped, R - 1);
        if (wts[i] == 3000) { /* ±8.2°: the far rings are skipped */
            assert_true(seen_skip > 0);
        }
        if (wts[i] == 64) {
            assert_int_equal(res.full, R - 1);
        }
    }
}

/* ---- visibility ------------------------------------------------------------------------- */

static void test_visibility_marking(void **state)
{
    (void)state;
    geom_point_t c;
    uint16_t cell = polar_cell_make(8, 17);
    assert_int_equal(polar_cell_center(&g_geom, cell, &c), EXPLORE_OK);
    ipose_t pose = pose_box(c.x_mm, c.y_mm, 0, 0, 0, 65536); /* heading unknown: no matter */
    polar_update_result_t res;
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, true, &res), EXPLORE_OK);
    assert_int_equal(res.full, 1);
    assert_int_equal(g_grid.vis[cell], POLAR_VIS_SEEN);
    assert_true(polar_grid_is_visible(&g_grid, cell));
    uint16_t list[8];
    assert_int_equal(changed_cells(list, 8), 1);
    /* Non-recognitions through a pose box: m = min(483, 314) = 314 in ring 8. */
    g_before = g_grid;
    pose = pose_box(c.x_mm, c.y_mm, 0, 314, 100, 0); /* u = 157: full */
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, &res), EXPLORE_OK);
    assert_int_equal(res.full, 1);
    assert_int_equal(g_grid.vis[cell], POLAR_VIS_SEEN + POLAR_VIS_UNSEEN);
    pose = pose_box(c.x_mm, c.y_mm, 0, 100, 316, 0); /* u = 158: half */
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, &res), EXPLORE_OK);
    assert_int_equal(res.half, 1);
    assert_int_equal(g_grid.vis[cell], POLAR_VIS_SEEN + POLAR_VIS_UNSEEN + POLAR_VIS_UNSEEN / 2);
    pose = pose_box(c.x_mm, c.y_mm, 0, 628, 0, 0); /* u = 314: half */
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, &res), EXPLORE_OK);
    assert_int_equal(res.half, 1);
    int before = g_grid.vis[cell];
    pose = pose_box(c.x_mm, c.y_mm, 0, 630, 0, 0); /* u = 315: skipped */
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, &res), EXPLORE_OK);
    assert_int_equal(res.skipped, 1);
    assert_int_equal(res.full + res.half, 0);
    assert_int_equal(g_grid.vis[cell], before);
    assert_int_equal(changed_cells(list, 8), 1);
    /* Until the landmark counts as not visible. */
    pose = pose_exact(c.x_mm, c.y_mm, 0);
    for (int i = 0; i < 6; ++i) {
        assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, false, NULL), EXPLORE_OK);
    }
    assert_true(polar_grid_is_not_visible(&g_grid, cell));
    assert_false(polar_grid_is_visible(&g_grid, cell));
    /* Beyond the grid: nothing. Occupancy is never touched by visibility. */
    g_before = g_grid;
    pose = pose_exact(9000, 0, 0);
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, true, &res), EXPLORE_ERR_EMPTY);
    assert_int_equal(changed_cells(list, 8), 0);
    for (uint32_t i = 0; i < EXPLORE_GRID_CELLS; ++i) {
        assert_int_equal(g_grid.occ[i], 0);
    }
}

/* ---- sight lines ------------------------------------------------------------------------ */

/* vis change of cell (ring, sector) since g_before. */
static int vis_delta(uint32_t ring, uint32_t sector)
{
    uint16_t c = polar_cell_make(ring, sector);
    return (int)g_grid.vis[c] - (int)g_before.vis[c];
}

/* The robot at the centre of cell (ring, sector) with a pose box of full widths wx, wy (mm) and
 * wt (BAM); its midpoint is the centre exactly. */
static ipose_t pose_at_cell(uint32_t ring, uint32_t sector, int32_t wx, int32_t wy, int32_t wt)
{
    geom_point_t c;
    assert_int_equal(polar_cell_center(&g_geom, polar_cell_make(ring, sector), &c), EXPLORE_OK);
    ipose_t pose = pose_box(c.x_mm, c.y_mm, 0, wx, wy, wt);
    assert_int_equal(cell_of(c), polar_cell_make(ring, sector));
    return pose;
}

/* Since g_before: exactly the vis of cells (0..ring, sector) changed, each by `inc`; nothing else
 * (no other vis, no occ at all). With inc == 0: nothing changed. */
static void assert_sightline_delta(uint32_t ring, uint32_t sector, int inc)
{
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        assert_int_equal(g_grid.occ[c], g_before.occ[c]);
        bool on_line = polar_cell_sector((uint16_t)c) == sector && polar_cell_ring((uint16_t)c) <= ring;
        int want = on_line ? inc : 0;
        if ((int)g_grid.vis[c] - (int)g_before.vis[c] != want) {
            fail_msg("cell (%u, %u): vis %d -> %d, expected a change of %d", polar_cell_ring((uint16_t)c),
                     polar_cell_sector((uint16_t)c), g_before.vis[c], g_grid.vis[c], want);
        }
    }
    uint16_t list[R + 1];
    assert_int_equal(changed_cells(list, R + 1), inc == 0 ? 0 : (int)ring + 1);
}

/* An exact (or tight) pose: every cell of the sector from ring 0 to the robot's gets
 * POLAR_VIS_SEEN, counted as full; rings beyond the robot and other sectors stay as they were. */
static void test_sightline_tight_box_marks_the_line_in_full(void **state)
{
    (void)state;
    static const uint32_t cases[][2] = {{8, 17}, {0, 40}, {1, 0}, {5, 63}, {12, 32}, {R - 1, 7}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const uint32_t ring = cases[i][0];
        const uint32_t sector = cases[i][1];
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_before = g_grid;
        ipose_t pose = pose_at_cell(ring, sector, 0, 0, 0);
        polar_update_result_t res;
        memset(&res, 0xA5, sizeof res);
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
        assert_int_equal(res.full, ring + 1);
        assert_int_equal(res.half, 0);
        assert_int_equal(res.skipped, 0);
        assert_int_equal(res.samples, 0);
        assert_sightline_delta(ring, sector, POLAR_VIS_SEEN);
        for (uint32_t k = 0; k <= ring; ++k) {
            assert_true(polar_grid_is_visible(&g_grid, polar_cell_make(k, sector)));
        }
    }
    /* Heading plays no part (d = 0): an unknown heading is still a full update. */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    g_before = g_grid;
    ipose_t pose = pose_at_cell(8, 17, 0, 0, 65536);
    polar_update_result_t res;
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
    assert_int_equal(res.full, 9);
    assert_int_equal(res.half + res.skipped, 0);
    assert_sightline_delta(8, 17, POLAR_VIS_SEEN);
    /* It adds to what the cells held (mixed signs, one near the limit), saturating. */
    g_grid.vis[polar_cell_make(2, 17)] = -20;
    g_grid.vis[polar_cell_make(5, 17)] = 60;
    g_grid.vis[polar_cell_make(9, 17)] = 3; /* beyond the robot: untouched */
    g_grid.occ[polar_cell_make(4, 17)] = -30;
    g_before = g_grid;
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, NULL), EXPLORE_OK); /* out may be NULL */
    assert_int_equal(g_grid.vis[polar_cell_make(2, 17)], -10);
    assert_int_equal(g_grid.vis[polar_cell_make(5, 17)], POLAR_LOGODDS_MAX);
    assert_int_equal(g_grid.vis[polar_cell_make(8, 17)], 2 * POLAR_VIS_SEEN);
    assert_int_equal(g_grid.vis[polar_cell_make(9, 17)], 3);
    assert_int_equal(g_grid.occ[polar_cell_make(4, 17)], -30);
    for (uint32_t k = 0; k <= 8; ++k) {
        if (k != 2 && k != 5) {
            assert_int_equal(vis_delta(k, 17), POLAR_VIS_SEEN);
        }
    }
}

/* The robot's cell decides the weight of the whole line (ring 8: m = min(483, 314) = 314):
 *     u = 157 (2u = 314 <= m) full; u = 158 .. 314 half; u = 315 skipped,
 * for every cell of the line alike, although the inner cells are much smaller than m. */
static void test_sightline_weight_is_the_robot_cells(void **state)
{
    (void)state;
    assert_int_equal(polar_cell_min_size_mm(&g_geom, 8), 314);
    static const struct {
        int32_t wx, wy;          /* full widths of the box, mm */
        int cls;                 /* 2 full, 1 half, 0 skipped */
    } cases[] = {
        {0, 0, 2},     {20, 20, 2},  {314, 100, 2}, {100, 314, 2}, /* u <= 157 */
        {316, 0, 1},   {0, 316, 1},  {500, 200, 1}, {628, 628, 1}, /* 158 <= u <= 314 */
        {630, 0, 0},   {0, 630, 0},  {2000, 2000, 0},              /* u >= 315 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_grid.vis[polar_cell_make(3, 17)] = -7; /* an odd starting value somewhere on the line */
        g_before = g_grid;
        ipose_t pose = pose_at_cell(8, 17, cases[i].wx, cases[i].wy, 4000);
        polar_update_result_t res;
        memset(&res, 0xA5, sizeof res);
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
        const int cls = cases[i].cls;
        assert_int_equal(res.full, cls == 2 ? 9 : 0);
        assert_int_equal(res.half, cls == 1 ? 9 : 0);
        assert_int_equal(res.skipped, cls == 0 ? 9 : 0);
        assert_int_equal(res.samples, 0);
        const int inc = cls == 2 ? POLAR_VIS_SEEN : (cls == 1 ? POLAR_VIS_SEEN / 2 : 0);
        assert_int_equal(inc, cls == 2 ? 10 : (cls == 1 ? 5 : 0));
        assert_sightline_delta(8, 17, inc);
        /* The same box through polar_grid_mark_visibility weighs the robot's cell the same way. */
        polar_grid_t sight = g_grid;
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_grid.vis[polar_cell_make(3, 17)] = -7;
        polar_update_result_t one;
        assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, true, &one), EXPLORE_OK);
        assert_int_equal(one.full * 9, res.full);
        assert_int_equal(one.half * 9, res.half);
        assert_int_equal(one.skipped * 9, res.skipped);
        assert_int_equal(g_grid.vis[polar_cell_make(8, 17)], sight.vis[polar_cell_make(8, 17)]);
    }
    /* A box the rule would halve in ring 0 (m = 13, u = 10) is full at the robot's ring 8: the
     * inner cells get the full increment too, and the counts say so. */
    assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
    g_before = g_grid;
    ipose_t pose = pose_at_cell(8, 17, 20, 20, 0);
    polar_update_result_t res;
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
    assert_int_equal(res.full, 9);
    assert_int_equal(vis_delta(0, 17), POLAR_VIS_SEEN);
    /* And the other way: a robot in ring 1 (m = 39) with u = 20 gives half to both cells; with
     * u = 40, nothing at all (2 cells skipped). */
    assert_int_equal(polar_cell_min_size_mm(&g_geom, 1), 39);
    g_before = g_grid;
    pose = pose_at_cell(1, 50, 40, 0, 0);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
    assert_int_equal(res.half, 2);
    assert_int_equal(res.full + res.skipped, 0);
    assert_sightline_delta(1, 50, POLAR_VIS_SEEN / 2);
    g_before = g_grid;
    pose = pose_at_cell(1, 50, 80, 0, 0);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
    assert_int_equal(res.skipped, 2);
    assert_int_equal(res.full + res.half, 0);
    assert_sightline_delta(1, 50, 0);
}

/* Many recognitions saturate every cell of the line at POLAR_LOGODDS_MAX, never beyond, from
 * full and from half updates alike. */
static void test_sightline_saturates(void **state)
{
    (void)state;
    ipose_t full_pose = pose_at_cell(10, 33, 0, 0, 0);
    ipose_t half_pose = pose_at_cell(6, 2, 2 * (polar_cell_min_size_mm(&g_geom, 6) / 2 + 1), 0, 0);
    g_grid.vis[polar_cell_make(4, 33)] = POLAR_LOGODDS_MIN;
    g_before = g_grid;
    for (int i = 0; i < 40; ++i) {
        polar_update_result_t res;
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &full_pose, &res), EXPLORE_OK);
        assert_int_equal(res.full, 11); /* saturated cells still count as updated */
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &half_pose, &res), EXPLORE_OK);
        assert_int_equal(res.half, 7);
        for (uint32_t k = 0; k <= 10; ++k) {
            assert_true(g_grid.vis[polar_cell_make(k, 33)] <= POLAR_LOGODDS_MAX);
        }
        if (i == 0) {
            assert_int_equal(g_grid.vis[polar_cell_make(4, 33)], POLAR_LOGODDS_MIN + POLAR_VIS_SEEN);
            assert_int_equal(g_grid.vis[polar_cell_make(6, 2)], POLAR_VIS_SEEN / 2);
        }
    }
    for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        uint32_t ring = polar_cell_ring((uint16_t)c);
        uint32_t sector = polar_cell_sector((uint16_t)c);
        bool line = (sector == 33 && ring <= 10) || (sector == 2 && ring <= 6);
        assert_int_equal(g_grid.vis[c], line ? POLAR_LOGODDS_MAX : 0);
        assert_int_equal(g_grid.occ[c], 0);
    }
}

/* Beyond the outer radius: EXPLORE_ERR_EMPTY, grid untouched. Bad arguments: EXPLORE_ERR_ARG,
 * grid untouched. */
static void test_sightline_errors(void **state)
{
    (void)state;
    g_grid.vis[polar_cell_make(3, 0)] = 12;
    g_before = g_grid;
    uint16_t list[8];
    polar_update_result_t res;
    static const int32_t far[][2] = {{9000, 0}, {8000, 0}, {0, -8000}, {-6000, 6000}, {100000, -5}};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; ++i) {
        ipose_t pose = pose_exact(far[i][0], far[i][1], 0);
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_ERR_EMPTY);
        assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, NULL), EXPLORE_ERR_EMPTY);
    }
    /* The midpoint decides: a box reaching into the grid whose midpoint is outside. */
    ipose_t pose = pose_box(8500, 0, 0, 2000, 0, 0);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_ERR_EMPTY);
    assert_int_equal(changed_cells(list, 8), 0);
    /* Just inside the outer radius: the whole outermost sector line. */
    pose = pose_exact(7999, 0, 0);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &pose, &res), EXPLORE_OK);
    assert_int_equal(res.full, R);
    assert_sightline_delta(R - 1, 0, POLAR_VIS_SEEN);
    g_before = g_grid;

    pose = pose_exact(1000, 0, 0);
    assert_int_equal(polar_grid_mark_sightline(NULL, &g_geom, &pose, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, NULL, &pose, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, NULL, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_sightline(NULL, NULL, NULL, NULL), EXPLORE_ERR_ARG);
    ipose_t bad = pose;
    bad.x = iv(-INF, 5);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &bad, &res), EXPLORE_ERR_ARG);
    bad = pose;
    bad.y = iv(INTERVAL_SAFE_MM, INTERVAL_SAFE_MM + 1);
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &bad, &res), EXPLORE_ERR_ARG);
    bad = pose;
    bad.x = iv(10, 5); /* empty interval */
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &bad, &res), EXPLORE_ERR_ARG);
    bad = pose;
    bad.theta.lo = INT32_MIN;
    assert_int_equal(polar_grid_mark_sightline(&g_grid, &g_geom, &bad, &res), EXPLORE_ERR_ARG);
    assert_int_equal(changed_cells(list, 8), 0);
}

static void test_arguments_are_checked(void **state)
{
    (void)state;
    ipose_t pose = pose_exact(1000, 0, 0);
    polar_update_result_t res;
    assert_int_equal(polar_grid_update_beam(NULL, &g_geom, &pose, 0, 100, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_update_beam(&g_grid, NULL, &pose, 0, 100, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, NULL, 0, 100, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 0, -1, true, &res), EXPLORE_ERR_ARG);
    ipose_t bad = pose;
    bad.x = iv(-INF, 5);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &bad, 0, 100, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &bad, true, &res), EXPLORE_ERR_ARG);
    bad = pose;
    bad.y = iv(INTERVAL_SAFE_MM, INTERVAL_SAFE_MM + 1);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &bad, 0, 100, true, &res), EXPLORE_ERR_ARG);
    bad = pose;
    bad.theta.lo = INT32_MIN;
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &bad, 0, 100, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_visibility(NULL, &g_geom, &pose, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_visibility(&g_grid, NULL, &pose, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, NULL, true, &res), EXPLORE_ERR_ARG);
    assert_int_equal(polar_grid_init(NULL), EXPLORE_ERR_ARG);
    uint16_t list[8];
    assert_int_equal(changed_cells(list, 8), 0);
    assert_false(polar_grid_is_free(NULL, 0));
    assert_false(polar_grid_is_free(&g_grid, EXPLORE_GRID_CELLS));
    /* A pose far off the grid at the edge of the safe range, a huge range: nothing breaks. */
    pose = pose_box(INTERVAL_SAFE_MM - 10, -INTERVAL_SAFE_MM + 10, 40000, 20, 20, 65536);
    assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, 123, INT32_MAX, true, &res), EXPLORE_OK);
    assert_int_equal(changed_cells(list, 8), 0);
}

/* Random beams from exact poses, against a dense reference walk of the same traced segment
 * (every integer t, the same rounding as the core): every cell the core changes is on the walk;
 * every cell the walk stays in for longer than any step that could jump it (the largest step of
 * the rings within two of it: a step moves the range by at most a step, and rings are wider
 * than 250 mm) is changed; the end cell of a hit is hit. */
static void test_random_beams_against_a_dense_walk(void **state)
{
    (void)state;
    rng_start("dense_walk");
    static uint8_t on_walk[EXPLORE_GRID_CELLS];
    static uint8_t must[EXPLORE_GRID_CELLS];
    long checked_runs = 0;
    long walk_cells = 0;
    long changed_total = 0;
    for (long i = 0; i < 400; ++i) {
        assert_int_equal(polar_grid_init(&g_grid), EXPLORE_OK);
        g_before = g_grid;
        int32_t x = (int32_t)rnd_range(-9000, 9000);
        int32_t y = (int32_t)rnd_range(-9000, 9000);
        int32_t th = (int32_t)rnd_range(-32768, 32767);
        int32_t ba = (int32_t)rnd_range(-40000, 40000);
        int32_t range = (int32_t)rnd_range(0, 9000);
        bool hit = rnd() % 2u == 0u;
        ipose_t pose = pose_exact(x, y, th);
        polar_update_result_t res;
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, ba, range, hit, &res), EXPLORE_OK);
        assert_int_equal(res.half + res.skipped, 0);

        int32_t phi = trig_wrap_bam(th + ba);
        int64_t ux = trig_cos(phi);
        int64_t uy = trig_sin(phi);
        memset(on_walk, 0, sizeof on_walk);
        memset(must, 0, sizeof must);
        uint16_t end_cell = POLAR_NO_CELL;
        uint16_t run_cell = POLAR_NO_CELL;
        int64_t run_len = 0;
        for (int64_t t = 0; t <= range + 1; ++t) {
            uint16_t c = POLAR_NO_CELL;
            if (t <= range) {
                geom_point_t p = {(int32_t)(x + imath_shr_floor(t * ux + 16384, 15u)),
                                  (int32_t)(y + imath_shr_floor(t * uy + 16384, 15u))};
                if (polar_point_to_cell(&g_geom, p, &c) != EXPLORE_OK) {
                    c = POLAR_NO_CELL;
                }
                if (t == range) {
                    end_cell = c;
                }
            }
            if (c != POLAR_NO_CELL) {
                on_walk[c] = 1;
            }
            if (c != run_cell) {
                if (run_cell != POLAR_NO_CELL) {
                    uint32_t k = polar_cell_ring(run_cell);
                    int32_t smax = 0;
                    for (int32_t j = (int32_t)k - 2; j <= (int32_t)k + 2; ++j) {
                        if (j >= 0 && j < R && g_geom.step_mm[j] > smax) {
                            smax = g_geom.step_mm[j];
                        }
                    }
                    if (run_len > smax) {
                        must[run_cell] = 1;
                        ++checked_runs;
                    }
                }
                run_cell = c;
                run_len = 0;
            }
            ++run_len;
        }
        int changed = 0;
        for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
            int d = (int)g_grid.occ[c];
            walk_cells += on_walk[c];
            if (d != 0) {
                ++changed;
                ++changed_total;
                assert_true(on_walk[c]);
                if (hit && c == end_cell) {
                    assert_int_equal(d, POLAR_OCC_HIT);
                } else {
                    assert_int_equal(d, POLAR_OCC_MISS);
                }
            } else if (must[c] && !(hit && c == end_cell)) {
                fprintf(stderr, "beam %ld missed cell %u (ring %u)\n", i, c, polar_cell_ring((uint16_t)c));
                fail();
            }
        }
        if (hit && end_cell != POLAR_NO_CELL) {
            assert_int_equal(g_grid.occ[end_cell], POLAR_OCC_HIT);
        }
        assert_int_equal(changed, res.full);
    }
    printf("dense walks: %ld cells on the walks, %ld updated; %ld runs long enough that they must be "
           "caught, all caught\n", walk_cells, changed_total, checked_runs);
}

/* The update rule as polar_grid.h states it: u = ceil(max(w(x), w(y)) / 2) +
 * ceil(d·w(theta)·205888 / 2^32); full when 2u <= m, half when u <= m, else skipped. */
static void spec_rule(const polar_geometry_t *geom, const ipose_t *pose, uint16_t cell, int64_t d, int8_t *v,
                      int32_t inc, polar_update_result_t *res)
{
    const uint64_t wx = interval_width(pose->x);
    const uint64_t wy = interval_width(pose->y);
    const uint64_t wt = interval_width(interval_angle_normalize(pose->theta));
    const uint64_t u = ((wx > wy ? wx : wy) + 1u) / 2u + ((uint64_t)d * wt * 205888u + 0xFFFFFFFFu) / (UINT64_C(1) << 32);
    const uint64_t m = (uint64_t)polar_cell_min_size_mm(geom, polar_cell_ring(cell));
    int32_t add = 0;
    if (2u * u <= m) {
        add = inc;
        ++res->full;
    } else if (u <= m) {
        add = inc / 2;
        ++res->half;
    } else {
        ++res->skipped;
        return;
    }
    int32_t nv = *v + add;
    *v = (int8_t)(nv > POLAR_LOGODDS_MAX ? POLAR_LOGODDS_MAX : (nv < POLAR_LOGODDS_MIN ? POLAR_LOGODDS_MIN : nv));
}

/* One beam walked as polar_grid.h specifies it, for a beam that starts inside the grid (a disc:
 * once out, it never comes back): samples at t = 0 and then every step_mm of the ring of the
 * sample's cell, each sample's cell polar_point_to_cell of o + round(t·u / 2^15) (the last at
 * t = range); a cell left is freed once with d = the t of the first sample past it, and the cell
 * of the last sample with d = range; the end cell of a hit gets the hit with d = range instead. */
static void spec_beam(polar_grid_t *grid, const polar_geometry_t *geom, const ipose_t *pose, int32_t beam_bam,
                      int32_t range, bool hit, polar_update_result_t *res)
{
    const int32_t ox = interval_mid(pose->x);
    const int32_t oy = interval_mid(pose->y);
    const int32_t phi = trig_wrap_bam(interval_mid(interval_angle_normalize(pose->theta)) + beam_bam);
    const int64_t ux = trig_cos(phi);
    const int64_t uy = trig_sin(phi);
    static uint8_t freed[CELLS_TOTAL];
    memset(freed, 0, sizeof freed);
    uint16_t end = POLAR_NO_CELL;
    if (hit) {
        geom_point_t e = {(int32_t)(ox + imath_shr_floor((int64_t)range * ux + 16384, 15u)),
                          (int32_t)(oy + imath_shr_floor((int64_t)range * uy + 16384, 15u))};
        if (polar_point_to_cell(geom, e, &end) != EXPLORE_OK) {
            end = POLAR_NO_CELL;
        }
    }
    uint16_t cur = POLAR_NO_CELL;
    int64_t t = 0;
    for (;;) {
        const bool last = t >= range;
        if (last) {
            t = range;
        }
        geom_point_t q = {(int32_t)(ox + imath_shr_floor(t * ux + 16384, 15u)),
                          (int32_t)(oy + imath_shr_floor(t * uy + 16384, 15u))};
        uint16_t c;
        if (polar_point_to_cell(geom, q, &c) != EXPLORE_OK) {
            c = POLAR_NO_CELL;
        }
        if (c != cur) {
            if (cur != POLAR_NO_CELL && cur != end && !freed[cur]) {
                freed[cur] = 1;
                spec_rule(geom, pose, cur, t, &grid->occ[cur], POLAR_OCC_MISS, res);
            }
            cur = c;
        }
        if (last || c == POLAR_NO_CELL) {
            break; /* out of the disc: no cell further on */
        }
        t += geom->step_mm[polar_cell_ring(c)];
    }
    if (cur != POLAR_NO_CELL && cur != end && !freed[cur]) {
        spec_rule(geom, pose, cur, t, &grid->occ[cur], POLAR_OCC_MISS, res); /* crossed up to the range */
    }
    if (end != POLAR_NO_CELL) {
        spec_rule(geom, pose, end, range, &grid->occ[end], POLAR_OCC_HIT, res);
    }
}

/* The walk is its specification, bit for bit: random geometries, pose boxes from exact to wide
 * (full, half and skipped updates), origins anywhere in the grid, beams from a few mm to beyond
 * it, each beam alone and whole rings of them; every cell's log-odds and every count agree. */
static void test_walk_matches_its_specification(void **state)
{
    (void)state;
    rng_start("walk_spec");
    static polar_grid_t got;
    static polar_grid_t want;
    long beams = 0;
    long cells = 0;
    polar_update_result_t counted = {0u, 0u, 0u, 0u};
    for (long g = 0; g < 24; ++g) {
        polar_geometry_def_t def = polar_geometry_default_def();
        if (g > 0) {
            def.first_ring_mm = (int32_t)rnd_range(POLAR_MIN_FIRST_RING_MM, 600);
            def.outer_radius_mm = (int32_t)rnd_range(def.first_ring_mm * R, POLAR_MAX_OUTER_RADIUS_MM);
        }
        polar_geometry_t geom;
        assert_int_equal(polar_geometry_init(&geom, &def), EXPLORE_OK);
        const int32_t outer = polar_outer_radius_mm(&geom);
        for (long i = 0; i < 120; ++i) {
            /* an origin inside the grid, in a box of random widths */
            int32_t x;
            int32_t y;
            do {
                x = (int32_t)rnd_range(-outer, outer);
                y = (int32_t)rnd_range(-outer, outer);
            } while ((int64_t)x * x + (int64_t)y * y >= ((int64_t)outer - 2) * (outer - 2));
            const int32_t wide = (int32_t)rnd_range(0, 3);
            const int32_t wxy = wide == 0 ? 0 : (int32_t)rnd_range(0, wide == 1 ? 60 : 900);
            const int32_t wt = wide == 0 ? 0 : (int32_t)rnd_range(0, wide == 1 ? 200 : 6000);
            const ipose_t pose = pose_box(x, y, (int32_t)rnd_range(-32768, 32767), wxy,
                                          (int32_t)rnd_range(0, wxy + 1), wt);
            /* one beam */
            const int32_t ba = (int32_t)rnd_range(-40000, 40000);
            const int32_t range = (int32_t)(rnd() % 4u == 0u ? rnd_range(0, 300) : rnd_range(0, 2 * outer + 3000));
            const bool hit = rnd() % 2u == 0u;
            assert_int_equal(polar_grid_init(&got), EXPLORE_OK);
            assert_int_equal(polar_grid_init(&want), EXPLORE_OK);
            polar_update_result_t r_got;
            polar_update_result_t r_want = {0u, 0u, 0u, 0u};
            assert_int_equal(polar_grid_update_beam(&got, &geom, &pose, ba, range, hit, &r_got), EXPLORE_OK);
            spec_beam(&want, &geom, &pose, ba, range, hit, &r_want);
            assert_memory_equal(got.occ, want.occ, sizeof got.occ);
            assert_int_equal(r_got.full, r_want.full);
            assert_int_equal(r_got.half, r_want.half);
            assert_int_equal(r_got.skipped, r_want.skipped);
            /* a ring of beams from the same box */
            const uint32_t count = (uint32_t)rnd_range(1, 24);
            const uint16_t range_max = (uint16_t)rnd_range(200, 8000);
            uint16_t ranges[24];
            for (uint32_t b = 0; b < count; ++b) {
                ranges[b] = (uint16_t)rnd_range(0, range_max + 500);
            }
            assert_int_equal(polar_grid_init(&got), EXPLORE_OK);
            assert_int_equal(polar_grid_init(&want), EXPLORE_OK);
            polar_update_result_t ring_want = {0u, 0u, 0u, 0u};
            assert_int_equal(polar_grid_update_ring(&got, &geom, &pose, ranges, count, range_max, &r_got), EXPLORE_OK);
            for (uint32_t b = 0; b < count; ++b) {
                const int32_t r = ranges[b] > range_max ? range_max : ranges[b];
                spec_beam(&want, &geom, &pose, (int32_t)((b * 65536u) / count), r, r < range_max, &ring_want);
            }
            assert_memory_equal(got.occ, want.occ, sizeof got.occ);
            assert_int_equal(r_got.full, ring_want.full);
            assert_int_equal(r_got.half, ring_want.half);
            assert_int_equal(r_got.skipped, ring_want.skipped);
            beams += 1 + (long)count;
            cells += r_want.full + r_want.half + r_want.skipped + ring_want.full + ring_want.half + ring_want.skipped;
            counted.full = (uint16_t)(counted.full + (r_want.full > 0u));
            counted.half = (uint16_t)(counted.half + (r_want.half > 0u));
            counted.skipped = (uint16_t)(counted.skipped + (r_want.skipped > 0u));
        }
    }
    /* the draws reach every outcome of the rule */
    assert_true(counted.full > 0u && counted.half > 0u && counted.skipped > 0u);
    printf("walk against its specification: %ld beams, %ld cell updates, all identical\n", beams, cells);
}

/* Random wide pose boxes: values stay within the limits, the counts add up. */
static void test_random_pose_boxes_keep_the_limits(void **state)
{
    (void)state;
    rng_start("random_boxes");
    for (long i = 0; i < 3000; ++i) {
        g_before = g_grid;
        ipose_t pose = pose_box((int32_t)rnd_range(-9000, 9000), (int32_t)rnd_range(-9000, 9000),
                                (int32_t)rnd_range(-32768, 32767), (int32_t)rnd_range(0, 200) * 2,
                                (int32_t)rnd_range(0, 200) * 2, (int32_t)rnd_range(0, 300) * 2);
        polar_update_result_t res;
        assert_int_equal(polar_grid_update_beam(&g_grid, &g_geom, &pose, (int32_t)rnd_range(-40000, 40000),
                                                (int32_t)rnd_range(0, 12000), rnd() % 2u == 0u, &res),
                         EXPLORE_OK);
        uint16_t list[256];
        int n = changed_cells(list, 256);
        assert_true(n <= res.full + res.half);
        assert_true(res.full + res.half + res.skipped <= POLAR_BEAM_MAX_SAMPLES);
        for (uint32_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
            assert_true(g_grid.occ[c] >= POLAR_LOGODDS_MIN && g_grid.occ[c] <= POLAR_LOGODDS_MAX);
        }
        if (rnd() % 4u == 0u) {
            assert_int_equal(polar_grid_mark_visibility(&g_grid, &g_geom, &pose, rnd() % 2u == 0u, &res) !=
                                 EXPLORE_ERR_ARG,
                             1);
        }
    }
}

int main(void)
{
    rng_seed_from_env();
    printf("test_polar_grid: seed 0x%llx, sizeof(polar_grid_t) %zu, sizeof(polar_geometry_t) %zu\n",
           (unsigned long long)g_seed, sizeof(polar_grid_t), sizeof(polar_geometry_t));
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_geometry_default_edges, setup),
        cmocka_unit_test_setup(test_geometry_definitions, setup),
        cmocka_unit_test_setup(test_cells_and_neighbours, setup),
        cmocka_unit_test_setup(test_point_lookup_edges, setup),
        cmocka_unit_test_setup(test_center_round_trip, setup),
        cmocka_unit_test_setup(test_cell_box_holds_its_points, setup),
        cmocka_unit_test_setup(test_box_cells_cover_the_box, setup),
        cmocka_unit_test_setup(test_box_cells_and_lookup_match_atan2, setup),
        cmocka_unit_test_setup(test_ring_is_its_beams, setup),
        cmocka_unit_test_setup(test_beam_along_a_sector_frees_then_hits, setup),
        cmocka_unit_test_setup(test_beam_without_hit_frees_to_its_range, setup),
        cmocka_unit_test_setup(test_beam_from_outside_the_grid, setup),
        cmocka_unit_test_setup(test_beam_sample_counts_stay_small, setup),
        cmocka_unit_test_setup(test_beam_across_the_seams, setup),
        cmocka_unit_test_setup(test_beam_updates_a_cell_once, setup),
        cmocka_unit_test_setup(test_repeated_updates_saturate, setup),
        cmocka_unit_test_setup(test_wide_pose_box_weakens_and_skips, setup),
        cmocka_unit_test_setup(test_heading_box_weakens_with_distance, setup),
        cmocka_unit_test_setup(test_visibility_marking, setup),
        cmocka_unit_test_setup(test_sightline_tight_box_marks_the_line_in_full, setup),
        cmocka_unit_test_setup(test_sightline_weight_is_the_robot_cells, setup),
        cmocka_unit_test_setup(test_sightline_saturates, setup),
        cmocka_unit_test_setup(test_sightline_errors, setup),
        cmocka_unit_test_setup(test_arguments_are_checked, setup),
        cmocka_unit_test_setup(test_random_beams_against_a_dense_walk, setup),
        cmocka_unit_test_setup(test_walk_matches_its_specification, setup),
        cmocka_unit_test_setup(test_random_pose_boxes_keep_the_limits, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
