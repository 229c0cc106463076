/*
 * test_explorer_reactive.c — explorer_reactive.c: bug-style direct/reactive travel and
 * wandering, on scripted frames.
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

static explorer_t *fresh(const explorer_def_t *def)
{
    assert_int_equal(explorer_init(&ex_static, def), EXPLORE_OK);
    return &ex_static;
}

static void test_blocked_ahead_margin(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 499); /* follow 350 + 150 */
    assert_true(ex_blocked_ahead(explorer_impl(ex), &f));
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 500);
    assert_false(ex_blocked_ahead(explorer_impl(ex), &f));
    f.bumper = true;
    assert_true(ex_blocked_ahead(explorer_impl(ex), &f));
    def.tuning.blocked_ahead_extra_mm = 300;
    ex = fresh(&def);
    f.bumper = false;
    assert_true(ex_blocked_ahead(explorer_impl(ex), &f));
}

static void test_wander(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    nav_cmd_t c = explorer_wander(explorer_impl(ex), &f);
    assert_int_equal(c.v_mm_s, def.cruise_mm_s); /* straight ahead, full speed */
    assert_int_equal(c.omega_bam_s, 0);
    assert_false(explorer_impl(ex)->bug_following);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 400);
    c = explorer_wander(explorer_impl(ex), &f);
    assert_true(explorer_impl(ex)->bug_following);
    assert_int_equal(c.v_mm_s, 0); /* wall ahead: turn left on the spot */
    assert_true(c.omega_bam_s > 0);
    f = script_frame(2, 3500); /* clear again, but it keeps round the boundary */
    c = explorer_wander(explorer_impl(ex), &f);
    assert_true(explorer_impl(ex)->bug_following);
    assert_true(c.omega_bam_s < 0); /* wall lost: curve right round it */
}

static void test_reactive_straight_for_it(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    nav_cmd_t c = explorer_reactive_travel(explorer_impl(ex), &f, 3000, 0);
    assert_false(explorer_impl(ex)->bug_following);
    assert_int_equal(c.v_mm_s, def.cruise_mm_s);
    assert_int_equal(c.omega_bam_s, 0);
    c = explorer_reactive_travel(explorer_impl(ex), &f, 3000, SCRIPT_DEG(90)); /* to the left: turn there */
    assert_int_equal(c.v_mm_s, 0);
    assert_true(c.omega_bam_s > 0);
}

static void test_reactive_rounds_an_obstacle_and_leaves_it(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 400);
    nav_cmd_t c = explorer_reactive_travel(explorer_impl(ex), &f, 3000, 0);
    assert_true(explorer_impl(ex)->bug_following);
    assert_int_equal(explorer_impl(ex)->bug_hit_dist_mm, 3000);
    assert_int_equal(explorer_impl(ex)->bug_path_mm, 0);
    assert_true(c.omega_bam_s > 0); /* turning left, the boundary to the right */
    /* along it, not yet nearer by bug_leave_margin_mm (200): keep following */
    f = script_frame(2, 3500);
    script_odom(&f, 300, 0, 0);
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 2850, 0);
    assert_true(explorer_impl(ex)->bug_following);
    assert_int_equal(explorer_impl(ex)->bug_path_mm, 300);
    /* nearer, but the target behind (beyond ±100°): keep following */
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 2700, SCRIPT_DEG(120));
    assert_true(explorer_impl(ex)->bug_following);
    /* nearer, but the way to it blocked (beam short of it and of 1500 mm) */
    script_wall(&f, -SCRIPT_DEG(5), SCRIPT_DEG(5), 1000);
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 2700, 0);
    assert_true(explorer_impl(ex)->bug_following);
    /* nearer and clear: leave the boundary, head for it */
    f = script_frame(3, 3500);
    c = explorer_reactive_travel(explorer_impl(ex), &f, 2700, 0);
    assert_false(explorer_impl(ex)->bug_following);
    assert_true(c.v_mm_s > 0);
}

static void test_reactive_rounds_on_the_side_of_the_target(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    /* a wall met at a slant, nearest ahead-left, the target straight ahead (on that wall,
     * further along it to the right): round it to the right, the wall on the left */
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_wall(&f, SCRIPT_DEG(10), SCRIPT_DEG(60), 420);
    script_wall(&f, -SCRIPT_DEG(20), SCRIPT_DEG(10), 520);
    nav_cmd_t c = explorer_reactive_travel(explorer_impl(ex), &f, 2000, 0);
    assert_int_equal(explorer_impl(ex)->bug_following, EXPLORER_BUG_LEFT);
    assert_true(c.omega_bam_s < 0); /* turning right */
    /* the same wall mirrored: nearest ahead-right, round it to the left, the wall on the right */
    ex = fresh(&def);
    f = script_frame(1, 3500);
    script_wall(&f, -SCRIPT_DEG(60), -SCRIPT_DEG(10), 420);
    script_wall(&f, -SCRIPT_DEG(10), SCRIPT_DEG(20), 520);
    c = explorer_reactive_travel(explorer_impl(ex), &f, 2000, 0);
    assert_int_equal(explorer_impl(ex)->bug_following, EXPLORER_BUG_RIGHT);
    assert_true(c.omega_bam_s > 0); /* turning left */
    /* nearest ahead-left, but the target further left still: to the left, the wall on the right */
    ex = fresh(&def);
    f = script_frame(1, 3500);
    script_wall(&f, SCRIPT_DEG(10), SCRIPT_DEG(60), 420);
    script_wall(&f, -SCRIPT_DEG(20), SCRIPT_DEG(10), 520);
    c = explorer_reactive_travel(explorer_impl(ex), &f, 2000, SCRIPT_DEG(70));
    assert_int_equal(explorer_impl(ex)->bug_following, EXPLORER_BUG_RIGHT);
}

static void test_reactive_leaves_after_bug_leave_path(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 400);
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 3000, 0);
    assert_true(explorer_impl(ex)->bug_following);
    /* never nearer, but 1500 mm of boundary followed: then more than that leaves */
    for (int k = 0; k < 5; ++k) {
        f = script_frame(2u + (uint32_t)k, 3500);
        script_odom(&f, 300, 0, 0);
        (void)explorer_reactive_travel(explorer_impl(ex), &f, 3100, 0);
        assert_true(explorer_impl(ex)->bug_following);
    }
    assert_int_equal(explorer_impl(ex)->bug_path_mm, 1500);
    f = script_frame(10, 3500);
    script_odom(&f, 10, 0, 0);
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 3100, 0);
    assert_false(explorer_impl(ex)->bug_following);
}

static void test_no_bug_near_the_target(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 400);
    /* within follow + approach_extra_mm (800) of it: its own obstacle, not one in the way */
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 800, 0);
    assert_false(explorer_impl(ex)->bug_following);
    (void)explorer_reactive_travel(explorer_impl(ex), &f, 801, 0);
    assert_true(explorer_impl(ex)->bug_following);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blocked_ahead_margin),
        cmocka_unit_test(test_wander),
        cmocka_unit_test(test_reactive_straight_for_it),
        cmocka_unit_test(test_reactive_rounds_an_obstacle_and_leaves_it),
        cmocka_unit_test(test_reactive_rounds_on_the_side_of_the_target),
        cmocka_unit_test(test_reactive_leaves_after_bug_leave_path),
        cmocka_unit_test(test_no_bug_near_the_target),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
