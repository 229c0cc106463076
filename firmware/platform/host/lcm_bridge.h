/*
 * lcm_bridge.h — the firmware's host platform: LCM ⇄ core (docs/DESIGN.md, Parts and Data flow of
 * one frame).
 *
 * One bridge owns one LCM connection and one explorer. Each packet on the sensor channel is
 * decoded, converted by frame_codec, stepped through explorer_step() and answered on the
 * command channel with the same seq. A packet that cannot be decoded or converted is counted
 * by reason and, when its seq is readable, answered with a stop: bad data is never fatal.
 * Telemetry (explorer_status_t, relation_set_t, place_graph_t and one landmark's local_map_t,
 * filled by telemetry.c) goes out every few frames and on every change of the explorer's state,
 * before that frame's command. The caller's watchdog sends a stop when frames cease
 * (lcm_bridge_publish_watchdog_stop).
 *
 *     lcm_bridge_def_t def = lcm_bridge_default_def();
 *     static lcm_bridge_t b;
 *     if (lcm_bridge_init(&b, &def) != 0) ...;
 *     while (running) lcm_bridge_handle(&b, 100);
 *     lcm_bridge_close(&b);
 */
#ifndef EXPLORE_HOST_LCM_BRIDGE_H
#define EXPLORE_HOST_LCM_BRIDGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "explore/explorer.h"
#include "explore_channels.h"
#include "explore_relation_t.h"
#include "frame_codec.h"
#include "intake.h"
#include "telemetry.h"


/// Settings of a bridge; start from lcm_bridge_default_def().
typedef struct lcm_bridge_def {
    const char *lcm_url;         ///< LCM provider URL; NULL = LCM's default (LCM_DEFAULT_URL or udpm)
    const char *sensor_channel;  ///< frames in
    const char *cmd_channel;     ///< commands out
    const char *status_channel;  ///< explorer_status_t out
    const char *relations_channel; ///< relation_set_t out (with every status)
    const char *map_channel;     ///< local_map_t out: one landmark per publication, round-robin
    const char *graph_channel;   ///< place_graph_t out (with the local map)
    const char *control_channel; ///< control_t in (operator commands), answered in the status
    const char *control_source;  ///< the one control_t.source whose commands are taken
    uint32_t status_every_frames;///< publish telemetry after this many frames; 0 = never by count
    /// The local map and the place graph go with every map_every-th telemetry publication that
    /// frames trigger (1 = with each; 0 = never by count). Publications the caller asks for
    /// (lcm_bridge_publish_telemetry: start-up, idle, exit) always carry them.
    uint32_t map_every;
    uint32_t reject_log_limit;   ///< rejected packets reported on stderr before going quiet
    explorer_def_t explorer;     ///< what the explorer does
} lcm_bridge_def_t;

/// What the bridge did, since init (what it received and refused: lcm_bridge_t.intake.stats).
typedef struct lcm_bridge_stats {
    uint64_t frames;             ///< frames the core stepped (explorer_step returned EXPLORE_OK)
    uint64_t core_rejected;      ///< frames the core refused (EXPLORE_ERR_BAD_INPUT)
    uint64_t commands;           ///< commands published in answer to packets (watchdog stops not included)
    uint64_t watchdog_stops;     ///< stops published by lcm_bridge_publish_watchdog_stop
    uint64_t publish_errors;     ///< lcm_publish failures (commands or telemetry)
    uint64_t step_ns;            ///< wall time inside explorer_step_command (the step up to its command), summed, ns
    uint64_t finish_ns;          ///< wall time inside explorer_step_finish (the rest, after the command), summed, ns
    uint64_t handler_ns;         ///< wall time handling sensor packets (decode, step, encode, publish), ns
    uint64_t control_malformed;  ///< control packets refused: not a control_t, or seq out of range
    uint64_t control_foreign;    ///< control_t from a source other than def.control_source, refused
} lcm_bridge_stats_t;

/// One bridge. Treat as opaque apart from `stats` and `intake.stats` (packets received, refused
/// by reason).
typedef struct lcm_bridge {
    lcm_bridge_def_t def;
    lcm_t *lcm;
    lcm_subscription_t *sub;
    lcm_subscription_t *ctl_sub; ///< the control channel's
    explorer_t explorer;
    intake_t intake;             ///< the sensor channel's packets: decoded, checked, refused
    lcm_bridge_stats_t stats;
    int64_t last_seq;            ///< seq of the last frame stepped, -1 before any
    int64_t last_utime;          ///< utime of the last frame stepped, µs
    uint32_t frames_since_status;
    uint32_t publications_since_map; ///< frame-triggered publications since the last map and graph
    uint8_t map_cursor;          ///< landmark slot whose local map goes out next
    explore_relation_t relations[EXPLORE_MAX_RELATIONS]; ///< relation_set_t's array, filled per publish
    telemetry_map_storage_t map_storage;     ///< local_map_t's arrays, filled per publish
    telemetry_graph_storage_t graph_storage; ///< place_graph_t's arrays, filled per publish
} lcm_bridge_t;

/// Defaults: LCM's default URL, the channels of the registry (explore_channels.h, generated
/// from lcm_types/channels.json), telemetry every 10 frames (1 s
/// at the default 10 Hz) with the map and graph in each, 20 reject reports,
/// explorer_default_def().
lcm_bridge_def_t lcm_bridge_default_def(void);

/// Initialise the explorer, join LCM and subscribe to the sensor channel. 0 on success;
/// -2 (with a message on stderr) if explorer_init refused def->explorer; -1 (with a message)
/// if LCM could not be set up.
int lcm_bridge_init(lcm_bridge_t *b, const lcm_bridge_def_t *def);

/// Wait up to `timeout_ms` for one packet and handle it. >0 if one was handled, 0 on timeout,
/// <0 on an LCM error (including an interrupted wait: the caller checks its stop flag).
int lcm_bridge_handle(lcm_bridge_t *b, int timeout_ms);

/// Publish the telemetry now: explorer_status_t on the status channel, relation_set_t on the
/// relations channel, then — whatever map_every says — the local map of the next landmark slot
/// in round-robin order on the map channel (none while no landmark is known) and place_graph_t
/// on the graph channel. 0 on success, -1 if any could not be sent (counted).
int lcm_bridge_publish_telemetry(lcm_bridge_t *b);

/// The watchdog's stop: one motion_cmd_t with v = ω = 0 for the last frame stepped (its seq and
/// utime), the explorer's state, frame_status FRAME_OK. Counted in stats.watchdog_stops, not in
/// stats.commands. 0 on success, -1 if nothing was sent (no frame stepped yet, or LCM failed:
/// counted in publish_errors).
int lcm_bridge_publish_watchdog_stop(lcm_bridge_t *b);

/// The one-line summary printed at exit: "packets=... frames=... commands=... watchdog=...
/// rejected=... rejected_decode=... ..." (every reason, also zero ones, so scripts can parse it),
/// then the core's frame-rule counters (explorer_counters_t, frame.h): "core_repeated=...
/// core_out_of_sequence=... core_time_backwards=... seq_gaps=... frames_missed=... seq_resyncs=...
/// obs_rejected=... obs_repeated=...".
void lcm_bridge_format_stats(const lcm_bridge_t *b, char *buf, size_t size);

/// Leave LCM. Safe on a bridge whose init failed.
void lcm_bridge_close(lcm_bridge_t *b);

#endif /* EXPLORE_HOST_LCM_BRIDGE_H */
