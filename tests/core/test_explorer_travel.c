/*
 * test_explorer_travel.c — explorer_travel.c: target selection (nearest by cost, SEEN only,
 * the travels limit), route planning over the place graph of the two-landmark scene (scene.c),
 * and the replanning counters of stage following.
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
#include "scene.h"

static explorer_t ex_static;

/* Landmarks 5 (slot 0) 3 m away and 6 (slot 1) 2 m away, both seen, no place graph yet. */
static explorer_t *two_seen(const explorer_def_t *def)
{
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, def), EXPLORE_OK);
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    script_see(&f, 6, 2000, 0, SCRIPT_DEG(180));
    explorer_impl(ex)->counters.frames = 1; /* as explorer_step counts it: not a places frame */
    explorer_perceive(explorer_impl(ex), &f);
    ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 2);
    return ex;
}

static void test_select_nearest_seen(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = two_seen(&def);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1); /* 6 is nearer */
    assert_int_equal(explorer_impl(ex)->lm[1].travels, 1);
    assert_int_equal(explorer_impl(ex)->lm[0].travels, 0);
    assert_int_equal(explorer_travel_counters(ex)->selections, 1);
    assert_int_equal(explorer_travel_counters(ex)->selected_by_graph, 0); /* no graph: by distance */
    /* SEEN only */
    explorer_impl(ex)->lm[1].state = EXPLORER_LANDMARK_VISITED;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0);
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_LOST;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), MAPS_NO_SLOT);
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_UNREACHABLE;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), MAPS_NO_SLOT);
    assert_int_equal(explorer_travel_counters(ex)->selections, 2);
    /* without a pose box or a point estimate (and none to carry one from), not selectable */
    ex = two_seen(&def);
    explorer_impl(ex)->lm[1].track.valid = 0;
    explorer_impl(ex)->lm[0].track.valid = 0;
    explorer_impl(ex)->lm[1].track.est.valid = 0;
    explorer_impl(ex)->lm[0].track.est.valid = 0;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), MAPS_NO_SLOT);
}

static void test_select_travels_limit(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = two_seen(&def);
    explorer_impl(ex)->lm[1].travels = 5;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1); /* the sixth travel */
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0); /* travelled to six times: given up */
    assert_int_equal(explorer_impl(ex)->lm[1].state, EXPLORER_LANDMARK_UNREACHABLE);
    assert_int_equal(explorer_impl(ex)->lm[1].reason, EXPLORER_REASON_NO_PATH);
    explorer_def_t once = explorer_default_def();
    once.tuning.travel_max_tries = 1;
    ex = two_seen(&once);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), MAPS_NO_SLOT);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_UNREACHABLE);
}

static void test_select_unplanned_weighing(void **state)
{
    (void)state;
    /* 3000 × 1.5 + 1000 against 2000 × 1.5 + 1000: only the distances decide... */
    explorer_def_t def = explorer_default_def();
    explorer_t *ex = two_seen(&def);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
    /* ... so the weighing must not change the order of two unreached landmarks */
    def.tuning.unplanned_scale_pct = 1000;
    def.tuning.unplanned_charge_mm = 0;
    ex = two_seen(&def);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
}

/* As explorer_step starts a step: counted, nothing of this step's work done yet. */
static void next_step(explorer_impl_t *im)
{
    im->counters.frames++;
    im->work = 0u;
    im->carry_work = 0u;
    im->graph_costs_fresh = 0;
}

/* Ten landmarks seen together, then nine of them without a box: a selection carries each of
 * them, within EXPLORE_CARRY_WORK_PER_STEP a step, and selects when it has carried them all; a
 * selection that is not carried on at the very next step starts over. */
static void test_selection_carries_over_several_steps(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    explorer_impl_t *im = explorer_impl(ex);
    sensor_frame_t f = script_frame(1, 3500);
    for (uint16_t k = 0; k < 10; ++k) {
        script_see(&f, (uint16_t)(5 + k), 1000 + 200 * k, (k % 2 ? 1 : -1) * (300 + 100 * k), SCRIPT_DEG(180));
    }
    next_step(im);
    explorer_perceive(im, &f);
    ex_ring_due(im); /* the ring, as explorer_step puts it in after the command */
    assert_int_equal(im->maps.landmark_count, 10);
    /* only 0 keeps its box: each of 1..9 is carried from 0, two compositions each */
    for (uint32_t k = 1; k < 10; ++k) {
        im->lm[k].track.valid = 0;
        im->lm[k].in_view = 0;
    }
    const uint32_t budget = EXPLORE_CARRY_WORK_PER_STEP;
    uint32_t work = 0, steps = 0;
    uint8_t t = MAPS_NO_SLOT;
    for (;;) {
        next_step(im);
        im->carry_work = budget - 5u; /* two carries a step */
        t = explorer_select_target(im);
        steps++;
        assert_true(im->carry_work <= budget);
        work += im->carry_work - (budget - 5u);
        if (!im->select_later) {
            break;
        }
        assert_int_equal(t, MAPS_NO_SLOT);
        assert_int_equal(explorer_travel_counters(ex)->selections, 0);
        assert_true(steps < 20u);
    }
    assert_int_equal(work, 9u * 2u); /* each carried once */
    assert_int_equal(steps, 5u);     /* 2 + 2 + 2 + 2 + 1 */
    assert_int_not_equal(t, MAPS_NO_SLOT);
    assert_int_equal(explorer_travel_counters(ex)->selections, 1);
    for (uint32_t k = 1; k < 10; ++k) {
        assert_int_equal(im->lm[k].track.valid, 1); /* narrow relations: every one has its box back */
    }
    /* interrupted: the next selection carries again from the start */
    for (uint32_t k = 1; k < 10; ++k) {
        im->lm[k].track.valid = 0;
    }
    next_step(im);
    im->carry_work = budget - 5u;
    (void)explorer_select_target(im);
    assert_true(im->select_later);
    im->counters.frames += 5; /* not the very next step */
    im->work = 0u;
    im->carry_work = budget - 5u;
    for (uint32_t k = 1; k < 10; ++k) {
        im->lm[k].track.valid = 0;
    }
    (void)explorer_select_target(im);
    assert_true(im->select_later);
    assert_true(imath_bit_test(im->select_carried, 1));
    assert_true(imath_bit_test(im->select_carried, 2));
    assert_false(imath_bit_test(im->select_carried, 3));
}

/* The scene's room: landmarks 1 (slot 0) and 2 (slot 1), their places and the edges between;
 * the robot at (x, 0) heading 0 in 1's frame, in view of `in_view` of them. */
static explorer_t *scene_at(const explorer_def_t *def, int32_t x, bool see0, bool see1)
{
    explorer_t *ex = &ex_static;
    assert_int_equal(explorer_init(ex, def), EXPLORE_OK);
    assert_int_equal(scene_build(ex), EXPLORE_OK);
    for (uint8_t k = 0; k < 2; ++k) {
        explorer_impl(ex)->lm[k].state = EXPLORER_LANDMARK_SEEN;
        explorer_impl(ex)->lm[k].track.valid = 1;
    }
    explorer_impl(ex)->lm[0].track.pose = ipose_make(interval_around(x, 50), interval_around(0, 50), interval_angle_around(0, 200));
    explorer_impl(ex)->lm[1].track.pose = ipose_make(interval_around(5000 - x, 50), interval_around(0, 50), interval_angle_around(32767, 200));
    explorer_impl(ex)->lm[0].in_view = see0;
    explorer_impl(ex)->lm[1].in_view = see1;
    return ex;
}

static void test_select_by_graph_cost(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = scene_at(&def, 1500, true, true);
    assert_true(explorer_impl(ex)->maps.graph.count > 0u);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 0); /* 1.5 m to 1, 3.5 m to 2 */
    assert_int_equal(explorer_travel_counters(ex)->selected_by_graph, 1);
    ex = scene_at(&def, 4000, true, true);
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
    assert_int_equal(explorer_travel_counters(ex)->selected_by_graph, 1);
    /* in 1's place only: 2 is reached through the graph, still by cost */
    ex = scene_at(&def, 1500, true, false);
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_VISITED;
    assert_int_equal(explorer_select_target(explorer_impl(ex)), 1);
    assert_int_equal(explorer_travel_counters(ex)->selected_by_graph, 1);
}

/* One step of a PLANNED route as explorer_step makes it: this step's work starts empty. */
static bool follow(explorer_t *ex, const sensor_frame_t *f, nav_cmd_t *c)
{
    explorer_impl(ex)->work = 0u;
    return explorer_follow_route(explorer_impl(ex), f, c);
}

static void test_plan_route_modes(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    /* the target in view: direct */
    explorer_t *ex = scene_at(&def, 1500, true, true);
    explorer_impl(ex)->target = 1;
    explorer_plan_route(explorer_impl(ex));
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_DIRECT);
    /* out of view, reached through the place graph: planned */
    ex = scene_at(&def, 1500, true, false);
    explorer_impl(ex)->target = 1;
    explorer_plan_route(explorer_impl(ex));
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_PLANNED);
    assert_int_equal(explorer_travel_counters(ex)->global_plans, 1);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 0);
    assert_true(explorer_impl(ex)->route.stage_count >= 1u);
    assert_int_equal(explorer_impl(ex)->route.landmark[0], 0); /* the first stage watches landmark 1 */
    /* global_tries_max plans: then reactive */
    for (int k = 1; k < 4; ++k) {
        explorer_plan_route(explorer_impl(ex));
    }
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 3);
    assert_int_equal(explorer_travel_counters(ex)->reactive_fallbacks, 0);
    explorer_plan_route(explorer_impl(ex));
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_REACTIVE);
    assert_int_equal(explorer_travel_counters(ex)->reactive_fallbacks, 1);
}

/* The robot 600 mm in front of landmark 1, far from the hand-over to 2's place. */
static void test_replanning_counters(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = scene_at(&def, 600, true, false);
    explorer_impl(ex)->target = 1;
    explorer_plan_route(explorer_impl(ex));
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_PLANNED);
    /* a clear way: a local plan, followed */
    sensor_frame_t f = script_frame(2, 3500);
    nav_cmd_t c;
    assert_true(follow(ex, &f, &c));
    assert_int_equal(explorer_travel_counters(ex)->local_plans, 1);
    assert_int_equal(explorer_travel_counters(ex)->local_replans, 0);
    assert_true(explorer_impl(ex)->route.have_path);
    assert_true(follow(ex, &f, &c));
    assert_int_equal(explorer_travel_counters(ex)->local_plans, 1); /* the same path */
    /* something in the way (a bump): a local replan, stepping away meanwhile */
    f = script_frame(3, 3500);
    f.bumper = true;
    assert_true(follow(ex, &f, &c));
    assert_int_equal(explorer_travel_counters(ex)->local_replans, 1);
    assert_false(explorer_impl(ex)->route.have_path);
    assert_int_equal(c.v_mm_s, -100);
    /* blocked again and again: local_tries_max (4) local plans, then a global replan */
    for (int k = 0; k < 3; ++k) {
        assert_true(follow(ex, &f, &c));
    }
    assert_int_equal(explorer_travel_counters(ex)->local_plans, 4);
    assert_int_equal(explorer_travel_counters(ex)->local_replans, 4);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 0);
    (void)follow(ex, &f, &c);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 1);
    assert_int_equal(explorer_impl(ex)->maps.graph.counters.edges_blocked, 1); /* the stage's edge */
    /* the scene's graph has no other way: the new route is one stage through 2's own grid */
    assert_int_equal(explorer_travel_counters(ex)->global_plans, 1);
    assert_int_equal(explorer_impl(ex)->route.reach, 1);
    assert_int_equal(explorer_impl(ex)->route.landmark[0], 1);
}

static void test_blocked_needs_an_obstacle_near_the_way(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = scene_at(&def, 600, true, false);
    explorer_impl(ex)->target = 1;
    explorer_plan_route(explorer_impl(ex));
    sensor_frame_t f = script_frame(2, 3500);
    nav_cmd_t c;
    assert_true(follow(ex, &f, &c));
    /* a wall all round at robot_radius + blocked_gap_mm: not nearer than that, not blocked */
    f = script_frame(3, 300);
    assert_true(follow(ex, &f, &c));
    assert_int_equal(explorer_travel_counters(ex)->local_replans, 0);
    f = script_frame(4, 299);
    assert_true(follow(ex, &f, &c));
    assert_int_equal(explorer_travel_counters(ex)->local_replans, 1);
}

static void test_stage_time_limit_replans_globally(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.stage_max_frames = 5;
    explorer_t *ex = scene_at(&def, 600, true, false);
    explorer_impl(ex)->target = 1;
    explorer_plan_route(explorer_impl(ex));
    sensor_frame_t f = script_frame(2, 3500);
    nav_cmd_t c;
    /* stage_frames counts the passes of the following loop: the step that makes the local plan
     * counts two (plan, then follow), every later step one */
    for (int k = 0; k < 4; ++k) {
        assert_true(follow(ex, &f, &c));
    }
    assert_int_equal(explorer_impl(ex)->route.stage_frames, 5);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 0);
    (void)follow(ex, &f, &c); /* past stage_max_frames */
    assert_int_equal(explorer_travel_counters(ex)->global_replans, 1);
    assert_int_equal(explorer_impl(ex)->maps.graph.counters.edges_blocked, 1);
    explorer_plan_route(explorer_impl(ex));
    explorer_impl(ex)->route.mode = EXPLORER_TRAVEL_PLANNED;
    /* the target in sight: the route leaves PLANNED for DIRECT */
    explorer_impl(ex)->lm[1].in_view = 1;
    assert_false(follow(ex, &f, &c));
    assert_int_equal(explorer_impl(ex)->route.mode, EXPLORER_TRAVEL_DIRECT);
}

/* A route makes one plan a step, local or global: the step that planned the route globally
 * makes no local plan (the robot stops); a local plan that finds no way owes the global replan,
 * which the next step makes, without a local plan. */
static void test_one_plan_a_step(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = scene_at(&def, 600, true, false);
    explorer_impl_t *im = explorer_impl(ex);
    im->target = 1;
    im->work = 0u;
    explorer_plan_route(im);
    assert_int_equal(im->route.mode, EXPLORER_TRAVEL_PLANNED);
    assert_int_equal(im->route.landmark[0], 0);
    assert_true((im->work & EXPLORER_WORK_GRAPH_PLAN) != 0u);
    const explorer_travel_counters_t before = *explorer_travel_counters(ex);
    sensor_frame_t f = script_frame(2, 3500);
    nav_cmd_t c = {1, 1};
    assert_true(explorer_follow_route(im, &f, &c)); /* the same step: no local plan, a stop */
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
    assert_int_equal(explorer_travel_counters(ex)->local_plans, before.local_plans);
    assert_false(im->route.have_path);
    /* walled in within 1's grid: no way from the robot's cell */
    memset(im->maps.grid[0].occ, POLAR_LOGODDS_MAX, sizeof im->maps.grid[0].occ);
    f = script_frame(3, 3500);
    c.v_mm_s = 1;
    assert_true(follow(ex, &f, &c));
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
    assert_int_equal(explorer_travel_counters(ex)->local_plans, before.local_plans + 1u);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, before.global_replans);
    assert_int_equal(im->route.replan_due, 1);
    assert_int_equal(im->work & EXPLORER_WORK_GRAPH_PLAN, 0u);
    /* the next step: the global replan (the stage's edge blocked), and no local plan */
    f = script_frame(4, 3500);
    (void)follow(ex, &f, &c);
    assert_int_equal(explorer_travel_counters(ex)->global_replans, before.global_replans + 1u);
    assert_int_equal(explorer_travel_counters(ex)->local_plans, before.local_plans + 1u);
    assert_int_equal(im->maps.graph.counters.edges_blocked, 1);
    assert_int_equal(im->route.replan_due, 0);
    assert_int_equal(im->work & EXPLORER_WORK_GRID_PLAN, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_select_nearest_seen),
        cmocka_unit_test(test_select_travels_limit),
        cmocka_unit_test(test_select_unplanned_weighing),
        cmocka_unit_test(test_selection_carries_over_several_steps),
        cmocka_unit_test(test_select_by_graph_cost),
        cmocka_unit_test(test_plan_route_modes),
        cmocka_unit_test(test_replanning_counters),
        cmocka_unit_test(test_blocked_needs_an_obstacle_near_the_way),
        cmocka_unit_test(test_stage_time_limit_replans_globally),
        cmocka_unit_test(test_one_plan_a_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
