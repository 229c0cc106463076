/*
 * frame_stream.c — reading and writing the frame stream of fuzz_explorer_step (frame_stream.h).
 */
#include "frame_stream.h"

#include <string.h>

frame_stream_header_t frame_stream_read_header(fuzz_reader_t *r)
{
    frame_stream_header_t h;
    h.mode = fuzz_u8(r);
    h.options = fuzz_u8(r);
    h.search_target = fuzz_u16(r);
    h.cruise_mm_s = fuzz_u16(r);
    h.robot_radius_mm = fuzz_u16(r);
    h.standoff_mm = fuzz_u16(r);
    h.period_us = fuzz_u32(r);
    return h;
}

explorer_def_t frame_stream_def(const frame_stream_header_t *h)
{
    explorer_def_t d = explorer_default_def();
    d.mode = (explorer_mode_t)(h->mode % 3u);
    d.search_target = h->search_target;
    if (h->cruise_mm_s != 0u) {
        d.cruise_mm_s = h->cruise_mm_s;
    }
    if (h->robot_radius_mm != 0u) {
        d.robot_radius_mm = h->robot_radius_mm;
    }
    if (h->standoff_mm != 0u) {
        d.standoff_mm = h->standoff_mm;
    }
    if (h->period_us != 0u) {
        d.period_us = h->period_us;
    }
    return d;
}

frame_stream_t frame_stream_start(const explorer_def_t *def)
{
    frame_stream_t s;
    s.last_seq = UINT32_MAX;
    s.last_utime = 0;
    s.period_us = def->period_us;
    return s;
}

void frame_stream_read_frame(fuzz_reader_t *r, frame_stream_t *s, sensor_frame_t *f)
{
    memset(f, 0, sizeof *f);
    const uint8_t flags = fuzz_u8(r);
    f->bumper = (flags & FRAME_STREAM_BUMPER) != 0u;
    f->seq = (flags & FRAME_STREAM_SEQ) != 0u ? fuzz_u32(r) : s->last_seq + 1u;
    if ((flags & FRAME_STREAM_UTIME) != 0u) {
        f->utime = fuzz_i64(r);
    } else {
        /* in unsigned arithmetic: a stream near INT64_MAX wraps instead of overflowing */
        uint64_t t = (uint64_t)s->last_utime + s->period_us;
        memcpy(&f->utime, &t, sizeof t);
    }
    if ((flags & FRAME_STREAM_WIDE_ODOM) != 0u) {
        f->odom_dx_mm = fuzz_i32(r);
        f->odom_dy_mm = fuzz_i32(r);
    } else {
        f->odom_dx_mm = fuzz_i16(r);
        f->odom_dy_mm = fuzz_i16(r);
    }
    f->odom_dtheta_bam = fuzz_i16(r);
    f->range_count = fuzz_u8(r);
    f->range_max_mm = fuzz_u16(r);
    const uint32_t beams = f->range_count < EXPLORE_MAX_RANGE_BEAMS ? f->range_count : EXPLORE_MAX_RANGE_BEAMS;
    for (uint32_t i = 0; i < beams; ++i) {
        f->range_mm[i] = fuzz_u16(r);
    }
    f->obs_count = fuzz_u8(r);
    const uint32_t obs = f->obs_count < EXPLORE_MAX_OBSERVATIONS ? f->obs_count : EXPLORE_MAX_OBSERVATIONS;
    for (uint32_t i = 0; i < obs; ++i) {
        landmark_obs_t *o = &f->obs[i];
        o->id = fuzz_u16(r);
        o->range_mm = fuzz_i32(r);
        o->range_bound_mm = fuzz_i32(r);
        o->bearing_bam = fuzz_i16(r);
        o->bearing_bound_bam = fuzz_u16(r);
        o->heading_bam = fuzz_i16(r);
        o->heading_bound_bam = fuzz_u16(r);
    }
    s->last_seq = f->seq;
    s->last_utime = f->utime;
}

static int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

void frame_stream_wire_range(sensor_frame_t *f)
{
    if (f->utime < 0) {
        f->utime = 0;
    }
    f->odom_dx_mm = clamp_i32(f->odom_dx_mm, -FRAME_STREAM_WIRE_MAX_MM, FRAME_STREAM_WIRE_MAX_MM);
    f->odom_dy_mm = clamp_i32(f->odom_dy_mm, -FRAME_STREAM_WIRE_MAX_MM, FRAME_STREAM_WIRE_MAX_MM);
    if (f->range_count > EXPLORE_MAX_RANGE_BEAMS) {
        f->range_count = EXPLORE_MAX_RANGE_BEAMS;
    }
    if (f->range_count == 0u) {
        f->range_max_mm = 0u;
        memset(f->range_mm, 0, sizeof f->range_mm);
    } else if (f->range_max_mm == 0u) {
        f->range_max_mm = 1u;
    }
    for (uint32_t i = 0; i < f->range_count; ++i) {
        if (f->range_mm[i] > f->range_max_mm) {
            f->range_mm[i] = f->range_max_mm;
        }
    }
    if (f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        f->obs_count = EXPLORE_MAX_OBSERVATIONS;
    }
    for (uint32_t i = 0; i < f->obs_count; ++i) {
        landmark_obs_t *o = &f->obs[i];
        o->range_mm = clamp_i32(o->range_mm, 0, FRAME_STREAM_WIRE_MAX_MM);
        o->range_bound_mm = clamp_i32(o->range_bound_mm, 0, FRAME_STREAM_WIRE_MAX_BOUND_MM);
        if (o->bearing_bound_bam > FRAME_STREAM_WIRE_MAX_ANGLE_BOUND_BAM) {
            o->bearing_bound_bam = (uint16_t)FRAME_STREAM_WIRE_MAX_ANGLE_BOUND_BAM;
        }
        if (o->heading_bound_bam > FRAME_STREAM_WIRE_MAX_ANGLE_BOUND_BAM) {
            o->heading_bound_bam = (uint16_t)FRAME_STREAM_WIRE_MAX_ANGLE_BOUND_BAM;
        }
    }
}

/* ---- writing ------------------------------------------------------------------------------ */

static uint8_t *put_u8(uint8_t *p, uint8_t v)
{
    *p = v;
    return p + 1;
}

static uint8_t *put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    return p + 2;
}

static uint8_t *put_u32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; ++i) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
    return p + 4;
}

static uint8_t *put_u64(uint8_t *p, uint64_t v)
{
    p = put_u32(p, (uint32_t)v);
    return put_u32(p, (uint32_t)(v >> 32));
}

static uint8_t *put_i16(uint8_t *p, int16_t v)
{
    uint16_t u;
    memcpy(&u, &v, sizeof u);
    return put_u16(p, u);
}

static uint8_t *put_i32(uint8_t *p, int32_t v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return put_u32(p, u);
}

size_t frame_stream_put_header(const frame_stream_header_t *h, uint8_t *out)
{
    uint8_t *p = out;
    p = put_u8(p, h->mode);
    p = put_u8(p, h->options);
    p = put_u16(p, h->search_target);
    p = put_u16(p, h->cruise_mm_s);
    p = put_u16(p, h->robot_radius_mm);
    p = put_u16(p, h->standoff_mm);
    p = put_u32(p, h->period_us);
    return (size_t)(p - out);
}

size_t frame_stream_put_frame(frame_stream_t *s, const sensor_frame_t *f, uint8_t *out)
{
    uint8_t flags = f->bumper ? FRAME_STREAM_BUMPER : 0u;
    const bool seq_follows = f->seq != s->last_seq + 1u;
    const bool utime_follows = (uint64_t)f->utime != (uint64_t)s->last_utime + s->period_us;
    const bool wide = f->odom_dx_mm < INT16_MIN || f->odom_dx_mm > INT16_MAX ||
                      f->odom_dy_mm < INT16_MIN || f->odom_dy_mm > INT16_MAX;
    flags |= seq_follows ? FRAME_STREAM_SEQ : 0u;
    flags |= utime_follows ? FRAME_STREAM_UTIME : 0u;
    flags |= wide ? FRAME_STREAM_WIDE_ODOM : 0u;
    uint8_t *p = out;
    p = put_u8(p, flags);
    if (seq_follows) {
        p = put_u32(p, f->seq);
    }
    if (utime_follows) {
        uint64_t t;
        memcpy(&t, &f->utime, sizeof t);
        p = put_u64(p, t);
    }
    if (wide) {
        p = put_i32(p, f->odom_dx_mm);
        p = put_i32(p, f->odom_dy_mm);
    } else {
        p = put_i16(p, (int16_t)f->odom_dx_mm);
        p = put_i16(p, (int16_t)f->odom_dy_mm);
    }
    p = put_i16(p, f->odom_dtheta_bam);
    p = put_u8(p, f->range_count);
    p = put_u16(p, f->range_max_mm);
    const uint32_t beams = f->range_count < EXPLORE_MAX_RANGE_BEAMS ? f->range_count : EXPLORE_MAX_RANGE_BEAMS;
    for (uint32_t i = 0; i < beams; ++i) {
        p = put_u16(p, f->range_mm[i]);
    }
    p = put_u8(p, f->obs_count);
    const uint32_t obs = f->obs_count < EXPLORE_MAX_OBSERVATIONS ? f->obs_count : EXPLORE_MAX_OBSERVATIONS;
    for (uint32_t i = 0; i < obs; ++i) {
        const landmark_obs_t *o = &f->obs[i];
        p = put_u16(p, o->id);
        p = put_i32(p, o->range_mm);
        p = put_i32(p, o->range_bound_mm);
        p = put_i16(p, o->bearing_bam);
        p = put_u16(p, o->bearing_bound_bam);
        p = put_i16(p, o->heading_bam);
        p = put_u16(p, o->heading_bound_bam);
    }
    s->last_seq = f->seq;
    s->last_utime = f->utime;
    return (size_t)(p - out);
}
