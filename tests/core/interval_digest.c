/*
 * interval_digest.c — a fingerprint of the interval and trig arithmetic (see interval_digest.h).
 *
 * Why: the core promises bit-identical results on x86-64 and Cortex-M (docs/DESIGN.md, Units and
 * numbers). Rather than trust that, the same fixed sequence of operations runs on both and the two
 * 32-bit digests are compared. Inputs span every size class, from a few mm to the edge of int32_t,
 * unbounded ends and angle intervals that straddle ±180° or wrap more than a turn, so the
 * saturation and wrap-around paths are fingerprinted too. Every conversion between signed and
 * unsigned is spelled out, and no expression draws from the generator twice (C leaves the order of
 * function arguments unspecified), so this file itself is as deterministic as the code it
 * fingerprints.
 */
#include <stdint.h>

#include "core_private.h"
#include "interval_digest.h"

typedef struct digest {
    uint64_t rng;                /* splitmix64 state */
    uint32_t hash;               /* FNV-1a state */
} digest_t;

/* ---- folding ---------------------------------------------------------------------------- */

static void fold_u32(digest_t *d, uint32_t v)
{
    for (uint32_t i = 0u; i < 4u; ++i) { /* little-endian byte order, whatever the target's */
        d->hash ^= (v >> (8u * i)) & 0xFFu;
        d->hash *= 16777619u;
    }
}

static void fold_i32(digest_t *d, int32_t v)
{
    fold_u32(d, (uint32_t)v);
}

static void fold_i64(digest_t *d, int64_t v)
{
    uint64_t u = (uint64_t)v;
    fold_u32(d, (uint32_t)(u & 0xFFFFFFFFu));
    fold_u32(d, (uint32_t)(u >> 32));
}

static void fold_bool(digest_t *d, bool b)
{
    fold_u32(d, b ? 1u : 0u);
}

static void fold_status(digest_t *d, explore_status_t s)
{
    fold_i32(d, (int32_t)s);
}

static void fold_iv(digest_t *d, interval_t a)
{
    fold_i32(d, a.lo);
    fold_i32(d, a.hi);
}

static void fold_vec(digest_t *d, ivec2_t v)
{
    fold_iv(d, v.x);
    fold_iv(d, v.y);
}

static void fold_pose(digest_t *d, ipose_t p)
{
    fold_iv(d, p.x);
    fold_iv(d, p.y);
    fold_iv(d, p.theta);
}

/* ---- inputs ----------------------------------------------------------------------------- */

static uint64_t next_u64(digest_t *d)
{
    uint64_t z = (d->rng += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static uint32_t next_u32(digest_t *d)
{
    return (uint32_t)(next_u64(d) >> 32);
}

/* Two's-complement reinterpretation without an implementation-defined conversion. */
static int32_t to_i32(uint32_t u)
{
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
}

static int64_t to_i64(uint64_t u)
{
    return u <= (uint64_t)INT64_MAX ? (int64_t)u : -(int64_t)(~u) - 1;
}

/* A value with |v| < 2^bits, bits in 1..31, either sign (bit 31 picks it). */
static int32_t next_signed(digest_t *d, uint32_t bits)
{
    uint32_t r = next_u32(d);
    int32_t mag = (int32_t)(r & (UINT32_C(0x7FFFFFFF) >> (31u - bits)));
    return (r >> 31) ? -mag : mag;
}

static const uint32_t k_len_bits[8] = {4u, 10u, 16u, 20u, 24u, 28u, 30u, 31u};

/* A length interval (mm) of any size class, sometimes with an unbounded end. */
static interval_t next_len(digest_t *d)
{
    uint32_t sel = next_u32(d);
    int64_t lo = next_signed(d, k_len_bits[sel & 7u]);
    int64_t w = next_u32(d) & ((UINT32_C(1) << (k_len_bits[(sel >> 3) & 7u] - 1u)) - 1u);
    int64_t hi = lo + w;
    if (hi > INT32_MAX - 1) {
        hi = INT32_MAX - 1;
    }
    interval_t a = interval_make((int32_t)lo, (int32_t)hi);
    if (((sel >> 6) & 31u) == 0u) {
        a.lo = -INTERVAL_INF;
    }
    if (((sel >> 11) & 31u) == 0u) {
        a.hi = INTERVAL_INF;
    }
    return a;
}

/* A Q15 factor interval, mostly within [-1, 1]. */
static interval_t next_q15(digest_t *d)
{
    int32_t lo = next_signed(d, 16u);
    int32_t w = (int32_t)(next_u32(d) & 0xFFFFu);
    if ((next_u32(d) & 3u) != 0u) {
        if (lo < -TRIG_ONE) { lo = -TRIG_ONE; }
        if (lo > TRIG_ONE) { lo = TRIG_ONE; }
        if (lo + w > TRIG_ONE) { w = TRIG_ONE - lo; }
    }
    return interval_make(lo, lo + w);
}

static const uint32_t k_angle_width[8] = {0u, 16u, 256u, 4096u, 16384u, 40000u, 65536u, 200000u};

/* An angle interval (BAM): narrow to over a full turn, sometimes not normalised. */
static interval_t next_angle(digest_t *d)
{
    uint32_t sel = next_u32(d);
    int32_t lo = ((sel & 3u) == 0u) ? next_signed(d, 28u) : next_signed(d, 16u);
    uint32_t wmax = k_angle_width[(sel >> 2) & 7u];
    int32_t w = (int32_t)(wmax == 0u ? 0u : next_u32(d) % (wmax + 1u));
    return interval_make(lo, lo + w);
}

static ipose_t next_pose(digest_t *d)
{
    interval_t x = next_len(d);
    interval_t y = next_len(d);
    return ipose_make(x, y, next_angle(d));
}

/* ---- the sequence ----------------------------------------------------------------------- */

static void digest_case(digest_t *d)
{
    /* trig and rounding helpers */
    int32_t ang = to_i32(next_u32(d));
    fold_i32(d, trig_sin(ang));
    fold_i32(d, trig_cos(ang));
    fold_i32(d, trig_wrap_bam(ang));
    int64_t big = to_i64(next_u64(d));
    uint32_t sh = next_u32(d) % 63u;
    fold_i64(d, imath_shr_floor(big, sh));
    fold_i64(d, imath_shr_ceil(big, sh));
    int64_t den = (int64_t)(next_u32(d) >> 1) + 1;
    fold_i64(d, interval_div_floor(big, den));
    fold_i64(d, interval_div_ceil(big, den));

    /* numbers */
    interval_t a = next_len(d);
    interval_t b = next_len(d);
    interval_t s = next_q15(d);
    interval_t r;
    fold_iv(d, interval_add(a, b));
    fold_iv(d, interval_sub(a, b));
    fold_iv(d, interval_neg(a));
    fold_iv(d, interval_mul(a, b));
    fold_iv(d, interval_scale_q15(a, s));
    int32_t num = next_signed(d, 20u);
    int32_t dn = next_signed(d, 20u);
    explore_status_t st = interval_scale_ratio(&r, a, num, dn);
    fold_status(d, st);
    if (st == EXPLORE_OK) {
        fold_iv(d, r);
    }
    fold_iv(d, interval_hull(a, b));
    st = interval_intersect(&r, a, b);
    fold_status(d, st);
    if (st == EXPLORE_OK) {
        fold_iv(d, r);
    }
    uint32_t m1 = next_u32(d);
    m1 >>= next_u32(d) & 31u;
    fold_iv(d, interval_widen(a, m1));
    int32_t c1 = next_signed(d, 31u);
    m1 = next_u32(d);
    m1 >>= next_u32(d) & 31u;
    fold_iv(d, interval_around(c1, m1));
    fold_u32(d, interval_width(a));
    fold_i32(d, interval_mid(a));
    fold_bool(d, interval_contains(a, next_signed(d, 24u)));
    fold_bool(d, interval_encloses(a, b));
    fold_bool(d, interval_is_bounded(a));

    /* angles */
    interval_t t = next_angle(d);
    interval_t u = next_angle(d);
    fold_iv(d, interval_angle_normalize(t));
    c1 = next_signed(d, 17u);
    m1 = next_u32(d) & 0x1FFFFu;
    fold_iv(d, interval_angle_around(c1, m1));
    fold_iv(d, interval_angle_add(t, u));
    fold_iv(d, interval_angle_sub(t, u));
    fold_iv(d, interval_angle_neg(t));
    fold_iv(d, interval_angle_widen(t, next_u32(d) & 0xFFFFu));
    st = interval_angle_intersect(&r, t, u);
    fold_status(d, st);
    if (st == EXPLORE_OK) {
        fold_iv(d, r);
    }
    fold_iv(d, interval_angle_hull(t, u));
    fold_bool(d, interval_angle_contains(t, next_signed(d, 20u)));
    fold_bool(d, interval_angle_is_full(t));
    fold_iv(d, interval_sin(t));
    fold_iv(d, interval_cos(t));

    /* vectors and poses */
    ivec2_t v;
    ivec2_t w;
    v.x = next_len(d);
    v.y = next_len(d);
    w.x = next_len(d);
    w.y = next_len(d);
    ivec2_t vr;
    fold_vec(d, ivec2_rotate(v, t));
    fold_vec(d, ivec2_from_polar(a, t));
    fold_vec(d, ivec2_add(v, w));
    fold_vec(d, ivec2_sub(v, w));
    st = ivec2_intersect(&vr, v, w);
    fold_status(d, st);
    if (st == EXPLORE_OK) {
        fold_vec(d, vr);
    }
    ipose_t p = next_pose(d);
    ipose_t q = next_pose(d);
    ipose_t pr;
    fold_vec(d, ipose_transform(p, v));
    fold_pose(d, ipose_compose(p, q));
    fold_pose(d, ipose_invert(p));
    st = ipose_intersect(&pr, p, q);
    fold_status(d, st);
    if (st == EXPLORE_OK) {
        fold_pose(d, pr);
    }
}

uint32_t interval_digest(uint32_t seed, uint32_t cases)
{
    digest_t d;
    d.rng = (uint64_t)seed * UINT64_C(0x2545F4914F6CDD1D) + 1u;
    d.hash = 2166136261u; /* FNV-1a offset basis */
    for (uint32_t i = 0u; i < cases; ++i) {
        digest_case(&d);
    }
    return d.hash;
}
