/*
 * test_explorer_perceive.c — explorer_perceive.c: pose tracks and sightings, relations of
 * landmarks seen together, the range ring and visibility in the local maps, the budgeted
 * places/edges upkeep, carried tracks and the robot's cell and place.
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

/* Perceive `f` as explorer_step would: counted first. */
static void perceive(explorer_t *ex, const sensor_frame_t *f)
{
    explorer_impl(ex)->counters.frames++;
    explorer_perceive(explorer_impl(ex), f);
    ex_ring_due(explorer_impl(ex)); /* the ring, as explorer_step puts it in after the command */
}

static void test_sightings_make_tracks(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    f.obs[f.obs_count] = f.obs[0];
    f.obs[f.obs_count].id = 8;
    f.obs[f.obs_count++].range_mm = -3; /* bad: dropped */
    perceive(ex, &f);
    assert_int_equal(explorer_impl(ex)->maps.landmark_count, 1);
    explorer_landmark_t *l = &explorer_impl(ex)->lm[0];
    assert_int_equal(l->state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(l->in_view, 1);
    assert_int_equal(l->sightings, 1);
    assert_int_equal(l->track.valid, 1);
    assert_true(interval_mid(l->track.pose.x) >= 1990 && interval_mid(l->track.pose.x) <= 2010);
    /* out of view: carried by odometry, 500 mm forward facing the landmark */
    f = script_frame(2, 3500);
    script_odom(&f, 500, 0, 0);
    perceive(ex, &f);
    assert_int_equal(l->in_view, 0);
    assert_int_equal(l->sightings, 1);
    assert_true(interval_mid(l->track.pose.x) >= 1480 && interval_mid(l->track.pose.x) <= 1520);
    assert_true(interval_width(l->track.pose.x) > 40u); /* wider than the sighting's box */
    /* LOST is SEEN again when recognised */
    l->state = EXPLORER_LANDMARK_LOST;
    l->reason = EXPLORER_REASON_NOT_REACQUIRED;
    f = script_frame(3, 3500);
    script_see(&f, 5, 1500, 0, SCRIPT_DEG(180));
    perceive(ex, &f);
    assert_int_equal(l->state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(l->reason, EXPLORER_REASON_NONE);
    assert_int_equal(l->sightings, 2);
    /* VISITED stays VISITED */
    l->state = EXPLORER_LANDMARK_VISITED;
    perceive(ex, &f);
    assert_int_equal(l->state, EXPLORER_LANDMARK_VISITED);
}

static void test_pairs_seen_together_are_related_and_carry(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    /* 5 at the origin, 6 at (3000, 0) facing back: the robot at (1000, 0) in 5's frame is at
     * (2000, 0) in 6's, headings differing by 180° */
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 5, 1000, 0, SCRIPT_DEG(90));
    script_see(&f, 6, 2000, 0, -SCRIPT_DEG(90));
    perceive(ex, &f);
    assert_int_equal(relmap_count(&explorer_impl(ex)->maps.relmap), 1);
    /* 6's track lost: carried from 5's through the relation */
    explorer_impl(ex)->lm[1].track.valid = 0;
    ex_carry_track(explorer_impl(ex), 1);
    assert_int_equal(explorer_impl(ex)->lm[1].track.valid, 1);
    assert_true(interval_mid(explorer_impl(ex)->lm[1].track.pose.x) >= 1900 && interval_mid(explorer_impl(ex)->lm[1].track.pose.x) <= 2100);
    /* nothing to carry from: stays invalid */
    explorer_impl(ex)->lm[0].track.valid = 0;
    explorer_impl(ex)->lm[1].track.valid = 0;
    ex_carry_track(explorer_impl(ex), 1);
    assert_int_equal(explorer_impl(ex)->lm[1].track.valid, 0);
}

/* A carry tries the landmarks with a box in slot order and takes the first whose carried box is
 * narrow enough; it spends one unit of the step's EXPLORE_CARRY_WORK_PER_STEP per composition
 * (a direct relation: the relation and the pose, two) and, when they run out, stops and goes on
 * at the next call from where it stopped: the track it ends with is the one an uninterrupted
 * carry gives. */
static void test_carry_in_slot_order_within_the_step_work(void **state)
{
    (void)state;
    static explorer_t whole;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    explorer_impl_t *im = explorer_impl(ex);
    sensor_frame_t f = script_frame(1, 3500);
    for (uint16_t k = 0; k < 8; ++k) {
        script_see(&f, (uint16_t)(5 + k), 1000 + 250 * k, (k % 2 ? 1 : -1) * (200 + 150 * k), SCRIPT_DEG(180));
    }
    perceive(ex, &f);
    assert_int_equal(im->maps.landmark_count, 8);
    /* 7's box dropped; the boxes of 0..5 too wide to give one, 6's narrow: carried from 6 */
    im->lm[7].track.valid = 0;
    for (uint32_t j = 0; j < 6; ++j) {
        im->lm[j].track.pose.x = interval_widen(im->lm[j].track.pose.x, 7000);
        im->lm[j].in_view = 0;
    }
    im->lm[6].in_view = 0;
    im->lm[3].in_view = 1; /* the first in view: renews the estimate on the way */
    whole = *ex;
    explorer_impl(&whole)->carry_work = 0;
    assert_true(ex_carry_track(explorer_impl(&whole), 7));
    assert_int_equal(explorer_impl(&whole)->lm[7].track.valid, 1);
    assert_int_equal(explorer_impl(&whole)->carry_work, 7u * 2u); /* 0..6, direct relations */
    ipose_t seven_from_six;
    assert_int_equal(relmap_find(&im->maps.relmap, 7, 6, &seven_from_six), EXPLORE_OK);
    const ipose_t want = ipose_compose(seven_from_six, im->lm[6].track.pose);
    assert_memory_equal(&explorer_impl(&whole)->lm[7].track.pose, &want, sizeof want);
    /* the same carry with one composition pair a call: seven calls, the same track and estimate */
    uint32_t calls = 0;
    bool done = false;
    while (!done) {
        im->carry_work = (uint32_t)EXPLORE_CARRY_WORK_PER_STEP - 3u; /* room for one attempt */
        done = ex_carry_track(im, 7);
        calls++;
        assert_true(im->carry_work <= (uint32_t)EXPLORE_CARRY_WORK_PER_STEP);
        assert_true(calls <= 7u);
        if (!done) {
            assert_int_equal(im->carry_next[7], calls); /* on from the next landmark */
            assert_int_equal(im->lm[7].track.valid, 0);
        }
    }
    assert_int_equal(calls, 7);
    assert_int_equal(im->carry_next[7], 0);
    assert_memory_equal(&im->lm[7].track, &explorer_impl(&whole)->lm[7].track, sizeof im->lm[7].track);
    /* a call without work left does nothing */
    im->lm[7].track.valid = 0;
    im->carry_work = EXPLORE_CARRY_WORK_PER_STEP;
    assert_false(ex_carry_track(im, 7));
    assert_int_equal(im->carry_next[7], 0);
}

static void test_ring_and_visibility_dirty_the_grid(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 1500);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    perceive(ex, &f);
    assert_int_equal(explorer_impl(ex)->grid_dirty[0], 1);
    explorer_impl(ex)->grid_dirty[0] = 0;
    f.range_count = 0; /* no ring: nothing for the ring to change */
    ex_map_ring(explorer_impl(ex), &f, 0);
    assert_int_equal(explorer_impl(ex)->grid_dirty[0], 0);
    f = script_frame(2, 1500);
    ex_map_ring(explorer_impl(ex), &f, 0);
    assert_int_equal(explorer_impl(ex)->grid_dirty[0], 1);
}

/* The range ring of a step waits for the step's finish (ex_ring_due), with the pose it was read
 * from: the grid is unchanged until then; a plan or scan in another grid leaves it waiting
 * (ex_ring_due_for); one in its own grid puts it in, once, and the same cells as the finish. */
static void test_ring_waits_for_the_finish_or_a_plan_in_its_grid(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    explorer_impl_t *im = explorer_impl(ex);
    sensor_frame_t f = script_frame(1, 1500);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    script_see(&f, 6, 2500, 500, SCRIPT_DEG(180));
    im->counters.frames++;
    explorer_perceive(im, &f);
    const uint8_t k = im->ring_slot;
    assert_true(k < 2u);
    int8_t before[EXPLORE_GRID_CELLS];
    memcpy(before, im->maps.grid[k].occ, sizeof before);
    ex_ring_due_for(im, (uint8_t)(1u - k)); /* the other grid: nothing */
    assert_int_equal(im->ring_slot, k);
    assert_memory_equal(before, im->maps.grid[k].occ, sizeof before);
    im->lm[k].track.pose.x = interval_around(9000, 10); /* moved since: the ring keeps its pose */
    ex_ring_due_for(im, k);
    assert_int_equal(im->ring_slot, MAPS_NO_SLOT);
    int8_t after[EXPLORE_GRID_CELLS];
    memcpy(after, im->maps.grid[k].occ, sizeof after);
    assert_true(memcmp(before, after, sizeof before) != 0);
    ex_ring_due(im); /* nothing left */
    ex_ring_due_for(im, k);
    assert_memory_equal(after, im->maps.grid[k].occ, sizeof after);
    /* the same frame on a fresh explorer, put in by the finish: the same cells */
    ex = fresh(&def);
    im = explorer_impl(ex);
    im->counters.frames++;
    explorer_perceive(im, &f);
    assert_memory_equal(before, im->maps.grid[k].occ, sizeof before);
    ex_ring_due(im);
    assert_memory_equal(after, im->maps.grid[k].occ, sizeof after);
}

static void test_places_budget(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.places_every_frames = 5;
    explorer_t *ex = fresh(&def);
    for (uint32_t k = 1; k <= 4; ++k) {
        sensor_frame_t f = script_frame(k, 1500);
        script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
        perceive(ex, &f);
        assert_int_equal(explorer_impl(ex)->grid_dirty[0], 1);
        assert_int_equal(explorer_impl(ex)->edges_todo[0], 0);
    }
    sensor_frame_t f = script_frame(5, 1500);
    f.range_count = 0;
    perceive(ex, &f); /* the fifth frame: 5's places recomputed, its pairs' edges to rebuild */
    assert_int_equal(explorer_impl(ex)->grid_dirty[0], 0);
    assert_int_equal(explorer_impl(ex)->edges_todo[0], 1);
}

static void test_robot_cell_and_place(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *ex = fresh(&def);
    sensor_frame_t f = script_frame(1, 1500);
    script_see(&f, 5, 1000, 0, SCRIPT_DEG(180));
    perceive(ex, &f);
    geom_point_t pt;
    uint16_t cell;
    assert_true(ex_robot_cell(explorer_impl(ex), 0, &pt, &cell));
    assert_true(pt.x_mm >= 990 && pt.x_mm <= 1010);
    place_handle_t h;
    assert_false(ex_robot_place(explorer_impl(ex), 0, &h)); /* no places yet */
    explorer_impl(ex)->lm[0].track.valid = 0;
    assert_false(ex_robot_cell(explorer_impl(ex), 0, &pt, &cell));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sightings_make_tracks),
        cmocka_unit_test(test_pairs_seen_together_are_related_and_carry),
        cmocka_unit_test(test_carry_in_slot_order_within_the_step_work),
        cmocka_unit_test(test_ring_and_visibility_dirty_the_grid),
        cmocka_unit_test(test_ring_waits_for_the_finish_or_a_plan_in_its_grid),
        cmocka_unit_test(test_places_budget),
        cmocka_unit_test(test_robot_cell_and_place),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
