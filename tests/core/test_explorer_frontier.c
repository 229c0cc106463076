/*
 * test_explorer_frontier.c — explorer_frontier.c: frontier trips once no landmark is left to
 * visit. A trip is planned through a known landmark's grid to unknown cells next to free ones, at
 * least frontier_min_mm away; it ends at its goal, when a landmark to visit shows up, or when it
 * cannot go on, and its goal is not tried again; a dry spell of frontier_max_trips trips ends
 * the exploration.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "explore/explorer.h"
#include "geom.h"
#include "explorer_internal.h"
#include "explorer_script.h"

static explorer_t ex_static;

/* Landmark 5 (slot 0) seen from (3000, 0) in its frame, the robot facing it, every beam of the
 * ring free to `range_mm`: its grid holds free cells round the robot, unknown ones beyond. The
 * landmark is VISITED, so nothing is left to visit. */
static explorer_t *mapped_scene(const explorer_def_t *def, int32_t range_mm)
{
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, def), EXPLORE_OK);
    for (uint32_t seq = 1; seq <= 4; ++seq) { /* the ring goes into the one grid in view each step */
        sensor_frame_t f = script_frame(seq, range_mm);
        script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
        explorer_impl(ex)->counters.frames = seq;
        explorer_perceive(explorer_impl(ex), &f);
        ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
    }
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 1);
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_VISITED;
    return ex;
}

/* Choose a frontier trip as explorer_step does, one call of explorer_frontier_begin a frame in
 * SELECT: the first call only scans the grids (no plan), each later one makes one local plan at
 * most, until the trip has begun (true) or exploration is over (false). *calls (may be NULL)
 * gets the calls it took. */
static bool choose_trip(explorer_impl_t *im, uint32_t *calls)
{
    explorer_set_state(im, EXPLORER_STATE_SELECT);
    for (uint32_t n = 1; n <= 1u + FRONTIER_GRIDS; ++n) {
        im->counters.frames++;
        im->work = 0u;
        const uint32_t plans = im->travel_counters.local_plans;
        const bool going = explorer_frontier_begin(im);
        assert_true(im->travel_counters.local_plans - plans <= (n == 1u ? 0u : 1u));
        if (n == 1u) {
            assert_int_equal(im->work & EXPLORER_WORK_GRID_PLAN, 0u);
        }
        if (calls != NULL) {
            *calls = n;
        }
        if (!going) {
            assert_int_equal(im->state, EXPLORER_STATE_SELECT);
            return false;
        }
        if (im->state == EXPLORER_STATE_TRAVEL) {
            return true;
        }
        assert_int_equal(im->state, EXPLORER_STATE_SELECT); /* still choosing, stopped */
    }
    fail_msg("no trip after %u calls", 1u + FRONTIER_GRIDS);
    return false;
}

static int64_t dist2(geom_point_t a, int32_t x, int32_t y)
{
    const int64_t dx = (int64_t)a.x_mm - x, dy = (int64_t)a.y_mm - y;
    return dx * dx + dy * dy;
}

static void test_trip_to_the_edge_of_the_map(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    uint32_t calls = 0;
    assert_true(choose_trip(explorer_impl(ex), &calls));
    assert_int_equal(calls, 2); /* the scan, then the plan in the one grid */
    assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_FRONTIER);
    assert_int_equal(explorer_impl(ex)->frontier_slot, 0);
    assert_int_equal(explorer_impl(ex)->target, MAPS_NO_SLOT);
    assert_int_equal(explorer_impl(ex)->travel_counters.frontier_trips, 1);
    assert_true(explorer_impl(ex)->route.have_path);
    assert_true(explorer_impl(ex)->route.path.count >= 2u);
    /* the goal lies at least frontier_min_mm from the robot, in an unknown cell */
    const geom_point_t goal = explorer_impl(ex)->route.path.points[explorer_impl(ex)->route.path.count - 1u];
    const int64_t min = def.tuning.frontier_min_mm - 1000; /* the cell centre, not its edge */
    assert_true(dist2(goal, 3000, 0) >= min * min);
    const uint16_t last = explorer_impl(ex)->route.path.cells[explorer_impl(ex)->route.path.count - 1u];
    assert_false(polar_grid_is_free(&explorer_impl(ex)->maps.grid[0], last));
    assert_false(polar_grid_is_occupied(&explorer_impl(ex)->maps.grid[0], last));
    /* the telemetry reports the trip */
    explorer_travel_report_t tr;
    assert_int_equal(explorer_travel(ex, &tr), EXPLORE_OK);
    assert_int_equal(tr.mode, EXPLORER_TRAVEL_FRONTIER);
    assert_int_equal(tr.target_id, -1);
}

static void test_no_frontier_near_makes_a_wander_trip(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_min_mm = 10000;      /* farther than the grid reaches from the robot */
    def.tuning.frontier_trip_max_frames = 3;
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    explorer_impl_t *im = explorer_impl(ex);
    assert_true(choose_trip(im, NULL));
    assert_int_equal(im->state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(im->route.mode, EXPLORER_TRAVEL_FRONTIER);
    assert_int_equal(im->frontier_slot, MAPS_NO_SLOT); /* no grid to plan in: wander */
    assert_false(im->route.have_path);
    assert_int_equal(im->travel_counters.frontier_trips, 1);
    /* open ground: straight ahead, for frontier_trip_max_frames */
    for (uint32_t k = 0; k < 3u; ++k) {
        sensor_frame_t f = script_frame(40 + k, SCRIPT_RANGE_MAX_MM);
        const nav_cmd_t c = explorer_frontier_step(im, &f);
        assert_true(c.v_mm_s > 0);
        assert_int_equal(c.omega_bam_s, 0);
        assert_int_equal(im->state, EXPLORER_STATE_TRAVEL);
    }
    sensor_frame_t f = script_frame(50, SCRIPT_RANGE_MAX_MM);
    (void)explorer_frontier_step(im, &f);
    assert_int_equal(im->state, EXPLORER_STATE_SELECT);
    assert_int_equal(im->frontier_tried_count, 0); /* no goal to remember */
}

static void test_trips_off(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 0;
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    assert_false(explorer_frontier_begin(explorer_impl(ex)));
    uint32_t calls = 0;
    assert_false(choose_trip(explorer_impl(ex), &calls));
    assert_int_equal(calls, 1);
}

static void test_dry_spell_ends_exploration_and_a_new_landmark_restarts_it(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 2;
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    assert_true(choose_trip(explorer_impl(ex), NULL));
    assert_true(choose_trip(explorer_impl(ex), NULL));
    assert_false(choose_trip(explorer_impl(ex), NULL)); /* two trips found nothing */
    /* a landmark not known before: a new spell */
    sensor_frame_t f = script_frame(9, SCRIPT_RANGE_MAX_MM);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    script_see(&f, 6, 2000, 500, SCRIPT_DEG(180));
    explorer_impl(ex)->counters.frames = 9;
    explorer_perceive(explorer_impl(ex), &f);
    ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 2);
    assert_true(choose_trip(explorer_impl(ex), NULL));
    assert_int_equal(explorer_impl(ex)->travel_counters.frontier_trips, 3);
}

static void test_a_landmark_to_visit_ends_the_trip_and_its_goal_is_not_tried_again(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    assert_true(choose_trip(explorer_impl(ex), NULL));
    const geom_point_t first = explorer_impl(ex)->route.path.points[explorer_impl(ex)->route.path.count - 1u];
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_SEEN; /* something to visit again */
    sensor_frame_t f = script_frame(5, SCRIPT_RANGE_MAX_MM);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    const nav_cmd_t c = explorer_frontier_step(explorer_impl(ex), &f);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
    assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_SELECT);
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_NONE);
    assert_int_equal(explorer_impl(ex)->frontier_tried_count, 1);
    assert_int_equal(explorer_impl(ex)->frontier_tried[0].x_mm, first.x_mm);
    assert_int_equal(explorer_impl(ex)->frontier_tried[0].y_mm, first.y_mm);
    /* the next trip goes elsewhere: no goal within frontier_tried_mm of the first */
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_VISITED;
    assert_true(choose_trip(explorer_impl(ex), NULL));
    const geom_point_t second = explorer_impl(ex)->route.path.points[explorer_impl(ex)->route.path.count - 1u];
    const int64_t r = def.tuning.frontier_tried_mm;
    assert_true(dist2(second, first.x_mm, first.y_mm) > r * r);
}

static void test_trip_heads_for_its_path_and_gives_up_in_time(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_trip_max_frames = 5;
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    assert_true(choose_trip(explorer_impl(ex), NULL));
    nav_cmd_t c = {0, 0};
    for (uint32_t k = 0; k < 5u; ++k) {
        sensor_frame_t f = script_frame(10 + k, SCRIPT_RANGE_MAX_MM);
        script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
        c = explorer_frontier_step(explorer_impl(ex), &f);
        assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_TRAVEL);
        assert_true(c.v_mm_s != 0 || c.omega_bam_s != 0); /* on its way */
    }
    sensor_frame_t f = script_frame(20, SCRIPT_RANGE_MAX_MM);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    c = explorer_frontier_step(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_SELECT); /* out of time */
    assert_int_equal(explorer_impl(ex)->frontier_tried_count, 1);
}

static void test_blocked_way_replans_then_gives_up(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.local_tries_max = 1;
    explorer_t *ex = mapped_scene(&def, SCRIPT_RANGE_MAX_MM);
    assert_true(choose_trip(explorer_impl(ex), NULL));
    const uint32_t plans = explorer_impl(ex)->travel_counters.local_plans;
    sensor_frame_t f = script_frame(30, SCRIPT_RANGE_MAX_MM);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    f.bumper = 1;
    (void)explorer_frontier_step(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->travel_counters.local_replans, 1);
    assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(explorer_impl(ex)->travel_counters.local_plans, plans + 1u);
    f.seq = 31;
    (void)explorer_frontier_step(explorer_impl(ex), &f);
    assert_int_equal(explorer_impl(ex)->state, EXPLORER_STATE_SELECT); /* a second block: past local_tries_max */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trip_to_the_edge_of_the_map),
        cmocka_unit_test(test_no_frontier_near_makes_a_wander_trip),
        cmocka_unit_test(test_trips_off),
        cmocka_unit_test(test_dry_spell_ends_exploration_and_a_new_landmark_restarts_it),
        cmocka_unit_test(test_a_landmark_to_visit_ends_the_trip_and_its_goal_is_not_tried_again),
        cmocka_unit_test(test_trip_heads_for_its_path_and_gives_up_in_time),
        cmocka_unit_test(test_blocked_way_replans_then_gives_up),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
