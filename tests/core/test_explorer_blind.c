/*
 * test_explorer_blind.c — travel to a landmark known by its point estimate alone: selection
 * weighs it by its estimated distance plus blind_charge_mm, the goal is a lookout in front of it,
 * and reaching lookouts without seeing it is the lost rule (nothing is lost before the robot has
 * been where it should be seen).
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

/* Landmarks 5 (slot 0) and 6 (slot 1) seen once from the given distances, straight ahead. */
static explorer_t *two_seen(const explorer_def_t *def, int32_t d5_mm, int32_t d6_mm)
{
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, def), EXPLORE_OK);
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, d5_mm, 0, SCRIPT_DEG(180));
    script_see(&f, 6, d6_mm, 0, SCRIPT_DEG(180));
    explorer_impl(ex)->counters.frames = 1;
    explorer_perceive(explorer_impl(ex), &f);
    ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 2);
    return ex;
}

/* Slot k's box dropped (as when it grew too wide), its point estimate kept, and no relation
 * through which a box could be carried back. */
static void drop_box(explorer_t *ex, uint8_t k)
{
    explorer_impl(ex)->lm[k].track.valid = 0;
    assert_true(explorer_impl(ex)->lm[k].track.est.valid);
    (void)relmap_init(&explorer_impl(ex)->maps.relmap);
}

static void test_selection_weighs_a_blind_landmark_by_its_estimate_and_the_charge(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    /* 6 blind at 2 m: 2·1.5 + 1 + 2 = 6 m against 5 seen at 3 m: 3·1.5 + 1 = 5.5 m */
    explorer_t *ex = two_seen(&def, 3000, 2000);
    drop_box(ex, 1);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0);
    /* 6 blind at 1 m: 1.5 + 1 + 2 = 4.5 m, now the cheaper */
    ex = two_seen(&def, 3000, 1000);
    drop_box(ex, 1);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
    /* without an estimate either, it cannot be travelled to at all */
    explorer_impl(ex)->lm[1].track.est.valid = 0;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0);
}

static void test_blind_goal_is_a_lookout_in_front_and_looks_make_it_lost(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = two_seen(&def, 3000, 2000);
    drop_box(ex, 0);
    explorer_landmark_t *t = &explorer_impl(ex)->lm[0];
    /* the robot 3 m in front of the landmark, facing it: the lookout 1.5 m ahead */
    int32_t d = 0, b = 0;
    assert_true(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_in_range(d, 1450, 1550);
    assert_in_range(b < 0 ? -b : b, 0, SCRIPT_DEG(2));
    assert_int_equal(t->looks, 0);
    /* at the lookout, not seen there: one look, still to visit; the next lookout 1 m farther */
    t->track.est.x_mm = 1600;
    assert_false(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_int_equal(t->looks, 1);
    assert_int_equal(t->state, EXPLORER_LANDMARK_SEEN);
    t->track.est.x_mm = 1000; /* short of the second lookout (2.5 m out): behind the robot */
    assert_true(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_in_range(d, 1450, 1550);
    assert_true(b > SCRIPT_DEG(170) || b < -SCRIPT_DEG(170));
    /* at the second lookout, not seen there either: the third lies 1.5 m out, 45° to the left of
     * its facing (the robot at the landmark, facing along its facing: ahead and to the left) */
    t->track.est.x_mm = 2500;
    t->track.est.y_mm = 300;
    assert_false(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_int_equal(t->looks, 2);
    assert_int_equal(t->state, EXPLORER_LANDMARK_SEEN);
    t->track.est.x_mm = 0;
    t->track.est.y_mm = 0;
    t->track.est.theta_bam = 0; /* at the landmark, heading along its facing */
    assert_true(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_in_range(d, 1450, 1550);
    assert_in_range(b, SCRIPT_DEG(43), SCRIPT_DEG(47));
    t->looks = 3; /* the fourth: 45° to the right */
    assert_true(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_in_range(d, 1450, 1550);
    assert_in_range(b, -SCRIPT_DEG(47), -SCRIPT_DEG(43));
    /* at the fourth lookout, not seen there either: lost, for not being where it should be */
    t->track.est.x_mm = 1061;
    t->track.est.y_mm = -1061;
    t->track.est.theta_bam = 0;
    assert_false(explorer_blind_goal(explorer_impl(ex), t, &d, &b));
    assert_int_equal(t->looks, 4);
    assert_int_equal(t->state, EXPLORER_LANDMARK_LOST);
    assert_int_equal(t->reason, EXPLORER_REASON_NOT_REACQUIRED);
    /* seen again after all: to visit once more, and its lookouts start again in front of it */
    sensor_frame_t f = script_frame(7, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    explorer_perceive(explorer_impl(ex), &f);
    ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
    assert_int_equal(t->state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(t->looks, 0);
}

static void test_travel_heads_for_the_lookout_and_a_sighting_ends_blindness(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 0;
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    /* landmark 5 seen once, 4 m ahead, then out of view with its box dropped */
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, 4000, 0, SCRIPT_DEG(180));
    motion_cmd_t c = script_step(ex, &f);
    explorer_impl(ex)->lm[0].track.valid = 0;
    f = script_frame(2, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    assert_true(c.v_mm_s > 0); /* on the way to the lookout straight ahead */
    /* seen again: the box is back, the travel is no longer blind */
    f = script_frame(3, 3500);
    script_see(&f, 5, 3900, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_true(explorer_impl(ex)->lm[0].track.valid);
    assert_int_equal(explorer_impl(ex)->lm[0].looks, 0);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_selection_weighs_a_blind_landmark_by_its_estimate_and_the_charge),
        cmocka_unit_test(test_blind_goal_is_a_lookout_in_front_and_looks_make_it_lost),
        cmocka_unit_test(test_travel_heads_for_the_lookout_and_a_sighting_ends_blindness),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
