/*
 * polar_grid.c — the local map of one landmark: polar geometry, cell lookups, and the beam and
 * visibility updates (Taylor & Kriegman 1993, §4.1 and Figure 4).
 *
 * The paper holds, per cell, "a real number which represents the probability that the cell is
 * occupied" and "a second number that represents the probability that the landmark is visible
 * from that cell", after Elfes' inference grids. Here both are saturating int8_t log-odds
 * (docs/DESIGN.md, Units and numbers), and the grid is polar "because it reflects the structure of
 * the visibility region of the landmark". The contracts, the ring edges and the update rule are in
 * polar_grid.h; the reasoning is next to the code.
 *
 * Why the beam is sampled rather than walked boundary by boundary: an exact walk needs, per
 * sector crossing, the parameter where the beam meets a ray from the landmark, a division of
 * 64-bit products (a library call on Cortex-M), and care where a circle and a ray cross at one
 * point. Sampling at half the local cell size needs only a cell lookup per sample, misses no
 * cell the beam crosses for more than a step, and never updates a cell the beam does not reach;
 * the pose boxes the updates weigh against are hundreds of mm wide anyway. Every cell is updated
 * at most once per beam (a bitset of the cells done), so a beam that leaves a cell and comes back
 * (a chord across a ring's inner circle) does not count it twice. Two things keep the walk
 * cheap: a sample's lookup reuses the previous cell while it provably still holds the sample
 * (walk_cache_t: bit-identical to polar_point_to_cell, one search of the sector edges per sector
 * change instead of a geom_atan2_bam per sample), and outside the grid the walk jumps by the distance to the outer
 * circle (outside_jump), so a robot far from the landmark costs a few dozen samples, not
 * thousands. (Clipping the beam to the circle analytically would be cheaper still, but its
 * parameters inherit the Q15 direction's 2^-15 error times the robot's distance: unsound far
 * away.)
 *
 * Portability: every product is formed in int64_t / uint64_t, no negative value is ever shifted
 * right (imath_shr_floor or the local shr15_floor), and the only divisions are by constant
 * powers of two, plus one 32-bit division per ring in polar_geometry_init.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "explore/config.h"
#include "geom.h"
#include "imath.h"
#include "interval.h"
#include "polar_grid.h"
#include "explore/status.h"
#include "trig.h"

#define RINGS ((uint32_t)EXPLORE_GRID_RINGS)
#define SECTORS ((uint32_t)EXPLORE_GRID_SECTORS)
#define CELLS ((uint32_t)EXPLORE_GRID_CELLS)
#define PI_Q16_UP 205888  /* ceil(π·2^16): rounds an arc or an angle term up */
#define PI_Q16_DOWN 205887 /* floor(π·2^16): rounds an arc down */

/* Keeps a hot loop out of its caller, where it would share (and spill) the caller's registers. */
#if defined(__GNUC__)
#define WALK_NOINLINE __attribute__((noinline))
#else
#define WALK_NOINLINE
#endif

/* ---- geometry --------------------------------------------------------------------------- */

polar_geometry_def_t polar_geometry_default_def(void)
{
    polar_geometry_def_t d;
    d.outer_radius_mm = POLAR_DEFAULT_OUTER_RADIUS_MM;
    d.first_ring_mm = POLAR_DEFAULT_FIRST_RING_MM;
    return d;
}

static int32_t min_i32(int32_t a, int32_t b)
{
    return a < b ? a : b;
}

static int32_t max_i32(int32_t a, int32_t b)
{
    return a > b ? a : b;
}

/* Arc of one sector at radius r, rounded down: 2π·r / SECTORS, mm. */
static int32_t arc_down(int32_t r_mm)
{
    uint64_t v = (uint64_t)r_mm * (2u * (uint64_t)PI_Q16_DOWN);
    return (int32_t)(v / ((uint64_t)SECTORS << 16)); /* a power of two: a shift */
}

explore_status_t polar_geometry_init(polar_geometry_t *geom, const polar_geometry_def_t *def)
{
    if (geom == NULL || def == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const int64_t w1 = def->first_ring_mm;
    const int64_t outer = def->outer_radius_mm;
    const int64_t n = (int64_t)RINGS;
    if (w1 < POLAR_MIN_FIRST_RING_MM || outer > POLAR_MAX_OUTER_RADIUS_MM || outer < w1 * n) {
        return EXPLORE_ERR_ARG;
    }
    /* edge_k = w1·k + b·k·(k-1) with b = (R - w1·N) / (N·(N-1)) >= 0, rounded to nearest (half
     * up; N·(N-1) is even). Every term is non-negative, so unsigned division rounds as intended,
     * and it fits 32 bits: (R - w1·N)·k·(k-1) < 2^20·64·63 < 2^32 - 2^11. edge_N = w1·N +
     * (R - w1·N) = R exactly, and the widths w1 + 2b·k never shrink. */
    /* the definition is valid: the geometry is built in place (a copy would take 2 KiB of stack) */
    polar_geometry_t *const g = geom;
    const uint32_t num = (uint32_t)(outer - w1 * n);
    const uint32_t den = RINGS * (RINGS - 1u);
    for (uint32_t k = 0u; k <= RINGS; ++k) {
        uint32_t kk = k * (k == 0u ? 0u : k - 1u);
        uint32_t quad = (num * kk + den / 2u) / den;
        g->edge_mm[k] = (int32_t)((uint32_t)w1 * k + quad);
    }
    /* Sampling: fewer than POLAR_BEAM_MAX_SAMPLES samples over a chord (at most 2R + 4). */
    int32_t floor_step = ((int32_t)(2 * outer) + 8 + (POLAR_BEAM_MAX_SAMPLES - 8) - 1) /
                         (POLAR_BEAM_MAX_SAMPLES - 8);
    floor_step = max_i32(floor_step, POLAR_BEAM_MIN_STEP_MM);
    g->min_step_mm = floor_step;
    for (uint32_t k = 0u; k < RINGS; ++k) {
        int32_t lo = g->edge_mm[k];
        int32_t hi = g->edge_mm[k + 1u];
        /* Arc at the mid radius (lo + hi) / 2, rounded up: π·(lo + hi) / SECTORS. */
        uint64_t a = (uint64_t)(lo + hi) * (uint64_t)PI_Q16_UP;
        uint64_t d = (uint64_t)SECTORS << 16;
        g->arc_mm[k] = (int32_t)((a + d - 1u) / d);
        /* Half the smallest size the beam can meet next: this ring's and the inner ring's width
         * and the arcs at both inner edges (ring 0's inner arc is 0: the floor applies). */
        int32_t m = min_i32(hi - lo, arc_down(lo));
        if (k > 0u) {
            m = min_i32(m, min_i32(lo - g->edge_mm[k - 1u], arc_down(g->edge_mm[k - 1u])));
        }
        g->step_mm[k] = max_i32(m / 2, floor_step);
    }
    for (uint32_t k = 0u; k < SECTORS; ++k) {
        const int32_t b0 = (int32_t)(k * (uint32_t)POLAR_SECTOR_BAM);
        const interval_t b = interval_make(b0 - GEOM_ATAN2_MAX_ERR_BAM,
                                           b0 + POLAR_SECTOR_BAM + GEOM_ATAN2_MAX_ERR_BAM);
        g->sector_cos[k] = interval_cos(b);
        g->sector_sin[k] = interval_sin(b);
        g->edge_cos[k] = trig_cos(b0);
        g->edge_sin[k] = trig_sin(b0);
        g->mid_cos[k] = trig_cos(b0 + POLAR_SECTOR_BAM / 2);
        g->mid_sin[k] = trig_sin(b0 + POLAR_SECTOR_BAM / 2);
    }
    return EXPLORE_OK;
}

int32_t polar_outer_radius_mm(const polar_geometry_t *geom)
{
    EXPLORE_ASSERT(geom != NULL);
    return geom == NULL ? 0 : geom->edge_mm[RINGS];
}

int32_t polar_ring_width_mm(const polar_geometry_t *geom, uint32_t ring)
{
    if (geom == NULL || ring >= RINGS) {
        return 0;
    }
    return geom->edge_mm[ring + 1u] - geom->edge_mm[ring];
}

int32_t polar_ring_arc_mm(const polar_geometry_t *geom, uint32_t ring)
{
    if (geom == NULL || ring >= RINGS) {
        return 0;
    }
    return geom->arc_mm[ring];
}

int32_t polar_cell_min_size_mm(const polar_geometry_t *geom, uint32_t ring)
{
    return min_i32(polar_ring_width_mm(geom, ring), polar_ring_arc_mm(geom, ring));
}

/* ---- cells ------------------------------------------------------------------------------ */

/* The ring holding distance² `r2` (mm²): the largest k < RINGS with edge_k² <= r2, or RINGS when
 * r2 >= outer². Binary search: log2(RINGS) + 1 rounds. */
static uint32_t ring_of_r2(const polar_geometry_t *geom, uint64_t r2)
{
    uint64_t outer = (uint64_t)geom->edge_mm[RINGS];
    if (r2 >= outer * outer) {
        return RINGS;
    }
    uint32_t lo = 0u;     /* edge_lo² <= r2 holds throughout (edge_0 = 0) */
    uint32_t hi = RINGS;  /* edge_hi² > r2 holds throughout */
    for (uint32_t i = 0u; i < 8u && hi - lo > 1u; ++i) { /* RINGS <= 64: 6 rounds suffice */
        uint32_t mid = (lo + hi) / 2u;
        uint64_t e = (uint64_t)geom->edge_mm[mid];
        if (e * e <= r2) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    EXPLORE_ASSERT(hi - lo == 1u);
    return lo;
}

/* The ring holding distance `r_mm` >= 0 (RINGS beyond the grid). */
static uint32_t ring_of_distance(const polar_geometry_t *geom, int32_t r_mm)
{
    uint64_t r = r_mm < 0 ? 0u : (uint64_t)r_mm;
    return ring_of_r2(geom, r * r);
}

static uint64_t sq(int64_t v)
{
    uint64_t m = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
    return m * m;
}

/* The sector of the bearing of (x, y) as geom_atan2_bam gives it, and also of that bearing
 * less and plus GEOM_ATAN2_MAX_ERR_BAM + 1 BAM, without geom_atan2_bam: a binary search of the
 * sector edges by the sign of the cross product with their Q15 directions, confirmed by the
 * margin test of walk_cache_t with 11 for 8. With d within 1 LSB of 32768·(cos a, sin a),
 * d.x·y - d.y·x > 11·(|x| + |y|) gives sin(bearing - a) > 10/32768, so the bearing lies more
 * than 3.1 BAM past the edge a; geom_atan2_bam (within GEOM_ATAN2_MAX_ERR_BAM = 1) then gives
 * at least a + 3, and a value 2 BAM less is still in the sector; the same at its other edge.
 * False when (x, y) is that near an edge (or the origin): the caller asks geom_atan2_bam. */
static bool sector_of_direction(const polar_geometry_t *geom, int32_t x, int32_t y, uint32_t *sector)
{
    if (x == 0 && y == 0) {
        return false;
    }
    /* the search: lo is an edge at or before the bearing, lo + n after it (counter-clockwise);
     * every product is of two 32-bit numbers (one multiply on a Cortex-M) */
    uint32_t lo = 0u;
    uint32_t n = SECTORS;
    if (y < 0 || (y == 0 && x < 0)) {
        lo = SECTORS / 2u; /* the lower half turn */
    }
    n = SECTORS / 2u;
    while (n > 1u) {
        const uint32_t half = n / 2u;
        const uint32_t mid = (lo + half) & (SECTORS - 1u);
        if ((int64_t)geom->edge_cos[mid] * y - (int64_t)geom->edge_sin[mid] * x >= 0) {
            lo = mid;
            n -= half;
        } else {
            n = half;
        }
    }
    const int64_t margin = 11 * ((x < 0 ? -(int64_t)x : (int64_t)x) + (y < 0 ? -(int64_t)y : (int64_t)y));
    const uint32_t next = (lo + 1u) & (SECTORS - 1u);
    if ((int64_t)geom->edge_cos[lo] * y - (int64_t)geom->edge_sin[lo] * x > margin &&
        (int64_t)geom->edge_sin[next] * x - (int64_t)geom->edge_cos[next] * y > margin) {
        *sector = lo;
        return true;
    }
    return false;
}

/* Cell of (x, y) (mm, any int64_t), or POLAR_NO_CELL at or beyond the outer radius. A point
 * with a coordinate beyond the outer radius is out at once; otherwise both magnitudes are below
 * 2^15, so the squares, the sum and the narrowing to int32_t are exact. */
static uint16_t cell_of_point(const polar_geometry_t *geom, int64_t x, int64_t y)
{
    const int64_t outer = geom->edge_mm[RINGS];
    if (x <= -outer || x >= outer || y <= -outer || y >= outer) {
        return POLAR_NO_CELL;
    }
    const int32_t xi = (int32_t)x; /* within the outer radius: |x|, |y| < 2^15 */
    const int32_t yi = (int32_t)y;
    uint32_t ring = ring_of_r2(geom, (uint64_t)((int64_t)xi * xi) + (uint64_t)((int64_t)yi * yi));
    if (ring >= RINGS) {
        return POLAR_NO_CELL;
    }
    uint32_t sector;
    if (!sector_of_direction(geom, xi, yi, &sector)) {
        sector = polar_sector_of_bearing(geom_atan2_bam(yi, xi)); /* near an edge */
    }
    return polar_cell_make(ring, sector);
}

/* The lookup of the beam walk: cell_of_point, bit for bit, but cheap while the samples stay in
 * one cell or step into a neighbour. The ring is confirmed by two comparisons of the squared
 * distance, and a step into the next ring in or out by one more; the sector by two cross products
 * with the sector's edge directions from the Q15 table, with a margin that makes the shortcut
 * agree with geom_atan2_bam: with d = (c, s) within 1 LSB of 32768·(cos a, sin a),
 * c·y - s·x > 8·(|x| + |y|) gives 32768·|p|·sin(bearing - a) > 7·(|x| + |y|) >= 7·|p|: the
 * bearing is more than 7/32768 rad = 2.2 BAM past the edge, and geom_atan2_bam (within
 * GEOM_ATAN2_MAX_ERR_BAM = 1) puts the point in the same sector. The same test, on the
 * neighbouring sector, confirms a step across one edge. Otherwise (near an edge, or farther) it
 * asks sector_of_direction, and geom_atan2_bam near an edge. */
typedef struct walk_cache {
    bool ring_ok;                /* ring and r2_lo / r2_hi are valid */
    bool sector_ok;              /* sector is valid */
    uint32_t ring;
    uint32_t sector;
    uint32_t r2_lo;              /* edge_ring², mm² */
    uint32_t r2_hi;              /* edge_(ring+1)², mm² */
} walk_cache_t;

/* Inside the grid (|x|, |y| < outer <= POLAR_MAX_OUTER_RADIUS_MM < 2^15) the walk's arithmetic is
 * 32-bit: x² + y² < 2^31, and a cross product with a Q15 direction (|c|, |s| <= 2^15) has
 * |c·y - s·x| <= 2^15·(|x| + |y|) < 2^31. */

/* -outer < x < outer and the same for y (one unsigned comparison each; |x|, |y| < 2^31 - 2^15). */
static bool in_box(int32_t outer, int32_t x, int32_t y)
{
    const uint32_t span = 2u * (uint32_t)outer - 2u;
    return (uint32_t)x + (uint32_t)(outer - 1) <= span && (uint32_t)y + (uint32_t)(outer - 1) <= span;
}

/* The square of an edge or of an in-grid coordinate (below 2^15). */
static uint32_t sq32(int32_t v)
{
    return (uint32_t)(v * v);
}

/* x² + y² of a point in the box. */
static uint32_t r2_of(int32_t x, int32_t y)
{
    return sq32(x) + sq32(y);
}

/* The cross product d × p of a Q15 direction and an in-grid point: positive when p lies
 * counter-clockwise of d. */
static int32_t cross_q15(int32_t dx, int32_t dy, int32_t x, int32_t y)
{
    return dx * y - dy * x;
}

/* (x, y), in the grid, lies inside sector k with the margin of walk_cache_t. */
static bool in_sector_by_margin(const polar_geometry_t *geom, uint32_t k, int32_t x, int32_t y, int32_t margin)
{
    const uint32_t next = (k + 1u) & (SECTORS - 1u);
    return cross_q15(geom->edge_cos[k], geom->edge_sin[k], x, y) > margin &&
           -cross_q15(geom->edge_cos[next], geom->edge_sin[next], x, y) > margin;
}

/* Ring `ring` holds r2 (mm²): edge_ring² <= r2 < edge_(ring+1)². */
static bool ring_holds(const polar_geometry_t *geom, uint32_t ring, uint32_t r2)
{
    return r2 >= sq32(geom->edge_mm[ring]) && r2 < sq32(geom->edge_mm[ring + 1u]);
}

static uint16_t cell_of_point_cached(const polar_geometry_t *geom, walk_cache_t *wc, int32_t x, int32_t y)
{
    if (!in_box(geom->edge_mm[RINGS], x, y)) {
        return POLAR_NO_CELL;
    }
    const uint32_t r2 = r2_of(x, y);
    if (!wc->ring_ok || r2 < wc->r2_lo || r2 >= wc->r2_hi) {
        uint32_t ring;
        if (wc->ring_ok && r2 >= wc->r2_hi && wc->ring + 1u < RINGS && ring_holds(geom, wc->ring + 1u, r2)) {
            ring = wc->ring + 1u; /* one ring out */
        } else if (wc->ring_ok && r2 < wc->r2_lo && ring_holds(geom, wc->ring - 1u, r2)) {
            ring = wc->ring - 1u; /* one ring in (r2 < r2_lo: ring >= 1) */
        } else {
            ring = ring_of_r2(geom, r2);
            if (ring >= RINGS) {
                return POLAR_NO_CELL;
            }
        }
        wc->ring = ring;
        wc->r2_lo = sq32(geom->edge_mm[ring]);
        wc->r2_hi = sq32(geom->edge_mm[ring + 1u]);
        wc->ring_ok = true;
    }
    const int32_t margin = 8 * ((x < 0 ? -x : x) + (y < 0 ? -y : y)); /* below 2^19 */
    if (!wc->sector_ok || !in_sector_by_margin(geom, wc->sector, x, y, margin)) {
        uint32_t sector;
        const uint32_t ccw = (wc->sector + 1u) & (SECTORS - 1u);
        const uint32_t cw = (wc->sector + SECTORS - 1u) & (SECTORS - 1u);
        if (wc->sector_ok && in_sector_by_margin(geom, ccw, x, y, margin)) {
            sector = ccw;
        } else if (wc->sector_ok && in_sector_by_margin(geom, cw, x, y, margin)) {
            sector = cw;
        } else if (!sector_of_direction(geom, x, y, &sector)) {
            sector = polar_sector_of_bearing(geom_atan2_bam(y, x)); /* near an edge */
        }
        wc->sector = sector;
        wc->sector_ok = true;
    }
    return polar_cell_make(wc->ring, wc->sector);
}

explore_status_t polar_point_to_cell(const polar_geometry_t *geom, geom_point_t p, uint16_t *cell)
{
    if (geom == NULL || cell == NULL) {
        return EXPLORE_ERR_ARG;
    }
    uint16_t c = cell_of_point(geom, p.x_mm, p.y_mm);
    if (c == POLAR_NO_CELL) {
        return EXPLORE_ERR_EMPTY;
    }
    *cell = c;
    return EXPLORE_OK;
}

explore_status_t polar_cell_center(const polar_geometry_t *geom, uint16_t cell, geom_point_t *out)
{
    if (geom == NULL || out == NULL || cell >= CELLS) {
        return EXPLORE_ERR_ARG;
    }
    uint32_t ring = polar_cell_ring(cell);
    int64_t sum = (int64_t)geom->edge_mm[ring] + geom->edge_mm[ring + 1u]; /* 2 × mid radius */
    const uint32_t sector = polar_cell_sector(cell);
    /* (sum/2)·cos / 2^15, rounded to nearest: (sum·cos + 2^15) >> 16, floor; cos and sin of the
     * sector's mid bearing from the geometry */
    out->x_mm = (int32_t)imath_shr_floor(sum * geom->mid_cos[sector] + 32768, 16u);
    out->y_mm = (int32_t)imath_shr_floor(sum * geom->mid_sin[sector] + 32768, 16u);
    return EXPLORE_OK;
}

explore_status_t polar_cell_box(const polar_geometry_t *geom, uint16_t cell, ivec2_t *out)
{
    if (geom == NULL || out == NULL || cell >= CELLS) {
        return EXPLORE_ERR_ARG;
    }
    uint32_t ring = polar_cell_ring(cell);
    uint32_t sector = polar_cell_sector(cell);
    interval_t r = interval_make(geom->edge_mm[ring], geom->edge_mm[ring + 1u]);
    /* x = r·cos b and y = r·sin b with r and b independent (b the sector's bearings widened by
     * GEOM_ATAN2_MAX_ERR_BAM): the projections of an annular sector are exactly the products of
     * these intervals, rounded outward as ivec2_from_polar does, with the sector's cos b and
     * sin b taken once in polar_geometry_init. */
    out->x = interval_scale_q15(r, geom->sector_cos[sector]);
    out->y = interval_scale_q15(r, geom->sector_sin[sector]);
    return EXPLORE_OK;
}

/* polar_box_cells from the box's range: the rings from it, the sectors from the bearings of the
 * corners (geom_box_bearing's rule, widened by one more GEOM_ATAN2_MAX_ERR_BAM). */
static void box_cells(const polar_geometry_t *geom, ivec2_t box, interval_t range, polar_cell_range_t *out)
{
    polar_cell_range_t r;
    r.ring_lo = (uint16_t)ring_of_distance(geom, range.lo);
    uint32_t hi = range.hi >= geom->edge_mm[RINGS] ? RINGS - 1u : ring_of_distance(geom, range.hi);
    r.ring_hi = (uint16_t)hi;
    r.sector_first = 0u;
    r.sector_count = (uint16_t)SECTORS;
    const bool origin = box.x.lo <= 0 && box.x.hi >= 0 && box.y.lo <= 0 && box.y.hi >= 0;
    if (!origin && interval_is_bounded(box.x) && interval_is_bounded(box.y)) {
        /* geom_box_bearing measures the corners' bearings from the axis direction c of the
         * half-plane holding the box; the sectors, counted from c's sector in that unwrapped
         * frame (offsets within a quarter turn and a little), are monotone in the bearings, so
         * the first sector touched is the least of the corners' sectors of bearing - 2 and the
         * last the greatest of bearing + 2 (every corner's sector, when it is well inside one) */
        int32_t cs; /* c / POLAR_SECTOR_BAM, as a sector of the unwrapped frame */
        if (box.x.lo > 0) {
            cs = 0;
        } else if (box.x.hi < 0) {
            cs = -(int32_t)(SECTORS / 2u);
        } else if (box.y.lo > 0) {
            cs = (int32_t)(SECTORS / 4u);
        } else {
            cs = -(int32_t)(SECTORS / 4u);
        }
        const int32_t xs[2] = {box.x.lo, box.x.hi};
        const int32_t ys[2] = {box.y.lo, box.y.hi};
        int32_t first = 0;
        int32_t last = 0;
        bool fast = true;
        for (uint32_t i = 0u; i < 4u && fast; ++i) {
            uint32_t s;
            fast = sector_of_direction(geom, xs[i & 1u], ys[i >> 1], &s);
            if (fast) {
                /* the sector's offset from c's, in (-SECTORS / 2, SECTORS / 2] */
                int32_t off = (int32_t)((s + SECTORS - ((uint32_t)cs & (SECTORS - 1u))) & (SECTORS - 1u));
                if (off > (int32_t)(SECTORS / 2u)) {
                    off -= (int32_t)SECTORS;
                }
                const int32_t u = cs + off;
                first = (i == 0u || u < first) ? u : first;
                last = (i == 0u || u > last) ? u : last;
            }
        }
        if (fast) {
            const uint32_t count = (uint32_t)(last - first + 1);
            if (count < SECTORS) {
                r.sector_first = (uint16_t)((uint32_t)first & (SECTORS - 1u));
                r.sector_count = (uint16_t)count;
            }
        } else {
            /* geom_box_bearing holds every true bearing; one more GEOM_ATAN2_MAX_ERR_BAM covers
             * the sector rounding of polar_point_to_cell. */
            interval_t b = interval_angle_widen(geom_box_bearing(box), GEOM_ATAN2_MAX_ERR_BAM);
            if (!interval_angle_is_full(b)) {
                /* Normalised: lo in [-32768, 32768), hi < lo + 65536; shifted by a turn both are
                 * non-negative and the sector arithmetic is unsigned. */
                uint32_t f = (uint32_t)(b.lo + 65536) / (uint32_t)POLAR_SECTOR_BAM;
                uint32_t l = (uint32_t)(b.hi + 65536) / (uint32_t)POLAR_SECTOR_BAM;
                uint32_t count = l - f + 1u;
                if (count < SECTORS) {
                    r.sector_first = (uint16_t)(f % SECTORS);
                    r.sector_count = (uint16_t)count;
                }
            }
        }
    }
    *out = r;
}

explore_status_t polar_box_cells(const polar_geometry_t *geom, ivec2_t box, polar_cell_range_t *out)
{
    if (geom == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    interval_t range = geom_box_range(box);
    if (range.lo >= geom->edge_mm[RINGS]) {
        return EXPLORE_ERR_EMPTY;
    }
    box_cells(geom, box, range, out);
    return EXPLORE_OK;
}

explore_status_t polar_box_cells_inside(const polar_geometry_t *geom, ivec2_t box, polar_cell_range_t *out)
{
    if (geom == NULL || out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    interval_t range = geom_box_range(box);
    if (range.hi >= geom->edge_mm[RINGS]) {
        return EXPLORE_ERR_EMPTY;
    }
    box_cells(geom, box, range, out);
    return EXPLORE_OK;
}

bool polar_cell_range_contains(const polar_cell_range_t *range, uint16_t cell)
{
    if (range == NULL || cell >= CELLS) {
        return false;
    }
    uint32_t ring = polar_cell_ring(cell);
    uint32_t off = (polar_cell_sector(cell) + SECTORS - range->sector_first) % SECTORS;
    return ring >= range->ring_lo && ring <= range->ring_hi && off < range->sector_count;
}

/* ---- the grid --------------------------------------------------------------------------- */

explore_status_t polar_grid_init(polar_grid_t *grid)
{
    if (grid == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(grid, 0, sizeof *grid);
    return EXPLORE_OK;
}

bool polar_grid_is_free(const polar_grid_t *grid, uint16_t cell)
{
    return grid != NULL && cell < CELLS && grid->occ[cell] <= POLAR_FREE_MAX;
}

bool polar_grid_is_occupied(const polar_grid_t *grid, uint16_t cell)
{
    return grid != NULL && cell < CELLS && grid->occ[cell] >= POLAR_OCCUPIED_MIN;
}

bool polar_grid_is_visible(const polar_grid_t *grid, uint16_t cell)
{
    return grid != NULL && cell < CELLS && grid->vis[cell] >= POLAR_VISIBLE_MIN;
}

bool polar_grid_is_not_visible(const polar_grid_t *grid, uint16_t cell)
{
    return grid != NULL && cell < CELLS && grid->vis[cell] <= POLAR_NOT_VISIBLE_MAX;
}

static void add_saturating(int8_t *v, int32_t inc)
{
    int32_t s = (int32_t)*v + inc;
    if (s > POLAR_LOGODDS_MAX) {
        s = POLAR_LOGODDS_MAX;
    }
    if (s < POLAR_LOGODDS_MIN) {
        s = POLAR_LOGODDS_MIN;
    }
    *v = (int8_t)s;
}

/* What the pose box allows at one cell, and the counts. */
typedef struct rule {
    uint64_t u0_mm;               /* ceil(max(w(x), w(y)) / 2) */
    uint64_t w_theta_bam;         /* w(theta), <= 65536 */
    uint64_t w_pi;                /* w(theta)·PI_Q16_UP, below 2^34 */
    /* rule_thresholds: the largest angle term that still gives a full (a half) update in ring k,
     * floor(m_k / 2) - u0 (m_k - u0), or -1 when none does */
    int32_t full_max[EXPLORE_GRID_RINGS];
    int32_t half_max[EXPLORE_GRID_RINGS];
} rule_t;

/* The update rule's outcome for a cell: 2 full, 1 half, 0 skipped; applied to *v and counted. */
static void apply_outcome(int8_t *v, int32_t inc, uint32_t outcome, polar_update_result_t *res)
{
    if (outcome == 2u) {
        add_saturating(v, inc);
        ++res->full;
    } else if (outcome == 1u) {
        add_saturating(v, inc / 2); /* C99 division truncates towards zero */
        ++res->half;
    } else {
        ++res->skipped;
    }
}

/* The cell's least size m: its ring's width or its arc (polar_cell_min_size_mm). */
static int32_t cell_min_size(const polar_geometry_t *geom, uint32_t ring)
{
    return min_i32(geom->edge_mm[ring + 1u] - geom->edge_mm[ring], geom->arc_mm[ring]);
}

/* Apply `inc` to *v as the update rule allows for a cell of ring `ring` at beam distance d. */
static void apply_rule(const polar_geometry_t *geom, const rule_t *rule, uint32_t ring,
                       int64_t d_mm, int8_t *v, int32_t inc, polar_update_result_t *res)
{
    uint64_t d = d_mm < 0 ? 0u : (uint64_t)d_mm;
    /* d < 2^32 and w(theta) <= 2^16, so q < 2^48. From q = 2^40 on, the angle term exceeds
     * 2^40·205888 / 2^32 > 2^25 mm, more than any cell (the outer radius is below 2^15): such
     * a cell is skipped whatever the exact value, and the product below stays under 2^58. */
    uint64_t q = d * rule->w_theta_bam;
    uint64_t ang = (q >= (UINT64_C(1) << 40))
                       ? (UINT64_C(1) << 40)
                       : (q * (uint64_t)PI_Q16_UP + ((UINT64_C(1) << 32) - 1u)) >> 32;
    uint64_t u = rule->u0_mm + ang;
    uint64_t m = (uint64_t)cell_min_size(geom, ring);
    apply_outcome(v, inc, (2u * u <= m) ? 2u : (u <= m ? 1u : 0u), res);
}

/* The thresholds of rule_t for every ring (for the walk: once per ring update). */
static void rule_thresholds(const polar_geometry_t *geom, rule_t *rule)
{
    for (uint32_t k = 0u; k < RINGS; ++k) {
        const int64_t m = cell_min_size(geom, k);
        const int64_t u0 = (int64_t)rule->u0_mm; /* below 2^31 */
        const int64_t f = m / 2 - u0;          /* 2·(u0 + ang) <= m  <=>  ang <= floor(m / 2) - u0 */
        const int64_t h = m - u0;
        rule->full_max[k] = f < -1 ? -1 : (int32_t)f;
        rule->half_max[k] = h < -1 ? -1 : (int32_t)h;
    }
}

/* apply_rule for a distance d <= 65535 (every beam of the range ring), by the thresholds: the
 * angle term ceil(d·w(theta)·π / 2^32) = ceil(d·w_pi / 2^32), with w_pi = hi·2^32 + lo, is
 * ceil(d·lo / 2^32) + d·hi (d·hi·2^32 is a multiple of 2^32), below 2^16 + 2^18: two 32 × 32-bit
 * multiplies and two comparisons. The same outcome as apply_rule. */
static void apply_rule_near(const rule_t *rule, uint32_t ring, uint32_t d, int8_t *v, int32_t inc,
                            polar_update_result_t *res)
{
    const uint32_t lo = (uint32_t)rule->w_pi;
    const uint32_t hi = (uint32_t)(rule->w_pi >> 32);
    const int32_t ang = (int32_t)((((uint64_t)d * lo + ((UINT64_C(1) << 32) - 1u)) >> 32) + d * hi);
    apply_outcome(v, inc, ang <= rule->full_max[ring] ? 2u : (ang <= rule->half_max[ring] ? 1u : 0u), res);
}

/* Checks shared by the two updates; fills the rule and the box midpoint. */
static explore_status_t pose_prepare(const ipose_t *pose, rule_t *rule, int32_t *ox, int32_t *oy,
                                     int32_t *heading)
{
    if (pose == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const interval_t px = pose->x;
    const interval_t py = pose->y;
    if (!interval_is_valid(px) || !interval_is_valid(py) || !interval_is_valid(pose->theta) ||
        px.lo < -INTERVAL_SAFE_MM || px.hi > INTERVAL_SAFE_MM || py.lo < -INTERVAL_SAFE_MM ||
        py.hi > INTERVAL_SAFE_MM) {
        return EXPLORE_ERR_ARG;
    }
    interval_t th = interval_angle_normalize(pose->theta);
    uint32_t wx = interval_width(px);
    uint32_t wy = interval_width(py);
    uint32_t w = wx > wy ? wx : wy;
    rule->u0_mm = ((uint64_t)w + 1u) / 2u;
    rule->w_theta_bam = interval_width(th);
    rule->w_pi = rule->w_theta_bam * (uint64_t)PI_Q16_UP;
    *ox = interval_mid(px);
    *oy = interval_mid(py);
    *heading = interval_mid(th);
    return EXPLORE_OK;
}

static int64_t shr15_floor(int64_t v)
{
    /* floor(v / 2^15) without shifting a negative value (imath_shr_floor, inlined here:
     * the walk calls it twice per sample). |v| < 2^48. */
    return v >= 0 ? (int64_t)((uint64_t)v >> 15) : -(int64_t)(((0u - (uint64_t)v) + 32767u) >> 15);
}

/* The beam point at parameter t (mm), in int64_t (an end point far off the grid does not fit
 * int32_t): o + t·u / 2^15, rounded to nearest. |t| < 2^32 and |u| <= 2^15 keep it exact. */
static void beam_point(int32_t ox, int32_t oy, int32_t ux, int32_t uy, int64_t t, int64_t *x,
                       int64_t *y)
{
    /* a sample's t never exceeds the range (an int32_t): one 32 × 32-bit multiply each */
    EXPLORE_ASSERT(t >= 0 && t <= INT32_MAX);
    const int32_t ti = (int32_t)t;
    *x = ox + shr15_floor((int64_t)ti * ux + 16384);
    *y = oy + shr15_floor((int64_t)ti * uy + 16384);
}

/* How far the walk may jump from sample (x, y), which lies at or beyond the outer radius R,
 * without passing a sample inside the grid: with r = floor|p| and d = r - R, every point within d
 * of p is outside; a jump of j moves the sample by at most j·(1 + 2^-14) + 1.5 mm (the Q15
 * direction's length error and the rounding of both samples), which (d - 2)·(1 - 2^-13) keeps
 * below d. At least min_step_mm. |x|, |y| < 2^31.4 here (|o| <= 2^29, t <= 2^31), so the sum of
 * squares fits a uint64_t. */
static int64_t outside_jump(const polar_geometry_t *geom, int64_t x, int64_t y)
{
    int64_t d = (int64_t)imath_isqrt64(sq(x) + sq(y)) - geom->edge_mm[RINGS];
    if (d < 2) {
        return geom->min_step_mm;
    }
    int64_t j = d - 2 - (int64_t)((uint64_t)d >> 13);
    return j > geom->min_step_mm ? j : geom->min_step_mm;
}

/* Free one crossed cell (once per beam, never the hit cell). */
static void free_cell(polar_grid_t *grid, const polar_geometry_t *geom, const rule_t *rule,
                      uint8_t *done, uint16_t cell, uint16_t end_cell, int64_t d_mm,
                      polar_update_result_t *res)
{
    if (cell == end_cell || imath_bit_test(done, cell)) {
        return;
    }
    imath_bit_set(done, cell);
    if (d_mm >= 0 && d_mm <= UINT16_MAX) {
        apply_rule_near(rule, polar_cell_ring(cell), (uint32_t)d_mm, &grid->occ[cell], POLAR_OCC_MISS, res);
    } else {
        apply_rule(geom, rule, polar_cell_ring(cell), d_mm, &grid->occ[cell], POLAR_OCC_MISS, res);
    }
}

/* floor(v / 2^15) of an int32_t without shifting a negative value: as unsigned, v + 2^31 is v's
 * offset from INT32_MIN, and its quotient less 2^16 is v's. */
static int32_t floor15_i32(int32_t v)
{
    return (int32_t)(((uint32_t)v + 0x80000000u) >> 15) - 65536;
}

/* The samples of one beam, beam_point's points computed in 32 bits: with t = k·2^15 + s and
 * 0 <= s < 2^15, floor((t·u + 2^14) / 2^15) = k·u + floor((s·u + 2^14) / 2^15) exactly (k·u·2^15
 * is a multiple of 2^15), and |s·u| < 2^30. The base o + k·u changes once per 32.768 m of beam;
 * it is `far` when a coordinate exceeds 2^30 in magnitude, and then every sample of that stretch
 * (within 2^15 + 1 mm of the base) lies beyond any outer radius (below 2^15). */
typedef struct beam_line {
    int32_t ox, oy, ux, uy;
    uint32_t k;                  /* t / 2^15 of the base; UINT32_MAX before the first */
    bool far;
    int64_t bx, by;              /* the base point o + k·u, mm */
} beam_line_t;

#define BEAM_NEAR_LIMIT (INT64_C(1) << 30)

/* The sample at t (0 <= t <= INT32_MAX): false when it is far (*x, *y left alone). */
static bool beam_sample(beam_line_t *b, int32_t t, int32_t *x, int32_t *y)
{
    const uint32_t k = (uint32_t)t >> 15;
    if (k != b->k) {
        b->k = k;
        b->bx = b->ox + (int64_t)k * b->ux;
        b->by = b->oy + (int64_t)k * b->uy;
        b->far = b->bx <= -BEAM_NEAR_LIMIT || b->bx >= BEAM_NEAR_LIMIT || b->by <= -BEAM_NEAR_LIMIT ||
                 b->by >= BEAM_NEAR_LIMIT;
    }
    if (b->far) {
        return false;
    }
    const int32_t s = (int32_t)((uint32_t)t & 32767u);
    *x = (int32_t)b->bx + floor15_i32(s * b->ux + 16384);
    *y = (int32_t)b->by + floor15_i32(s * b->uy + 16384);
    return true;
}

/* What walk_cells found at the sample after the last one it consumed, when it took that sample. */
typedef struct walk_next {
    bool have;                   /* the sample was taken: its point is (x, y) */
    bool resolved;               /* and its cell is `cell` (POLAR_NO_CELL beyond the grid) */
    uint16_t cell;
    int32_t x, y;
} walk_next_t;

/* What a beam updates, and how (free_cell's arguments). */
typedef struct walk_ctx {
    polar_grid_t *grid;
    const polar_geometry_t *geom;
    const rule_t *rule;
    uint8_t *done;
    uint16_t end_cell;
    polar_update_result_t *res;
} walk_ctx_t;

/* The beam walk inside the grid, from the sample at t in cell *cur (the cell of the cache `wc`,
 * near): the samples that follow, each counted in *n, without the walk's bookkeeping. While a
 * sample stays in the current cell it changes nothing (the tests are cell_of_point_cached's for
 * an unchanged cell: the box, the ring's two squared edges, the margin test on both sector
 * edges, hoisted out of the loop). At a sample outside the cell, its cell is found when it lies
 * one ring or one sector over, which the failed test names: the ring from the squared edges, the
 * sector by the margin test of walk_cache_t, the edge between the two already measured. A cell
 * found so is cell_of_point_cached's (the ring of r2 is unique, and no point passes the margin
 * test of two sectors): the old cell is freed with that sample's distance, as the walk would,
 * and the walk goes on in the new one with the cache moved there. It stops before a sample it
 * cannot vouch for: one at or past the range (the walk's last), past the sample budget, or on
 * another base of the line; and at a sample beyond the grid or in a cell it does not find, which
 * it hands back in *next. Returns the t of the last sample consumed, whose cell is *cur. Not
 * inlined: alone, its loop keeps its values in registers. */
static WALK_NOINLINE int32_t walk_cells(const walk_ctx_t *ctx, const beam_line_t *b, walk_cache_t *wc,
                                        int32_t t, int32_t range_mm, uint32_t *n, uint16_t *cur,
                                        walk_next_t *next)
{
    const polar_geometry_t *geom = ctx->geom;
    const int32_t outer = geom->edge_mm[RINGS];
    const int32_t ux = b->ux;
    const int32_t uy = b->uy;
    /* Within the base the samples are s = t - kbase in [0, 2^15), and a coordinate is
     * base + floor15_i32(s·u + 2^14) = (base - 2^16) + (a >> 15), a = s·u + 2^14 + 2^31 as an
     * unsigned (below 2^32: |s·u| < 2^30), which the next sample gets by adding step·u modulo
     * 2^32. The run takes samples up to s_last: short of the range (the walk takes the last
     * sample itself) and within the base. */
    const int32_t kbase = (int32_t)(b->k << 15); /* t <= INT32_MAX: k < 2^16 */
    const int32_t bxm = (int32_t)b->bx - 65536;  /* near: |base| < 2^30 */
    const int32_t bym = (int32_t)b->by - 65536;
    const int32_t s_last = min_i32(32767, range_mm - 1 - kbase);
    int32_t s = t - kbase;
    uint32_t count = *n;
    next->have = false;
    for (;;) {
        /* the current cell's tests */
        const uint32_t ring = wc->ring;
        const int32_t step = geom->step_mm[ring];
        const uint32_t r2_lo = wc->r2_lo;
        const uint32_t r2_hi = wc->r2_hi;
        const uint32_t sector = wc->sector;
        const uint32_t ccw = (sector + 1u) & (SECTORS - 1u);
        const int32_t d0x = geom->edge_cos[sector];
        const int32_t d0y = geom->edge_sin[sector];
        const int32_t d1x = geom->edge_cos[ccw];
        const int32_t d1y = geom->edge_sin[ccw];
        const uint32_t dax = (uint32_t)step * (uint32_t)ux; /* modulo 2^32 */
        const uint32_t day = (uint32_t)step * (uint32_t)uy;
        uint32_t ax = (uint32_t)(s * ux + 16384) + 0x80000000u;
        uint32_t ay = (uint32_t)(s * uy + 16384) + 0x80000000u;
        int32_t x;
        int32_t y;
        uint32_t r2;
        int32_t margin;
        int32_t c0;
        int32_t c1;
        for (;;) {
            if (count >= (uint32_t)POLAR_BEAM_MAX_SAMPLES || step > s_last - s) {
                *n = count;
                return kbase + s;
            }
            s += step;
            ax += dax;
            ay += day;
            x = bxm + (int32_t)(ax >> 15);
            y = bym + (int32_t)(ay >> 15);
            if (!in_box(outer, x, y)) {
                next->have = true; /* beyond the grid */
                next->resolved = true;
                next->cell = POLAR_NO_CELL;
                next->x = x;
                next->y = y;
                *n = count;
                return kbase + s - step;
            }
            r2 = r2_of(x, y);
            margin = 8 * ((x < 0 ? -x : x) + (y < 0 ? -y : y)); /* below 2^19 */
            c0 = cross_q15(d0x, d0y, x, y);  /* > margin: past edge `sector` */
            c1 = -cross_q15(d1x, d1y, x, y); /* > margin: short of edge `ccw` */
            if (!(r2 >= r2_lo && r2 < r2_hi && c0 > margin && c1 > margin)) {
                break; /* past the cell */
            }
            ++count; /* still in the cell */
        }
        /* the sample past the cell (at s): its cell, when it is a neighbour */
        next->have = true;
        next->resolved = false;
        next->x = x;
        next->y = y;
        uint32_t new_ring = ring;
        uint32_t found = sector;
        bool known = true;
        if (r2 < r2_lo) {
            known = r2 >= sq32(geom->edge_mm[ring - 1u]); /* r2 < r2_lo: ring >= 1 */
            new_ring = ring - 1u;
        } else if (r2 >= r2_hi) {
            if (ring + 1u >= RINGS) {
                next->resolved = true; /* r2 >= outer²: beyond the grid */
                next->cell = POLAR_NO_CELL;
                break;
            }
            known = r2 < sq32(geom->edge_mm[ring + 2u]);
            new_ring = ring + 1u;
        }
        if (known && c0 <= margin) {
            const uint32_t cw = (sector + SECTORS - 1u) & (SECTORS - 1u);
            known = -c0 > margin && cross_q15(geom->edge_cos[cw], geom->edge_sin[cw], x, y) > margin;
            found = cw;
        } else if (known && c1 <= margin) {
            const uint32_t far_edge = (sector + 2u) & (SECTORS - 1u);
            known = -c1 > margin && -cross_q15(geom->edge_cos[far_edge], geom->edge_sin[far_edge], x, y) > margin;
            found = ccw;
        }
        if (!known) {
            break;
        }
        /* a neighbour: the old cell is freed at this sample's distance, and the walk goes on */
        next->have = false;
        ++count;
        free_cell(ctx->grid, geom, ctx->rule, ctx->done, *cur, ctx->end_cell, kbase + s, ctx->res);
        if (new_ring != ring) {
            wc->ring = new_ring;
            wc->r2_lo = sq32(geom->edge_mm[new_ring]);
            wc->r2_hi = sq32(geom->edge_mm[new_ring + 1u]);
        }
        wc->sector = found;
        *cur = polar_cell_make(new_ring, found);
    }
    /* the sample at s handed back: the walk takes it on from the last one consumed */
    *n = count;
    return kbase + s - geom->step_mm[wc->ring];
}

/* The walk's cache holding the cell of the beams' origin (ox, oy), every beam's first sample
 * (t = 0 gives o exactly); left empty when the origin is beyond the grid. */
static void origin_cache(const polar_geometry_t *geom, int32_t ox, int32_t oy, walk_cache_t *wc)
{
    memset(wc, 0, sizeof *wc);
    (void)cell_of_point_cached(geom, wc, ox, oy);
}

/* One beam from (ox, oy) at heading + beam_angle_bam into the grid, under the pose's rule
 * (polar_grid_update_beam after its checks and pose_prepare), counts into *res. */
static void beam_walk(polar_grid_t *grid, const polar_geometry_t *geom, const rule_t *rule,
                      const walk_cache_t *origin, int32_t ox, int32_t oy, int32_t heading, int32_t beam_angle_bam,
                      int32_t range_mm, bool hit, polar_update_result_t *res)
{
    const uint32_t dir = ((uint32_t)heading + (uint32_t)beam_angle_bam) & 0xFFFFu; /* mod 2^32 */
    const int32_t phi = trig_wrap_bam((int32_t)dir);
    beam_line_t line;
    line.ox = ox;
    line.oy = oy;
    line.ux = trig_cos(phi);
    line.uy = trig_sin(phi);
    line.k = UINT32_MAX;
    line.far = true;
    line.bx = 0;
    line.by = 0;

    uint16_t end_cell = POLAR_NO_CELL;
    if (hit) {
        int64_t ex;
        int64_t ey;
        beam_point(ox, oy, line.ux, line.uy, range_mm, &ex, &ey);
        end_cell = cell_of_point(geom, ex, ey);
    }

    /* Runs of samples in one cell; a run ends at the first sample past it, whose distance is the
     * run's d. Inside the grid the step is the ring's; outside, the walk jumps ahead by what
     * surely stays outside (outside_jump), so a beam from afar costs a few samples. */
    uint8_t done[(EXPLORE_GRID_CELLS + 7) / 8];
    memset(done, 0, sizeof done);
    walk_cache_t wc = *origin; /* the first sample is the origin: its cell is known */
    uint16_t cur = POLAR_NO_CELL;
    int64_t t = 0;
    uint32_t n = 0u;
    walk_next_t next;
    next.have = false;
    walk_ctx_t ctx;
    ctx.grid = grid;
    ctx.geom = geom;
    ctx.rule = rule;
    ctx.done = done;
    ctx.end_cell = end_cell;
    ctx.res = res;
    while (n < (uint32_t)POLAR_BEAM_MAX_SAMPLES) {
        ++n;
        bool last = t >= (int64_t)range_mm;
        if (last) {
            t = range_mm;
        }
        EXPLORE_ASSERT(t >= 0 && t <= INT32_MAX); /* a sample's t never exceeds the range */
        int32_t x = 0;
        int32_t y = 0;
        bool near;
        uint16_t c;
        if (next.have) {
            /* taken by walk_cells: not the last sample, near, and maybe its cell found */
            near = true;
            x = next.x;
            y = next.y;
            c = next.resolved ? next.cell : cell_of_point_cached(geom, &wc, x, y);
            next.have = false;
        } else {
            near = beam_sample(&line, (int32_t)t, &x, &y);
            c = near ? cell_of_point_cached(geom, &wc, x, y) : POLAR_NO_CELL;
        }
        if (c != cur) {
            if (cur != POLAR_NO_CELL) {
                free_cell(grid, geom, rule, done, cur, end_cell, t, res);
            }
            cur = c;
        }
        if (last) {
            break;
        }
        if (c != POLAR_NO_CELL) {
            t = walk_cells(&ctx, &line, &wc, (int32_t)t, range_mm, &n, &cur, &next);
            t += geom->step_mm[polar_cell_ring(cur)]; /* the sample after the last one taken */
        } else if (near) {
            t += outside_jump(geom, x, y);
        } else {
            int64_t fx;
            int64_t fy;
            beam_point(ox, oy, line.ux, line.uy, t, &fx, &fy);
            t += outside_jump(geom, fx, fy);
        }
    }
    if (cur != POLAR_NO_CELL) {
        /* the cell of the last sample (at the range: crossed up to there, unless it is the hit's),
         * or of the sample where the budget ran out (polar_grid.h: never in practice) */
        free_cell(grid, geom, rule, done, cur, end_cell, t, res);
    }
    res->samples = (uint16_t)n;
    if (end_cell != POLAR_NO_CELL) {
        apply_rule(geom, rule, polar_cell_ring(end_cell), range_mm, &grid->occ[end_cell], POLAR_OCC_HIT, res);
    }
}

explore_status_t polar_grid_update_beam(polar_grid_t *grid, const polar_geometry_t *geom,
                                        const ipose_t *robot_in_landmark, int32_t beam_angle_bam,
                                        int32_t range_mm, bool hit, polar_update_result_t *out)
{
    polar_update_result_t res = {0u, 0u, 0u, 0u};
    if (grid == NULL || geom == NULL || range_mm < 0) {
        return EXPLORE_ERR_ARG;
    }
    rule_t rule;
    int32_t ox;
    int32_t oy;
    int32_t heading;
    explore_status_t st = pose_prepare(robot_in_landmark, &rule, &ox, &oy, &heading);
    if (st != EXPLORE_OK) {
        return st;
    }
    rule_thresholds(geom, &rule);
    walk_cache_t origin;
    origin_cache(geom, ox, oy, &origin);
    beam_walk(grid, geom, &rule, &origin, ox, oy, heading, beam_angle_bam, range_mm, hit, &res);
    if (out != NULL) {
        *out = res;
    }
    return EXPLORE_OK;
}

/* a + b, saturating at UINT16_MAX (the counts of a whole ring). */
static uint16_t add_count(uint16_t a, uint16_t b)
{
    const uint32_t s = (uint32_t)a + b;
    return s > UINT16_MAX ? (uint16_t)UINT16_MAX : (uint16_t)s;
}

explore_status_t polar_grid_update_ring(polar_grid_t *grid, const polar_geometry_t *geom,
                                        const ipose_t *robot_in_landmark, const uint16_t *range_mm,
                                        uint32_t count, uint16_t range_max_mm, polar_update_result_t *out)
{
    polar_update_result_t total = {0u, 0u, 0u, 0u};
    if (grid == NULL || geom == NULL || (range_mm == NULL && count > 0u)) {
        return EXPLORE_ERR_ARG;
    }
    rule_t rule;
    int32_t ox;
    int32_t oy;
    int32_t heading;
    explore_status_t st = pose_prepare(robot_in_landmark, &rule, &ox, &oy, &heading);
    if (st != EXPLORE_OK) {
        return st;
    }
    rule_thresholds(geom, &rule);
    walk_cache_t origin; /* every beam starts at the box midpoint: its cell once for all */
    origin_cache(geom, ox, oy, &origin);
    for (uint32_t b = 0u; b < count; ++b) {
        const int32_t angle = (int32_t)((b * 65536u) / count);
        const int32_t r = range_mm[b] > range_max_mm ? range_max_mm : range_mm[b];
        polar_update_result_t res = {0u, 0u, 0u, 0u};
        beam_walk(grid, geom, &rule, &origin, ox, oy, heading, angle, r, r < range_max_mm, &res);
        total.full = add_count(total.full, res.full);
        total.half = add_count(total.half, res.half);
        total.skipped = add_count(total.skipped, res.skipped);
        total.samples = add_count(total.samples, res.samples);
    }
    if (out != NULL) {
        *out = total;
    }
    return EXPLORE_OK;
}

/* The checks and set-up of the visibility updates: the update rule of the pose box and the cell
 * of its midpoint. EXPLORE_ERR_ARG on NULL or a bad box, EXPLORE_ERR_EMPTY beyond the grid. */
static explore_status_t robot_cell_prepare(const polar_grid_t *grid, const polar_geometry_t *geom,
                                           const ipose_t *robot_in_landmark, rule_t *rule, uint16_t *cell)
{
    if (grid == NULL || geom == NULL) {
        return EXPLORE_ERR_ARG;
    }
    int32_t ox;
    int32_t oy;
    int32_t heading;
    const explore_status_t st = pose_prepare(robot_in_landmark, rule, &ox, &oy, &heading);
    if (st != EXPLORE_OK) {
        return st;
    }
    *cell = cell_of_point(geom, ox, oy); /* the box midpoint */
    return *cell == POLAR_NO_CELL ? EXPLORE_ERR_EMPTY : EXPLORE_OK;
}

explore_status_t polar_grid_mark_visibility(polar_grid_t *grid, const polar_geometry_t *geom,
                                            const ipose_t *robot_in_landmark, bool recognised,
                                            polar_update_result_t *out)
{
    polar_update_result_t res = {0u, 0u, 0u, 0u};
    rule_t rule;
    uint16_t cell;
    const explore_status_t st = robot_cell_prepare(grid, geom, robot_in_landmark, &rule, &cell);
    if (st != EXPLORE_OK) {
        return st;
    }
    apply_rule(geom, &rule, polar_cell_ring(cell), 0, &grid->vis[cell],
               recognised ? POLAR_VIS_SEEN : POLAR_VIS_UNSEEN, &res);
    if (out != NULL) {
        *out = res;
    }
    return EXPLORE_OK;
}

explore_status_t polar_grid_mark_sightline(polar_grid_t *grid, const polar_geometry_t *geom,
                                           const ipose_t *robot_in_landmark, polar_update_result_t *out)
{
    polar_update_result_t res = {0u, 0u, 0u, 0u};
    rule_t rule;
    uint16_t cell;
    const explore_status_t st = robot_cell_prepare(grid, geom, robot_in_landmark, &rule, &cell);
    if (st != EXPLORE_OK) {
        return st;
    }
    /* the robot's cell decides the weight for the whole line: the sight line's lateral
     * uncertainty and the sector's arc both shrink in proportion towards the landmark */
    const uint32_t ring = polar_cell_ring(cell);
    const uint32_t sector = polar_cell_sector(cell);
    int8_t probe = 0;
    polar_update_result_t decided = {0u, 0u, 0u, 0u};
    apply_rule(geom, &rule, ring, 0, &probe, POLAR_VIS_SEEN, &decided);
    const int32_t inc = decided.full != 0u ? POLAR_VIS_SEEN : (decided.half != 0u ? POLAR_VIS_SEEN / 2 : 0);
    for (uint32_t k = 0; k <= ring; ++k) {
        if (inc == 0) {
            ++res.skipped;
            continue;
        }
        add_saturating(&grid->vis[polar_cell_make(k, sector)], inc);
        if (inc == POLAR_VIS_SEEN) {
            ++res.full;
        } else {
            ++res.half;
        }
    }
    if (out != NULL) {
        *out = res;
    }
    return EXPLORE_OK;
}
