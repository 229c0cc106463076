/*
 * test_interval.c — interval arithmetic: soundness and width properties on seeded random inputs,
 * edge cases, and the determinism digest.
 *
 * Property tests draw PROP_CASES random cases per operation from splitmix64 (seed printed; set
 * EXPLORE_TEST_SEED to replay another), pick points inside the input intervals (both ends and
 * uniform interior points, real-valued where the operation is continuous), compute the exact
 * result and assert that it lies inside the interval result, and assert each width bound that
 * interval.h states.
 *
 * Exactness of the reference: integer operations are checked in int64_t / uint64_t, exactly.
 * Trigonometric ones are checked against the mathematical value computed in long double without
 * libm (ref_sincos_bam: exact reduction to an eighth of a turn, then Taylor series; relative error
 * near 1e-19). The only tolerance is REF_EPS_MM / REF_EPS_LSB, which covers the reference's own
 * rounding (< 1e-8 mm for |values| < 2^32) and is a million times smaller than one LSB: the
 * results under test are never loosened.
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

#include "interval.h"
#include "ref_trig.h"
#include "trig.h"
#include "interval_digest.h"

#define PROP_CASES 100000L
#define E TRIG_MAX_ERR_LSB
#define INF INTERVAL_INF
#define REF_EPS_MM 1e-6L   /* tolerance of the long double reference, mm */
#define REF_EPS_LSB 1e-9L  /* tolerance of the long double reference, Q15 LSB or BAM */

/* ---- generator -------------------------------------------------------------------------- */


/* Uniform in [lo, hi] (modulo bias is irrelevant here). */
static int64_t rnd_range(int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)hi - (uint64_t)lo + 1u;
    uint64_t off = span == 0u ? rnd() : rnd() % span;
    return (int64_t)((uint64_t)lo + off);
}

static bool rnd_one_in(uint64_t n)
{
    return rnd() % n == 0u;
}

/* Uniform in [0, 1). */
/* Each property test restarts the generator from the seed and its own name. */
/* Size classes of interval ends and widths, mm. */
static const int64_t k_mag[] = {0, 16, 1024, 65536, INT64_C(1) << 24, INTERVAL_SAFE_MM, INF - 1};
#define MAG_SAFE 5 /* up to INTERVAL_SAFE_MM */
#define MAG_ALL 6  /* up to the int32_t edge */

static interval_t iv(int64_t lo, int64_t hi)
{
    interval_t a;
    a.lo = (int32_t)lo;
    a.hi = (int32_t)hi;
    return a;
}

static interval_t rnd_interval(int max_class)
{
    int64_t cap = k_mag[max_class];
    int64_t m = k_mag[rnd_range(0, max_class)];
    int64_t wm = k_mag[rnd_range(0, max_class)];
    int64_t lo = rnd_range(-m, m);
    int64_t hi = lo + rnd_range(0, wm);
    if (hi > cap) {
        hi = cap;
    }
    return iv(lo, hi);
}

static interval_t rnd_unbounded_ends(interval_t a)
{
    if (rnd_one_in(32)) {
        a.lo = -INF;
    }
    if (rnd_one_in(32)) {
        a.hi = INF;
    }
    return a;
}

/* An angle interval, BAM: often normalised, sometimes not; widths from 0 to beyond a turn;
 * ends often on or next to an axis angle, where the extremes and the exact table values are. */
static interval_t rnd_angle(void)
{
    static const int64_t k_aw[] = {0, 16, 256, 4096, 16384, 65535, 65536, 200000};
    int64_t lo;
    if (rnd_one_in(8)) {
        lo = rnd_range(-(INT64_C(1) << 28), INT64_C(1) << 28);
    } else if (rnd_one_in(6)) {
        lo = rnd_range(-2, 2) * 16384 + rnd_range(-2, 2);
    } else {
        lo = rnd_range(-32768, 32767);
    }
    int64_t wm = k_aw[rnd_range(0, 7)];
    int64_t w = (wm >= 65536 && rnd_one_in(2)) ? wm : rnd_range(0, wm);
    if (rnd_one_in(10)) {
        w = 16384 * rnd_range(0, 4) - lo % 16384; /* end on an axis */
        if (w < 0) {
            w = 0;
        }
    }
    return iv(lo, lo + w);
}

/* A point of a bounded interval: an end, or uniform inside. */
static int64_t pick_int(interval_t a)
{
    switch (rnd() % 4u) {
    case 0: return a.lo;
    case 1: return a.hi;
    default: return rnd_range(a.lo, a.hi);
    }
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

/* Finite stand-ins for the points of an interval that may have unbounded ends. */
static int64_t pick_int_any(interval_t a)
{
    interval_t f = a;
    if (f.lo == -INF) {
        f.lo = f.hi == INF ? -(INF - 1) : (int32_t)(f.hi > -(INF - 1) + 1000 ? f.hi - 1000 : -(INF - 1));
    }
    if (f.hi == INF) {
        f.hi = f.lo < INF - 1001 ? f.lo + 1000 : INF - 1;
    }
    return pick_int(f);
}

/* ---- references ------------------------------------------------------------------------- */


static int64_t floor_div(int64_t n, int64_t d) /* d > 0 */
{
    int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}

static int64_t ceil_div(int64_t n, int64_t d) /* d > 0 */
{
    int64_t q = n / d;
    return (n % d != 0 && n > 0) ? q + 1 : q;
}

static int64_t sat_lo(int64_t v)
{
    return v <= -INF ? -INF : (v >= INF ? INF - 1 : v);
}

static int64_t sat_hi(int64_t v)
{
    return v >= INF ? INF : (v <= -INF ? -INF + 1 : v);
}

static uint64_t abs_max(interval_t a)
{
    int64_t l = a.lo < 0 ? -(int64_t)a.lo : a.lo;
    int64_t h = a.hi < 0 ? -(int64_t)a.hi : a.hi;
    return (uint64_t)(l > h ? l : h);
}

static uint64_t isqrt_ceil(uint64_t n)
{
    uint64_t r = 0;
    for (uint64_t bit = UINT64_C(1) << 32; bit != 0; bit >>= 1) { /* largest r with r² <= n */
        uint64_t t = r | bit;
        if (t <= UINT64_C(0xFFFFFFFF) && t * t <= n) {
            r = t;
        }
    }
    return r * r == n ? r : r + 1;
}

static int64_t width(interval_t a)
{
    return (int64_t)a.hi - a.lo;
}

static bool bounded(interval_t a)
{
    return a.lo != -INF && a.hi != INF;
}

static bool same(interval_t a, interval_t b)
{
    return a.lo == b.lo && a.hi == b.hi;
}

static bool in_int(interval_t r, int64_t v)
{
    return (r.lo == -INF || r.lo <= v) && (r.hi == INF || v <= r.hi);
}

static bool in_real(interval_t r, long double v, long double eps)
{
    return (r.lo == -INF || (long double)r.lo - eps <= v) &&
           (r.hi == INF || v <= (long double)r.hi + eps);
}

/* The angle t (real, BAM) lies in angle interval r (normalised) up to eps. */
static bool in_angle(interval_t r, long double t, long double eps)
{
    long double w = (long double)width(r);
    if (w >= 65536.0L) {
        return true;
    }
    long double d = t - (long double)r.lo;
    long long q = (long long)(d / 65536.0L);
    if ((long double)q * 65536.0L > d) {
        --q;
    }
    d -= (long double)q * 65536.0L; /* in [0, 65536) */
    return d <= w + eps || d >= 65536.0L - eps;
}

static bool is_normal_angle(interval_t r)
{
    return r.lo >= -32768 && r.lo < 32768 && r.hi >= r.lo && width(r) <= 65536 &&
           (width(r) < 65536 || r.lo == -32768);
}

static int64_t norm_width(interval_t t)
{
    int64_t w = width(t);
    return w > 65536 ? 65536 : w;
}

/* The stated bound of interval_sin / interval_cos widths, Q15: min(65536, ceil(π·w) + 4E) — sin
 * moves at most π LSB per BAM, each table end is off by up to E and then widened by E. 355/113 > π
 * gives an integer upper bound of ceil(π·w). */
static int64_t trig_width_bound(interval_t t)
{
    int64_t w = norm_width(t);
    int64_t b = (355 * w + 112) / 113 + 4 * E;
    return b > 65536 ? 65536 : b;
}

/* The stated bound of one ivec2_rotate component width, mm (interval.h). */
static int64_t rotate_width_bound(ivec2_t v, interval_t theta)
{
    uint64_t mx = abs_max(v.x);
    uint64_t my = abs_max(v.y);
    int64_t w_lin = width(v.x) + width(v.y) + 2 +
                    ceil_div((int64_t)(mx + my) * trig_width_bound(theta), 32768);
    int64_t w_disc = 2 * (int64_t)isqrt_ceil(mx * mx + my * my);
    return w_lin < w_disc ? w_lin : w_disc;
}

/* ---- bookkeeping ------------------------------------------------------------------------ */

typedef struct prop {
    const char *name;
    long cases;
    long points;
    long violations;
    long saturated;
    long double worst_ratio; /* largest width / stated bound seen */
} prop_t;

static prop_t prop_begin(const char *name)
{
    prop_t p;
    memset(&p, 0, sizeof p);
    p.name = name;
    rng_start(name);
    return p;
}

static void prop_fail(prop_t *p, const char *fmt, ...)
{
    if (p->violations++ < 8) {
        va_list ap;
        va_start(ap, fmt);
        printf("  %s violation (case %ld): ", p->name, p->cases);
        vprintf(fmt, ap);
        printf("\n");
        va_end(ap);
    }
}

static void prop_ratio(prop_t *p, int64_t w, int64_t bound)
{
    long double r = bound > 0 ? (long double)w / (long double)bound : (w == 0 ? 0.0L : 1e9L);
    if (r > p->worst_ratio) {
        p->worst_ratio = r;
    }
}

static void prop_end(prop_t *p, const char *width_note)
{
    printf("%s: %ld cases, %ld points, %ld violations, %ld saturated; %s", p->name, p->cases,
           p->points, p->violations, p->saturated, width_note);
    if (p->worst_ratio > 0) {
        printf(" (max width/bound %.3Lf)", p->worst_ratio);
    }
    printf("\n");
    assert_true(p->cases >= PROP_CASES);
    assert_int_equal(p->violations, 0);
}

#define IVF "[%d, %d]"
#define IVA(a) (a).lo, (a).hi

/* ---- property tests: numbers ------------------------------------------------------------ */

static void test_prop_add(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_add");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_unbounded_ends(rnd_interval(MAG_ALL));
        interval_t b = rnd_unbounded_ends(rnd_interval(MAG_ALL));
        interval_t r = interval_add(a, b);
        /* exact: ends are the sums, saturated outward; unbounded ends stay unbounded */
        interval_t x = iv(a.lo == -INF || b.lo == -INF ? -INF : sat_lo((int64_t)a.lo + b.lo),
                          a.hi == INF || b.hi == INF ? INF : sat_hi((int64_t)a.hi + b.hi));
        if (!same(r, x)) {
            prop_fail(&p, IVF " + " IVF " = " IVF ", expected " IVF, IVA(a), IVA(b), IVA(r), IVA(x));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t v = pick_int_any(a) + pick_int_any(b);
            if (!in_int(r, v)) {
                prop_fail(&p, "%lld not in " IVF, (long long)v, IVA(r));
            }
        }
        if (bounded(r)) {
            if (width(r) != width(a) + width(b)) { /* w(a + b) = w(a) + w(b) */
                prop_fail(&p, "width");
            }
        } else {
            ++p.saturated;
        }
    }
    prop_end(&p, "w(a+b) == w(a)+w(b) whenever bounded");
}

static void test_prop_sub_neg(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_sub");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_unbounded_ends(rnd_interval(MAG_ALL));
        interval_t b = rnd_unbounded_ends(rnd_interval(MAG_ALL));
        interval_t r = interval_sub(a, b);
        interval_t x = iv(a.lo == -INF || b.hi == INF ? -INF : sat_lo((int64_t)a.lo - b.hi),
                          a.hi == INF || b.lo == -INF ? INF : sat_hi((int64_t)a.hi - b.lo));
        interval_t n = interval_neg(a);
        if (!same(r, x) || n.lo != -a.hi || n.hi != -a.lo) {
            prop_fail(&p, IVF " - " IVF " = " IVF ", expected " IVF, IVA(a), IVA(b), IVA(r), IVA(x));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t pa = pick_int_any(a);
            int64_t v = pa - pick_int_any(b);
            if (!in_int(r, v) || !in_int(n, -pa)) {
                prop_fail(&p, "%lld not in " IVF, (long long)v, IVA(r));
            }
        }
        if (bounded(r)) {
            if (width(r) != width(a) + width(b) || width(n) != width(a)) {
                prop_fail(&p, "width");
            }
        } else {
            ++p.saturated;
        }
    }
    prop_end(&p, "w(a-b) == w(a)+w(b) whenever bounded, w(-a) == w(a)");
}

static void corner_range(interval_t a, interval_t b, int64_t *lo, int64_t *hi)
{
    int64_t c[4] = {(int64_t)a.lo * b.lo, (int64_t)a.lo * b.hi, (int64_t)a.hi * b.lo,
                    (int64_t)a.hi * b.hi};
    *lo = *hi = c[0];
    for (int i = 1; i < 4; ++i) {
        if (c[i] < *lo) { *lo = c[i]; }
        if (c[i] > *hi) { *hi = c[i]; }
    }
}

static void test_prop_mul(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_mul");
    for (; p.cases < PROP_CASES; ++p.cases) {
        /* half the cases small enough (ends up to 2^16) that the product cannot saturate */
        interval_t a = rnd_unbounded_ends(rnd_interval(rnd_one_in(2) ? 3 : MAG_ALL));
        interval_t b = rnd_unbounded_ends(rnd_interval(rnd_one_in(2) ? 3 : MAG_ALL));
        if (rnd_one_in(64)) {
            b = iv(0, 0);
        }
        interval_t r = interval_mul(a, b);
        interval_t x;
        if ((a.lo == 0 && a.hi == 0) || (b.lo == 0 && b.hi == 0)) {
            x = iv(0, 0);
        } else if (!bounded(a) || !bounded(b)) {
            x = interval_whole();
        } else {
            int64_t lo;
            int64_t hi;
            corner_range(a, b, &lo, &hi);
            x = iv(sat_lo(lo), sat_hi(hi)); /* exact: the hull of the corners */
        }
        if (!same(r, x)) {
            prop_fail(&p, IVF " * " IVF " = " IVF ", expected " IVF, IVA(a), IVA(b), IVA(r), IVA(x));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t v = pick_int_any(a) * pick_int_any(b);
            if (!in_int(r, v)) {
                prop_fail(&p, "%lld not in " IVF, (long long)v, IVA(r));
            }
        }
        if (!bounded(r)) {
            ++p.saturated;
        }
    }
    prop_end(&p, "result == hull of the corner products whenever bounded");
}

static void test_prop_scale_q15(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_scale_q15");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_interval(MAG_ALL);
        interval_t s;
        if (rnd_one_in(8)) {
            int64_t lo = rnd_range(-(1 << 20), 1 << 20);
            s = iv(lo, lo + rnd_range(0, 1 << 20));
        } else {
            int64_t lo = rnd_range(-32768, 32768);
            s = iv(lo, rnd_range(lo, 32768));
        }
        interval_t r = interval_scale_q15(a, s);
        int64_t lo;
        int64_t hi;
        corner_range(a, s, &lo, &hi);
        interval_t x = iv(sat_lo(floor_div(lo, 32768)), sat_hi(ceil_div(hi, 32768)));
        if ((a.lo == 0 && a.hi == 0) || (s.lo == 0 && s.hi == 0)) {
            x = iv(0, 0);
        }
        if (!same(r, x)) {
            prop_fail(&p, IVF " x " IVF "/32768 = " IVF ", expected " IVF, IVA(a), IVA(s), IVA(r),
                      IVA(x));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t v = pick_int(a) * pick_int(s); /* value·32768 */
            if ((r.lo != -INF && (int64_t)r.lo * 32768 > v) ||
                (r.hi != INF && v > (int64_t)r.hi * 32768)) {
                prop_fail(&p, "%lld/32768 not in " IVF, (long long)v, IVA(r));
            }
        }
        if (bounded(r)) {
            /* w <= (|a|·w(s) + w(a)·|s|) / 32768 + 2 */
            int64_t bound = 2 + ceil_div((int64_t)abs_max(a) * width(s) +
                                             width(a) * (int64_t)abs_max(s), 32768);
            prop_ratio(&p, width(r), bound);
            if (width(r) > bound) {
                prop_fail(&p, "width %lld > %lld", (long long)width(r), (long long)bound);
            }
        } else {
            ++p.saturated;
        }
    }
    prop_end(&p, "result == [floor(min/32768), ceil(max/32768)]; w <= (|a|w(s)+w(a)|s|)/32768+2");
}

static void test_prop_scale_ratio(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_scale_ratio");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_interval(MAG_ALL);
        int64_t nm = k_mag[rnd_range(1, MAG_ALL)];
        int32_t num = (int32_t)rnd_range(-nm, nm);
        int32_t den = (int32_t)rnd_range(1, k_mag[rnd_range(1, MAG_ALL)]);
        interval_t r = iv(12345, 12346);
        if (rnd_one_in(50)) {
            den = (int32_t)-rnd_range(0, 1000);
            if (interval_scale_ratio(&r, a, num, den) != EXPLORE_ERR_ARG || r.lo != 12345) {
                prop_fail(&p, "den %d accepted", den);
            }
            continue;
        }
        if (interval_scale_ratio(&r, a, num, den) != EXPLORE_OK) {
            prop_fail(&p, "status");
            continue;
        }
        int64_t lo;
        int64_t hi;
        corner_range(a, iv(num, num), &lo, &hi);
        interval_t x = iv(sat_lo(floor_div(lo, den)), sat_hi(ceil_div(hi, den)));
        if (num == 0 || (a.lo == 0 && a.hi == 0)) {
            x = iv(0, 0);
        }
        if (!same(r, x)) {
            prop_fail(&p, IVF " x %d/%d = " IVF ", expected " IVF, IVA(a), num, den, IVA(r), IVA(x));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t v = pick_int(a) * num; /* value·den */
            if ((r.lo != -INF && (int64_t)r.lo * den > v) || (r.hi != INF && v > (int64_t)r.hi * den)) {
                prop_fail(&p, "%lld/%d not in " IVF, (long long)v, den, IVA(r));
            }
        }
        if (bounded(r)) {
            /* w <= w(a)·|num| / den + 2 */
            uint64_t lhs = (uint64_t)width(r) * (uint64_t)den;
            uint64_t rhs = (uint64_t)width(a) * (uint64_t)(num < 0 ? -(int64_t)num : num) +
                           2u * (uint64_t)den;
            if (lhs > rhs) {
                prop_fail(&p, "width");
            }
            prop_ratio(&p, width(r), (int64_t)(rhs / (uint64_t)den));
        } else {
            ++p.saturated;
        }
    }
    prop_end(&p, "result == [floor(min/den), ceil(max/den)]; w <= w(a)|num|/den + 2");
}

/* ---- property tests: angles ------------------------------------------------------------- */

static void check_trig_case(prop_t *p, interval_t t, bool is_cos)
{
    interval_t r = is_cos ? interval_cos(t) : interval_sin(t);
    if (r.lo < -32768 || r.hi > 32768 || r.lo > r.hi) {
        prop_fail(p, "range " IVF, IVA(r));
    }
    /* the true extremes over the real interval: the ends, and any axis peak inside it */
    long double tmin = 2.0L;
    long double tmax = -2.0L;
    long double ends[2] = {(long double)t.lo, (long double)t.hi};
    for (int i = 0; i < 2; ++i) {
        long double s;
        long double c;
        ref_sincos_bam(ends[i], &s, &c);
        long double v = is_cos ? c : s;
        if (v < tmin) { tmin = v; }
        if (v > tmax) { tmax = v; }
    }
    int64_t w = width(t);
    int64_t peak = is_cos ? 0 : 16384;
    int64_t d_max = (((peak - t.lo) % 65536) + 65536) % 65536; /* first peak at or after lo */
    int64_t d_min = (((peak + 32768 - t.lo) % 65536) + 65536) % 65536;
    if (d_max <= w) { tmax = 1.0L; }
    if (d_min <= w) { tmin = -1.0L; }
    /* soundness at the ends and at random interior points */
    for (int k = 0; k < 6; ++k, ++p->points) {
        long double a = k < 2 ? ends[k] : pick_real(t);
        long double s;
        long double c;
        ref_sincos_bam(a, &s, &c);
        long double v = 32768.0L * (is_cos ? c : s);
        if (!in_real(r, v, REF_EPS_LSB)) {
            prop_fail(p, "%s(" IVF ") = " IVF " misses %.6Lf at %.3Lf BAM", is_cos ? "cos" : "sin",
                      IVA(t), IVA(r), v, a);
        }
    }
    /* tightness: each end within 2E of the true extreme (table error E, widened by E) */
    if ((long double)r.hi > 32768.0L * tmax + 2 * E + REF_EPS_LSB ||
        (long double)r.lo < 32768.0L * tmin - 2 * E - REF_EPS_LSB) {
        prop_fail(p, "loose: " IVF " vs true [%.3Lf, %.3Lf]", IVA(r), 32768.0L * tmin,
                  32768.0L * tmax);
    }
    int64_t bound = trig_width_bound(t);
    prop_ratio(p, width(r), bound);
    if (width(r) > bound) {
        prop_fail(p, "width %lld > bound %lld for w(t) = %lld", (long long)width(r),
                  (long long)bound, (long long)w);
    }
}

static void test_prop_sin(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_sin");
    for (; p.cases < PROP_CASES; ++p.cases) {
        check_trig_case(&p, rnd_angle(), false);
    }
    prop_end(&p, "w <= min(65536, ceil(pi*w(t)) + 4E); each end within 2E of the true extreme");
}

static void test_prop_cos(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_cos");
    for (; p.cases < PROP_CASES; ++p.cases) {
        check_trig_case(&p, rnd_angle(), true);
    }
    prop_end(&p, "w <= min(65536, ceil(pi*w(t)) + 4E); each end within 2E of the true extreme");
}

static void test_prop_angle_add_sub(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_angle_add_sub");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_angle();
        interval_t b = rnd_angle();
        interval_t s = interval_angle_add(a, b);
        interval_t d = interval_angle_sub(a, b);
        interval_t n = interval_angle_neg(a);
        if (!is_normal_angle(s) || !is_normal_angle(d) || !is_normal_angle(n)) {
            prop_fail(&p, "not normalised");
        }
        int64_t wsum = norm_width(a) + norm_width(b);
        if (wsum > 65536) {
            wsum = 65536;
        }
        if (width(s) != wsum || width(d) != wsum || width(n) != norm_width(a)) {
            prop_fail(&p, "width " IVF " + " IVF " = " IVF, IVA(a), IVA(b), IVA(s));
        }
        for (int k = 0; k < 4; ++k, ++p.points) {
            int64_t x = pick_int(a);
            int64_t y = pick_int(b);
            if (!interval_angle_contains(s, trig_wrap_bam((int32_t)((x + y) % 65536))) ||
                !interval_angle_contains(d, trig_wrap_bam((int32_t)((x - y) % 65536))) ||
                !interval_angle_contains(n, trig_wrap_bam((int32_t)(-x % 65536)))) {
                prop_fail(&p, "%lld, %lld", (long long)x, (long long)y);
            }
            long double xr = pick_real(a);
            long double yr = pick_real(b);
            if (!in_angle(s, xr + yr, REF_EPS_LSB) || !in_angle(d, xr - yr, REF_EPS_LSB)) {
                prop_fail(&p, "real %.3Lf, %.3Lf", xr, yr);
            }
        }
    }
    prop_end(&p, "w(a±b) == min(65536, w(a)+w(b)), w(-a) == w(a)");
}

static void test_prop_angle_intersect_hull(void **state)
{
    (void)state;
    prop_t p = prop_begin("interval_angle_intersect_hull");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t a = rnd_angle();
        interval_t b = rnd_angle();
        if (rnd_one_in(4)) { /* force overlaps near the ends */
            b.lo = a.hi - (int32_t)rnd_range(-3, 3);
            b.hi = b.lo + (int32_t)rnd_range(0, 70000);
        }
        interval_t na = interval_angle_normalize(a);
        interval_t nb = interval_angle_normalize(b);
        /* two arcs meet iff one's start lies in the other */
        bool meet = interval_angle_contains(na, nb.lo) || interval_angle_contains(nb, na.lo);
        interval_t r = iv(777, 778);
        explore_status_t st = interval_angle_intersect(&r, a, b);
        if (meet != (st == EXPLORE_OK) || (!meet && r.lo != 777)) {
            prop_fail(&p, "status %d for " IVF " and " IVF, st, IVA(a), IVA(b));
            continue;
        }
        interval_t h = interval_angle_hull(a, b);
        if (!is_normal_angle(h) || (meet && !is_normal_angle(r))) {
            prop_fail(&p, "not normalised");
        }
        /* the result lies in one of the arcs, so it is no wider than the narrower one */
        if (meet && width(r) > (width(na) < width(nb) ? width(na) : width(nb))) {
            prop_fail(&p, "intersection wider than an input");
        }
        if (width(h) < width(na) || width(h) < width(nb)) {
            prop_fail(&p, "hull narrower than an input");
        }
        int32_t probes[8] = {na.lo, na.hi, nb.lo, nb.hi, 0, 0, 0, 0};
        for (int k = 4; k < 8; ++k) {
            probes[k] = (int32_t)rnd_range(-32768, 32767);
        }
        for (int k = 0; k < 8; ++k, ++p.points) {
            bool in_a = interval_angle_contains(na, probes[k]);
            bool in_b = interval_angle_contains(nb, probes[k]);
            if (in_a && in_b && !interval_angle_contains(r, probes[k])) {
                prop_fail(&p, "%d in both " IVF " and " IVF ", not in " IVF, probes[k], IVA(na),
                          IVA(nb), IVA(r));
            }
            if ((in_a || in_b) && !interval_angle_contains(h, probes[k])) {
                prop_fail(&p, "%d not in hull " IVF, probes[k], IVA(h));
            }
        }
    }
    prop_end(&p, "w(a∩b) <= min(w(a), w(b)); w(hull) >= max(w(a), w(b))");
}

/* ---- property tests: vectors and poses -------------------------------------------------- */

static interval_t rnd_len_interval(void)
{
    return rnd_interval(rnd_one_in(16) ? MAG_ALL : MAG_SAFE);
}

static bool safe(interval_t a)
{
    return a.lo >= -INTERVAL_SAFE_MM && a.hi <= INTERVAL_SAFE_MM;
}

/* Check one rotated (or transformed) component against the stated bound, plus w(t) of an
 * added translation. */
static void check_rot_width(prop_t *p, interval_t r, ivec2_t v, interval_t theta, int64_t extra,
                            bool inputs_safe)
{
    if (!bounded(r)) {
        ++p->saturated;
        if (inputs_safe) {
            prop_fail(p, "saturated on safe inputs");
        }
        return;
    }
    int64_t bound = rotate_width_bound(v, theta) + extra;
    prop_ratio(p, width(r), bound);
    if (width(r) > bound) {
        prop_fail(p, "width %lld > bound %lld", (long long)width(r), (long long)bound);
    }
}

static void test_prop_rotate(void **state)
{
    (void)state;
    prop_t p = prop_begin("ivec2_rotate");
    for (; p.cases < PROP_CASES; ++p.cases) {
        ivec2_t v = ivec2_make(rnd_len_interval(), rnd_len_interval());
        interval_t t = rnd_angle();
        ivec2_t r = ivec2_rotate(v, t);
        for (int k = 0; k < 4; ++k, ++p.points) {
            long double x = pick_real(v.x);
            long double y = pick_real(v.y);
            long double a = pick_real(t);
            long double s;
            long double c;
            ref_sincos_bam(a, &s, &c);
            long double xr = x * c - y * s;
            long double yr = x * s + y * c;
            if (!in_real(r.x, xr, REF_EPS_MM) || !in_real(r.y, yr, REF_EPS_MM)) {
                prop_fail(&p, "R(%.3Lf)(%.3Lf, %.3Lf) = (%.3Lf, %.3Lf) not in " IVF " x " IVF, a, x,
                          y, xr, yr, IVA(r.x), IVA(r.y));
            }
        }
        bool ok = safe(v.x) && safe(v.y);
        check_rot_width(&p, r.x, v, t, 0, ok);
        check_rot_width(&p, r.y, v, t, 0, ok);
    }
    prop_end(&p, "w <= min(w(x)+w(y)+2+(Mx+My)*W/32768, 2*ceil|v|max), W = sin/cos width bound");
}

static void test_prop_from_polar(void **state)
{
    (void)state;
    prop_t p = prop_begin("ivec2_from_polar");
    for (; p.cases < PROP_CASES; ++p.cases) {
        interval_t rg = rnd_len_interval();
        if (!rnd_one_in(16)) { /* ranges are mostly non-negative */
            rg = iv(rg.lo < 0 ? -(int64_t)rg.lo : rg.lo, rg.hi < 0 ? -(int64_t)rg.hi : rg.hi);
            if (rg.lo > rg.hi) {
                rg = iv(rg.hi, rg.lo);
            }
        }
        interval_t b = rnd_angle();
        ivec2_t r = ivec2_from_polar(rg, b);
        for (int k = 0; k < 4; ++k, ++p.points) {
            long double d = pick_real(rg);
            long double a = pick_real(b);
            long double s;
            long double c;
            ref_sincos_bam(a, &s, &c);
            if (!in_real(r.x, d * c, REF_EPS_MM) || !in_real(r.y, d * s, REF_EPS_MM)) {
                prop_fail(&p, "(%.3Lf, %.3Lf BAM) not in " IVF " x " IVF, d, a, IVA(r.x), IVA(r.y));
            }
        }
        /* w <= w(r) + Mr·W/32768 + 2 and w <= 2·Mr */
        int64_t mr = (int64_t)abs_max(rg);
        int64_t b_lin = width(rg) + 2 + ceil_div(mr * trig_width_bound(b), 32768);
        int64_t bound = b_lin < 2 * mr ? b_lin : 2 * mr;
        for (int k = 0; k < 2; ++k) {
            interval_t c = k == 0 ? r.x : r.y;
            if (!bounded(c)) {
                ++p.saturated;
                prop_fail(&p, "saturated");
                continue;
            }
            prop_ratio(&p, width(c), bound);
            if (width(c) > bound) {
                prop_fail(&p, "width %lld > %lld", (long long)width(c), (long long)bound);
            }
        }
    }
    prop_end(&p, "w <= min(w(r) + 2 + Mr*W/32768, 2*Mr)");
}

static ipose_t rnd_pose(void)
{
    interval_t x = rnd_len_interval();
    interval_t y = rnd_len_interval();
    return ipose_make(x, y, rnd_angle());
}

typedef struct rpose {
    long double x, y, t;
} rpose_t;

static rpose_t pick_pose(ipose_t a)
{
    rpose_t r;
    r.x = pick_real(a.x);
    r.y = pick_real(a.y);
    r.t = pick_real(a.theta);
    return r;
}

static void test_prop_transform(void **state)
{
    (void)state;
    prop_t p = prop_begin("ipose_transform");
    for (; p.cases < PROP_CASES; ++p.cases) {
        ipose_t a = rnd_pose();
        ivec2_t v = ivec2_make(rnd_len_interval(), rnd_len_interval());
        ivec2_t r = ipose_transform(a, v);
        for (int k = 0; k < 4; ++k, ++p.points) {
            rpose_t q = pick_pose(a);
            long double x = pick_real(v.x);
            long double y = pick_real(v.y);
            long double s;
            long double c;
            ref_sincos_bam(q.t, &s, &c);
            if (!in_real(r.x, q.x + x * c - y * s, REF_EPS_MM) ||
                !in_real(r.y, q.y + x * s + y * c, REF_EPS_MM)) {
                prop_fail(&p, "point outside");
            }
        }
        bool ok = safe(a.x) && safe(a.y) && safe(v.x) && safe(v.y);
        check_rot_width(&p, r.x, v, a.theta, width(a.x), ok);
        check_rot_width(&p, r.y, v, a.theta, width(a.y), ok);
    }
    prop_end(&p, "w <= w(t) + rotate bound");
}

static void test_prop_compose(void **state)
{
    (void)state;
    prop_t p = prop_begin("ipose_compose");
    for (; p.cases < PROP_CASES; ++p.cases) {
        ipose_t a = rnd_pose();
        ipose_t b = rnd_pose();
        ipose_t r = ipose_compose(a, b);
        for (int k = 0; k < 4; ++k, ++p.points) {
            rpose_t pa = pick_pose(a);
            rpose_t pb = pick_pose(b);
            long double s;
            long double c;
            ref_sincos_bam(pa.t, &s, &c);
            long double x = pa.x + pb.x * c - pb.y * s;
            long double y = pa.y + pb.x * s + pb.y * c;
            if (!in_real(r.x, x, REF_EPS_MM) || !in_real(r.y, y, REF_EPS_MM) ||
                !in_angle(r.theta, pa.t + pb.t, REF_EPS_LSB)) {
                prop_fail(&p, "(%.3Lf, %.3Lf, %.3Lf) not in " IVF " x " IVF " x " IVF, x, y,
                          pa.t + pb.t, IVA(r.x), IVA(r.y), IVA(r.theta));
            }
        }
        int64_t wt = width(a.theta) + width(b.theta);
        if (!is_normal_angle(r.theta) || width(r.theta) != (wt > 65536 ? 65536 : wt)) {
            prop_fail(&p, "theta width");
        }
        ivec2_t tb = ivec2_make(b.x, b.y);
        bool ok = safe(a.x) && safe(a.y) && safe(b.x) && safe(b.y);
        check_rot_width(&p, r.x, tb, a.theta, width(a.x), ok);
        check_rot_width(&p, r.y, tb, a.theta, width(a.y), ok);
    }
    prop_end(&p, "x,y: w <= w(t_ab) + rotate bound(t_bc, theta_ab); theta: w == min(65536, sum)");
}

static void test_prop_invert(void **state)
{
    (void)state;
    prop_t p = prop_begin("ipose_invert");
    for (; p.cases < PROP_CASES; ++p.cases) {
        ipose_t a = rnd_pose();
        ipose_t r = ipose_invert(a);
        for (int k = 0; k < 4; ++k, ++p.points) {
            rpose_t q = pick_pose(a);
            long double s;
            long double c;
            ref_sincos_bam(q.t, &s, &c);
            long double x = -q.x * c - q.y * s; /* R(-θ)·(-t) */
            long double y = q.x * s - q.y * c;
            if (!in_real(r.x, x, REF_EPS_MM) || !in_real(r.y, y, REF_EPS_MM) ||
                !in_angle(r.theta, -q.t, REF_EPS_LSB)) {
                prop_fail(&p, "(%.3Lf, %.3Lf, %.3Lf) not in " IVF " x " IVF " x " IVF, x, y, -q.t,
                          IVA(r.x), IVA(r.y), IVA(r.theta));
            }
        }
        if (!is_normal_angle(r.theta) || width(r.theta) != norm_width(a.theta)) {
            prop_fail(&p, "theta width");
        }
        ivec2_t t = ivec2_make(a.x, a.y);
        bool ok = safe(a.x) && safe(a.y);
        check_rot_width(&p, r.x, t, a.theta, 0, ok);
        check_rot_width(&p, r.y, t, a.theta, 0, ok);
        /* a ⊕ a⁻¹ holds the identity: every pose composed with its own inverse is (0, 0, 0) */
        ipose_t id = ipose_compose(a, r);
        if (!interval_contains(id.x, 0) || !interval_contains(id.y, 0) ||
            !interval_angle_contains(id.theta, 0)) {
            prop_fail(&p, "a + inv(a) misses the identity");
        }
    }
    prop_end(&p, "x,y: w <= rotate bound(t, theta); theta: w == w(theta); a+inv(a) holds identity");
}

/* ---- edge cases ------------------------------------------------------------------------- */

static void test_shift_rounding(void **state)
{
    (void)state;
    assert_int_equal(imath_shr_floor(-1, 1), -1);
    assert_int_equal(imath_shr_ceil(-1, 1), 0);
    assert_int_equal(imath_shr_floor(-3, 1), -2);
    assert_int_equal(imath_shr_ceil(-3, 1), -1);
    assert_int_equal(imath_shr_floor(3, 1), 1);
    assert_int_equal(imath_shr_ceil(3, 1), 2);
    assert_int_equal(imath_shr_floor(-32768, 15), -1);
    assert_int_equal(imath_shr_floor(-32769, 15), -2);
    assert_int_equal(imath_shr_ceil(-32769, 15), -1);
    assert_int_equal(imath_shr_ceil(32769, 15), 2);
    assert_true(imath_shr_floor(INT64_MIN, 62) == -2);
    assert_true(imath_shr_ceil(INT64_MIN, 62) == -2);
    assert_true(imath_shr_floor(INT64_MIN + 1, 62) == -2);
    assert_true(imath_shr_ceil(INT64_MIN + 1, 62) == -1);
    assert_true(imath_shr_floor(INT64_MAX, 62) == 1);
    assert_true(imath_shr_ceil(INT64_MAX, 62) == 2);
    assert_true(imath_shr_floor(INT64_MIN, 0) == INT64_MIN);
    for (int64_t x = -1000; x <= 1000; ++x) {
        for (uint32_t s = 0; s <= 12; ++s) {
            int64_t f = imath_shr_floor(x, s);
            int64_t c = imath_shr_ceil(x, s);
            int64_t d = INT64_C(1) << s;
            assert_true(f * d <= x && x < (f + 1) * d);
            assert_true((c - 1) * d < x && x <= c * d);
        }
    }
    assert_int_equal(interval_div_floor(-7, 2), -4);
    assert_int_equal(interval_div_ceil(-7, 2), -3);
    assert_int_equal(interval_div_floor(7, 2), 3);
    assert_int_equal(interval_div_ceil(7, 2), 4);
    assert_int_equal(interval_div_floor(-6, 3), -2);
    assert_int_equal(interval_div_ceil(-6, 3), -2);
    assert_true(interval_div_floor(INT64_MIN, 1) == INT64_MIN);
    expect_assert_failure(interval_div_floor(1, 0));
}

static void test_construction_and_queries(void **state)
{
    (void)state;
    interval_t a = interval_make(-5, 7);
    assert_int_equal(a.lo, -5);
    assert_int_equal(a.hi, 7);
    assert_int_equal(interval_width(a), 12);
    assert_int_equal(interval_mid(a), 1);
    assert_int_equal(interval_mid(interval_make(-5, -2)), -4); /* floor(-3.5) */
    assert_true(interval_contains(a, -5) && interval_contains(a, 7) && !interval_contains(a, 8));
    assert_true(interval_encloses(a, interval_make(0, 7)) && !interval_encloses(a, interval_make(0, 8)));
    assert_true(interval_is_valid(a) && interval_is_bounded(a));
    /* INT32_MIN is never an end; INT32_MAX as a value widens outward to unbounded */
    interval_t m = interval_point(INT32_MIN);
    assert_int_equal(m.lo, -INF);
    assert_int_equal(m.hi, -INF + 1);
    interval_t x = interval_point(INT32_MAX);
    assert_int_equal(x.lo, INF - 1);
    assert_int_equal(x.hi, INF);
    assert_false(interval_is_bounded(x));
    assert_int_equal(interval_width(interval_whole()), UINT32_MAX - 1u);
    interval_t ar = interval_around(INT32_MAX - 10, 100);
    assert_int_equal(ar.lo, INT32_MAX - 110);
    assert_int_equal(ar.hi, INF);
    assert_false(interval_is_valid(iv(3, 2)));
    assert_false(interval_is_valid(iv(INT32_MIN, 0)));
    expect_assert_failure(interval_make(5, 3));
}

static void test_intersect_and_hull(void **state)
{
    (void)state;
    interval_t r = iv(99, 99);
    assert_int_equal(interval_intersect(&r, iv(0, 10), iv(11, 20)), EXPLORE_ERR_EMPTY);
    assert_int_equal(r.lo, 99); /* untouched */
    assert_int_equal(interval_intersect(&r, iv(0, 10), iv(10, 20)), EXPLORE_OK);
    assert_true(same(r, iv(10, 10)));
    assert_int_equal(interval_intersect(&r, iv(-INF, 5), iv(-3, INF)), EXPLORE_OK);
    assert_true(same(r, iv(-3, 5)));
    assert_true(same(interval_hull(iv(-4, -2), iv(8, 9)), iv(-4, 9)));
    ivec2_t v;
    assert_int_equal(ivec2_intersect(&v, ivec2_make(iv(0, 1), iv(0, 1)),
                                     ivec2_make(iv(0, 1), iv(2, 3))), EXPLORE_ERR_EMPTY);
    ipose_t pa = ipose_make(iv(0, 10), iv(0, 10), iv(-100, 100));
    ipose_t pb = ipose_make(iv(5, 15), iv(5, 15), iv(200, 300));
    ipose_t pr;
    assert_int_equal(ipose_intersect(&pr, pa, pb), EXPLORE_ERR_EMPTY); /* headings disagree */
    pb.theta = iv(50, 300);
    assert_int_equal(ipose_intersect(&pr, pa, pb), EXPLORE_OK);
    assert_true(same(pr.x, iv(5, 10)) && same(pr.theta, iv(50, 100)));
}

static void test_overflow_saturates_outward(void **state)
{
    (void)state;
    interval_t big = iv(INT32_MAX - 10, INT32_MAX - 1);
    interval_t s = interval_add(big, iv(5, 20));
    assert_int_equal(s.lo, INT32_MAX - 5);
    assert_int_equal(s.hi, INF); /* beyond int32: unbounded above, still sound */
    s = interval_add(big, iv(20, 30));
    assert_int_equal(s.lo, INF - 1); /* even the lower end is past the edge: [INF-1, +inf) */
    assert_int_equal(s.hi, INF);
    /* unbounded ends are sticky: -inf + 5 is still -inf */
    s = interval_add(iv(-INF, 0), iv(5, 5));
    assert_int_equal(s.lo, -INF);
    assert_int_equal(s.hi, 5);
    s = interval_sub(iv(0, 0), iv(-INF, 3));
    assert_int_equal(s.lo, -3);
    assert_int_equal(s.hi, INF);
    assert_true(same(interval_neg(interval_whole()), interval_whole()));
    assert_true(same(interval_widen(iv(-INF, 4), 10), iv(-INF, 14)));
    /* products */
    s = interval_mul(iv(1 << 20, 1 << 20), iv(-(1 << 12), 1 << 12));
    assert_int_equal(s.lo, -INF);
    assert_int_equal(s.hi, INF);
    s = interval_mul(iv(-INF, 3), iv(0, 0));
    assert_true(same(s, iv(0, 0)));
    s = interval_mul(iv(-INF, 3), iv(1, 1));
    assert_true(same(s, interval_whole()));
    /* scale_ratio: bad denominators are refused, out untouched */
    interval_t r = iv(1, 2);
    assert_int_equal(interval_scale_ratio(&r, iv(0, 9), 1, 0), EXPLORE_ERR_ARG);
    assert_int_equal(interval_scale_ratio(&r, iv(0, 9), 1, -3), EXPLORE_ERR_ARG);
    assert_true(same(r, iv(1, 2)));
    assert_int_equal(interval_scale_ratio(&r, iv(-7, 7), 1, 2), EXPLORE_OK);
    assert_true(same(r, iv(-4, 4))); /* floor(-3.5), ceil(3.5) */
    assert_int_equal(interval_scale_ratio(&r, iv(INT32_MAX - 1, INT32_MAX - 1), INT32_MAX, 1),
                     EXPLORE_OK);
    assert_true(same(r, iv(INF - 1, INF)));
    /* geometry with unbounded or huge inputs */
    ivec2_t v = ivec2_rotate(ivec2_make(iv(-INF, 0), iv(0, 0)), iv(0, 0));
    assert_true(same(v.x, interval_whole()) && same(v.y, interval_whole()));
    ivec2_t h = ivec2_make(iv(INT32_MAX - 1, INT32_MAX - 1), iv(INT32_MAX - 1, INT32_MAX - 1));
    v = ivec2_rotate(h, iv(4096, 4096)); /* 22.5°: x' = 1162209774.34, y' = 2.8e9 > INT32_MAX */
    assert_true(bounded(v.x) && interval_contains(v.x, 1162209774) &&
                interval_contains(v.x, 1162209775));
    assert_int_equal(v.y.hi, INF);
    v = ivec2_from_polar(iv(0, INT32_MAX - 1), interval_angle_full());
    assert_true(same(v.x, iv(-(INT32_MAX - 1), INT32_MAX - 1)));
}

static void test_angle_wrap_and_full_turn(void **state)
{
    (void)state;
    /* normalisation */
    assert_true(same(interval_angle_normalize(iv(40000, 41000)), iv(-25536, -24536)));
    assert_true(same(interval_angle_normalize(iv(32767, 32769)), iv(32767, 32769)));
    assert_true(same(interval_angle_normalize(iv(32768, 32769)), iv(-32768, -32767)));
    assert_true(same(interval_angle_normalize(iv(-70000, -69000)), iv(-4464, -3464)));
    assert_true(same(interval_angle_normalize(iv(5, 5 + 65536)), interval_angle_full()));
    assert_true(same(interval_angle_normalize(iv(-INF, INF)), interval_angle_full()));
    assert_true(same(interval_angle_normalize(iv(INT32_MAX - 5, INT32_MAX - 1)), iv(-6, -2)));
    assert_true(same(interval_angle_around(32000, 1000), iv(31000, 33000)));
    assert_true(same(interval_angle_around(0, 32768), interval_angle_full()));
    assert_true(same(interval_angle_around(0, 32767), iv(-32767, 32767)));
    /* an interval across ±180°: [170°, 190°] */
    interval_t w = interval_angle_around(32768, 1820);
    assert_true(same(w, iv(30948, 34588)));
    assert_true(interval_angle_contains(w, -32768) && interval_angle_contains(w, 32767));
    assert_true(interval_angle_contains(w, -30948) && !interval_angle_contains(w, -30947));
    assert_true(!interval_angle_contains(w, 0));
    interval_t c = interval_cos(w);
    assert_int_equal(c.lo, -32768); /* cos reaches -1 at 180°, inside */
    assert_true(c.hi < -32000);
    interval_t sn = interval_sin(w);
    assert_true(sn.lo < 0 && sn.hi > 0 && sn.lo == -sn.hi);
    /* peaks are exact, ends of an exact axis angle are exact */
    assert_true(same(interval_cos(iv(-100, 100)), iv(trig_cos(100) - E, 32768)));
    assert_true(same(interval_cos(iv(0, 0)), iv(32768, 32768)));
    assert_true(same(interval_sin(iv(0, 0)), iv(0, 0)));
    assert_true(same(interval_sin(iv(16384, 16384)), iv(32768, 32768)));
    /* the full turn */
    interval_t f = interval_angle_full();
    assert_true(interval_angle_is_full(f));
    assert_true(same(interval_sin(f), iv(-32768, 32768)));
    assert_true(same(interval_cos(iv(-100000, 100000)), iv(-32768, 32768)));
    assert_true(same(interval_angle_add(iv(0, 40000), iv(0, 30000)), f));
    assert_true(same(interval_angle_add(iv(30000, 31000), iv(3000, 3000)), iv(-32536, -31536)));
    assert_true(same(interval_angle_neg(f), f));
    assert_true(same(interval_angle_widen(iv(0, 60000), 3000), f));
    assert_true(same(interval_angle_widen(w, 10), iv(30938, 34598)));
    for (int32_t a = -32768; a < 32768; a += 4093) {
        assert_true(interval_angle_contains(f, a));
    }
    /* intersections on the circle */
    interval_t r = iv(0, 0);
    assert_int_equal(interval_angle_intersect(&r, iv(32000, 33000), iv(-32768, -32000)), EXPLORE_OK);
    assert_true(same(r, iv(-32768, -32536)));
    assert_int_equal(interval_angle_intersect(&r, iv(0, 100), iv(200, 300)), EXPLORE_ERR_EMPTY);
    assert_int_equal(interval_angle_intersect(&r, f, iv(200, 300)), EXPLORE_OK);
    assert_true(same(r, iv(200, 300)));
    /* two pieces: [0, 60000] and [50000, 75536] meet in [0, 10000] and [50000, 60000]; the
     * shorter arc holding both is [50000, 75536] = [-15536, 10000] */
    assert_int_equal(interval_angle_intersect(&r, iv(0, 60000), iv(50000, 75536)), EXPLORE_OK);
    assert_true(same(r, iv(-15536, 10000)));
    /* hull across the seam */
    assert_true(same(interval_angle_hull(iv(32000, 32100), iv(-32700, -32600)), iv(32000, 32936)));
    assert_true(same(interval_angle_hull(iv(0, 10), iv(20, 30)), iv(0, 30)));
    /* [0°, 220°] and [195°, 360°] cover the circle together */
    assert_true(same(interval_angle_hull(iv(0, 40000), iv(-30000, 10)), interval_angle_full()));
}

static void test_rotation_and_poses_exact_cases(void **state)
{
    (void)state;
    ivec2_t v = ivec2_make(iv(1000, 1000), iv(0, 0));
    ivec2_t r = ivec2_rotate(v, iv(16384, 16384));
    assert_true(same(r.x, iv(0, 0)) && same(r.y, iv(1000, 1000))); /* exact right angle */
    r = ivec2_rotate(v, iv(32768, 32768));
    assert_true(same(r.x, iv(-1000, -1000)) && same(r.y, iv(0, 0)));
    /* full turn: the disc clamp bounds the box by |v| instead of |x| + |y| */
    r = ivec2_rotate(ivec2_make(iv(3000, 3000), iv(4000, 4000)), interval_angle_full());
    assert_true(same(r.x, iv(-5000, 5000)) && same(r.y, iv(-5000, 5000)));
    /* polar: 1 m at exactly 90° is (0, 1000) */
    r = ivec2_from_polar(iv(1000, 1000), iv(16384, 16384));
    assert_true(same(r.x, iv(0, 0)) && same(r.y, iv(1000, 1000)));
    r = ivec2_from_polar(iv(900, 1100), iv(-1820, 1820)); /* ±10° */
    assert_int_equal(r.x.hi, 1100);
    assert_true(r.x.lo <= 886 && r.x.lo >= 884);          /* 900·cos 10° = 886.3 */
    assert_true(r.y.hi >= 191 && r.y.hi <= 193 && r.y.lo == -r.y.hi); /* 1100·sin 10° = 191.0 */
    /* identity is neutral, exactly */
    ipose_t p = ipose_make(iv(-120, 80), iv(1000, 1010), iv(30000, 36000));
    ipose_t q = ipose_compose(ipose_identity(), p);
    assert_true(same(q.x, p.x) && same(q.y, p.y) && same(q.theta, p.theta));
    q = ipose_compose(p, ipose_identity());
    assert_true(same(q.x, p.x) && same(q.y, p.y) && same(q.theta, p.theta));
    /* A←B = (1000, 0, 90°); B←C = (0, 500, 0): C's origin is at (1000 - 500, 0) in A */
    ipose_t ab = ipose_make(iv(1000, 1000), iv(0, 0), iv(16384, 16384));
    ipose_t bc = ipose_make(iv(0, 0), iv(500, 500), iv(0, 0));
    q = ipose_compose(ab, bc);
    assert_true(same(q.x, iv(500, 500)) && same(q.y, iv(0, 0)) && same(q.theta, iv(16384, 16384)));
    /* inverse of A←B: A's origin in B is R(-90°)(-1000, 0) = (0, 1000), heading -90° */
    q = ipose_invert(ab);
    assert_true(same(q.x, iv(0, 0)) && same(q.y, iv(1000, 1000)) && same(q.theta, iv(-16384, -16384)));
    ivec2_t pt = ipose_transform(ab, ivec2_make(iv(10, 20), iv(0, 0)));
    assert_true(same(pt.x, iv(1000, 1000)) && same(pt.y, iv(10, 20)));
}

static void test_digest_is_deterministic(void **state)
{
    (void)state;
    uint32_t d1 = interval_digest(1u, 2000u);
    uint32_t d1b = interval_digest(1u, 2000u);
    uint32_t d2 = interval_digest(2u, 2000u);
    printf("interval_digest(1, 2000) = 0x%08X, interval_digest(2, 2000) = 0x%08X\n", d1, d2);
    assert_int_equal(d1, d1b);
    assert_int_not_equal(d1, d2);
    /* Pinned: the same values came out of QEMU mps2-an385 (Cortex-M3, soft float ABI) and
     * mps2-an386 (Cortex-M4F). A change here is a change of the core's arithmetic. */
    assert_int_equal(d1, 0x1CB8CE47u);
    assert_int_equal(d2, 0x32ECAF45u);
    assert_int_not_equal(interval_digest(1u, 1999u), d1);
}

int main(void)
{
    rng_seed_from_env();
    printf("test_interval: seed 0x%llX (set EXPLORE_TEST_SEED to replay another)\n",
           (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shift_rounding),
        cmocka_unit_test(test_construction_and_queries),
        cmocka_unit_test(test_intersect_and_hull),
        cmocka_unit_test(test_overflow_saturates_outward),
        cmocka_unit_test(test_angle_wrap_and_full_turn),
        cmocka_unit_test(test_rotation_and_poses_exact_cases),
        cmocka_unit_test(test_prop_add),
        cmocka_unit_test(test_prop_sub_neg),
        cmocka_unit_test(test_prop_mul),
        cmocka_unit_test(test_prop_scale_q15),
        cmocka_unit_test(test_prop_scale_ratio),
        cmocka_unit_test(test_prop_sin),
        cmocka_unit_test(test_prop_cos),
        cmocka_unit_test(test_prop_angle_add_sub),
        cmocka_unit_test(test_prop_angle_intersect_hull),
        cmocka_unit_test(test_prop_rotate),
        cmocka_unit_test(test_prop_from_polar),
        cmocka_unit_test(test_prop_transform),
        cmocka_unit_test(test_prop_compose),
        cmocka_unit_test(test_prop_invert),
        cmocka_unit_test(test_digest_is_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
