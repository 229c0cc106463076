/*
 * test_frame_codec.c — the wire ⇄ core conversion of the host platform: units, deterministic
 * rounding, bounds that round outward (so the core's intervals stay sound), every rejection
 * reason, NaN/inf, the seq of a truncated packet, and bytes after a whole frame.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "explore/status.h"
#include "explore_explorer_status_t.h"
#include "frame_codec.h"

#define PI 3.14159265358979323846
#define BAM_PER_RAD (32768.0 / PI)

void explore_assert_fail(const char *file, int line, const char *expr)
{
    mock_assert(0, expr, file, line);
}

/* A frame that passes every check: 8 beams, two observations. */
static explore_sensor_frame_t good_frame(void)
{
    explore_sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = 41;
    f.utime = 4100000;
    f.dx_m = 0.0301;
    f.dy_m = -0.0004;
    f.dtheta_rad = 0.015;
    f.range_count = 8;
    f.range_max_m = 5.0;
    for (int i = 0; i < 8; ++i) {
        f.range_m[i] = 1.0 + 0.5 * i; /* 1.0 .. 4.5 */
    }
    f.bumper = 1;
    f.obs_count = 2;
    f.obs[0].id = 7;
    f.obs[0].range_m = 2.0;
    f.obs[0].range_bound_m = 0.04;
    f.obs[0].bearing_rad = PI / 2;
    f.obs[0].bearing_bound_rad = 0.07;
    f.obs[0].heading_rad = -PI / 4;
    f.obs[0].heading_bound_rad = 0.07;
    f.obs[1].id = 65535;
    f.obs[1].range_m = 5.0;
    f.obs[1].range_bound_m = 0.25;
    f.obs[1].bearing_rad = 0.0;
    f.obs[1].bearing_bound_rad = 0.1745;
    f.obs[1].heading_rad = 3.0;
    f.obs[1].heading_bound_rad = 0.1745;
    return f;
}

static frame_codec_result_t convert(const explore_sensor_frame_t *w, sensor_frame_t *out)
{
    return frame_codec_to_core(w, out);
}

static void test_good_frame_converts(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.seq, 41);
    assert_int_equal(f.utime, 4100000);
    assert_int_equal(f.odom_dx_mm, 30);
    assert_int_equal(f.odom_dy_mm, 0);
    assert_int_equal(f.odom_dtheta_bam, (int16_t)lround(0.015 * BAM_PER_RAD)); /* 156 */
    assert_int_equal(f.odom_dtheta_bam, 156);
    assert_true(f.bumper);
    assert_int_equal(f.range_count, 8);
    assert_int_equal(f.range_max_mm, 5000);
    for (int i = 0; i < 8; ++i) {
        assert_int_equal(f.range_mm[i], 1000 + 500 * i);
    }
    for (int i = 8; i < EXPLORE_MAX_RANGE_BEAMS; ++i) {
        assert_int_equal(f.range_mm[i], 0);
    }
    assert_int_equal(f.obs_count, 2);
    assert_int_equal(f.obs[0].id, 7);
    assert_int_equal(f.obs[0].range_mm, 2000);
    assert_int_equal(f.obs[0].bearing_bam, 16384);
    assert_int_equal(f.obs[0].heading_bam, -8192);
    assert_int_equal(f.obs[1].id, 65535);
    assert_int_equal(f.obs[1].range_mm, 5000);
    assert_int_equal(f.obs[1].bearing_bam, 0);
    assert_int_equal(f.obs[1].heading_bam, (int16_t)lround(3.0 * BAM_PER_RAD)); /* 31291 */
    assert_int_equal(f.obs[2].id, 0);
}

static void test_lengths_round_to_nearest_half_away_from_zero(void **state)
{
    (void)state;
    assert_int_equal(frame_codec_m_to_mm(0.0), 0);
    assert_int_equal(frame_codec_m_to_mm(0.1234), 123);
    assert_int_equal(frame_codec_m_to_mm(0.1236), 124);
    assert_int_equal(frame_codec_m_to_mm(0.0005), 1);   /* 0.5 mm: away from zero */
    assert_int_equal(frame_codec_m_to_mm(-0.0005), -1);
    assert_int_equal(frame_codec_m_to_mm(-2.5), -2500);
    assert_int_equal(frame_codec_m_to_mm(1000.0), 1000000);
    assert_int_equal(frame_codec_m_to_mm(-1000.0), -1000000);
}

static void test_angles_round_and_wrap(void **state)
{
    (void)state;
    assert_int_equal(frame_codec_rad_to_bam(0.0), 0);
    assert_int_equal(frame_codec_rad_to_bam(PI / 2), 16384);
    assert_int_equal(frame_codec_rad_to_bam(-PI / 2), -16384);
    assert_int_equal(frame_codec_rad_to_bam(-PI), -32768);
    assert_int_equal(frame_codec_rad_to_bam(PI), -32768); /* +π is the same angle as −π */
    assert_int_equal(frame_codec_rad_to_bam(1e-9), 0);
    /* 1 BAM = 95.87 µrad: half a BAM rounds away from zero. */
    assert_int_equal(frame_codec_rad_to_bam(0.5001 / BAM_PER_RAD), 1);
    assert_int_equal(frame_codec_rad_to_bam(-0.5001 / BAM_PER_RAD), -1);
    assert_int_equal(frame_codec_rad_to_bam(0.4999 / BAM_PER_RAD), 0);
}

/* Bounds round outward: ceil(bound·S + |centre rounding error| + ε). */
static void test_bounds_round_outward(void **state)
{
    (void)state;
    /* Exact centre, bound an exact binary fraction: the ε slack costs one unit. */
    assert_int_equal(frame_codec_bound_units(2.0, 0.25, 1000.0, 2000), 251);
    /* 0.01 m as a double is slightly above 10 mm: 11 is the exact outward answer. */
    assert_int_equal(frame_codec_bound_units(2.0, 0.01, 1000.0, 2000), 11);
    /* Centre off by 0.4 mm widens the bound: 10.1 + 0.4 → 11. */
    assert_int_equal(frame_codec_bound_units(2.0004, 0.0101, 1000.0, 2000), 11);
    /* 10.7 + 0.4 → 12 */
    assert_int_equal(frame_codec_bound_units(2.0004, 0.0107, 1000.0, 2000), 12);
    /* A zero bound on a rounded centre still covers the centre's rounding. */
    assert_int_equal(frame_codec_bound_units(2.0004, 0.0, 1000.0, 2000), 1);
    assert_int_equal(frame_codec_bound_units(2.0, 0.0, 1000.0, 2000), 1);
    /* Angles: 0.07 rad = 730.13 BAM, centre π/2 = 16384 exactly. */
    assert_int_equal(frame_codec_bound_units(PI / 2, 0.07, BAM_PER_RAD, 16384), 731);
}

/* Soundness over many values: [c_u − b_u, c_u + b_u] ⊇ [(c − b)·S, (c + b)·S] evaluated in
 * long double, and never more than two units wider than needed. Deterministic LCG. */
static void test_bounds_contain_the_true_interval(void **state)
{
    (void)state;
    uint64_t x = 0x9E3779B97F4A7C15u;
    const double scales[2] = {1000.0, BAM_PER_RAD};
    for (int i = 0; i < 200000; ++i) {
        x = x * 6364136223846793005u + 1442695040888963407u;
        double u1 = (double)(x >> 11) / 9007199254740992.0;
        x = x * 6364136223846793005u + 1442695040888963407u;
        double u2 = (double)(x >> 11) / 9007199254740992.0;
        double scale = scales[i & 1];
        double c = (i & 1) ? (u1 * 2.0 - 1.0) * PI : u1 * 20.0;
        double b = (i & 1) ? u2 * 0.5 : u2 * 4.0;
        int64_t cu = (int64_t)llround(c * scale);
        int64_t bu = frame_codec_bound_units(c, b, scale, cu);
        long double lo = ((long double)c - (long double)b) * (long double)scale;
        long double hi = ((long double)c + (long double)b) * (long double)scale;
        assert_true((long double)(cu - bu) <= lo);
        assert_true((long double)(cu + bu) >= hi);
        assert_true((long double)bu <= (long double)b * (long double)scale + 2.0L);
    }
}

static void test_observation_bounds_in_frame_round_outward(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.obs[0].range_m = 2.0004;          /* → 2000 mm, 0.4 mm rounding */
    w.obs[0].range_bound_m = 0.0101;    /* → ceil(10.1 + 0.4) = 11 mm */
    w.obs[0].bearing_rad = 0.3;
    w.obs[0].bearing_bound_rad = 0.07;
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.obs[0].range_mm, 2000);
    assert_int_equal(f.obs[0].range_bound_mm, 11);
    double c = 0.3 * BAM_PER_RAD; /* 3129.11 */
    assert_int_equal(f.obs[0].bearing_bam, 3129);
    assert_true(f.obs[0].bearing_bam - f.obs[0].bearing_bound_bam <= (0.3 - 0.07) * BAM_PER_RAD);
    assert_true(f.obs[0].bearing_bam + f.obs[0].bearing_bound_bam >= (0.3 + 0.07) * BAM_PER_RAD);
    assert_int_equal(f.obs[0].bearing_bound_bam, (uint16_t)ceil(0.07 * BAM_PER_RAD + (c - 3129.0)));
    /* The largest accepted angle bound still fits uint16_t. */
    w.obs[0].bearing_bound_rad = PI;
    w.obs[0].bearing_rad = PI;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.obs[0].bearing_bam, -32768);
    assert_true(f.obs[0].bearing_bound_bam >= 32768);
}

static void test_range_ring_keeps_hits_and_misses_apart(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.range_m[0] = 5.0;        /* exactly range_max: saw nothing */
    w.range_m[1] = 4.9996;     /* a hit that would round to 5000 */
    w.range_m[2] = 0.0;
    w.range_m[3] = 1.2344;
    w.range_m[4] = 1.2345;     /* half away from zero: 1235 (if the double is >= .5) */
    w.range_m[8] = NAN;        /* beyond range_count: ignored */
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.range_mm[0], 5000);
    assert_int_equal(f.range_mm[1], 4999);
    assert_int_equal(f.range_mm[2], 0);
    assert_int_equal(f.range_mm[3], 1234);
    assert_int_equal(f.range_mm[4], (uint16_t)round(1.2345 * 1000.0));
    assert_int_equal(f.range_mm[8], 0);

    /* The largest ring the core's uint16_t millimetres hold. */
    w.range_max_m = 65.535;
    w.range_m[0] = 65.535;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.range_max_mm, 65535);
    assert_int_equal(f.range_mm[0], 65535);

    /* No ring at all: range_max is not looked at. */
    w = good_frame();
    w.range_count = 0;
    w.range_max_m = NAN;
    w.range_m[0] = -1.0;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.range_count, 0);
    assert_int_equal(f.range_max_mm, 0);
    assert_int_equal(f.range_mm[0], 0);

    /* Full capacity. */
    w = good_frame();
    w.range_count = EXPLORE_MAX_RANGE_BEAMS;
    for (int i = 0; i < EXPLORE_MAX_RANGE_BEAMS; ++i) {
        w.range_m[i] = 0.1 * i;
    }
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.range_count, EXPLORE_MAX_RANGE_BEAMS);
    assert_int_equal(f.range_mm[EXPLORE_MAX_RANGE_BEAMS - 1], 3100);
}

/* Each rejection: the reason, and `out` zeroed except seq. */
static void expect_reject(const explore_sensor_frame_t *w, frame_codec_result_t reason)
{
    sensor_frame_t f;
    memset(&f, 0xA5, sizeof f);
    assert_int_equal(convert(w, &f), reason);
    sensor_frame_t zero;
    memset(&zero, 0, sizeof zero);
    zero.seq = (uint32_t)((uint64_t)w->seq & 0xffffffffu);
    assert_memory_equal(&f, &zero, sizeof f);
}

static void test_rejects_nan_and_inf_everywhere(void **state)
{
    (void)state;
    explore_sensor_frame_t w;
    double *fields[] = {&w.dx_m, &w.dy_m, &w.dtheta_rad, &w.range_max_m, &w.range_m[0],
                        &w.range_m[7], &w.obs[0].range_m, &w.obs[0].range_bound_m,
                        &w.obs[0].bearing_rad, &w.obs[0].bearing_bound_rad, &w.obs[1].heading_rad,
                        &w.obs[1].heading_bound_rad};
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        for (size_t j = 0; j < 3; ++j) {
            w = good_frame();
            *fields[i] = bad[j];
            expect_reject(&w, FRAME_CODEC_NOT_FINITE);
        }
    }
    /* NaN in an observation slot beyond obs_count is ignored. */
    w = good_frame();
    w.obs[2].range_m = NAN;
    w.obs[2].id = -5;
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
}

static void test_rejects_seq_and_utime_out_of_range(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.seq = -1;
    expect_reject(&w, FRAME_CODEC_SEQ);
    w.seq = (int64_t)UINT32_MAX + 1;
    expect_reject(&w, FRAME_CODEC_SEQ);
    w.seq = INT64_MIN;
    expect_reject(&w, FRAME_CODEC_SEQ);
    w.seq = (int64_t)UINT32_MAX;
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.seq, UINT32_MAX);
    w.seq = 0;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);

    w = good_frame();
    w.utime = -1;
    expect_reject(&w, FRAME_CODEC_UTIME);
    w.utime = 0;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
}

static void test_rejects_odometry_out_of_range(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.dx_m = 1000.001;
    expect_reject(&w, FRAME_CODEC_ODOMETRY);
    w = good_frame();
    w.dy_m = -1000.001;
    expect_reject(&w, FRAME_CODEC_ODOMETRY);
    w = good_frame();
    w.dtheta_rad = 3.1416;
    expect_reject(&w, FRAME_CODEC_ODOMETRY);
    w = good_frame();
    w.dtheta_rad = -3.1416;
    expect_reject(&w, FRAME_CODEC_ODOMETRY);
    w = good_frame();
    w.dtheta_rad = PI;
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.odom_dtheta_bam, -32768);
}

static void test_rejects_range_ring_out_of_range(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.range_count = -1;
    expect_reject(&w, FRAME_CODEC_RANGE_COUNT);
    w.range_count = EXPLORE_MAX_RANGE_BEAMS + 1;
    expect_reject(&w, FRAME_CODEC_RANGE_COUNT);
    w.range_count = INT16_MAX;
    expect_reject(&w, FRAME_CODEC_RANGE_COUNT);

    const double bad_max[] = {0.0, -1.0, 0.0004, 65.536, 1e300};
    for (size_t i = 0; i < sizeof bad_max / sizeof bad_max[0]; ++i) {
        w = good_frame();
        w.range_max_m = bad_max[i];
        expect_reject(&w, FRAME_CODEC_RANGE_MAX);
    }

    w = good_frame();
    w.range_m[3] = -0.001;
    expect_reject(&w, FRAME_CODEC_BEAM);
    w = good_frame();
    w.range_m[7] = 5.0001; /* beyond range_max */
    expect_reject(&w, FRAME_CODEC_BEAM);
}

static void test_rejects_observations_out_of_range(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.obs_count = -1;
    expect_reject(&w, FRAME_CODEC_OBS_COUNT);
    w.obs_count = EXPLORE_MAX_OBSERVATIONS + 1;
    expect_reject(&w, FRAME_CODEC_OBS_COUNT);

    w = good_frame();
    w.obs[1].id = -1;
    expect_reject(&w, FRAME_CODEC_OBS_ID);
    w.obs[1].id = EXPLORE_MAX_LANDMARK_ID + 1;
    expect_reject(&w, FRAME_CODEC_OBS_ID);

    double *ranges[] = {&w.obs[0].range_m, &w.obs[0].range_bound_m};
    for (size_t i = 0; i < 2; ++i) {
        w = good_frame();
        *ranges[i] = -0.001;
        expect_reject(&w, FRAME_CODEC_OBS_RANGE);
        w = good_frame();
        *ranges[i] = FRAME_CODEC_MAX_LENGTH_M + 0.001;
        expect_reject(&w, FRAME_CODEC_OBS_RANGE);
    }

    double *angles[] = {&w.obs[0].bearing_rad, &w.obs[0].heading_rad};
    for (size_t i = 0; i < 2; ++i) {
        w = good_frame();
        *angles[i] = 3.1416;
        expect_reject(&w, FRAME_CODEC_OBS_ANGLE);
        w = good_frame();
        *angles[i] = -3.1416;
        expect_reject(&w, FRAME_CODEC_OBS_ANGLE);
    }
    double *bounds[] = {&w.obs[0].bearing_bound_rad, &w.obs[0].heading_bound_rad};
    for (size_t i = 0; i < 2; ++i) {
        w = good_frame();
        *bounds[i] = -0.001;
        expect_reject(&w, FRAME_CODEC_OBS_ANGLE);
        w = good_frame();
        *bounds[i] = 3.1416;
        expect_reject(&w, FRAME_CODEC_OBS_ANGLE);
    }

    /* Full capacity is fine. */
    w = good_frame();
    w.obs_count = EXPLORE_MAX_OBSERVATIONS;
    for (int i = 0; i < EXPLORE_MAX_OBSERVATIONS; ++i) {
        w.obs[i] = w.obs[0];
        w.obs[i].id = i + 1;
    }
    sensor_frame_t f;
    assert_int_equal(convert(&w, &f), FRAME_CODEC_OK);
    assert_int_equal(f.obs_count, EXPLORE_MAX_OBSERVATIONS);
    assert_int_equal(f.obs[EXPLORE_MAX_OBSERVATIONS - 1].id, EXPLORE_MAX_OBSERVATIONS);
}

static void test_peek_seq_of_truncated_packets(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    w.seq = 123456789012LL;
    w.utime = 77;
    uint8_t buf[2048];
    int n = explore_sensor_frame_t_encode(buf, 0, (int)sizeof buf, &w);
    assert_true(n > 24);

    explore_sensor_frame_t back;
    assert_true(explore_sensor_frame_t_decode(buf, 0, n / 2, &back) < 0);
    int64_t seq = 0;
    int64_t utime = 0;
    assert_true(frame_codec_peek_seq(buf, (size_t)n / 2, &seq, &utime));
    assert_int_equal(seq, 123456789012LL);
    assert_int_equal(utime, 77);
    assert_true(frame_codec_peek_seq(buf, 24, &seq, &utime));
    assert_false(frame_codec_peek_seq(buf, 23, &seq, &utime));
    assert_false(frame_codec_peek_seq(NULL, 100, &seq, &utime));

    /* Another type's fingerprint: not ours, seq unreadable. */
    explore_motion_cmd_t cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.seq = 5;
    n = explore_motion_cmd_t_encode(buf, 0, (int)sizeof buf, &cmd);
    assert_true(n > 24);
    assert_false(frame_codec_peek_seq(buf, (size_t)n, &seq, &utime));
}

static void test_decode_refuses_trailing_bytes(void **state)
{
    (void)state;
    explore_sensor_frame_t w = good_frame();
    uint8_t buf[4096];
    const int n = explore_sensor_frame_t_encode(buf, 0, (int)sizeof buf, &w);
    assert_true(n > 24);
    explore_sensor_frame_t back;
    assert_int_equal(frame_codec_decode(buf, (size_t)n, &back), FRAME_CODEC_OK);
    assert_int_equal(back.seq, 41);
    assert_int_equal(back.obs[1].id, 65535);
    /* one byte more, or eight, or another whole frame after it: refused, its seq still read */
    const size_t extra[] = {1u, 8u, (size_t)n};
    for (size_t k = 0; k < sizeof extra / sizeof extra[0]; ++k) {
        memcpy(buf + n, buf, (size_t)n); /* whatever follows: here the frame again */
        memset(&back, 0xA5, sizeof back);
        assert_int_equal(frame_codec_decode(buf, (size_t)n + extra[k], &back), FRAME_CODEC_TRAILING);
        assert_int_equal(back.seq, 41);
        assert_int_equal(back.utime, 4100000);
    }
    /* too short, another type, nothing at all: no sensor_frame_t */
    assert_int_equal(frame_codec_decode(buf, (size_t)n - 1u, &back), FRAME_CODEC_DECODE);
    assert_int_equal(back.seq, 0);
    assert_int_equal(frame_codec_decode(buf, 0, &back), FRAME_CODEC_DECODE);
    assert_int_equal(frame_codec_decode(NULL, 100, &back), FRAME_CODEC_DECODE);
    explore_motion_cmd_t cmd;
    memset(&cmd, 0, sizeof cmd);
    const int m = explore_motion_cmd_t_encode(buf, 0, (int)sizeof buf, &cmd);
    assert_int_equal(frame_codec_decode(buf, (size_t)m, &back), FRAME_CODEC_DECODE);
    assert_string_equal(frame_codec_result_name(FRAME_CODEC_TRAILING), "trailing");
}

static void test_commands_convert_back_to_si(void **state)
{
    (void)state;
    motion_cmd_t c = {.seq = 9, .v_mm_s = 250, .omega_bam_s = -16384, .state = EXPLORER_STATE_TRAVEL};
    explore_motion_cmd_t w;
    frame_codec_cmd_to_wire(&c, 900000, &w);
    assert_int_equal(w.seq, 9);
    assert_int_equal(w.utime, 900000);
    assert_true(fabs(w.v_m_s - 0.25) < 1e-12);
    assert_true(fabs(w.omega_rad_s + PI / 2) < 1e-12);
    assert_int_equal(w.state, EXPLORE_MOTION_CMD_T_STATE_TRAVEL);
    assert_int_equal(w.frame_status, EXPLORE_MOTION_CMD_T_FRAME_OK);
    assert_int_equal(w.reject_reason, 0);

    c.seq = UINT32_MAX;
    frame_codec_cmd_to_wire(&c, 0, &w);
    assert_int_equal(w.seq, (int64_t)UINT32_MAX);

    frame_codec_stop_cmd(-7, 11, EXPLORER_STATE_STOPPED, FRAME_CODEC_SEQ, &w);
    assert_int_equal(w.seq, -7);
    assert_int_equal(w.utime, 11);
    assert_true(w.v_m_s == 0.0 && w.omega_rad_s == 0.0);
    assert_int_equal(w.state, EXPLORE_MOTION_CMD_T_STATE_STOPPED);
    assert_int_equal(w.frame_status, EXPLORE_MOTION_CMD_T_FRAME_REJECTED_BRIDGE);
    assert_int_equal(w.reject_reason, EXPLORE_EXPLORER_STATUS_T_REJECT_SEQ);
}

static void test_result_names_are_distinct(void **state)
{
    (void)state;
    for (int i = 0; i < FRAME_CODEC_RESULT_COUNT; ++i) {
        const char *a = frame_codec_result_name((frame_codec_result_t)i);
        assert_non_null(a);
        assert_string_not_equal(a, "unknown");
        for (int j = 0; j < i; ++j) {
            assert_string_not_equal(a, frame_codec_result_name((frame_codec_result_t)j));
        }
    }
    assert_string_equal(frame_codec_result_name(FRAME_CODEC_RESULT_COUNT), "unknown");
}

static void test_control_packets(void **state)
{
    (void)state;
    uint8_t buf[256];
    explore_control_t c;
    memset(&c, 0, sizeof c);
    c.utime = 5;
    c.seq = 4000000000LL;
    c.source = (char *)"explore-ctl";
    c.cmd = EXPLORE_CONTROL_T_CMD_SEARCH;
    c.arg = 42;
    const int n = explore_control_t_encode(buf, 0, (int)sizeof buf, &c);
    assert_true(n > 0);
    explore_control_t got;
    assert_null(frame_codec_control(buf, (size_t)n, &got));
    assert_int_equal(got.seq, 4000000000LL);
    assert_int_equal(got.cmd, EXPLORE_CONTROL_T_CMD_SEARCH);
    assert_int_equal(got.arg, 42);
    assert_true(frame_codec_control_from(&got, "explore-ctl"));
    assert_false(frame_codec_control_from(&got, "hostsim"));
    assert_false(frame_codec_control_from(&got, NULL));
    explore_control_t_decode_cleanup(&got);
    /* one byte more, one less, garbage, a seq beyond 32 bits or below 0 */
    assert_string_equal(frame_codec_control(buf, (size_t)n + 1u, &got), "bytes after the control_t");
    assert_null(got.source);
    assert_string_equal(frame_codec_control(buf, (size_t)n - 1u, &got), "not a control_t");
    memset(buf, 0x5A, sizeof buf);
    assert_string_equal(frame_codec_control(buf, 40, &got), "not a control_t");
    const int64_t bad_seq[] = {-1, 4294967296LL};
    for (size_t k = 0; k < 2; ++k) {
        c.seq = bad_seq[k];
        const int m = explore_control_t_encode(buf, 0, (int)sizeof buf, &c);
        assert_string_equal(frame_codec_control(buf, (size_t)m, &got), "seq outside 0..2^32-1");
        assert_null(got.source);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_frame_converts),
        cmocka_unit_test(test_lengths_round_to_nearest_half_away_from_zero),
        cmocka_unit_test(test_angles_round_and_wrap),
        cmocka_unit_test(test_bounds_round_outward),
        cmocka_unit_test(test_bounds_contain_the_true_interval),
        cmocka_unit_test(test_observation_bounds_in_frame_round_outward),
        cmocka_unit_test(test_range_ring_keeps_hits_and_misses_apart),
        cmocka_unit_test(test_rejects_nan_and_inf_everywhere),
        cmocka_unit_test(test_rejects_seq_and_utime_out_of_range),
        cmocka_unit_test(test_rejects_odometry_out_of_range),
        cmocka_unit_test(test_rejects_range_ring_out_of_range),
        cmocka_unit_test(test_rejects_observations_out_of_range),
        cmocka_unit_test(test_peek_seq_of_truncated_packets),
        cmocka_unit_test(test_decode_refuses_trailing_bytes),
        cmocka_unit_test(test_commands_convert_back_to_si),
        cmocka_unit_test(test_result_names_are_distinct),
        cmocka_unit_test(test_control_packets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
