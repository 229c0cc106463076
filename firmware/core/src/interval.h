/*
 * interval.h — sound integer interval arithmetic: numbers, angles, vectors and poses.
 *
 * The paper (Taylor & Kriegman 1993, §2 and §4) bounds every sensed quantity by an interval and
 * carries the bounds through the geometry. Here that model is made sound in integers
 * (docs/DESIGN.md, Units and numbers): an interval_t {lo, hi} stands for the set of REAL numbers lo
 * <= v <= hi, and every operation rounds outward, so for every choice of true values inside the
 * inputs the exact (real) result lies inside the output. No floating point, no heap, bit-identical
 * on x86-64 and Cortex-M.
 *
 * Numbers (lengths in mm, or Q15 factors with 32768 = 1.0 as in trig.h):
 *   valid intervals have lo <= hi. The endpoint values ±INTERVAL_INF are not numbers: an endpoint
 *   at -INTERVAL_INF (lo) or +INTERVAL_INF (hi) means "unbounded on that side". INT32_MIN is never
 *   an endpoint, so negation is exact.
 *
 * Overflow policy — saturate outward, never fail:
 *   every result end is computed exactly in int64_t, then narrowed outward into int32_t: a lower
 *   end at or below -INTERVAL_INF becomes -INTERVAL_INF (unbounded below), one at or above
 *   +INTERVAL_INF becomes INTERVAL_INF - 1 (and its upper end is then unbounded); upper ends
 *   likewise. add, sub, neg, widen, hull, intersect and contains treat unbounded ends as the
 *   infinities they stand for; a product-like operation (mul, scale, rotate, polar, pose) with an
 *   unbounded input returns the whole line (mul and scale keep [0, 0]·anything = [0, 0]).
 *   Results are therefore always sound, and exact (no saturation) whenever they fit:
 *     - add, sub, neg, widen: when the exact result ends lie within ±(2^31 - 2);
 *     - mul, scale_q15, scale_ratio: when the exact (rounded) products lie within ±(2^31 - 2);
 *     - ivec2_rotate, ivec2_from_polar, ipose_transform, ipose_compose, ipose_invert: whenever all
 *       length ends of the inputs lie within ±INTERVAL_SAFE_MM (2^29 mm = 537 km). A robot's
 *       workspace, below 2^24 mm (16.8 km), is far inside.
 *
 * Angles (BAM, 65536 = one turn, counter-clockwise positive):
 *   an angle interval is an interval_t of BAM read on the circle, normalised so that
 *   lo is in [-32768, 32768) and 0 <= hi - lo <= 65536 (hi may exceed 32767: the interval
 *   straddles ±180°). Width 65536 is the full turn, kept in the one form {-32768, 32768}.
 *   Angle functions accept any valid interval_t and normalise it first (width >= 65536 becomes
 *   the full turn), and always return normalised intervals.
 *
 * Status: the few fallible functions return explore_status_t and write through an out-pointer
 *   only on EXPLORE_OK; a NULL out-pointer is EXPLORE_ERR_ARG. Everything else is total.
 *
 * Poses: ipose_t is the pose of a frame B in a frame A, i.e. the rigid motion that maps
 *   coordinates in B to coordinates in A:  p_A = R(theta)·p_B + (x, y).
 *   ipose_compose(A←B, B←C) = A←C and ipose_invert(A←B) = B←A.
 *
 * Width bounds (w() = hi - lo; each is asserted by tests/core/test_interval.c):
 *   w(a + b) = w(a - b) = w(a) + w(b);   w(-a) = w(a);   mul is exact: the hull of the 4 corners;
 *   scale_q15 and scale_ratio are tight: [floor(min corner), ceil(max corner)] of the scaled
 *   products, hence w(scale_q15(a, s)) <= (|a|·w(s) + w(a)·|s|) / 32768 + 2, where
 *   |a| = max(|a.lo|, |a.hi|), and w(scale_ratio(a, n, d)) <= w(a)·|n| / d + 2;
 *   w(interval_sin(t)), w(interval_cos(t)) <= min(65536, ceil(π·w(t)) + 4·TRIG_MAX_ERR_LSB) Q15,
 *       and exactly 65536 for the full turn;
 *   rotate / from_polar / transform / compose / invert: see the function comments.
 */
#ifndef EXPLORE_INTERVAL_H
#define EXPLORE_INTERVAL_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/status.h"
#include "imath.h"

/// Endpoint value meaning "unbounded": lo = -INTERVAL_INF or hi = +INTERVAL_INF (not a number).
#define INTERVAL_INF INT32_MAX

/// Lengths within ±INTERVAL_SAFE_MM never saturate in rotate, polar and pose operations, mm.
#define INTERVAL_SAFE_MM (INT32_C(1) << 29)

/// The full-turn angle interval's width, BAM.
#define INTERVAL_FULL_TURN_BAM 65536

/// A closed interval of reals [lo, hi] with integer ends (mm, BAM or Q15 by context); lo <= hi.
typedef struct interval {
    int32_t lo;                  ///< lower end, included; -INTERVAL_INF = unbounded below
    int32_t hi;                  ///< upper end, included; +INTERVAL_INF = unbounded above
} interval_t;

/// A box of 2-D vectors: every (x, y) with x in .x and y in .y (mm).
typedef struct ivec2 {
    interval_t x;                ///< x range, mm
    interval_t y;                ///< y range, mm
} ivec2_t;

/// A box of poses of frame B in frame A: p_A = R(theta)·p_B + (x, y).
typedef struct ipose {
    interval_t x;                ///< origin of B in A, x, mm
    interval_t y;                ///< origin of B in A, y, mm
    interval_t theta;            ///< heading of B in A, angle interval, BAM
} ipose_t;

/* ---- outward rounding ------------------------------------------------------------------- */

/* floor and ceil of x / 2^shift are imath_shr_floor and imath_shr_ceil (imath.h). */

/// floor(num / den) for den > 0 (asserted); C's `/` truncates towards zero instead.
int64_t interval_div_floor(int64_t num, int64_t den);

/// ceil(num / den) for den > 0 (asserted).
int64_t interval_div_ceil(int64_t num, int64_t den);

/* ---- construction and queries ----------------------------------------------------------- */

/// [lo, hi]; lo <= hi is asserted (if assertions are off, the ends are swapped). Ends beyond
/// ±(INTERVAL_INF - 1) are widened outward to unbounded.
interval_t interval_make(int32_t lo, int32_t hi);

/// [v, v]; v = ±INT32_MAX or INT32_MIN is widened outward as in interval_make.
interval_t interval_point(int32_t v);

/// [center - radius, center + radius], saturated outward.
interval_t interval_around(int32_t center, uint32_t radius);

/// The whole line (-INTERVAL_INF, +INTERVAL_INF).
interval_t interval_whole(void);

/// True when `a` is a valid interval: lo <= hi and no end is INT32_MIN.
bool interval_is_valid(interval_t a);

/// True when neither end of `a` is unbounded.
bool interval_is_bounded(interval_t a);

/// hi - lo, same unit as `a` (the whole line gives 2^32 - 2).
uint32_t interval_width(interval_t a);

/// floor((lo + hi) / 2), same unit as `a` (meaningless for an unbounded interval).
int32_t interval_mid(interval_t a);

/// True when lo <= v <= hi (an unbounded end contains every value on its side).
bool interval_contains(interval_t a, int32_t v);

/// True when every value of `inner` lies in `outer`.
bool interval_encloses(interval_t outer, interval_t inner);

/// a ∩ b into *out; EXPLORE_ERR_EMPTY (out untouched) when they do not meet.
explore_status_t interval_intersect(interval_t *out, interval_t a, interval_t b);

/// The smallest interval holding a and b.
interval_t interval_hull(interval_t a, interval_t b);

/// [lo - margin, hi + margin], saturated outward.
interval_t interval_widen(interval_t a, uint32_t margin);

/* ---- arithmetic (all total, sound, saturating outward) ----------------------------------- */

/// a + b; width is w(a) + w(b).
interval_t interval_add(interval_t a, interval_t b);

/// a - b; width is w(a) + w(b).
interval_t interval_sub(interval_t a, interval_t b);

/// -a = [-hi, -lo] (exact).
interval_t interval_neg(interval_t a);

/// a · b, exact: the hull of the four corner products (int64 intermediate), saturated outward.
interval_t interval_mul(interval_t a, interval_t b);

/// a · s / 32768 for a Q15 factor interval `s` (any range, e.g. from interval_sin), rounded out.
interval_t interval_scale_q15(interval_t a, interval_t s_q15);

/// a · num / den into *out, rounded outward (floor / ceil division). EXPLORE_ERR_ARG when
/// den <= 0 (out untouched). Uses one 64-bit division per end.
explore_status_t interval_scale_ratio(interval_t *out, interval_t a, int32_t num, int32_t den);

/* ---- angle intervals (BAM, on the circle; see the file comment) --------------------------- */

/// `a` read as angles and normalised: lo in [-32768, 32768), width <= 65536, full turn canonical.
interval_t interval_angle_normalize(interval_t a);

/// [center - bound, center + bound] as an angle interval (full turn when 2·bound >= 65536), BAM.
interval_t interval_angle_around(int32_t center_bam, uint32_t bound_bam);

/// The full turn {-32768, 32768}, BAM.
interval_t interval_angle_full(void);

/// True when `a` covers the whole circle (width >= 65536).
bool interval_angle_is_full(interval_t a);

/// True when angle `angle_bam` (BAM, modulo one turn) lies in angle interval `a`.
bool interval_angle_contains(interval_t a, int32_t angle_bam);

/// a + b on the circle, BAM; width min(65536, w(a) + w(b)).
interval_t interval_angle_add(interval_t a, interval_t b);

/// a - b on the circle, BAM; width min(65536, w(a) + w(b)).
interval_t interval_angle_sub(interval_t a, interval_t b);

/// -a on the circle, BAM (same width).
interval_t interval_angle_neg(interval_t a);

/// a widened by `margin_bam` on both sides, BAM (full turn when it closes the circle).
interval_t interval_angle_widen(interval_t a, uint32_t margin_bam);

/// a ∩ b on the circle into *out, BAM; EXPLORE_ERR_EMPTY (out untouched) when they do not meet.
/// Two arcs can meet in two pieces; *out is then the shorter arc holding both (still sound).
explore_status_t interval_angle_intersect(interval_t *out, interval_t a, interval_t b);

/// The shortest arc holding both angle intervals, BAM.
interval_t interval_angle_hull(interval_t a, interval_t b);

/// sin over angle interval `angle_bam`, Q15 (32768 = 1.0): holds sin of every real angle in it.
/// Ends come from trig_sin widened by TRIG_MAX_ERR_LSB (not at the exact axis angles), an
/// included peak (±90°) gives ±32768; each end is within 2·TRIG_MAX_ERR_LSB of the true extreme.
interval_t interval_sin(interval_t angle_bam);

/// cos over angle interval `angle_bam`, Q15 (32768 = 1.0); see interval_sin.
interval_t interval_cos(interval_t angle_bam);

/* ---- vector boxes (mm) ------------------------------------------------------------------ */

/// The box x × y, mm.
ivec2_t ivec2_make(interval_t x, interval_t y);

/// a + b componentwise, mm.
ivec2_t ivec2_add(ivec2_t a, ivec2_t b);

/// a - b componentwise, mm.
ivec2_t ivec2_sub(ivec2_t a, ivec2_t b);

/// -a componentwise, mm.
ivec2_t ivec2_neg(ivec2_t a);

/// a ∩ b into *out, mm; EXPLORE_ERR_EMPTY (out untouched) when either component is empty.
explore_status_t ivec2_intersect(ivec2_t *out, ivec2_t a, ivec2_t b);

/// R(theta)·v for every v in box `v` (mm) and every angle in `theta_bam`, as a box, mm.
/// Computed as x' = x·cos - y·sin, y' = x·sin + y·cos over the Q15 intervals of interval_cos /
/// interval_sin (one outward rounding per end), then clamped to the disc |v'| <= max|v|.
/// Width bound, per component, with Mx = max|v.x|, My = max|v.y|, W = min(65536,
/// ceil(π·w(theta)) + 4·TRIG_MAX_ERR_LSB) (the sin/cos width bound, Q15):
///     w <= w(v.x) + w(v.y) + (Mx + My)·W / 32768 + 2,   and   w <= 2·ceil(sqrt(Mx² + My²)).
/// (W / 32768 is the angle width in radians, π·w/32768, plus the table term 4·E/32768.)
ivec2_t ivec2_rotate(ivec2_t v, interval_t theta_bam);

/// ivec2_rotate(v, theta) given interval_cos(theta) and interval_sin(theta) (Q15), the same box
/// bit for bit: for many vectors turned by one angle, its sine and cosine are taken once.
ivec2_t ivec2_rotate_cs(ivec2_t v, interval_t cos_q15, interval_t sin_q15);

/// The box holding (r·cos b, r·sin b) for every range r in `range_mm` and bearing b in
/// `bearing_bam` (a polar observation), mm. Width bound per component, with Mr = max|range|
/// and W as for ivec2_rotate:   w <= w(range) + Mr·W / 32768 + 2,   and   w <= 2·Mr.
ivec2_t ivec2_from_polar(interval_t range_mm, interval_t bearing_bam);

/* ---- pose boxes ------------------------------------------------------------------------- */

/// A pose box from its parts (theta normalised as an angle interval).
ipose_t ipose_make(interval_t x_mm, interval_t y_mm, interval_t theta_bam);

/// The identity pose (0, 0, 0), exact.
ipose_t ipose_identity(void);

/// p_A for every p_B in box `p_b` (mm) and every pose in `a_b` (B in A): R(theta)·p_B + t, mm.
/// Width per component <= w(t) + the ivec2_rotate bound of (p_b, a_b.theta).
ivec2_t ipose_transform(ipose_t a_b, ivec2_t p_b);

/// A←C from A←B and B←C: t = t_ab + R(theta_ab)·t_bc, theta = theta_ab + theta_bc.
/// Widths: x, y as ipose_transform(a_b, t_bc); theta min(65536, w(theta_ab) + w(theta_bc)).
ipose_t ipose_compose(ipose_t a_b, ipose_t b_c);

/// B←A from A←B: theta' = -theta, t' = R(-theta)·(-t). Widths: theta' as theta; x, y as the
/// ivec2_rotate bound of (t, theta).
ipose_t ipose_invert(ipose_t a_b);

/// a ∩ b (x, y as intervals, theta on the circle) into *out; EXPLORE_ERR_EMPTY (out untouched)
/// when any part is empty — an inconsistency between two bounds of the same pose.
explore_status_t ipose_intersect(ipose_t *out, ipose_t a, ipose_t b);

#endif /* EXPLORE_INTERVAL_H */
