/*
 * telemetry.h — the firmware's telemetry messages filled from an explorer (docs/DESIGN.md, Data
 * flow of one frame): explorer_status_t (state, counters, the landmark list, the travel plan,
 * §4.3), relation_set_t (the relational map, paper §4.2), local_map_t (one landmark's polar grid
 * and its places, §4.1) and place_graph_t (the places of every landmark and the edges between them,
 * §4.2).
 *
 * Pure functions, no I/O, no allocation: the bridge (lcm_bridge.c) encodes and publishes what
 * they fill, and tests/host/test_telemetry.c decodes it back. Everything is read through the
 * explorer's API (explorer_landmark, explorer_state, ...) and, for the maps, through its
 * read-only views (explorer_views.h: grid cells, places, edges, relations, the plan's places);
 * nothing here reads the explorer's storage. Variable-length arrays point into storage the
 * caller owns (telemetry_map_storage_t, telemetry_graph_storage_t), sized by the core's
 * capacities.
 *
 * Units: the core's integers (mm, BAM) become SI doubles (m, rad). A relation's box is an
 * interval, so its ends round OUTWARD — lo to the double at or below the exact value, hi to the
 * one at or above — and the published box always holds the core's box (and so the truth, when
 * the core's is sound). An unbounded end (±EXPLORER_VIEW_UNBOUNDED) becomes ±infinity.
 */
#ifndef EXPLORE_HOST_TELEMETRY_H
#define EXPLORE_HOST_TELEMETRY_H

#include <stdint.h>

#include "explore/explorer.h"
#include "explore/explorer_views.h"
#include "explore/link.h"
#include "explore/status.h"
#include "explore_explorer_status_t.h"
#include "explore_local_map_t.h"
#include "explore_place_graph_t.h"
#include "explore_relation_set_t.h"
#include "frame_codec.h"

/// What the host side adds to explorer_status_t: the last frame, the configured mode and the
/// bridge's packet counters (intake_stats_t, lcm_bridge_stats_t or link_bridge_stats_t).
typedef struct telemetry_host {
    int64_t utime;               ///< utime of the last frame stepped, µs; 0 before any
    int64_t seq;                 ///< seq of the last frame stepped; -1 before any
    explorer_mode_t mode;        ///< the mode the explorer was started in
    int32_t search_target;       ///< landmark id searched for; -1 when not in search mode
    uint64_t packets;            ///< packets received on the sensor channel
    uint64_t commands;           ///< commands published in answer to packets
    uint64_t rejected;           ///< packets refused at the bridge (all reasons)
    uint64_t rejected_by_reason[FRAME_CODEC_RESULT_COUNT]; ///< by frame_codec_result_t
    /// The explorer's control period, µs (explorer_def_t.period_us): turns a landmark's travel
    /// frames into seconds. Read by telemetry_status_from_link only; telemetry_fill_status
    /// takes it from the explorer's own definition.
    uint32_t period_us;
} telemetry_host_t;

/// Fill *msg (every field) from the explorer and the host's counters: state from
/// explorer_state, search result from explorer_search_result, the landmark list from
/// explorer_landmark (closest approach mm → m, -1 when none), the core's counters, the
/// relational map's inconsistencies, and in pool_full the sum of every "pool full" counter of
/// the maps (relations, landmark slots, places, place-graph edges); the travel plan from
/// explorer_travel (mode, target id, stage, the landmark id watched at each stage, plan cost,
/// waypoint) and the planning counters from explorer_travel_counters. Counters saturate at the
/// wire type's maximum.
void telemetry_fill_status(const explorer_t *ex, const telemetry_host_t *host,
                           explore_explorer_status_t *msg);

/// Fill *msg (every field) from a controller's link_status_t and the host's counters: the
/// conversion telemetry_fill_status makes, on the core's figures as the link carries them.
/// utime, seq, state, mode, search target and result, the core's counters, inconsistencies,
/// pool_full, the landmark list, the travel plan and its counters come from *st; packets,
/// commands and the refusals from *host, and host->period_us turns travel frames into seconds.
/// telemetry_fill_status is link_status_from_explorer (with utime, seq, mode and search
/// target from *host) followed by this, so explore-firmware and explore-link fill
/// explorer_status_t by the same code.
void telemetry_status_from_link(const link_status_t *st, const telemetry_host_t *host,
                                explore_explorer_status_t *msg);

/// Fill *msg with the relational map: one relation_t per relation in relmap order, from_id /
/// to_id the vision ids of slot_lo / slot_hi, the box of slot_lo←slot_hi in m and rad with
/// outward rounding (see the file comment), fused and inconsistent counts. The array is
/// `storage` (capacity entries, EXPLORE_MAX_RELATIONS suffice); msg->relations points into it,
/// so `storage` must outlive the encoding. Relations beyond `capacity`, or whose slot has no
/// landmark id, are left out. `utime` is the time stamp of the last frame stepped, µs.
void telemetry_fill_relations(const explorer_t *ex, int64_t utime, explore_relation_t *storage,
                              uint32_t capacity, explore_relation_set_t *msg);

/// Nominal scale of the grids' log-odds units, natural log-odds per unit (local_map_t's
/// log_odds_scale). The core's units are not calibrated; this one says that the
/// level at which the core calls a cell occupied, or the landmark visible from it
/// (EXPLORER_GRID_OCCUPIED_MIN = EXPLORER_GRID_VISIBLE_MIN = 10), is a probability of 0.9: ln(9) / 10. For
/// display only; the core's decisions use its own thresholds.
double telemetry_log_odds_scale(void);

/// The arrays of one local_map_t (ring edges, the three per-cell layers), owned by the caller;
/// a filled message points into it, so it must outlive the encoding.
typedef struct telemetry_map_storage {
    float ring_edge_m[EXPLORE_GRID_RINGS + 1]; ///< ring edges, m
    int8_t occupied[EXPLORE_GRID_CELLS];       ///< occupied log-odds (the core's units)
    int8_t visible[EXPLORE_GRID_CELLS];        ///< landmark-visible log-odds (the core's units)
    int8_t place_of_cell[EXPLORE_GRID_CELLS];  ///< the landmark's place holding the cell, or -1
} telemetry_map_storage_t;

/// The arrays of one place_graph_t, owned by the caller, sized for every place of the pool and
/// every edge of the graph; a filled message points into it.
typedef struct telemetry_graph_storage {
    int32_t node_landmark_id[EXPLORE_MAX_PLACES]; ///< vision id of each node's landmark
    int8_t node_place[EXPLORE_MAX_PLACES];        ///< place index within its landmark's map
    float node_centroid_x_m[EXPLORE_MAX_PLACES];  ///< centroid, m, landmark frame
    float node_centroid_y_m[EXPLORE_MAX_PLACES];  ///< centroid, m, landmark frame
    int16_t edge_from[EXPLORE_MAX_EDGES];         ///< node index of the edge's source
    int16_t edge_to[EXPLORE_MAX_EDGES];           ///< node index of the edge's target
    float edge_cost_m[EXPLORE_MAX_EDGES];         ///< planning cost, m
    int32_t edge_region_cells[EXPLORE_MAX_EDGES]; ///< cells of the intersection region
    int16_t plan_nodes[EXPLORE_MAX_PLAN_STEPS];   ///< the global plan being followed, as node indices
} telemetry_graph_storage_t;

/// Fill *msg (every field) with the local map of landmark slot `slot` (0 .. landmark_count - 1):
/// its vision id, EXPLORE_GRID_RINGS × EXPLORE_GRID_SECTORS cells, the ring edges in m, both
/// log-odds layers as the core holds them with telemetry_log_odds_scale(), and the places.
/// Places: a landmark's places are numbered 0 .. place_count - 1 in the order of their slots in
/// the place pool (explorer_place's order); place_of_cell is that number, or -1 for a cell in no
/// place — the same numbering as place_graph_t's node_place. The arrays are `storage`'s.
/// `utime` is the time stamp of the last frame stepped, µs. EXPLORE_ERR_ARG (msg untouched) on
/// NULL or a slot not in use. Work: one copy of the grid and one pass over the place pool and
/// over the bitsets of the slot's places.
explore_status_t telemetry_fill_local_map(const explorer_t *ex, uint8_t slot, int64_t utime,
                                          telemetry_map_storage_t *storage,
                                          explore_local_map_t *msg);

/// Fill *msg (every field) with the place graph: one node per used place of the pool, in pool
/// order (landmark id, place index as in that landmark's local_map_t, centroid in m in the
/// landmark's frame), and one edge per live edge of the graph in pool order (node indices,
/// cost mm → m, region cells). An edge whose place was replaced since it was made (a stale
/// handle, not pruned yet) is left out, and so is a place of a slot without a landmark id with
/// its edges. The plan is empty (plan_count 0). The arrays are `storage`'s. `utime` is the time
/// stamp of the last frame stepped, µs. EXPLORE_ERR_ARG (msg untouched) on NULL.
/// Work: one pass over the place pool and one over the edge pool.
explore_status_t telemetry_fill_place_graph(const explorer_t *ex, int64_t utime,
                                            telemetry_graph_storage_t *storage,
                                            explore_place_graph_t *msg);

/// Lower end of an interval of mm in m: the largest double <= mm / 1000 (exact real value);
/// -infinity for -EXPLORER_VIEW_UNBOUNDED.
double telemetry_mm_to_m_lo(int32_t mm);

/// Upper end of an interval of mm in m: the smallest double >= mm / 1000; +infinity for
/// +EXPLORER_VIEW_UNBOUNDED.
double telemetry_mm_to_m_hi(int32_t mm);

/// Lower end of an angle interval in rad: a double <= bam · π / 32768 (exact real value),
/// at most two units in the last place below it.
double telemetry_bam_to_rad_lo(int32_t bam);

/// Upper end of an angle interval in rad: a double >= bam · π / 32768, at most two units in
/// the last place above it.
double telemetry_bam_to_rad_hi(int32_t bam);

#endif /* EXPLORE_HOST_TELEMETRY_H */
