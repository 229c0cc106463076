/*
 * frame_codec.c — wire frame (LCM, SI doubles) ⇄ core frame (integers), with the checks that
 * keep bad outside data out of the core. See frame_codec.h for the contract and the
 * rounding rules; docs/DESIGN.md (Units and numbers) for the core's units and why bounds must round
 * outward (the paper's bounding-interval uncertainty model only stays sound if no conversion
 * shrinks an interval).
 *
 * Every check compares doubles against limits BEFORE converting to an integer type, so no
 * conversion is ever out of range (that would be undefined behaviour in C).
 */
#include "frame_codec.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#include "explore_explorer_status_t.h"

/* ---- compile-time correspondence of the wire schema and the core (C99: no static_assert) */
#define FRAME_CODEC_CHECK(name, cond) typedef char frame_codec_check_##name[(cond) ? 1 : -1]

FRAME_CODEC_CHECK(beams, EXPLORE_SENSOR_FRAME_T_MAX_RANGE_BEAMS == EXPLORE_MAX_RANGE_BEAMS);
FRAME_CODEC_CHECK(beams_array,
                  sizeof(((explore_sensor_frame_t *)0)->range_m) / sizeof(double) ==
                      EXPLORE_SENSOR_FRAME_T_MAX_RANGE_BEAMS);
FRAME_CODEC_CHECK(obs, EXPLORE_SENSOR_FRAME_T_MAX_OBSERVATIONS == EXPLORE_MAX_OBSERVATIONS);
FRAME_CODEC_CHECK(obs_array,
                  sizeof(((explore_sensor_frame_t *)0)->obs) /
                          sizeof(explore_landmark_observation_t) ==
                      EXPLORE_SENSOR_FRAME_T_MAX_OBSERVATIONS);
FRAME_CODEC_CHECK(ok, FRAME_CODEC_OK == EXPLORE_EXPLORER_STATUS_T_REJECT_NONE);
FRAME_CODEC_CHECK(decode, FRAME_CODEC_DECODE == EXPLORE_EXPLORER_STATUS_T_REJECT_DECODE);
FRAME_CODEC_CHECK(not_finite, FRAME_CODEC_NOT_FINITE == EXPLORE_EXPLORER_STATUS_T_REJECT_NOT_FINITE);
FRAME_CODEC_CHECK(seq, FRAME_CODEC_SEQ == EXPLORE_EXPLORER_STATUS_T_REJECT_SEQ);
FRAME_CODEC_CHECK(utime, FRAME_CODEC_UTIME == EXPLORE_EXPLORER_STATUS_T_REJECT_UTIME);
FRAME_CODEC_CHECK(odometry, FRAME_CODEC_ODOMETRY == EXPLORE_EXPLORER_STATUS_T_REJECT_ODOMETRY);
FRAME_CODEC_CHECK(range_count, FRAME_CODEC_RANGE_COUNT == EXPLORE_EXPLORER_STATUS_T_REJECT_RANGE_COUNT);
FRAME_CODEC_CHECK(range_max, FRAME_CODEC_RANGE_MAX == EXPLORE_EXPLORER_STATUS_T_REJECT_RANGE_MAX);
FRAME_CODEC_CHECK(beam, FRAME_CODEC_BEAM == EXPLORE_EXPLORER_STATUS_T_REJECT_BEAM);
FRAME_CODEC_CHECK(obs_count, FRAME_CODEC_OBS_COUNT == EXPLORE_EXPLORER_STATUS_T_REJECT_OBS_COUNT);
FRAME_CODEC_CHECK(obs_id, FRAME_CODEC_OBS_ID == EXPLORE_EXPLORER_STATUS_T_REJECT_OBS_ID);
FRAME_CODEC_CHECK(obs_range, FRAME_CODEC_OBS_RANGE == EXPLORE_EXPLORER_STATUS_T_REJECT_OBS_RANGE);
FRAME_CODEC_CHECK(obs_angle, FRAME_CODEC_OBS_ANGLE == EXPLORE_EXPLORER_STATUS_T_REJECT_OBS_ANGLE);
FRAME_CODEC_CHECK(reasons, FRAME_CODEC_RESULT_COUNT <= EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS);
FRAME_CODEC_CHECK(state_idle, EXPLORER_STATE_IDLE == EXPLORE_MOTION_CMD_T_STATE_IDLE);
FRAME_CODEC_CHECK(state_stopped, EXPLORER_STATE_STOPPED == EXPLORE_MOTION_CMD_T_STATE_STOPPED);
FRAME_CODEC_CHECK(state_select, EXPLORER_STATE_SELECT == EXPLORE_MOTION_CMD_T_STATE_SELECT);
FRAME_CODEC_CHECK(state_travel, EXPLORER_STATE_TRAVEL == EXPLORE_MOTION_CMD_T_STATE_TRAVEL);
FRAME_CODEC_CHECK(state_approach, EXPLORER_STATE_APPROACH == EXPLORE_MOTION_CMD_T_STATE_APPROACH);
FRAME_CODEC_CHECK(state_circ,
                  EXPLORER_STATE_CIRCUMNAVIGATE == EXPLORE_MOTION_CMD_T_STATE_CIRCUMNAVIGATE);
FRAME_CODEC_CHECK(state_done, EXPLORER_STATE_DONE == EXPLORE_MOTION_CMD_T_STATE_DONE);
FRAME_CODEC_CHECK(state_fault, EXPLORER_STATE_FAULT == EXPLORE_MOTION_CMD_T_STATE_FAULT);

/* ---- units */
#define PI_RAD 3.14159265358979323846
static const double MM_PER_M = 1000.0;
static const double BAM_PER_RAD = 32768.0 / PI_RAD;
static const double RAD_PER_BAM = PI_RAD / 32768.0;
/* Largest beam or ring range that fits the core's uint16_t millimetres. */
#define RANGE_MAX_MM_LIMIT 65535.0

int32_t frame_codec_m_to_mm(double m)
{
    return (int32_t)round(m * MM_PER_M);
}

int16_t frame_codec_rad_to_bam(double rad)
{
    long bam = lround(rad * BAM_PER_RAD); /* within [-32768, 32768] for |rad| <= π */
    if (bam >= 32768) {
        bam -= 65536;
    }
    return (int16_t)bam;
}

int64_t frame_codec_bound_units(double value, double bound, double scale, int64_t value_units)
{
    /* The value's own rounding error widens the bound: the true value lies within
     * value ± bound, and value_units is off from value·scale by `err`. */
    double err = fabs(value * scale - (double)value_units);
    return (int64_t)ceil(bound * scale + err + FRAME_CODEC_EPSILON_UNITS);
}

static bool all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

static frame_codec_result_t convert_observation(const explore_landmark_observation_t *w,
                                                landmark_obs_t *o)
{
    const double values[6] = {w->range_m,   w->range_bound_m,   w->bearing_rad,
                              w->bearing_bound_rad, w->heading_rad, w->heading_bound_rad};
    if (!all_finite(values, 6)) {
        return FRAME_CODEC_NOT_FINITE;
    }
    if (w->id < 0 || w->id > EXPLORE_MAX_LANDMARK_ID) {
        return FRAME_CODEC_OBS_ID;
    }
    if (w->range_m < 0.0 || w->range_m > FRAME_CODEC_MAX_LENGTH_M || w->range_bound_m < 0.0 ||
        w->range_bound_m > FRAME_CODEC_MAX_LENGTH_M) {
        return FRAME_CODEC_OBS_RANGE;
    }
    if (fabs(w->bearing_rad) > PI_RAD || fabs(w->heading_rad) > PI_RAD ||
        w->bearing_bound_rad < 0.0 || w->bearing_bound_rad > PI_RAD ||
        w->heading_bound_rad < 0.0 || w->heading_bound_rad > PI_RAD) {
        return FRAME_CODEC_OBS_ANGLE;
    }
    o->id = (uint16_t)w->id;
    o->range_mm = frame_codec_m_to_mm(w->range_m);
    /* <= 1e6 + 2 mm: fits int32_t. */
    o->range_bound_mm =
        (int32_t)frame_codec_bound_units(w->range_m, w->range_bound_m, MM_PER_M, o->range_mm);
    /* Bounds use the unwrapped value (±32768) so +π is not mistaken for −π. */
    int64_t bearing_units = (int64_t)lround(w->bearing_rad * BAM_PER_RAD);
    int64_t heading_units = (int64_t)lround(w->heading_rad * BAM_PER_RAD);
    o->bearing_bam = frame_codec_rad_to_bam(w->bearing_rad);
    o->heading_bam = frame_codec_rad_to_bam(w->heading_rad);
    /* <= 32768 + 1 BAM for a bound <= π: fits uint16_t. */
    o->bearing_bound_bam = (uint16_t)frame_codec_bound_units(w->bearing_rad, w->bearing_bound_rad,
                                                             BAM_PER_RAD, bearing_units);
    o->heading_bound_bam = (uint16_t)frame_codec_bound_units(w->heading_rad, w->heading_bound_rad,
                                                             BAM_PER_RAD, heading_units);
    return FRAME_CODEC_OK;
}

static frame_codec_result_t convert_range_ring(const explore_sensor_frame_t *in, sensor_frame_t *out)
{
    if (in->range_count < 0 || in->range_count > EXPLORE_MAX_RANGE_BEAMS) {
        return FRAME_CODEC_RANGE_COUNT;
    }
    if (in->range_count == 0) {
        return FRAME_CODEC_OK; /* no ring this frame: range_max_mm stays 0 */
    }
    size_t count = (size_t)in->range_count;
    if (!isfinite(in->range_max_m) || !all_finite(in->range_m, count)) {
        return FRAME_CODEC_NOT_FINITE;
    }
    double max_scaled = in->range_max_m * MM_PER_M;
    if (!(in->range_max_m > 0.0) || max_scaled > RANGE_MAX_MM_LIMIT + 0.5) {
        return FRAME_CODEC_RANGE_MAX;
    }
    double max_mm = round(max_scaled);
    if (max_mm < 1.0 || max_mm > RANGE_MAX_MM_LIMIT) {
        return FRAME_CODEC_RANGE_MAX;
    }
    out->range_max_mm = (uint16_t)max_mm;
    for (size_t i = 0; i < count; ++i) {
        double r = in->range_m[i];
        if (r < 0.0 || r > in->range_max_m) {
            return FRAME_CODEC_BEAM;
        }
        if (r == in->range_max_m) {
            out->range_mm[i] = out->range_max_mm; /* saw nothing */
        } else {
            double mm = round(r * MM_PER_M);
            double hit_limit = max_mm - 1.0; /* a hit stays a hit after rounding */
            out->range_mm[i] = (uint16_t)(mm < hit_limit ? mm : hit_limit);
        }
    }
    out->range_count = (uint8_t)count;
    return FRAME_CODEC_OK;
}

frame_codec_result_t frame_codec_decode(const void *data, size_t size, explore_sensor_frame_t *out)
{
    memset(out, 0, sizeof *out);
    if (data == NULL || size > (size_t)INT_MAX) {
        return FRAME_CODEC_DECODE;
    }
    const int used = explore_sensor_frame_t_decode(data, 0, (int)size, out);
    if (used < 0) {
        memset(out, 0, sizeof *out);
        return FRAME_CODEC_DECODE;
    }
    explore_sensor_frame_t_decode_cleanup(out); /* fixed arrays: frees nothing, keeps the fields */
    return (size_t)used == size ? FRAME_CODEC_OK : FRAME_CODEC_TRAILING;
}

frame_codec_result_t frame_codec_to_core(const explore_sensor_frame_t *in, sensor_frame_t *out)
{
    memset(out, 0, sizeof *out);
    out->seq = (uint32_t)((uint64_t)in->seq & 0xffffffffu);
    if (in->seq < 0 || in->seq > (int64_t)UINT32_MAX) {
        return FRAME_CODEC_SEQ;
    }
    if (in->utime < 0) {
        return FRAME_CODEC_UTIME;
    }

    const double odom[3] = {in->dx_m, in->dy_m, in->dtheta_rad};
    if (!all_finite(odom, 3)) {
        return FRAME_CODEC_NOT_FINITE;
    }
    if (fabs(in->dx_m) > FRAME_CODEC_MAX_LENGTH_M || fabs(in->dy_m) > FRAME_CODEC_MAX_LENGTH_M ||
        fabs(in->dtheta_rad) > PI_RAD) {
        return FRAME_CODEC_ODOMETRY;
    }

    frame_codec_result_t r = convert_range_ring(in, out);
    if (r == FRAME_CODEC_OK) {
        if (in->obs_count < 0 || in->obs_count > EXPLORE_MAX_OBSERVATIONS) {
            r = FRAME_CODEC_OBS_COUNT;
        }
        for (int16_t i = 0; r == FRAME_CODEC_OK && i < in->obs_count; ++i) {
            r = convert_observation(&in->obs[i], &out->obs[i]);
        }
    }
    if (r != FRAME_CODEC_OK) {
        uint32_t seq = out->seq;
        memset(out, 0, sizeof *out);
        out->seq = seq;
        return r;
    }

    out->utime = in->utime;
    out->odom_dx_mm = frame_codec_m_to_mm(in->dx_m);
    out->odom_dy_mm = frame_codec_m_to_mm(in->dy_m);
    out->odom_dtheta_bam = frame_codec_rad_to_bam(in->dtheta_rad);
    out->bumper = in->bumper != 0;
    out->obs_count = (uint8_t)in->obs_count;
    return FRAME_CODEC_OK;
}

bool frame_codec_peek_seq(const void *data, size_t size, int64_t *seq, int64_t *utime)
{
    /* Wire layout (LCM): 8-byte fingerprint, then the fields in order: seq, utime (int64,
     * big-endian). */
    int64_t head[3];
    if (data == NULL || size < sizeof head) {
        return false;
    }
    if (__int64_t_decode_array(data, 0, (int)sizeof head, head, 3) < 0) {
        return false;
    }
    if (head[0] != __explore_sensor_frame_t_get_hash()) {
        return false;
    }
    *seq = head[1];
    *utime = head[2];
    return true;
}

void frame_codec_cmd_to_wire(const motion_cmd_t *in, int64_t utime, explore_motion_cmd_t *out)
{
    memset(out, 0, sizeof *out);
    out->seq = (int64_t)in->seq;
    out->utime = utime;
    out->v_m_s = (double)in->v_mm_s / MM_PER_M;
    out->omega_rad_s = (double)in->omega_bam_s * RAD_PER_BAM;
    out->state = (int8_t)in->state;
    out->frame_status = EXPLORE_MOTION_CMD_T_FRAME_OK;
    out->reject_reason = (int8_t)FRAME_CODEC_OK;
    out->packets_rejected = 0;
}

void frame_codec_stop(int64_t seq, int64_t utime, uint8_t state, int8_t frame_status,
                      explore_motion_cmd_t *out)
{
    memset(out, 0, sizeof *out);
    out->seq = seq;
    out->utime = utime;
    out->v_m_s = 0.0;
    out->omega_rad_s = 0.0;
    out->state = (int8_t)state;
    out->frame_status = frame_status;
    out->reject_reason = (int8_t)FRAME_CODEC_OK;
}

void frame_codec_stop_cmd(int64_t seq, int64_t utime, uint8_t state, frame_codec_result_t reason,
                          explore_motion_cmd_t *out)
{
    frame_codec_stop(seq, utime, state, EXPLORE_MOTION_CMD_T_FRAME_REJECTED_BRIDGE, out);
    out->reject_reason = (int8_t)reason;
}

const char *frame_codec_result_name(frame_codec_result_t result)
{
    switch (result) {
    case FRAME_CODEC_OK: return "ok";
    case FRAME_CODEC_DECODE: return "decode";
    case FRAME_CODEC_NOT_FINITE: return "not_finite";
    case FRAME_CODEC_SEQ: return "seq";
    case FRAME_CODEC_UTIME: return "utime";
    case FRAME_CODEC_ODOMETRY: return "odometry";
    case FRAME_CODEC_RANGE_COUNT: return "range_count";
    case FRAME_CODEC_RANGE_MAX: return "range_max";
    case FRAME_CODEC_BEAM: return "beam";
    case FRAME_CODEC_OBS_COUNT: return "obs_count";
    case FRAME_CODEC_OBS_ID: return "obs_id";
    case FRAME_CODEC_OBS_RANGE: return "obs_range";
    case FRAME_CODEC_OBS_ANGLE: return "obs_angle";
    case FRAME_CODEC_TRAILING: return "trailing";
    case FRAME_CODEC_RESULT_COUNT: break;
    }
    return "unknown";
}

const char *frame_codec_control(const void *data, size_t size, explore_control_t *out)
{
    memset(out, 0, sizeof *out);
    if (size > (size_t)INT32_MAX) {
        return "not a control_t";
    }
    const int n = explore_control_t_decode(data, 0, (int)size, out);
    if (n < 0) {
        explore_control_t_decode_cleanup(out); /* what it decoded before it failed (the rest is zero) */
        memset(out, 0, sizeof *out);
        return "not a control_t";
    }
    const char *why = (size_t)n != size ? "bytes after the control_t"
                      : (out->seq < 0 || out->seq > (int64_t)UINT32_MAX) ? "seq outside 0..2^32-1" : NULL;
    if (why != NULL) {
        explore_control_t_decode_cleanup(out);
        memset(out, 0, sizeof *out);
    }
    return why;
}

bool frame_codec_control_from(const explore_control_t *c, const char *source)
{
    return c->source != NULL && source != NULL && strcmp(c->source, source) == 0;
}
