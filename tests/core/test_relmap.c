/*
 * test_relmap.c — the relational map (relmap.h): soundness and tightening of fused relations,
 * composition along chains, carried poses, inconsistency reports, lookups.
 *
 * Property tests draw random true configurations — landmark frames and robot poses — from
 * splitmix64 (seed printed; set EXPLORE_TEST_SEED to replay another), compute the robot's true
 * range, bearing and heading in each landmark frame in long double (ref_sincos_bam; the polar
 * angle by Newton steps on it, no libm), add vision noise drawn WITHIN the bounds vision reports
 * (|e_r| <= k_r·r², |e_β|, |e_φ| <= k_a·r, k_r = 0.01 /m, k_a = 2°/m, often at the bound itself),
 * round the readings to integer mm and BAM, and round each bound UP to cover that rounding too:
 * so every reading's interval holds the truth, as the sensor contract promises. Then the fused
 * relations, their compositions and the carried poses must hold the true transforms. The only
 * tolerance is REF_EPS, which covers the long double reference's own rounding (about 1e-12 mm)
 * and is a million times smaller than one mm or BAM.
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

#include "relmap.h"
#include "ref_trig.h"

#define TRIALS 10000L
#define SIGHTINGS 8                  /* joint sightings fused per landmark pair */
#define K_R_PER_MM 1e-5L             /* 0.01 /m: |e_r| <= K_R · r², mm */
#define K_A_BAM_PER_MM (2.0L / 360.0L * 65536.0L / 1000.0L) /* 2°/m, BAM per mm of range */
#define VISION_RANGE_MM 5000.0L      /* ±250 mm and ±10° at the far end, as in the paper */
#define NEAR_MM 200.0L               /* the robot's radius: never closer to a landmark */
#define REF_EPS 1e-6L                /* tolerance of the long double reference, mm or BAM */

/* ---- generator -------------------------------------------------------------------------- */


/* Uniform in [0, 1). */
/* A factor in [-1, 1] for an error within its bound: a quarter of the draws at a bound. */
static long double rnd_error_factor(void)
{
    switch (rnd_below(8)) {
    case 0: return -1.0L;
    case 1: return 1.0L;
    default: return 2.0L * rnd_unit() - 1.0L;
    }
}

/* Two distinct random slots. */
static void rnd_slots(uint8_t *out, int n)
{
    for (int k = 0; k < n; ++k) {
        int again;
        do {
            out[k] = (uint8_t)rnd_below(EXPLORE_MAX_LANDMARKS);
            again = 0;
            for (int q = 0; q < k; ++q) {
                again |= out[q] == out[k];
            }
        } while (again);
    }
}

/* ---- true geometry in long double ------------------------------------------------------- */

/* A true pose of frame B in frame A: p_A = R(th)·p_B + (x, y); mm and real BAM. */
typedef struct tpose {
    long double x;
    long double y;
    long double th;
} tpose_t;

static long double floor_ld(long double v)
{
    long double f = (long double)(long long)v; /* truncation; |v| is far below 2^62 here */
    return f > v ? f - 1.0L : f;
}

static long double ceil_ld(long double v)
{
    return -floor_ld(-v);
}

static tpose_t t_compose(tpose_t a, tpose_t b)
{
    long double s, c;
    ref_sincos_bam(a.th, &s, &c);
    tpose_t r = {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, a.th + b.th};
    return r;
}

static tpose_t t_invert(tpose_t a)
{
    long double s, c;
    ref_sincos_bam(a.th, &s, &c);
    tpose_t r = {-(c * a.x + s * a.y), s * a.x - c * a.y, -a.th};
    return r;
}

/* (x, y) ≠ 0 in polar form: range mm, angle BAM. Start from atan(z) ≈ z·π/4 on the nearer
 * axis (|z| <= 1, residual below 4.1°), then Newton-like steps: the residual's tangent is exact
 * and its arctangent a short series (t < 0.072 first, then tiny), so two steps reach long double
 * precision. */
static void t_polar(long double x, long double y, long double *range, long double *bearing)
{
    long double ax = x < 0 ? -x : x;
    long double ay = y < 0 ? -y : y;
    long double th;
    if (ax >= ay) {
        th = (x >= 0 ? 0.0L : 32768.0L) + 8192.0L * (y / x);
    } else {
        th = (y > 0 ? 16384.0L : -16384.0L) - 8192.0L * (x / y);
    }
    for (int it = 0; it < 2; ++it) {
        long double s, c;
        ref_sincos_bam(th, &s, &c);
        long double t = (c * y - s * x) / (c * x + s * y);
        long double t2 = t * t;
        long double at = t * (1.0L - t2 * (1.0L / 3 - t2 * (1.0L / 5 - t2 * (1.0L / 7 -
                         t2 * (1.0L / 9 - t2 * (1.0L / 11 - t2 / 13))))));
        th += at * 32768.0L / ref_pi;
    }
    long double s, c;
    ref_sincos_bam(th, &s, &c);
    *range = c * x + s * y;
    *bearing = th;
}

/* A random pose with its origin at distance [d_min, d_max] from the origin, any heading. */
static tpose_t rnd_frame(long double d_min, long double d_max)
{
    long double s, c;
    ref_sincos_bam(65536.0L * rnd_unit(), &s, &c);
    long double d = d_min + (d_max - d_min) * rnd_unit();
    tpose_t p = {d * c, d * s, 65536.0L * rnd_unit() - 32768.0L};
    return p;
}

/* |(x, y)| squared, mm²: the rejection test below needs no square root. */
static long double dist2(long double x, long double y)
{
    return x * x + y * y;
}

/* A robot pose (in frame 0) within vision range of every frame origin in `lm` (poses in frame
 * 0), by rejection from a square around their centre. */
static tpose_t rnd_robot_seeing(const tpose_t *lm, int n)
{
    long double cx = 0.0L, cy = 0.0L;
    for (int k = 0; k < n; ++k) {
        cx += lm[k].x / n;
        cy += lm[k].y / n;
    }
    for (int tries = 0; tries < 100000; ++tries) {
        tpose_t r = {cx + (2.0L * rnd_unit() - 1.0L) * VISION_RANGE_MM,
                     cy + (2.0L * rnd_unit() - 1.0L) * VISION_RANGE_MM,
                     65536.0L * rnd_unit() - 32768.0L};
        int ok = 1;
        for (int k = 0; k < n && ok; ++k) {
            long double d2 = dist2(r.x - lm[k].x, r.y - lm[k].y);
            ok = d2 >= NEAR_MM * NEAR_MM && d2 <= VISION_RANGE_MM * VISION_RANGE_MM;
        }
        if (ok) {
            return r;
        }
    }
    fail_msg("no robot pose sees every landmark");
    tpose_t none = {0, 0, 0};
    return none;
}

/* ---- the sensor: a reading within the bounds it reports ---------------------------------- */

static int32_t wrap_bam(long long v)
{
    long long w = ((v % 65536) + 65536) % 65536;
    return (int32_t)(w >= 32768 ? w - 65536 : w);
}

/* Vision's reading of the robot's true pose `robot` in a landmark's frame, as a pose box. */
static ipose_t observe(tpose_t robot)
{
    long double r, beta;
    t_polar(robot.x, robot.y, &r, &beta);
    long double br = K_R_PER_MM * r * r;
    long double ba = K_A_BAM_PER_MM * r;
    /* reading = round(true + error); |reading - true| <= bound + 1/2, so the integer bound is
     * ceil(bound + 1/2): sound, as the sensor contract requires. */
    long long m_r = (long long)floor_ld(r + br * rnd_error_factor() + 0.5L);
    long long m_b = (long long)floor_ld(beta + ba * rnd_error_factor() + 0.5L);
    long long m_h = (long long)floor_ld(robot.th + ba * rnd_error_factor() + 0.5L);
    long long b_r = (long long)ceil_ld(br + 0.5L);
    long long b_a = (long long)ceil_ld(ba + 0.5L);
    ipose_t out;
    assert_int_equal(relmap_robot_in_landmark((int32_t)m_r, (int32_t)b_r, wrap_bam(m_b),
                                              (uint32_t)b_a, wrap_bam(m_h), (uint32_t)b_a, &out),
                     EXPLORE_OK);
    return out;
}

/* ---- containment ------------------------------------------------------------------------ */

static long strict_misses; /* truths within REF_EPS outside a box (reference rounding only) */
static long g_fused_held, g_fused_checks; /* relation holds its truth after a sighting */

static int iv_holds(interval_t a, long double v)
{
    if (v < (long double)a.lo || v > (long double)a.hi) {
        strict_misses += v >= (long double)a.lo - REF_EPS && v <= (long double)a.hi + REF_EPS;
    }
    return v >= (long double)a.lo - REF_EPS && v <= (long double)a.hi + REF_EPS;
}

static int angle_holds(interval_t a, long double th)
{
    /* th moved into [lo, lo + 65536) */
    long double off = th - (long double)a.lo;
    off -= 65536.0L * floor_ld(off / 65536.0L);
    return off <= (long double)(a.hi - a.lo) + REF_EPS || off >= 65536.0L - REF_EPS;
}

static int box_holds(const ipose_t *b, tpose_t t)
{
    return iv_holds(b->x, t.x) && iv_holds(b->y, t.y) && angle_holds(b->theta, t.th);
}

static uint32_t w_xy(const ipose_t *p)
{
    return interval_width(p->x) + interval_width(p->y);
}

static int pose_equal(const ipose_t *a, const ipose_t *b)
{
    return a->x.lo == b->x.lo && a->x.hi == b->x.hi && a->y.lo == b->y.lo &&
           a->y.hi == b->y.hi && a->theta.lo == b->theta.lo && a->theta.hi == b->theta.hi;
}

/* Fuse SIGHTINGS joint sightings of frames a (pose pa in frame 0) and b (pb) into `map`,
 * checking that each is accepted and none widens the relation; widths summed per sighting. */
static void fuse_sightings(relmap_t *map, uint8_t sa, tpose_t pa, uint8_t sb, tpose_t pb,
                           long double *sum_w_xy, long double *sum_w_th)
{
    tpose_t lm[2] = {pa, pb};
    uint32_t last_x = UINT32_MAX, last_y = UINT32_MAX, last_th = UINT32_MAX;
    for (int k = 0; k < SIGHTINGS; ++k) {
        tpose_t robot = rnd_robot_seeing(lm, 2);
        ipose_t in_a = observe(t_compose(t_invert(pa), robot));
        ipose_t in_b = observe(t_compose(t_invert(pb), robot));
        assert_true(box_holds(&in_a, t_compose(t_invert(pa), robot)));
        assert_int_equal(relmap_observe_pair(map, sa, &in_a, sb, &in_b), EXPLORE_OK);
        const relmap_relation_t *r = relmap_relation(map, sa, sb);
        assert_non_null(r);
        assert_int_equal(r->fused, (uint32_t)k + 1u);
        ipose_t a_b;
        assert_int_equal(relmap_get(map, sa, sb, &a_b), EXPLORE_OK);
        int ok = box_holds(&a_b, t_compose(t_invert(pa), pb)); /* the true a←b, every time */
        g_fused_held += ok;
        g_fused_checks += 1;
        assert_true(ok);
        uint32_t wx = interval_width(r->pose.x);
        uint32_t wy = interval_width(r->pose.y);
        uint32_t wt = interval_width(r->pose.theta);
        assert_true(wx <= last_x && wy <= last_y && wt <= last_th); /* never widens */
        last_x = wx;
        last_y = wy;
        last_th = wt;
        if (sum_w_xy != NULL) {
            sum_w_xy[k] += (long double)(wx + wy) / 2.0L;
            sum_w_th[k] += (long double)wt;
        }
    }
}

/* ---- property tests --------------------------------------------------------------------- */

static void test_fused_relation_holds_truth_and_shrinks(void **state)
{
    (void)state;
    rng_start("fuse_pair");
    strict_misses = 0;
    g_fused_held = 0;
    g_fused_checks = 0;
    static relmap_t map;
    long double sum_xy[SIGHTINGS] = {0};
    long double sum_th[SIGHTINGS] = {0};
    long held = 0, checks = 0;
    for (long trial = 0; trial < TRIALS; ++trial) {
        assert_int_equal(relmap_init(&map), EXPLORE_OK);
        uint8_t s[2];
        rnd_slots(s, 2);
        tpose_t p0 = {0, 0, 0};
        tpose_t p1 = rnd_frame(NEAR_MM, 7000.0L); /* the true s0←s1 */
        fuse_sightings(&map, s[0], p0, s[1], p1, sum_xy, sum_th);
        ipose_t fwd, back;
        assert_int_equal(relmap_get(&map, s[0], s[1], &fwd), EXPLORE_OK);
        assert_int_equal(relmap_get(&map, s[1], s[0], &back), EXPLORE_OK);
        int ok = box_holds(&fwd, p1) && box_holds(&back, t_invert(p1));
        held += ok;
        checks += 1;
        assert_true(ok);
        /* The inverse lookup is the inversion of the stored box, and find takes the direct one. */
        ipose_t stored = relmap_relation(&map, s[0], s[1])->pose;
        ipose_t inv = ipose_invert(stored);
        assert_true(pose_equal(s[0] < s[1] ? &fwd : &back, &stored));
        assert_true(pose_equal(s[0] < s[1] ? &back : &fwd, &inv));
        ipose_t found;
        assert_int_equal(relmap_find(&map, s[1], s[0], &found), EXPLORE_OK);
        assert_true(pose_equal(&found, &back));
    }
    printf("  %ld trials x %d sightings: true relation inside after every sighting %ld of %ld, "
           "both ways after the last %ld of %ld (strict %ld misses)\n", TRIALS, SIGHTINGS,
           g_fused_held, g_fused_checks, held, checks, strict_misses);
    printf("  mean half-sum width w(x)+w(y) / 2, mm, and w(theta), deg, after each sighting:\n   ");
    for (int k = 0; k < SIGHTINGS; ++k) {
        printf(" %.0Lf/%.2Lf", sum_xy[k] / TRIALS, sum_th[k] / TRIALS * 360.0L / 65536.0L);
    }
    printf("\n");
    for (int k = 1; k < SIGHTINGS; ++k) {
        assert_true(sum_xy[k] < sum_xy[k - 1]); /* strictly shrinking on average */
        assert_true(sum_th[k] < sum_th[k - 1]);
    }
    assert_int_equal(relmap_counters(&map)->inconsistencies, 0);
}

static void test_chains_and_carried_poses_hold_truth(void **state)
{
    (void)state;
    rng_start("chain_three");
    strict_misses = 0;
    static relmap_t map;
    long held = 0, checks = 0;
    long double w_chain = 0.0L, w_carry_direct = 0.0L, w_carry_chain = 0.0L;
    for (long trial = 0; trial < TRIALS; ++trial) {
        assert_int_equal(relmap_init(&map), EXPLORE_OK);
        uint8_t s[3];
        rnd_slots(s, 3);
        tpose_t p0 = {0, 0, 0};
        tpose_t p1 = rnd_frame(NEAR_MM, 6000.0L);              /* s0←s1 */
        tpose_t p2 = t_compose(p1, rnd_frame(NEAR_MM, 6000.0L)); /* s0←s2 through s1 */
        fuse_sightings(&map, s[0], p0, s[1], p1, NULL, NULL);
        fuse_sightings(&map, s[1], p1, s[2], p2, NULL, NULL);
        assert_null(relmap_relation(&map, s[0], s[2])); /* never seen together */

        ipose_t composed, found;
        assert_int_equal(relmap_compose_path(&map, s, 3, &composed), EXPLORE_OK);
        uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
        uint8_t n = 0;
        assert_int_equal(relmap_best_chain(&map, s[0], s[2], chain, sizeof chain, &n), EXPLORE_OK);
        assert_int_equal(n, 3);
        assert_memory_equal(chain, s, 3);
        assert_int_equal(relmap_find(&map, s[0], s[2], &found), EXPLORE_OK);
        assert_true(pose_equal(&found, &composed));
        uint8_t back[3] = {s[2], s[1], s[0]};
        ipose_t composed_back;
        assert_int_equal(relmap_compose_path(&map, back, 3, &composed_back), EXPLORE_OK);
        int ok = box_holds(&composed, p2) && box_holds(&composed_back, t_invert(p2));
        w_chain += (long double)w_xy(&composed) / 2.0L;

        /* A robot that sees only s0 carries its pose into s1 (direct) and s2 (chain). */
        tpose_t robot = rnd_robot_seeing(&p0, 1);
        ipose_t in0 = observe(robot);
        ipose_t in1, in2;
        assert_int_equal(relmap_carry_pose(&map, s[0], &in0, s[1], &in1), EXPLORE_OK);
        assert_int_equal(relmap_carry_pose(&map, s[0], &in0, s[2], &in2), EXPLORE_OK);
        ok = ok && box_holds(&in1, t_compose(t_invert(p1), robot)) &&
             box_holds(&in2, t_compose(t_invert(p2), robot));
        w_carry_direct += (long double)w_xy(&in1) / 2.0L;
        w_carry_chain += (long double)w_xy(&in2) / 2.0L;
        held += ok;
        checks += 1;
        assert_true(ok);
    }
    printf("  %ld trials: true i<-k, i<-j<-k inverse and carried poses inside %ld of %ld "
           "(strict %ld misses)\n", TRIALS, held, checks, strict_misses);
    printf("  mean half-sum widths, mm: chain i<-k %.0Lf, carried pose direct %.0Lf, "
           "through chain %.0Lf\n", w_chain / TRIALS, w_carry_direct / TRIALS,
           w_carry_chain / TRIALS);
}

/* ---- hand-made cases -------------------------------------------------------------------- */

/* A pose box (x ± bxy, y ± bxy, th ± bth), mm and BAM. */
static ipose_t box(int32_t x, int32_t y, int32_t th, uint32_t bxy, uint32_t bth)
{
    return ipose_make(interval_around(x, bxy), interval_around(y, bxy),
                      interval_angle_around(th, bth));
}

static void test_inconsistency_is_reported_and_recovered(void **state)
{
    (void)state;
    static relmap_t map;
    assert_int_equal(relmap_init(&map), EXPLORE_OK);
    assert_null(relmap_last_inconsistency(&map));
    /* Robot 1 m in front of landmark 5 and 1 m behind landmark 2, both frames aligned: 2←5 is
     * about (-2000, 0, 0). */
    ipose_t in5 = box(1000, 0, 0, 20, 100);
    ipose_t in2 = box(-1000, 0, 0, 20, 100);
    assert_int_equal(relmap_observe_pair(&map, 5, &in5, 2, &in2), EXPLORE_OK);
    assert_int_equal(relmap_observe_pair(&map, 2, &in2, 5, &in5), EXPLORE_OK); /* either order */
    const relmap_relation_t *r = relmap_relation(&map, 5, 2);
    assert_non_null(r);
    assert_int_equal(r->slot_lo, 2);
    assert_int_equal(r->slot_hi, 5);
    assert_int_equal(r->fused, 2);
    ipose_t before = r->pose;
    assert_true(interval_contains(before.x, -2000));

    /* Now the same pair 3 m apart: both cannot be true. */
    ipose_t far2 = box(-2000, 0, 0, 20, 100);
    ipose_t meas = ipose_compose(far2, ipose_invert(in5)); /* 2←5 as the map computes it */
    assert_int_equal(relmap_observe_pair(&map, 5, &in5, 2, &far2), EXPLORE_ERR_EMPTY);
    assert_int_equal(relmap_counters(&map)->inconsistencies, 1);
    assert_int_equal(relmap_counters(&map)->measurements, 3);
    assert_int_equal(relmap_counters(&map)->fused, 1);
    assert_int_equal(r->inconsistencies, 1);
    assert_int_equal(r->fused, 1);                    /* restarted ... */
    assert_true(pose_equal(&r->pose, &meas));         /* ... from the latest measurement */
    const relmap_inconsistency_t *ev = relmap_last_inconsistency(&map);
    assert_non_null(ev);
    assert_int_equal(ev->slot_lo, 2);
    assert_int_equal(ev->slot_hi, 5);
    assert_int_equal(ev->serial, 1);
    assert_true(pose_equal(&ev->previous, &before));
    assert_true(pose_equal(&ev->measured, &meas));

    /* Sightings agreeing with the new box fuse into it again. */
    assert_int_equal(relmap_observe_pair(&map, 2, &far2, 5, &in5), EXPLORE_OK);
    assert_int_equal(r->fused, 2);
    assert_int_equal(r->inconsistencies, 1);
    /* An angle contradiction counts the same way. */
    ipose_t turned5 = box(1000, 0, 16384, 20, 100);
    assert_int_equal(relmap_observe_pair(&map, 5, &turned5, 2, &far2), EXPLORE_ERR_EMPTY);
    assert_int_equal(r->inconsistencies, 2);
    assert_int_equal(relmap_counters(&map)->inconsistencies, 2);
    assert_int_equal(relmap_last_inconsistency(&map)->serial, 2);
}

static void test_robot_in_landmark(void **state)
{
    (void)state;
    ipose_t p;
    /* 2 m at bearing 90°, heading 180°: the box holds (0, 2000). */
    assert_int_equal(relmap_robot_in_landmark(2000, 40, 16384, 728, -32768, 728, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, 0) && interval_contains(p.y, 1960) &&
                interval_contains(p.y, 2040));
    assert_true(p.y.lo >= 1900 && p.y.hi <= 2040);
    assert_true(interval_angle_contains(p.theta, 32100) && interval_angle_contains(p.theta, -32100));
    /* Bound wider than the range: clipped at zero distance. */
    assert_int_equal(relmap_robot_in_landmark(10, 50, 0, 0, 0, 0, &p), EXPLORE_OK);
    assert_int_equal(p.x.lo, 0);
    assert_int_equal(p.x.hi, 60);
    assert_int_equal(relmap_robot_in_landmark(-1, 0, 0, 0, 0, 0, &p), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(relmap_robot_in_landmark(10, -1, 0, 0, 0, 0, &p), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(relmap_robot_in_landmark(RELMAP_MAX_RANGE_MM, 1, 0, 0, 0, 0, &p),
                     EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(relmap_robot_in_landmark(10, 1, 0, 0, 0, 0, NULL), EXPLORE_ERR_ARG);
}

/* Exact relations (point boxes, axis-aligned frames) so that only the chain rule matters. */
static void link_exact(relmap_t *map, uint8_t a, uint8_t b, int32_t dx_mm, uint32_t bound_mm)
{
    ipose_t in_a = box(dx_mm, 0, 0, bound_mm, 0); /* robot at landmark b's origin */
    ipose_t in_b = box(0, 0, 0, 0, 0);
    assert_int_equal(relmap_observe_pair(map, a, &in_a, b, &in_b), EXPLORE_OK);
}

static void test_chain_selection(void **state)
{
    (void)state;
    static relmap_t map;
    assert_int_equal(relmap_init(&map), EXPLORE_OK);
    /* 0 - 1 - 3 wide, 0 - 2 - 3 narrow, 0 - 4 - 5 - 3 narrower still but three links. */
    link_exact(&map, 0, 1, 1000, 300);
    link_exact(&map, 1, 3, 1000, 300);
    link_exact(&map, 0, 2, 1000, 50);
    link_exact(&map, 2, 3, 1000, 50);
    uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
    uint8_t n = 0;
    assert_int_equal(relmap_best_chain(&map, 0, 3, chain, sizeof chain, &n), EXPLORE_OK);
    assert_int_equal(n, 3);
    assert_int_equal(chain[1], 2);
    assert_int_equal(relmap_best_chain(&map, 3, 0, chain, sizeof chain, &n), EXPLORE_OK);
    assert_int_equal(n, 3);
    assert_int_equal(chain[1], 2);
    ipose_t p;
    assert_int_equal(relmap_find(&map, 0, 3, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, 2000));
    assert_true(interval_width(p.x) <= 200u + 4u);
    /* A direct relation wins over any chain, even a narrower one. */
    link_exact(&map, 0, 3, 2000, 1000);
    assert_int_equal(relmap_find(&map, 0, 3, &p), EXPLORE_OK);
    assert_true(interval_width(p.x) >= 2000u);
    /* Equal costs: fewer links first. */
    assert_int_equal(relmap_init(&map), EXPLORE_OK);
    link_exact(&map, 0, 1, 100, 0);
    link_exact(&map, 1, 2, 100, 0);
    link_exact(&map, 2, 3, 100, 0);
    link_exact(&map, 0, 4, 150, 0);
    link_exact(&map, 4, 3, 150, 0);
    assert_int_equal(relmap_best_chain(&map, 0, 3, chain, sizeof chain, &n), EXPLORE_OK);
    assert_int_equal(n, 3);
    assert_int_equal(chain[1], 4);
    /* Chains longer than RELMAP_MAX_CHAIN_LINKS are not searched. */
    assert_int_equal(relmap_init(&map), EXPLORE_OK);
    for (uint8_t k = 0; k < RELMAP_MAX_CHAIN_LINKS + 1; ++k) {
        link_exact(&map, (uint8_t)(10 + k), (uint8_t)(11 + k), 500, 1);
    }
    assert_int_equal(relmap_find(&map, 10, 10 + RELMAP_MAX_CHAIN_LINKS, &p), EXPLORE_OK);
    assert_true(interval_contains(p.x, 500 * RELMAP_MAX_CHAIN_LINKS));
    assert_int_equal(relmap_best_chain(&map, 10, 10 + RELMAP_MAX_CHAIN_LINKS, chain, sizeof chain,
                                       &n), EXPLORE_OK);
    assert_int_equal(n, RELMAP_MAX_CHAIN_LINKS + 1);
    memset(&p, 0x5A, sizeof p);
    ipose_t untouched = p;
    assert_int_equal(relmap_find(&map, 10, 11 + RELMAP_MAX_CHAIN_LINKS, &p), EXPLORE_ERR_EMPTY);
    assert_int_equal(relmap_find(&map, 0, 1, &p), EXPLORE_ERR_EMPTY);
    assert_true(pose_equal(&p, &untouched));
    assert_int_equal(relmap_carry_pose(&map, 0, &untouched, 1, &p), EXPLORE_ERR_EMPTY);
    /* Same slot: the identity. */
    assert_int_equal(relmap_find(&map, 7, 7, &p), EXPLORE_OK);
    ipose_t id = ipose_identity();
    assert_true(pose_equal(&p, &id));
}

/* The chains from one slot found once (relmap_chains_from) give, for every destination, the
 * chain relmap_best_chain gives and the pose relmap_find gives, bit for bit, on maps of random
 * relations (a connected core, loose ends and unrelated slots). */
static void test_chains_from_one_slot_are_best_chains(void **state)
{
    (void)state;
    static relmap_t map;
    uint64_t seed = 0x5EEDC4A1u;
    for (uint32_t trial = 0; trial < 20u; ++trial) {
        assert_int_equal(relmap_init(&map), EXPLORE_OK);
        const uint32_t pairs = 10u + trial * 5u;
        for (uint32_t e = 0; e < pairs && map.count < EXPLORE_MAX_RELATIONS; ++e) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            const uint8_t a = (uint8_t)((seed >> 33) % (EXPLORE_MAX_LANDMARKS - 4u));
            const uint8_t b = (uint8_t)((seed >> 45) % (EXPLORE_MAX_LANDMARKS - 4u));
            if (a == b || relmap_relation(&map, a, b) != NULL) {
                continue;
            }
            link_exact(&map, a, b, (int32_t)((seed >> 20) % 4000u) - 2000, (uint32_t)((seed >> 12) % 400u));
        }
        for (uint8_t from = 0; from < EXPLORE_MAX_LANDMARKS; ++from) {
            relmap_chains_t chains;
            assert_int_equal(relmap_chains_from(&map, from, &chains), EXPLORE_OK);
            for (uint8_t to = 0; to < EXPLORE_MAX_LANDMARKS; ++to) {
                uint8_t want[RELMAP_MAX_CHAIN_LINKS + 1], got[RELMAP_MAX_CHAIN_LINKS + 1];
                uint8_t nw = 0, ng = 0;
                const explore_status_t sw = relmap_best_chain(&map, from, to, want, sizeof want, &nw);
                const explore_status_t sg = relmap_chain_to(&chains, to, got, sizeof got, &ng);
                assert_int_equal(sg, sw);
                if (sw == EXPLORE_OK) {
                    assert_int_equal(ng, nw);
                    assert_memory_equal(got, want, nw);
                }
                ipose_t pw, pg;
                memset(&pw, 0, sizeof pw);
                memset(&pg, 0, sizeof pg);
                assert_int_equal(relmap_find_from(&map, &chains, to, &pg), relmap_find(&map, from, to, &pw));
                assert_true(pose_equal(&pg, &pw));
            }
        }
    }
    relmap_chains_t chains;
    uint8_t slots[RELMAP_MAX_CHAIN_LINKS + 1], n = 0;
    ipose_t p;
    assert_int_equal(relmap_chains_from(NULL, 0, &chains), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_chains_from(&map, EXPLORE_MAX_LANDMARKS, &chains), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_chains_from(&map, 0, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_chains_from(&map, 0, &chains), EXPLORE_OK);
    assert_int_equal(relmap_chain_to(&chains, 1, slots, RELMAP_MAX_CHAIN_LINKS, &n), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_chain_to(NULL, 1, slots, sizeof slots, &n), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_find_from(&map, &chains, EXPLORE_MAX_LANDMARKS, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_find_from(&map, NULL, 1, &p), EXPLORE_ERR_ARG);
}

/* A frame's sightings fused at once (relmap_observe_frame) give the map, counters and last
 * inconsistency included, that relmap_observe_pair of every pair in order gives: random
 * frames of up to EXPLORE_MAX_OBSERVATIONS sightings (a repeated slot and a bad pose among them,
 * some inconsistent), over many frames. */
static void test_observe_frame_is_every_pair_in_order(void **state)
{
    (void)state;
    static relmap_t a, b;
    assert_int_equal(relmap_init(&a), EXPLORE_OK);
    assert_int_equal(relmap_init(&b), EXPLORE_OK);
    uint64_t seed = 0xF4A3E5u;
    for (uint32_t frame = 0; frame < 400u; ++frame) {
        uint8_t slots[EXPLORE_MAX_OBSERVATIONS];
        ipose_t poses[EXPLORE_MAX_OBSERVATIONS];
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        const uint32_t n = (uint32_t)((seed >> 40) % (EXPLORE_MAX_OBSERVATIONS + 1u));
        for (uint32_t k = 0; k < n; ++k) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            slots[k] = (uint8_t)((seed >> 33) % 12u); /* repeats happen */
            const int32_t x = (int32_t)((seed >> 20) % 6000u) - 3000, y = (int32_t)((seed >> 8) % 6000u) - 3000;
            const uint32_t w = (uint32_t)((seed >> 50) % (frame % 7u == 0u ? 3u : 300u)); /* narrow ones clash */
            poses[k] = ipose_make(interval_around(x, w), interval_around(y, w),
                                  interval_angle_around((int32_t)((seed >> 3) % 65536u), 40u + w));
            if ((seed >> 60) == 0xFu) {
                poses[k].x.lo = poses[k].x.hi + 1; /* an invalid interval */
            }
        }
        uint32_t pairs = 0;
        for (uint32_t i = 0; i < n; ++i) {
            for (uint32_t j = i + 1u; j < n; ++j) {
                if (slots[i] != slots[j]) {
                    (void)relmap_observe_pair(&a, slots[i], &poses[i], slots[j], &poses[j]);
                    pairs++;
                }
            }
        }
        assert_int_equal(relmap_observe_frame(&b, slots, poses, n), pairs);
        assert_memory_equal(&a, &b, sizeof a);
    }
    assert_true(a.counters.inconsistencies > 0u);
    assert_true(a.counters.rejected > 0u);
    assert_true(a.counters.fused > 0u);
    assert_int_equal(relmap_observe_frame(NULL, NULL, NULL, 0), 0);
}

static void test_lookup_order_and_arguments(void **state)
{
    (void)state;
    static relmap_t map;
    assert_int_equal(relmap_init(&map), EXPLORE_OK);
    /* Pairs arriving in a scrambled order are kept sorted. */
    static const uint8_t pairs[][2] = {{9, 3}, {1, 2}, {31, 0}, {3, 4}, {0, 31}, {2, 1}, {0, 1}};
    for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; ++k) {
        link_exact(&map, pairs[k][0], pairs[k][1], 100 * (int32_t)k + 100, 5000);
    }
    assert_int_equal(relmap_count(&map), 5);
    uint32_t last = 0;
    for (uint16_t k = 0; k < relmap_count(&map); ++k) {
        const relmap_relation_t *r = relmap_relation_at(&map, k);
        assert_non_null(r);
        assert_true(r->slot_lo < r->slot_hi);
        uint32_t key = (uint32_t)r->slot_lo * 256u + r->slot_hi;
        assert_true(k == 0 || key > last);
        last = key;
    }
    assert_null(relmap_relation_at(&map, 5));
    assert_int_equal(relmap_relation(&map, 2, 1)->fused, 2);
    assert_null(relmap_relation(&map, 2, 2));
    assert_null(relmap_relation(&map, 5, 6));

    ipose_t p = ipose_identity();
    assert_int_equal(relmap_init(NULL), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_observe_pair(NULL, 0, &p, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_observe_pair(&map, 0, NULL, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_observe_pair(&map, 0, &p, 1, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_observe_pair(&map, 3, &p, 3, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_observe_pair(&map, 0, &p, EXPLORE_MAX_LANDMARKS, &p),
                     EXPLORE_ERR_ARG);
    ipose_t bad = p;
    bad.x.lo = 5;
    bad.x.hi = 4;
    assert_int_equal(relmap_observe_pair(&map, 0, &bad, 1, &p), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(relmap_counters(&map)->rejected, 1);
    assert_int_equal(relmap_get(&map, 0, EXPLORE_MAX_LANDMARKS, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_get(&map, 0, 1, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_get(NULL, 0, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_get(&map, 5, 6, &p), EXPLORE_ERR_EMPTY);
    uint8_t path[2] = {0, EXPLORE_MAX_LANDMARKS};
    assert_int_equal(relmap_compose_path(&map, path, 2, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_compose_path(&map, path, 0, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_compose_path(&map, path, 1, &p), EXPLORE_OK); /* identity */
    assert_int_equal(relmap_compose_path(&map, NULL, 1, &p), EXPLORE_ERR_ARG);
    uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
    uint8_t n;
    assert_int_equal(relmap_best_chain(&map, 0, 1, chain, RELMAP_MAX_CHAIN_LINKS, &n),
                     EXPLORE_ERR_ARG);
    assert_int_equal(relmap_find(&map, 0, EXPLORE_MAX_LANDMARKS, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_carry_pose(&map, 0, NULL, 1, &p), EXPLORE_ERR_ARG);
    assert_int_equal(relmap_count(NULL), 0);
    assert_null(relmap_counters(NULL));
    assert_null(relmap_last_inconsistency(NULL));
    printf("  sizeof(relmap_t) = %zu bytes (%d relations of %zu bytes)\n", sizeof(relmap_t),
           EXPLORE_MAX_RELATIONS, sizeof(relmap_relation_t));
}

int main(void)
{
    rng_seed_from_env();
    printf("test_relmap: seed 0x%llx\n", (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fused_relation_holds_truth_and_shrinks),
        cmocka_unit_test(test_chains_and_carried_poses_hold_truth),
        cmocka_unit_test(test_inconsistency_is_reported_and_recovered),
        cmocka_unit_test(test_robot_in_landmark),
        cmocka_unit_test(test_chain_selection),
        cmocka_unit_test(test_chains_from_one_slot_are_best_chains),
        cmocka_unit_test(test_observe_frame_is_every_pair_in_order),
        cmocka_unit_test(test_lookup_order_and_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
