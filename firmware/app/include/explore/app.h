/*
 * app.h — the controller firmware's application: the explorer behind the serial link
 * (explore/link.h), on any platform that gives the hooks of explore/port.h.
 *
 *     app_def_t d = app_default_def();
 *     d.cpu = LINK_CPU_CORTEX_M4F;
 *     app_run(&d);                       // never returns
 *
 * The session is link.h's: HELLO at start and every second until a CONFIG is accepted; CONFIG
 * starts the explorer (accepted: a STATUS; refused: a TEXT saying why, and the HELLOs go on);
 * each FRAME is answered by exactly one CMD, a STATUS going first every status_every_frames
 * frames stepped and whenever the step changed the explorer's state (the order of
 * firmware/platform/host/lcm_bridge.c: everything said about a frame reaches the computer before
 * the command it steps on); a silent link gets one LINK_STEP_WATCHDOG stop per watchdog period.
 *
 * Memory: one app_t holds everything (the explorer's 128 KiB state, the receiver, one packet,
 * one payload and one wire buffer, the status being sent); app_run keeps it in static storage.
 * Nothing is allocated.
 */
#ifndef EXPLORE_APP_H
#define EXPLORE_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/link.h"

/// Settings of the application; start from app_default_def().
typedef struct app_def {
    uint32_t watchdog_ms;         ///< a stop after this long without a frame, ms (default 2000; 0: none; at most APP_WATCHDOG_MS_MAX)
    uint32_t status_every_frames; ///< a STATUS before every this many frames' commands, frames (default 10; 0: on state changes only)
    uint8_t cpu;                  ///< LINK_CPU_* announced in the HELLO (default LINK_CPU_HOST)
    uint32_t snapshot_every_frames; ///< the explorer's snapshot into the platform's store every this many frames stepped (default 300: 30 s at 10 Hz, some 2·10^6 instructions each; 0: never)
} app_def_t;

/// Largest watchdog period, ms (one hour).
#define APP_WATCHDOG_MS_MAX 3600000u

/// Period of the HELLO while no CONFIG has been accepted, ms.
#define APP_HELLO_EVERY_MS 1000u

/// What the application saw besides the link counters of link_controller_stats_t; never reset.
typedef struct app_stats {
    uint32_t hellos;              ///< HELLO packets sent
    uint32_t configs_accepted;    ///< CONFIG packets the explorer took
    uint32_t configs_refused;     ///< CONFIG packets refused (payload or explorer_init), each answered by a TEXT
    uint32_t frames_unconfigured; ///< FRAME packets before any accepted CONFIG, each answered by a LINK_STEP_REFUSED stop
    uint32_t unexpected;          ///< packets of a type the controller does not take, each answered by a TEXT
    uint32_t statuses;            ///< STATUS packets sent
    uint32_t texts;               ///< TEXT packets sent
    uint32_t controls;            ///< CONTROL packets passed to the core (each answered by a STATUS)
    uint32_t controls_refused;    ///< CONTROL packets refused (payload, or before a CONFIG), each answered by a TEXT
    uint32_t snapshots;           ///< snapshots stored (each announced by a TEXT "snapshot at frame N")
    uint32_t snapshot_failures;   ///< snapshots the store refused
    uint32_t resumes;             ///< CONFIGs that resumed the explorer from the stored snapshot
} app_stats_t;

/// The application's whole state (caller-owned; see app_run).
typedef struct app {
    app_def_t def;
    explorer_t explorer;          ///< the core
    explorer_def_t explorer_def;  ///< the accepted CONFIG
    bool configured;              ///< a CONFIG was accepted and explorer is running
    link_rx_t rx;                 ///< the receiver of the computer's packets
    link_packet_t packet;         ///< the packet being handled
    sensor_frame_t frame;         ///< the frame being stepped
    link_status_t status;         ///< the status being sent
    uint8_t payload[LINK_MAX_PAYLOAD]; ///< the payload being sent
    uint8_t wire[LINK_MAX_WIRE];  ///< its bytes on the wire
    uint8_t chunk[64];            ///< bytes read from the link, not yet fed to rx
    uint32_t tx_seq;              ///< seq of the next packet sent
    link_controller_stats_t link; ///< the counters of link.h's status (rx copied in when sent)
    app_stats_t stats;
    uint64_t hz;                  ///< port_clock_hz()
    uint64_t hello_due;           ///< port clock tick of the next HELLO (not configured)
    uint64_t watchdog_ticks;      ///< the watchdog period, ticks (0: none)
    uint64_t watchdog_due;        ///< tick of the next watchdog stop (have_frame)
    bool have_frame;              ///< a FRAME decoded since the last accepted CONFIG: the watchdog is armed
    uint32_t last_frame_seq;      ///< seq of the last FRAME decoded (the watchdog's stop echoes it)
    int64_t last_frame_utime;     ///< its utime, µs
    int64_t stepped_seq;          ///< seq of the last frame the explorer took, -1 before any
    int64_t stepped_utime;        ///< its utime, µs; 0 before any
    uint32_t frames_since_status; ///< frames stepped since the last STATUS
    uint32_t frames_since_snapshot; ///< frames stepped since the last snapshot
} app_t;

/// Defaults: watchdog 2000 ms, a status every 10 frames, cpu LINK_CPU_HOST.
app_def_t app_default_def(void);

/// Start the application on the platform already set up (port_init): fill `a`, send the first
/// HELLO. A bad `d` (NULL, a cpu or watchdog out of range) is a bug: an assertion.
void app_init(app_t *a, const app_def_t *d);

/// One pass: read the bytes pending on the link and handle every packet they complete, then send
/// what is due (HELLO, watchdog stop). Returns when no byte is pending, or after a bounded number
/// of them (2 × LINK_MAX_WIRE), so the timed work is never starved. A link gone for good ends
/// the firmware: port_fault(PORT_FAULT_NONE, "link closed").
void app_poll(app_t *a);

/// Send `line` as a TEXT on the link of the application app_init started last (none: nothing),
/// after a lone 0x00 that ends any packet a fault cut short. For fault hooks (the core's
/// assertion hook, app_assert.c) just before they stop the firmware: write errors are ignored,
/// and a notice from within a notice is dropped.
void app_fault_notice(const char *line);

/// port_init, app_init on static storage, then app_poll forever. port_init failing ends with
/// port_fault(PORT_FAULT_PLATFORM, ...).
__attribute__((noreturn)) void app_run(const app_def_t *d);

#endif /* EXPLORE_APP_H */
