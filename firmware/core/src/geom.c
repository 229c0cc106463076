/*
 * geom.c — integer square root, atan2 in BAM, and the range / bearing intervals of a box
 * (docs/DESIGN.md, Units and numbers; Taylor & Kriegman 1993, §4.1: the polar local map asks "how
 * far" and "which way" of every point and box in a landmark's frame).
 *
 * atan2 by CORDIC, not by a ratio table: a table needs the ratio y/x, i.e. a division (64-bit to
 * keep the precision of large coordinates), where CORDIC needs only shifts and additions. The
 * vector is first folded into the first octant (0 <= y <= x, exact: swaps and negations of
 * magnitudes), scaled by a power of two so that x lies in [2^28, 2^29) (exact for small vectors,
 * at most 3 dropped bits, a relative 2^-28, for the largest), and rotated towards the x axis by
 * ±atan(2^-i), i = 0..19, summing the angles in units of 2^-16 BAM. The residual angle after
 * the last rotation is at most atan(2^-19) rad = 0.02 BAM; rounding to whole BAM adds 0.5; the
 * table's rounding (2^-17 BAM per entry) and the truncating shifts (about 2^-28 rad per rotation)
 * add far less than 0.01 BAM. Hence GEOM_ATAN2_MAX_ERR_BAM = 1 (measured below 0.6).
 *
 * CORDIC grows the vector by 1.6468; with x below 2^29 and y <= x the length stays below
 * 1.6468·sqrt(2)·2^29 < 2^31, so int32_t holds every step. y changes sign during the rotations:
 * its shift is taken on the magnitude (unsigned), so nothing right-shifts a negative value.
 */
#include <stdbool.h>
#include <stdint.h>

#include "geom.h"
#include "imath.h"
#include "interval.h"
#include "explore/status.h"
#include "trig.h"

/* ---- atan2 ------------------------------------------------------------------------------ */

#define CORDIC_ROUNDS 20u
#define CORDIC_FRAC_BITS 16u                 /* z counts 2^-16 BAM (2^-32 turn) */
#define CORDIC_EIGHTH ((int32_t)1 << 29)     /* 45° in z units */
#define CORDIC_X_MIN (UINT32_C(1) << 28)     /* the folded x is scaled into [2^28, 2^29) */
#define CORDIC_X_LIMIT (UINT32_C(1) << 29)

/* round(2^32·atan(2^-i) / 2π), i = 0..19: atan(2^-i) in units of 2^-16 BAM. Reproduced by
 * python3 -c "import math; print([round(math.atan(2**-i)/(2*math.pi)*2**32) for i in range(20)])"
 * (no entry is within 0.05 of a rounding tie, so 53-bit arithmetic settles every one). */
static const int32_t cordic_atan[CORDIC_ROUNDS] = {
    536870912, 316933406, 167458907, 85004756, 42667331, 21354465, 10679838, 5340245,
    2670163,   1335087,   667544,    333772,   166886,   83443,    41722,    20861,
    10430,     5215,      2608,      1304,
};

/* atan(y / x) for 0 <= y <= x, x > 0, BAM in [0, 8192], within 0.52 BAM. */
static int32_t atan_octant(uint32_t x, uint32_t y)
{
    if (y == 0u) {
        return 0;
    }
    if (y == x) {
        return 8192;
    }
    /* Scale by a power of two into [2^28, 2^29): the angle does not change. Down by at most
     * 3 bits (x <= 2^31); up by a binary search of the bit length (x < 2^(29-s): shift by s). */
    for (uint32_t k = 0u; k < 3u && x >= CORDIC_X_LIMIT; ++k) {
        x >>= 1;
        y >>= 1;
    }
    for (uint32_t s = 16u; s != 0u; s >>= 1) {
        if (x < (CORDIC_X_LIMIT >> s)) {
            x <<= s;
            y <<= s;
        }
    }
    EXPLORE_ASSERT(x >= CORDIC_X_MIN && x < CORDIC_X_LIMIT && y <= x);
    int32_t cx = (int32_t)x;
    int32_t cy = (int32_t)y;
    int32_t z = 0;
    for (uint32_t i = 0u; i < CORDIC_ROUNDS; ++i) {
        /* Rotate by -atan(2^-i) when the vector is above the axis, by +atan(2^-i) below:
         * (x, y) -> (x + |y|·2^-i, y ∓ x·2^-i). x stays positive, so its shift is plain. */
        int32_t xs = (int32_t)((uint32_t)cx >> i);
        uint32_t ay = cy < 0 ? 0u - (uint32_t)cy : (uint32_t)cy;
        int32_t ys = (int32_t)(ay >> i);
        cx += ys;
        if (cy >= 0) {
            cy -= xs;
            z += cordic_atan[i];
        } else {
            cy += xs;
            z -= cordic_atan[i];
        }
    }
    /* The true angle lies in [0°, 45°]: clamping there can only move z towards it. */
    if (z < 0) {
        z = 0;
    }
    if (z > CORDIC_EIGHTH) {
        z = CORDIC_EIGHTH;
    }
    return (int32_t)(((uint32_t)z + (UINT32_C(1) << (CORDIC_FRAC_BITS - 1u))) >> CORDIC_FRAC_BITS);
}

int32_t geom_atan2_bam(int32_t y, int32_t x)
{
    /* Magnitudes in uint32_t are exact for INT32_MIN as well (2^31). */
    uint32_t ax = x < 0 ? 0u - (uint32_t)x : (uint32_t)x;
    uint32_t ay = y < 0 ? 0u - (uint32_t)y : (uint32_t)y;
    if (ax == 0u && ay == 0u) {
        return 0;
    }
    /* Fold into the first octant; the unfolding below is exact integer arithmetic, so the error
     * of the octant angle is the error of the result. */
    int32_t a = (ay > ax) ? TRIG_QUARTER_TURN_BAM - atan_octant(ay, ax) : atan_octant(ax, ay);
    if (x < 0) {
        a = TRIG_HALF_TURN_BAM - a;
    }
    if (y < 0) {
        a = -a;
    }
    return trig_wrap_bam(a); /* +32768 (the -x axis) becomes -32768 */
}

/* ---- boxes ------------------------------------------------------------------------------ */

static uint64_t mag(int32_t v)
{
    return v < 0 ? 0u - (uint64_t)(int64_t)v : (uint64_t)v;
}

static bool box_holds_origin(ivec2_t box)
{
    return box.x.lo <= 0 && box.x.hi >= 0 && box.y.lo <= 0 && box.y.hi >= 0;
}

/* Distance from 0 of the nearest point of [lo, hi] on one axis (0 when it holds 0). An
 * unbounded end (±INTERVAL_INF) is never the nearest one, so it needs no special case. */
static uint64_t axis_nearest(interval_t a)
{
    if (a.lo > 0) {
        return (uint64_t)a.lo;
    }
    if (a.hi < 0) {
        return mag(a.hi);
    }
    return 0u;
}

static uint64_t axis_farthest(interval_t a)
{
    uint64_t l = mag(a.lo);
    uint64_t h = mag(a.hi);
    return l > h ? l : h;
}

interval_t geom_box_range(ivec2_t box)
{
    /* The nearest point of a box to the origin is found per axis (clamp 0 into each interval),
     * the farthest is a corner. Each magnitude is at most 2^31, so a sum of two squares is at
     * most 2^63 and fits a uint64_t. */
    uint64_t nx = axis_nearest(box.x);
    uint64_t ny = axis_nearest(box.y);
    interval_t r;
    uint64_t lo = imath_isqrt64(nx * nx + ny * ny); /* below 2^31.5: narrowed with care */
    r.lo = lo >= (uint64_t)INTERVAL_INF ? INTERVAL_INF - 1 : (int32_t)lo;
    if (!interval_is_bounded(box.x) || !interval_is_bounded(box.y)) {
        r.hi = INTERVAL_INF;
        return r;
    }
    uint64_t fx = axis_farthest(box.x);
    uint64_t fy = axis_farthest(box.y);
    uint64_t hi = imath_isqrt64_ceil(fx * fx + fy * fy);
    r.hi = hi >= (uint64_t)INTERVAL_INF ? INTERVAL_INF : (int32_t)hi;
    return r;
}

interval_t geom_box_bearing(ivec2_t box)
{
    if (box_holds_origin(box) || !interval_is_bounded(box.x) || !interval_is_bounded(box.y)) {
        return interval_angle_full();
    }
    /* The box misses the origin, so one of its sides is strictly beyond an axis: the box lies in
     * the open half-plane about direction c. There the bearing, measured from c, runs within
     * (-90°, 90°) without wrapping, and over a convex set it is extreme at vertices. Offsets of
     * the computed corner bearings from c are within 90° + GEOM_ATAN2_MAX_ERR_BAM, far from the
     * ±180° wrap, so the wrapped differences below are the true (unwrapped) ones. */
    int32_t c;
    if (box.x.lo > 0) {
        c = 0;
    } else if (box.x.hi < 0) {
        c = -TRIG_HALF_TURN_BAM;
    } else if (box.y.lo > 0) {
        c = TRIG_QUARTER_TURN_BAM;
    } else {
        c = -TRIG_QUARTER_TURN_BAM;
    }
    const int32_t xs[2] = {box.x.lo, box.x.hi};
    const int32_t ys[2] = {box.y.lo, box.y.hi};
    int32_t omin = 0;
    int32_t omax = 0;
    for (uint32_t i = 0u; i < 4u; ++i) {
        int32_t b = geom_atan2_bam(ys[i >> 1], xs[i & 1u]);
        int32_t o = trig_wrap_bam(b - c); /* both in [-32768, 32768): no overflow */
        if (i == 0u || o < omin) {
            omin = o;
        }
        if (i == 0u || o > omax) {
            omax = o;
        }
    }
    interval_t a;
    a.lo = c + omin - GEOM_ATAN2_MAX_ERR_BAM;
    a.hi = c + omax + GEOM_ATAN2_MAX_ERR_BAM;
    return interval_angle_normalize(a);
}
