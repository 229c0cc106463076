/*
 * frame_codec.h — the boundary between the wire (LCM, SI floating point) and the core
 * (integers: mm, BAM, µs; firmware/core/include/explore/frame.h).
 *
 * Pure functions, no I/O, no allocation. A frame from the bus is outside data: every field the
 * core will use is checked here, and a frame that fails a check is refused whole with a reason
 * (counted by the bridge and answered with a stop, never fatal). The core checks again.
 *
 * Rounding (deterministic, IEEE-754 double, C99 round() = half away from zero):
 *   - values (ranges, odometry, angles) round to the nearest unit;
 *   - error bounds round OUTWARD: bound_units = ceil(bound·S + |value·S − value_units| + ε),
 *     S the scale (1000 mm/m or 32768/π BAM/rad), ε = FRAME_CODEC_EPSILON_UNITS to cover the
 *     double rounding of the products. So [value_units ± bound_units] always contains
 *     [value ± bound]: the core's intervals stay sound. It is at most one unit wider than the
 *     exact outward rounding.
 *   - a range beam reading exactly range_max_m ("saw nothing") maps to range_max_mm, any
 *     shorter beam to at most range_max_mm − 1, so rounding never turns a hit into a miss.
 */
#ifndef EXPLORE_HOST_FRAME_CODEC_H
#define EXPLORE_HOST_FRAME_CODEC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "explore/frame.h"
#include "explore_control_t.h"
#include "explore_motion_cmd_t.h"
#include "explore_sensor_frame_t.h"

/// Why a packet on the sensor channel was refused. The values are the REJECT_* constants of
/// explore/explorer_status_t.lcm (checked at compile time in frame_codec.c), the index of
/// explorer_status_t.packets_rejected_by_reason and the value of motion_cmd_t.reject_reason.
typedef enum frame_codec_result {
    FRAME_CODEC_OK = 0,            ///< converted
    FRAME_CODEC_DECODE = 1,        ///< the packet is no sensor_frame_t (LCM decode failed); set by the bridge
    FRAME_CODEC_NOT_FINITE = 2,    ///< a NaN or infinity in a used field
    FRAME_CODEC_SEQ = 3,           ///< seq outside 0..UINT32_MAX
    FRAME_CODEC_UTIME = 4,         ///< utime negative
    FRAME_CODEC_ODOMETRY = 5,      ///< |dx_m| or |dy_m| > FRAME_CODEC_MAX_LENGTH_M, or |dtheta_rad| > π
    FRAME_CODEC_RANGE_COUNT = 6,   ///< range_count outside 0..EXPLORE_MAX_RANGE_BEAMS
    FRAME_CODEC_RANGE_MAX = 7,     ///< range_max_m outside [0.001, 65.535] m (when range_count > 0)
    FRAME_CODEC_BEAM = 8,          ///< a beam outside 0..range_max_m
    FRAME_CODEC_OBS_COUNT = 9,     ///< obs_count outside 0..EXPLORE_MAX_OBSERVATIONS
    FRAME_CODEC_OBS_ID = 10,       ///< a landmark id outside 0..EXPLORE_MAX_LANDMARK_ID
    FRAME_CODEC_OBS_RANGE = 11,    ///< an observation range or range bound outside 0..FRAME_CODEC_MAX_LENGTH_M
    FRAME_CODEC_OBS_ANGLE = 12,    ///< a bearing/heading outside [−π, π] or an angle bound outside [0, π]
    FRAME_CODEC_TRAILING = 13,     ///< bytes after a whole sensor_frame_t (frame_codec_decode)
    FRAME_CODEC_RESULT_COUNT = 14, ///< number of codes (not a code)
} frame_codec_result_t;

/// Largest length accepted for odometry increments and landmark ranges and their bounds, m.
#define FRAME_CODEC_MAX_LENGTH_M 1000.0

/// Slack added before rounding a bound up, in core units (mm or BAM): far above the double
/// rounding error of any accepted value (< 1e-9 units), far below one unit.
#define FRAME_CODEC_EPSILON_UNITS 1e-6

/// Decode one packet of `size` bytes from the sensor channel into *out: FRAME_CODEC_DECODE when
/// it is no sensor_frame_t (LCM's decoder refuses it: another type, too short), FRAME_CODEC_TRAILING
/// when bytes follow a whole sensor_frame_t (a sender that does not write this schema, or a
/// damaged or forged packet: its fields cannot be trusted), else FRAME_CODEC_OK. *out is
/// decoded whenever the result is not FRAME_CODEC_DECODE (so its seq is readable). Fixed arrays
/// only: nothing to free.
frame_codec_result_t frame_codec_decode(const void *data, size_t size, explore_sensor_frame_t *out);

/// Convert and check one decoded wire frame. On FRAME_CODEC_OK `out` holds the frame in core
/// units, every entry beyond a count zeroed. On any other result `out` is zeroed except
/// out->seq (the low 32 bits of in->seq) and must not be stepped. Never reads past a count.
frame_codec_result_t frame_codec_to_core(const explore_sensor_frame_t *in, sensor_frame_t *out);

/// Read seq and utime of a packet that LCM could not decode whole (e.g. truncated) but that
/// starts with the sensor_frame_t fingerprint and holds both fields. false if it does not.
bool frame_codec_peek_seq(const void *data, size_t size, int64_t *seq, int64_t *utime);

/// The wire command for a core command: mm/s → m/s, BAM/s → rad/s; `utime` is the answered
/// frame's; frame_status FRAME_OK, reject_reason 0, packets_rejected 0 (the bridge fills it).
void frame_codec_cmd_to_wire(const motion_cmd_t *in, int64_t utime, explore_motion_cmd_t *out);

/// A stop (v = omega = 0) for seq and utime: state as given, frame_status as given,
/// reject_reason 0, packets_rejected 0 (the bridge fills it).
void frame_codec_stop(int64_t seq, int64_t utime, uint8_t state, int8_t frame_status,
                      explore_motion_cmd_t *out);

/// A stop for a frame the core never saw: seq and utime as read from the wire, state the
/// explorer's current one, frame_status FRAME_REJECTED_BRIDGE with `reason`.
void frame_codec_stop_cmd(int64_t seq, int64_t utime, uint8_t state, frame_codec_result_t reason,
                          explore_motion_cmd_t *out);

/// Short lower-case name of a result ("not_finite"), for logs and the exit line; never NULL.
const char *frame_codec_result_name(frame_codec_result_t result);

/// Decode one control packet (explore.control_t) of `size` bytes into *out, for explorer_control:
/// NULL when it is whole and its seq within 0..2^32-1 (then the caller owns out->source and frees
/// it with explore_control_t_decode_cleanup), or why it was refused (nothing to free).
const char *frame_codec_control(const void *data, size_t size, explore_control_t *out);

/// True when control packet *c is from `source` (the one source whose commands are taken).
bool frame_codec_control_from(const explore_control_t *c, const char *source);

/// Length in metres → mm, rounded to nearest (half away from zero). `m` must be finite and
/// within ±FRAME_CODEC_MAX_LENGTH_M.
int32_t frame_codec_m_to_mm(double m);

/// Angle in radians within [−π, π] → BAM, rounded to nearest; +π maps to −32768 (same angle).
int16_t frame_codec_rad_to_bam(double rad);

/// Outward-rounded bound: the smallest whole number of units u with
/// u >= bound·scale + |value·scale − value_units| (+ FRAME_CODEC_EPSILON_UNITS).
/// `value_units` is round(value·scale). Arguments finite, bound >= 0.
int64_t frame_codec_bound_units(double value, double bound, double scale, int64_t value_units);

#endif /* EXPLORE_HOST_FRAME_CODEC_H */
