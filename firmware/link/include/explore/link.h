/*
 * link.h — the serial link between the controller and the computer beside it (docs/LINK.md):
 * COBS framing, CRC-32, a sequence number and a protocol version around the core's integer
 * frame, command and status. One C99 library, freestanding (no heap, no I/O, no floating
 * point), built for the controller and for the host: the Cortex-M firmware, explore-link and
 * the tests all use this code.
 *
 * On the wire, one packet is
 *     COBS( version u8 | type u8 | seq u32 | length u16 | payload[length] | crc u32 ) 0x00
 * every integer little-endian; crc = CRC-32/ISO-HDLC (the zlib/Ethernet CRC: reflected
 * polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF; "123456789" → 0xCBF43926) over
 * version..payload. seq counts the packets of one direction of the link, from 0, wrapping at
 * 2^32; a receiver counts a jump as lost packets. The 0x00 ends a packet (COBS leaves no other
 * zero byte), so a receiver that starts mid-stream or meets damage resynchronises at the next
 * 0x00 and counts the damaged packet by reason.
 *
 * Payloads (LINK_TYPE_*, layouts in docs/LINK.md):
 *   FRAME   computer → controller  one sensor_frame_t (variable length: counts first)
 *   CMD     controller → computer  the answer to one FRAME: motion_cmd_t, the frame's utime,
 *                                  how the step went, its cost in clock ticks, the work it did
 *   STATUS  controller → computer  link_status_t: the explorer's state, counters, landmark list,
 *                                  travel plan, and the controller's link counters
 *   HELLO   controller → computer  sent once at start: protocol version, CPU, clock rate,
 *                                  the explorer's state size
 *   TEXT    controller → computer  one line of text (a fault report, a notice)
 *   CONFIG  computer → controller  the explorer_def_t to start with; the controller answers
 *                                  with a STATUS (accepted) or a TEXT and no STATUS (refused)
 *
 * A session: the controller sends HELLO at start (and again every second until it has a
 * CONFIG); the computer sends CONFIG; from then on each FRAME is answered by exactly one CMD
 * with the frame's seq, a STATUS going before the CMD every few frames and whenever the
 * explorer's state changed. A silent link (no FRAME for the watchdog period) makes the
 * controller send one stop (LINK_STEP_WATCHDOG) per period until frames come again.
 */
#ifndef EXPLORE_LINK_H
#define EXPLORE_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/frame.h"

/// Protocol version: the first byte of every packet. A packet of another version is refused.
#define LINK_VERSION 3u

/// Bytes before the payload (version, type, seq, length) and of the CRC after it.
#define LINK_HEADER_BYTES 8u
#define LINK_CRC_BYTES 4u

/// Largest payload of any packet, bytes.
#define LINK_MAX_PAYLOAD 1024u

/// Largest packet before COBS encoding, bytes.
#define LINK_MAX_PACKET (LINK_HEADER_BYTES + LINK_MAX_PAYLOAD + LINK_CRC_BYTES)

/// Largest packet on the wire: COBS adds one byte per 254 and one more, then the 0x00.
#define LINK_MAX_WIRE (LINK_MAX_PACKET + LINK_MAX_PACKET / 254u + 2u)

/// Packet types.
typedef enum link_type {
    LINK_TYPE_FRAME = 1,         ///< computer → controller: a sensor frame
    LINK_TYPE_CMD = 2,           ///< controller → computer: the command answering a frame
    LINK_TYPE_STATUS = 3,        ///< controller → computer: telemetry
    LINK_TYPE_HELLO = 4,         ///< controller → computer: once at start
    LINK_TYPE_TEXT = 5,          ///< controller → computer: one line of text
    LINK_TYPE_CONFIG = 6,        ///< computer → controller: the explorer's definition
    LINK_TYPE_CONTROL = 7,       ///< computer → controller: an operator's command (answered in a STATUS)
} link_type_t;

/// Why a packet (or a payload) was refused. LINK_OK is 0; the others index
/// link_rx_stats_t.refused.
typedef enum link_error {
    LINK_OK = 0,
    LINK_ERR_COBS = 1,           ///< the bytes before the 0x00 are no valid COBS encoding
    LINK_ERR_SHORT = 2,          ///< shorter than a header and a CRC
    LINK_ERR_CRC = 3,            ///< the CRC does not match
    LINK_ERR_VERSION = 4,        ///< another protocol version
    LINK_ERR_TYPE = 5,           ///< an unknown packet type
    LINK_ERR_LENGTH = 6,         ///< the length field disagrees with the packet's size, or > LINK_MAX_PAYLOAD
    LINK_ERR_OVERRUN = 7,        ///< no 0x00 within LINK_MAX_WIRE bytes: dropped up to the next 0x00
    LINK_ERR_PAYLOAD = 8,        ///< the payload does not decode as its type (size, counts beyond capacity, a code outside its values)
    LINK_ERR_COUNT = 9,          ///< number of codes (not a code)
} link_error_t;

/// Short lower-case name of a code ("crc"), for logs; never NULL.
const char *link_error_name(link_error_t e);

/* ---- the layers, bottom up ------------------------------------------------------------ */

/// CRC-32/ISO-HDLC of `n` bytes, continuing from `crc` (start with 0): link_crc32(0, "123456789", 9)
/// = 0xCBF43926, and link_crc32(link_crc32(0, a, na), b, nb) = the CRC of a then b.
uint32_t link_crc32(uint32_t crc, const uint8_t *data, size_t n);

/// COBS-encode `n` bytes into `out` (no trailing 0x00). Returns the encoded length (at most
/// n + n / 254 + 1), or 0 when `cap` is too small (out then undefined).
size_t link_cobs_encode(const uint8_t *in, size_t n, uint8_t *out, size_t cap);

/// COBS-decode `n` bytes (without the 0x00) into `out`. Returns the decoded length, or -1 when
/// the input is not a valid encoding (a zero byte inside, a code running past the end, no byte
/// at all) or the result would not fit `cap`. `out` may be `in` (decoding in place).
long link_cobs_decode(const uint8_t *in, size_t n, uint8_t *out, size_t cap);

/// One packet, decoded.
typedef struct link_packet {
    uint8_t type;                ///< link_type_t
    uint32_t seq;                ///< the sender's packet counter
    uint16_t length;             ///< payload bytes used
    uint8_t payload[LINK_MAX_PAYLOAD];
} link_packet_t;

/// Build the wire bytes of one packet (COBS, with the trailing 0x00) into `out`. Returns their
/// number, or 0 when `length` > LINK_MAX_PAYLOAD or `cap` is too small. LINK_MAX_WIRE always
/// suffices.
size_t link_packet_encode(uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t length,
                          uint8_t *out, size_t cap);

/// What one receiver saw, since link_rx_init. Never reset otherwise.
typedef struct link_rx_stats {
    uint32_t packets;            ///< good packets delivered
    uint32_t bytes;              ///< bytes fed
    uint32_t refused;            ///< packets refused, all reasons
    uint32_t refused_by[LINK_ERR_COUNT]; ///< by link_error_t (index 0 unused)
    uint32_t gaps;               ///< times a good packet's seq was not the one expected
    uint32_t lost;               ///< packets missing by those gaps (forward jumps, mod 2^32, of less than
                                 ///< 2^31; a jump back is a gap that loses nothing)
} link_rx_stats_t;

/// A receiver: turns a byte stream into packets. Fixed storage, no allocation.
typedef struct link_rx {
    uint8_t buf[LINK_MAX_WIRE];  ///< bytes of the packet being received
    size_t len;                  ///< bytes in buf
    bool overrun;                ///< discarding until the next 0x00
    bool have_seq;               ///< a good packet has been received
    uint32_t next_seq;           ///< seq expected next
    link_rx_stats_t stats;
} link_rx_t;

/// Start a receiver (nothing received, stats zero).
void link_rx_init(link_rx_t *rx);

/// Feed one byte. Returns LINK_OK with *pkt filled when `byte` completed a good packet;
/// a link_error_t (counted in rx->stats) when it completed a packet that was refused, or, for
/// LINK_ERR_OVERRUN, when it was the byte too many (the rest up to the next 0x00 is dropped
/// uncounted); and -1 when no packet ended with this byte (the usual case). An empty packet
/// (0x00 0x00) is not counted: senders may send a lone 0x00 to mark a boundary. With pkt NULL a
/// good packet is counted but not copied.
int link_rx_byte(link_rx_t *rx, uint8_t byte, link_packet_t *pkt);

/* ---- payloads --------------------------------------------------------------------------- */

/// A command as it crosses the link.
typedef enum link_step_result {
    LINK_STEP_OK = 0,            ///< explorer_step took the frame
    LINK_STEP_REFUSED = 1,       ///< explorer_step refused it (EXPLORE_ERR_BAD_INPUT); a stop
    LINK_STEP_WATCHDOG = 2,      ///< no frame came for the watchdog period: a stop, seq of the last frame
    LINK_STEP_BAD_FRAME = 3,     ///< a FRAME packet whose payload did not decode: a stop, seq 0
} link_step_result_t;

typedef struct link_cmd {
    motion_cmd_t cmd;            ///< the core's answer (seq, v, ω, state)
    int64_t utime;               ///< the answered frame's utime, echoed, µs
    uint8_t result;              ///< link_step_result_t
    uint32_t step_ticks;         ///< port clock ticks spent in explorer_step (0 when not stepped)
    uint32_t work;               ///< explorer_step_work() after the step: what the step did
} link_cmd_t;

/// The controller's own counters, sent in every status.
typedef struct link_controller_stats {
    uint32_t frames_in;          ///< FRAME packets received and decoded
    uint32_t commands_out;       ///< CMD packets sent (watchdog stops included)
    uint32_t watchdog_stops;     ///< stops sent because the link went silent
    uint32_t bad_frames;         ///< FRAME packets whose payload did not decode
    link_rx_stats_t rx;          ///< the controller's receiver
} link_controller_stats_t;

/// The telemetry of the controller: everything explorer_status_t carries that comes from the
/// core, in the core's integer units, plus the controller's link counters.
typedef struct link_status {
    int64_t utime;               ///< utime of the last frame stepped, µs; 0 before any
    int64_t seq;                 ///< seq of the last frame stepped; -1 before any
    uint8_t state;               ///< explorer_state()
    uint8_t mode;                ///< explorer_mode_t it was started in
    int32_t search_target;       ///< id searched for, -1 when not in search mode
    uint8_t search_result;       ///< explorer_search_result()
    explorer_counters_t counters;///< explorer_counters()
    uint32_t inconsistencies;    ///< the relational map's empty intersections
    uint32_t pool_full;          ///< sum of every "pool full" counter of the maps (as telemetry.c)
    uint8_t landmark_count;      ///< entries used in landmarks
    explorer_landmark_report_t landmarks[EXPLORE_MAX_LANDMARKS];
    explorer_travel_report_t travel;          ///< explorer_travel()
    explorer_travel_counters_t travel_counters; ///< explorer_travel_counters()
    link_controller_stats_t controller;       ///< the controller's link counters
    explorer_control_status_t control;        ///< explorer_control_status(): the control channel, return home
} link_status_t;

/// Fill the core's part of *st (every field but utime, seq, mode, search_target and
/// controller, which the caller knows) from `ex`.
void link_status_from_explorer(const explorer_t *ex, link_status_t *st);

/// The HELLO payload.
typedef struct link_hello {
    uint8_t version;             ///< LINK_VERSION
    uint8_t cpu;                 ///< LINK_CPU_*
    uint32_t clock_hz;           ///< port_clock_hz()
    uint32_t state_bytes;        ///< sizeof(explorer_t)
    uint32_t watchdog_ms;        ///< the controller's watchdog period, ms
} link_hello_t;

/// The CONTROL payload: an operator's command for explorer_control (9 bytes: seq u32, cmd u8, arg i32).
typedef struct link_control {
    uint32_t seq;                ///< the command's sequence number (explorer_control's rule)
    uint8_t cmd;                 ///< explorer_control_cmd_t (any value: the core refuses unknown ones)
    int32_t arg;                 ///< a search's landmark id; 0 otherwise
} link_control_t;

#define LINK_CPU_HOST 0u
#define LINK_CPU_CORTEX_M4F 1u
#define LINK_CPU_CORTEX_M3 2u

/// Encoders: write the payload of one message into `out`; return its length, or 0 when `cap`
/// is too small or a count in the message exceeds its capacity.
size_t link_frame_put(const sensor_frame_t *f, uint8_t *out, size_t cap);
size_t link_cmd_put(const link_cmd_t *c, uint8_t *out, size_t cap);
size_t link_status_put(const link_status_t *s, uint8_t *out, size_t cap);
size_t link_hello_put(const link_hello_t *h, uint8_t *out, size_t cap);
size_t link_control_put(const link_control_t *c, uint8_t *out, size_t cap);
/// CONFIG: every field of explorer_def_t (mode, search target, geometry, sizes and speeds,
/// odometry bounds, every tunable in declaration order), int32 each (period_us as uint32).
size_t link_config_put(const explorer_def_t *d, uint8_t *out, size_t cap);

/// Decoders: read one payload of `n` bytes. LINK_OK with *out filled (entries beyond a count
/// zeroed), or LINK_ERR_PAYLOAD when the size is not exactly the message's, a count exceeds
/// its capacity, or a field with a fixed set of values (a bool, an enum, the HELLO's cpu) holds
/// another (then *out is zeroed).
link_error_t link_frame_get(const uint8_t *in, size_t n, sensor_frame_t *out);
link_error_t link_cmd_get(const uint8_t *in, size_t n, link_cmd_t *out);
link_error_t link_status_get(const uint8_t *in, size_t n, link_status_t *out);
link_error_t link_hello_get(const uint8_t *in, size_t n, link_hello_t *out);
link_error_t link_control_get(const uint8_t *in, size_t n, link_control_t *out);
/// CONFIG's decoder checks the size, and that mode is an explorer_mode_t and search_target
/// 0..65535 (explorer_def_t could hold no other); explorer_init judges the values.
link_error_t link_config_get(const uint8_t *in, size_t n, explorer_def_t *out);

#endif /* EXPLORE_LINK_H */
