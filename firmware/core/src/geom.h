/*
 * geom.h — integer plane geometry: square root, atan2 in binary angles, and the sound range and
 * bearing intervals of a box of points seen from the origin.
 *
 * The local maps of the paper (Taylor & Kriegman 1993, §4.1) are polar grids centred on a
 * landmark, so the core keeps asking two questions of a point or a box of points in a landmark's
 * frame: how far from the landmark, and in which direction. This module answers them in integers
 * (docs/DESIGN.md, Units and numbers): no floating point, bit-identical on x86-64 and Cortex-M, no
 * division.
 *
 * Units: lengths in mm (int32_t), angles in BAM (65536 = one turn, counter-clockwise positive,
 * results in [-32768, 32768)). Boxes and intervals are those of interval.h: an interval stands for
 * the REAL numbers between its ends, and the box functions return intervals that hold the exact
 * (real) range or bearing of every real point of the box.
 */
#ifndef EXPLORE_GEOM_H
#define EXPLORE_GEOM_H

#include <stdint.h>

#include "interval.h"

/// Largest error of geom_atan2_bam against the exact angle, BAM (measured: below 0.6).
/// Worst case by construction: 0.5 (rounding to a whole BAM) + 0.02 (20 CORDIC rotations leave
/// at most atan(2^-19) rad) + far below 0.01 (table rounding and shift truncation); checked over a
/// dense sweep by tests/core/test_geom.c.
#define GEOM_ATAN2_MAX_ERR_BAM 1

/// One point of the plane, mm.
typedef struct geom_point {
    int32_t x_mm;                ///< x, mm
    int32_t y_mm;                ///< y, mm
} geom_point_t;

/// Direction of the vector (x, y), BAM in [-32768, 32768): 0 along +x, 16384 along +y; any
/// int32_t inputs (INT32_MIN too). |result - exact| <= GEOM_ATAN2_MAX_ERR_BAM, and the axis and
/// diagonal directions are exact. (0, 0) gives 0. Octant reduction, then 20 CORDIC rotations.
int32_t geom_atan2_bam(int32_t y, int32_t x);

/// Distances from the origin of every real point of `box` (mm), as an interval, mm:
/// [floor(min distance), ceil(max distance)]. The lower end is 0 when the box holds the origin;
/// the upper end is INTERVAL_INF (unbounded) when the box is unbounded or the distance does not
/// fit. Exact up to the one-mm outward rounding.
interval_t geom_box_range(ivec2_t box);

/// Bearings (directions from the origin) of every real point of `box` (mm), as an angle interval,
/// BAM. The full turn when the box holds the origin or is unbounded. Otherwise the box lies in an
/// open half-plane beside an axis, its bearings form an arc shorter than a half turn whose ends are
/// bearings of corners, and the result is the arc of the corners' geom_atan2_bam widened outward
/// by GEOM_ATAN2_MAX_ERR_BAM on each side (so at most 2 BAM wider than the exact arc, plus
/// rounding).
interval_t geom_box_bearing(ivec2_t box);

#endif /* EXPLORE_GEOM_H */
