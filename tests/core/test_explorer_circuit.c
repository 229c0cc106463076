/*
 * test_explorer_circuit.c — explorer_circuit.c: the approach, circuit closure, the inside test
 * (paper §3, Figure 2), closest approaches and the end of a circuit, on scripted frames and
 * hand-set circuit state.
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

static explorer_t ex_static;

/* An explorer that knows landmarks 5 (slot 0) and 6 (slot 1), circling for 5. */
static explorer_t *circling(const explorer_def_t *def)
{
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, def), EXPLORE_OK);
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, 600, 0, SCRIPT_DEG(180));
    script_see(&f, 6, 2000, 500, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 2);
    explorer_impl(ex)->target = 0;
    explorer_begin_circuit(explorer_impl(ex));
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_int_equal(explorer_impl(ex)->anchor, 0);
    explorer_impl(ex)->lm[0].in_view = 0; /* closure by odometry unless a test says otherwise */
    explorer_impl(ex)->lm[1].in_view = 0;
    return ex;
}

/* A circuit long enough, along a boundary all the way, back at its start by odometry. */
static void set_circuit(explorer_t *ex, int32_t turn_bam, int32_t x_mm, int32_t y_mm)
{
    explorer_impl(ex)->circuit_path_mm = 4000;
    explorer_impl(ex)->circuit_wall_frames = 40;
    explorer_impl(ex)->state_frames = 40;
    explorer_impl(ex)->circuit_turn_bam = turn_bam;
    explorer_impl(ex)->circuit_x_mm = x_mm;
    explorer_impl(ex)->circuit_y_mm = y_mm;
}

static void test_closure_needs_a_full_turn(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    set_circuit(ex, SCRIPT_DEG(320), 0, 0);
    assert_false(explorer_circuit_closed(explorer_impl(ex))); /* at its start, but not round yet */
    set_circuit(ex, SCRIPT_DEG(329), 0, 0);
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(331), 0, 0);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, -SCRIPT_DEG(331), 0, 0); /* either way round */
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    /* round, but not back: the odometry tolerance is circuit_close_mm */
    set_circuit(ex, SCRIPT_DEG(360), 690, 0);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(360), 500, 500);
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
}

static void test_two_full_turns_close_regardless(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    set_circuit(ex, SCRIPT_DEG(680), 5000, 5000);
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(691), 5000, 5000);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, -SCRIPT_DEG(700), 5000, 5000);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    /* ... in the anchor's frame too, however far from the start it says */
    explorer_impl(ex)->lm[0].in_view = 1;
    explorer_impl(ex)->lm[0].track.pose = ipose_make(interval_around(9000, 10), interval_around(0, 10), interval_angle_around(0, 10));
    set_circuit(ex, SCRIPT_DEG(700), 0, 0);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(360), 0, 0);
    assert_false(explorer_circuit_closed(explorer_impl(ex))); /* odometry says back, the anchor says far */
}

static void test_too_short_or_off_the_boundary_does_not_close(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    set_circuit(ex, SCRIPT_DEG(360), 0, 0);
    explorer_impl(ex)->circuit_path_mm = 1499;
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    explorer_impl(ex)->circuit_path_mm = 1500;
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(720), 0, 0);
    explorer_impl(ex)->circuit_path_mm = 1000; /* two turns, but too short */
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(360), 0, 0);
    explorer_impl(ex)->circuit_wall_frames = 19; /* beside a boundary for less than half its frames */
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    explorer_impl(ex)->circuit_wall_frames = 20;
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
}

static void test_closure_in_the_anchor_frame(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    /* the start was (600, 0) in 5's frame (the middle of its box) */
    assert_in_range(explorer_impl(ex)->anchor_start.x_mm, 595, 605);
    assert_true(explorer_impl(ex)->anchor_start.y_mm >= -5 && explorer_impl(ex)->anchor_start.y_mm <= 5);
    explorer_impl(ex)->lm[0].in_view = 1;
    explorer_impl(ex)->lm[0].track.pose = ipose_make(interval_around(1200, 20), interval_around(0, 20), interval_angle_around(0, 10));
    set_circuit(ex, SCRIPT_DEG(360), 5000, 0); /* odometry drifted far: the anchor decides */
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
    explorer_impl(ex)->lm[0].track.pose = ipose_make(interval_around(1400, 20), interval_around(0, 20), interval_angle_around(0, 10));
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    /* the tolerance is a tunable */
    explorer_def_t tight = explorer_default_def();
    tight.tuning.circuit_close_mm = 100;
    ex = circling(&tight);
    set_circuit(ex, SCRIPT_DEG(360), 200, 0);
    assert_false(explorer_circuit_closed(explorer_impl(ex)));
    set_circuit(ex, SCRIPT_DEG(360), 90, 0);
    assert_true(explorer_circuit_closed(explorer_impl(ex)));
}

/* The robot at (x, y) heading h in landmark 5's frame; every beam reads ring_mm. */
static bool inside_from(const explorer_t *ex, int32_t x, int32_t y, int32_t h, int32_t ring_mm)
{
    sensor_frame_t f = script_frame(100, ring_mm);
    script_see(&f, 5, x, y, h);
    return explorer_landmark_inside(explorer_impl_const(ex), &f, &f.obs[0]);
}

static void test_inside_test(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    /* at (500, 0) heading -90°: the landmark is straight to the right, the followed side */
    assert_true(inside_from(ex, 500, 0, -SCRIPT_DEG(90), 450));
    assert_true(inside_from(ex, 500, 0, -SCRIPT_DEG(90), 800)); /* the beam may read up to 300 beyond it */
    assert_false(inside_from(ex, 500, 0, -SCRIPT_DEG(90), 900));
    /* the beam meets nothing near: another obstacle across a gap, or none */
    assert_false(inside_from(ex, 500, 0, -SCRIPT_DEG(90), 3000));
    /* on the other side (the left) */
    assert_false(inside_from(ex, 500, 0, SCRIPT_DEG(90), 450));
    /* behind or ahead: outside the boundary side -160°..-20° */
    assert_false(inside_from(ex, 500, 0, SCRIPT_DEG(190), 450)); /* at -10° */
    assert_true(inside_from(ex, 500, 0, SCRIPT_DEG(210), 450));  /* at -30° */
    assert_false(inside_from(ex, 500, 0, SCRIPT_DEG(10), 450));  /* at 170° */
    /* far: the beam meets a boundary nearer than the landmark, but not near the robot
     * (more than 2 × follow + 300 mm = 1000 mm) */
    assert_true(inside_from(ex, 1500, 0, -SCRIPT_DEG(90), 1000));
    assert_false(inside_from(ex, 1500, 0, -SCRIPT_DEG(90), 1100));
    /* seen through a transparent obstacle: the beam meets the boundary followed, near, and the
     * landmark lies far beyond it (more than 2 × the beam + 300 mm), on another obstacle */
    assert_false(inside_from(ex, 3000, 0, -SCRIPT_DEG(90), 300));
    assert_false(inside_from(ex, 1300, 0, -SCRIPT_DEG(90), 450));
    /* ... but within that share it lies on the boundary the beam met (the back of a pocket too
     * narrow for the beam) */
    assert_true(inside_from(ex, 1200, 0, -SCRIPT_DEG(90), 450));
    /* at a corner of what is followed: the beam nearest the landmark's direction passes the
     * corner by, its neighbour meets the boundary */
    sensor_frame_t f = script_frame(100, 3000);
    script_see(&f, 5, 500, 0, -SCRIPT_DEG(90));
    assert_false(explorer_landmark_inside(explorer_impl_const(ex), &f, &f.obs[0]));
    const int beam = SCRIPT_BEAMS * 3 / 4; /* the one towards -90°, the landmark */
    f.range_mm[beam + 1] = 450;          /* the next one */
    assert_true(explorer_landmark_inside(explorer_impl_const(ex), &f, &f.obs[0]));
    f.range_mm[beam + 1] = 3000;
    f.range_mm[beam - 1] = 450;          /* the one before */
    assert_true(explorer_landmark_inside(explorer_impl_const(ex), &f, &f.obs[0]));
    f.range_mm[beam - 1] = 3000;
    f.range_mm[beam + 2] = 450; /* two beams away: not the landmark's boundary */
    assert_false(explorer_landmark_inside(explorer_impl_const(ex), &f, &f.obs[0]));
    /* the side is a tunable */
    explorer_def_t wide = explorer_default_def();
    wide.tuning.inside_side_min_bam = SCRIPT_DEG(5);
    ex = circling(&wide);
    assert_true(inside_from(ex, 500, 0, SCRIPT_DEG(190), 450));
}

static void test_record_keeps_the_closest_approach(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, -1); /* forgotten when the circuit began */
    const int32_t x[] = {800, 500, 700};
    const int32_t ring[] = {450, 3000, 450};
    for (int i = 0; i < 3; ++i) {
        sensor_frame_t f = script_frame(100u + (uint32_t)i, ring[i]);
        script_see(&f, 5, x[i], 0, -SCRIPT_DEG(90));
        explorer_record_closest(explorer_impl(ex), &f);
    }
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, 500);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_inside, 0); /* at 500 mm the beam met nothing near */
    assert_int_equal(explorer_impl(ex)->lm[1].closest_mm, -1);    /* never in view */
    sensor_frame_t f = script_frame(200, 450);
    script_see(&f, 5, 400, 0, -SCRIPT_DEG(90));
    script_see(&f, 77, 400, 0, -SCRIPT_DEG(90)); /* not a known landmark: ignored */
    explorer_record_closest(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, 400);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_inside, 1);
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 2);
}

/* A circuit whose closure went unseen on its first lap: the landmark passed about as close a
 * lap later is taken from that pass, and so counts in the last lap. */
static void test_record_renews_a_lap_later(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    sensor_frame_t f = script_frame(100, 3000); /* first lap: the beam met nothing near */
    script_see(&f, 5, 400, 0, -SCRIPT_DEG(90));
    explorer_record_closest(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_inside, 0);
    /* half a lap on, a little farther: not renewed */
    explorer_impl(ex)->circuit_turn_bam = -SCRIPT_DEG(180);
    f = script_frame(101, 450);
    script_see(&f, 5, 450, 0, -SCRIPT_DEG(90));
    explorer_record_closest(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, 400);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_inside, 0);
    /* a lap on, more than a quarter farther: not renewed */
    explorer_impl(ex)->circuit_turn_bam = -SCRIPT_DEG(360);
    f = script_frame(102, 450);
    script_see(&f, 5, 520, 0, -SCRIPT_DEG(90));
    explorer_record_closest(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, 400);
    /* a lap on, within a quarter: renewed, with this pass's inside test and turn */
    f = script_frame(103, 450);
    script_see(&f, 5, 480, 0, -SCRIPT_DEG(90));
    explorer_record_closest(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_mm, 480);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_inside, 1);
    assert_int_equal(explorer_impl(ex)->lm[0].closest_turn_bam, -SCRIPT_DEG(360));
}

static void test_finish_classifies_and_gives_up(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    /* closed, the target found inside */
    explorer_t *ex = circling(&def);
    explorer_impl(ex)->lm[0].closest_mm = 400;
    explorer_impl(ex)->lm[0].closest_inside = 1;
    explorer_finish_circuit(explorer_impl(ex), true);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_SELECT);
    assert_int_equal(explorer_impl(ex)->target, MAPS_NO_SLOT);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_VISITED);
    assert_int_equal(explorer_impl(ex)->lm[0].inside_of, 5);
    assert_int_equal(explorer_impl(ex)->lm[1].state, EXPLORER_LANDMARK_SEEN);

    /* closed, another found inside (named after itself), the target not: one attempt, then
     * after circuit_max_attempts, given up */
    ex = circling(&def);
    explorer_impl(ex)->lm[1].closest_mm = 900;
    explorer_impl(ex)->lm[1].closest_inside = 1;
    explorer_finish_circuit(explorer_impl(ex), true);
    assert_int_equal(explorer_impl(ex)->lm[1].state, EXPLORER_LANDMARK_VISITED);
    assert_int_equal(explorer_impl(ex)->lm[1].inside_of, 6);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(explorer_impl(ex)->lm[0].attempts, 1);
    explorer_impl(ex)->target = 0;
    explorer_begin_circuit(explorer_impl(ex));
    explorer_finish_circuit(explorer_impl(ex), true);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_UNREACHABLE);
    assert_int_equal(explorer_impl(ex)->lm[0].reason, EXPLORER_REASON_GAVE_UP);

    /* not closed: nothing classified, the target blocked at once */
    ex = circling(&def);
    explorer_impl(ex)->lm[0].closest_mm = 400;
    explorer_impl(ex)->lm[0].closest_inside = 1;
    explorer_finish_circuit(explorer_impl(ex), false);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_UNREACHABLE);
    assert_int_equal(explorer_impl(ex)->lm[0].reason, EXPLORER_REASON_BLOCKED);
    assert_int_equal(explorer_impl(ex)->lm[0].inside_of, -1);
}

static void test_circumnavigate_step(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.circuit_max_path_mm = 1000;
    explorer_t *ex = circling(&def);
    sensor_frame_t f = script_frame(50, 450);
    script_odom(&f, 600, 0, SCRIPT_DEG(10));
    nav_cmd_t c = explorer_circumnavigate(explorer_impl(ex), &f);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_int_equal(explorer_impl(ex)->circuit_path_mm, 600);
    assert_int_equal(explorer_impl(ex)->circuit_turn_bam, SCRIPT_DEG(10));
    assert_int_equal(explorer_impl(ex)->circuit_wall_frames, 1); /* 450 < 2 × follow */
    assert_true(c.v_mm_s != 0 || c.omega_bam_s != 0);
    f = script_frame(51, 3500); /* open: no boundary beside, not counted */
    script_odom(&f, 600, 0, SCRIPT_DEG(10));
    c = explorer_circumnavigate(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->circuit_wall_frames, 1);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0); /* past circuit_max_path_mm: given up */
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_SELECT);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_UNREACHABLE);
    assert_int_equal(explorer_impl(ex)->lm[0].reason, EXPLORER_REASON_BLOCKED);
}

static void test_approach_begins_the_circuit(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = circling(&def);
    explorer_set_state(explorer_impl(ex), EXPLORER_STATE_APPROACH);
    /* clear ahead, the landmark 600 mm away: head for it */
    sensor_frame_t f = script_frame(60, 3500);
    nav_cmd_t c = explorer_approach(explorer_impl(ex), &f);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_APPROACH);
    assert_true(c.v_mm_s > 0);
    /* a boundary within follow + 150 mm ahead: circle it, turning left first */
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 490);
    c = explorer_approach(explorer_impl(ex), &f);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_int_equal(c.v_mm_s, 0);
    assert_true(c.omega_bam_s > 0);
    /* 510 mm ahead is not blocked */
    ex = circling(&def);
    explorer_set_state(explorer_impl(ex), EXPLORER_STATE_APPROACH);
    f = script_frame(61, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 510);
    (void)explorer_approach(explorer_impl(ex), &f);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_APPROACH);
    /* nothing ahead, but within robot_radius + 100 mm of the landmark */
    explorer_impl(ex)->lm[0].track.pose = ipose_make(interval_around(290, 5), interval_around(0, 5), interval_angle_around(32767, 10));
    f = script_frame(62, 3500);
    (void)explorer_approach(explorer_impl(ex), &f);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_CIRCUMNAVIGATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closure_needs_a_full_turn),
        cmocka_unit_test(test_two_full_turns_close_regardless),
        cmocka_unit_test(test_too_short_or_off_the_boundary_does_not_close),
        cmocka_unit_test(test_closure_in_the_anchor_frame),
        cmocka_unit_test(test_inside_test),
        cmocka_unit_test(test_record_keeps_the_closest_approach),
        cmocka_unit_test(test_record_renews_a_lap_later),
        cmocka_unit_test(test_finish_classifies_and_gives_up),
        cmocka_unit_test(test_circumnavigate_step),
        cmocka_unit_test(test_approach_begins_the_circuit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
