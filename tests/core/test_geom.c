/*
 * test_geom.c — integer square root, atan2 in BAM, and the range / bearing intervals of boxes.
 *
 * References are exact or long double without libm: the square root is checked by squaring in
 * uint64_t; an angle a (BAM) is checked against a point p through the exact direction of a
 * (ref_sincos_bam): the angle between them is atan(cross / dot), which for the few BAM that
 * matter is cross/dot to within (cross/dot)^3/3; containment of a bearing in an arc is decided by
 * the signs of cross products with the arc's end directions. Property tests draw seeded random
 * cases from splitmix64 (EXPLORE_TEST_SEED replays another seed).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#define TEST_RNG_DEFAULT_SEED UINT64_C(0x6E0A1993)
#include "test_rng.h"

#include "geom.h"
#include "interval.h"
#include "trig.h"
#include "ref_trig.h"

#define PROP_CASES 100000L
#define INF INTERVAL_INF

/* ---- generator -------------------------------------------------------------------------- */


static int64_t rnd_range(int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)hi - (uint64_t)lo + 1u;
    uint64_t off = span == 0u ? rnd() : rnd() % span;
    return (int64_t)((uint64_t)lo + off);
}

/* ---- references ------------------------------------------------------------------------- */

/* Signed angle from direction a (BAM) to the point (x, y), BAM; valid when it is small (a few
 * hundred BAM at most): atan(T) = T - T^3/3 + T^5/5 with T = cross/dot. */
static long double angle_from(long double a_bam, long double x, long double y)
{
    long double s;
    long double c;
    ref_sincos_bam(a_bam, &s, &c);
    long double dot = x * c + y * s;
    long double cross = y * c - x * s;
    if (dot <= 0.0L) {
        return 1e9L; /* pointing the other way: a huge error */
    }
    long double t = cross / dot;
    long double rad = t - t * t * t / 3.0L + t * t * t * t * t / 5.0L;
    return rad * 32768.0L / ref_pi;
}

/* The exact bearing of an integer point, BAM in [-32768, 32768), by Newton's method on
 * x·sin a - y·cos a = 0 from geom_atan2_bam: within a BAM (1e-4 rad), and the error e becomes
 * about e^3/3 per step, so two steps reach long double precision. */
static long double ref_atan2(int64_t y, int64_t x)
{
    long double a = (long double)geom_atan2_bam((int32_t)y, (int32_t)x);
    for (int i = 0; i < 2; ++i) {
        a += angle_from(a, (long double)x, (long double)y);
    }
    if (a >= 32768.0L) {
        a -= 65536.0L;
    }
    if (a < -32768.0L) {
        a += 65536.0L;
    }
    return a;
}

/* ---- isqrt ------------------------------------------------------------------------------ */

static void check_isqrt(uint64_t n)
{
    uint64_t r = imath_isqrt64(n);
    assert_true(r * r <= n);
    if (r < UINT32_MAX) {
        assert_true((r + 1u) * (r + 1u) > n);
    } else {
        assert_int_equal(r, UINT32_MAX);
    }
}

static void test_isqrt_exhaustive_small_and_edges(void **state)
{
    (void)state;
    for (uint64_t n = 0u; n < (UINT64_C(1) << 18); ++n) {
        check_isqrt(n);
    }
    assert_int_equal(imath_isqrt64(0u), 0u);
    assert_int_equal(imath_isqrt64(UINT64_MAX), UINT32_MAX);
    assert_int_equal(imath_isqrt64(UINT64_C(1) << 62), UINT32_C(1) << 31);
    for (uint64_t r = UINT32_MAX - 1000u; r <= UINT32_MAX; ++r) {
        check_isqrt(r * r);
        check_isqrt(r * r - 1u);
        if (r < UINT32_MAX) {
            check_isqrt(r * r + 2u * r); /* (r+1)² - 1 */
        }
    }
}

static void test_isqrt_random(void **state)
{
    (void)state;
    rng_start("isqrt");
    for (long i = 0; i < PROP_CASES; ++i) {
        uint64_t n = rnd() >> (rnd() % 64u);
        check_isqrt(n);
        uint64_t r = rnd() >> 32;
        check_isqrt(r * r);
        if (r > 0u) {
            check_isqrt(r * r - 1u);
        }
    }
}

/* ---- atan2 ------------------------------------------------------------------------------ */

static long double g_max_err;

static void check_atan2(int64_t x, int64_t y)
{
    int32_t a = geom_atan2_bam((int32_t)y, (int32_t)x);
    assert_true(a >= -32768 && a < 32768);
    if (x == 0 && y == 0) {
        assert_int_equal(a, 0);
        return;
    }
    long double e = angle_from((long double)a, (long double)x, (long double)y);
    if (e < 0.0L) {
        e = -e;
    }
    if (e > g_max_err) {
        g_max_err = e;
    }
    if (!(e <= (long double)GEOM_ATAN2_MAX_ERR_BAM)) {
        fprintf(stderr, "atan2(%lld, %lld) = %d, error %.4Lf BAM\n", (long long)y, (long long)x,
                a, e);
    }
    assert_true(e <= (long double)GEOM_ATAN2_MAX_ERR_BAM);
}

static void test_atan2_exact_directions(void **state)
{
    (void)state;
    static const int32_t mags[] = {1, 2, 3, 1000, 65535, 1 << 29, INT32_MAX};
    for (size_t i = 0; i < sizeof mags / sizeof mags[0]; ++i) {
        int32_t m = mags[i];
        assert_int_equal(geom_atan2_bam(0, m), 0);
        assert_int_equal(geom_atan2_bam(m, 0), 16384);
        assert_int_equal(geom_atan2_bam(0, -m), -32768);
        assert_int_equal(geom_atan2_bam(-m, 0), -16384);
        assert_int_equal(geom_atan2_bam(m, m), 8192);
        assert_int_equal(geom_atan2_bam(m, -m), 24576);
        assert_int_equal(geom_atan2_bam(-m, -m), -24576);
        assert_int_equal(geom_atan2_bam(-m, m), -8192);
    }
    assert_int_equal(geom_atan2_bam(0, 0), 0);
    assert_int_equal(geom_atan2_bam(0, INT32_MIN), -32768);
    assert_int_equal(geom_atan2_bam(INT32_MIN, 0), -16384);
    assert_int_equal(geom_atan2_bam(INT32_MIN, INT32_MIN), -24576);
    check_atan2(INT32_MIN, INT32_MAX);
    check_atan2(INT32_MAX, INT32_MIN);
    check_atan2(INT32_MIN, 1);
    check_atan2(1, INT32_MIN);
}

/* Dense sweep: every integer point of the squares max(|x|, |y|) = m for m = 1..160 (all the
 * directions small vectors have), of the square m = 16384 (131072 directions, two per BAM), and
 * of one square near the int32_t limit; plus random points of every size. */
static void test_atan2_error_bound_dense_sweep(void **state)
{
    (void)state;
    g_max_err = 0.0L;
    for (int64_t m = 1; m <= 160; ++m) {
        for (int64_t k = -m; k < m; ++k) {
            check_atan2(m, k);
            check_atan2(-k, m);
            check_atan2(-m, -k);
            check_atan2(k, -m);
        }
    }
    const int64_t big[] = {16384, (INT64_C(1) << 31) - 1};
    for (size_t b = 0; b < 2; ++b) {
        int64_t m = big[b];
        int64_t stride = b == 0 ? 1 : 32767;
        for (int64_t k = -m; k < m; k += stride) {
            check_atan2(m, k);
            check_atan2(-k, m);
            check_atan2(-m, -k);
            check_atan2(k, -m);
        }
    }
    rng_start("atan2");
    for (long i = 0; i < PROP_CASES; ++i) {
        int shift = (int)(rnd() % 32u);
        int64_t x = (int64_t)(int32_t)(uint32_t)rnd() >> shift;
        int64_t y = (int64_t)(int32_t)(uint32_t)rnd() >> shift;
        check_atan2(x, y);
    }
    printf("geom_atan2_bam: largest error %.4Lf BAM (bound %d)\n", g_max_err,
           GEOM_ATAN2_MAX_ERR_BAM);
}

/* ---- boxes ------------------------------------------------------------------------------ */

static interval_t iv(int64_t lo, int64_t hi)
{
    interval_t a;
    a.lo = (int32_t)lo;
    a.hi = (int32_t)hi;
    return a;
}

static ivec2_t box_of(int64_t xlo, int64_t xhi, int64_t ylo, int64_t yhi)
{
    ivec2_t b;
    b.x = iv(xlo, xhi);
    b.y = iv(ylo, yhi);
    return b;
}

/* A random bounded interval: ends of every size class, sometimes on 0 or an axis-hugging 1. */
static interval_t rnd_side(void)
{
    static const int64_t mags[] = {4, 100, 10000, 1000000, INT64_C(1) << 29, INF - 1};
    int64_t m = mags[rnd() % 6u];
    int64_t w = mags[rnd() % 6u];
    int64_t lo = rnd_range(-m, m);
    switch (rnd() % 8u) {
    case 0: lo = 0; break;
    case 1: lo = 1; break;
    case 2: lo = -1; break;
    default: break;
    }
    int64_t hi = lo + rnd_range(0, w);
    if (rnd() % 8u == 0u) {
        hi = lo; /* degenerate */
    }
    if (rnd() % 10u == 0u) {
        hi = lo < 0 ? 0 : hi; /* an edge on the axis */
    }
    if (hi > INF - 1) {
        hi = INF - 1;
    }
    return iv(lo, hi);
}

static long double pick_real(interval_t a)
{
    switch (rnd() % 4u) {
    case 0: return (long double)a.lo;
    case 1: return (long double)a.hi;
    default: {
        long double v = (long double)a.lo + rnd_unit() * ((long double)a.hi - (long double)a.lo);
        return v > (long double)a.hi ? (long double)a.hi : v;
    }
    }
}

static bool box_has_origin(ivec2_t b)
{
    return b.x.lo <= 0 && b.x.hi >= 0 && b.y.lo <= 0 && b.y.hi >= 0;
}

static long double clampl(long double v, long double lo, long double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static void test_box_range_sound_and_tight(void **state)
{
    (void)state;
    rng_start("box_range");
    for (long i = 0; i < PROP_CASES; ++i) {
        ivec2_t b = ivec2_make(rnd_side(), rnd_side());
        interval_t r = geom_box_range(b);
        assert_true(r.lo >= 0 && r.lo <= r.hi);
        long double lo2 = (long double)r.lo * (long double)r.lo;
        long double hi2 = r.hi == INF ? 1e30L : (long double)r.hi * (long double)r.hi;
        for (int k = 0; k < 6; ++k) {
            long double x = pick_real(b.x);
            long double y = pick_real(b.y);
            long double d2 = x * x + y * y;
            assert_true(lo2 <= d2 * (1.0L + 1e-18L));
            assert_true(d2 <= hi2 * (1.0L + 1e-18L));
        }
        /* Tight: floor of the nearest distance, ceil of the farthest. */
        long double nx = clampl(0.0L, (long double)b.x.lo, (long double)b.x.hi);
        long double ny = clampl(0.0L, (long double)b.y.lo, (long double)b.y.hi);
        long double near2 = nx * nx + ny * ny;
        long double l1 = (long double)r.lo + 1.0L;
        assert_true(l1 * l1 > near2 || r.lo == INF - 1); /* INF - 1: saturated */
        if (box_has_origin(b)) {
            assert_int_equal(r.lo, 0);
        }
        long double fx = (long double)(-b.x.lo > b.x.hi ? -(int64_t)b.x.lo : b.x.hi);
        long double fy = (long double)(-b.y.lo > b.y.hi ? -(int64_t)b.y.lo : b.y.hi);
        long double far2 = fx * fx + fy * fy;
        if (r.hi != INF) {
            long double h1 = (long double)r.hi - 1.0L;
            assert_true(h1 < 0.0L || h1 * h1 < far2);
        }
    }
    /* Unbounded boxes: the upper end is unbounded, the lower end still the nearest distance. */
    ivec2_t u = box_of(3, INF, -INF, 4);
    interval_t r = geom_box_range(u);
    assert_int_equal(r.lo, 3);
    assert_int_equal(r.hi, INF);
    r = geom_box_range(box_of(-INF, -30, 40, INF));
    assert_int_equal(r.lo, 50);
    assert_int_equal(r.hi, INF);
    r = geom_box_range(box_of(-5, 5, -5, 5));
    assert_int_equal(r.lo, 0);
    assert_int_equal(r.hi, 8); /* ceil(5·√2) */
    r = geom_box_range(box_of(3, 3, 4, 4));
    assert_int_equal(r.lo, 5);
    assert_int_equal(r.hi, 5);
}

static long double absl(long double v)
{
    return v < 0.0L ? -v : v;
}

/* The direction of angle a (BAM) as a unit vector. */
static void dir_of(long double a, long double *dx, long double *dy)
{
    ref_sincos_bam(a, dy, dx);
}

/* An arc's end directions, computed once per arc. */
typedef struct arc_dirs {
    long double lx, ly, hx, hy;
    bool wide; /* wider than a half turn */
} arc_dirs_t;

static arc_dirs_t arc_dirs_of(interval_t a)
{
    arc_dirs_t d;
    dir_of((long double)a.lo, &d.lx, &d.ly);
    dir_of((long double)a.hi, &d.hx, &d.hy);
    d.wide = (int64_t)a.hi - a.lo > 32768;
    return d;
}

/* True when the point's bearing lies in the arc (not the full turn). */
static bool arc_holds(const arc_dirs_t *d, long double x, long double y)
{
    long double eps = (absl(x) + absl(y)) * 1e-15L;
    long double c_lo = d->lx * y - d->ly * x; /* > 0: p is counter-clockwise of lo */
    long double c_hi = x * d->hy - y * d->hx; /* > 0: p is clockwise of hi */
    if (!d->wide) {
        return c_lo >= -eps && c_hi >= -eps;
    }
    /* A wider arc: p is in it unless strictly inside the complement (hi, lo + turn). */
    return !(c_hi < -eps && c_lo < -eps);
}

static void check_bearing_box(ivec2_t b)
{
    interval_t a = geom_box_bearing(b);
    assert_true(a.lo >= -32768 && a.lo < 32768 && a.lo <= a.hi && (int64_t)a.hi - a.lo <= 65536);
    if (box_has_origin(b)) {
        assert_true(interval_angle_is_full(a));
        return;
    }
    assert_false(interval_angle_is_full(a));
    /* Sound: corners, points on the edges, interior points. */
    arc_dirs_t dirs = arc_dirs_of(a);
    for (int k = 0; k < 8; ++k) {
        long double x = k < 4 ? (long double)((k & 1) ? b.x.hi : b.x.lo) : pick_real(b.x);
        long double y = k < 4 ? (long double)((k & 2) ? b.y.hi : b.y.lo) : pick_real(b.y);
        if (!arc_holds(&dirs, x, y)) {
            fprintf(stderr, "box [%d,%d]x[%d,%d] bearing [%d,%d] misses (%.3Lf, %.3Lf)\n",
                    b.x.lo, b.x.hi, b.y.lo, b.y.hi, a.lo, a.hi, x, y);
        }
        assert_true(arc_holds(&dirs, x, y));
    }
    /* Tight: the exact arc of the corners, widened by at most 2·GEOM_ATAN2_MAX_ERR_BAM + 1. */
    long double c0 = ref_atan2(b.y.lo, b.x.lo);
    long double mn = 0.0L;
    long double mx = 0.0L;
    for (int k = 1; k < 4; ++k) {
        long double c = ref_atan2((k & 2) ? b.y.hi : b.y.lo, (k & 1) ? b.x.hi : b.x.lo);
        long double o = c - c0;
        if (o >= 32768.0L) {
            o -= 65536.0L;
        }
        if (o < -32768.0L) {
            o += 65536.0L;
        }
        mn = o < mn ? o : mn;
        mx = o > mx ? o : mx;
    }
    long double exact_w = mx - mn;
    long double w = (long double)((int64_t)a.hi - a.lo);
    assert_true(w >= exact_w);
    assert_true(w <= exact_w + 2.0L * (long double)GEOM_ATAN2_MAX_ERR_BAM + 2.0L);
}

static void test_box_bearing_sound_and_tight(void **state)
{
    (void)state;
    rng_start("box_bearing");
    for (long i = 0; i < PROP_CASES; ++i) {
        check_bearing_box(ivec2_make(rnd_side(), rnd_side()));
    }
    /* Hand-picked: an arc of almost a half turn (a long box just above the origin), boxes on the
     * ±180° seam, boxes touching the origin from each side. */
    check_bearing_box(box_of(-1000000, 1000000, 1, 2));
    check_bearing_box(box_of(-2000000000, 2000000000, 1, 1));
    check_bearing_box(box_of(-2000000000, 2000000000, -1, -1));
    check_bearing_box(box_of(-100, -50, -10, 10));
    check_bearing_box(box_of(-INF + 1, -1, -INF + 1, INF - 1));
    check_bearing_box(box_of(0, 5, 1, 5));
    check_bearing_box(box_of(1, 1, 0, 0));
    interval_t a = geom_box_bearing(box_of(-100, -50, -10, 10));
    assert_true(interval_angle_contains(a, 32767) && interval_angle_contains(a, -32768));
    assert_true(interval_angle_is_full(geom_box_bearing(box_of(-1, 1, -1, 1))));
    assert_true(interval_angle_is_full(geom_box_bearing(box_of(0, 5, 0, 5))));
    assert_true(interval_angle_is_full(geom_box_bearing(box_of(5, INF, 1, 2))));
    a = geom_box_bearing(box_of(10, 10, 10, 10));
    assert_int_equal(a.lo, 8192 - GEOM_ATAN2_MAX_ERR_BAM);
    assert_int_equal(a.hi, 8192 + GEOM_ATAN2_MAX_ERR_BAM);
}

int main(void)
{
    rng_seed_from_env();
    printf("test_geom: seed 0x%llx\n", (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isqrt_exhaustive_small_and_edges),
        cmocka_unit_test(test_isqrt_random),
        cmocka_unit_test(test_atan2_exact_directions),
        cmocka_unit_test(test_atan2_error_bound_dense_sweep),
        cmocka_unit_test(test_box_range_sound_and_tight),
        cmocka_unit_test(test_box_bearing_sound_and_tight),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
