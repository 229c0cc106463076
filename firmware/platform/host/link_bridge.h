/*
 * link_bridge.h — explore-link's bridge between LCM and a controller on the serial link
 * (firmware/link/include/explore/link.h, docs/LINK.md): the same contract as explore-firmware's
 * lcm_bridge.h, with the core on the far side of the link.
 *
 * Each packet on the sensor channel goes through the intake (intake.h) exactly as in
 * explore-firmware: a refused one is counted and answered with the same stop, without crossing
 * the link; a good frame is written to the link as one FRAME packet, and the CMD that comes back
 * with its seq becomes the explore.motion_cmd_t explore-firmware would have published for it
 * (frame_codec_cmd_to_wire; FRAME_REJECTED_CORE when the controller's core refused the frame;
 * packets_rejected the intake's count), so the two programs publish the same bytes for the same
 * frames. A STATUS becomes an explore.explorer_status_t (telemetry_status_from_link, with this
 * bridge's packet counters), published when it comes, so in the controller's order relative to
 * the command. A frame not answered in time is answered here with a stop (FRAME_LINK_FAILED),
 * so the robot never moves on a silent link.
 *
 * The bridge does no I/O of its own but the reports on stderr: it writes to the link and
 * publishes through the callbacks of link_bridge_io_t, and the caller feeds it the bytes that
 * arrive from the link, one at a time. explore_link_main.c supplies LCM, the device and the
 * clock; tests/host/test_link_bridge.c supplies a fake controller.
 *
 *     link_bridge_init(&b, &def, &io);
 *     link_bridge_send_config(&b);                    once the HELLO came
 *     link_bridge_sensor_packet(&b, data, size);      for each LCM packet, then, while
 *     while (link_bridge_waiting(&b)) feed bytes;     ... waiting, until the deadline:
 *     link_bridge_no_answer(&b);                      ... a stop for the frame
 */
#ifndef EXPLORE_HOST_LINK_BRIDGE_H
#define EXPLORE_HOST_LINK_BRIDGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/link.h"
#include "explore_explorer_status_t.h"
#include "explore_motion_cmd_t.h"
#include "intake.h"

/// Why a command is published.
typedef enum link_bridge_cmd_kind {
    LINK_BRIDGE_CMD_ANSWER = 0,  ///< the answer to a packet of the sensor channel (one per readable seq)
    LINK_BRIDGE_CMD_WATCHDOG = 1,///< the controller's watchdog stop (no frame came for its period)
} link_bridge_cmd_kind_t;

/// What the bridge needs from its surroundings.
typedef struct link_bridge_io {
    void *user;                  ///< passed to every callback
    /// Write all `n` bytes to the link. 0 on success, -1 when the link is gone.
    int (*write)(void *user, const uint8_t *bytes, size_t n);
    /// Publish one command. 0 when sent, -1 when not (counted in publish_errors).
    int (*publish_cmd)(void *user, link_bridge_cmd_kind_t kind, const explore_motion_cmd_t *cmd);
    /// Publish one status. 0 when sent, -1 when not (counted in publish_errors). May be NULL.
    int (*publish_status)(void *user, const explore_explorer_status_t *status);
    /// One CMD came from the controller (answers, watchdog stops, late ones), for the costs
    /// file. May be NULL.
    void (*cmd_cost)(void *user, const link_cmd_t *cmd);
} link_bridge_io_t;

/// Settings of a bridge; start from link_bridge_default_def().
typedef struct link_bridge_def {
    const char *sensor_channel;  ///< named in the reports of refused packets
    uint32_t reject_log_limit;   ///< refused packets (either side) reported on stderr before going quiet
    explorer_def_t explorer;     ///< the controller's explorer is configured with this (CONFIG)
} link_bridge_def_t;

/// What the bridge did, since init (packets received and refused: intake.stats; the link's
/// receiver: rx.stats).
typedef struct link_bridge_stats {
    uint64_t frames_sent;        ///< FRAME packets written to the link
    uint64_t frames;             ///< frames the controller stepped (CMD LINK_STEP_OK)
    uint64_t core_rejected;      ///< frames the controller's core refused (LINK_STEP_REFUSED)
    uint64_t commands;           ///< commands published in answer to packets (watchdog stops not included)
    uint64_t no_answer;          ///< frames answered here with a stop: no CMD in time, or the link closed
    uint64_t bad_frames;         ///< frames the controller could not read (LINK_STEP_BAD_FRAME): a stop
    uint64_t watchdog_stops;     ///< the controller's watchdog stops, published
    uint64_t late;               ///< CMDs for no frame waiting (after their frame's stop, or never sent)
    uint64_t statuses;           ///< STATUS packets received
    uint64_t texts;              ///< TEXT packets received
    uint64_t hellos;             ///< HELLO packets received
    uint64_t bad_payloads;       ///< packets whose payload did not decode as their type (dropped)
    uint64_t unexpected;         ///< packets of a type the controller does not send (FRAME, CONFIG)
    uint64_t publish_errors;     ///< publish_cmd or publish_status failures
    uint64_t write_errors;       ///< writes to the link that failed
} link_bridge_stats_t;

/// What one byte from the link completed.
typedef enum link_bridge_event {
    LINK_BRIDGE_NONE = 0,        ///< no packet ended with this byte (the usual case)
    LINK_BRIDGE_ANSWER,          ///< the CMD answering the frame waiting: published
    LINK_BRIDGE_WATCHDOG,        ///< a watchdog stop: published (once a frame was stepped)
    LINK_BRIDGE_LATE,            ///< a CMD for no frame waiting: counted, not published
    LINK_BRIDGE_STATUS,          ///< a STATUS: in `status`, published
    LINK_BRIDGE_HELLO,           ///< a HELLO: in `hello`
    LINK_BRIDGE_TEXT,            ///< a TEXT: in `text` (NUL-terminated, without a line end)
    LINK_BRIDGE_REFUSED,         ///< a packet refused (rx.stats) or with a bad payload: in `refused`
    LINK_BRIDGE_UNEXPECTED,      ///< a packet the controller does not send: counted
} link_bridge_event_t;

/// One bridge. Treat as opaque apart from the fields documented as results.
typedef struct link_bridge {
    link_bridge_def_t def;
    link_bridge_io_t io;
    intake_t intake;             ///< the sensor channel's packets: decoded, checked, refused
    link_rx_t rx;                ///< the link's receiver (rx.stats: what the link refused)
    link_bridge_stats_t stats;
    uint32_t tx_seq;             ///< seq of the next packet written to the link
    bool waiting;                ///< a FRAME is out and its CMD has not come
    int64_t wait_seq;            ///< its seq
    int64_t wait_utime;          ///< its utime, µs
    uint8_t state;               ///< the explorer's state as last reported (CMD or STATUS)
    bool stepped;                ///< the controller has stepped a frame
    bool status_held;            ///< `status` is the periodic STATUS of the frame waiting: published after its CMD
    /* Results of the last event: */
    link_hello_t hello;          ///< the last HELLO (valid once stats.hellos > 0)
    link_status_t status;        ///< the last STATUS (valid once stats.statuses > 0)
    link_cmd_t cmd;              ///< the last CMD
    char text[LINK_MAX_PAYLOAD + 1]; ///< the last TEXT
    link_error_t refused;        ///< why the last refused packet was refused
    int peer_version;            ///< version byte of the last packet refused for its version, or -1
    link_packet_t pkt;           ///< the packet being decoded
    /* The raw bytes of the packet being received (to name a foreign version). */
    uint8_t raw[LINK_MAX_WIRE];
    size_t raw_len;
} link_bridge_t;

/// Defaults: the registry's sensor channel, 20 reports of refused packets, explorer_default_def().
link_bridge_def_t link_bridge_default_def(void);

/// Start a bridge: nothing sent or received, counters zero. `def` and `io` are copied; the
/// strings they point to must outlive the bridge.
void link_bridge_init(link_bridge_t *b, const link_bridge_def_t *def, const link_bridge_io_t *io);

/// Write the CONFIG packet (def.explorer). 0 on success, -1 when the write failed (counted).
int link_bridge_send_config(link_bridge_t *b);

/// Send an operator's command to the controller (a CONTROL packet); the controller answers with
/// a STATUS. 0, or -1 when the write failed (counted).
int link_bridge_send_control(link_bridge_t *b, uint32_t seq, uint8_t cmd, int32_t arg);

/// Take one packet of the sensor channel. A refused packet is answered at once (a stop,
/// published; nothing crosses the link); a good frame is written to the link as a FRAME and
/// waited for (link_bridge_waiting). A frame still waiting for its answer when the next comes
/// is answered first with a stop (link_bridge_no_answer). 0 on success, -1 when the write to
/// the link failed: the frame is then answered with a stop too.
int link_bridge_sensor_packet(link_bridge_t *b, const void *data, size_t size);

/// A FRAME is out and its CMD has not come.
bool link_bridge_waiting(const link_bridge_t *b);

/// Feed one byte from the link; returns what it completed. Commands and statuses are
/// published from here (the answer to the frame waiting, watchdog stops, statuses); refused
/// packets, bad payloads and late CMDs are counted, and the first reject_log_limit reported on
/// stderr.
link_bridge_event_t link_bridge_byte(link_bridge_t *b, uint8_t byte);

/// The frame waiting will get no answer (its time is up, or the link closed): publish a stop
/// for it — v = ω = 0, its seq and utime, the last state reported, frame_status
/// FRAME_LINK_FAILED — and stop waiting (a CMD for it that still comes is late). Counted in
/// no_answer. Nothing when no frame is waiting.
void link_bridge_no_answer(link_bridge_t *b);

/// The one-line summary printed at exit: "packets=... frames=... commands=... watchdog=...
/// no_answer=... rejected=... core_rejected=... publish_errors=... rejected_<reason>=...
/// link_packets=... link_refused=... link_refused_<reason>=... link_gaps=... link_lost=...
/// late=... bad_frames=... statuses=... texts=..." (every counter, also zero ones, so scripts
/// can parse it) and, once a STATUS came, the controller's own counters ("controller_frames_in=
/// ... controller_commands=... controller_watchdog=... controller_bad_frames=...
/// controller_refused=... controller_lost=...").
void link_bridge_format_stats(const link_bridge_t *b, char *buf, size_t size);

/// "host", "cortex-m4f", "cortex-m3" or "unknown" for a HELLO's cpu.
const char *link_bridge_cpu_name(uint8_t cpu);

#endif /* EXPLORE_HOST_LINK_BRIDGE_H */
