/*
 * telemetry.h — the firmware's telemetry messages filled from an explorer (DESIGN §5):
 * explorer_status_t (state, counters, the landmark list) and relation_set_t (the relational
 * map, paper §4.2).
 *
 * Pure functions, no I/O, no allocation: the bridge (lcm_bridge.c) encodes and publishes what
 * they fill, and tests/host/test_telemetry.c decodes it back. Everything is read through the
 * explorer's API (explorer_landmark, explorer_state, ...) and, for the maps, through the
 * accessors of maps.h and relmap.h.
 *
 * Units: the core's integers (mm, BAM) become SI doubles (m, rad). A relation's box is an
 * interval, so its ends round OUTWARD — lo to the double at or below the exact value, hi to the
 * one at or above — and the published box always holds the core's box (and so the truth, when
 * the core's is sound). An unbounded end (±INTERVAL_INF) becomes ±infinity.
 */
#ifndef EXPLORE_HOST_TELEMETRY_H
#define EXPLORE_HOST_TELEMETRY_H

#include <stdint.h>

#include "explore/explorer.h"
#include "explore_explorer_status_t.h"
#include "explore_relation_set_t.h"
#include "frame_codec.h"

/// What the host side adds to explorer_status_t: the last frame, the configured mode and the
/// bridge's packet counters (lcm_bridge_stats_t).
typedef struct telemetry_host {
    int64_t utime;               ///< utime of the last frame stepped, µs; 0 before any
    int64_t seq;                 ///< seq of the last frame stepped; -1 before any
    explorer_mode_t mode;        ///< the mode the explorer was started in
    int32_t search_target;       ///< landmark id searched for; -1 when not in search mode
    uint64_t packets;            ///< packets received on the sensor channel
    uint64_t commands;           ///< commands published in answer to packets
    uint64_t rejected;           ///< packets refused at the bridge (all reasons)
    uint64_t rejected_by_reason[FRAME_CODEC_RESULT_COUNT]; ///< by frame_codec_result_t
} telemetry_host_t;

/// Fill *msg (every field) from the explorer and the host's counters: state from
/// explorer_state, search result from explorer_search_result, the landmark list from
/// explorer_landmark (closest approach mm → m, -1 when none), the core's counters, the
/// relational map's inconsistencies, and in pool_full the sum of every "pool full" counter of
/// the maps (relations, landmark slots, places, place-graph edges). Counters saturate at the
/// wire type's maximum.
void telemetry_fill_status(const explorer_t *ex, const telemetry_host_t *host,
                           explore_explorer_status_t *msg);

/// Fill *msg with the relational map: one relation_t per relation in relmap order, from_id /
/// to_id the vision ids of slot_lo / slot_hi, the box of slot_lo←slot_hi in m and rad with
/// outward rounding (see the file comment), fused and inconsistent counts. The array is
/// `storage` (capacity entries, EXPLORE_MAX_RELATIONS suffice); msg->relations points into it,
/// so `storage` must outlive the encoding. Relations beyond `capacity`, or whose slot has no
/// landmark id, are left out. `utime` is the time stamp of the last frame stepped, µs.
void telemetry_fill_relations(const explorer_t *ex, int64_t utime, explore_relation_t *storage,
                              uint32_t capacity, explore_relation_set_t *msg);

/// Lower end of an interval of mm in m: the largest double <= mm / 1000 (exact real value);
/// -infinity for -INTERVAL_INF.
double telemetry_mm_to_m_lo(int32_t mm);

/// Upper end of an interval of mm in m: the smallest double >= mm / 1000; +infinity for
/// +INTERVAL_INF.
double telemetry_mm_to_m_hi(int32_t mm);

/// Lower end of an angle interval in rad: a double <= bam · π / 32768 (exact real value),
/// at most two units in the last place below it.
double telemetry_bam_to_rad_lo(int32_t bam);

/// Upper end of an angle interval in rad: a double >= bam · π / 32768, at most two units in
/// the last place above it.
double telemetry_bam_to_rad_hi(int32_t bam);

#endif /* EXPLORE_HOST_TELEMETRY_H */
