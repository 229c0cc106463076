/*
 * frame_stream.h — the input of fuzz_explorer_step: an explorer definition and a sequence of
 * sensor frames in the core's units (explore/frame.h), in a compact byte layout that the fuzzer
 * mutates and make_corpus writes from recorded runs.
 *
 * Layout, every field little-endian:
 *   header (14 bytes)
 *     u8  mode            explorer_mode_t, taken modulo 3
 *     u8  options         bit 0: step a twin explorer beside the first and compare (determinism);
 *                         bit 1: wire range, every frame clamped to what frame_codec_to_core
 *                         makes of a wire frame it accepts (frame_stream_wire_range)
 *     u16 search_target   landmark id searched for (search mode)
 *     u16 cruise_mm_s     0: the default; else given to explorer_init as it is
 *     u16 robot_radius_mm 0: the default; likewise
 *     u16 standoff_mm     0: the default; likewise
 *     u32 period_us       0: the default; likewise
 *   then frames, up to the end of the input (a frame cut short reads zeros):
 *     u8  flags           bit 0 bumper; bit 1 seq follows (else the last seq + 1, mod 2^32, the
 *                         first frame 0); bit 2 utime follows (else the last utime + period_us);
 *                         bit 3 wide odometry (dx, dy as i32, else i16)
 *     [u32 seq] [i64 utime]
 *     i16|i32 odom_dx_mm, i16|i32 odom_dy_mm, i16 odom_dtheta_bam
 *     u8  range_count     as it is (the core refuses more than EXPLORE_MAX_RANGE_BEAMS)
 *     u16 range_max_mm
 *     u16 range_mm[min(range_count, EXPLORE_MAX_RANGE_BEAMS)]
 *     u8  obs_count       as it is (the core refuses more than EXPLORE_MAX_OBSERVATIONS)
 *     obs[min(obs_count, EXPLORE_MAX_OBSERVATIONS)], 18 bytes each:
 *       u16 id, i32 range_mm, i32 range_bound_mm, i16 bearing_bam, u16 bearing_bound_bam,
 *       i16 heading_bam, u16 heading_bound_bam
 * Every value a field of sensor_frame_t can hold can be written, counts beyond capacity too.
 */
#ifndef EXPLORE_FUZZ_FRAME_STREAM_H
#define EXPLORE_FUZZ_FRAME_STREAM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "explore/explorer.h"
#include "explore/frame.h"
#include "fuzz_support.h"

#define FRAME_STREAM_HEADER_BYTES 14u

#define FRAME_STREAM_OPT_TWIN 0x01u
#define FRAME_STREAM_OPT_WIRE 0x02u

/// Largest odometry increment and observation range the host bridge passes, mm
/// (FRAME_CODEC_MAX_LENGTH_M, 1000 m), and the largest bounds it makes of them (a bound is rounded
/// outward: at most one unit more than the value's, plus the value's rounding).
#define FRAME_STREAM_WIRE_MAX_MM 1000000
#define FRAME_STREAM_WIRE_MAX_BOUND_MM (FRAME_STREAM_WIRE_MAX_MM + 2)
#define FRAME_STREAM_WIRE_MAX_ANGLE_BOUND_BAM 32770u

#define FRAME_STREAM_BUMPER 0x01u
#define FRAME_STREAM_SEQ 0x02u
#define FRAME_STREAM_UTIME 0x04u
#define FRAME_STREAM_WIDE_ODOM 0x08u

/// The header, as read.
typedef struct frame_stream_header {
    uint8_t mode;
    uint8_t options;
    uint16_t search_target;
    uint16_t cruise_mm_s;
    uint16_t robot_radius_mm;
    uint16_t standoff_mm;
    uint32_t period_us;
} frame_stream_header_t;

/// Where the stream is: the last frame's seq and utime, for the frames that leave them out.
typedef struct frame_stream {
    uint32_t last_seq;           ///< UINT32_MAX at the start, so the first default seq is 0
    int64_t last_utime;          ///< 0 at the start
    uint32_t period_us;          ///< the utime step of a frame without one
} frame_stream_t;

/// Read the header (zeros past the end of the input).
frame_stream_header_t frame_stream_read_header(fuzz_reader_t *r);

/// The definition the header describes: explorer_default_def() with its fields set.
explorer_def_t frame_stream_def(const frame_stream_header_t *h);

/// Start a stream for a definition.
frame_stream_t frame_stream_start(const explorer_def_t *def);

/// Read one frame into *f (every entry beyond the counts read zero).
void frame_stream_read_frame(fuzz_reader_t *r, frame_stream_t *s, sensor_frame_t *f);

/// Clamp *f to what the host bridge can deliver: utime >= 0; |dx|, |dy| <= 1000 m; at most
/// EXPLORE_MAX_RANGE_BEAMS beams (and a ring's maximum of at least 1 mm) and
/// EXPLORE_MAX_OBSERVATIONS observations; beams within range_max_mm; observation ranges
/// 0..1000 m, their bounds within what outward rounding makes of 1000 m and π.
void frame_stream_wire_range(sensor_frame_t *f);

/// Write the header into out (FRAME_STREAM_HEADER_BYTES bytes of room); returns the bytes written.
size_t frame_stream_put_header(const frame_stream_header_t *h, uint8_t *out);

/// Write frame f into out (room for the largest frame: 1 + 4 + 8 + 10 + 1 + 2 + 2·32 + 1 + 18·16
/// bytes), leaving out seq and utime when they follow from the stream; returns the bytes written.
size_t frame_stream_put_frame(frame_stream_t *s, const sensor_frame_t *f, uint8_t *out);

/// Bytes enough for any one frame.
#define FRAME_STREAM_MAX_FRAME_BYTES (1u + 4u + 8u + 10u + 1u + 2u + 2u * 32u + 1u + 18u * 16u)

#endif /* EXPLORE_FUZZ_FRAME_STREAM_H */
