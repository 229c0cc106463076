/*
 * interval.c — sound integer interval arithmetic (docs/DESIGN.md, Units and numbers; Taylor &
 * Kriegman 1993, §2, §4).
 *
 * The paper models every sensing and motion error as a bounding interval and propagates those
 * bounds through the geometry of landmark frames. This file makes that propagation sound in
 * integer arithmetic: an interval stands for a set of reals, every end is computed exactly in
 * int64_t and then rounded outward (floor for lower ends, ceil for upper ends), so the true value
 * can never fall outside. The contracts, the overflow policy and the width bounds are in
 * interval.h; the reasoning behind each is next to the code below.
 *
 * Two portability rules keep host and Cortex-M bit-identical: no right shift of a negative value
 * (imath_shr_floor/ceil work on the magnitude in uint64_t), and no signed overflow (every sum
 * or product is formed in a type wide enough, and checked before narrowing). The only division is
 * in interval_scale_ratio (one __aeabi_ldivmod per end on Cortex-M); everything else uses shifts.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "interval.h"
#include "imath.h"
#include "trig.h"

#define INF ((int64_t)INTERVAL_INF)
#define TURN ((int64_t)TRIG_TURN_BAM)

/* ---- outward rounding ------------------------------------------------------------------- */

int64_t interval_div_floor(int64_t num, int64_t den)
{
    EXPLORE_ASSERT(den > 0);
    if (den <= 0) {
        return num < 0 ? INT64_MIN : INT64_MAX; /* assertions off: outward-most answer */
    }
    int64_t q = num / den; /* truncates towards zero (C99 6.5.5) */
    return (q * den > num) ? q - 1 : q;
}

int64_t interval_div_ceil(int64_t num, int64_t den)
{
    EXPLORE_ASSERT(den > 0);
    if (den <= 0) {
        return num < 0 ? INT64_MIN : INT64_MAX;
    }
    int64_t q = num / den;
    return (q * den < num) ? q + 1 : q;
}

/* Narrow an exact lower / upper end to int32_t, outward. A lower end is at most INF - 1 and an
 * upper end at least -INF + 1, so that an end at ±INF always means "unbounded". */
static int32_t sat_lo(int64_t v)
{
    if (v <= -INF) {
        return -INTERVAL_INF;
    }
    if (v >= INF) {
        return INTERVAL_INF - 1;
    }
    return (int32_t)v;
}

static int32_t sat_hi(int64_t v)
{
    if (v >= INF) {
        return INTERVAL_INF;
    }
    if (v <= -INF) {
        return -INTERVAL_INF + 1;
    }
    return (int32_t)v;
}

static interval_t iv(int32_t lo, int32_t hi)
{
    interval_t r;
    r.lo = lo;
    r.hi = hi;
    return r;
}

/* ---- construction and queries ----------------------------------------------------------- */

interval_t interval_make(int32_t lo, int32_t hi)
{
    EXPLORE_ASSERT(lo <= hi);
    if (lo > hi) {
        int32_t t = lo;
        lo = hi;
        hi = t;
    }
    return iv(sat_lo(lo), sat_hi(hi));
}

interval_t interval_point(int32_t v)
{
    return interval_make(v, v);
}

interval_t interval_around(int32_t center, uint32_t radius)
{
    return iv(sat_lo((int64_t)center - (int64_t)radius), sat_hi((int64_t)center + (int64_t)radius));
}

interval_t interval_whole(void)
{
    return iv(-INTERVAL_INF, INTERVAL_INF);
}

bool interval_is_valid(interval_t a)
{
    return a.lo <= a.hi && a.lo != INT32_MIN;
}

bool interval_is_bounded(interval_t a)
{
    return a.lo != -INTERVAL_INF && a.hi != INTERVAL_INF;
}

uint32_t interval_width(interval_t a)
{
    return (uint32_t)a.hi - (uint32_t)a.lo; /* modulo 2^32: exact for lo <= hi */
}

int32_t interval_mid(interval_t a)
{
    return (int32_t)imath_shr_floor((int64_t)a.lo + a.hi, 1u);
}

bool interval_contains(interval_t a, int32_t v)
{
    return (a.lo == -INTERVAL_INF || a.lo <= v) && (a.hi == INTERVAL_INF || v <= a.hi);
}

bool interval_encloses(interval_t outer, interval_t inner)
{
    return outer.lo <= inner.lo && inner.hi <= outer.hi;
}

explore_status_t interval_intersect(interval_t *out, interval_t a, interval_t b)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    int32_t lo = a.lo > b.lo ? a.lo : b.lo;
    int32_t hi = a.hi < b.hi ? a.hi : b.hi;
    if (lo > hi) {
        return EXPLORE_ERR_EMPTY;
    }
    *out = iv(lo, hi);
    return EXPLORE_OK;
}

interval_t interval_hull(interval_t a, interval_t b)
{
    return iv(a.lo < b.lo ? a.lo : b.lo, a.hi > b.hi ? a.hi : b.hi);
}

interval_t interval_widen(interval_t a, uint32_t margin)
{
    /* An unbounded end stays unbounded: sat_* maps anything at or past ±INF back onto it. */
    return iv(sat_lo((int64_t)a.lo - (int64_t)margin), sat_hi((int64_t)a.hi + (int64_t)margin));
}

/* ---- arithmetic ------------------------------------------------------------------------- */

interval_t interval_add(interval_t a, interval_t b)
{
    int32_t lo = (a.lo == -INTERVAL_INF || b.lo == -INTERVAL_INF) ? -INTERVAL_INF
                                                                  : sat_lo((int64_t)a.lo + b.lo);
    int32_t hi = (a.hi == INTERVAL_INF || b.hi == INTERVAL_INF) ? INTERVAL_INF
                                                                : sat_hi((int64_t)a.hi + b.hi);
    return iv(lo, hi);
}

interval_t interval_neg(interval_t a)
{
    return iv(-a.hi, -a.lo); /* ends are never INT32_MIN, and ±INF swap places */
}

interval_t interval_sub(interval_t a, interval_t b)
{
    return interval_add(a, interval_neg(b));
}

/* Exact extremes of x·y over the box a × b (bilinear: attained at corners). Each product is
 * below 2^62 in magnitude, so int64_t holds it. The signs of the ends say which corners: two
 * products, four only when both intervals straddle zero. */
static void mul_range(interval_t a, interval_t b, int64_t *lo, int64_t *hi)
{
    if (b.lo >= 0) {
        /* b >= 0: the least is at a.lo, the greatest at a.hi */
        *lo = (int64_t)a.lo * (a.lo >= 0 ? b.lo : b.hi);
        *hi = (int64_t)a.hi * (a.hi >= 0 ? b.hi : b.lo);
    } else if (b.hi <= 0) {
        /* b <= 0: the least is at a.hi, the greatest at a.lo */
        *lo = (int64_t)a.hi * (a.hi >= 0 ? b.lo : b.hi);
        *hi = (int64_t)a.lo * (a.lo >= 0 ? b.hi : b.lo);
    } else if (a.lo >= 0) {
        *lo = (int64_t)a.hi * b.lo; /* b straddles zero, a >= 0 */
        *hi = (int64_t)a.hi * b.hi;
    } else if (a.hi <= 0) {
        *lo = (int64_t)a.lo * b.hi; /* b straddles zero, a <= 0 */
        *hi = (int64_t)a.lo * b.lo;
    } else {
        /* both straddle zero */
        const int64_t n0 = (int64_t)a.lo * b.hi;
        const int64_t n1 = (int64_t)a.hi * b.lo;
        const int64_t p0 = (int64_t)a.lo * b.lo;
        const int64_t p1 = (int64_t)a.hi * b.hi;
        *lo = n0 < n1 ? n0 : n1;
        *hi = p0 > p1 ? p0 : p1;
    }
}

static bool is_zero(interval_t a)
{
    return a.lo == 0 && a.hi == 0;
}

interval_t interval_mul(interval_t a, interval_t b)
{
    if (is_zero(a) || is_zero(b)) {
        return iv(0, 0); /* every value is finite, so 0 times anything is 0 */
    }
    if (!interval_is_bounded(a) || !interval_is_bounded(b)) {
        return interval_whole();
    }
    int64_t lo;
    int64_t hi;
    mul_range(a, b, &lo, &hi);
    return iv(sat_lo(lo), sat_hi(hi));
}

interval_t interval_scale_q15(interval_t a, interval_t s_q15)
{
    if (is_zero(a) || is_zero(s_q15)) {
        return iv(0, 0);
    }
    if (!interval_is_bounded(a) || !interval_is_bounded(s_q15)) {
        return interval_whole();
    }
    int64_t lo;
    int64_t hi;
    mul_range(a, s_q15, &lo, &hi);
    return iv(sat_lo(imath_shr_floor(lo, TRIG_SHIFT)), sat_hi(imath_shr_ceil(hi, TRIG_SHIFT)));
}

explore_status_t interval_scale_ratio(interval_t *out, interval_t a, int32_t num, int32_t den)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    if (den <= 0) {
        return EXPLORE_ERR_ARG;
    }
    if (num == 0 || is_zero(a)) {
        *out = iv(0, 0);
        return EXPLORE_OK;
    }
    if (!interval_is_bounded(a)) {
        *out = interval_whole();
        return EXPLORE_OK;
    }
    int64_t lo;
    int64_t hi;
    mul_range(a, iv(num, num), &lo, &hi);
    *out = iv(sat_lo(interval_div_floor(lo, den)), sat_hi(interval_div_ceil(hi, den)));
    return EXPLORE_OK;
}

/* ---- angle intervals -------------------------------------------------------------------- */

/* Offset of angle `to` after angle `from` going counter-clockwise, in [0, 65536), BAM. */
static uint32_t ccw_offset(int64_t from, int64_t to)
{
    return ((uint32_t)to - (uint32_t)from) & 0xFFFFu; /* modulo 2^32, then one turn */
}

/* Build a normalised angle interval from a start (any int64) and a width >= 0. */
static interval_t angle_from(int64_t lo, int64_t width)
{
    if (width >= TURN) {
        return interval_angle_full();
    }
    int32_t l = trig_wrap_bam((int32_t)(uint32_t)((uint64_t)lo & 0xFFFFu));
    return iv(l, l + (int32_t)width);
}

interval_t interval_angle_normalize(interval_t a)
{
    return angle_from(a.lo, (int64_t)a.hi - a.lo);
}

interval_t interval_angle_around(int32_t center_bam, uint32_t bound_bam)
{
    return angle_from((int64_t)center_bam - bound_bam, 2 * (int64_t)bound_bam);
}

interval_t interval_angle_full(void)
{
    return iv(-TRIG_HALF_TURN_BAM, TRIG_HALF_TURN_BAM);
}

bool interval_angle_is_full(interval_t a)
{
    return (int64_t)a.hi - a.lo >= TURN;
}

bool interval_angle_contains(interval_t a, int32_t angle_bam)
{
    interval_t n = interval_angle_normalize(a);
    return (int64_t)ccw_offset(n.lo, angle_bam) <= (int64_t)n.hi - n.lo;
}

interval_t interval_angle_add(interval_t a, interval_t b)
{
    interval_t na = interval_angle_normalize(a);
    interval_t nb = interval_angle_normalize(b);
    return angle_from((int64_t)na.lo + nb.lo, ((int64_t)na.hi - na.lo) + ((int64_t)nb.hi - nb.lo));
}

interval_t interval_angle_neg(interval_t a)
{
    interval_t n = interval_angle_normalize(a);
    return angle_from(-(int64_t)n.hi, (int64_t)n.hi - n.lo);
}

interval_t interval_angle_sub(interval_t a, interval_t b)
{
    return interval_angle_add(a, interval_angle_neg(b));
}

interval_t interval_angle_widen(interval_t a, uint32_t margin_bam)
{
    interval_t n = interval_angle_normalize(a);
    return angle_from((int64_t)n.lo - margin_bam, ((int64_t)n.hi - n.lo) + 2 * (int64_t)margin_bam);
}

explore_status_t interval_angle_intersect(interval_t *out, interval_t a, interval_t b)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    interval_t na = interval_angle_normalize(a);
    interval_t nb = interval_angle_normalize(b);
    if (interval_angle_is_full(na)) {
        *out = nb;
        return EXPLORE_OK;
    }
    if (interval_angle_is_full(nb)) {
        *out = na;
        return EXPLORE_OK;
    }
    /* Unwrap b into a's coordinates: its copies 65536 apart; an arc shorter than a turn meets at
     * most two of them (both ends lie within (-65536, 65536) of each other). Pieces come out in
     * increasing order. */
    int64_t plo[2];
    int64_t phi[2];
    int n = 0;
    for (int64_t k = -1; k <= 1; ++k) {
        int64_t blo = (int64_t)nb.lo + k * TURN;
        int64_t bhi = (int64_t)nb.hi + k * TURN;
        int64_t lo = na.lo > blo ? na.lo : blo;
        int64_t hi = na.hi < bhi ? na.hi : bhi;
        if (lo <= hi && n < 2) {
            plo[n] = lo;
            phi[n] = hi;
            ++n;
        }
    }
    if (n == 0) {
        return EXPLORE_ERR_EMPTY;
    }
    if (n == 1) {
        *out = angle_from(plo[0], phi[0] - plo[0]);
        return EXPLORE_OK;
    }
    /* Two pieces: the arc from the first to the second, or from the second round to the first;
     * either holds both, take the shorter. */
    int64_t w_fwd = phi[1] - plo[0];
    int64_t w_back = phi[0] + TURN - plo[1];
    *out = (w_fwd <= w_back) ? angle_from(plo[0], w_fwd) : angle_from(plo[1], w_back);
    return EXPLORE_OK;
}

interval_t interval_angle_hull(interval_t a, interval_t b)
{
    interval_t na = interval_angle_normalize(a);
    interval_t nb = interval_angle_normalize(b);
    int64_t wa = (int64_t)na.hi - na.lo;
    int64_t wb = (int64_t)nb.hi - nb.lo;
    /* The shortest arc holding both starts where one of them starts and runs on until it has
     * covered the other. */
    int64_t b_end = (int64_t)ccw_offset(na.lo, nb.lo) + wb; /* b's end, measured from a.lo */
    int64_t w_from_a = wa > b_end ? wa : b_end;
    int64_t a_end = (int64_t)ccw_offset(nb.lo, na.lo) + wa;
    int64_t w_from_b = wb > a_end ? wb : a_end;
    return (w_from_a <= w_from_b) ? angle_from(na.lo, w_from_a) : angle_from(nb.lo, w_from_b);
}

/* Error bound of trig_sin at one angle: zero on the axes (0, ±90°, 180°), where the table is
 * exact, so that rotations by an exact right angle stay exact; TRIG_MAX_ERR_LSB elsewhere. */
static int32_t sin_err(int32_t angle_bam)
{
    return (((uint32_t)angle_bam & 0x3FFFu) == 0u) ? 0 : TRIG_MAX_ERR_LSB;
}

interval_t interval_sin(interval_t angle_bam)
{
    interval_t n = interval_angle_normalize(angle_bam);
    if (interval_angle_is_full(n)) {
        return iv(-TRIG_ONE, TRIG_ONE);
    }
    int64_t w = (int64_t)n.hi - n.lo;
    /* sin is monotone between its extremes, so over [lo, hi] it is bounded by its end values
     * unless a peak (90°) or trough (270°) lies inside; those are exact (±1). The table's ends
     * are within sin_err() of the truth, so they are widened by it; the true value never
     * leaves [-1, 1], so clamping there keeps the result sound. */
    int32_t e_lo = sin_err(n.lo);
    int32_t e_hi = sin_err(n.hi);
    int32_t s_lo = trig_sin(n.lo);
    int32_t s_hi = trig_sin(n.hi);
    int32_t mn = (s_lo - e_lo < s_hi - e_hi) ? s_lo - e_lo : s_hi - e_hi;
    int32_t mx = (s_lo + e_lo > s_hi + e_hi) ? s_lo + e_lo : s_hi + e_hi;
    if ((int64_t)ccw_offset(n.lo, TRIG_QUARTER_TURN_BAM) <= w) {
        mx = TRIG_ONE;
    }
    if ((int64_t)ccw_offset(n.lo, -TRIG_QUARTER_TURN_BAM) <= w) {
        mn = -TRIG_ONE;
    }
    if (mx > TRIG_ONE) { mx = TRIG_ONE; }
    if (mn < -TRIG_ONE) { mn = -TRIG_ONE; }
    return iv(mn, mx);
}

interval_t interval_cos(interval_t angle_bam)
{
    interval_t n = interval_angle_normalize(angle_bam);
    /* cos t = sin(t + 90°); n's ends are below 2^17, so the shift cannot overflow. */
    return interval_sin(iv(n.lo + TRIG_QUARTER_TURN_BAM, n.hi + TRIG_QUARTER_TURN_BAM));
}

/* ---- vector boxes ----------------------------------------------------------------------- */

ivec2_t ivec2_make(interval_t x, interval_t y)
{
    ivec2_t v;
    v.x = x;
    v.y = y;
    return v;
}

ivec2_t ivec2_add(ivec2_t a, ivec2_t b)
{
    return ivec2_make(interval_add(a.x, b.x), interval_add(a.y, b.y));
}

ivec2_t ivec2_sub(ivec2_t a, ivec2_t b)
{
    return ivec2_make(interval_sub(a.x, b.x), interval_sub(a.y, b.y));
}

ivec2_t ivec2_neg(ivec2_t a)
{
    return ivec2_make(interval_neg(a.x), interval_neg(a.y));
}

explore_status_t ivec2_intersect(ivec2_t *out, ivec2_t a, ivec2_t b)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    ivec2_t r;
    if (interval_intersect(&r.x, a.x, b.x) != EXPLORE_OK ||
        interval_intersect(&r.y, a.y, b.y) != EXPLORE_OK) {
        return EXPLORE_ERR_EMPTY;
    }
    *out = r;
    return EXPLORE_OK;
}

static uint64_t abs_max(interval_t a)
{
    uint64_t l = a.lo < 0 ? 0u - (uint64_t)(int64_t)a.lo : (uint64_t)a.lo;
    uint64_t h = a.hi < 0 ? 0u - (uint64_t)(int64_t)a.hi : (uint64_t)a.hi;
    return l > h ? l : h;
}

/* Clamp x to [-r, r] where the true value is known to satisfy |x| <= r (the disc bound): both
 * sets hold the truth, so their intersection does and is never empty. */
static interval_t clamp_abs(interval_t x, uint64_t r)
{
    if (r >= (uint64_t)INF) {
        return x;
    }
    int32_t rr = (int32_t)r;
    interval_t out = x;
    if (out.lo < -rr) { out.lo = -rr; }
    if (out.hi > rr) { out.hi = rr; }
    EXPLORE_ASSERT(out.lo <= out.hi);
    return out;
}

static ivec2_t ivec2_whole(void)
{
    return ivec2_make(interval_whole(), interval_whole());
}

ivec2_t ivec2_rotate(ivec2_t v, interval_t theta_bam)
{
    if (!interval_is_bounded(v.x) || !interval_is_bounded(v.y)) {
        return ivec2_whole();
    }
    return ivec2_rotate_cs(v, interval_cos(theta_bam), interval_sin(theta_bam));
}

ivec2_t ivec2_rotate_cs(ivec2_t v, interval_t c, interval_t s)
{
    if (!interval_is_bounded(v.x) || !interval_is_bounded(v.y)) {
        return ivec2_whole();
    }
    /* Exact in mm·Q15: each product is below 2^31·2^15 = 2^46, each sum below 2^47. Treating the
     * four products as independent only loosens the box (it is a superset), never the truth. */
    int64_t xc_lo, xc_hi, ys_lo, ys_hi, xs_lo, xs_hi, yc_lo, yc_hi;
    mul_range(v.x, c, &xc_lo, &xc_hi);
    mul_range(v.y, s, &ys_lo, &ys_hi);
    mul_range(v.x, s, &xs_lo, &xs_hi);
    mul_range(v.y, c, &yc_lo, &yc_hi);
    interval_t x = iv(sat_lo(imath_shr_floor(xc_lo - ys_hi, TRIG_SHIFT)),
                      sat_hi(imath_shr_ceil(xc_hi - ys_lo, TRIG_SHIFT)));
    interval_t y = iv(sat_lo(imath_shr_floor(xs_lo + yc_lo, TRIG_SHIFT)),
                      sat_hi(imath_shr_ceil(xs_hi + yc_hi, TRIG_SHIFT)));
    /* A rotation keeps length: |R·v| = |v| <= sqrt(Mx² + My²). For wide angle intervals this is
     * much tighter than the product box (a disc of radius |v| instead of a square of half-side
     * Mx + My). Mx, My <= 2^31, so the sum of squares fits a uint64_t. */
    uint64_t mx = abs_max(v.x);
    uint64_t my = abs_max(v.y);
    const uint64_t r2 = mx * mx + my * my;
    /* The clamp changes nothing when every end e has e² <= Mx² + My² (then |e| <= the ceiling of
     * its root): the square root only when one may lie beyond. Ends are below 2^31.5 here, so
     * their squares fit. */
    const uint64_t ex = abs_max(x) > abs_max(y) ? abs_max(x) : abs_max(y);
    if (ex * ex <= r2) {
        return ivec2_make(x, y);
    }
    uint64_t r = imath_isqrt64_ceil(r2);
    return ivec2_make(clamp_abs(x, r), clamp_abs(y, r));
}

ivec2_t ivec2_from_polar(interval_t range_mm, interval_t bearing_bam)
{
    if (!interval_is_bounded(range_mm)) {
        return ivec2_whole();
    }
    /* (r cos b, r sin b): r and b are independent, so the product boxes are sound; with
     * |cos|, |sin| <= 1 the result also stays within ±max|r| without a disc clamp. */
    return ivec2_make(interval_scale_q15(range_mm, interval_cos(bearing_bam)),
                      interval_scale_q15(range_mm, interval_sin(bearing_bam)));
}

/* ---- pose boxes ------------------------------------------------------------------------- */

ipose_t ipose_make(interval_t x_mm, interval_t y_mm, interval_t theta_bam)
{
    ipose_t p;
    p.x = x_mm;
    p.y = y_mm;
    p.theta = interval_angle_normalize(theta_bam);
    return p;
}

ipose_t ipose_identity(void)
{
    return ipose_make(iv(0, 0), iv(0, 0), iv(0, 0));
}

ivec2_t ipose_transform(ipose_t a_b, ivec2_t p_b)
{
    return ivec2_add(ivec2_make(a_b.x, a_b.y), ivec2_rotate(p_b, a_b.theta));
}

ipose_t ipose_compose(ipose_t a_b, ipose_t b_c)
{
    /* p_A = R_ab (R_bc p_C + t_bc) + t_ab = R(θab + θbc) p_C + (t_ab + R_ab t_bc). */
    ivec2_t t = ipose_transform(a_b, ivec2_make(b_c.x, b_c.y));
    return ipose_make(t.x, t.y, interval_angle_add(a_b.theta, b_c.theta));
}

ipose_t ipose_invert(ipose_t a_b)
{
    /* p_A = R p_B + t  ⇔  p_B = R(-θ) p_A + R(-θ)(-t). */
    interval_t th = interval_angle_neg(a_b.theta);
    ivec2_t t = ivec2_rotate(ivec2_neg(ivec2_make(a_b.x, a_b.y)), th);
    return ipose_make(t.x, t.y, th);
}

explore_status_t ipose_intersect(ipose_t *out, ipose_t a, ipose_t b)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    ipose_t r;
    if (interval_intersect(&r.x, a.x, b.x) != EXPLORE_OK ||
        interval_intersect(&r.y, a.y, b.y) != EXPLORE_OK ||
        interval_angle_intersect(&r.theta, a.theta, b.theta) != EXPLORE_OK) {
        return EXPLORE_ERR_EMPTY;
    }
    *out = r;
    return EXPLORE_OK;
}
