/*
 * explorer_control.c — what an operator may tell the explorer, and what survives a restart.
 *
 * Commands (explorer_control): explore, search, pause and resume, stop, return home, estop and
 * reset, each with a sequence number that must come after the last command's, each answered
 * (accepted, or refused with the reason) in explorer_control_status. They take effect from the
 * next step: pause and estop hold the robot still while perception goes on (the maps keep
 * what the sensors say); estop is latched and refuses everything but reset, which leaves the
 * robot held as after pause.
 *
 * Home is the start: until a landmark's pose is known the start is carried by odometry from the
 * robot's first frame; at the first landmark with a pose box the start is placed in that
 * landmark's frame, once, with how far off it may be. Return home is then travel like any other
 * (the place graph to that landmark's places, its local map from there), to within
 * lookout_reach_mm of the start by the relational map, and then DONE; the distance and its bound
 * are reported all along.
 *
 * Snapshots (explorer_snapshot_save / _load) are the state's bytes with a header and a CRC-32:
 * the state holds no pointers, so the same build restores it anywhere. A snapshot is checked whole
 * before anything is written: one of another format, capacities, settings, a corrupt or a
 * truncated one is refused and the explorer left as it was.
 */
#include <string.h>

#include "explore/explorer.h"
#include "geom.h"
#include "imath.h"
#include "trig.h"
#include "explorer_internal.h"

static bool seq_after(uint32_t seq, uint32_t last)
{
    const uint32_t d = seq - last;
    return d != 0u && d < 0x80000000u;
}

static explorer_control_result_t take(explorer_impl_t *ex, uint32_t cmd, int32_t arg)
{
    explorer_control_status_t *c = &ex->ctl;
    if (cmd < EXPLORER_CTL_EXPLORE || cmd > EXPLORER_CTL_RESET) {
        return EXPLORER_CTL_REFUSED_UNKNOWN;
    }
    if (c->estop && cmd != EXPLORER_CTL_RESET) {
        return EXPLORER_CTL_REFUSED_ESTOP;
    }
    if (cmd == EXPLORER_CTL_ESTOP) {
        c->estop = 1;
        return EXPLORER_CTL_ACCEPTED;
    }
    if (cmd == EXPLORER_CTL_RESET) {
        if (!c->estop) {
            return EXPLORER_CTL_REFUSED_STATE;
        }
        c->estop = 0;
        c->paused = 1; /* held still: resume (or another command) moves it again */
        return EXPLORER_CTL_ACCEPTED;
    }
    if (!ex->have_frame) {
        return EXPLORER_CTL_REFUSED_STATE; /* nothing to act on before the first frame */
    }
    switch ((explorer_control_cmd_t)cmd) {
    case EXPLORER_CTL_PAUSE:
        c->paused = 1;
        return EXPLORER_CTL_ACCEPTED;
    case EXPLORER_CTL_RESUME:
        if (!c->paused) {
            return EXPLORER_CTL_REFUSED_STATE;
        }
        c->paused = 0;
        return EXPLORER_CTL_ACCEPTED;
    case EXPLORER_CTL_SEARCH:
        if (arg < 1 || !ex_landmark_id_ok((uint32_t)arg)) {
            return EXPLORER_CTL_REFUSED_ARG;
        }
        ex->def.mode = EXPLORER_MODE_SEARCH;
        ex->def.search_target = (uint16_t)arg;
        ex->search_result = EXPLORER_SEARCH_NONE;
        break;
    case EXPLORER_CTL_EXPLORE:
        ex->def.mode = EXPLORER_MODE_EXPLORE;
        ex->search_result = EXPLORER_SEARCH_NONE;
        break;
    case EXPLORER_CTL_STOP:
        for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
            if (ex->lm[k].state == EXPLORER_LANDMARK_SEEN) {
                ex->lm[k].reason = EXPLORER_REASON_STOPPED; /* still to visit, left so */
            }
        }
        c->stopped = 1;
        c->paused = 0;
        c->home = EXPLORER_HOME_NONE;
        ex->target = MAPS_NO_SLOT;
        ex->route.mode = EXPLORER_TRAVEL_NONE;
        explorer_set_state(ex, EXPLORER_STATE_DONE);
        return EXPLORER_CTL_ACCEPTED;
    case EXPLORER_CTL_RETURN_HOME:
        if (ex->home_slot == MAPS_NO_SLOT) {
            return EXPLORER_CTL_REFUSED_NO_HOME;
        }
        c->paused = 0;
        c->stopped = 0;
        c->home = EXPLORER_HOME_GOING;
        memset(&ex->route, 0, sizeof ex->route);
        ex->frontier_slot = MAPS_NO_SLOT;
        ex->target = ex->home_slot;
        ex->travel_frames = 0;
        ex->bug_following = 0;
        ex->bug_hits = 0;
        explorer_set_state(ex, EXPLORER_STATE_TRAVEL);
        explorer_plan_route(ex);
        return EXPLORER_CTL_ACCEPTED;
    default:
        return EXPLORER_CTL_REFUSED_UNKNOWN;
    }
    /* explore or search: (again) from selection, whatever it was doing */
    c->paused = 0;
    c->stopped = 0;
    c->home = EXPLORER_HOME_NONE;
    ex->target = MAPS_NO_SLOT;
    ex->route.mode = EXPLORER_TRAVEL_NONE;
    ex->frontier_dry = 0;
    for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
        if (ex->lm[k].state == EXPLORER_LANDMARK_SEEN && ex->lm[k].reason == EXPLORER_REASON_STOPPED) {
            ex->lm[k].reason = EXPLORER_REASON_NONE;
        }
    }
    explorer_set_state(ex, EXPLORER_STATE_SELECT);
    return EXPLORER_CTL_ACCEPTED;
}

explore_status_t explorer_control(explorer_t *handle, uint32_t seq, uint32_t cmd, int32_t arg,
                                  explorer_control_result_t *result)
{
    explorer_impl_t *ex = explorer_impl(handle);
    if (ex == NULL || result == NULL) {
        return EXPLORE_ERR_ARG;
    }
    explorer_control_status_t *c = &ex->ctl;
    explorer_control_result_t r;
    const bool answered_before = (uint64_t)c->accepted + c->refused != 0u; /* then last_seq holds one */
    if (answered_before && !seq_after(seq, c->last_seq)) {
        r = EXPLORER_CTL_REFUSED_SEQ; /* a replay: answered, but it does not move the sequence on */
    } else {
        r = take(ex, cmd, arg);
        c->last_seq = seq;
    }
    c->last_cmd = (uint8_t)(cmd <= 255u ? cmd : 0u);
    c->last_result = (uint8_t)r;
    if (r == EXPLORER_CTL_ACCEPTED) {
        c->accepted++;
    } else {
        c->refused++;
    }
    *result = r;
    return EXPLORE_OK;
}

const explorer_control_status_t *explorer_control_status(const explorer_t *handle)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    return ex == NULL ? NULL : &ex->ctl;
}

bool ex_control_holds(const explorer_impl_t *ex)
{
    return ex->ctl.estop != 0u || ex->ctl.paused != 0u;
}

/* The robot's pose box middle in slot k's frame. */
static void robot_mid(const explorer_impl_t *ex, uint8_t k, int32_t *x, int32_t *y, int32_t *th)
{
    const ipose_t *p = &ex->lm[k].track.pose;
    *x = interval_mid(p->x);
    *y = interval_mid(p->y);
    *th = interval_mid(p->theta);
}

static int32_t half_diagonal(const ipose_t *p)
{
    return (int32_t)imath_hypot_mm((int64_t)interval_width(p->x) / 2, (int64_t)interval_width(p->y) / 2);
}

void ex_home_track(explorer_impl_t *ex, const sensor_frame_t *f)
{
    if (ex->home_slot == MAPS_NO_SLOT) {
        /* the start carried by odometry until a landmark's frame can hold it */
        int64_t dx, dy;
        imath_rotate_q15(trig_cos(ex->start_th_bam), trig_sin(ex->start_th_bam), f->odom_dx_mm, f->odom_dy_mm, &dx,
                         &dy);
        ex->start_x_mm = imath_add_sat_i32(ex->start_x_mm, dx);
        ex->start_y_mm = imath_add_sat_i32(ex->start_y_mm, dy);
        ex->start_th_bam = trig_wrap_bam(ex->start_th_bam + f->odom_dtheta_bam);
        for (uint32_t k = 0; k < ex->maps.landmark_count; ++k) {
            if (!ex->lm[k].in_view || !ex->lm[k].track.valid) {
                continue;
            }
            int32_t x, y, th;
            robot_mid(ex, (uint8_t)k, &x, &y, &th);
            /* the start in the robot frame is -R(-θs)(xs, ys); in k's frame p + R(θ - θs)(-xs, -ys) */
            const int32_t a = trig_wrap_bam(th - ex->start_th_bam);
            int64_t sx, sy;
            imath_rotate_q15(trig_cos(a), trig_sin(a), -(int64_t)ex->start_x_mm, -(int64_t)ex->start_y_mm, &sx, &sy);
            ex->home_pt.x_mm = imath_add_sat_i32(x, sx);
            ex->home_pt.y_mm = imath_add_sat_i32(y, sy);
            ex->home_slot = (uint8_t)k;
            ex->home_pt_bound_mm = half_diagonal(&ex->lm[k].track.pose);
            ex->ctl.home_known = 1;
            ex->ctl.home_id = (uint16_t)maps_landmark_id(&ex->maps, (uint8_t)k);
            break;
        }
        if (ex->home_slot == MAPS_NO_SLOT) {
            return;
        }
    }
    const explorer_landmark_t *h = &ex->lm[ex->home_slot];
    if (h->track.valid) {
        int32_t x, y, th;
        robot_mid(ex, ex->home_slot, &x, &y, &th);
        ex->ctl.home_dist_mm = (int32_t)imath_hypot_mm((int64_t)ex->home_pt.x_mm - x, (int64_t)ex->home_pt.y_mm - y);
        ex->ctl.home_bound_mm = imath_add_sat_i32(half_diagonal(&h->track.pose), ex->home_pt_bound_mm);
    } else {
        ex->ctl.home_dist_mm = -1;
        ex->ctl.home_bound_mm = 0;
    }
}

/* The start as a goal in the home landmark's grid: its cell and the cells beside it. */
static bool home_goal(explorer_impl_t *ex, uint8_t *goal)
{
    uint16_t cell;
    memset(goal, 0, GRID_PLAN_CELL_BYTES);
    if (polar_point_to_cell(&ex->maps.geom, ex->home_pt, &cell) != EXPLORE_OK) {
        return false;
    }
    imath_bit_set(goal, cell);
    for (uint32_t d = 0; d < 4u; ++d) {
        uint16_t nb;
        if (polar_cell_neighbor(cell, (polar_dir_t)d, &nb)) {
            imath_bit_set(goal, nb);
        }
    }
    return true;
}

static bool plan_home(explorer_impl_t *ex, uint16_t from)
{
    ex->route.have_path = 0;
    return home_goal(ex, ex->route.goal) && ex_local_plan(ex, ex->home_slot, from, ex->route.goal);
}

nav_cmd_t explorer_home_step(explorer_impl_t *ex, const sensor_frame_t *f)
{
    const explorer_tuning_t *tu = &ex->def.tuning;
    const nav_cmd_t stop = {0, 0};
    const uint8_t h = ex->home_slot;
    explorer_landmark_t *t = &ex->lm[h];
    explorer_route_t *r = &ex->route;
    if (++ex->travel_frames > (uint32_t)tu->travel_total_max_frames) {
        ex->ctl.home = EXPLORER_HOME_FAILED;
        ex->target = MAPS_NO_SLOT;
        explorer_set_state(ex, EXPLORER_STATE_DONE);
        return stop;
    }
    if (!t->track.valid && ex->travel_frames % (uint32_t)tu->carry_every_frames == 0u) {
        ex_carry_track(ex, h);
    }
    if (t->track.valid) {
        int32_t x, y, th;
        robot_mid(ex, h, &x, &y, &th);
        const int64_t vx = (int64_t)ex->home_pt.x_mm - x, vy = (int64_t)ex->home_pt.y_mm - y;
        const int32_t dist = (int32_t)imath_hypot_mm(vx, vy);
        if (dist <= tu->lookout_reach_mm) {
            ex->ctl.home = EXPLORER_HOME_ARRIVED;
            ex->target = MAPS_NO_SLOT;
            r->mode = EXPLORER_TRAVEL_NONE;
            explorer_set_state(ex, EXPLORER_STATE_DONE);
            return stop;
        }
        geom_point_t pt;
        uint16_t cell;
        if (ex_robot_cell(ex, h, &pt, &cell)) {
            /* in the home landmark's grid: a local plan to the start, kept until blocked */
            if (r->mode != EXPLORER_TRAVEL_HOME) {
                r->mode = EXPLORER_TRAVEL_HOME;
                r->local_tries = 0;
                r->have_path = 0;
            }
            if (!r->have_path && (int32_t)r->local_tries <= tu->local_tries_max) {
                r->local_tries++;
                (void)plan_home(ex, cell);
            }
            if (r->have_path) {
                uint16_t wp = r->waypoint;
                (void)grid_plan_next_waypoint(&r->path, r->waypoint, pt, (uint32_t)tu->waypoint_reach_mm, &wp);
                r->waypoint = wp;
                if (wp < r->path.count) {
                    const geom_point_t w = r->path.points[wp];
                    if (!ex_waypoint_blocked(ex, f, h, pt, w)) {
                        return ex_go_to_point(ex, h, w);
                    }
                    ex->travel_counters.local_replans++;
                }
                r->have_path = 0; /* blocked, or at the end of a path cut short: plan again next step */
                return nav_follow_right(&ex->nav, f);
            }
        }
        /* no plan through the grid: straight for the start, round what is in the way */
        const int32_t d = dist;
        int64_t dx, dy;
        imath_rotate_q15(trig_cos(th), -trig_sin(th), vx, vy, &dx, &dy);
        return explorer_reactive_travel(ex, f, d, geom_atan2_bam((int32_t)dy, (int32_t)dx));
    }
    /* the home landmark out of sight: along the place-graph plan to its places, else by its
     * point estimate */
    nav_cmd_t planned;
    if (r->mode == EXPLORER_TRAVEL_PLANNED && explorer_follow_route(ex, f, &planned)) {
        return planned;
    }
    int32_t dx = 0, dy = 0;
    if (nav_track_estimate_to_robot(&t->track, ex->home_pt.x_mm, ex->home_pt.y_mm, &dx, &dy)) {
        return explorer_reactive_travel(ex, f, (int32_t)imath_hypot_mm(dx, dy), geom_atan2_bam(dy, dx));
    }
    return explorer_wander(ex, f); /* nothing to go by: until a landmark shows */
}

/* ---- snapshots ------------------------------------------------------------------------- */

static const uint8_t snapshot_magic[4] = {'E', 'X', 'S', 'N'};
static void put_u16(uint8_t *p, uint32_t v);
static void put_u32(uint8_t *p, uint32_t v);
static uint32_t layout_id(void);

/* CRC-32 four bits at a time: crc_nibble[k] is the remainder of k (a 64-byte table, about four
 * times the speed of bit by bit: a whole snapshot is some 10^6 instructions on a Cortex-M4). */
static const uint32_t crc_nibble[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
    0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};

uint32_t explorer_crc32(uint32_t crc, const uint8_t *p, uint32_t n)
{
    crc = ~crc;
    for (uint32_t i = 0; i < n; ++i) {
        crc ^= p[i];
        crc = (crc >> 4) ^ crc_nibble[crc & 15u];
        crc = (crc >> 4) ^ crc_nibble[crc & 15u];
    }
    return ~crc;
}

void explorer_snapshot_header(const explorer_t *handle, uint8_t *out)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    memcpy(out, snapshot_magic, 4);
    put_u16(out + 4, EXPLORER_SNAPSHOT_VERSION);
    put_u16(out + 6, EXPLORER_SNAPSHOT_HEADER_BYTES);
    put_u32(out + 8, layout_id());
    put_u32(out + 12, (uint32_t)sizeof(explorer_t));
    put_u32(out + 16, ex != NULL ? ex->counters.frames : 0u);
    put_u32(out + 20, 0u);
}

static void put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    put_u16(p, v);
    put_u16(p + 2, v >> 16);
}

static uint32_t get_u16(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
}

static uint32_t get_u32(const uint8_t *p)
{
    return get_u16(p) | (get_u16(p + 2) << 16);
}

/* A digest of what a state's bytes mean: its size and the core's capacities. */
static uint32_t layout_id(void)
{
    const uint32_t v[] = {(uint32_t)sizeof(explorer_impl_t), (uint32_t)sizeof(explorer_t), EXPLORE_MAX_LANDMARKS,
                          EXPLORE_GRID_RINGS, EXPLORE_GRID_SECTORS, EXPLORE_MAX_PLACES, EXPLORE_MAX_EDGES,
                          EXPLORE_MAX_RELATIONS, EXPLORE_MAX_PLAN_STEPS, EXPLORE_MAX_WAYPOINTS,
                          EXPLORE_MAX_FRONTIER_TRIED, EXPLORE_MAX_PLACES_PER_LANDMARK};
    uint8_t b[sizeof v];
    for (uint32_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        put_u32(&b[4u * i], v[i]);
    }
    return explorer_crc32(0u, b, (uint32_t)sizeof b);
}

explore_status_t explorer_snapshot_save(const explorer_t *handle, uint8_t *buf, uint32_t cap)
{
    const explorer_impl_t *ex = explorer_impl_const(handle);
    if (ex == NULL || buf == NULL || cap < EXPLORER_SNAPSHOT_BYTES) {
        return EXPLORE_ERR_ARG;
    }
    explorer_snapshot_header(handle, buf);
    memcpy(buf + EXPLORER_SNAPSHOT_HEADER_BYTES, handle, sizeof(explorer_t));
    const uint32_t body = EXPLORER_SNAPSHOT_HEADER_BYTES + (uint32_t)sizeof(explorer_t);
    put_u32(buf + body, explorer_crc32(0u, buf, body));
    return EXPLORE_OK;
}

/* The settings a snapshot's state was made with must be the ones given where they shape the
 * state: the maps' layout, the robot, its speed and period, the odometry bounds. */
static bool same_def(const explorer_def_t *a, const explorer_def_t *b)
{
    return a->maps.geometry.outer_radius_mm == b->maps.geometry.outer_radius_mm &&
           a->maps.geometry.first_ring_mm == b->maps.geometry.first_ring_mm &&
           a->robot_radius_mm == b->robot_radius_mm && a->standoff_mm == b->standoff_mm &&
           a->cruise_mm_s == b->cruise_mm_s && a->period_us == b->period_us &&
           a->odom.trans_permille == b->odom.trans_permille && a->odom.trans_mm == b->odom.trans_mm &&
           a->odom.rot_permille == b->odom.rot_permille && a->odom.rot_bam_per_m == b->odom.rot_bam_per_m &&
           a->odom.rot_bam == b->odom.rot_bam;
}

explore_status_t explorer_snapshot_load(explorer_t *handle, const explorer_def_t *def, const uint8_t *buf, uint32_t len,
                                        explorer_snapshot_error_t *why)
{
    explorer_snapshot_error_t e;
    if (handle == NULL || def == NULL || buf == NULL) {
        return EXPLORE_ERR_ARG;
    }
    const uint32_t body = EXPLORER_SNAPSHOT_HEADER_BYTES + (uint32_t)sizeof(explorer_t);
    /* the first failure, in this order: what the header says before what the bytes hold */
    e = len < EXPLORER_SNAPSHOT_HEADER_BYTES ? EXPLORER_SNAPSHOT_TRUNCATED : EXPLORER_SNAPSHOT_OK;
    if (e == EXPLORER_SNAPSHOT_OK && memcmp(buf, snapshot_magic, 4) != 0) {
        e = EXPLORER_SNAPSHOT_MAGIC;
    }
    if (e == EXPLORER_SNAPSHOT_OK &&
        (get_u16(buf + 4) != EXPLORER_SNAPSHOT_VERSION || get_u16(buf + 6) != EXPLORER_SNAPSHOT_HEADER_BYTES)) {
        e = EXPLORER_SNAPSHOT_VERSION_MISMATCH;
    }
    if (e == EXPLORER_SNAPSHOT_OK && (get_u32(buf + 8) != layout_id() || get_u32(buf + 12) != (uint32_t)sizeof(explorer_t))) {
        e = EXPLORER_SNAPSHOT_LAYOUT;
    }
    if (e == EXPLORER_SNAPSHOT_OK && len != EXPLORER_SNAPSHOT_BYTES) {
        e = EXPLORER_SNAPSHOT_TRUNCATED;
    }
    if (e == EXPLORER_SNAPSHOT_OK && explorer_crc32(0u, buf, body) != get_u32(buf + body)) {
        e = EXPLORER_SNAPSHOT_CRC;
    }
    if (e == EXPLORER_SNAPSHOT_OK) {
        /* the state's own settings, read where they lie in it (the state is this build's) */
        explorer_def_t stored;
        memcpy(&stored, buf + EXPLORER_SNAPSHOT_HEADER_BYTES + offsetof(explorer_impl_t, def), sizeof stored);
        if (!same_def(&stored, def)) {
            e = EXPLORER_SNAPSHOT_DEF;
        }
    }
    if (why != NULL) {
        *why = e;
    }
    if (e != EXPLORER_SNAPSHOT_OK) {
        return EXPLORE_ERR_BAD_INPUT;
    }
    memcpy(handle, buf + EXPLORER_SNAPSHOT_HEADER_BYTES, sizeof(explorer_t));
    return EXPLORE_OK;
}

const char *explorer_snapshot_error_name(explorer_snapshot_error_t e)
{
    switch (e) {
    case EXPLORER_SNAPSHOT_OK: return "ok";
    case EXPLORER_SNAPSHOT_TRUNCATED: return "truncated";
    case EXPLORER_SNAPSHOT_MAGIC: return "not a snapshot";
    case EXPLORER_SNAPSHOT_VERSION_MISMATCH: return "another format version";
    case EXPLORER_SNAPSHOT_LAYOUT: return "another core layout (capacities or state size)";
    case EXPLORER_SNAPSHOT_CRC: return "corrupt (CRC mismatch)";
    case EXPLORER_SNAPSHOT_DEF: return "made with other settings";
    default: return "unknown";
    }
}
