/*
 * imath.h — the bottom layer of the core's integer math: square roots, lengths, shifts that
 * round a known way, rotation by a Q15 cosine and sine, clamping, and bitsets of cells.
 *
 * Layering of the core, each layer using only those below it (no circle):
 *     imath                 this file: plain integers, nothing of the core's types
 *     trig                  Q15 sine and cosine of BAM angles (trig.h)
 *     interval              sound interval arithmetic, poses as boxes (interval.h)
 *     geom                  atan2 in BAM, range and bearing intervals of a box (geom.h)
 *     polar_grid, places, relmap, graph_plan, place_graph, grid_plan, maps, nav
 *     explorer*             the algorithm, on all of the above
 * Everything here is exact or rounds as it says; nothing divides (Cortex-M3 has no 64-bit
 * divide), nothing right-shifts a negative value, and nothing overflows within the stated ranges.
 */
#ifndef EXPLORE_IMATH_H
#define EXPLORE_IMATH_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/status.h"

/* ---- square roots and lengths ----------------------------------------------------------- */

/// floor(sqrt(n)) for any n (0 .. 2^64 - 1); 32 rounds of shifts and subtractions, no division.
uint32_t imath_isqrt64(uint64_t n);

/// ceil(sqrt(n)) for any n (0 .. 2^64 - 1), as uint64_t (up to 2^32).
uint64_t imath_isqrt64_ceil(uint64_t n);

/// Length of the vector (dx, dy), mm, rounded down: floor(sqrt(dx² + dy²)). |dx|, |dy| <= 2^31
/// (a difference of two int32_t coordinates of one map), so the sum of squares fits a uint64_t.
uint32_t imath_hypot_mm(int64_t dx, int64_t dy);

/* ---- shifts ------------------------------------------------------------------------------ */

/* Inline: the interval and pose code shifts by a constant, which a 32-bit core then does in a
 * few instructions instead of a call and a variable 64-bit shift. */

/// floor(x / 2^shift) for any x and shift in 0..62 (never relies on >> of a negative value).
static inline int64_t imath_shr_floor(int64_t x, uint32_t shift)
{
    EXPLORE_ASSERT(shift <= 62u);
    if (shift == 0u) {
        return x;
    }
    if (x >= 0) {
        return (int64_t)((uint64_t)x >> shift);
    }
    /* floor(x / 2^s) = -ceil(|x| / 2^s); |x| taken in uint64_t is exact even for INT64_MIN, and
     * the quotient is below 2^62 for s >= 1, so negating it is safe. */
    uint64_t mag = 0u - (uint64_t)x;
    uint64_t q = (mag + ((UINT64_C(1) << shift) - 1u)) >> shift;
    return -(int64_t)q;
}

/// ceil(x / 2^shift) for any x and shift in 0..62.
static inline int64_t imath_shr_ceil(int64_t x, uint32_t shift)
{
    EXPLORE_ASSERT(shift <= 62u);
    if (shift == 0u) {
        return x;
    }
    if (x >= 0) {
        return (int64_t)(((uint64_t)x + ((UINT64_C(1) << shift) - 1u)) >> shift);
    }
    uint64_t mag = 0u - (uint64_t)x;
    return -(int64_t)(mag >> shift); /* ceil(x / 2^s) = -floor(|x| / 2^s) */
}

/* ---- rotation ----------------------------------------------------------------------------- */

/// The vector (x, y) turned by the angle whose Q15 cosine and sine are c and s (trig_cos,
/// trig_sin; |c|, |s| <= 2^15), each coordinate rounded down: *out_x = floor((c·x - s·y) / 2^15),
/// *out_y = floor((s·x + c·y) / 2^15). Turning back (by the opposite angle) is passing -s.
/// |x|, |y| < 2^46, so the products fit an int64_t.
void imath_rotate_q15(int64_t c, int64_t s, int64_t x, int64_t y, int64_t *out_x, int64_t *out_y);

/* ---- clamping ----------------------------------------------------------------------------- */

/// v limited to lo .. hi (lo <= hi).
/// a + b held within int32_t (saturated at its ends): for sums of per-frame increments (a
/// distance travelled, a turn) that a real run never takes near the limits but an input that
/// can hold any value could.
static inline int32_t imath_add_sat_i32(int32_t a, int64_t b)
{
    const int64_t s = (int64_t)a + b;
    return s > INT32_MAX ? INT32_MAX : s < INT32_MIN ? INT32_MIN : (int32_t)s;
}

static inline int32_t imath_clamp_i32(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* ---- bitsets of cells: bit (i % 8) of bits[i / 8] is element i -------------------------- */

/// True when element i is in the set.
static inline bool imath_bit_test(const uint8_t *bits, uint32_t i)
{
    return (bits[i >> 3] & (uint8_t)(1u << (i & 7u))) != 0u;
}

/// Put element i in the set.
static inline void imath_bit_set(uint8_t *bits, uint32_t i)
{
    bits[i >> 3] = (uint8_t)(bits[i >> 3] | (uint8_t)(1u << (i & 7u)));
}

/// Take element i out of the set.
static inline void imath_bit_clear(uint8_t *bits, uint32_t i)
{
    bits[i >> 3] = (uint8_t)(bits[i >> 3] & (uint8_t)~(1u << (i & 7u)));
}

#endif /* EXPLORE_IMATH_H */
