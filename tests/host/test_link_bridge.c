/*
 * test_link_bridge.c — explore-link's bridge (firmware/platform/host/link_bridge.c) against a
 * fake controller that runs a real explorer behind the serial link, and explore-firmware's
 * bridge (lcm_bridge.c) on LCM's in-process memq:// provider as the reference.
 *
 *   - the same sensor packets (a small simulated room: odometry, a range ring, two landmarks,
 *     and bad packets of every kind: not finite, truncated, garbage, a landmark id out of
 *     range, a repeated seq the core refuses) give the same explore.motion_cmd_t and
 *     explore.explorer_status_t bytes, in the same order, from both bridges;
 *   - explorer_status_t filled locally (telemetry_fill_status) and from a STATUS that crossed
 *     the link (link_status_put/get, telemetry_status_from_link) are the same bytes, in explore
 *     and in search mode;
 *   - a refused packet never crosses the link; the CONFIG written is the definition;
 *   - CMDs are matched by seq: a late or stray one is counted, not published; a watchdog stop is
 *     published only once a frame was stepped, as a stop; an unreadable frame and a frame without
 *     an answer get a FRAME_LINK_FAILED stop; every CMD reaches the costs callback;
 *   - HELLO and TEXT are decoded; damaged and foreign-version packets are refused and counted,
 *     a foreign version named;
 *   - the replay's comparison names the first differing field (a double by its bits);
 *   - socket addresses: unix paths, loopback TCP only.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include <lcm/lcm.h>

#include "explore/explorer.h"
#include "explore/link.h"
#include "explore_channels.h"
#include "explore_explorer_status_t.h"
#include "explore_motion_cmd_t.h"
#include "explore_sensor_frame_t.h"
#include "lcm_bridge.h"
#include "link_bridge.h"
#include "link_device.h"
#include "link_replay.h"
#include "telemetry.h"

#define PI 3.14159265358979323846

void explore_assert_fail(const char *file, int line, const char *expr)
{
    mock_assert(0, expr, file, line);
}

/* ---- captured messages ------------------------------------------------------------------ */

#define MAX_MESSAGES 1024
#define MAX_MESSAGE_BYTES 2048

typedef struct message {
    char channel[24];
    int kind;                    /* link_bridge_cmd_kind_t for commands, -1 for statuses */
    size_t n;
    uint8_t bytes[MAX_MESSAGE_BYTES];
} message_t;

typedef struct capture {
    size_t count;
    message_t msg[MAX_MESSAGES];
} capture_t;

static void capture_add(capture_t *c, const char *channel, int kind, const void *data, size_t n)
{
    assert_true(c->count < MAX_MESSAGES);
    assert_true(n <= MAX_MESSAGE_BYTES);
    message_t *m = &c->msg[c->count++];
    memset(m, 0, sizeof *m);
    strncpy(m->channel, channel, sizeof m->channel - 1);
    m->kind = kind;
    m->n = n;
    memcpy(m->bytes, data, n);
}

static explore_motion_cmd_t capture_cmd(const capture_t *c, size_t k)
{
    explore_motion_cmd_t m;
    assert_true(k < c->count);
    assert_string_equal(c->msg[k].channel, EXPLORE_CHANNEL_CMD);
    assert_true(explore_motion_cmd_t_decode(c->msg[k].bytes, 0, (int)c->msg[k].n, &m) >= 0);
    return m;
}

/* ---- the fake controller: firmware/app's session, in a few lines, on a real explorer -------- */

typedef struct fake {
    link_rx_t rx;
    link_packet_t pkt;
    explorer_t ex;
    explorer_def_t def;
    bool configured;
    bool silent;                 /* frames are read but not answered */
    uint32_t tx_seq;
    uint32_t frames_since_status;
    int64_t stepped_seq;
    int64_t stepped_utime;
    uint32_t frames_seen;
    uint32_t configs_seen;
    uint32_t last_frame_seq;
    sensor_frame_t last_frame;
    uint8_t out[16384];          /* bytes the controller sent, not yet fed to the bridge */
    size_t out_len;
} fake_t;

static fake_t fake;
static capture_t got;            /* what the link bridge published */
static capture_t want;           /* what lcm_bridge published */
static link_bridge_t bridge;
static lcm_bridge_t reference;
static uint32_t cost_lines;
static link_cmd_t last_cost;
static bool fake_link_gone;

static void fake_send(fake_t *f, uint8_t type, const uint8_t *payload, size_t n)
{
    assert_true(f->out_len + LINK_MAX_WIRE <= sizeof f->out);
    size_t w = link_packet_encode(type, f->tx_seq++, payload, (uint16_t)n, f->out + f->out_len,
                                  sizeof f->out - f->out_len);
    assert_true(w > 0);
    f->out_len += w;
}

static void fake_status(fake_t *f)
{
    link_status_t st;
    memset(&st, 0, sizeof st);
    link_status_from_explorer(&f->ex, &st);
    st.utime = f->stepped_utime;
    st.seq = f->stepped_seq;
    st.mode = (uint8_t)f->def.mode;
    st.search_target = f->def.mode == EXPLORER_MODE_SEARCH ? (int32_t)f->def.search_target : -1;
    uint8_t payload[LINK_MAX_PAYLOAD];
    size_t n = link_status_put(&st, payload, sizeof payload);
    assert_true(n > 0);
    f->frames_since_status = 0;
    fake_send(f, LINK_TYPE_STATUS, payload, n);
}

static void fake_cmd(fake_t *f, const motion_cmd_t *m, int64_t utime, uint8_t result, uint32_t work)
{
    link_cmd_t c;
    memset(&c, 0, sizeof c);
    c.cmd = *m;
    c.utime = utime;
    c.result = result;
    c.step_ticks = 1234u;
    c.work = work;
    uint8_t payload[LINK_MAX_PAYLOAD];
    size_t n = link_cmd_put(&c, payload, sizeof payload);
    assert_true(n > 0);
    fake_send(f, LINK_TYPE_CMD, payload, n);
}

static void fake_packet(fake_t *f)
{
    if (f->pkt.type == LINK_TYPE_CONFIG) {
        f->configs_seen++;
        assert_int_equal(link_config_get(f->pkt.payload, f->pkt.length, &f->def), LINK_OK);
        assert_int_equal(explorer_init(&f->ex, &f->def), EXPLORE_OK);
        f->configured = true;
        f->stepped_seq = -1;
        f->stepped_utime = 0;
        fake_status(f);
        return;
    }
    assert_int_equal(f->pkt.type, LINK_TYPE_FRAME);
    assert_true(f->configured);
    assert_int_equal(link_frame_get(f->pkt.payload, f->pkt.length, &f->last_frame), LINK_OK);
    f->frames_seen++;
    f->last_frame_seq = f->last_frame.seq;
    if (f->silent) {
        return;
    }
    motion_cmd_t out;
    const explorer_state_t before = explorer_state(&f->ex);
    explore_status_t st = explorer_step(&f->ex, &f->last_frame, &out);
    uint8_t result = (uint8_t)LINK_STEP_REFUSED;
    if (st == EXPLORE_OK) {
        result = (uint8_t)LINK_STEP_OK;
        f->stepped_seq = (int64_t)f->last_frame.seq;
        f->stepped_utime = f->last_frame.utime;
        f->frames_since_status++;
    }
    if (f->frames_since_status >= 10u || explorer_state(&f->ex) != before) {
        fake_status(f);
    }
    fake_cmd(f, &out, f->last_frame.utime, result, explorer_step_work(&f->ex));
}

/* The bridge's write: the controller reads the bytes. */
static int fake_write(void *user, const uint8_t *bytes, size_t n)
{
    fake_t *f = user;
    if (fake_link_gone) {
        return -1;
    }
    for (size_t k = 0; k < n; ++k) {
        if (link_rx_byte(&f->rx, bytes[k], &f->pkt) == (int)LINK_OK) {
            fake_packet(f);
        }
    }
    return 0;
}

/* Feed what the controller sent to the bridge. */
static void deliver(void)
{
    size_t n = fake.out_len;
    fake.out_len = 0;
    uint8_t copy[sizeof fake.out];
    memcpy(copy, fake.out, n);
    for (size_t k = 0; k < n; ++k) {
        (void)link_bridge_byte(&bridge, copy[k]);
    }
}

static int got_cmd(void *user, link_bridge_cmd_kind_t kind, const explore_motion_cmd_t *cmd)
{
    (void)user;
    uint8_t buf[64];
    int n = explore_motion_cmd_t_encode(buf, 0, (int)sizeof buf, cmd);
    assert_int_equal(n, LINK_REPLAY_CMD_BYTES);
    capture_add(&got, EXPLORE_CHANNEL_CMD, (int)kind, buf, (size_t)n);
    return 0;
}

static int got_status(void *user, const explore_explorer_status_t *status)
{
    (void)user;
    static uint8_t buf[MAX_MESSAGE_BYTES];
    int n = explore_explorer_status_t_encode(buf, 0, (int)sizeof buf, status);
    assert_true(n > 0);
    capture_add(&got, EXPLORE_CHANNEL_STATUS, -1, buf, (size_t)n);
    return 0;
}

static void got_cost(void *user, const link_cmd_t *c)
{
    (void)user;
    cost_lines++;
    last_cost = *c;
}

/* A bridge to the fake controller, configured with `def` (its session's STATUS discarded). */
static void start_bridge(const explorer_def_t *def)
{
    memset(&fake, 0, sizeof fake);
    link_rx_init(&fake.rx);
    memset(&got, 0, sizeof got);
    cost_lines = 0;
    fake_link_gone = false;
    link_bridge_def_t d = link_bridge_default_def();
    d.reject_log_limit = 0;
    d.explorer = *def;
    link_bridge_io_t io = {&fake, fake_write, got_cmd, got_status, got_cost};
    link_bridge_init(&bridge, &d, &io);
    assert_int_equal(link_bridge_send_config(&bridge), 0);
    assert_int_equal(fake.configs_seen, 1);
    deliver();
    assert_int_equal(bridge.stats.statuses, 1);
    memset(&got, 0, sizeof got);
}

/* ---- explore-firmware's bridge on memq:// ----------------------------------------------- */

static void on_reference(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)user;
    capture_add(&want, channel, strcmp(channel, EXPLORE_CHANNEL_CMD) == 0 ? 0 : -1, rbuf->data,
                rbuf->data_size);
}

static void start_reference(const explorer_def_t *def)
{
    memset(&want, 0, sizeof want);
    lcm_bridge_def_t d = lcm_bridge_default_def();
    d.lcm_url = "memq://";
    d.reject_log_limit = 0;
    d.explorer = *def;
    assert_int_equal(lcm_bridge_init(&reference, &d), 0);
    assert_non_null(lcm_subscribe(reference.lcm, EXPLORE_CHANNEL_CMD, on_reference, NULL));
    assert_non_null(lcm_subscribe(reference.lcm, EXPLORE_CHANNEL_STATUS, on_reference, NULL));
}

static void reference_packet(const uint8_t *data, size_t n)
{
    assert_int_equal(lcm_publish(reference.lcm, EXPLORE_CHANNEL_SENSOR, data, (unsigned)n), 0);
    while (lcm_handle_timeout(reference.lcm, 0) > 0) {
    }
}

/* ---- a small simulated room ------------------------------------------------------------- */

typedef struct sim {
    double x_m, y_m, theta;      /* the robot */
    double v_m_s, omega;         /* the last command */
    int64_t seq;
} sim_t;

#define ROOM_RADIUS_M 5.0
#define RANGE_MAX_M 4.0
#define BEAMS 16

static const struct {
    int32_t id;
    double x_m, y_m, facing;
} SIM_LANDMARKS[2] = {{11, 2.0, 0.5, PI}, {12, -1.0, 2.0, -PI / 2}};

static double wrap(double a)
{
    return remainder(a, 2.0 * PI);
}

/* The next frame of the room: the robot moved by the last command over 0.1 s. */
static explore_sensor_frame_t sim_frame(sim_t *s)
{
    explore_sensor_frame_t f;
    memset(&f, 0, sizeof f);
    const double d = s->v_m_s * 0.1, dth = s->omega * 0.1;
    s->x_m += d * cos(s->theta);
    s->y_m += d * sin(s->theta);
    s->theta = wrap(s->theta + dth);
    f.seq = ++s->seq;
    f.utime = s->seq * 100000;
    f.dx_m = d;
    f.dy_m = 0.0;
    f.dtheta_rad = dth;
    f.range_count = BEAMS;
    f.range_max_m = RANGE_MAX_M;
    for (int i = 0; i < BEAMS; ++i) {
        const double a = s->theta + 2.0 * PI * i / BEAMS;
        const double ux = cos(a), uy = sin(a);
        const double pu = s->x_m * ux + s->y_m * uy;
        const double pp = s->x_m * s->x_m + s->y_m * s->y_m;
        double t = -pu + sqrt(pu * pu - (pp - ROOM_RADIUS_M * ROOM_RADIUS_M));
        f.range_m[i] = t < RANGE_MAX_M ? t : RANGE_MAX_M;
    }
    f.obs_count = 0;
    for (int k = 0; k < 2; ++k) {
        const double dx = s->x_m - SIM_LANDMARKS[k].x_m, dy = s->y_m - SIM_LANDMARKS[k].y_m;
        const double c = cos(SIM_LANDMARKS[k].facing), sn = sin(SIM_LANDMARKS[k].facing);
        const double px = c * dx + sn * dy, py = -sn * dx + c * dy;
        const double range = hypot(px, py), bearing = atan2(py, px);
        if (range > 3.5 || fabs(bearing) > 1.4) {
            continue;
        }
        explore_landmark_observation_t *o = &f.obs[f.obs_count++];
        o->id = SIM_LANDMARKS[k].id;
        o->range_m = range;
        o->range_bound_m = 0.05;
        o->bearing_rad = bearing;
        o->bearing_bound_rad = 0.05;
        o->heading_rad = wrap(s->theta - SIM_LANDMARKS[k].facing);
        o->heading_bound_rad = 0.05;
    }
    return f;
}

static size_t encode_frame(const explore_sensor_frame_t *f, uint8_t *buf, size_t cap)
{
    int n = explore_sensor_frame_t_encode(buf, 0, (int)cap, f);
    assert_true(n > 0);
    return (size_t)n;
}

/* ---- tests ------------------------------------------------------------------------------ */

#define SIM_FRAMES 400

/* The packet number k of the run: mostly frames of the room, with bad packets among them. */
static size_t run_packet(int k, sim_t *s, uint8_t *buf, size_t cap, explore_sensor_frame_t *prev)
{
    explore_sensor_frame_t f;
    switch (k) {
    case 20: /* a beam that is not a number: refused, seq readable */
        f = sim_frame(s);
        f.range_m[3] = NAN;
        return encode_frame(&f, buf, cap);
    case 40: { /* truncated: LCM cannot decode it, the seq is read from the header */
        f = sim_frame(s);
        size_t n = encode_frame(&f, buf, cap);
        return n < 30 ? n : 30;
    }
    case 60: /* garbage: not even a seq */
        memcpy(buf, "\x01\x02\x03\x04\x05", 5);
        return 5;
    case 80: /* a landmark id beyond the core's */
        f = sim_frame(s);
        f.obs_count = 1;
        f.obs[0].id = 70000;
        f.obs[0].range_m = 1.0;
        return encode_frame(&f, buf, cap);
    case 100: /* the previous frame again: the core refuses a seq that does not advance */
        return encode_frame(prev, buf, cap);
    default:
        f = sim_frame(s);
        *prev = f;
        return encode_frame(&f, buf, cap);
    }
}

static void test_same_bytes_as_explore_firmware(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    start_reference(&def);
    start_bridge(&def);
    sim_t s = {0.5, -0.3, 0.2, 0.0, 0.0, 0};
    explore_sensor_frame_t prev;
    memset(&prev, 0, sizeof prev);
    uint8_t buf[2048];
    for (int k = 0; k < SIM_FRAMES; ++k) {
        size_t n = run_packet(k, &s, buf, sizeof buf, &prev);
        const size_t before = got.count;
        reference_packet(buf, n);
        assert_int_equal(link_bridge_sensor_packet(&bridge, buf, n), 0);
        if (link_bridge_waiting(&bridge)) {
            deliver();
        }
        assert_false(link_bridge_waiting(&bridge));
        /* The room moves the robot by what the explorer commands. */
        for (size_t m = before; m < got.count; ++m) {
            if (strcmp(got.msg[m].channel, EXPLORE_CHANNEL_CMD) == 0) {
                explore_motion_cmd_t c = capture_cmd(&got, m);
                s.v_m_s = c.v_m_s;
                s.omega = c.omega_rad_s;
            }
        }
        assert_int_equal(got.count, want.count);
    }
    /* Every message, in order, byte for byte. */
    size_t cmds = 0, statuses = 0;
    for (size_t m = 0; m < want.count; ++m) {
        assert_string_equal(got.msg[m].channel, want.msg[m].channel);
        assert_int_equal(got.msg[m].n, want.msg[m].n);
        assert_memory_equal(got.msg[m].bytes, want.msg[m].bytes, want.msg[m].n);
        if (strcmp(want.msg[m].channel, EXPLORE_CHANNEL_CMD) == 0) {
            cmds++;
        } else {
            statuses++;
        }
    }
    /* 399 readable seqs (the garbage has none), one status every 10 frames and more. */
    assert_int_equal(cmds, SIM_FRAMES - 1);
    assert_true(statuses >= SIM_FRAMES / 10 - 2);
    assert_int_equal(bridge.intake.stats.rejected, 4);
    assert_int_equal(bridge.intake.stats.rejected_by_reason[FRAME_CODEC_NOT_FINITE], 1);
    assert_int_equal(bridge.intake.stats.rejected_by_reason[FRAME_CODEC_DECODE], 2);
    assert_int_equal(bridge.intake.stats.rejected_by_reason[FRAME_CODEC_OBS_ID], 1);
    assert_int_equal(bridge.stats.core_rejected, 1);
    assert_int_equal(bridge.stats.core_rejected, reference.stats.core_rejected);
    assert_int_equal(bridge.stats.frames, reference.stats.frames);
    assert_int_equal(bridge.stats.commands, reference.stats.commands);
    assert_int_equal(bridge.stats.frames_sent, SIM_FRAMES - 4);
    assert_int_equal(fake.frames_seen, SIM_FRAMES - 4); /* refused packets never crossed */
    assert_int_equal(cost_lines, SIM_FRAMES - 4);
    assert_int_equal(bridge.stats.late + bridge.stats.no_answer, 0);
    /* The explorer did something: it saw both landmarks and moved. */
    assert_int_equal(explorer_landmark_count(&fake.ex), 2);
    assert_true(explorer_counters(&fake.ex)->frames > SIM_FRAMES - 10);
    lcm_bridge_close(&reference);
}

/* telemetry_fill_status and telemetry_status_from_link of a STATUS that crossed the link agree. */
static void check_status_paths(explorer_mode_t mode, uint16_t target)
{
    explorer_def_t def = explorer_default_def();
    def.mode = mode;
    def.search_target = target;
    static explorer_t ex;
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    sim_t s = {0.5, -0.3, 0.2, 0.2, 0.3, 0};
    for (int k = 0; k < 60; ++k) {
        explore_sensor_frame_t w = sim_frame(&s);
        sensor_frame_t f;
        assert_int_equal(frame_codec_to_core(&w, &f), FRAME_CODEC_OK);
        motion_cmd_t out;
        assert_int_equal(explorer_step(&ex, &f, &out), EXPLORE_OK);
        s.v_m_s = out.v_mm_s / 1000.0;
        s.omega = out.omega_bam_s * PI / 32768.0;
    }
    assert_true(explorer_landmark_count(&ex) >= 1);

    telemetry_host_t host;
    memset(&host, 0, sizeof host);
    host.utime = s.seq * 100000;
    host.seq = s.seq;
    host.mode = mode;
    host.search_target = mode == EXPLORER_MODE_SEARCH ? (int32_t)target : -1;
    host.packets = 61;
    host.commands = 60;
    host.rejected = 3;
    host.rejected_by_reason[FRAME_CODEC_BEAM] = 2;
    host.rejected_by_reason[FRAME_CODEC_DECODE] = 1;
    explore_explorer_status_t local;
    telemetry_fill_status(&ex, &host, &local);

    link_status_t st;
    memset(&st, 0, sizeof st);
    link_status_from_explorer(&ex, &st);
    st.utime = host.utime;
    st.seq = host.seq;
    st.mode = (uint8_t)mode;
    st.search_target = host.search_target;
    uint8_t payload[LINK_MAX_PAYLOAD];
    size_t n = link_status_put(&st, payload, sizeof payload);
    assert_true(n > 0);
    link_status_t crossed;
    assert_int_equal(link_status_get(payload, n, &crossed), LINK_OK);
    host.period_us = def.period_us;
    explore_explorer_status_t remote;
    telemetry_status_from_link(&crossed, &host, &remote);

    static uint8_t a[MAX_MESSAGE_BYTES], b[MAX_MESSAGE_BYTES];
    int na = explore_explorer_status_t_encode(a, 0, (int)sizeof a, &local);
    int nb = explore_explorer_status_t_encode(b, 0, (int)sizeof b, &remote);
    assert_true(na > 0);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, (size_t)na);
    assert_int_equal(remote.landmark_count, (int)explorer_landmark_count(&ex));
    assert_int_equal(remote.packets_rejected_by_reason[FRAME_CODEC_BEAM], 2);
    /* Without the period, travel times would be wrong: the field is read. */
    host.period_us = def.period_us * 2u;
    telemetry_status_from_link(&crossed, &host, &remote);
    int travelled = 0;
    for (int k = 0; k < remote.landmark_count; ++k) {
        travelled += local.landmarks[k].travel_s > 0.0f;
        assert_float_equal(remote.landmarks[k].travel_s, 2.0f * local.landmarks[k].travel_s, 1e-3);
    }
    assert_true(travelled > 0);
}

static void test_status_paths_agree(void **state)
{
    (void)state;
    check_status_paths(EXPLORER_MODE_EXPLORE, 0);
    check_status_paths(EXPLORER_MODE_SEARCH, 12);
}

static explore_sensor_frame_t one_frame(int64_t seq)
{
    sim_t s = {0.5, -0.3, 0.2, 0.0, 0.0, seq - 1};
    return sim_frame(&s);
}

static void send_frame(int64_t seq)
{
    explore_sensor_frame_t f = one_frame(seq);
    uint8_t buf[2048];
    size_t n = encode_frame(&f, buf, sizeof buf);
    assert_int_equal(link_bridge_sensor_packet(&bridge, buf, n), 0);
}

static void test_config_is_the_definition(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.mode = EXPLORER_MODE_SEARCH;
    def.search_target = 77;
    def.robot_radius_mm = 250;
    def.odom.rot_bam = 33;
    start_bridge(&def);
    assert_int_equal(fake.def.mode, EXPLORER_MODE_SEARCH);
    assert_int_equal(fake.def.search_target, 77);
    assert_int_equal(fake.def.robot_radius_mm, 250);
    assert_int_equal(fake.def.odom.rot_bam, 33);
    assert_memory_equal(&fake.def.tuning, &def.tuning, sizeof def.tuning);
}

static void test_refused_packet_never_crosses(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    start_bridge(&def);
    explore_sensor_frame_t f = one_frame(5);
    f.range_m[0] = -1.0; /* a beam below zero */
    uint8_t buf[2048];
    size_t n = encode_frame(&f, buf, sizeof buf);
    assert_int_equal(link_bridge_sensor_packet(&bridge, buf, n), 0);
    assert_false(link_bridge_waiting(&bridge));
    assert_int_equal(fake.frames_seen, 0);
    assert_int_equal(got.count, 1);
    explore_motion_cmd_t c = capture_cmd(&got, 0);
    explore_motion_cmd_t w;
    frame_codec_stop_cmd(5, f.utime, EXPLORER_STATE_IDLE, FRAME_CODEC_BEAM, &w);
    w.packets_rejected = 1;
    uint8_t want_bytes[64];
    assert_int_equal(explore_motion_cmd_t_encode(want_bytes, 0, (int)sizeof want_bytes, &w),
                     (int)got.msg[0].n);
    assert_memory_equal(got.msg[0].bytes, want_bytes, got.msg[0].n);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_REJECTED_BRIDGE);
    assert_int_equal(bridge.stats.commands, 1);
}

/* A CMD as the controller would send it. */
static void controller_cmd(uint32_t seq, int64_t utime, int32_t v, uint8_t result, uint8_t state)
{
    motion_cmd_t m;
    memset(&m, 0, sizeof m);
    m.seq = seq;
    m.v_mm_s = v;
    m.omega_bam_s = 100;
    m.state = state;
    fake_cmd(&fake, &m, utime, result, 0x21u);
    deliver();
}

static void test_cmds_are_matched_by_seq(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    start_bridge(&def);
    fake.silent = true;

    /* A watchdog stop before any frame was stepped: counted in the costs, not published. */
    controller_cmd(0, 0, 0, LINK_STEP_WATCHDOG, EXPLORER_STATE_IDLE);
    assert_int_equal(got.count, 0);
    assert_int_equal(cost_lines, 1);

    send_frame(7);
    assert_true(link_bridge_waiting(&bridge));
    assert_int_equal(fake.frames_seen, 1);
    /* Another seq: late, dropped, still waiting. */
    controller_cmd(6, 600000, 300, LINK_STEP_OK, EXPLORER_STATE_TRAVEL);
    assert_int_equal(got.count, 0);
    assert_int_equal(bridge.stats.late, 1);
    assert_true(link_bridge_waiting(&bridge));
    /* Its own seq: the answer, as frame_codec_cmd_to_wire makes it. */
    controller_cmd(7, 700000, 300, LINK_STEP_OK, EXPLORER_STATE_TRAVEL);
    assert_false(link_bridge_waiting(&bridge));
    assert_int_equal(got.count, 1);
    assert_int_equal(got.msg[0].kind, LINK_BRIDGE_CMD_ANSWER);
    explore_motion_cmd_t c = capture_cmd(&got, 0);
    assert_int_equal(c.seq, 7);
    assert_int_equal(c.utime, 700000);
    assert_true(c.v_m_s == 0.3);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_OK);
    assert_int_equal(last_cost.work, 0x21u);
    assert_int_equal(last_cost.step_ticks, 1234u);
    /* The same again: late now. */
    controller_cmd(7, 700000, 300, LINK_STEP_OK, EXPLORER_STATE_TRAVEL);
    assert_int_equal(got.count, 1);
    assert_int_equal(bridge.stats.late, 2);

    /* A watchdog stop once a frame was stepped: published as a stop, FRAME_OK. */
    controller_cmd(7, 700000, 250, LINK_STEP_WATCHDOG, EXPLORER_STATE_TRAVEL);
    assert_int_equal(got.count, 2);
    assert_int_equal(got.msg[1].kind, LINK_BRIDGE_CMD_WATCHDOG);
    c = capture_cmd(&got, 1);
    assert_int_equal(c.seq, 7);
    assert_true(c.v_m_s == 0.0 && c.omega_rad_s == 0.0);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_OK);
    assert_int_equal(bridge.stats.watchdog_stops, 1);
    assert_int_equal(bridge.stats.commands, 1); /* watchdog stops are not answers */

    /* A frame the core refused: FRAME_REJECTED_CORE. */
    send_frame(8);
    controller_cmd(8, 800000, 0, LINK_STEP_REFUSED, EXPLORER_STATE_TRAVEL);
    c = capture_cmd(&got, 2);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_REJECTED_CORE);
    assert_int_equal(bridge.stats.core_rejected, 1);

    /* A frame the controller could not read: a stop for the frame waiting, at once. */
    send_frame(9);
    controller_cmd(0, 0, 0, LINK_STEP_BAD_FRAME, EXPLORER_STATE_TRAVEL);
    assert_false(link_bridge_waiting(&bridge));
    c = capture_cmd(&got, 3);
    assert_int_equal(c.seq, 9);
    assert_int_equal(c.utime, one_frame(9).utime);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_LINK_FAILED);
    assert_int_equal(bridge.stats.bad_frames, 1);
    assert_int_equal(cost_lines, 7);
}

static void test_no_answer_is_a_stop(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    start_bridge(&def);
    fake.silent = true;
    send_frame(3);
    assert_true(link_bridge_waiting(&bridge));
    link_bridge_no_answer(&bridge);
    assert_false(link_bridge_waiting(&bridge));
    assert_int_equal(got.count, 1);
    explore_motion_cmd_t c = capture_cmd(&got, 0);
    assert_int_equal(c.seq, 3);
    assert_int_equal(c.utime, one_frame(3).utime);
    assert_true(c.v_m_s == 0.0 && c.omega_rad_s == 0.0);
    assert_int_equal(c.state, EXPLORER_STATE_IDLE);
    assert_int_equal(c.frame_status, EXPLORE_MOTION_CMD_T_FRAME_LINK_FAILED);
    assert_int_equal(c.reject_reason, 0);
    assert_int_equal(bridge.stats.no_answer, 1);
    assert_int_equal(bridge.stats.commands, 1);
    link_bridge_no_answer(&bridge); /* nothing waiting: nothing more */
    assert_int_equal(got.count, 1);
    /* Its CMD after all: late. */
    controller_cmd(3, c.utime, 100, LINK_STEP_OK, EXPLORER_STATE_SELECT);
    assert_int_equal(got.count, 1);
    assert_int_equal(bridge.stats.late, 1);
    /* A frame whose write fails: answered with a stop too. */
    fake_link_gone = true;
    explore_sensor_frame_t f = one_frame(4);
    uint8_t buf[2048];
    size_t n = encode_frame(&f, buf, sizeof buf);
    assert_int_equal(link_bridge_sensor_packet(&bridge, buf, n), -1);
    assert_false(link_bridge_waiting(&bridge));
    assert_int_equal(capture_cmd(&got, 1).seq, 4);
    assert_int_equal(capture_cmd(&got, 1).frame_status, EXPLORE_MOTION_CMD_T_FRAME_LINK_FAILED);
    assert_int_equal(bridge.stats.write_errors, 1);
}

/* A packet on the wire, with any version byte (the CRC made over it). */
static size_t raw_packet(uint8_t version, uint8_t type, const uint8_t *payload, uint16_t n,
                         uint8_t *out, size_t cap)
{
    uint8_t p[LINK_MAX_PACKET];
    p[0] = version;
    p[1] = type;
    memset(p + 2, 0, 4);
    p[6] = (uint8_t)(n & 0xffu);
    p[7] = (uint8_t)(n >> 8);
    memcpy(p + 8, payload, n);
    uint32_t crc = link_crc32(0, p, 8u + n);
    for (int k = 0; k < 4; ++k) {
        p[8 + n + k] = (uint8_t)(crc >> (8 * k));
    }
    size_t w = link_cobs_encode(p, 12u + n, out, cap - 1);
    assert_true(w > 0);
    out[w] = 0;
    return w + 1;
}

static link_bridge_event_t feed(const uint8_t *bytes, size_t n)
{
    link_bridge_event_t last = LINK_BRIDGE_NONE;
    for (size_t k = 0; k < n; ++k) {
        link_bridge_event_t e = link_bridge_byte(&bridge, bytes[k]);
        if (e != LINK_BRIDGE_NONE) {
            assert_int_equal(k, n - 1); /* an event only at the packet's 0x00 */
            last = e;
        }
    }
    return last;
}

static void test_hello_text_and_refusals(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    start_bridge(&def);
    uint8_t wire[LINK_MAX_WIRE];
    uint8_t payload[LINK_MAX_PAYLOAD];

    link_hello_t h = {LINK_VERSION, LINK_CPU_CORTEX_M3, 25000000u, 131072u, 500u};
    size_t n = link_hello_put(&h, payload, sizeof payload);
    size_t w = link_packet_encode(LINK_TYPE_HELLO, 0, payload, (uint16_t)n, wire, sizeof wire);
    assert_int_equal(feed(wire, w), LINK_BRIDGE_HELLO);
    assert_int_equal(bridge.hello.cpu, LINK_CPU_CORTEX_M3);
    assert_int_equal(bridge.hello.clock_hz, 25000000u);
    assert_int_equal(bridge.hello.watchdog_ms, 500u);
    assert_string_equal(link_bridge_cpu_name(bridge.hello.cpu), "cortex-m3");

    const char text[] = "fault: HardFault at 0x0800\x01" "1234\n";
    w = link_packet_encode(LINK_TYPE_TEXT, 1, (const uint8_t *)text, (uint16_t)strlen(text), wire,
                           sizeof wire);
    assert_int_equal(feed(wire, w), LINK_BRIDGE_TEXT);
    assert_string_equal(bridge.text, "fault: HardFault at 0x0800?1234");

    /* One byte changed after the encoding: the CRC refuses it. */
    w = link_packet_encode(LINK_TYPE_TEXT, 2, (const uint8_t *)"hello", 5, wire, sizeof wire);
    uint8_t *h_byte = memchr(wire, 'h', w);
    assert_non_null(h_byte);
    *h_byte = 'H'; /* a data byte, not a COBS code */
    assert_int_equal(feed(wire, w), LINK_BRIDGE_REFUSED);
    assert_int_equal(bridge.refused, LINK_ERR_CRC);
    assert_int_equal(bridge.rx.stats.refused_by[LINK_ERR_CRC], 1);
    assert_int_equal(bridge.peer_version, -1);

    /* Another protocol version: refused, and its version named. */
    w = raw_packet((uint8_t)(LINK_VERSION + 1u), LINK_TYPE_HELLO, payload, (uint16_t)n, wire,
                   sizeof wire);
    assert_int_equal(feed(wire, w), LINK_BRIDGE_REFUSED);
    assert_int_equal(bridge.refused, LINK_ERR_VERSION);
    assert_int_equal(bridge.peer_version, (int)LINK_VERSION + 1);

    /* A good packet of a type the controller does not send. */
    w = link_packet_encode(LINK_TYPE_CONFIG, 3, payload, 4, wire, sizeof wire);
    assert_int_equal(feed(wire, w), LINK_BRIDGE_UNEXPECTED);
    assert_int_equal(bridge.stats.unexpected, 1);

    /* A CMD whose payload is one byte short. */
    w = link_packet_encode(LINK_TYPE_CMD, 4, payload, 10, wire, sizeof wire);
    assert_int_equal(feed(wire, w), LINK_BRIDGE_REFUSED);
    assert_int_equal(bridge.refused, LINK_ERR_PAYLOAD);
    assert_int_equal(bridge.stats.bad_payloads, 1);

    char line[4096];
    link_bridge_format_stats(&bridge, line, sizeof line);
    assert_non_null(strstr(line, " link_refused=2 "));
    assert_non_null(strstr(line, " link_refused_crc=1 "));
    assert_non_null(strstr(line, " link_refused_version=1 "));
    assert_non_null(strstr(line, " bad_payloads=1 "));
    assert_non_null(strstr(line, " controller_frames_in=")); /* the session's STATUS came */
}

static void test_replay_compare_names_the_field(void **state)
{
    (void)state;
    explore_motion_cmd_t a;
    memset(&a, 0, sizeof a);
    a.seq = 12;
    a.utime = 1200000;
    a.v_m_s = 0.35;
    a.omega_rad_s = -0.1;
    a.state = 3;
    uint8_t rec[LINK_REPLAY_CMD_BYTES];
    assert_int_equal(explore_motion_cmd_t_encode(rec, 0, (int)sizeof rec, &a), LINK_REPLAY_CMD_BYTES);
    link_replay_diff_t d;
    assert_true(link_replay_compare(rec, &a, &d));

    explore_motion_cmd_t b = a;
    b.omega_rad_s = nextafter(-0.1, 0.0);
    assert_false(link_replay_compare(rec, &b, &d));
    assert_string_equal(d.field, "omega_rad_s");
    assert_string_equal(d.recorded, "-0.10000000000000001");

    b = a;
    b.v_m_s = 0.0;
    a.v_m_s = -0.0; /* equal as numbers, not as bits */
    assert_int_equal(explore_motion_cmd_t_encode(rec, 0, (int)sizeof rec, &a), LINK_REPLAY_CMD_BYTES);
    assert_false(link_replay_compare(rec, &b, &d));
    assert_string_equal(d.field, "v_m_s");

    b = a;
    b.frame_status = EXPLORE_MOTION_CMD_T_FRAME_LINK_FAILED;
    b.packets_rejected = 4;
    assert_false(link_replay_compare(rec, &b, &d));
    assert_string_equal(d.field, "frame_status");
    assert_string_equal(d.recorded, "0");
    assert_string_equal(d.replayed, "3");
}

static void test_socket_addresses(void **state)
{
    (void)state;
    link_device_socket_t s;
    assert_int_equal(link_device_parse_socket("t", "--socket", "unix:/tmp/uart0.sock", &s), 0);
    assert_false(s.tcp);
    assert_string_equal(s.path, "/tmp/uart0.sock");
    assert_int_equal(link_device_parse_socket("t", "--socket", "tcp:127.0.0.1:4321", &s), 0);
    assert_true(s.tcp);
    assert_string_equal(s.path, "127.0.0.1");
    assert_string_equal(s.port, "4321");
    assert_int_equal(link_device_parse_socket("t", "--socket", "tcp:127.8.9.10:1", &s), 0);
    assert_int_equal(link_device_parse_socket("t", "--socket", "tcp:[::1]:65535", &s), 0);
    assert_string_equal(s.path, "::1");
    assert_int_equal(link_device_parse_socket("t", "--socket", "tcp:localhost:80", &s), 0);
    /* Anything that could leave the machine, and malformed ones. */
    const char *bad[] = {"tcp:10.0.0.1:4321", "tcp:192.168.1.2:80", "tcp:0.0.0.0:80",
                         "tcp:[::]:80", "tcp:[2001:db8::1]:80", "tcp:example.com:80",
                         "tcp:127.0.0.1:0", "tcp:127.0.0.1:65536", "tcp:127.0.0.1:",
                         "tcp:127.0.0.1", "tcp::80", "unix:", "udp:127.0.0.1:80", "/tmp/x",
                         "tcp:127.0.0.1:80x"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        assert_int_equal(link_device_parse_socket("t", "--socket", bad[k], &s), -1);
    }
    char longpath[200];
    memset(longpath, 'a', sizeof longpath);
    memcpy(longpath, "unix:", 5);
    longpath[sizeof longpath - 1] = '\0';
    assert_int_equal(link_device_parse_socket("t", "--socket", longpath, &s), -1);
    assert_true(link_device_baud_ok(115200));
    assert_true(link_device_baud_ok(9600));
    assert_false(link_device_baud_ok(115201));
    assert_false(link_device_baud_ok(0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bytes_as_explore_firmware),
        cmocka_unit_test(test_status_paths_agree),
        cmocka_unit_test(test_config_is_the_definition),
        cmocka_unit_test(test_refused_packet_never_crosses),
        cmocka_unit_test(test_cmds_are_matched_by_seq),
        cmocka_unit_test(test_no_answer_is_a_stop),
        cmocka_unit_test(test_hello_text_and_refusals),
        cmocka_unit_test(test_replay_compare_names_the_field),
        cmocka_unit_test(test_socket_addresses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
