/*
 * grid_plan.c — the local planner: Dijkstra through one landmark's polar grid to a set of cells
 * (Taylor & Kriegman 1993, §4.3 and §5). The contract and the cost model are in
 * grid_plan.h; the reasoning is here.
 *
 * Why Dijkstra with a binary heap, and not A*: the goal is a set of cells (an intersection
 * region), often spread over several rings and sectors, so an admissible heuristic is the
 * distance to the nearest of them — as costly to get right in a polar grid as the search it
 * would prune. The grid is small (1024 cells by default); a heap with decrease-key keeps every
 * cell's work at O(log C), and the worst case (every cell settled) is a bounded, known cost,
 * which is what a per-step instruction budget needs. The heap key is (cost, cell): distinct for
 * every cell, so the settling order — and with it the path — depends on the costs alone, not on
 * how the heap happens to arrange equal costs.
 *
 * Memory: besides the 4-byte cost per cell, the heap and its position array, the predecessor of
 * a cell is kept as the 2-bit direction of the move into it (the cell behind is its neighbour the
 * other way), and the near-obstacle test is cached in 2 bits per cell, computed the first time a
 * cell is reached — a search that stops early tests only the cells it touched — on one bit per
 * cell saying it is occupied.
 *
 * Arithmetic: 32-bit only. A base step is at most GRID_PLAN_MAX_STEP_MM = 2^20 and a factor at
 * most 100 + 2·1900 = 3900 percent, so base·factor + 50 < 2^32; path costs are summed with an
 * explicit check against GRID_PLAN_MAX_COST_MM. The divisions are 32-bit by the constant 100
 * (a multiply on x86-64, one UDIV on Cortex-M3): no library helper.
 *
 * Work, measured (callgrind, x86-64 gcc -O3, tests/bench bench_core gridplan): one plan across
 * the default grid with 30 % unknown and 9 % occupied cells, from ring 2 to the far side (910
 * cells settled), takes about 436 000 instructions with the default clearance test; the
 * near-obstacle windows are tested on a bitset of the occupied cells a byte at a time (a window
 * of an inner ring spans dozens of sectors), which is bit for bit the cell-by-cell test.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "explore/config.h"
#include "geom.h"
#include "grid_plan.h"
#include "imath.h"
#include "polar_grid.h"
#include "explore/status.h"

#define RINGS ((uint32_t)EXPLORE_GRID_RINGS)
#define SECTORS ((uint32_t)EXPLORE_GRID_SECTORS)
#define CELLS ((uint32_t)EXPLORE_GRID_CELLS)

/* pos[] of a cell that is not in the heap and not settled (never reached, or not yet). */
#define POS_NONE UINT16_C(0xFFFF)
/* pos[] of a settled cell: its cost is final. */
#define POS_SETTLED UINT16_C(0xFFFE)

/* near[] states (2 bits per cell). */
#define NEAR_UNTESTED 0u
#define NEAR_CLEAR 1u
#define NEAR_OBSTACLE 2u

grid_plan_def_t grid_plan_default_def(void)
{
    grid_plan_def_t d;
    d.unknown_cost_pct = GRID_PLAN_DEFAULT_UNKNOWN_COST_PCT;
    d.clearance_cost_pct = GRID_PLAN_DEFAULT_CLEARANCE_COST_PCT;
    d.clearance_mm = GRID_PLAN_DEFAULT_CLEARANCE_MM;
    return d;
}

/* ---- small helpers ---------------------------------------------------------------------- */

static bool target_has(const uint8_t *target, uint32_t cell)
{
    return imath_bit_test(target, cell);
}

static uint32_t get2(const uint8_t *bits, uint32_t cell)
{
    return ((uint32_t)bits[cell >> 2] >> ((cell & 3u) * 2u)) & 3u;
}

static void set2(uint8_t *bits, uint32_t cell, uint32_t v)
{
    uint32_t shift = (cell & 3u) * 2u;
    uint32_t b = ((uint32_t)bits[cell >> 2] & ~(3u << shift)) | ((v & 3u) << shift);
    bits[cell >> 2] = (uint8_t)b;
}

/* The direction that undoes `dir` (OUT <-> IN, CCW <-> CW). */
static polar_dir_t opposite(uint32_t dir)
{
    return (polar_dir_t)((dir + 2u) & 3u);
}

/* Base (free-space) length of the move out of a cell in ring `ring` in direction `dir`, mm. */
static uint32_t base_step(const grid_plan_scratch_t *s, uint32_t ring, uint32_t dir)
{
    switch (dir) {
    case POLAR_DIR_OUT:
        return s->radial_mm[ring];
    case POLAR_DIR_IN:
        EXPLORE_ASSERT(ring > 0u);
        return s->radial_mm[ring - 1u];
    default:
        return s->arc_mm[ring];
    }
}

/* ---- near-obstacle test ----------------------------------------------------------------- */

/* True when ring j is within the disc of radius r_mm about the mid radius of ring k (grid_plan.h
 * (B)): every comparison doubled so that the mid radius stays an integer. */
static bool ring_reached(const polar_geometry_t *geom, uint32_t k, uint32_t j, int32_t r_mm)
{
    if (j == k) {
        return true;
    }
    int64_t mid2 = (int64_t)geom->edge_mm[k] + geom->edge_mm[k + 1u];
    int64_t gap2 = j > k ? 2 * (int64_t)geom->edge_mm[j] - mid2
                         : mid2 - 2 * (int64_t)geom->edge_mm[j + 1u];
    return gap2 < 2 * (int64_t)r_mm;
}

/* n(k, j): sectors either side of a cell of ring k that the disc of radius r_mm reaches in ring
 * j, at most SECTORS / 2: the largest d with d = 0 or (2d - 1)·a < 2r, a = min of the arcs. */
static uint32_t window_sectors(const grid_plan_scratch_t *s, uint32_t k, uint32_t j, int32_t r_mm)
{
    uint32_t a = s->arc_mm[k] < s->arc_mm[j] ? s->arc_mm[k] : s->arc_mm[j];
    uint32_t q = (2u * (uint32_t)r_mm - 1u) / a; /* r_mm >= 1, a >= 1 */
    uint32_t n = (q + 1u) / 2u;
    return n < SECTORS / 2u ? n : SECTORS / 2u;
}

/* True when a bit of cells base + from .. base + from + count - 1 of `bits` is set (count >= 1,
 * the range within one ring): a byte at a time, with masks at both ends. */
static bool bits_any(const uint8_t *bits, uint32_t base, uint32_t from, uint32_t count)
{
    uint32_t first = base + from;
    const uint32_t end = first + count; /* one past the last */
    while (first < end) {
        const uint32_t byte = first >> 3;
        const uint32_t lo = first & 7u;
        const uint32_t hi = (end - (byte << 3)) < 8u ? (end - (byte << 3)) : 8u; /* bits lo .. hi - 1 */
        const uint32_t mask = ((1u << hi) - 1u) & ~((1u << lo) - 1u);
        if (((uint32_t)bits[byte] & mask) != 0u) {
            return true;
        }
        first = (byte + 1u) << 3;
    }
    return false;
}

/* True when an occupied cell other than `cell` lies in ring `ring` within `n` sectors of
 * `sector` (circular): a test of the scratch's occupied bitset (s->occupied, which the caller
 * has cleared of `cell`), a byte at a time. */
static bool ring_window_occupied(const grid_plan_scratch_t *s, uint32_t ring, uint32_t sector, uint32_t n)
{
    const uint32_t len = 2u * n + 1u < SECTORS ? 2u * n + 1u : SECTORS;
    const uint32_t first = (sector + SECTORS - n) % SECTORS;
    const uint32_t base = ring * SECTORS;
    if (first + len <= SECTORS) {
        return bits_any(s->occupied, base, first, len);
    }
    return bits_any(s->occupied, base, first, SECTORS - first) ||
           bits_any(s->occupied, base, 0u, first + len - SECTORS);
}

/* The near-obstacle test of grid_plan.h for `cell`, with clearance r_mm > 0. The rings the disc
 * reaches form one run around the cell's ring (gaps grow monotonically away from it), so the scan
 * stops at the first ring not reached on each side; 4-neighbours in rings k ± 1 count always. */
static bool near_obstacle_other(const grid_plan_scratch_t *s, const polar_geometry_t *geom, uint32_t cell,
                                int32_t r_mm)
{
    uint32_t k = polar_cell_ring((uint16_t)cell);
    uint32_t sec = polar_cell_sector((uint16_t)cell);
    /* Own ring: at least the two sector neighbours (A). */
    uint32_t n = window_sectors(s, k, k, r_mm);
    if (ring_window_occupied(s, k, sec, n > 0u ? n : 1u)) {
        return true;
    }
    /* Inward rings, then outward rings. */
    for (uint32_t side = 0u; side < 2u; ++side) {
        for (uint32_t step = 1u; step < RINGS; ++step) {
            uint32_t j;
            if (side == 0u) {
                if (step > k) {
                    break;
                }
                j = k - step;
            } else {
                j = k + step;
                if (j >= RINGS) {
                    break;
                }
            }
            if (!ring_reached(geom, k, j, r_mm)) {
                if (step == 1u && imath_bit_test(s->occupied, polar_cell_make(j, sec))) {
                    return true; /* (A): the radial neighbour */
                }
                break;
            }
            if (ring_window_occupied(s, j, sec, window_sectors(s, k, j, r_mm))) {
                return true;
            }
        }
    }
    return false;
}

static bool near_obstacle(grid_plan_scratch_t *s, const polar_geometry_t *geom, uint32_t cell, int32_t r_mm)
{
    /* the cell itself never counts: out of the bitset while it is tested */
    const bool own = imath_bit_test(s->occupied, cell);
    imath_bit_clear(s->occupied, cell);
    const bool near = near_obstacle_other(s, geom, cell, r_mm);
    if (own) {
        imath_bit_set(s->occupied, cell);
    }
    return near;
}

/* ---- the heap --------------------------------------------------------------------------- */

/* True when cell a comes before cell b: smaller cost, then smaller index. */
static bool key_before(const grid_plan_scratch_t *s, uint32_t a, uint32_t b)
{
    /* cppcheck-suppress arrayIndexThenCheck ; a < b orders two valid cells, it is no bound check */
    return s->dist[a] < s->dist[b] || (s->dist[a] == s->dist[b] && a < b);
}

static void heap_place(grid_plan_scratch_t *s, uint32_t i, uint32_t cell)
{
    s->heap[i] = (uint16_t)cell;
    s->pos[cell] = (uint16_t)i;
}

/* Move the cell at heap index i up while it comes before its parent (at most log2 C levels). */
static void sift_up(grid_plan_scratch_t *s, uint32_t i)
{
    uint32_t cell = s->heap[i];
    while (i > 0u) {
        uint32_t parent = (i - 1u) / 2u;
        uint32_t pc = s->heap[parent];
        if (!key_before(s, cell, pc)) {
            break;
        }
        heap_place(s, i, pc);
        i = parent;
    }
    heap_place(s, i, cell);
}

/* Move the cell at heap index i down while a child comes before it (at most log2 C levels). */
static void sift_down(grid_plan_scratch_t *s, uint32_t i)
{
    uint32_t n = s->heap_count;
    uint32_t cell = s->heap[i];
    for (;;) {
        uint32_t child = 2u * i + 1u;
        if (child >= n) {
            break;
        }
        if (child + 1u < n && key_before(s, s->heap[child + 1u], s->heap[child])) {
            child += 1u;
        }
        uint32_t cc = s->heap[child];
        if (!key_before(s, cc, cell)) {
            break;
        }
        heap_place(s, i, cc);
        i = child;
    }
    heap_place(s, i, cell);
}

static void heap_push(grid_plan_scratch_t *s, uint32_t cell)
{
    EXPLORE_ASSERT(s->heap_count < CELLS);
    uint32_t i = s->heap_count;
    s->heap_count = (uint16_t)(i + 1u);
    heap_place(s, i, cell);
    sift_up(s, i);
}

static uint32_t heap_pop(grid_plan_scratch_t *s)
{
    EXPLORE_ASSERT(s->heap_count > 0u);
    uint32_t top = s->heap[0];
    uint32_t n = (uint32_t)s->heap_count - 1u;
    s->heap_count = (uint16_t)n;
    if (n > 0u) {
        heap_place(s, 0u, s->heap[n]);
        sift_down(s, 0u);
    }
    s->pos[top] = POS_SETTLED;
    return top;
}

/* ---- the search ------------------------------------------------------------------------- */

static bool def_ok(const grid_plan_def_t *def)
{
    return def->unknown_cost_pct >= GRID_PLAN_MIN_COST_PCT &&
           def->unknown_cost_pct <= GRID_PLAN_MAX_COST_PCT &&
           def->clearance_cost_pct >= GRID_PLAN_MIN_COST_PCT &&
           def->clearance_cost_pct <= GRID_PLAN_MAX_COST_PCT && def->clearance_mm >= 0 &&
           def->clearance_mm <= POLAR_MAX_OUTER_RADIUS_MM;
}

static bool step_ok(int32_t v)
{
    return v >= 1 && (uint32_t)v <= GRID_PLAN_MAX_STEP_MM;
}

/* The free step between the mid radii of rings k and k + 1, rounded to nearest, mm; 0 when a
 * width is outside [1, GRID_PLAN_MAX_STEP_MM]. */
static uint32_t radial_step(const polar_geometry_t *geom, uint32_t k)
{
    int32_t w0 = polar_ring_width_mm(geom, k);
    int32_t w1 = polar_ring_width_mm(geom, k + 1u);
    if (!step_ok(w0) || !step_ok(w1)) {
        return 0u;
    }
    return ((uint32_t)w0 + (uint32_t)w1 + 1u) / 2u; /* both <= 2^20: no overflow, <= 2^20 */
}

/* True when every free step of `geom` lies in [1, GRID_PLAN_MAX_STEP_MM]; then (only then) the
 * steps are copied into s->radial_mm / s->arc_mm. */
static bool load_steps(grid_plan_scratch_t *s, const polar_geometry_t *geom)
{
    for (uint32_t k = 0u; k < RINGS; ++k) {
        if (!step_ok(polar_ring_arc_mm(geom, k)) || !step_ok(polar_ring_width_mm(geom, k)) ||
            (k + 1u < RINGS && radial_step(geom, k) == 0u)) {
            return false;
        }
    }
    for (uint32_t k = 0u; k < RINGS; ++k) {
        s->arc_mm[k] = (uint32_t)polar_ring_arc_mm(geom, k);
        s->radial_mm[k] = k + 1u < RINGS ? radial_step(geom, k) : 0u;
    }
    return true;
}

static bool target_empty(const uint8_t *target)
{
    uint8_t any = 0u;
    for (uint32_t b = 0u; b < (uint32_t)GRID_PLAN_CELL_BYTES; ++b) {
        any = (uint8_t)(any | target[b]);
    }
    return any == 0u;
}

/* The factor of entering `cell` (percent), or 0 when it may not be entered (occupied). */
static uint32_t entry_factor(grid_plan_scratch_t *s, const grid_plan_def_t *def,
                             const polar_geometry_t *geom, const polar_grid_t *grid, uint32_t cell)
{
    /* polar_grid_is_occupied and polar_grid_is_free, read in place (cell is in range) */
    const int32_t occ = grid->occ[cell]; /* NOLINT(bugprone-signed-char-misuse): a log-odds number */
    if (occ >= POLAR_OCCUPIED_MIN) {
        return 0u;
    }
    uint32_t f = 100u;
    if (occ > POLAR_FREE_MAX) {
        f += (uint32_t)def->unknown_cost_pct - 100u;
    }
    if (def->clearance_mm > 0) {
        uint32_t st = get2(s->near, cell);
        if (st == NEAR_UNTESTED) {
            st = near_obstacle(s, geom, cell, def->clearance_mm) ? NEAR_OBSTACLE : NEAR_CLEAR;
            set2(s->near, cell, st);
        }
        if (st == NEAR_OBSTACLE) {
            f += (uint32_t)def->clearance_cost_pct - 100u;
        }
    }
    return f;
}

/* Relax the four moves out of settled cell u. */
static void relax(grid_plan_scratch_t *s, const grid_plan_def_t *def, const polar_geometry_t *geom,
                  const polar_grid_t *grid, uint32_t u)
{
    uint32_t ring = polar_cell_ring((uint16_t)u);
    uint32_t du = s->dist[u];
    for (uint32_t dir = 0u; dir < 4u; ++dir) {
        uint16_t v16;
        if (!polar_cell_neighbor((uint16_t)u, (polar_dir_t)dir, &v16)) {
            continue;
        }
        uint32_t v = v16;
        if (s->pos[v] == POS_SETTLED) {
            continue;
        }
        uint32_t f = entry_factor(s, def, geom, grid, v);
        if (f == 0u) {
            continue;
        }
        uint32_t w = (base_step(s, ring, dir) * f + 50u) / 100u;
        if (w > GRID_PLAN_MAX_COST_MM - du) {
            continue; /* too costly to count: unreachable this way */
        }
        uint32_t d = du + w;
        if (d >= s->dist[v]) {
            continue;
        }
        s->dist[v] = d;
        set2(s->prev_dir, v, dir);
        if (s->pos[v] == POS_NONE) {
            heap_push(s, v);
        } else {
            sift_up(s, s->pos[v]);
        }
    }
}

/* The cell before `cell` on its best path (its predecessor). */
static uint32_t predecessor(const grid_plan_scratch_t *s, uint32_t cell)
{
    uint16_t p = POLAR_NO_CELL;
    bool ok = polar_cell_neighbor((uint16_t)cell, opposite(get2(s->prev_dir, cell)), &p);
    EXPLORE_ASSERT(ok);
    (void)ok;
    return p;
}

/* Write the path from `start` to the settled `goal` into *out. */
static explore_status_t extract(const grid_plan_scratch_t *s, const polar_geometry_t *geom,
                                uint32_t start, uint32_t goal, grid_plan_path_t *out)
{
    /* Pass 1: the number of cells and the free-space length (at most CELLS - 1 steps back). */
    uint32_t cells = 1u;
    uint32_t length = 0u;
    uint32_t c = goal;
    for (uint32_t i = 0u; i < CELLS && c != start; ++i) {
        uint32_t dir = get2(s->prev_dir, c);
        uint32_t p = predecessor(s, c);
        uint32_t b = base_step(s, polar_cell_ring((uint16_t)p), dir);
        length = b > UINT32_MAX - length ? UINT32_MAX : length + b;
        c = p;
        cells += 1u;
    }
    EXPLORE_ASSERT(c == start);

    /* Pass 2: the first min(cells, MAX_WAYPOINTS) cells, walking back from the goal and
     * skipping the cells beyond the prefix. */
    uint32_t max = (uint32_t)EXPLORE_MAX_WAYPOINTS;
    uint32_t count = cells < max ? cells : max;
    c = goal;
    for (uint32_t i = cells; i > count; --i) {
        c = predecessor(s, c);
    }
    for (uint32_t i = count; i > 0u; --i) {
        out->cells[i - 1u] = (uint16_t)c;
        explore_status_t st = polar_cell_center(geom, (uint16_t)c, &out->points[i - 1u]);
        EXPLORE_ASSERT(st == EXPLORE_OK);
        (void)st;
        if (i > 1u) {
            c = predecessor(s, c);
        }
    }
    EXPLORE_ASSERT(c == start);
    out->cost_mm = s->dist[goal];
    out->length_mm = length;
    out->count = (uint16_t)count;
    out->path_cells = (uint16_t)cells;
    return cells > max ? EXPLORE_ERR_FULL : EXPLORE_OK;
}

explore_status_t grid_plan_shortest(grid_plan_scratch_t *scratch, const grid_plan_def_t *def,
                                    const polar_geometry_t *geom, const polar_grid_t *grid,
                                    uint16_t start, const uint8_t *target, uint32_t max_settled,
                                    grid_plan_path_t *out)
{
    if (scratch == NULL || def == NULL || geom == NULL || grid == NULL || target == NULL ||
        out == NULL || (uint32_t)start >= CELLS || !def_ok(def)) {
        return EXPLORE_ERR_ARG;
    }
    grid_plan_scratch_t *s = scratch;
    if (!load_steps(s, geom)) {
        return EXPLORE_ERR_ARG;
    }
    s->settled = 0u;
    if (target_empty(target)) {
        return EXPLORE_ERR_EMPTY;
    }

    memset(s->dist, 0xFF, sizeof s->dist);  /* GRID_PLAN_UNREACHED */
    memset(s->pos, 0xFF, sizeof s->pos);    /* POS_NONE */
    memset(s->near, 0, sizeof s->near);     /* NEAR_UNTESTED */
    if (def->clearance_mm > 0) {
        /* the occupied cells as a bitset, for the near-obstacle windows */
        memset(s->occupied, 0, sizeof s->occupied);
        for (uint32_t c = 0u; c < CELLS; ++c) {
            if (grid->occ[c] >= POLAR_OCCUPIED_MIN) {
                imath_bit_set(s->occupied, c);
            }
        }
    }
    s->heap_count = 0u;
    s->dist[start] = 0u;
    heap_push(s, start);

    uint32_t budget = max_settled == 0u || max_settled > CELLS ? CELLS : max_settled;
    /* Each round settles one cell, and a cell is pushed at most once: at most CELLS rounds. */
    for (uint32_t round = 0u; round < CELLS && s->heap_count > 0u; ++round) {
        uint32_t u = heap_pop(s);
        s->settled = round + 1u;
        if (target_has(target, u)) {
            return extract(s, geom, start, u, out);
        }
        relax(s, def, geom, grid, u);
        if (s->settled >= budget && s->heap_count > 0u) {
            return EXPLORE_ERR_OVERFLOW; /* cells are left to search, but the budget is spent */
        }
    }
    return EXPLORE_ERR_EMPTY;
}

/* |a - b| for any two int32_t, exact. */
static uint64_t abs_diff(int32_t a, int32_t b)
{
    int64_t d = (int64_t)a - b;
    return (uint64_t)(d < 0 ? -d : d);
}

explore_status_t grid_plan_next_waypoint(const grid_plan_path_t *path, uint16_t current,
                                         geom_point_t robot, uint32_t reach_mm, uint16_t *next)
{
    if (path == NULL || next == NULL || path->count == 0u ||
        path->count > (uint16_t)EXPLORE_MAX_WAYPOINTS) {
        return EXPLORE_ERR_ARG;
    }
    uint64_t reach2 = (uint64_t)reach_mm * reach_mm;
    uint32_t i = current;
    for (; i < path->count; ++i) {
        uint64_t ax = abs_diff(robot.x_mm, path->points[i].x_mm);
        uint64_t ay = abs_diff(robot.y_mm, path->points[i].y_mm);
        /* ax, ay < 2^32, so each square fits 64 bits; their sum may not: compare in two steps. */
        uint64_t x2 = ax * ax;
        uint64_t y2 = ay * ay;
        if (x2 > reach2 || y2 > reach2 - x2) {
            break;
        }
    }
    *next = (uint16_t)(i < path->count ? i : path->count);
    return EXPLORE_OK;
}
