/*
 * trig.h — integer sine and cosine of binary angles, from a Q15 quarter-wave table.
 *
 * The core has no floating point (docs/DESIGN.md, Units and numbers), so trigonometry is a table:
 * 1025 entries of 32768·sin over a quarter turn, one every 16 BAM, with linear interpolation in
 * between. The table is committed (src/trig_table.inc) and reproduced exactly by
 * tools/gen_trig_table.py.
 *
 * Units: angles in BAM (65536 = one turn, counter-clockwise positive; any int32_t is taken modulo
 * one turn). Results in Q15 held in an int32_t with TRIG_ONE = 32768 meaning exactly 1.0, so
 * sin(90°) = 32768 and the four axis angles are exact. Every result r of trig_sin(a) satisfies
 *
 *     |r - 32768·sin(2π·a/65536)| <= TRIG_MAX_ERR_LSB
 *
 * (checked exhaustively over all 65536 angles by tests/core/test_trig.c and by the generator).
 * The interval functions of interval.h round outward by this bound to stay sound.
 */
#ifndef EXPLORE_TRIG_H
#define EXPLORE_TRIG_H

#include <stdint.h>

/// 1.0 in the Q15 format of this module (results lie in [-TRIG_ONE, TRIG_ONE]).
#define TRIG_ONE 32768

/// Bits of the Q15 format: a Q15 value v means v / 2^TRIG_SHIFT.
#define TRIG_SHIFT 15

/// One full turn, BAM.
#define TRIG_TURN_BAM 65536

/// A half turn (180°), BAM.
#define TRIG_HALF_TURN_BAM 32768

/// A quarter turn (90°), BAM.
#define TRIG_QUARTER_TURN_BAM 16384

/// Intervals of the quarter-wave table (it holds TRIG_TABLE_SIZE + 1 entries, 16 BAM apart).
#define TRIG_TABLE_SIZE 1024

/// Largest error of trig_sin / trig_cos against the exact value, Q15 LSB (measured: 0.983).
#define TRIG_MAX_ERR_LSB 1

/// sin of `angle_bam` (BAM, any value, modulo one turn), Q15 in [-TRIG_ONE, TRIG_ONE].
int32_t trig_sin(int32_t angle_bam);

/// cos of `angle_bam` (BAM, any value, modulo one turn), Q15 in [-TRIG_ONE, TRIG_ONE].
int32_t trig_cos(int32_t angle_bam);

/// `angle_bam` wrapped into one turn, [-TRIG_HALF_TURN_BAM, TRIG_HALF_TURN_BAM), BAM.
int32_t trig_wrap_bam(int32_t angle_bam);

#endif /* EXPLORE_TRIG_H */
