/*
 * relmap.h — the relational map: interval transforms between landmark frames (paper §4.2).
 *
 * "Whenever the robot has two or more landmarks in view, it can update its estimates for the
 * relationships between them ... a translation vector (t_x, t_y) and an angle θ ... bounding
 * intervals are used to express the uncertainty in these estimates." Here each such estimate is
 * an ipose_t box, kept once per unordered pair of landmark slots and tightened by intersection
 * with every new joint sighting.
 *
 * Frames and names. Landmarks are known by SLOT (0..EXPLORE_MAX_LANDMARKS-1; the caller maps
 * vision ids to slots). "a←b" is the pose of landmark b's frame in landmark a's frame, i.e. the
 * map p_a = R(θ)·p_b + t of interval.h. A pair is stored as lo←hi (lo < hi); asking for hi←lo
 * gives ipose_invert of it. A chain a→b→c composes to a←c = (a←b) ⊕ (b←c).
 *
 * Measurement. One sensor frame that sees landmarks i and j gives the robot's pose in each frame,
 * R_i and R_j (relmap_robot_in_landmark builds them from vision's range, bearing and heading with
 * their bounds); then i←j = R_i ⊕ R_j⁻¹. Every true value lies in the computed box (interval.h is
 * sound), so the true relation lies in the intersection of all its measurements.
 *
 * Inconsistency and its recovery rule. An EMPTY intersection means two bounds that cannot both be
 * true: an outlier (a bound broken by the sensor) or a wrong slot assignment. It is never dropped
 * silently: relmap_observe_pair returns EXPLORE_ERR_EMPTY, counts it on the relation and in the
 * map, records it as the map's last inconsistency (for the caller to publish), and RESETS the
 * relation to the latest measurement alone (fused = 1), on the ground that the old box, now
 * contradicted, can no longer be trusted to hold the truth while the new one was just measured.
 * Later sightings then tighten the new box as usual.
 *
 * Chains. relmap_find gives a←b from the direct relation when the pair has one, and otherwise
 * from the cheapest chain of at most RELMAP_MAX_CHAIN_LINKS relations (relmap_best_chain): a
 * bounded shortest-path search (hop-layered Bellman-Ford, O(RELMAP_MAX_CHAIN_LINKS ·
 * EXPLORE_MAX_RELATIONS)) whose link cost estimates how much the relation widens a composition:
 *     cost = w(x) + w(y) + ceil((|x| + |y|) · w(θ) · π / 32768)        (mm)
 * (|·| the largest magnitude of the interval, w(θ) in BAM: the translation's own width plus the
 * lever arm of its angle uncertainty). Ties go to the chain with fewer links, then to the one met
 * first in slot order, so the choice is the same on every platform.
 *
 * Memory: one relmap_t holds everything (no heap); running out of relations is EXPLORE_ERR_FULL,
 * counted, with nothing written.
 */
#ifndef EXPLORE_RELMAP_H
#define EXPLORE_RELMAP_H

#include <stdint.h>

#include "explore/config.h"
#include "interval.h"
#include "explore/status.h"

/* RELMAP_MAX_CHAIN_LINKS, the longest chain relmap_find and relmap_best_chain consider, is in
 * config.h. */

/// Largest range relmap_robot_in_landmark accepts (range + bound), mm; beyond is bad input.
#define RELMAP_MAX_RANGE_MM INTERVAL_SAFE_MM

/// One relation: the pose of landmark slot_hi's frame in landmark slot_lo's frame.
typedef struct relmap_relation {
    ipose_t pose;                ///< slot_lo←slot_hi: x, y in mm, theta in BAM
    uint32_t fused;              ///< measurements intersected into pose since it was last set
    uint16_t inconsistencies;    ///< empty intersections on this pair (each reset pose); saturates
    uint8_t slot_lo;             ///< the lower slot of the pair
    uint8_t slot_hi;             ///< the higher slot of the pair (> slot_lo)
} relmap_relation_t;

/// What the map counted over its life; never reset except by relmap_init.
typedef struct relmap_counters {
    uint32_t measurements;       ///< pair measurements accepted (new, fused or reset)
    uint32_t fused;              ///< measurements intersected into an existing relation
    uint32_t inconsistencies;    ///< empty intersections (relation reset to the measurement)
    uint32_t full;               ///< measurements of a new pair refused: relation pool full
    uint32_t rejected;           ///< measurements refused as bad (invalid interval in a pose)
} relmap_counters_t;

/// The last inconsistency, for the caller to publish: both boxes, in slot_lo←slot_hi form.
typedef struct relmap_inconsistency {
    ipose_t previous;            ///< the relation before the measurement (mm, BAM)
    ipose_t measured;            ///< the measurement that contradicted it, now the relation
    uint32_t serial;             ///< counters.inconsistencies after this one (1 for the first)
    uint8_t slot_lo;             ///< the lower slot of the pair
    uint8_t slot_hi;             ///< the higher slot of the pair
} relmap_inconsistency_t;

/// The relational map. Treat as opaque; read it through the functions below.
typedef struct relmap {
    relmap_relation_t rel[EXPLORE_MAX_RELATIONS]; ///< relations, sorted by (slot_lo, slot_hi)
    relmap_counters_t counters;                   ///< life counters
    relmap_inconsistency_t last_inconsistency;    ///< valid when counters.inconsistencies > 0
    uint16_t count;                               ///< relations in use, rel[0..count-1]
} relmap_t;

/// Empty the map and zero its counters. EXPLORE_ERR_ARG on NULL.
explore_status_t relmap_init(relmap_t *map);

/// The robot's pose in a landmark's frame from one vision observation (the sensor model: the bounds
/// vision reports hold the truth): the robot at range `range_mm` ± `range_bound_mm` (mm) and
/// bearing `bearing_bam` ± `bearing_bound_bam` (BAM) as seen from the landmark, with heading
/// `heading_bam` ± `heading_bound_bam` (BAM) in its frame. The range interval is clipped at 0 (a
/// distance). EXPLORE_ERR_BAD_INPUT (out untouched) when range_mm or range_bound_mm is negative or
/// range_mm + range_bound_mm exceeds RELMAP_MAX_RANGE_MM; EXPLORE_ERR_ARG on NULL.
explore_status_t relmap_robot_in_landmark(int32_t range_mm, int32_t range_bound_mm,
                                          int32_t bearing_bam, uint32_t bearing_bound_bam,
                                          int32_t heading_bam, uint32_t heading_bound_bam,
                                          ipose_t *out);

/// Fuse one joint sighting of landmarks slot_i and slot_j: `robot_in_i`, `robot_in_j` are the
/// robot's poses in their frames from the same sensor frame (mm, BAM). The measurement
/// i←j = robot_in_i ⊕ robot_in_j⁻¹ is intersected with the pair's relation, or starts it.
/// EXPLORE_OK when fused or started; EXPLORE_ERR_EMPTY when it contradicted the relation (counted,
/// recorded, relation reset to the measurement: see the file comment); EXPLORE_ERR_FULL (counted,
/// nothing written) for a new pair when the pool is full; EXPLORE_ERR_BAD_INPUT (counted) when a
/// pose holds an invalid interval; EXPLORE_ERR_ARG on NULL, slot >= EXPLORE_MAX_LANDMARKS or
/// slot_i == slot_j.
explore_status_t relmap_observe_pair(relmap_t *map, uint8_t slot_i, const ipose_t *robot_in_i,
                                     uint8_t slot_j, const ipose_t *robot_in_j);

/// Every pair of one frame's sightings fused, as relmap_observe_pair(slots[a], robot_in[a],
/// slots[b], robot_in[b]) for a < b with different slots, in that order, with the same results
/// and counts: each sighting's inverse and heading's sine and cosine are taken once for all its
/// pairs. `n` is at most EXPLORE_MAX_OBSERVATIONS. Returns the pairs measured (0 on a bad
/// argument).
uint32_t relmap_observe_frame(relmap_t *map, const uint8_t *slots, const ipose_t *robot_in, uint32_t n);

/// from_slot←to_slot (pose of to_slot's frame in from_slot's frame, mm and BAM) from the pair's
/// own relation, inverted when from_slot > to_slot; the identity when the slots are equal.
/// EXPLORE_ERR_EMPTY (out untouched) when the pair has no relation; EXPLORE_ERR_ARG on NULL or a
/// slot >= EXPLORE_MAX_LANDMARKS.
explore_status_t relmap_get(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                            ipose_t *out);

/// slots[0]←slots[count-1] composed along the chain slots[0]→slots[1]→…, each link from
/// relmap_get (mm, BAM); count = 1 gives the identity. EXPLORE_ERR_EMPTY (out untouched) when a
/// link has no relation; EXPLORE_ERR_ARG on NULL, count = 0 or a slot out of range.
explore_status_t relmap_compose_path(const relmap_t *map, const uint8_t *slots, uint8_t count,
                                     ipose_t *out);

/// The cheapest chain from from_slot to to_slot of at most RELMAP_MAX_CHAIN_LINKS relations (see
/// the file comment for the cost and the tie rule), as slots[0] = from_slot ... slots[n-1] =
/// to_slot with n in *count; `slots` must hold capacity >= RELMAP_MAX_CHAIN_LINKS + 1 entries.
/// Equal slots give the one-slot chain. EXPLORE_ERR_EMPTY (outputs untouched) when no such chain
/// exists; EXPLORE_ERR_ARG on NULL, a slot out of range or a smaller capacity.
explore_status_t relmap_best_chain(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                                   uint8_t *slots, uint8_t capacity, uint8_t *count);

/// The cheapest chains from one slot to every other (relmap_chains_from), from which
/// relmap_chain_to reads the chain to any slot: the one relmap_best_chain gives. Treat as opaque.
typedef struct relmap_chains {
    uint8_t from;                ///< the slot the chains start from
    uint8_t layers;              ///< Bellman-Ford layers that changed something
    uint8_t reached[EXPLORE_MAX_LANDMARKS]; ///< 1 for a slot some chain reaches
    uint8_t pred[RELMAP_MAX_CHAIN_LINKS + 1][EXPLORE_MAX_LANDMARKS]; ///< per layer, each slot's last link's start
} relmap_chains_t;

/// The cheapest chains of at most RELMAP_MAX_CHAIN_LINKS relations from from_slot to every slot,
/// into *out: relmap_best_chain's search, made once for many destinations. Work:
/// O(RELMAP_MAX_CHAIN_LINKS · EXPLORE_MAX_RELATIONS). EXPLORE_ERR_ARG on NULL or a slot out of range.
explore_status_t relmap_chains_from(const relmap_t *map, uint8_t from_slot, relmap_chains_t *out);

/// The chain from chains->from to to_slot, exactly as relmap_best_chain(map, chains->from,
/// to_slot) gives it for the map the chains were found in (slots, capacity, count as there).
/// EXPLORE_ERR_EMPTY (outputs untouched) when no chain reaches it; EXPLORE_ERR_ARG on NULL, a slot
/// out of range or a smaller capacity.
explore_status_t relmap_chain_to(const relmap_chains_t *chains, uint8_t to_slot, uint8_t *slots, uint8_t capacity,
                                 uint8_t *count);

/// relmap_find(map, chains->from, to_slot) with the chains found once (relmap_chains_from on
/// this map): the direct relation when the pair has one, else the composition along the chain.
/// Errors as relmap_find.
explore_status_t relmap_find_from(const relmap_t *map, const relmap_chains_t *chains, uint8_t to_slot,
                                  ipose_t *out);

/// from_slot←to_slot (mm, BAM): the direct relation when the pair has one, otherwise the
/// composition along relmap_best_chain. EXPLORE_ERR_EMPTY (out untouched) when the landmarks are
/// not linked within RELMAP_MAX_CHAIN_LINKS; EXPLORE_ERR_ARG on NULL or a slot out of range.
explore_status_t relmap_find(const relmap_t *map, uint8_t from_slot, uint8_t to_slot,
                             ipose_t *out);

/// The robot's pose in landmark slot_j's frame from its pose `robot_in_i` in slot_i's frame:
/// robot_in_j = (j←i) ⊕ robot_in_i with j←i from relmap_find (mm, BAM). Errors as relmap_find.
explore_status_t relmap_carry_pose(const relmap_t *map, uint8_t slot_i, const ipose_t *robot_in_i,
                                   uint8_t slot_j, ipose_t *robot_in_j);

/// The relation of the pair {slot_a, slot_b} (in either order), or NULL when there is none or an
/// argument is bad. Its pose is slot_lo←slot_hi.
const relmap_relation_t *relmap_relation(const relmap_t *map, uint8_t slot_a, uint8_t slot_b);

/// Relations in use (0 on NULL).
uint16_t relmap_count(const relmap_t *map);

/// The index-th relation in (slot_lo, slot_hi) order, for telemetry; NULL when index >= count.
const relmap_relation_t *relmap_relation_at(const relmap_t *map, uint16_t index);

/// The map's life counters (NULL on NULL).
const relmap_counters_t *relmap_counters(const relmap_t *map);

/// The last inconsistency, or NULL when there has been none (or on NULL).
const relmap_inconsistency_t *relmap_last_inconsistency(const relmap_t *map);

#endif /* EXPLORE_RELMAP_H */
