/*
 * test_explorer.c — the core's entry point: argument checks, frame checks and counters.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "explore/explorer.h"

static sensor_frame_t frame_with_seq(uint32_t seq)
{
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = seq;
    f.range_count = 16;
    f.range_max_mm = 4000;
    for (int i = 0; i < 16; ++i) {
        f.range_mm[i] = 1500;
    }
    return f;
}

static void test_init_rejects_bad_arguments(void **state)
{
    (void)state;
    explorer_t ex;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(NULL, &def), EXPLORE_ERR_ARG);
    assert_int_equal(explorer_init(&ex, NULL), EXPLORE_ERR_ARG);
    def.mode = (explorer_mode_t)7;
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_ERR_ARG);
    def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    assert_int_equal(ex.state, EXPLORER_STATE_IDLE);
}

static void test_step_answers_every_frame_with_its_sequence(void **state)
{
    (void)state;
    explorer_t ex;
    explorer_def_t def = explorer_default_def();
    def.mode = EXPLORER_MODE_HOLD; /* hold: every answer is a stop */
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    for (uint32_t k = 1; k <= 100; ++k) {
        sensor_frame_t f = frame_with_seq(k);
        motion_cmd_t cmd;
        memset(&cmd, 0xA5, sizeof cmd);
        assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
        assert_int_equal(cmd.seq, k);
        assert_int_equal(cmd.v_mm_s, 0);
        assert_int_equal(cmd.omega_bam_s, 0);
        assert_int_equal(cmd.state, EXPLORER_STATE_STOPPED);
    }
    assert_int_equal(explorer_counters(&ex)->frames, 100);
    assert_int_equal(explorer_counters(&ex)->frames_rejected, 0);
}

static void test_step_refuses_repeated_and_oversized_frames(void **state)
{
    (void)state;
    explorer_t ex;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    sensor_frame_t f = frame_with_seq(5);
    motion_cmd_t cmd;
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    /* the same sequence again, and an older one */
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(cmd.seq, 5);
    assert_int_equal(cmd.v_mm_s, 0);
    f.seq = 4;
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_ERR_BAD_INPUT);
    /* counts beyond capacity */
    f = frame_with_seq(6);
    f.obs_count = EXPLORE_MAX_OBSERVATIONS + 1;
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_ERR_BAD_INPUT);
    f = frame_with_seq(7);
    f.range_count = EXPLORE_MAX_RANGE_BEAMS + 1;
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_ERR_BAD_INPUT);
    assert_int_equal(explorer_counters(&ex)->frames_rejected, 4);
    assert_int_equal(explorer_counters(&ex)->frames, 1);
    /* the explorer goes on after bad frames */
    f = frame_with_seq(8);
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    assert_int_equal(explorer_counters(&ex)->frames, 2);
}

static void test_step_counts_bad_elements(void **state)
{
    (void)state;
    explorer_t ex;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    sensor_frame_t f = frame_with_seq(1);
    f.range_mm[3] = 5000; /* beyond range_max_mm */
    f.obs_count = 2;
    f.obs[0].id = 3;
    f.obs[0].range_mm = 2000;
    f.obs[1].id = 4;
    f.obs[1].range_mm = -1; /* negative range */
    motion_cmd_t cmd;
    assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
    assert_int_equal(explorer_counters(&ex)->beams_rejected, 1);
    assert_int_equal(explorer_counters(&ex)->obs_rejected, 1);
}

static void test_status_names(void **state)
{
    (void)state;
    assert_string_equal(explore_status_name(EXPLORE_ERR_FULL), "EXPLORE_ERR_FULL");
    assert_string_equal(explore_status_name((explore_status_t)-99), "EXPLORE_ERR_UNKNOWN");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_rejects_bad_arguments),
        cmocka_unit_test(test_step_answers_every_frame_with_its_sequence),
        cmocka_unit_test(test_step_refuses_repeated_and_oversized_frames),
        cmocka_unit_test(test_step_counts_bad_elements),
        cmocka_unit_test(test_status_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
