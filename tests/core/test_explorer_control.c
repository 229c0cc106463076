/*
 * test_explorer_control.c — the operator's commands in every state (accepted or refused, and
 * what each does to the next step), the start placed as home and the return to it, and
 * snapshots: a restored explorer goes on exactly as the one it was taken from, and every kind of
 * bad snapshot is refused with the explorer left untouched.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "explore/explorer.h"
#include "explorer_internal.h"
#include "explorer_script.h"

static explorer_t ex_a, ex_b;
static uint8_t snap[EXPLORER_SNAPSHOT_BYTES];
static uint8_t snap2[EXPLORER_SNAPSHOT_BYTES];

static uint32_t ctl_seq;

static explorer_control_result_t send(explorer_t *ex, uint32_t cmd, int32_t arg)
{
    explorer_control_result_t r = EXPLORER_CTL_NONE;
    assert_int_equal(explorer_control(ex, ++ctl_seq, cmd, arg, &r), EXPLORE_OK);
    return r;
}

/* Frame `seq`: landmark 5 seen from 2 m in front of it (the robot facing it), open all round. */
static sensor_frame_t seeing(uint32_t seq)
{
    sensor_frame_t f = script_frame(seq, 3500);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    return f;
}

/* An explorer that has stepped `frames` frames seeing landmark 5. */
static explorer_t *running(explorer_t *ex, uint32_t frames)
{
    const explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    ctl_seq = 0;
    for (uint32_t k = 1; k <= frames; ++k) {
        const sensor_frame_t f = seeing(k);
        (void)script_step(ex, &f);
    }
    return ex;
}

static void test_crc32_reference_vector(void **state)
{
    (void)state;
    const uint8_t v[] = "123456789";
    assert_int_equal(explorer_crc32(0u, v, 9u), 0xCBF43926u);
    /* chained in two pieces as in one */
    assert_int_equal(explorer_crc32(explorer_crc32(0u, v, 4u), v + 4, 5u), 0xCBF43926u);
}

static void test_every_command_before_the_first_frame(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex_a, &def), EXPLORE_OK);
    ctl_seq = 0;
    /* nothing to act on yet, but an estop is taken at any time, and its reset */
    for (uint32_t c = EXPLORER_CTL_EXPLORE; c <= EXPLORER_CTL_RETURN_HOME; ++c) {
        assert_int_equal(send(&ex_a, c, 7), EXPLORER_CTL_REFUSED_STATE);
    }
    assert_int_equal(send(&ex_a, EXPLORER_CTL_RESET, 0), EXPLORER_CTL_REFUSED_STATE); /* no estop to clear */
    assert_int_equal(send(&ex_a, EXPLORER_CTL_ESTOP, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(send(&ex_a, EXPLORER_CTL_RESET, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(send(&ex_a, 0, 0), EXPLORER_CTL_REFUSED_UNKNOWN);
    assert_int_equal(send(&ex_a, 9, 0), EXPLORER_CTL_REFUSED_UNKNOWN);
    assert_int_equal(send(&ex_a, 0xFFFFFFFFu, 0), EXPLORER_CTL_REFUSED_UNKNOWN);
    const explorer_control_status_t *c = explorer_control_status(&ex_a);
    assert_int_equal(c->accepted, 2);
    assert_int_equal(c->refused, 10);
    assert_int_equal(c->last_result, EXPLORER_CTL_REFUSED_UNKNOWN);
}

static void test_sequence_rule(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 2);
    explorer_control_result_t r;
    assert_int_equal(explorer_control(ex, 100, EXPLORER_CTL_PAUSE, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_ACCEPTED);
    /* the same seq again, or one behind: a replay, refused and counted; it changes nothing */
    assert_int_equal(explorer_control(ex, 100, EXPLORER_CTL_RESUME, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_REFUSED_SEQ);
    assert_int_equal(explorer_control(ex, 99, EXPLORER_CTL_RESUME, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_REFUSED_SEQ);
    assert_true(explorer_control_status(ex)->paused);
    assert_int_equal(explorer_control_status(ex)->last_seq, 100);
    /* ahead by less than 2^31, also across the wrap */
    assert_int_equal(explorer_control(ex, 0xFFFFFFFFu, EXPLORER_CTL_RESUME, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_REFUSED_SEQ); /* 2^32 - 101 ahead: behind, by the rule */
    assert_int_equal(explorer_control(ex, 101, EXPLORER_CTL_RESUME, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_ACCEPTED);
    assert_int_equal(explorer_control(ex, 0x80000064u, EXPLORER_CTL_PAUSE, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_ACCEPTED); /* 2^31 - 1 ahead */
    assert_int_equal(explorer_control(ex, 5u, EXPLORER_CTL_RESUME, 0, &r), EXPLORE_OK);
    assert_int_equal(r, EXPLORER_CTL_ACCEPTED); /* across the wrap */
    assert_int_equal(explorer_control(NULL, 6u, EXPLORER_CTL_PAUSE, 0, &r), EXPLORE_ERR_ARG);
    assert_int_equal(explorer_control(ex, 6u, EXPLORER_CTL_PAUSE, 0, NULL), EXPLORE_ERR_ARG);
}

static void test_pause_holds_still_and_resume_goes_on(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 3);
    const explorer_state_t before = explorer_state(ex);
    assert_int_equal(send(ex, EXPLORER_CTL_PAUSE, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(send(ex, EXPLORER_CTL_PAUSE, 0), EXPLORER_CTL_ACCEPTED); /* again: still paused */
    /* while paused: stops, reported as STOPPED; perception goes on (landmark 6 comes into the list) */
    sensor_frame_t f = seeing(4);
    script_see(&f, 6, 1500, 500, SCRIPT_DEG(180));
    motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
    assert_int_equal(c.state, EXPLORER_STATE_STOPPED);
    assert_int_equal(explorer_landmark_count(ex), 2);
    assert_int_equal(explorer_state(ex), before);
    assert_int_equal(send(ex, EXPLORER_CTL_RESUME, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(send(ex, EXPLORER_CTL_RESUME, 0), EXPLORER_CTL_REFUSED_STATE); /* not paused now */
    f = seeing(5);
    c = script_step(ex, &f);
    assert_int_not_equal(c.state, EXPLORER_STATE_STOPPED);
}

static void test_estop_is_latched_until_reset(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 3);
    assert_int_equal(send(ex, EXPLORER_CTL_ESTOP, 0), EXPLORER_CTL_ACCEPTED);
    for (uint32_t k = 0; k < 5u; ++k) {
        const sensor_frame_t f = seeing(4u + k);
        const motion_cmd_t c = script_step(ex, &f);
        assert_int_equal(c.v_mm_s, 0);
        assert_int_equal(c.omega_bam_s, 0);
        assert_int_equal(c.state, EXPLORER_STATE_STOPPED);
    }
    for (uint32_t c = EXPLORER_CTL_EXPLORE; c <= EXPLORER_CTL_ESTOP; ++c) {
        assert_int_equal(send(ex, c, 5), EXPLORER_CTL_REFUSED_ESTOP);
    }
    assert_true(explorer_control_status(ex)->estop);
    assert_int_equal(send(ex, EXPLORER_CTL_RESET, 0), EXPLORER_CTL_ACCEPTED);
    /* reset leaves it held, as after pause */
    assert_false(explorer_control_status(ex)->estop);
    assert_true(explorer_control_status(ex)->paused);
    sensor_frame_t f = seeing(20);
    assert_int_equal(script_step(ex, &f).state, EXPLORER_STATE_STOPPED);
    assert_int_equal(send(ex, EXPLORER_CTL_RESUME, 0), EXPLORER_CTL_ACCEPTED);
    f = seeing(21);
    assert_int_not_equal(script_step(ex, &f).state, EXPLORER_STATE_STOPPED);
}

static void test_estop_during_a_circuit(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 2);
    explorer_impl(ex)->target = 0;
    explorer_begin_circuit(explorer_impl(ex));
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_int_equal(send(ex, EXPLORER_CTL_ESTOP, 0), EXPLORER_CTL_ACCEPTED);
    sensor_frame_t f = seeing(3);
    script_wall(&f, -SCRIPT_DEG(100), -SCRIPT_DEG(80), 400); /* the boundary on the right */
    const motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE); /* where it was, halted */
}

static void test_stop_finishes_and_explore_goes_on(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 3);
    assert_int_equal(send(ex, EXPLORER_CTL_STOP, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_DONE);
    assert_true(explorer_control_status(ex)->stopped);
    explorer_landmark_report_t lr;
    assert_int_equal(explorer_landmark(ex, 0, &lr), EXPLORE_OK);
    assert_int_equal(lr.state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(lr.reason, EXPLORER_REASON_STOPPED);
    sensor_frame_t f = seeing(4);
    assert_int_equal(script_step(ex, &f).state, EXPLORER_STATE_DONE);
    assert_int_equal(send(ex, EXPLORER_CTL_RESUME, 0), EXPLORER_CTL_REFUSED_STATE);
    assert_int_equal(send(ex, EXPLORER_CTL_EXPLORE, 0), EXPLORER_CTL_ACCEPTED);
    assert_false(explorer_control_status(ex)->stopped);
    assert_int_equal(explorer_landmark(ex, 0, &lr), EXPLORE_OK);
    assert_int_equal(lr.reason, EXPLORER_REASON_NONE);
    f = seeing(5);
    assert_int_not_equal(script_step(ex, &f).state, EXPLORER_STATE_DONE);
}

static void test_search_takes_a_valid_id(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 2);
    assert_int_equal(send(ex, EXPLORER_CTL_SEARCH, 0), EXPLORER_CTL_REFUSED_ARG);
    assert_int_equal(send(ex, EXPLORER_CTL_SEARCH, -3), EXPLORER_CTL_REFUSED_ARG);
    assert_int_equal(send(ex, EXPLORER_CTL_SEARCH, EXPLORE_MAX_LANDMARK_ID + 1), EXPLORER_CTL_REFUSED_ARG);
    assert_int_equal(send(ex, EXPLORER_CTL_SEARCH, 42), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(explorer_impl(ex)->def.mode, EXPLORER_MODE_SEARCH);
    assert_int_equal(explorer_impl(ex)->def.search_target, 42);
    /* searching for one already seen and confirmed ends it found */
    assert_int_equal(send(ex, EXPLORER_CTL_SEARCH, 5), EXPLORER_CTL_ACCEPTED);
    for (uint32_t k = 3; k < 40u && explorer_state(ex) != EXPLORER_STATE_DONE; ++k) {
        const sensor_frame_t f = seeing(k);
        (void)script_step(ex, &f);
    }
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_FOUND);
    assert_int_equal(send(ex, EXPLORER_CTL_EXPLORE, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(explorer_impl(ex)->def.mode, EXPLORER_MODE_EXPLORE);
}

/* The state an explorer is put in for the table below. */
typedef enum ctl_state {
    CS_RUNNING, CS_CIRCUIT, CS_PAUSED, CS_ESTOP, CS_STOPPED, CS_HOMING, CS_COUNT
} ctl_state_t;

static explorer_t *in_state(ctl_state_t s)
{
    explorer_t *ex = running(&ex_a, 3);
    switch (s) {
    case CS_CIRCUIT:
        explorer_impl(ex)->target = 0;
        explorer_begin_circuit(explorer_impl(ex));
        break;
    case CS_PAUSED: assert_int_equal(send(ex, EXPLORER_CTL_PAUSE, 0), EXPLORER_CTL_ACCEPTED); break;
    case CS_ESTOP: assert_int_equal(send(ex, EXPLORER_CTL_ESTOP, 0), EXPLORER_CTL_ACCEPTED); break;
    case CS_STOPPED: assert_int_equal(send(ex, EXPLORER_CTL_STOP, 0), EXPLORER_CTL_ACCEPTED); break;
    case CS_HOMING: assert_int_equal(send(ex, EXPLORER_CTL_RETURN_HOME, 0), EXPLORER_CTL_ACCEPTED); break;
    default: break;
    }
    return ex;
}

/* Every command in every state: the answer, and then a step of what it leaves. */
static void test_every_command_in_every_state(void **state)
{
    (void)state;
    enum { A = EXPLORER_CTL_ACCEPTED, E = EXPLORER_CTL_REFUSED_ESTOP, S = EXPLORER_CTL_REFUSED_STATE };
    /* rows: explore, search 5, pause, resume, stop, return home, estop, reset */
    static const int want[CS_COUNT][8] = {
        [CS_RUNNING] = {A, A, A, S, A, A, A, S},
        [CS_CIRCUIT] = {A, A, A, S, A, A, A, S},
        [CS_PAUSED] = {A, A, A, A, A, A, A, S},
        [CS_ESTOP] = {E, E, E, E, E, E, E, A},
        [CS_STOPPED] = {A, A, A, S, A, A, A, S},
        [CS_HOMING] = {A, A, A, S, A, A, A, S},
    };
    for (int s = 0; s < CS_COUNT; ++s) {
        for (uint32_t c = EXPLORER_CTL_EXPLORE; c <= EXPLORER_CTL_RESET; ++c) {
            explorer_t *ex = in_state((ctl_state_t)s);
            const explorer_control_status_t before = *explorer_control_status(ex);
            const explorer_control_result_t r = send(ex, c, 5);
            if ((int)r != want[s][c - 1u]) {
                print_error("state %d, command %u: answer %d, wanted %d\n", s, c, (int)r, want[s][c - 1u]);
            }
            assert_int_equal(r, want[s][c - 1u]);
            const explorer_control_status_t *after = explorer_control_status(ex);
            assert_int_equal(after->accepted + after->refused, before.accepted + before.refused + 1u);
            /* the step after: a held robot is still; an estop holds whatever came after it */
            sensor_frame_t f = seeing(10);
            const motion_cmd_t m = script_step(ex, &f);
            if (after->estop || after->paused) {
                assert_int_equal(m.v_mm_s, 0);
                assert_int_equal(m.omega_bam_s, 0);
                assert_int_equal(m.state, EXPLORER_STATE_STOPPED);
            }
            if (r == EXPLORER_CTL_ACCEPTED && c == EXPLORER_CTL_STOP) {
                assert_int_equal(m.state, EXPLORER_STATE_DONE);
            }
        }
    }
}

static void test_home_is_placed_from_the_start(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex_a, &def), EXPLORE_OK);
    ctl_seq = 0;
    /* 10 frames of 100 mm straight ahead with nothing in view: the start is 1 m behind */
    for (uint32_t k = 1; k <= 10u; ++k) {
        sensor_frame_t f = script_frame(k, 3500);
        script_odom(&f, 100, 0, 0);
        (void)script_step(&ex_a, &f);
    }
    assert_int_equal(send(&ex_a, EXPLORER_CTL_RETURN_HOME, 0), EXPLORER_CTL_REFUSED_NO_HOME);
    assert_false(explorer_control_status(&ex_a)->home_known);
    /* then landmark 5, the robot 2 m in front of it and facing it: the start 3 m in front */
    sensor_frame_t f = seeing(11);
    (void)script_step(&ex_a, &f);
    const explorer_control_status_t *c = explorer_control_status(&ex_a);
    assert_true(c->home_known);
    assert_int_equal(c->home_id, 5);
    assert_in_range(explorer_impl(&ex_a)->home_pt.x_mm, 2950, 3050);
    assert_in_range(explorer_impl(&ex_a)->home_pt.y_mm + 50, 0, 100);
    assert_in_range(c->home_dist_mm, 950, 1050);
    assert_true(c->home_bound_mm > 0 && c->home_bound_mm < 200);
}

static void test_return_home_travels_and_arrives(void **state)
{
    (void)state;
    explorer_t *ex = running(&ex_a, 1); /* the start: 2 m in front of landmark 5 */
    assert_int_equal(send(ex, EXPLORER_CTL_RETURN_HOME, 0), EXPLORER_CTL_ACCEPTED);
    assert_int_equal(explorer_control_status(ex)->home, EXPLORER_HOME_GOING);
    /* still there: arrived at once */
    sensor_frame_t f = seeing(2);
    motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(explorer_control_status(ex)->home, EXPLORER_HOME_ARRIVED);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    /* 1.5 m away, 1 m to the side of the start, facing the landmark: it heads for the start */
    ex = running(&ex_b, 1);
    f = script_frame(2, 3500);
    script_see(&f, 5, 2000, 1500, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    assert_int_equal(send(ex, EXPLORER_CTL_RETURN_HOME, 0), EXPLORER_CTL_ACCEPTED);
    f = script_frame(3, 3500);
    script_see(&f, 5, 2000, 1500, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(explorer_control_status(ex)->home, EXPLORER_HOME_GOING);
    assert_in_range(explorer_control_status(ex)->home_dist_mm, 1450, 1550);
    assert_true(c.v_mm_s != 0 || c.omega_bam_s != 0);
    /* the start to the robot's left (y smaller in the landmark's frame, the robot facing -x): it
     * turns left or goes, never away */
    assert_true(c.omega_bam_s >= 0);
    /* at the start: arrived */
    f = script_frame(4, 3500);
    script_see(&f, 5, 2000, 100, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(explorer_control_status(ex)->home, EXPLORER_HOME_ARRIVED);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
}

static void test_snapshot_restores_exactly(void **state)
{
    (void)state;
    explorer_t *a = running(&ex_a, 30);
    (void)send(a, EXPLORER_CTL_PAUSE, 0);
    (void)send(a, EXPLORER_CTL_RESUME, 0);
    assert_int_equal(explorer_snapshot_save(a, snap, sizeof snap), EXPLORE_OK);
    assert_int_equal(explorer_snapshot_save(a, snap, sizeof snap - 1u), EXPLORE_ERR_ARG);
    const explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex_b, &def), EXPLORE_OK);
    explorer_snapshot_error_t why = EXPLORER_SNAPSHOT_CRC;
    assert_int_equal(explorer_snapshot_load(&ex_b, &def, snap, sizeof snap, &why), EXPLORE_OK);
    assert_int_equal(why, EXPLORER_SNAPSHOT_OK);
    assert_memory_equal(&ex_a, &ex_b, sizeof ex_a);
    /* both go on alike, frame by frame */
    for (uint32_t k = 31; k < 80u; ++k) {
        sensor_frame_t f = seeing(k);
        script_odom(&f, 20, 0, (int32_t)(k % 7u) * 30);
        const motion_cmd_t ca = script_step(&ex_a, &f);
        const motion_cmd_t cb = script_step(&ex_b, &f);
        assert_memory_equal(&ca, &cb, sizeof ca);
    }
    assert_int_equal(explorer_control_status(&ex_b)->accepted, 2);
}

static void expect_refused(const uint8_t *buf, uint32_t len, const explorer_def_t *def, explorer_snapshot_error_t want)
{
    /* ex_b holds a known state; a refused load leaves every byte of it as it was */
    memcpy(snap2, &ex_b, sizeof ex_b);
    explorer_snapshot_error_t why = EXPLORER_SNAPSHOT_OK;
    assert_int_equal(explorer_snapshot_load(&ex_b, def, buf, len, &why), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(why, want);
    assert_memory_equal(snap2, &ex_b, sizeof ex_b);
    assert_non_null(explorer_snapshot_error_name(why));
}

static void test_bad_snapshots_are_refused_whole(void **state)
{
    (void)state;
    static uint8_t bad[EXPLORER_SNAPSHOT_BYTES + 1u];
    explorer_t *a = running(&ex_a, 12);
    assert_int_equal(explorer_snapshot_save(a, snap, sizeof snap), EXPLORE_OK);
    const explorer_def_t def = explorer_default_def();
    (void)running(&ex_b, 3);
    /* truncated: nothing, a header only, one byte short, one byte more */
    expect_refused(snap, 0u, &def, EXPLORER_SNAPSHOT_TRUNCATED);
    expect_refused(snap, EXPLORER_SNAPSHOT_HEADER_BYTES, &def, EXPLORER_SNAPSHOT_TRUNCATED);
    expect_refused(snap, EXPLORER_SNAPSHOT_BYTES - 1u, &def, EXPLORER_SNAPSHOT_TRUNCATED);
    memcpy(bad, snap, sizeof snap);
    expect_refused(bad, EXPLORER_SNAPSHOT_BYTES + 1u, &def, EXPLORER_SNAPSHOT_TRUNCATED);
    /* not a snapshot */
    memcpy(bad, snap, sizeof snap);
    bad[0] = 'X';
    expect_refused(bad, EXPLORER_SNAPSHOT_BYTES, &def, EXPLORER_SNAPSHOT_MAGIC);
    /* another format version */
    memcpy(bad, snap, sizeof snap);
    bad[4] = (uint8_t)(EXPLORER_SNAPSHOT_VERSION + 1u);
    expect_refused(bad, EXPLORER_SNAPSHOT_BYTES, &def, EXPLORER_SNAPSHOT_VERSION_MISMATCH);
    /* another layout */
    memcpy(bad, snap, sizeof snap);
    bad[8] ^= 1u;
    expect_refused(bad, EXPLORER_SNAPSHOT_BYTES, &def, EXPLORER_SNAPSHOT_LAYOUT);
    /* one bit flipped anywhere in the state, or in the CRC */
    const uint32_t where[] = {EXPLORER_SNAPSHOT_HEADER_BYTES, EXPLORER_SNAPSHOT_HEADER_BYTES + 5000u,
                              EXPLORER_SNAPSHOT_BYTES - 5u, EXPLORER_SNAPSHOT_BYTES - 1u};
    for (uint32_t i = 0; i < sizeof where / sizeof where[0]; ++i) {
        memcpy(bad, snap, sizeof snap);
        bad[where[i]] ^= 0x10u;
        expect_refused(bad, EXPLORER_SNAPSHOT_BYTES, &def, EXPLORER_SNAPSHOT_CRC);
    }
    /* made with other settings */
    explorer_def_t other = explorer_default_def();
    other.robot_radius_mm += 10;
    expect_refused(snap, EXPLORER_SNAPSHOT_BYTES, &other, EXPLORER_SNAPSHOT_DEF);
    assert_int_equal(explorer_snapshot_load(NULL, &def, snap, sizeof snap, NULL), EXPLORE_ERR_ARG);
    assert_int_equal(explorer_snapshot_load(&ex_b, &def, snap, sizeof snap, NULL), EXPLORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc32_reference_vector),
        cmocka_unit_test(test_every_command_before_the_first_frame),
        cmocka_unit_test(test_sequence_rule),
        cmocka_unit_test(test_pause_holds_still_and_resume_goes_on),
        cmocka_unit_test(test_estop_is_latched_until_reset),
        cmocka_unit_test(test_estop_during_a_circuit),
        cmocka_unit_test(test_stop_finishes_and_explore_goes_on),
        cmocka_unit_test(test_search_takes_a_valid_id),
        cmocka_unit_test(test_every_command_in_every_state),
        cmocka_unit_test(test_home_is_placed_from_the_start),
        cmocka_unit_test(test_return_home_travels_and_arrives),
        cmocka_unit_test(test_snapshot_restores_exactly),
        cmocka_unit_test(test_bad_snapshots_are_refused_whole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
