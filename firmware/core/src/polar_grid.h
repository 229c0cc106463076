/*
 * polar_grid.h — the local map of one landmark: a polar occupancy / visibility grid centred on
 * the landmark (Taylor & Kriegman 1993, §4.1 and Figure 4).
 *
 * Frame: the landmark's own. The origin is the landmark, the x axis its facing, bearings are
 * counter-clockwise in BAM (65536 = one turn). Lengths in mm.
 *
 * Geometry (polar_geometry_t, one for all the grids of an explorer):
 *   EXPLORE_GRID_RINGS rings by EXPLORE_GRID_SECTORS equal sectors. Ring k holds the distances
 *   edge_mm[k] <= r < edge_mm[k + 1], with edge_mm[0] = 0 and edge_mm[RINGS] = the outer radius.
 *   Sector s holds the bearings [s·W, (s+1)·W) BAM, W = 65536 / SECTORS (bearings taken modulo
 *   one turn in [0, 65536), so negative bearings are the upper sectors: with 64 sectors, -1 BAM is
 *   sector 63 and -180° is sector 32). The cell index is ring·SECTORS + sector (uint16_t).
 *
 * Ring spacing grows with range, because the pose that vision reports is the less certain the
 * farther the robot is from the landmark (paper §4: stereo error grows with the square of the
 * distance). The edges follow a quadratic fitted to the first ring's width w1 and the outer
 * radius R over N rings:
 *     edge_k = round(w1·k + b·k·(k - 1)),   b = (R - w1·N) / (N·(N - 1)),
 * so ring widths grow linearly, by 2b per ring, from w1 to w1 + 2b(N - 1). Defaults (w1 = 250,
 * R = 8000, N = 16, b = 16.67) give the edges, mm:
 *     0 250 533 850 1200 1583 2000 2450 2933 3450 4000 4583 5200 5850 6533 7250 8000
 * and the widths 250 283 317 350 383 417 450 483 517 550 583 617 650 683 717 750; at 5 m the ring
 * (617 mm) is a little wider than vision's ±250 mm range bound there. With 64 sectors a sector
 * is 5.6° wide: its arc at a ring's mid radius (rounded up) is, ring 0 to 15, mm:
 *     13 39 68 101 137 176 219 265 314 366 422 481 543 608 677 749
 * which is also each ring's smaller cell dimension m (the arc is below the width in every ring):
 * outer cells are about square, inner ones narrow wedges.
 *
 * Cell values (polar_grid_t): two saturating int8_t log-odds per cell, in integer units that are
 * not calibrated to a probability (the increments and thresholds below carry the meaning).
 * 0 means unknown; positive means occupied (occ) or landmark visible from the cell (vis). The
 * thresholds classify a cell as free / occupied / visible / not visible; between them a cell is
 * undecided.
 *
 * Pose uncertainty: the robot's pose in the landmark frame is an interval box (x, y, theta). A
 * grid update traces from the box's midpoint and weighs each cell it touches by how well the box
 * pins the robot down at that cell's scale — THE UPDATE RULE, shared by beams and visibility:
 *     u(d) = ceil(max(w(x), w(y)) / 2) + ceil(d · w(theta) · 205888 / 2^32)      [mm]
 *   where w() is an interval's width (mm, BAM), d the distance along the beam (mm) and
 *   205888 = ceil(π·2^16), so the second term is at least d·(w(theta) in radians)/2: u is half
 *   the position box plus half the arc the heading interval sweeps at distance d, i.e. about how
 *   far the traced point may lie from where the robot truly sensed it. With m the cell's smaller
 *   dimension, m = min(ring width, sector arc at the ring's mid radius) (polar_cell_min_size_mm):
 *     2·u <= m   full update   (the increment as stated);
 *     u <= m     half update   (the increment halved, rounded towards zero);
 *     u > m      skipped       (the cell is left alone and counted as skipped).
 */
#ifndef EXPLORE_POLAR_GRID_H
#define EXPLORE_POLAR_GRID_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "explore/config.h"
#include "geom.h"
#include "interval.h"
#include "explore/status.h"

/* ---- constants -------------------------------------------------------------------------- */

/// Width of one sector, BAM (a power of two: the sector of a bearing is a shift).
#define POLAR_SECTOR_BAM (65536 / EXPLORE_GRID_SECTORS)

/// Default outer radius of the grid, mm (vision recognises landmarks up to 6 m away by default).
#define POLAR_DEFAULT_OUTER_RADIUS_MM 8000

/// Default width of the innermost ring, mm.
#define POLAR_DEFAULT_FIRST_RING_MM 250

/// Smallest first-ring width polar_geometry_init accepts, mm.
#define POLAR_MIN_FIRST_RING_MM 10

/// Largest outer radius polar_geometry_init accepts, mm (32.767 m, the neighbourhood of a
/// landmark): a point of the grid has coordinates below 2^15, so the beam walk's squares and
/// cross products fit 32 bits.
#define POLAR_MAX_OUTER_RADIUS_MM INT32_C(32767)

/* POLAR_BEAM_MAX_SAMPLES, the samples a beam takes at most (polar_geometry_init chooses the
 * step that ensures it), is in config.h. */

/// Smallest beam sampling step, mm.
#define POLAR_BEAM_MIN_STEP_MM 16

/// Upper saturation limit of both log-odds, inclusive. Saturating keeps a cell able to change its
/// mind in bounded time: a saturated occupied cell is free again after 18 full misses, a
/// saturated free cell occupied after 8 full hits (a moved obstacle is forgotten, a new one
/// learnt quickly).
#define POLAR_LOGODDS_MAX 64
/// Lower saturation limit of both log-odds, inclusive.
#define POLAR_LOGODDS_MIN (-64)

/// occ increment of the cell where a beam ended on an obstacle (full update).
#define POLAR_OCC_HIT 10
/// occ increment of a cell a beam crossed without a hit (full update).
#define POLAR_OCC_MISS (-4)
/// A cell is free when occ <= this (two full misses, or four half misses).
#define POLAR_FREE_MAX (-8)
/// A cell is occupied when occ >= this (one full hit, or two half hits).
#define POLAR_OCCUPIED_MIN 10

/// vis increment of the robot's cell when the landmark was recognised (full update).
#define POLAR_VIS_SEEN 10
/// vis increment of the robot's cell when the landmark was not recognised (full update); smaller
/// than a recognition, because a miss may be the recogniser's and a sighting rarely is.
#define POLAR_VIS_UNSEEN (-4)
/// The landmark counts as visible from a cell when vis >= this (one full recognition).
#define POLAR_VISIBLE_MIN 10
/// The landmark counts as not visible from a cell when vis <= this (two full misses).
#define POLAR_NOT_VISIBLE_MAX (-8)

/// "No cell": a cell index no grid has.
#define POLAR_NO_CELL UINT16_C(0xFFFF)

/* ---- geometry --------------------------------------------------------------------------- */

/// Settings of a polar geometry; start from polar_geometry_default_def().
typedef struct polar_geometry_def {
    /// Outer edge of the last ring, mm; first_ring_mm·RINGS .. POLAR_MAX_OUTER_RADIUS_MM.
    int32_t outer_radius_mm;
    /// Width of ring 0, mm; at least POLAR_MIN_FIRST_RING_MM.
    int32_t first_ring_mm;
} polar_geometry_def_t;

/// Ring edges and per-ring sizes shared by every grid of an explorer (read-only after init).
typedef struct polar_geometry {
    /// Ring k spans [edge_mm[k], edge_mm[k+1]), mm; edge_mm[0] = 0, edge_mm[RINGS] = outer radius.
    int32_t edge_mm[EXPLORE_GRID_RINGS + 1];
    /// Arc of one sector at ring k's mid radius, rounded up, mm.
    int32_t arc_mm[EXPLORE_GRID_RINGS];
    /// Beam sampling step while in ring k, mm (at least min_step_mm).
    int32_t step_mm[EXPLORE_GRID_RINGS];
    /// Smallest sampling step, also used outside the grid, mm.
    int32_t min_step_mm;
    /// interval_cos / interval_sin (Q15) of each sector's bearings widened by
    /// GEOM_ATAN2_MAX_ERR_BAM either side (polar_cell_box), and the direction of each sector's
    /// first edge, trig_cos / trig_sin (Q15; the sector tests of the cell lookups).
    interval_t sector_cos[EXPLORE_GRID_SECTORS];
    interval_t sector_sin[EXPLORE_GRID_SECTORS];
    int32_t edge_cos[EXPLORE_GRID_SECTORS];
    int32_t edge_sin[EXPLORE_GRID_SECTORS];
    /// trig_cos / trig_sin (Q15) of each sector's mid bearing (polar_cell_center).
    int32_t mid_cos[EXPLORE_GRID_SECTORS];
    int32_t mid_sin[EXPLORE_GRID_SECTORS];
} polar_geometry_t;

/// The default definition: outer radius 8000 mm, first ring 250 mm.
polar_geometry_def_t polar_geometry_default_def(void);

/// Fill `geom` from `def` (edges as in the file comment). EXPLORE_ERR_ARG (geom untouched) on
/// NULL or a definition outside its limits.
explore_status_t polar_geometry_init(polar_geometry_t *geom, const polar_geometry_def_t *def);

/// Outer radius of the grid, mm (points at or beyond it are in no cell).
int32_t polar_outer_radius_mm(const polar_geometry_t *geom);

/// Width of ring `ring` (edge_mm[ring + 1] - edge_mm[ring]), mm; 0 for a ring out of range.
int32_t polar_ring_width_mm(const polar_geometry_t *geom, uint32_t ring);

/// Arc of one sector at the mid radius of ring `ring`, rounded up, mm; 0 for a ring out of range.
int32_t polar_ring_arc_mm(const polar_geometry_t *geom, uint32_t ring);

/// Smaller dimension of the cells of ring `ring`: min(width, arc), mm (the m of the update rule).
int32_t polar_cell_min_size_mm(const polar_geometry_t *geom, uint32_t ring);

/* ---- cells ------------------------------------------------------------------------------ */

/// Cell index of (ring, sector): ring·EXPLORE_GRID_SECTORS + sector. Both must be in range.
static inline uint16_t polar_cell_make(uint32_t ring, uint32_t sector)
{
    return (uint16_t)(ring * (uint32_t)EXPLORE_GRID_SECTORS + sector);
}

/// Ring of cell `cell`.
static inline uint32_t polar_cell_ring(uint16_t cell)
{
    return (uint32_t)cell / (uint32_t)EXPLORE_GRID_SECTORS;
}

/// Sector of cell `cell`.
static inline uint32_t polar_cell_sector(uint16_t cell)
{
    return (uint32_t)cell % (uint32_t)EXPLORE_GRID_SECTORS;
}

/// Sector holding bearing `bearing_bam` (BAM, any value, modulo one turn).
static inline uint32_t polar_sector_of_bearing(int32_t bearing_bam)
{
    return ((uint32_t)bearing_bam & 0xFFFFu) / (uint32_t)POLAR_SECTOR_BAM;
}

/// Directions of polar_cell_neighbor: 4-connectivity, sectors wrap around, rings do not.
typedef enum polar_dir {
    POLAR_DIR_OUT = 0,           ///< ring + 1
    POLAR_DIR_CCW = 1,           ///< sector + 1 (wraps from SECTORS - 1 to 0)
    POLAR_DIR_IN = 2,            ///< ring - 1
    POLAR_DIR_CW = 3,            ///< sector - 1 (wraps from 0 to SECTORS - 1)
} polar_dir_t;

/// The neighbour of `cell` in direction `dir` into *out. False (out untouched) beyond the first
/// or last ring, for a cell out of range, a bad direction or a NULL out. (Inline: the flood fill
/// of places.c calls it four times per cell.)
static inline bool polar_cell_neighbor(uint16_t cell, polar_dir_t dir, uint16_t *out)
{
    const uint32_t sectors = (uint32_t)EXPLORE_GRID_SECTORS;
    if (out == NULL || cell >= (uint32_t)EXPLORE_GRID_CELLS) {
        return false;
    }
    uint32_t ring = polar_cell_ring(cell);
    uint32_t sector = polar_cell_sector(cell);
    switch (dir) {
    case POLAR_DIR_OUT:
        if (ring + 1u >= (uint32_t)EXPLORE_GRID_RINGS) {
            return false;
        }
        *out = polar_cell_make(ring + 1u, sector);
        return true;
    case POLAR_DIR_CCW:
        *out = polar_cell_make(ring, (sector + 1u) & (sectors - 1u)); /* wraps: a power of two */
        return true;
    case POLAR_DIR_IN:
        if (ring == 0u) {
            return false;
        }
        *out = polar_cell_make(ring - 1u, sector);
        return true;
    case POLAR_DIR_CW:
        *out = polar_cell_make(ring, (sector + sectors - 1u) & (sectors - 1u));
        return true;
    default:
        return false;
    }
}

/// Cell holding point `p` (mm) into *cell: ring by exact comparison of squared distances, sector
/// from geom_atan2_bam (a point within GEOM_ATAN2_MAX_ERR_BAM of a sector edge may land in either
/// neighbour; away from the edges the sector is found by cross products with the sector edges,
/// the same one). EXPLORE_ERR_EMPTY (cell untouched) when |p| >= the outer radius; EXPLORE_ERR_ARG
/// on NULL.
explore_status_t polar_point_to_cell(const polar_geometry_t *geom, geom_point_t p, uint16_t *cell);

/// Centre of cell `cell`: mid radius, mid bearing, rounded to the nearest mm, into *out.
/// EXPLORE_ERR_ARG on NULL or a cell out of range. polar_point_to_cell of it gives `cell` back.
explore_status_t polar_cell_center(const polar_geometry_t *geom, uint16_t cell, geom_point_t *out);

/// A sound box of cell `cell` (mm) into *out: it holds every real point of the cell and every
/// point that polar_point_to_cell maps to it (bearings widened by GEOM_ATAN2_MAX_ERR_BAM).
/// EXPLORE_ERR_ARG on NULL or a cell out of range.
explore_status_t polar_cell_box(const polar_geometry_t *geom, uint16_t cell, ivec2_t *out);

/// Rings and sectors of all the cells a box may touch (the sectors may wrap around).
typedef struct polar_cell_range {
    uint16_t ring_lo;            ///< first ring touched
    uint16_t ring_hi;            ///< last ring touched (>= ring_lo)
    uint16_t sector_first;       ///< first sector touched, counter-clockwise
    uint16_t sector_count;       ///< sectors touched, sector_first on (mod SECTORS); 1..SECTORS
} polar_cell_range_t;

/// Every cell that holds a real point of `box` (mm), or a point polar_point_to_cell maps into
/// one, lies within *out (from geom_box_range and geom_box_bearing, the bearings widened by one
/// more GEOM_ATAN2_MAX_ERR_BAM). EXPLORE_ERR_EMPTY (out untouched) when the whole box lies at or
/// beyond the outer radius; EXPLORE_ERR_ARG on NULL.
///   Work: the sector of each corner's bearing is found by a binary search of the sector edges
///   (cross products with their Q15 directions) and confirmed with a margin that makes it the
///   sector geom_atan2_bam would give, with and without GEOM_ATAN2_MAX_ERR_BAM + 1 BAM either
///   way; only a corner that close to an edge costs geom_atan2_bam (the result is the same bit
///   for bit).
explore_status_t polar_box_cells(const polar_geometry_t *geom, ivec2_t box,
                                 polar_cell_range_t *out);

/// polar_box_cells for a box wholly inside the grid: EXPLORE_ERR_EMPTY (out untouched) when part
/// of the box may lie at or beyond the outer radius (the upper end of geom_box_range is not
/// below it), else the same as polar_box_cells. EXPLORE_ERR_ARG on NULL.
explore_status_t polar_box_cells_inside(const polar_geometry_t *geom, ivec2_t box,
                                        polar_cell_range_t *out);

/// True when cell `cell` is in the range `range`.
bool polar_cell_range_contains(const polar_cell_range_t *range, uint16_t cell);

/* ---- the grid --------------------------------------------------------------------------- */

/// The local map of one landmark: two log-odds per cell (2·EXPLORE_GRID_CELLS bytes).
typedef struct polar_grid {
    int8_t occ[EXPLORE_GRID_CELLS]; ///< occupied log-odds; 0 unknown, > 0 occupied, < 0 free
    int8_t vis[EXPLORE_GRID_CELLS]; ///< landmark-visible log-odds; 0 unknown, > 0 visible
} polar_grid_t;

/// Counts of one update, by what the update rule did to each cell touched.
typedef struct polar_update_result {
    uint16_t full;               ///< cells given the full increment
    uint16_t half;               ///< cells given half the increment
    uint16_t skipped;            ///< cells left alone: the pose box was too wide for them
    uint16_t samples;            ///< beam samples taken (0 for visibility), <= POLAR_BEAM_MAX_SAMPLES
} polar_update_result_t;

/// Set every cell to unknown (both log-odds 0). EXPLORE_ERR_ARG on NULL.
explore_status_t polar_grid_init(polar_grid_t *grid);

/// True when cell `cell` is free: occ <= POLAR_FREE_MAX (false for a cell out of range).
bool polar_grid_is_free(const polar_grid_t *grid, uint16_t cell);

/// True when cell `cell` is occupied: occ >= POLAR_OCCUPIED_MIN.
bool polar_grid_is_occupied(const polar_grid_t *grid, uint16_t cell);

/// True when the landmark is visible from cell `cell`: vis >= POLAR_VISIBLE_MIN.
bool polar_grid_is_visible(const polar_grid_t *grid, uint16_t cell);

/// True when the landmark is not visible from cell `cell`: vis <= POLAR_NOT_VISIBLE_MAX.
bool polar_grid_is_not_visible(const polar_grid_t *grid, uint16_t cell);

/// Add one range beam to the grid.
///   Pose: `robot_in_landmark` is the robot's pose box in this landmark's frame (x and y ends
///   within ±INTERVAL_SAFE_MM, theta any valid angle interval); the beam starts at the box
///   midpoint and points at mid(theta) + beam_angle_bam (BAM, beam_angle_bam relative to the
///   robot heading, counter-clockwise). `range_mm` (>= 0, mm) is the reading;
///   `hit` says it ended on an obstacle (the caller's test: range below the ring's maximum).
///   Cells: every cell the beam crosses up to range_mm gets POLAR_OCC_MISS; with a hit, the cell
///   holding the end point gets POLAR_OCC_HIT instead (never also the miss). Each cell is updated
///   at most once per beam, by the update rule of the file comment with d = the distance along
///   the beam at the first sample past the cell (at most one step beyond where the beam leaves
///   it), and d = range_mm for the end cell. Parts of the beam beyond the outer radius are
///   ignored (a beam may start outside the grid and cross it).
///   Walk: the beam is sampled from the robot on, every step_mm[k] while in ring k: half the
///   least of ring k's width, ring k-1's width and the sector arcs at the inner edges of rings k
///   and k-1, but at least min_step_mm = max(POLAR_BEAM_MIN_STEP_MM, ceil((2·outer radius + 8) /
///   (POLAR_BEAM_MAX_SAMPLES - 8))). Outside the grid it jumps ahead by the distance to the outer
///   circle (less a margin), which provably passes no sample inside. Each sample's cell is
///   exactly polar_point_to_cell of the sample (rounded to mm). A cell the beam only clips for
///   less than a step may be missed; a cell it does not touch is never updated (up to that
///   lookup's sector rounding).
///   Work: at most POLAR_BEAM_MAX_SAMPLES samples, each a cell lookup (a few comparisons while
///   the cell stays the same, a search of the sector edges when it may change, geom_atan2_bam
///   only within a few BAM of an edge). A chord through the whole
///   default grid takes about 250 samples, the approach and departure outside it a few dozen;
///   a beam that would need more than the budget stops there.
/// `out` (may be NULL) receives the counts. EXPLORE_ERR_ARG (grid untouched) on a NULL grid, geom
/// or pose, a negative range, or a pose box that is invalid or beyond ±INTERVAL_SAFE_MM.
explore_status_t polar_grid_update_beam(polar_grid_t *grid, const polar_geometry_t *geom,
                                        const ipose_t *robot_in_landmark, int32_t beam_angle_bam,
                                        int32_t range_mm, bool hit, polar_update_result_t *out);

/// The range ring of one frame (`count` beams, beam 0 along the heading, counter-clockwise):
/// polar_grid_update_beam for each beam b at b·65536 / count BAM, reading
/// min(range_mm[b], range_max_mm) and a hit when below range_max_mm, with the pose's checks and
/// update rule made once for all. `out` (may be NULL) gets the counts summed over the beams, each
/// saturating at 65535. Errors as polar_grid_update_beam, and EXPLORE_ERR_ARG for NULL ranges
/// with count > 0; nothing is changed on an error.
explore_status_t polar_grid_update_ring(polar_grid_t *grid, const polar_geometry_t *geom,
                                        const ipose_t *robot_in_landmark, const uint16_t *range_mm,
                                        uint32_t count, uint16_t range_max_mm, polar_update_result_t *out);

/// Record whether the landmark was recognised from where the robot is.
///   The robot's cell is the cell of the pose box midpoint; it gets POLAR_VIS_SEEN when
///   `recognised`, POLAR_VIS_UNSEEN when not, weighed by the update rule with d = 0, that is
///   u = ceil(max(w(x), w(y)) / 2) (heading plays no part: the camera sees all round): full when
///   2·u <= m, half when u <= m, skipped when u > m. A recognition's pose comes from this
///   landmark itself; a non-recognition's pose comes through another landmark and the relational
///   map, and is usually wider: far from the other landmark it is skipped.
/// `out` (may be NULL) receives the counts (one cell at most). EXPLORE_ERR_EMPTY (grid
/// untouched) when the midpoint is beyond the outer radius; EXPLORE_ERR_ARG as for update_beam.
explore_status_t polar_grid_mark_visibility(polar_grid_t *grid, const polar_geometry_t *geom,
                                            const ipose_t *robot_in_landmark, bool recognised,
                                            polar_update_result_t *out);

/// Record a recognition along the whole sight line: every cell of the robot's sector from ring 0
/// out to the robot's cell gets POLAR_VIS_SEEN (in place of polar_grid_mark_visibility's one cell).
///   Sound under the sensor model (vision's bounds hold the true pose): a point between the robot
///   and the landmark sees it along a part of the same unoccluded line, from the same direction
///   (the half-angle holds) and nearer (the range limit holds). The weight of every cell is the
///   update rule's for the robot's cell (d = 0): towards the landmark the sight line's lateral
///   uncertainty and the sector's arc shrink in the same proportion. Non-recognitions stay with
///   polar_grid_mark_visibility: a miss says nothing of the cells in between.
/// `out` (may be NULL) receives the counts (ring + 1 cells). Errors as polar_grid_mark_visibility.
explore_status_t polar_grid_mark_sightline(polar_grid_t *grid, const polar_geometry_t *geom,
                                           const ipose_t *robot_in_landmark, polar_update_result_t *out);

#endif /* EXPLORE_POLAR_GRID_H */
