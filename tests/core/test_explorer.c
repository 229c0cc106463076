/*
 * test_explorer.c — the core's entry point (explorer.c): argument and tunable checks, frame
 * checks and counters, and the state machine driven by scripted frames.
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
    /* the odometry bounds: each just outside its range is refused, its limits accepted */
    int32_t *const fields[5] = {&def.odom.trans_permille, &def.odom.trans_mm, &def.odom.rot_permille,
                                &def.odom.rot_bam_per_m, &def.odom.rot_bam};
    const int32_t lo[5] = {0, 1, 0, 0, 1};
    const int32_t hi[5] = {EXPLORER_ODOM_PERMILLE_MAX, EXPLORER_ODOM_TRANS_MM_MAX, EXPLORER_ODOM_PERMILLE_MAX,
                           EXPLORER_ODOM_ROT_BAM_PER_M_MAX, EXPLORER_ODOM_ROT_BAM_MAX};
    for (int k = 0; k < 5; ++k) {
        def = explorer_default_def();
        *fields[k] = lo[k] - 1;
        assert_int_equal(explorer_init(&ex, &def), EXPLORE_ERR_ARG);
        *fields[k] = hi[k] + 1;
        assert_int_equal(explorer_init(&ex, &def), EXPLORE_ERR_ARG);
        *fields[k] = lo[k];
        assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
        *fields[k] = hi[k];
        assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    }
    def = explorer_default_def();
    assert_int_equal(def.odom.trans_permille, 30);
    assert_int_equal(def.odom.trans_mm, 5);
    assert_int_equal(def.odom.rot_permille, 30);
    assert_int_equal(def.odom.rot_bam_per_m, 100);
    assert_int_equal(def.odom.rot_bam, 20);
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    assert_int_equal(explorer_impl(&ex)->state, EXPLORER_STATE_IDLE);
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

/* ---- tunables ------------------------------------------------------------------------- */

/* The documented range of every tunable (explorer.h), independently of the core's table. */
typedef struct tunable {
    const char *name;
    size_t offset;
    int32_t lo, hi;
    int32_t def;
} tunable_t;

#define T(f, lo, hi, d) {#f, offsetof(explorer_tuning_t, f), (lo), (hi), (d)}
static const tunable_t tunables[] = {
    T(places_every_frames, 1, 1000, 40),
    T(pairs_every_frames, 1, 1000, 20),
    T(overlap_pct, 50, 100, 50),
    T(start_place_near_mm, 0, 20000, 1500),
    T(unplanned_scale_pct, 100, 1000, 150),
    T(unplanned_charge_mm, 0, 100000, 1000),
    T(travel_max_tries, 1, 255, 6),
    T(travel_max_frames, 1, 60000, 3000),
    T(travel_total_max_frames, 1, 60000, 9000),
    T(global_tries_max, 1, 255, 4),
    T(local_tries_max, 1, 255, 4),
    T(stage_max_frames, 1, 100000, 600),
    T(waypoint_reach_mm, 1, 5000, 300),
    T(blocked_gap_mm, 0, 2000, 100),
    T(blocked_half_angle_bam, 0, 16384, 3640),
    T(blocked_ahead_extra_mm, 0, 2000, 150),
    T(bug_leave_margin_mm, 0, 5000, 200),
    T(bug_leave_path_mm, 0, 100000, 1500),
    T(bug_clear_ahead_mm, 0, 20000, 1500),
    T(bug_leave_bearing_bam, 0, 32768, 18204),
    T(wander_ahead_mm, 100, 10000, 1000),
    T(blind_charge_mm, 0, 100000, 2000),
    T(carry_every_frames, 1, 1000, 10),
    T(lookout_mm, 0, 10000, 1500),
    T(lookout_step_mm, 0, 10000, 1000),
    T(lookout_reach_mm, 100, 5000, 600),
    T(looks_max, 1, 255, 4),
    T(frontier_max_trips, 0, 255, 12),
    T(frontier_trip_max_frames, 1, 60000, 900),
    T(frontier_range_mm, 500, 20000, 8000),
    T(frontier_tried_mm, 0, 10000, 1000),
    T(frontier_min_mm, 0, 10000, 3000),
    T(circuit_lap_bam, 32768, 327680, 98304),
    T(approach_extra_mm, 0, 5000, 450),
    T(approach_max_frames, 1, 100000, 300),
    T(approach_contact_extra_mm, 0, 2000, 100),
    T(circuit_min_path_mm, 0, 100000, 1500),
    T(circuit_max_path_mm, 1000, 1000000, 200000),
    T(circuit_close_mm, 1, 10000, 700),
    T(circuit_min_turn_bam, 32768, 196608, 60074),
    T(circuit_sure_turn_bam, 32768, 327680, 125610),
    T(circuit_wall_from_bam, -32768, 32767, -24576),
    T(circuit_wall_to_bam, -32768, 32767, 5461),
    T(circuit_wall_range_pct, 50, 1000, 200),
    T(circuit_wall_share_pct, 0, 100, 50),
    T(circuit_max_attempts, 1, 255, 2),
    T(inside_side_min_bam, 0, 32768, 3640),
    T(inside_side_max_bam, 0, 32768, 29127),
    T(inside_beam_margin_mm, 0, 5000, 300),
    T(inside_beam_follow_pct, 50, 1000, 200),
    T(search_confirm, 1, 65535, 3),
};
#undef T

static int32_t get_tunable(const explorer_def_t *d, const tunable_t *t)
{
    int32_t v;
    memcpy(&v, (const uint8_t *)&d->tuning + t->offset, sizeof v);
    return v;
}

static void set_tunable(explorer_def_t *d, const tunable_t *t, int32_t v)
{
    memcpy((uint8_t *)&d->tuning + t->offset, &v, sizeof v);
}

static void test_default_tuning_is_todays_behaviour(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    assert_int_equal(sizeof def.tuning, sizeof tunables / sizeof tunables[0] * sizeof(int32_t)); /* every field listed */
    for (size_t i = 0; i < sizeof tunables / sizeof tunables[0]; ++i) {
        if (get_tunable(&def, &tunables[i]) != tunables[i].def) {
            fail_msg("%s: default %d, expected %d", tunables[i].name, (int)get_tunable(&def, &tunables[i]),
                     (int)tunables[i].def);
        }
    }
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_OK);
    assert_int_equal(explorer_impl(&ex_static)->maps.graph.min_inside_pct, 50);
}

static void test_init_refuses_every_tunable_out_of_range(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof tunables / sizeof tunables[0]; ++i) {
        const tunable_t *t = &tunables[i];
        explorer_def_t def = explorer_default_def();
        set_tunable(&def, t, t->lo - 1);
        if (explorer_init(&ex_static, &def) != EXPLORE_ERR_ARG) {
            fail_msg("%s = %d (below its range) accepted", t->name, (int)(t->lo - 1));
        }
        set_tunable(&def, t, t->hi + 1);
        if (explorer_init(&ex_static, &def) != EXPLORE_ERR_ARG) {
            fail_msg("%s = %d (above its range) accepted", t->name, (int)(t->hi + 1));
        }
        def = explorer_default_def();
        set_tunable(&def, t, t->lo);
        if (explorer_init(&ex_static, &def) != EXPLORE_OK && t->offset != offsetof(explorer_tuning_t, inside_side_max_bam) &&
            t->offset != offsetof(explorer_tuning_t, circuit_sure_turn_bam) &&
            t->offset != offsetof(explorer_tuning_t, circuit_wall_to_bam)) {
            fail_msg("%s = %d (its lower end) refused", t->name, (int)t->lo);
        }
        def = explorer_default_def();
        set_tunable(&def, t, t->hi);
        if (explorer_init(&ex_static, &def) != EXPLORE_OK && t->offset != offsetof(explorer_tuning_t, inside_side_min_bam) &&
            t->offset != offsetof(explorer_tuning_t, circuit_min_turn_bam) &&
            t->offset != offsetof(explorer_tuning_t, circuit_wall_from_bam)) {
            fail_msg("%s = %d (its upper end) refused", t->name, (int)t->hi);
        }
    }
}

static void test_init_refuses_tunables_out_of_order(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    def.tuning.circuit_sure_turn_bam = def.tuning.circuit_min_turn_bam - 1;
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_ERR_ARG);
    def.tuning.circuit_sure_turn_bam = def.tuning.circuit_min_turn_bam; /* equal is allowed */
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_OK);
    def = explorer_default_def();
    def.tuning.circuit_wall_from_bam = def.tuning.circuit_wall_to_bam + 1;
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_ERR_ARG);
    def = explorer_default_def();
    def.tuning.inside_side_min_bam = def.tuning.inside_side_max_bam; /* an empty side */
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_ERR_ARG);
    def.tuning.inside_side_min_bam = def.tuning.inside_side_max_bam - 1;
    assert_int_equal(explorer_init(&ex_static, &def), EXPLORE_OK);
}

/* ---- the state machine, on scripted frames ---------------------------------------------- */

/* One whole exploration of one landmark (id 5) on an obstacle: nothing seen, wander; seen:
 * select, travel, approach, circle its obstacle (the landmark on the right, the boundary
 * beside), find it inside, select again, done. */
static void test_states_of_one_exploration(void **state)
{
    (void)state;
    explorer_t *ex = &ex_static;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 0; /* the paper's loop alone: done once nothing is left to visit */
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    assert_int_equal(explorer_state(ex), EXPLORER_STATE_IDLE);
    uint32_t seq = 1;

    /* nothing seen, open ground: wander straight ahead */
    sensor_frame_t f = script_frame(seq++, 3500);
    motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    f = script_frame(seq++, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    assert_true(c.v_mm_s > 0);
    assert_int_equal(c.omega_bam_s, 0);

    /* landmark 5 ahead, 3 m away (the robot at (3000, 0) in its frame, facing it) */
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_SELECT);
    assert_int_equal(c.v_mm_s, 0);
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    explorer_travel_report_t tr;
    assert_int_equal(explorer_travel(ex, &tr), EXPLORE_OK);
    assert_int_equal(tr.mode, EXPLORER_TRAVEL_DIRECT); /* in sight of it */
    assert_int_equal(tr.target_id, 5);
    assert_int_equal(explorer_travel_counters(ex)->selections, 1);

    /* travel: straight for it */
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 2000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    assert_true(c.v_mm_s > 0);

    /* within follow + approach_extra_mm (350 + 450): approach */
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    assert_true(c.v_mm_s > 0); /* nothing ahead yet */

    /* its obstacle right ahead: the circuit begins, turning left to put it on the right */
    f = script_frame(seq++, 3500);
    script_wall(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30), 400);
    script_see(&f, 5, 600, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_CIRCUMNAVIGATE);
    assert_true(c.omega_bam_s > 0);

    /* round it: 40 steps of 100 mm turning 9° each, the boundary on the right, the landmark
     * at the robot's right (heading -90° at (500, 0) in its frame) */
    for (int k = 0; k < 40 && explorer_state(ex) == EXPLORER_STATE_CIRCUMNAVIGATE; ++k) {
        f = script_frame(seq++, 3500);
        script_wall(&f, -SCRIPT_DEG(135), -SCRIPT_DEG(45), 450);
        script_odom(&f, 100, 0, SCRIPT_DEG(9));
        script_see(&f, 5, 500, 0, -SCRIPT_DEG(90));
        c = script_step(ex, &f);
    }
    assert_int_equal(c.state, EXPLORER_STATE_SELECT); /* closed */
    explorer_landmark_report_t lr;
    assert_int_equal(explorer_landmark(ex, 0, &lr), EXPLORE_OK);
    assert_int_equal(lr.id, 5);
    assert_int_equal(lr.state, EXPLORER_LANDMARK_VISITED);
    assert_int_equal(lr.inside_of, 5);
    assert_int_equal(lr.closest_mm, 500);

    /* nothing left to visit */
    f = script_frame(seq++, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    f = script_frame(seq++, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, 0);
}

/* explorer_step_command then explorer_step_finish is explorer_step, bit for bit: three explorers
 * take the same 1500 frames (the robot going round a square among three landmarks seen
 * together, the ring reading walls), one by explorer_step, one by the two halves, one by
 * explorer_step_command alone (each step finished at the start of the next); every command is
 * the same, and so is the state at the end (maps, places, edges, landmarks). The place-graph upkeep (the half
 * that is put off) did run. */
static explorer_t ex_split, ex_unfinished;

/* The state two explorers hold, compared by what it means (no padding bytes): every local map,
 * the places, the place-graph edges, the landmark list, the step's bookkeeping. */
static void assert_same_state(explorer_t *x, explorer_t *y)
{
    const explore_maps_t *a = &explorer_impl(x)->maps, *b = &explorer_impl(y)->maps;
    assert_memory_equal(a->grid, b->grid, sizeof a->grid);
    for (uint32_t k = 0; k < EXPLORE_MAX_PLACES; ++k) {
        assert_int_equal(a->places.place[k].landmark, b->places.place[k].landmark);
        assert_int_equal(a->places.place[k].cell_count, b->places.place[k].cell_count);
        assert_memory_equal(a->places.place[k].cells, b->places.place[k].cells, sizeof a->places.place[k].cells);
    }
    for (uint32_t k = 0; k < EXPLORE_MAX_EDGES; ++k) {
        assert_int_equal(a->graph.edge[k].used, b->graph.edge[k].used);
        if (a->graph.edge[k].used) {
            assert_int_equal(a->graph.edge[k].cost_mm, b->graph.edge[k].cost_mm);
            assert_memory_equal(a->graph.edge[k].region, b->graph.edge[k].region, sizeof a->graph.edge[k].region);
        }
    }
    assert_int_equal(explorer_landmark_count(x), explorer_landmark_count(y));
    for (uint32_t k = 0; k < explorer_landmark_count(x); ++k) {
        explorer_landmark_report_t p, q;
        assert_int_equal(explorer_landmark(x, k, &p), EXPLORE_OK);
        assert_int_equal(explorer_landmark(y, k, &q), EXPLORE_OK);
        assert_true(p.id == q.id && p.state == q.state && p.reason == q.reason && p.inside_of == q.inside_of &&
                    p.closest_mm == q.closest_mm && p.travel_frames == q.travel_frames);
    }
    assert_int_equal(explorer_impl(x)->ring_slot, explorer_impl(y)->ring_slot);
    assert_int_equal(explorer_impl(x)->upkeep_due, explorer_impl(y)->upkeep_due);
    assert_int_equal(explorer_counters(x)->frames, explorer_counters(y)->frames);
}

static void test_step_in_two_halves_is_the_step(void **state)
{
    (void)state;
    const explorer_def_t def = explorer_default_def();
    explorer_t *all[3] = {&ex_static, &ex_split, &ex_unfinished};
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(explorer_init(all[i], &def), EXPLORE_OK);
    }
    static const int32_t lm_x[3] = {-1500, 1800, 200}, lm_y[3] = {-1200, 300, 2200};
    int32_t x = -800, y = -800, heading = 0; /* the robot, in a frame all three landmarks share */
    uint32_t pairs = 0;
    for (uint32_t seq = 1; seq <= 1500; ++seq) {
        sensor_frame_t f = script_frame(seq, 3000 + (int32_t)(seq % 7) * 100);
        script_wall(&f, SCRIPT_DEG(40), SCRIPT_DEG(80), 900 + (int32_t)(seq % 11) * 60);
        const bool corner = seq % 16 == 0;
        script_odom(&f, corner ? 0 : 100, 0, corner ? SCRIPT_DEG(90) : 0);
        if (corner) {
            heading = (heading + SCRIPT_DEG(90)) & 0xFFFF;
        } else {
            x += heading == 0 ? 100 : (heading == SCRIPT_DEG(180) ? -100 : 0);
            y += heading == SCRIPT_DEG(90) ? 100 : (heading == SCRIPT_DEG(270) ? -100 : 0);
        }
        for (int k = 0; k < 3; ++k) {
            if ((seq + (uint32_t)k) % 3 != 0) { /* two of the three in each frame */
                script_see(&f, (uint16_t)(10 + k), x - lm_x[k], y - lm_y[k], heading > 32767 ? heading - 65536 : heading);
            }
        }
        motion_cmd_t a, b, c;
        memset(&a, 0, sizeof a); /* the padding too: compared whole below */
        memset(&b, 0, sizeof b);
        memset(&c, 0, sizeof c);
        assert_int_equal(explorer_step(&ex_static, &f, &a), EXPLORE_OK);
        assert_int_equal(explorer_step_command(&ex_split, &f, &b), EXPLORE_OK);
        explorer_step_finish(&ex_split);
        assert_int_equal(explorer_step_command(&ex_unfinished, &f, &c), EXPLORE_OK);
        assert_memory_equal(&a, &b, sizeof a);
        assert_memory_equal(&a, &c, sizeof a);
        assert_int_equal(explorer_step_work(&ex_static), explorer_step_work(&ex_split));
        pairs += (explorer_step_work(&ex_static) & EXPLORER_WORK_PAIRS) != 0u ? 1u : 0u;
    }
    explorer_step_finish(&ex_unfinished);
    explorer_step_finish(&ex_unfinished); /* nothing left: nothing done */
    explorer_step_finish(NULL);
    assert_true(pairs > 0u);
    assert_same_state(&ex_static, &ex_split);
    assert_same_state(&ex_static, &ex_unfinished);
}

/* The lost rule at SELECT: when SELECT finds no landmark it can travel to (none with a pose
 * box or a point estimate to act on), every one still SEEN becomes LOST (not reacquired) and
 * the explorer is DONE; a LOST landmark seen again is SEEN again, but DONE stays DONE. */
static void test_lost_rule(void **state)
{
    (void)state;
    explorer_t *ex = &ex_static;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 0; /* the paper's loop alone: no frontier trips before the end */
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    sensor_frame_t f = script_frame(1, 3500);
    script_see(&f, 7, 3000, 0, SCRIPT_DEG(180));
    motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    /* out of sight, and odometry so poor that the pose box outgrows NAV_TRACK_MAX_WIDTH_MM */
    f = script_frame(2, 3500);
    script_odom(&f, 250000, 0, 0);
    c = script_step(ex, &f);
    assert_false(explorer_impl(ex)->lm[0].track.valid);
    /* and no point estimate either: nothing to travel to, blind or not */
    explorer_impl(ex)->lm[0].track.est.valid = 0;
    f = script_frame(3, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_SELECT);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_SEEN);
    f = script_frame(5, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    explorer_landmark_report_t lr;
    assert_int_equal(explorer_landmark(ex, 0, &lr), EXPLORE_OK);
    assert_int_equal(lr.state, EXPLORER_LANDMARK_LOST);
    assert_int_equal(lr.reason, EXPLORER_REASON_NOT_REACQUIRED);
    f = script_frame(6, 3500);
    script_see(&f, 7, 3000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(explorer_landmark(ex, 0, &lr), EXPLORE_OK);
    assert_int_equal(lr.state, EXPLORER_LANDMARK_SEEN);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
}

/* Search mode: search_confirm sightings of the target decide it found; with nothing left to
 * visit and the target never seen, absent. */
static void test_search_confirm_and_absent(void **state)
{
    (void)state;
    explorer_t *ex = &ex_static;
    explorer_def_t def = explorer_default_def();
    def.tuning.frontier_max_trips = 0; /* the paper's loop alone: no frontier trips before the end */
    def.mode = EXPLORER_MODE_SEARCH;
    def.search_target = 9;
    def.tuning.search_confirm = 4;
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    uint32_t seq = 1;
    for (int k = 0; k < 3; ++k) {
        sensor_frame_t f = script_frame(seq++, 3500);
        script_see(&f, 9, 3000, 0, SCRIPT_DEG(180));
        motion_cmd_t c = script_step(ex, &f);
        assert_int_not_equal(c.state, EXPLORER_STATE_DONE);
    }
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_NONE);
    sensor_frame_t f = script_frame(seq++, 3500);
    script_see(&f, 9, 3000, 0, SCRIPT_DEG(180));
    motion_cmd_t c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_FOUND);

    /* absent: another landmark seen, given up on, the target never */
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    assert_int_equal(explorer_landmark_count(ex), 1); /* the target, never seen */
    f = script_frame(1, 3500);
    script_see(&f, 3, 3000, 0, SCRIPT_DEG(180));
    (void)script_step(ex, &f);
    explorer_impl(ex)->lm[0].state = EXPLORER_LANDMARK_UNREACHABLE;
    explorer_set_state(explorer_impl(ex), EXPLORER_STATE_SELECT);
    f = script_frame(2, 3500);
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_DONE);
    assert_int_equal(explorer_search_result(ex), EXPLORER_SEARCH_ABSENT);
    assert_int_equal(explorer_landmark_count(ex), 2);
}

/* TRAVEL breaks a travel off after travel_max_frames frames (the landmark stays to visit) and
 * gives the landmark up (unreachable, no path) after travel_total_max_frames over all travels;
 * APPROACH gives up after approach_max_frames. */
static void test_travel_and_approach_time_limits(void **state)
{
    (void)state;
    explorer_t *ex = &ex_static;
    explorer_def_t def = explorer_default_def();
    def.tuning.travel_max_frames = 5;
    def.tuning.travel_total_max_frames = 8;
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    uint32_t seq = 1;
    motion_cmd_t c;
    for (int k = 0; k < 6; ++k) { /* the selecting frame, then five of travel */
        sensor_frame_t f = script_frame(seq++, 3500);
        script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
        c = script_step(ex, &f);
        assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    }
    sensor_frame_t f = script_frame(seq++, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_SELECT); /* this travel broken off */
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_SEEN);
    for (int k = 0; k < 3; ++k) { /* selected again, two more frames of travel: 8 in all */
        f = script_frame(seq++, 3500);
        script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
        c = script_step(ex, &f);
        assert_int_equal(c.state, EXPLORER_STATE_TRAVEL);
    }
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 3000, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_SELECT);
    assert_int_equal(explorer_impl(ex)->lm[0].state, EXPLORER_LANDMARK_UNREACHABLE);
    assert_int_equal(explorer_impl(ex)->lm[0].reason, EXPLORER_REASON_NO_PATH);

    def = explorer_default_def();
    def.tuning.approach_max_frames = 3;
    assert_int_equal(explorer_init(ex, &def), EXPLORE_OK);
    seq = 1;
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f); /* selected */
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    for (int k = 0; k < 3; ++k) {
        f = script_frame(seq++, 3500);
        script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
        c = script_step(ex, &f);
        assert_int_equal(c.state, EXPLORER_STATE_APPROACH);
    }
    f = script_frame(seq++, 3500);
    script_see(&f, 5, 700, 0, SCRIPT_DEG(180));
    c = script_step(ex, &f);
    assert_int_equal(c.state, EXPLORER_STATE_SELECT);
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
        cmocka_unit_test(test_default_tuning_is_todays_behaviour),
        cmocka_unit_test(test_init_refuses_every_tunable_out_of_range),
        cmocka_unit_test(test_init_refuses_tunables_out_of_order),
        cmocka_unit_test(test_states_of_one_exploration),
        cmocka_unit_test(test_step_in_two_halves_is_the_step),
        cmocka_unit_test(test_lost_rule),
        cmocka_unit_test(test_search_confirm_and_absent),
        cmocka_unit_test(test_travel_and_approach_time_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
