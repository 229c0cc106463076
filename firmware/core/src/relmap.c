/*
 * relmap.c — the relational map between landmark frames (Taylor & Kriegman 1993, §4.2).
 *
 * The paper keeps, for every pair of landmarks seen together, bounding intervals on the transform
 * (t_x, t_y, θ) between their frames. Because every measurement box holds the truth (interval.h is
 * sound), the truth lies in the intersection of all of them: fusion is intersection, and it can
 * only shrink the box. An empty intersection therefore proves that some bound was broken; the
 * map reports it and restarts the pair from the latest measurement (the rule is in relmap.h).
 *
 * Layout: one array of relations sorted by (slot_lo, slot_hi), searched by bisection, so a lookup
 * costs at most ceil(log2(EXPLORE_MAX_RELATIONS + 1)) probes and needs no index table; a new pair
 * is inserted in order with one memmove (new pairs are rare: at most EXPLORE_MAX_RELATIONS ever).
 * Storing lo←hi only, and measuring it as R_lo ⊕ R_hi⁻¹ directly in that orientation, avoids
 * inverting a box on every update (each inversion widens it by the rotation's lever arm).
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "relmap.h"

/* Link cost of "not reached" in the chain search; real costs saturate one below. */
#define COST_NONE UINT32_MAX

/* π/32768 (radians per BAM) as a fraction of 2^28: π·8192 = 25735.93, rounded up. */
#define RAD_PER_BAM_Q28 UINT64_C(25736)

/* Predecessor mark of the chain search: the best chain to this slot did not change in this layer. */
#define PRED_KEEP UINT8_C(0xFF)

/* Bisection probes: 2^16 > EXPLORE_MAX_RELATIONS, so 17 rounds always finish. */
#define SEARCH_ROUNDS 17

/* A slot within the configured range; taken as uint32_t so the check stays meaningful (and free
 * of -Wtype-limits warnings) for every EXPLORE_MAX_LANDMARKS. */
static bool slot_ok(uint32_t slot)
{
    return slot < (uint32_t)EXPLORE_MAX_LANDMARKS;
}

static uint32_t sat_inc32(uint32_t v)
{
    return v == UINT32_MAX ? v : v + 1u;
}

static uint16_t sat_inc16(uint16_t v)
{
    return v == UINT16_MAX ? v : (uint16_t)(v + 1u);
}

static bool pose_ok(const ipose_t *p)
{
    return interval_is_valid(p->x) && interval_is_valid(p->y) && interval_is_valid(p->theta);
}

static uint32_t pair_key(uint32_t lo, uint32_t hi)
{
    return (lo << 8) | hi;
}

/* Position of the pair (lo, hi) in the sorted array: its index when present (*found), otherwise
 * the index where it would be inserted. */
static uint16_t locate(const relmap_t *map, uint8_t lo, uint8_t hi, bool *found)
{
    uint32_t key = pair_key(lo, hi);
    uint32_t first = 0u;
    uint32_t last = map->count; /* search [first, last) */
    for (int round = 0; round < SEARCH_ROUNDS && first < last; ++round) {
        uint32_t mid = first + (last - first) / 2u;
        uint32_t k = pair_key(map->rel[mid].slot_lo, map->rel[mid].slot_hi);
        if (k < key) {
            first = mid + 1u;
        } else {
            last = mid;
        }
    }
    EXPLORE_ASSERT(first == last);
    *found = first < map->count &&
             pair_key(map->rel[first].slot_lo, map->rel[first].slot_hi) == key;
    return (uint16_t)first;
}

static const relmap_relation_t *lookup(const relmap_t *map, uint8_t a, uint8_t b)
{
    uint8_t lo = a < b ? a : b;
    uint8_t hi = a < b ? b : a;
    bool found = false;
    uint16_t at = locate(map, lo, hi, &found);
    return found ? &map->rel[at] : NULL;
}

explore_status_t relmap_init(relmap_t *map)
{
    if (map == NULL) {
        return EXPLORE_ERR_ARG;
    }
    memset(map, 0, sizeof *map);
    return EXPLORE_OK;
}

explore_status_t relmap_robot_in_landmark(int32_t range_mm, int32_t range_bound_mm,
                                          int32_t bearing_bam, uint32_t bearing_bound_bam,
                                          int32_t heading_bam, uint32_t heading_bound_bam,
                                          ipose_t *out)
{
    if (out == NULL) {
        return EXPLORE_ERR_ARG;
    }
    if (range_mm < 0 || range_bound_mm < 0 ||
        (int64_t)range_mm + (int64_t)range_bound_mm > (int64_t)RELMAP_MAX_RANGE_MM) {
        return EXPLORE_ERR_BAD_INPUT;
    }
    /* A distance is never negative, so the lower end can be clipped at 0 without losing the
     * truth; that keeps a close-range box from spilling to the far side of the landmark. */
    int32_t r_lo = range_mm > range_bound_mm ? range_mm - range_bound_mm : 0;
    interval_t range = interval_make(r_lo, range_mm + range_bound_mm);
    interval_t bearing = interval_angle_around(bearing_bam, bearing_bound_bam);
    ivec2_t p = ivec2_from_polar(range, bearing);
    *out = ipose_make(p.x, p.y, interval_angle_around(heading_bam, heading_bound_bam));
    return EXPLORE_OK;
}

/* Fuse the measurement lo←hi `meas` into the pair's relation, or start it (relmap_observe_pair's
 * results and counts). */
static explore_status_t fuse(relmap_t *map, uint8_t lo, uint8_t hi, const ipose_t *meas)
{
    bool found = false;
    uint16_t at = locate(map, lo, hi, &found);
    if (!found) {
        if (map->count >= (uint16_t)EXPLORE_MAX_RELATIONS) {
            map->counters.full = sat_inc32(map->counters.full);
            return EXPLORE_ERR_FULL;
        }
        EXPLORE_ASSERT(at <= map->count);
        memmove(&map->rel[at + 1u], &map->rel[at],
                (size_t)(map->count - at) * sizeof map->rel[0]);
        relmap_relation_t *nr = &map->rel[at];
        memset(nr, 0, sizeof *nr);
        nr->pose = *meas;
        nr->fused = 1u;
        nr->slot_lo = lo;
        nr->slot_hi = hi;
        map->count = (uint16_t)(map->count + 1u);
        map->counters.measurements = sat_inc32(map->counters.measurements);
        return EXPLORE_OK;
    }

    relmap_relation_t *r = &map->rel[at];
    map->counters.measurements = sat_inc32(map->counters.measurements);
    ipose_t both;
    if (ipose_intersect(&both, r->pose, *meas) == EXPLORE_OK) {
        r->pose = both;
        r->fused = sat_inc32(r->fused);
        map->counters.fused = sat_inc32(map->counters.fused);
        return EXPLORE_OK;
    }
    /* Inconsistent: record both boxes, then restart the pair from the measurement. */
    map->counters.inconsistencies = sat_inc32(map->counters.inconsistencies);
    map->last_inconsistency.previous = r->pose;
    map->last_inconsistency.measured = *meas;
    map->last_inconsistency.serial = map->counters.inconsistencies;
    map->last_inconsistency.slot_lo = lo;
    map->last_inconsistency.slot_hi = hi;
    r->pose = *meas;
    r->fused = 1u;
    r->inconsistencies = sat_inc16(r->inconsistencies);
    return EXPLORE_ERR_EMPTY;
}

explore_status_t relmap_observe_pair(relmap_t *map, uint8_t slot_i, const ipose_t *robot_in_i,
                                     uint8_t slot_j, const ipose_t *robot_in_j)
{
    if (map == NULL || robot_in_i == NULL || robot_in_j == NULL || !slot_ok(slot_i) ||
        !slot_ok(slot_j) || slot_i == slot_j) {
        return EXPLORE_ERR_ARG;
    }
    if (!pose_ok(robot_in_i) || !pose_ok(robot_in_j)) {
        map->counters.rejected = sat_inc32(map->counters.rejected);
        return EXPLORE_ERR_BAD_INPUT;
    }
    bool i_is_lo = slot_i < slot_j;
    uint8_t lo = i_is_lo ? slot_i : slot_j;
    uint8_t hi = i_is_lo ? slot_j : slot_i;
    const ipose_t *robot_in_lo = i_is_lo ? robot_in_i : robot_in_j;
    const ipose_t *robot_in_hi = i_is_lo ? robot_in_j : robot_in_i;
    /* lo←hi = lo←robot ⊕ robot←hi, measured in the stored orientation. */
    ipose_t meas = ipose_compose(*robot_in_lo, ipose_invert(*robot_in_hi));
    return fuse(map, lo, hi, &meas);
}

uint32_t relmap_observe_frame(relmap_t *map, const uint8_t *slots, const ipose_t *robot_in, uint32_t n)
{
    if (map == NULL || slots == NULL || robot_in == NULL || n > (uint32_t)EXPLORE_MAX_OBSERVATIONS) {
        return 0u;
    }
    /* each sighting's inverse and the sine and cosine of its heading, once for all its pairs:
     * the pair's measurement is then relmap_observe_pair's, bit for bit (ipose_compose turns the
     * inverse by lo's heading; ivec2_rotate_cs with its sine and cosine is that rotation) */
    ipose_t inverse[EXPLORE_MAX_OBSERVATIONS];
    interval_t c[EXPLORE_MAX_OBSERVATIONS];
    interval_t sn[EXPLORE_MAX_OBSERVATIONS];
    bool ok[EXPLORE_MAX_OBSERVATIONS];
    for (uint32_t k = 0u; k < n; ++k) {
        ok[k] = slot_ok(slots[k]) && pose_ok(&robot_in[k]);
        if (ok[k]) {
            inverse[k] = ipose_invert(robot_in[k]);
            c[k] = interval_cos(robot_in[k].theta);
            sn[k] = interval_sin(robot_in[k].theta);
        }
    }
    uint32_t pairs = 0u;
    for (uint32_t a = 0u; a < n; ++a) {
        for (uint32_t b = a + 1u; b < n; ++b) {
            if (slots[a] == slots[b] || !slot_ok(slots[a]) || !slot_ok(slots[b])) {
                continue;
            }
            pairs++;
            if (!ok[a] || !ok[b]) {
                map->counters.rejected = sat_inc32(map->counters.rejected);
                continue;
            }
            const uint32_t lo = slots[a] < slots[b] ? a : b;
            const uint32_t hi = lo == a ? b : a;
            const ipose_t *p = &robot_in[lo];
            const ipose_t *q = &inverse[hi];
            const ivec2_t turned = ivec2_rotate_cs(ivec2_make(q->x, q->y), c[lo], sn[lo]);
            const ipose_t meas = ipose_make(interval_add(p->x, turned.x), interval_add(p->y, turned.y),
                                            interval_angle_add(p->theta, q->theta));
            (void)fuse(map, slots[lo], slots[hi], &meas);
        }
    }
    return pairs;
}

explore_status_t relmap_get(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                            ipose_t *out)
{
    if (map == NULL || out == NULL || !slot_ok(from_slot) || !slot_ok(to_slot)) {
        return EXPLORE_ERR_ARG;
    }
    if (from_slot == to_slot) {
        *out = ipose_identity();
        return EXPLORE_OK;
    }
    const relmap_relation_t *r = lookup(map, from_slot, to_slot);
    if (r == NULL) {
        return EXPLORE_ERR_EMPTY;
    }
    *out = from_slot < to_slot ? r->pose : ipose_invert(r->pose);
    return EXPLORE_OK;
}

explore_status_t relmap_compose_path(const relmap_t *map, const uint8_t *slots, uint8_t count,
                                     ipose_t *out)
{
    if (map == NULL || slots == NULL || out == NULL || count == 0u) {
        return EXPLORE_ERR_ARG;
    }
    for (uint32_t k = 0u; k < count; ++k) {
        if (!slot_ok(slots[k])) {
            return EXPLORE_ERR_ARG;
        }
    }
    ipose_t acc = ipose_identity();
    for (uint32_t k = 1u; k < count; ++k) {
        ipose_t link;
        explore_status_t st = relmap_get(map, slots[k - 1u], slots[k], &link);
        if (st != EXPLORE_OK) {
            return st;
        }
        /* The first link is taken as is: composing with the exact identity would cost work. */
        acc = k == 1u ? link : ipose_compose(acc, link);
    }
    *out = acc;
    return EXPLORE_OK;
}

static uint64_t abs_max(interval_t a)
{
    uint64_t l = a.lo < 0 ? 0u - (uint64_t)(int64_t)a.lo : (uint64_t)a.lo;
    uint64_t h = a.hi < 0 ? 0u - (uint64_t)(int64_t)a.hi : (uint64_t)a.hi;
    return l > h ? l : h;
}

/* hi - lo of a valid interval, exact (at most 2^32 - 2). */
static uint64_t width(interval_t a)
{
    return (uint64_t)((int64_t)a.hi - (int64_t)a.lo);
}

/* Link cost of a relation, mm (see relmap.h): its translation width plus the lever arm of its
 * angle width over its own length, in either direction. Bounds: w(x), w(y), |x| + |y| < 2^33
 * and w(θ) <= 2^16 (stored angles are normalised), so the product is below 2^64; the sum
 * saturates below COST_NONE. */
static uint32_t link_cost(const relmap_relation_t *r)
{
    uint64_t lever_arm = abs_max(r->pose.x) + abs_max(r->pose.y);
    uint64_t lever = (lever_arm * width(r->pose.theta) * RAD_PER_BAM_Q28 +
                      ((UINT64_C(1) << 28) - 1u)) >> 28;
    uint64_t c = width(r->pose.x) + width(r->pose.y) + lever;
    return c >= COST_NONE ? COST_NONE - 1u : (uint32_t)c;
}

static uint32_t add_cost(uint32_t a, uint32_t b)
{
    uint64_t s = (uint64_t)a + b;
    return s >= COST_NONE ? COST_NONE - 1u : (uint32_t)s;
}

/* Relax the link u→v of the current layer (costs `cur`, predecessors `pred_row`) from the
 * previous layer's costs `prev`. */
static bool relax(const uint32_t *prev, uint32_t *cur, uint8_t *pred_row, uint8_t u, uint8_t v,
                  uint32_t cost)
{
    if (prev[u] == COST_NONE) {
        return false;
    }
    uint32_t c = add_cost(prev[u], cost);
    if (c < cur[v]) { /* strict: ties keep fewer links, then the link met first */
        cur[v] = c;
        pred_row[v] = u;
        return true;
    }
    return false;
}

explore_status_t relmap_chains_from(const relmap_t *map, uint8_t from_slot, relmap_chains_t *out)
{
    if (map == NULL || out == NULL || !slot_ok(from_slot)) {
        return EXPLORE_ERR_ARG;
    }
    /* Hop-layered Bellman-Ford: after layer k, cost[v] is the cheapest chain of at most k links,
     * and pred[k][v] its last link's start (PRED_KEEP when layer k did not improve on k - 1).
     * Work: map->count link costs, then at most RELMAP_MAX_CHAIN_LINKS layers × 2 directions ×
     * map->count relaxations; the layers stop as soon as one changes nothing. */
    uint32_t link[EXPLORE_MAX_RELATIONS];
    uint32_t cost[2][EXPLORE_MAX_LANDMARKS];
    for (uint32_t e = 0u; e < map->count; ++e) {
        link[e] = link_cost(&map->rel[e]);
    }
    for (uint32_t v = 0u; v < (uint32_t)EXPLORE_MAX_LANDMARKS; ++v) {
        cost[0][v] = COST_NONE;
    }
    cost[0][from_slot] = 0u;
    uint32_t layers = 0u;
    for (uint32_t k = 1u; k <= (uint32_t)RELMAP_MAX_CHAIN_LINKS; ++k) {
        const uint32_t *prev = cost[(k - 1u) & 1u];
        uint32_t *cur = cost[k & 1u];
        memcpy(cur, prev, sizeof cost[0]);
        memset(out->pred[k], PRED_KEEP, sizeof out->pred[k]);
        bool changed = false;
        for (uint32_t e = 0u; e < map->count; ++e) {
            const relmap_relation_t *r = &map->rel[e];
            changed = relax(prev, cur, out->pred[k], r->slot_lo, r->slot_hi, link[e]) || changed;
            changed = relax(prev, cur, out->pred[k], r->slot_hi, r->slot_lo, link[e]) || changed;
        }
        if (!changed) {
            break; /* every later layer would repeat this one */
        }
        layers = k;
    }
    for (uint32_t v = 0u; v < (uint32_t)EXPLORE_MAX_LANDMARKS; ++v) {
        out->reached[v] = cost[layers & 1u][v] != COST_NONE ? 1u : 0u;
    }
    out->from = from_slot;
    out->layers = (uint8_t)layers;
    return EXPLORE_OK;
}

explore_status_t relmap_chain_to(const relmap_chains_t *chains, uint8_t to_slot, uint8_t *slots, uint8_t capacity,
                                 uint8_t *count)
{
    if (chains == NULL || slots == NULL || count == NULL || !slot_ok(to_slot) ||
        capacity < (uint32_t)RELMAP_MAX_CHAIN_LINKS + 1u) {
        return EXPLORE_ERR_ARG;
    }
    if (to_slot == chains->from) {
        slots[0] = to_slot;
        *count = 1u;
        return EXPLORE_OK;
    }
    if (!chains->reached[to_slot]) {
        return EXPLORE_ERR_EMPTY;
    }
    /* Walk back through the layers; each real link steps one layer down, each KEEP too. */
    uint8_t rev[RELMAP_MAX_CHAIN_LINKS + 1];
    uint32_t n = 0u;
    uint8_t v = to_slot;
    rev[n++] = v;
    for (uint32_t k = chains->layers; k >= 1u; --k) {
        if (chains->pred[k][v] != PRED_KEEP) {
            v = chains->pred[k][v];
            EXPLORE_ASSERT(n <= (uint32_t)RELMAP_MAX_CHAIN_LINKS);
            rev[n++] = v;
        }
    }
    EXPLORE_ASSERT(v == chains->from);
    for (uint32_t k = 0u; k < n; ++k) {
        slots[k] = rev[n - 1u - k];
    }
    *count = (uint8_t)n;
    return EXPLORE_OK;
}

explore_status_t relmap_best_chain(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                                   uint8_t *slots, uint8_t capacity, uint8_t *count)
{
    if (map == NULL || slots == NULL || count == NULL || !slot_ok(from_slot) ||
        !slot_ok(to_slot) || capacity < (uint32_t)RELMAP_MAX_CHAIN_LINKS + 1u) {
        return EXPLORE_ERR_ARG;
    }
    if (from_slot == to_slot) {
        slots[0] = from_slot;
        *count = 1u;
        return EXPLORE_OK;
    }
    relmap_chains_t chains;
    explore_status_t st = relmap_chains_from(map, from_slot, &chains);
    if (st != EXPLORE_OK) {
        return st;
    }
    return relmap_chain_to(&chains, to_slot, slots, capacity, count);
}

explore_status_t relmap_find(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                             ipose_t *out)
{
    if (map == NULL || out == NULL || !slot_ok(from_slot) || !slot_ok(to_slot)) {
        return EXPLORE_ERR_ARG;
    }
    explore_status_t st = relmap_get(map, from_slot, to_slot, out);
    if (st != EXPLORE_ERR_EMPTY) {
        return st;
    }
    uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
    uint8_t n = 0u;
    st = relmap_best_chain(map, from_slot, to_slot, chain, (uint8_t)sizeof chain, &n);
    if (st != EXPLORE_OK) {
        return st;
    }
    return relmap_compose_path(map, chain, n, out);
}

explore_status_t relmap_find_from(const relmap_t *map, const relmap_chains_t *chains, uint8_t to_slot,
                                  ipose_t *out)
{
    if (map == NULL || chains == NULL || out == NULL || !slot_ok(to_slot)) {
        return EXPLORE_ERR_ARG;
    }
    explore_status_t st = relmap_get(map, chains->from, to_slot, out);
    if (st != EXPLORE_ERR_EMPTY) {
        return st;
    }
    uint8_t chain[RELMAP_MAX_CHAIN_LINKS + 1];
    uint8_t n = 0u;
    st = relmap_chain_to(chains, to_slot, chain, (uint8_t)sizeof chain, &n);
    if (st != EXPLORE_OK) {
        return st;
    }
    return relmap_compose_path(map, chain, n, out);
}

explore_status_t relmap_carry_pose(const relmap_t *map, uint8_t slot_i, const ipose_t *robot_in_i,
                                   uint8_t slot_j, ipose_t *robot_in_j)
{
    if (robot_in_i == NULL || robot_in_j == NULL) {
        return EXPLORE_ERR_ARG;
    }
    ipose_t j_i;
    explore_status_t st = relmap_find(map, slot_j, slot_i, &j_i);
    if (st != EXPLORE_OK) {
        return st;
    }
    /* j←robot = j←i ⊕ i←robot: asking for j←i (not i←j) lets relmap_find invert only when the
     * pair is stored the other way round. */
    *robot_in_j = ipose_compose(j_i, *robot_in_i);
    return EXPLORE_OK;
}

const relmap_relation_t *relmap_relation(const relmap_t *map, uint8_t slot_a, uint8_t slot_b)
{
    if (map == NULL || !slot_ok(slot_a) || !slot_ok(slot_b) || slot_a == slot_b) {
        return NULL;
    }
    return lookup(map, slot_a, slot_b);
}

uint16_t relmap_count(const relmap_t *map)
{
    return map == NULL ? 0u : map->count;
}

const relmap_relation_t *relmap_relation_at(const relmap_t *map, uint16_t index)
{
    if (map == NULL || index >= map->count) {
        return NULL;
    }
    return &map->rel[index];
}

const relmap_counters_t *relmap_counters(const relmap_t *map)
{
    return map == NULL ? NULL : &map->counters;
}

const relmap_inconsistency_t *relmap_last_inconsistency(const relmap_t *map)
{
    if (map == NULL || map->counters.inconsistencies == 0u) {
        return NULL;
    }
    return &map->last_inconsistency;
}
