/*
 * intake.h — the sensor channel's intake, shared by explore-firmware (lcm_bridge.c) and
 * explore-link (link_bridge.c): one LCM packet decoded and checked into a core frame, or
 * refused, counted by reason, reported on stderr (the first few) and answered with a stop when
 * its seq is readable (docs/DESIGN.md, Frame checks and rejections). Both programs refuse, count
 * and answer the same packets in the same way, so their commands are the same bytes.
 *
 * No allocation; the only I/O is the report of a refused packet on stderr.
 */
#ifndef EXPLORE_HOST_INTAKE_H
#define EXPLORE_HOST_INTAKE_H

#include <stddef.h>
#include <stdint.h>

#include "explore/frame.h"
#include "explore_motion_cmd_t.h"
#include "frame_codec.h"
#include "telemetry.h"

/// What the intake saw, since intake_init.
typedef struct intake_stats {
    uint64_t packets;            ///< packets received on the sensor channel
    uint64_t rejected;           ///< packets refused (all reasons)
    uint64_t rejected_by_reason[FRAME_CODEC_RESULT_COUNT]; ///< by frame_codec_result_t
} intake_stats_t;

/// One intake. Treat as opaque apart from `stats`.
typedef struct intake {
    const char *program;         ///< prefix of the reports ("explore-firmware")
    const char *channel;         ///< the sensor channel, named in the reports
    uint32_t log_limit;          ///< refused packets reported on stderr before going quiet
    intake_stats_t stats;
} intake_t;

/// Start an intake (counters zero). `program` and `channel` must outlive it.
void intake_init(intake_t *in, const char *program, const char *channel, uint32_t log_limit);

/// What became of one packet.
typedef enum intake_verdict {
    INTAKE_FRAME = 0,            ///< a good frame: *frame holds it in core units
    INTAKE_STOP = 1,             ///< refused, its seq readable: *stop is its answer
    INTAKE_DROP = 2,             ///< refused, its seq unreadable: no answer
} intake_verdict_t;

/// Take one packet of `size` bytes from the sensor channel: decode it as an
/// explore.sensor_frame_t (frame_codec_decode: no bytes may follow it) and convert it with
/// frame_codec_to_core. A packet refused (LCM decode failed, bytes after the frame, or a check
/// failed) is counted by reason, reported while fewer than log_limit have
/// been, and — when its seq can be read (frame_codec_peek_seq for an undecodable one) —
/// answered by *stop: frame_codec_stop_cmd with `state` (the explorer's current state) and
/// packets_rejected as intake_packets_rejected() (this packet included).
intake_verdict_t intake_packet(intake_t *in, const void *data, size_t size, uint8_t state,
                               sensor_frame_t *frame, explore_motion_cmd_t *stop);

/// Packets refused so far, saturated to motion_cmd_t.packets_rejected's int32.
int32_t intake_packets_rejected(const intake_t *in);

/// Copy the packet counters into a telemetry_host_t (packets, rejected, rejected_by_reason).
void intake_fill_host(const intake_t *in, telemetry_host_t *host);

/// Append " rejected_<reason>=N" for every reason (zero ones too) to the string in buf (of
/// `size` bytes, NUL-terminated; truncated when full).
void intake_format_reasons(const intake_t *in, char *buf, size_t size);

#endif /* EXPLORE_HOST_INTAKE_H */
