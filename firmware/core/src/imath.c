/*
 * imath.c — the bottom layer of integer math (imath.h): square roots, lengths, rounding shifts
 * and the Q15 rotation.
 */
#include <stdbool.h>
#include <stdint.h>

#include "explore/status.h"
#include "imath.h"

/* ---- square roots and lengths ----------------------------------------------------------- */

/* imath_isqrt64 for n < 2^32, in 32-bit words (the same digit-by-digit rounds, the same root):
 * most lengths in the core are below 65 m, whose squares fit, and a 64-bit round costs a
 * Cortex-M several instructions per operation. */
static uint32_t isqrt32(uint32_t n)
{
    uint32_t rem = n;
    uint32_t root = 0u;
    uint32_t bit = UINT32_C(1) << 30;
    while (bit > rem) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (rem >= root + bit) {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return root;
}

uint32_t imath_isqrt64(uint64_t n)
{
    if ((n >> 32) == 0u) {
        return isqrt32((uint32_t)n);
    }
    /* Digit by digit, two bits of n per round: at most 32 rounds. */
    uint64_t rem = n;
    uint64_t root = 0u;
    uint64_t bit = UINT64_C(1) << 62;
    while (bit > rem) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (rem >= root + bit) {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)root; /* floor(sqrt(2^64 - 1)) = 2^32 - 1 fits */
}

uint64_t imath_isqrt64_ceil(uint64_t n)
{
    const uint64_t r = imath_isqrt64(n);
    return (r * r < n) ? r + 1u : r; /* r <= 2^32 - 1, so r·r fits */
}

uint32_t imath_hypot_mm(int64_t dx, int64_t dy)
{
    /* magnitudes in uint64_t (exact for any int64_t), squares below 2^62 each */
    const uint64_t ax = dx < 0 ? 0u - (uint64_t)dx : (uint64_t)dx;
    const uint64_t ay = dy < 0 ? 0u - (uint64_t)dy : (uint64_t)dy;
    return imath_isqrt64(ax * ax + ay * ay);
}

/* ---- shifts ------------------------------------------------------------------------------ */

/* imath_shr_floor and imath_shr_ceil are inline, in imath.h. */

/* ---- rotation ----------------------------------------------------------------------------- */

void imath_rotate_q15(int64_t c, int64_t s, int64_t x, int64_t y, int64_t *out_x, int64_t *out_y)
{
    *out_x = imath_shr_floor(c * x - s * y, 15u);
    *out_y = imath_shr_floor(s * x + c * y, 15u);
}
