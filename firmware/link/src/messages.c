/*
 * messages.c — the FRAME, CMD, HELLO and CONFIG payloads (docs/LINK.md, Payloads): fixed field
 * order, little-endian, no padding. Their byte layouts are given field by field in the
 * specification; the code below writes and reads the fields in that order.
 *
 * A decoder believes nothing it has not checked: the size must be exactly the message's (for a
 * FRAME, the one its counts give), counts must be within the core's capacities, and a field
 * whose values are a list (a bool, an enum) must hold one of them. Anything else is
 * LINK_ERR_PAYLOAD with the output zeroed, so a refused payload never reaches the core half
 * filled.
 */
#include <string.h>

#include "explore/link.h"

#include "link_wire.h"

/* ---- FRAME ------------------------------------------------------------------------------ */

/* seq u32, utime i64, odom dx i32, dy i32, dθ i16, bumper u8, range_max u16, range_count u8,
 * obs_count u8; then range_count beams (u16 each) and obs_count observations. */
#define FRAME_FIXED_BYTES 27u
#define FRAME_BEAM_BYTES 2u
/* id u16, range i32, range bound i32, bearing i16, bearing bound u16, heading i16, heading bound u16 */
#define FRAME_OBS_BYTES 18u
#define FRAME_MAX_BYTES \
    (FRAME_FIXED_BYTES + FRAME_BEAM_BYTES * EXPLORE_MAX_RANGE_BEAMS + FRAME_OBS_BYTES * EXPLORE_MAX_OBSERVATIONS)
#define FRAME_OFFSET_RANGE_COUNT 25u
#define FRAME_OFFSET_OBS_COUNT 26u

#if FRAME_MAX_BYTES > LINK_MAX_PAYLOAD
#error "LINK_MAX_PAYLOAD is too small for a FRAME at these capacities (EXPLORE_MAX_RANGE_BEAMS, EXPLORE_MAX_OBSERVATIONS)"
#endif
/* The counts cross as one byte each. */
#if EXPLORE_MAX_RANGE_BEAMS > 255 || EXPLORE_MAX_OBSERVATIONS > 255
#error "a FRAME's counts are one byte: EXPLORE_MAX_RANGE_BEAMS and EXPLORE_MAX_OBSERVATIONS must be at most 255"
#endif

static size_t frame_bytes(size_t beams, size_t obs)
{
    return FRAME_FIXED_BYTES + FRAME_BEAM_BYTES * beams + FRAME_OBS_BYTES * obs;
}

size_t link_frame_put(const sensor_frame_t *f, uint8_t *out, size_t cap)
{
    if (f == NULL || f->range_count > EXPLORE_MAX_RANGE_BEAMS || f->obs_count > EXPLORE_MAX_OBSERVATIONS) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_u32(&w, f->seq);
    link_put_i64(&w, f->utime);
    link_put_i32(&w, f->odom_dx_mm);
    link_put_i32(&w, f->odom_dy_mm);
    link_put_i16(&w, f->odom_dtheta_bam);
    link_put_u8(&w, f->bumper ? 1u : 0u);
    link_put_u16(&w, f->range_max_mm);
    link_put_u8(&w, f->range_count);
    link_put_u8(&w, f->obs_count);
    for (uint32_t k = 0; k < f->range_count; ++k) {
        link_put_u16(&w, f->range_mm[k]);
    }
    for (uint32_t k = 0; k < f->obs_count; ++k) {
        const landmark_obs_t *o = &f->obs[k];
        link_put_u16(&w, o->id);
        link_put_i32(&w, o->range_mm);
        link_put_i32(&w, o->range_bound_mm);
        link_put_i16(&w, o->bearing_bam);
        link_put_u16(&w, o->bearing_bound_bam);
        link_put_i16(&w, o->heading_bam);
        link_put_u16(&w, o->heading_bound_bam);
    }
    return link_writer_done(&w);
}

link_error_t link_frame_get(const uint8_t *in, size_t n, sensor_frame_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n < FRAME_FIXED_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    const uint8_t beams = in[FRAME_OFFSET_RANGE_COUNT];
    const uint8_t obs = in[FRAME_OFFSET_OBS_COUNT];
    if (beams > EXPLORE_MAX_RANGE_BEAMS || obs > EXPLORE_MAX_OBSERVATIONS || n != frame_bytes(beams, obs)) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    out->seq = link_get_u32(&r);
    out->utime = link_get_i64(&r);
    out->odom_dx_mm = link_get_i32(&r);
    out->odom_dy_mm = link_get_i32(&r);
    out->odom_dtheta_bam = link_get_i16(&r);
    const uint8_t bumper = link_get_u8(&r);
    out->bumper = bumper != 0;
    out->range_max_mm = link_get_u16(&r);
    out->range_count = link_get_u8(&r);
    out->obs_count = link_get_u8(&r);
    for (uint32_t k = 0; k < beams; ++k) {
        out->range_mm[k] = link_get_u16(&r);
    }
    for (uint32_t k = 0; k < obs; ++k) {
        landmark_obs_t *o = &out->obs[k];
        o->id = link_get_u16(&r);
        o->range_mm = link_get_i32(&r);
        o->range_bound_mm = link_get_i32(&r);
        o->bearing_bam = link_get_i16(&r);
        o->bearing_bound_bam = link_get_u16(&r);
        o->heading_bam = link_get_i16(&r);
        o->heading_bound_bam = link_get_u16(&r);
    }
    if (bumper > 1u || !link_reader_done(&r)) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    return LINK_OK;
}

/* ---- CMD -------------------------------------------------------------------------------- */

/* seq u32, v i32, ω i32, state u8, result u8, utime i64, step_ticks u32, work u32 */
#define CMD_BYTES 30u

size_t link_cmd_put(const link_cmd_t *c, uint8_t *out, size_t cap)
{
    if (c == NULL) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_u32(&w, c->cmd.seq);
    link_put_i32(&w, c->cmd.v_mm_s);
    link_put_i32(&w, c->cmd.omega_bam_s);
    link_put_u8(&w, c->cmd.state);
    link_put_u8(&w, c->result);
    link_put_i64(&w, c->utime);
    link_put_u32(&w, c->step_ticks);
    link_put_u32(&w, c->work);
    return link_writer_done(&w);
}

link_error_t link_cmd_get(const uint8_t *in, size_t n, link_cmd_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n != CMD_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    out->cmd.seq = link_get_u32(&r);
    out->cmd.v_mm_s = link_get_i32(&r);
    out->cmd.omega_bam_s = link_get_i32(&r);
    out->cmd.state = link_get_u8(&r);
    out->result = link_get_u8(&r);
    out->utime = link_get_i64(&r);
    out->step_ticks = link_get_u32(&r);
    out->work = link_get_u32(&r);
    if (!link_reader_done(&r) || out->cmd.state > (uint8_t)EXPLORER_STATE_FAULT ||
        out->result > (uint8_t)LINK_STEP_BAD_FRAME) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    return LINK_OK;
}

/* ---- HELLO ------------------------------------------------------------------------------ */

/* version u8, cpu u8, clock_hz u32, state_bytes u32, watchdog_ms u32 */
#define HELLO_BYTES 14u

size_t link_hello_put(const link_hello_t *h, uint8_t *out, size_t cap)
{
    if (h == NULL) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_u8(&w, h->version);
    link_put_u8(&w, h->cpu);
    link_put_u32(&w, h->clock_hz);
    link_put_u32(&w, h->state_bytes);
    link_put_u32(&w, h->watchdog_ms);
    return link_writer_done(&w);
}

#define CONTROL_BYTES 9u

size_t link_control_put(const link_control_t *c, uint8_t *out, size_t cap)
{
    if (c == NULL) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_u32(&w, c->seq);
    link_put_u8(&w, c->cmd);
    link_put_i32(&w, c->arg);
    return link_writer_done(&w);
}

link_error_t link_control_get(const uint8_t *in, size_t n, link_control_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n != CONTROL_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    out->seq = link_get_u32(&r);
    out->cmd = link_get_u8(&r);
    out->arg = link_get_i32(&r);
    if (!link_reader_done(&r)) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    return LINK_OK;
}

link_error_t link_hello_get(const uint8_t *in, size_t n, link_hello_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n != HELLO_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    out->version = link_get_u8(&r);
    out->cpu = link_get_u8(&r);
    out->clock_hz = link_get_u32(&r);
    out->state_bytes = link_get_u32(&r);
    out->watchdog_ms = link_get_u32(&r);
    if (!link_reader_done(&r) || out->cpu > LINK_CPU_CORTEX_M3) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    return LINK_OK;
}

/* ---- CONFIG ----------------------------------------------------------------------------- */

/* Every tunable of explorer_tuning_t, in declaration order (X-macro: one list for both ways). */
#define LINK_TUNING_FIELDS(X) \
    X(places_every_frames) X(pairs_every_frames) X(overlap_pct) X(start_place_near_mm) \
    X(unplanned_scale_pct) X(unplanned_charge_mm) X(travel_max_tries) X(travel_max_frames) \
    X(travel_total_max_frames) X(global_tries_max) X(local_tries_max) X(stage_max_frames) \
    X(waypoint_reach_mm) X(blocked_gap_mm) X(blocked_half_angle_bam) X(blocked_ahead_extra_mm) \
    X(bug_leave_margin_mm) X(bug_leave_path_mm) X(bug_clear_ahead_mm) X(bug_leave_bearing_bam) \
    X(wander_ahead_mm) X(blind_charge_mm) X(carry_every_frames) X(lookout_mm) X(lookout_step_mm) \
    X(lookout_reach_mm) X(looks_max) X(frontier_max_trips) X(frontier_trip_max_frames) \
    X(frontier_range_mm) X(frontier_tried_mm) X(frontier_min_mm) X(approach_extra_mm) \
    X(approach_max_frames) X(approach_contact_extra_mm) X(circuit_min_path_mm) \
    X(circuit_max_path_mm) X(circuit_close_mm) X(circuit_min_turn_bam) X(circuit_sure_turn_bam) \
    X(circuit_wall_from_bam) X(circuit_wall_to_bam) X(circuit_wall_range_pct) \
    X(circuit_wall_share_pct) X(circuit_lap_bam) X(circuit_max_attempts) X(inside_side_min_bam) \
    X(inside_side_max_bam) X(inside_beam_margin_mm) X(inside_beam_follow_pct) X(search_confirm)

#define LINK_ONE(field) +1 /* NOLINT(bugprone-macro-parentheses): a term of a sum, (+1) would not parse */
#define LINK_TUNING_COUNT (0 LINK_TUNING_FIELDS(LINK_ONE))

/* The list is the whole struct: a tunable added to explorer_tuning_t must be added above (and
 * the protocol version raised), or this does not build. The same for the odometry bounds and
 * the ring layout, written out below. */
typedef char link_check_tuning[(sizeof(explorer_tuning_t) == 4u * LINK_TUNING_COUNT) ? 1 : -1];
typedef char link_check_odom[(sizeof(explorer_odometry_bounds_t) == 4u * 5u) ? 1 : -1];
typedef char link_check_geometry[(sizeof(explorer_geometry_def_t) == 4u * 2u) ? 1 : -1];

/* mode, search_target, outer radius, first ring, robot radius, standoff, cruise, period, the
 * five odometry bounds, the tunables: 32 bits each. */
#define CONFIG_BYTES (4u * (13u + (size_t)LINK_TUNING_COUNT))
typedef char link_check_config_size[(CONFIG_BYTES <= LINK_MAX_PAYLOAD) ? 1 : -1];

size_t link_config_put(const explorer_def_t *d, uint8_t *out, size_t cap)
{
    if (d == NULL) {
        return 0;
    }
    link_writer_t w;
    link_writer_init(&w, out, cap);
    link_put_i32(&w, (int32_t)d->mode);
    link_put_i32(&w, (int32_t)d->search_target);
    link_put_i32(&w, d->maps.geometry.outer_radius_mm);
    link_put_i32(&w, d->maps.geometry.first_ring_mm);
    link_put_i32(&w, d->robot_radius_mm);
    link_put_i32(&w, d->standoff_mm);
    link_put_i32(&w, d->cruise_mm_s);
    link_put_u32(&w, d->period_us);
    link_put_i32(&w, d->odom.trans_permille);
    link_put_i32(&w, d->odom.trans_mm);
    link_put_i32(&w, d->odom.rot_permille);
    link_put_i32(&w, d->odom.rot_bam_per_m);
    link_put_i32(&w, d->odom.rot_bam);
#define LINK_PUT_TUNING(field) link_put_i32(&w, d->tuning.field);
    LINK_TUNING_FIELDS(LINK_PUT_TUNING)
#undef LINK_PUT_TUNING
    return link_writer_done(&w);
}

link_error_t link_config_get(const uint8_t *in, size_t n, explorer_def_t *out)
{
    if (out == NULL) {
        return LINK_ERR_PAYLOAD;
    }
    memset(out, 0, sizeof *out);
    if (in == NULL || n != CONFIG_BYTES) {
        return LINK_ERR_PAYLOAD;
    }
    link_reader_t r;
    link_reader_init(&r, in, n);
    const int32_t mode = link_get_i32(&r);
    const int32_t search_target = link_get_i32(&r);
    out->maps.geometry.outer_radius_mm = link_get_i32(&r);
    out->maps.geometry.first_ring_mm = link_get_i32(&r);
    out->robot_radius_mm = link_get_i32(&r);
    out->standoff_mm = link_get_i32(&r);
    out->cruise_mm_s = link_get_i32(&r);
    out->period_us = link_get_u32(&r);
    out->odom.trans_permille = link_get_i32(&r);
    out->odom.trans_mm = link_get_i32(&r);
    out->odom.rot_permille = link_get_i32(&r);
    out->odom.rot_bam_per_m = link_get_i32(&r);
    out->odom.rot_bam = link_get_i32(&r);
#define LINK_GET_TUNING(field) out->tuning.field = link_get_i32(&r);
    LINK_TUNING_FIELDS(LINK_GET_TUNING)
#undef LINK_GET_TUNING
    /* explorer_init judges the values; these two must first fit their fields: an enum holds
     * its enumerators for sure and nothing else, search_target is 16 bits. */
    const bool mode_ok = mode == (int32_t)EXPLORER_MODE_EXPLORE || mode == (int32_t)EXPLORER_MODE_SEARCH ||
                         mode == (int32_t)EXPLORER_MODE_HOLD;
    if (!link_reader_done(&r) || !mode_ok || search_target < 0 || search_target > 0xFFFF) {
        memset(out, 0, sizeof *out);
        return LINK_ERR_PAYLOAD;
    }
    out->mode = (explorer_mode_t)mode;
    out->search_target = (uint16_t)search_target;
    return LINK_OK;
}
