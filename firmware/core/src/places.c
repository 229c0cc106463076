/*
 * places.c — places as connected free-and-visible components of a landmark's polar grid, in a
 * fixed pool shared by all landmarks (Taylor & Kriegman 1993, §4.1 and Figure 4).
 *
 * The flood fill is a depth-first search that keeps its whole state in one byte per cell
 * (places_t.walk): visited, "root of this search", the direction back to the parent and the next
 * neighbour to try. Going back is a step to the parent, so there is no stack and no recursion:
 * the scratch is exactly EXPLORE_GRID_CELLS bytes however the region winds, where an explicit
 * stack of cell indices would need two bytes per cell. Each cell of a component takes five steps
 * (four neighbour tries and one step back), hence PLACES_RECOMPUTE_BUDGET.
 *
 * Ranking: cells are scanned in index order and every component is seeded at its smallest cell,
 * so components arrive in seed order; a later component displaces a kept one only when strictly
 * larger. The kept set is thus "the largest, ties to the smaller seed", whatever the pool's
 * state, and the cells of a component are written straight into a pool slot only once it is
 * known to be kept (from the comp scratch bitset, of which only the bytes touched are cleared).
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "explore/config.h"
#include "geom.h"
#include "imath.h"
#include "interval.h"
#include "places.h"
#include "polar_grid.h"
#include "explore/status.h"
#include "trig.h"

#define CELLS ((uint32_t)EXPLORE_GRID_CELLS)
#define POOL ((uint32_t)EXPLORE_MAX_PLACES)
#define CAP ((uint32_t)EXPLORE_MAX_PLACES_PER_LANDMARK)

/* Flood-fill state of one cell (places_t.walk). */
#define WALK_VISITED 0x80u
#define WALK_ROOT 0x40u
#define WALK_PARENT_SHIFT 4u     /* bits 4-5: polar_dir_t from the cell back to its parent */
#define WALK_PARENT_MASK 0x30u
#define WALK_NEXT_MASK 0x07u     /* bits 0-2: next neighbour direction to try, 0..4 */

static void slot_release(place_t *p)
{
    p->landmark = PLACES_NO_LANDMARK;
    p->generation = (uint8_t)(p->generation + 1u);
    p->cell_count = 0u;
    p->centroid.x_mm = 0;
    p->centroid.y_mm = 0;
    memset(p->cells, 0, sizeof p->cells);
}

explore_status_t places_init(places_t *places)
{
    if (places == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(places, 0, sizeof *places);
    for (uint32_t i = 0u; i < POOL; ++i) {
        places->place[i].landmark = PLACES_NO_LANDMARK;
    }
    return EXPLORE_OK;
}

explore_status_t places_clear_landmark(places_t *places, uint8_t landmark_slot)
{
    if (places == NULL || landmark_slot >= EXPLORE_MAX_LANDMARKS) {
        return EXPLORE_ERR_ARG;
    }
    for (uint32_t i = 0u; i < POOL; ++i) {
        if (places->place[i].landmark == landmark_slot) {
            slot_release(&places->place[i]);
        }
    }
    return EXPLORE_OK;
}

uint32_t places_used(const places_t *places)
{
    uint32_t n = 0u;
    for (uint32_t i = 0u; places != NULL && i < POOL; ++i) {
        n += places->place[i].landmark != PLACES_NO_LANDMARK ? 1u : 0u;
    }
    return n;
}

uint32_t places_count(const places_t *places, uint8_t landmark_slot)
{
    uint32_t n = 0u;
    for (uint32_t i = 0u; places != NULL && landmark_slot != PLACES_NO_LANDMARK && i < POOL; ++i) {
        n += places->place[i].landmark == landmark_slot ? 1u : 0u;
    }
    return n;
}

static place_handle_t handle_of(const places_t *places, uint32_t i)
{
    place_handle_t h;
    h.index = (uint8_t)i;
    h.generation = places->place[i].generation;
    return h;
}

explore_status_t places_list(const places_t *places, uint8_t landmark_slot, place_handle_t *out,
                             uint32_t max, uint32_t *count)
{
    if (places == NULL || count == NULL || (out == NULL && max > 0u)) {
        return EXPLORE_ERR_ARG;
    }
    uint32_t n = 0u;
    explore_status_t st = EXPLORE_OK;
    for (uint32_t i = 0u; i < POOL; ++i) {
        if (places->place[i].landmark != landmark_slot || landmark_slot == PLACES_NO_LANDMARK) {
            continue;
        }
        if (n < max) {
            out[n++] = handle_of(places, i);
        } else {
            st = EXPLORE_ERR_FULL;
        }
    }
    *count = n;
    return st;
}

bool place_has_cell(const place_t *place, uint16_t cell)
{
    return place != NULL && cell < CELLS && imath_bit_test(place->cells, cell);
}

explore_status_t places_find_cell(const places_t *places, uint8_t landmark_slot, uint16_t cell,
                                  place_handle_t *out)
{
    if (places == NULL || out == NULL || landmark_slot >= EXPLORE_MAX_LANDMARKS || cell >= CELLS) {
        return EXPLORE_ERR_ARG;
    }
    for (uint32_t i = 0u; i < POOL; ++i) {
        const place_t *p = &places->place[i];
        if (p->landmark == landmark_slot && imath_bit_test(p->cells, cell)) {
            *out = handle_of(places, i);
            return EXPLORE_OK;
        }
    }
    return EXPLORE_ERR_EMPTY;
}

explore_status_t places_lookup(const places_t *places, place_handle_t handle, const place_t **out)
{
    if (places == NULL || out == NULL || handle.index >= POOL) {
        return EXPLORE_ERR_ARG;
    }
    const place_t *p = &places->place[handle.index];
    if (p->landmark == PLACES_NO_LANDMARK || p->generation != handle.generation) {
        return EXPLORE_ERR_STALE;
    }
    *out = p;
    return EXPLORE_OK;
}

/* ---- recompute -------------------------------------------------------------------------- */

static bool in_place(const polar_grid_t *grid, uint32_t cell)
{
    return grid->occ[cell] <= POLAR_FREE_MAX && grid->vis[cell] >= POLAR_VISIBLE_MIN;
}

/* The component being filled: its cells are in places->comp, bytes lo..hi touched. */
typedef struct fill {
    uint32_t size;
    uint32_t byte_lo;
    uint32_t byte_hi;
} fill_t;

/* Depth-first flood fill of the component of `seed` into places->comp. `steps` counts the
 * search steps against the budget. Returns the component's size. */
static uint32_t flood(places_t *places, const polar_grid_t *grid, uint32_t seed, uint32_t *steps,
                      fill_t *f)
{
    uint8_t *walk = places->walk;
    f->size = 1u;
    f->byte_lo = seed >> 3;
    f->byte_hi = seed >> 3;
    imath_bit_set(places->comp, seed);
    walk[seed] = (uint8_t)(WALK_VISITED | WALK_ROOT);
    uint32_t cur = seed;
    while (*steps < (uint32_t)PLACES_RECOMPUTE_BUDGET) {
        ++*steps;
        uint32_t st = walk[cur];
        uint32_t next = st & WALK_NEXT_MASK;
        if (next < 4u) {
            walk[cur] = (uint8_t)((st & ~WALK_NEXT_MASK) | (next + 1u));
            uint16_t nb;
            if (polar_cell_neighbor((uint16_t)cur, (polar_dir_t)next, &nb) &&
                (walk[nb] & WALK_VISITED) == 0u && in_place(grid, nb)) {
                /* Enter nb; the way back is the opposite direction ((next + 2) mod 4). */
                walk[nb] = (uint8_t)(WALK_VISITED | (((next + 2u) & 3u) << WALK_PARENT_SHIFT));
                imath_bit_set(places->comp, nb);
                uint32_t b = (uint32_t)nb >> 3;
                f->byte_lo = b < f->byte_lo ? b : f->byte_lo;
                f->byte_hi = b > f->byte_hi ? b : f->byte_hi;
                ++f->size;
                cur = nb;
            }
            continue;
        }
        if ((st & WALK_ROOT) != 0u) {
            return f->size;
        }
        uint16_t parent;
        bool ok = polar_cell_neighbor((uint16_t)cur,
                                      (polar_dir_t)((st & WALK_PARENT_MASK) >> WALK_PARENT_SHIFT),
                                      &parent);
        EXPLORE_ASSERT(ok);
        if (!ok) {
            return f->size;
        }
        cur = parent;
    }
    /* Unreachable: five steps per cell fit the budget (places.h). */
    EXPLORE_ASSERT(false);
    return f->size;
}

/* A component that made the cut, by pool slot. */
typedef struct kept {
    uint8_t slot;
    uint16_t size;
    uint16_t seed;
} kept_t;

static bool slot_alloc(places_t *places, uint32_t *slot)
{
    for (uint32_t i = 0u; i < POOL; ++i) {
        if (places->place[i].landmark == PLACES_NO_LANDMARK) {
            *slot = i;
            return true;
        }
    }
    return false;
}

/* Write the component in places->comp into slot `slot` for landmark `landmark`. */
static void slot_fill(places_t *places, uint32_t slot, uint8_t landmark, uint32_t size)
{
    place_t *p = &places->place[slot];
    p->landmark = landmark;
    p->generation = (uint8_t)(p->generation + 1u);
    p->cell_count = (uint16_t)size;
    memcpy(p->cells, places->comp, sizeof p->cells);
}

/* Centroid of a filled slot: the mean of its cells' centres (mid radius, mid bearing), rounded
 * once to the nearest mm (half up). Sector by sector: A_s = Σ over the place's cells of sector s
 * of 2·mid radius = edge_k + edge_(k+1), then Σ_s A_s·(cos, sin)(mid bearing of s) in mm·Q15,
 * exact in int64_t (A_s < 2^27, so each term < 2^42 and the sum < 2^50); one trig pair per
 * sector instead of one per cell. */
static void slot_centroid(place_t *p, const polar_geometry_t *geom)
{
    int64_t sx = 0;
    int64_t sy = 0;
    int64_t n = 0;
    for (uint32_t s = 0u; s < (uint32_t)EXPLORE_GRID_SECTORS; ++s) {
        int64_t a = 0;
        for (uint32_t k = 0u; k < (uint32_t)EXPLORE_GRID_RINGS; ++k) {
            if (imath_bit_test(p->cells, polar_cell_make(k, s))) {
                a += (int64_t)geom->edge_mm[k] + geom->edge_mm[k + 1u];
                ++n;
            }
        }
        if (a != 0) {
            int32_t b = (int32_t)(s * (uint32_t)POLAR_SECTOR_BAM) + POLAR_SECTOR_BAM / 2;
            sx += a * trig_cos(b);
            sy += a * trig_sin(b);
        }
    }
    EXPLORE_ASSERT(n == (int64_t)p->cell_count);
    if (n > 0) {
        /* mean = Σ / (2·2^15·n); rounded: floor((Σ + 2^15·n) / 2^16·n). */
        int64_t den = n << 16;
        p->centroid.x_mm = (int32_t)interval_div_floor(sx + (n << 15), den);
        p->centroid.y_mm = (int32_t)interval_div_floor(sy + (n << 15), den);
    }
}

explore_status_t places_recompute(places_t *places, uint8_t landmark_slot, const polar_grid_t *grid,
                                  const polar_geometry_t *geom)
{
    if (places == NULL || grid == NULL || geom == NULL || landmark_slot >= EXPLORE_MAX_LANDMARKS) {
        return EXPLORE_ERR_ARG;
    }
    (void)places_clear_landmark(places, landmark_slot);
    memset(places->walk, 0, sizeof places->walk);
    memset(places->comp, 0, sizeof places->comp);

    kept_t kept[EXPLORE_MAX_PLACES_PER_LANDMARK];
    uint32_t nkept = 0u;
    uint32_t ncomp = 0u;
    uint32_t steps = 0u;
    for (uint32_t seed = 0u; seed < CELLS; ++seed) {
        if ((places->walk[seed] & WALK_VISITED) != 0u || !in_place(grid, seed)) {
            continue;
        }
        fill_t f;
        uint32_t size = flood(places, grid, seed, &steps, &f);
        ++ncomp;

        /* Keep it in a new slot, or in place of the worst kept one (when the cap or the pool
         * allows no more), or drop it. */
        uint32_t slot = 0u;
        if (nkept < CAP && slot_alloc(places, &slot)) {
            slot_fill(places, slot, landmark_slot, size);
            kept[nkept].slot = (uint8_t)slot;
            kept[nkept].size = (uint16_t)size;
            kept[nkept].seed = (uint16_t)seed;
            ++nkept;
        } else if (nkept > 0u) {
            uint32_t worst = 0u;
            for (uint32_t i = 1u; i < nkept; ++i) {
                /* worst = smallest, ties to the larger (later) seed */
                if (kept[i].size < kept[worst].size ||
                    (kept[i].size == kept[worst].size && kept[i].seed > kept[worst].seed)) {
                    worst = i;
                }
            }
            if (size > kept[worst].size) {
                slot_fill(places, kept[worst].slot, landmark_slot, size);
                kept[worst].size = (uint16_t)size;
                kept[worst].seed = (uint16_t)seed;
            }
        }
        memset(&places->comp[f.byte_lo], 0, f.byte_hi - f.byte_lo + 1u);
    }
    /* Of ncomp components the cap admits min(ncomp, CAP); the pool held nkept of those. */
    uint32_t admitted = ncomp < CAP ? ncomp : CAP;
    places->dropped_over_cap += ncomp - admitted;
    places->dropped_pool_full += admitted - nkept;
    for (uint32_t i = 0u; i < nkept; ++i) {
        slot_centroid(&places->place[kept[i].slot], geom);
    }
    return nkept < admitted ? EXPLORE_ERR_FULL : EXPLORE_OK;
}
