/*
 * test_telemetry.c — the firmware's telemetry (firmware/platform/host/telemetry.c): a real
 * explorer is fed frames in which the robot sees two landmarks; the explorer_status_t,
 * relation_set_t, local_map_t and place_graph_t filled from it are encoded and decoded back
 * with the generated LCM C bindings and checked: ids, counts, states, counters, that the
 * relation's box — rounded outward to metres and radians — holds the true transform between
 * the landmarks' frames, that a local map is its grid (geometry, both log-odds layers, places)
 * and that the place graph's nodes are the used places and its edges join them. Also: the
 * outward rounding of mm → m and BAM → rad over whole ranges, what pool_full sums, and the
 * travel report (mode, target, the sensor plan's landmark ids, waypoint, planning counters).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "explore/explorer.h"
#include "explorer_impl.h"
#include "interval.h"
#include "places.h"
#include "explore_explorer_status_t.h"
#include "explore_local_map_t.h"
#include "explore_place_graph_t.h"
#include "explore_relation_set_t.h"
#include "telemetry.h"

#define PI 3.14159265358979323846
#define BAM_PER_RAD (32768.0 / PI)

void explore_assert_fail(const char *file, int line, const char *expr)
{
    mock_assert(0, expr, file, line);
}

/* ---- the scene: two landmarks and a robot that moves a little, world frame, mm and rad */

typedef struct pose2 {
    double x_mm, y_mm, theta_rad;
} pose2_t;

typedef struct landmark {
    uint16_t id;
    pose2_t pose; /* position and facing of the landmark's frame in the world */
} landmark_t;

/* Landmark 42 is seen first in every frame, so it takes slot 0: the relation must be
 * reported as 42←7 (slot_lo←slot_hi), not ordered by id. */
static const landmark_t LANDMARKS[2] = {
    {42, {2000.0, 500.0, 100.0 * PI / 180.0}},
    {7, {-500.0, 1800.0, -150.0 * PI / 180.0}},
};

#define FRAMES 3
static const pose2_t ROBOT[FRAMES] = {
    {300.0, -200.0, 20.0 * PI / 180.0},
    {330.0, -190.0, 24.0 * PI / 180.0},
    {360.0, -175.0, 27.0 * PI / 180.0},
};

#define RANGE_BOUND_MM 20      /* covers the 0.5 mm rounding with a wide margin */
#define ANGLE_BOUND_BAM 182    /* 1° */

static double wrap_rad(double a)
{
    return remainder(a, 2.0 * PI);
}

static int32_t rad_to_bam(double a)
{
    long b = lround(wrap_rad(a) * BAM_PER_RAD);
    return b >= 32768 ? (int32_t)(b - 65536) : (int32_t)b;
}

/* What vision reports of landmark `l` with the robot at `r`: the robot in the landmark frame. */
static landmark_obs_t observe(const landmark_t *l, const pose2_t *r)
{
    const double dx = r->x_mm - l->pose.x_mm, dy = r->y_mm - l->pose.y_mm;
    const double c = cos(l->pose.theta_rad), s = sin(l->pose.theta_rad);
    const double px = c * dx + s * dy, py = -s * dx + c * dy;
    landmark_obs_t o;
    memset(&o, 0, sizeof o);
    o.id = l->id;
    o.range_mm = (int32_t)lround(hypot(px, py));
    o.range_bound_mm = RANGE_BOUND_MM;
    o.bearing_bam = (int16_t)rad_to_bam(atan2(py, px));
    o.bearing_bound_bam = ANGLE_BOUND_BAM;
    o.heading_bam = (int16_t)rad_to_bam(r->theta_rad - l->pose.theta_rad);
    o.heading_bound_bam = ANGLE_BOUND_BAM;
    return o;
}

/* Frame k (seq k + 1) with the robot at `b`, coming from `a` (NULL for the first frame): odometry
 * of the step, 16 beams into open space, both landmarks observed. */
static sensor_frame_t frame_at(int k, const pose2_t *a, const pose2_t *b)
{
    sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.seq = (uint32_t)(k + 1);
    f.utime = (int64_t)(k + 1) * 100000;
    if (a != NULL) {
        const double c = cos(a->theta_rad), s = sin(a->theta_rad);
        const double dx = b->x_mm - a->x_mm, dy = b->y_mm - a->y_mm;
        f.odom_dx_mm = (int32_t)lround(c * dx + s * dy);
        f.odom_dy_mm = (int32_t)lround(-s * dx + c * dy);
        f.odom_dtheta_bam = (int16_t)rad_to_bam(b->theta_rad - a->theta_rad);
    }
    f.range_count = 16;
    f.range_max_mm = 5000;
    for (int i = 0; i < 16; ++i) {
        f.range_mm[i] = 5000; /* open space all round */
    }
    f.obs_count = 2;
    f.obs[0] = observe(&LANDMARKS[0], b);
    f.obs[1] = observe(&LANDMARKS[1], b);
    return f;
}

static sensor_frame_t scene_frame(int k)
{
    return frame_at(k, k > 0 ? &ROBOT[k - 1] : NULL, &ROBOT[k]);
}

/* The true pose of landmark `to`'s frame in landmark `from`'s frame: p_from = R(θ)·p_to + t. */
static pose2_t true_relation(const landmark_t *from, const landmark_t *to)
{
    const double dx = to->pose.x_mm - from->pose.x_mm, dy = to->pose.y_mm - from->pose.y_mm;
    const double c = cos(from->pose.theta_rad), s = sin(from->pose.theta_rad);
    pose2_t p = {c * dx + s * dy, -s * dx + c * dy, wrap_rad(to->pose.theta_rad - from->pose.theta_rad)};
    return p;
}

static const landmark_t *landmark_by_id(int32_t id)
{
    for (int i = 0; i < 2; ++i) {
        if (LANDMARKS[i].id == id) {
            return &LANDMARKS[i];
        }
    }
    return NULL;
}

/* theta (rad) lies in the angle interval [lo, hi] read on the circle. */
static int angle_in(double theta, double lo, double hi)
{
    double d = fmod(theta - lo, 2.0 * PI);
    if (d < 0.0) {
        d += 2.0 * PI;
    }
    return d <= hi - lo;
}

static explorer_t ex; /* large: static, as the firmware has it */

static void run_scene(explorer_mode_t mode, uint16_t search_target)
{
    explorer_def_t def = explorer_default_def();
    def.mode = mode;
    def.search_target = search_target;
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    for (int k = 0; k < FRAMES; ++k) {
        sensor_frame_t f = scene_frame(k);
        motion_cmd_t cmd;
        assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
        assert_int_equal(cmd.seq, f.seq);
    }
}

static telemetry_host_t scene_host(explorer_mode_t mode, int32_t search_target)
{
    telemetry_host_t h;
    memset(&h, 0, sizeof h);
    h.utime = (int64_t)FRAMES * 100000;
    h.seq = FRAMES;
    h.mode = mode;
    h.search_target = search_target;
    h.packets = FRAMES + 2;
    h.commands = FRAMES + 1;
    h.rejected = 2;
    h.rejected_by_reason[FRAME_CODEC_DECODE] = 1;
    h.rejected_by_reason[FRAME_CODEC_OBS_ANGLE] = 1;
    return h;
}

/* Encode *in and decode it back into *out, as a subscriber would see it. */
static void status_round_trip(const explore_explorer_status_t *in, explore_explorer_status_t *out)
{
    static uint8_t buf[4096];
    int size = explore_explorer_status_t_encoded_size(in);
    assert_true(size > 0 && size <= (int)sizeof buf);
    assert_int_equal(explore_explorer_status_t_encode(buf, 0, (int)sizeof buf, in), size);
    assert_int_equal(explore_explorer_status_t_decode(buf, 0, size, out), size);
}

/* ---- tests */

static void test_status_two_landmarks(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    telemetry_host_t host = scene_host(EXPLORER_MODE_EXPLORE, -1);
    explore_explorer_status_t filled, s;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);

    assert_int_equal(s.utime, FRAMES * 100000);
    assert_int_equal(s.seq, FRAMES);
    assert_int_equal(s.state, (int)explorer_state(&ex));
    assert_int_equal(s.mode, EXPLORE_EXPLORER_STATUS_T_MODE_EXPLORE);
    assert_int_equal(s.search_target, -1);
    assert_int_equal(s.search_result, EXPLORE_EXPLORER_STATUS_T_SEARCH_NONE);
    assert_int_equal(s.packets, FRAMES + 2);
    assert_int_equal(s.commands, FRAMES + 1);
    assert_int_equal(s.packets_rejected, 2);
    for (int i = 0; i < EXPLORE_EXPLORER_STATUS_T_REJECT_REASONS; ++i) {
        int want = (i == FRAME_CODEC_DECODE || i == FRAME_CODEC_OBS_ANGLE) ? 1 : 0;
        assert_int_equal(s.packets_rejected_by_reason[i], want);
    }
    assert_int_equal(s.frames, FRAMES);
    assert_int_equal(s.frames_rejected, 0);
    assert_int_equal(s.obs_rejected, 0);
    assert_int_equal(s.beams_rejected, 0);
    assert_int_equal(s.inconsistencies, 0);
    assert_int_equal(s.pool_full, 0);

    /* Both landmarks, each once, seen and not yet circumnavigated (no circuit in 3 frames). */
    assert_int_equal(s.landmark_count, 2);
    int seen42 = 0, seen7 = 0;
    for (int k = 0; k < s.landmark_count; ++k) {
        const explore_landmark_report_t *r = &s.landmarks[k];
        seen42 += r->id == 42;
        seen7 += r->id == 7;
        assert_int_equal(r->state, EXPLORE_LANDMARK_REPORT_T_STATE_SEEN);
        assert_int_equal(r->reason, EXPLORE_LANDMARK_REPORT_T_REASON_NONE);
        assert_int_equal(r->inside_obstacle_landmark, -1);
        assert_true(r->closest_approach_m < 0.0f);
    }
    assert_int_equal(seen42, 1);
    assert_int_equal(seen7, 1);
    /* Entries beyond the count stay zero. */
    assert_int_equal(s.landmarks[2].id, 0);
}

static void test_status_search_target_unseen(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_SEARCH, 99);
    telemetry_host_t host = scene_host(EXPLORER_MODE_SEARCH, 99);
    explore_explorer_status_t filled, s;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);

    assert_int_equal(s.mode, EXPLORE_EXPLORER_STATUS_T_MODE_SEARCH);
    assert_int_equal(s.search_target, 99);
    assert_int_equal(s.search_result, (int)explorer_search_result(&ex));
    /* The target is listed although never seen. */
    assert_int_equal(s.landmark_count, (int)explorer_landmark_count(&ex));
    int found = 0;
    for (int k = 0; k < s.landmark_count; ++k) {
        if (s.landmarks[k].id == 99) {
            found++;
            assert_int_equal(s.landmarks[k].state, EXPLORE_LANDMARK_REPORT_T_STATE_UNSEEN);
        }
    }
    assert_int_equal(found, 1);
}

static void test_status_counts_every_full_pool(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    /* The four "pool full" counters of the maps, set to distinct powers of two so that the
     * sum shows each was added once; and the relational map's inconsistencies. */
    explorer_impl(&ex)->maps.relmap.counters.full = 1;
    explorer_impl(&ex)->maps.counters.landmarks_refused = 2;
    explorer_impl(&ex)->maps.places.dropped_pool_full = 4;
    explorer_impl(&ex)->maps.graph.counters.edges_dropped_full = 8;
    explorer_impl(&ex)->maps.relmap.counters.inconsistencies = 3;
    telemetry_host_t host = scene_host(EXPLORER_MODE_EXPLORE, -1);
    explore_explorer_status_t s;
    telemetry_fill_status(&ex, &host, &s);
    assert_int_equal(s.pool_full, 15);
    assert_int_equal(s.inconsistencies, 3);
}

/* The travel fields of *s are those of a freshly initialised explorer: no travel, no target,
 * no plan, every planning counter zero. */
static void check_no_travel(const explore_explorer_status_t *s)
{
    assert_int_equal(s->travel_mode, EXPLORE_EXPLORER_STATUS_T_TRAVEL_NONE);
    assert_int_equal(s->travel_target, -1);
    assert_int_equal(s->plan_stage, 0);
    assert_int_equal(s->plan_count, 0);
    for (int k = 0; k < EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS; ++k) {
        assert_int_equal(s->plan_landmarks[k], 0);
    }
    assert_int_equal(s->plan_cost_mm, 0);
    assert_int_equal(s->waypoint, 0);
    assert_int_equal(s->waypoint_count, 0);
    assert_int_equal(s->selections, 0);
    assert_int_equal(s->selected_by_graph, 0);
    assert_int_equal(s->global_plans, 0);
    assert_int_equal(s->global_replans, 0);
    assert_int_equal(s->local_plans, 0);
    assert_int_equal(s->local_replans, 0);
    assert_int_equal(s->stages_done, 0);
    assert_int_equal(s->reactive_fallbacks, 0);
}

static void test_status_fresh_explorer_has_no_travel(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    telemetry_host_t host;
    memset(&host, 0, sizeof host);
    host.seq = -1;
    host.mode = EXPLORER_MODE_EXPLORE;
    host.search_target = -1;
    explore_explorer_status_t filled, s;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);
    assert_int_equal(s.seq, -1);
    assert_int_equal(s.landmark_count, 0);
    check_no_travel(&s);
}

/* After the scene, the travel fields are whatever the explorer reports: the same report and
 * counters through the wire. */
static void test_status_travel_is_the_explorers(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    telemetry_host_t host = scene_host(EXPLORER_MODE_EXPLORE, -1);
    explore_explorer_status_t filled, s;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);

    explorer_travel_report_t t;
    assert_int_equal(explorer_travel(&ex, &t), EXPLORE_OK);
    assert_int_equal(s.travel_mode, t.mode);
    assert_int_equal(s.travel_target, t.target_id);
    assert_int_equal(s.plan_stage, t.stage);
    assert_int_equal(s.plan_count, t.stage_count);
    for (int k = 0; k < t.stage_count; ++k) {
        assert_int_equal(s.plan_landmarks[k], t.landmark_id[k]);
    }
    assert_int_equal(s.plan_cost_mm, (int64_t)t.plan_cost_mm);
    assert_int_equal(s.waypoint, t.waypoint);
    assert_int_equal(s.waypoint_count, t.waypoint_count);
    const explorer_travel_counters_t *c = explorer_travel_counters(&ex);
    assert_int_equal(s.selections, c->selections);
    assert_int_equal(s.selected_by_graph, c->selected_by_graph);
    assert_int_equal(s.global_plans, c->global_plans);
    assert_int_equal(s.global_replans, c->global_replans);
    assert_int_equal(s.local_plans, c->local_plans);
    assert_int_equal(s.local_replans, c->local_replans);
    assert_int_equal(s.stages_done, c->stages_done);
    assert_int_equal(s.reactive_fallbacks, c->reactive_fallbacks);
}

/* A planned travel set by hand (explorer_t is a public struct): target landmark 7 (slot 1),
 * a two-stage sensor plan watching 42 (slot 0) then 7, at stage 1, waypoint 3 of 7; and
 * distinct planning counters, so that each is seen to land in its own field. */
static void test_status_planned_travel(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    explorer_impl(&ex)->state = EXPLORER_STATE_TRAVEL;
    explorer_impl(&ex)->target = 1;
    explorer_impl(&ex)->route.mode = EXPLORER_TRAVEL_PLANNED;
    explorer_impl(&ex)->route.stage = 1;
    explorer_impl(&ex)->route.stage_count = 2;
    explorer_impl(&ex)->route.landmark[0] = 0;
    explorer_impl(&ex)->route.landmark[1] = 1;
    explorer_impl(&ex)->route.cost_mm = 4321;
    explorer_impl(&ex)->route.have_path = 1;
    explorer_impl(&ex)->route.waypoint = 3;
    explorer_impl(&ex)->route.path.count = 7;
    explorer_impl(&ex)->travel_counters.selections = 11;
    explorer_impl(&ex)->travel_counters.selected_by_graph = 5;
    explorer_impl(&ex)->travel_counters.global_plans = 9;
    explorer_impl(&ex)->travel_counters.global_replans = 2;
    explorer_impl(&ex)->travel_counters.local_plans = 23;
    explorer_impl(&ex)->travel_counters.local_replans = 13;
    explorer_impl(&ex)->travel_counters.stages_done = 17;
    explorer_impl(&ex)->travel_counters.reactive_fallbacks = 3;

    telemetry_host_t host = scene_host(EXPLORER_MODE_EXPLORE, -1);
    explore_explorer_status_t filled, s;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);
    assert_int_equal(s.state, EXPLORER_STATE_TRAVEL);
    assert_int_equal(s.travel_mode, EXPLORE_EXPLORER_STATUS_T_TRAVEL_PLANNED);
    assert_int_equal(s.travel_target, 7);
    assert_int_equal(s.plan_stage, 1);
    assert_int_equal(s.plan_count, 2);
    assert_int_equal(s.plan_landmarks[0], 42); /* ids, not slots */
    assert_int_equal(s.plan_landmarks[1], 7);
    for (int k = 2; k < EXPLORE_EXPLORER_STATUS_T_MAX_PLAN_STEPS; ++k) {
        assert_int_equal(s.plan_landmarks[k], 0);
    }
    assert_int_equal(s.plan_cost_mm, 4321);
    assert_int_equal(s.waypoint, 3);
    assert_int_equal(s.waypoint_count, 7);
    assert_int_equal(s.selections, 11);
    assert_int_equal(s.selected_by_graph, 5);
    assert_int_equal(s.global_plans, 9);
    assert_int_equal(s.global_replans, 2);
    assert_int_equal(s.local_plans, 23);
    assert_int_equal(s.local_replans, 13);
    assert_int_equal(s.stages_done, 17);
    assert_int_equal(s.reactive_fallbacks, 3);

    /* A plan cost beyond int32_t saturates; a whole plan of MAX_PLAN_STEPS stages fits. */
    explorer_impl(&ex)->route.cost_mm = UINT32_MAX;
    explorer_impl(&ex)->route.stage_count = EXPLORE_MAX_PLAN_STEPS;
    for (int k = 0; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
        explorer_impl(&ex)->route.landmark[k] = (uint8_t)(k % 2);
    }
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);
    assert_int_equal(s.plan_cost_mm, INT32_MAX);
    assert_int_equal(s.plan_count, EXPLORE_MAX_PLAN_STEPS);
    for (int k = 0; k < EXPLORE_MAX_PLAN_STEPS; ++k) {
        assert_int_equal(s.plan_landmarks[k], k % 2 == 0 ? 42 : 7);
    }

    /* Travelling straight for it: the target, no plan. */
    explorer_impl(&ex)->route.mode = EXPLORER_TRAVEL_DIRECT;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);
    assert_int_equal(s.travel_mode, EXPLORE_EXPLORER_STATUS_T_TRAVEL_DIRECT);
    assert_int_equal(s.travel_target, 7);
    assert_int_equal(s.plan_count, 0);
    assert_int_equal(s.plan_landmarks[0], 0);
    assert_int_equal(s.plan_cost_mm, 0);
    assert_int_equal(s.waypoint_count, 0);

    /* Out of the travel state: no travel mode, the counters stay. */
    explorer_impl(&ex)->route.mode = EXPLORER_TRAVEL_PLANNED;
    explorer_impl(&ex)->state = EXPLORER_STATE_APPROACH;
    telemetry_fill_status(&ex, &host, &filled);
    status_round_trip(&filled, &s);
    assert_int_equal(s.travel_mode, EXPLORE_EXPLORER_STATUS_T_TRAVEL_NONE);
    assert_int_equal(s.plan_count, 0);
    assert_int_equal(s.global_plans, 9);
}

static void test_relations_hold_the_truth(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    static explore_relation_t storage[EXPLORE_MAX_RELATIONS];
    explore_relation_set_t filled;
    telemetry_fill_relations(&ex, 300000, storage, EXPLORE_MAX_RELATIONS, &filled);
    assert_int_equal(filled.count, 1);
    assert_ptr_equal(filled.relations, storage);

    static uint8_t buf[16384];
    int size = explore_relation_set_t_encoded_size(&filled);
    assert_true(size > 0 && size <= (int)sizeof buf);
    assert_int_equal(explore_relation_set_t_encode(buf, 0, (int)sizeof buf, &filled), size);
    explore_relation_set_t rs;
    assert_int_equal(explore_relation_set_t_decode(buf, 0, size, &rs), size);

    assert_int_equal(rs.utime, 300000);
    assert_int_equal(rs.count, 1);
    const explore_relation_t *r = &rs.relations[0];
    assert_int_equal(r->from_id, 42); /* slot 0 */
    assert_int_equal(r->to_id, 7);    /* slot 1 */
    assert_int_equal(r->fused_count, FRAMES);
    assert_int_equal(r->inconsistent_count, 0);

    const pose2_t t = true_relation(landmark_by_id(r->from_id), landmark_by_id(r->to_id));
    const double tx_m = t.x_mm / 1000.0, ty_m = t.y_mm / 1000.0;
    assert_true(r->tx_lo_m <= tx_m && tx_m <= r->tx_hi_m);
    assert_true(r->ty_lo_m <= ty_m && ty_m <= r->ty_hi_m);
    assert_true(r->theta_lo_rad <= r->theta_hi_rad);
    assert_true(angle_in(t.theta_rad, r->theta_lo_rad, r->theta_hi_rad));
    /* ... and says something: a few decimetres and degrees wide, not the whole plane. */
    assert_true(r->tx_hi_m - r->tx_lo_m < 1.0);
    assert_true(r->ty_hi_m - r->ty_lo_m < 1.0);
    assert_true(r->theta_hi_rad - r->theta_lo_rad < 0.2);

    /* The box is exactly the core's, rounded outward. */
    const relmap_relation_t *core = relmap_relation_at(&explorer_impl(&ex)->maps.relmap, 0);
    assert_non_null(core);
    assert_true(r->tx_lo_m * 1000.0 <= (double)core->pose.x.lo + 1e-9);
    assert_true(r->tx_hi_m * 1000.0 >= (double)core->pose.x.hi - 1e-9);
    assert_true(fabs(r->tx_lo_m * 1000.0 - (double)core->pose.x.lo) < 1e-6);
    assert_true(fabs(r->theta_lo_rad - (double)core->pose.theta.lo * PI / 32768.0) < 1e-12);
    explore_relation_set_t_decode_cleanup(&rs);

    /* Capacity: no room, no relations. */
    telemetry_fill_relations(&ex, 300000, storage, 0, &filled);
    assert_int_equal(filled.count, 0);
}

static void test_relations_empty_map(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    static explore_relation_t storage[EXPLORE_MAX_RELATIONS];
    explore_relation_set_t rs;
    telemetry_fill_relations(&ex, 0, storage, EXPLORE_MAX_RELATIONS, &rs);
    assert_int_equal(rs.count, 0);
    assert_int_equal(rs.utime, 0);
    uint8_t buf[64];
    assert_int_equal(explore_relation_set_t_encode(buf, 0, (int)sizeof buf, &rs), 20);
}

/* ---- local maps and the place graph */

/* The robot walks WALK_FRAMES frames of WALK_STEP_MM each, seeing both landmarks all the way:
 * long enough for the explorer's budgeted map work to compute places of both landmarks
 * (places_recompute every 40 frames, one changed landmark at a time). */
#define WALK_FRAMES 160
#define WALK_STEP_MM 20.0

static void run_walk(void)
{
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    pose2_t prev = {0.0, 0.0, 0.0};
    for (int k = 0; k < WALK_FRAMES; ++k) {
        const pose2_t cur = {300.0 + 0.8 * WALK_STEP_MM * k, -200.0 + 0.6 * WALK_STEP_MM * k,
                             20.0 * PI / 180.0 + 0.01 * k};
        sensor_frame_t f = frame_at(k, k > 0 ? &prev : NULL, &cur);
        motion_cmd_t cmd;
        assert_int_equal(explorer_step(&ex, &f, &cmd), EXPLORE_OK);
        prev = cur;
    }
}

/* Wire sizes the bridge's buffer is checked against (lcm_bridge.c), fingerprint included. */
#define LOCAL_MAP_WIRE_BYTES (35 + 4 * (EXPLORE_GRID_RINGS + 1) + 3 * EXPLORE_GRID_CELLS)
#define PLACE_GRAPH_HEADER_BYTES 22

static uint8_t wire[16384];

/* Encode *in and decode it back into *out (free with _decode_cleanup); returns the size. */
static int map_round_trip(const explore_local_map_t *in, explore_local_map_t *out)
{
    int size = explore_local_map_t_encoded_size(in);
    assert_true(size > 0 && size <= (int)sizeof wire);
    assert_int_equal(explore_local_map_t_encode(wire, 0, (int)sizeof wire, in), size);
    assert_int_equal(explore_local_map_t_decode(wire, 0, size, out), size);
    return size;
}

static int graph_round_trip(const explore_place_graph_t *in, explore_place_graph_t *out)
{
    int size = explore_place_graph_t_encoded_size(in);
    assert_true(size > 0 && size <= (int)sizeof wire);
    assert_int_equal(explore_place_graph_t_encode(wire, 0, (int)sizeof wire, in), size);
    assert_int_equal(explore_place_graph_t_decode(wire, 0, size, out), size);
    return size;
}

/* The decoded map of `slot` is that slot's grid: geometry, both layers, and the places
 * numbered in pool order. */
static void check_map_is_grid(uint8_t slot, const explore_local_map_t *m)
{
    const explore_maps_t *maps = &explorer_impl(&ex)->maps;
    assert_int_equal(m->landmark_id, maps_landmark_id(maps, slot));
    assert_int_equal(m->rings, EXPLORE_GRID_RINGS);
    assert_int_equal(m->sectors, EXPLORE_GRID_SECTORS);
    assert_int_equal(m->ring_edge_count, EXPLORE_GRID_RINGS + 1);
    for (int k = 0; k <= EXPLORE_GRID_RINGS; ++k) {
        assert_true(fabs((double)m->ring_edge_m[k] - maps->geom.edge_mm[k] / 1000.0) < 1e-6);
        if (k > 0) {
            assert_true(m->ring_edge_m[k] > m->ring_edge_m[k - 1]);
        }
    }
    assert_true(m->ring_edge_m[0] == 0.0f);
    assert_true(fabs((double)m->ring_edge_m[EXPLORE_GRID_RINGS] -
                     polar_outer_radius_mm(&maps->geom) / 1000.0) < 1e-6);
    assert_int_equal(m->cell_count, EXPLORE_GRID_CELLS);
    assert_true(fabs((double)m->log_odds_scale - log(9.0) / 10.0) < 1e-6);
    assert_memory_equal(m->occupied, maps->grid[slot].occ, EXPLORE_GRID_CELLS);
    assert_memory_equal(m->visible, maps->grid[slot].vis, EXPLORE_GRID_CELLS);

    place_handle_t h[EXPLORE_MAX_PLACES_PER_LANDMARK];
    uint32_t n = 0;
    assert_int_equal(places_list(&maps->places, slot, h, EXPLORE_MAX_PLACES_PER_LANDMARK, &n),
                     EXPLORE_OK);
    assert_int_equal(m->place_count, (int)n);
    for (uint16_t c = 0; c < EXPLORE_GRID_CELLS; ++c) {
        const int8_t k = m->place_of_cell[c];
        assert_true(k >= -1 && k < m->place_count);
        place_handle_t found;
        if (k < 0) {
            assert_int_equal(places_find_cell(&maps->places, slot, c, &found), EXPLORE_ERR_EMPTY);
        } else {
            const place_t *p = NULL;
            assert_int_equal(places_lookup(&maps->places, h[k], &p), EXPLORE_OK);
            assert_true(place_has_cell(p, c)); /* place k is the k-th in pool order */
        }
    }
}

static void test_local_map_is_the_grid(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    static telemetry_map_storage_t storage;
    for (uint8_t slot = 0; slot < 2; ++slot) {
        explore_local_map_t filled, m;
        assert_int_equal(telemetry_fill_local_map(&ex, slot, 300000, &storage, &filled), EXPLORE_OK);
        assert_ptr_equal(filled.occupied, storage.occupied);
        assert_int_equal(map_round_trip(&filled, &m), LOCAL_MAP_WIRE_BYTES);
        assert_int_equal(m.utime, 300000);
        assert_int_equal(m.landmark_id, slot == 0 ? 42 : 7); /* slots in order of first sighting */
        check_map_is_grid(slot, &m);
        /* The range beams reached the grid: cells crossed are free-ish (misses), and the robot's
         * cell saw the landmark. */
        int occupied_known = 0, visible_known = 0;
        for (int c = 0; c < EXPLORE_GRID_CELLS; ++c) {
            occupied_known += m.occupied[c] != 0;
            visible_known += m.visible[c] != 0;
        }
        assert_true(occupied_known > 20);
        assert_true(visible_known >= 1);
        explore_local_map_t_decode_cleanup(&m);
    }
}

static void test_local_map_places(void **state)
{
    (void)state;
    run_walk();
    static telemetry_map_storage_t storage;
    int places_seen = 0;
    for (uint8_t slot = 0; slot < explorer_impl(&ex)->maps.landmark_count; ++slot) {
        explore_local_map_t filled, m;
        assert_int_equal(telemetry_fill_local_map(&ex, slot, 0, &storage, &filled), EXPLORE_OK);
        map_round_trip(&filled, &m);
        check_map_is_grid(slot, &m);
        places_seen += m.place_count;
        explore_local_map_t_decode_cleanup(&m);
    }
    assert_int_equal(places_seen, (int)places_used(&explorer_impl(&ex)->maps.places));
    assert_true(places_seen >= 2); /* the walk is long enough for places of both landmarks */
}

static void test_local_map_refuses_bad_slots(void **state)
{
    (void)state;
    run_scene(EXPLORER_MODE_EXPLORE, 0);
    static telemetry_map_storage_t storage;
    explore_local_map_t m;
    memset(&m, 0x5A, sizeof m);
    assert_int_equal(telemetry_fill_local_map(&ex, 2, 0, &storage, &m), EXPLORE_ERR_ARG);
    assert_int_equal(telemetry_fill_local_map(&ex, MAPS_NO_SLOT, 0, &storage, &m), EXPLORE_ERR_ARG);
    assert_int_equal(telemetry_fill_local_map(&ex, 0, 0, NULL, &m), EXPLORE_ERR_ARG);
    assert_int_equal(telemetry_fill_local_map(NULL, 0, 0, &storage, &m), EXPLORE_ERR_ARG);
    assert_int_equal(m.landmark_id, 0x5A5A5A5A); /* untouched */

    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    assert_int_equal(telemetry_fill_local_map(&ex, 0, 0, &storage, &m), EXPLORE_ERR_ARG);
}

/* Node n of `g` is a used place: its landmark's k-th place in pool order, same centroid. */
static const place_t *node_place(const explore_place_graph_t *g, int n)
{
    uint8_t slot = MAPS_NO_SLOT;
    assert_int_equal(maps_landmark_slot(&explorer_impl(&ex)->maps, (uint32_t)g->node_landmark_id[n], false, &slot),
                     EXPLORE_OK);
    place_handle_t h[EXPLORE_MAX_PLACES_PER_LANDMARK];
    uint32_t count = 0;
    assert_int_equal(places_list(&explorer_impl(&ex)->maps.places, slot, h, EXPLORE_MAX_PLACES_PER_LANDMARK, &count),
                     EXPLORE_OK);
    assert_true(g->node_place[n] >= 0 && (uint32_t)g->node_place[n] < count);
    const place_t *p = NULL;
    assert_int_equal(places_lookup(&explorer_impl(&ex)->maps.places, h[g->node_place[n]], &p), EXPLORE_OK);
    assert_true(fabs((double)g->node_centroid_x_m[n] - p->centroid.x_mm / 1000.0) < 1e-6);
    assert_true(fabs((double)g->node_centroid_y_m[n] - p->centroid.y_mm / 1000.0) < 1e-6);
    return p;
}

static void check_graph(const explore_place_graph_t *g)
{
    assert_int_equal(g->node_count, (int)places_used(&explorer_impl(&ex)->maps.places));
    const place_t *seen[EXPLORE_MAX_PLACES];
    for (int n = 0; n < g->node_count; ++n) {
        seen[n] = node_place(g, n);
        for (int m = 0; m < n; ++m) {
            assert_ptr_not_equal(seen[m], seen[n]); /* each place once */
        }
    }
    for (int e = 0; e < g->edge_count; ++e) {
        assert_true(g->edge_from[e] >= 0 && g->edge_from[e] < g->node_count);
        assert_true(g->edge_to[e] >= 0 && g->edge_to[e] < g->node_count);
        assert_int_not_equal(g->node_landmark_id[g->edge_from[e]],
                             g->node_landmark_id[g->edge_to[e]]); /* between landmarks */
        assert_true(g->edge_cost_m[e] > 0.0f);
        assert_true(g->edge_region_cells[e] >= 1);
    }
    assert_int_equal(g->plan_count, 0);
}

/* Add an edge to the explorer's graph as place_graph_update_pair would store it. */
static void add_edge(place_handle_t from, uint8_t from_slot, place_handle_t to, uint8_t to_slot,
                     uint32_t cost_mm, uint16_t region_cells)
{
    place_graph_t *g = &explorer_impl(&ex)->maps.graph;
    for (uint32_t e = 0; e < EXPLORE_MAX_EDGES; ++e) {
        if (!g->edge[e].used) {
            memset(&g->edge[e], 0, sizeof g->edge[e]);
            g->edge[e].from = from;
            g->edge[e].to = to;
            g->edge[e].from_landmark = from_slot;
            g->edge[e].to_landmark = to_slot;
            g->edge[e].used = 1;
            g->edge[e].region_cells = region_cells;
            g->edge[e].cost_mm = cost_mm;
            g->count++;
            return;
        }
    }
    fail_msg("edge pool full");
}

static void test_place_graph_nodes_and_edges(void **state)
{
    (void)state;
    run_walk();
    static telemetry_graph_storage_t storage;
    explore_place_graph_t filled, g;
    assert_int_equal(telemetry_fill_place_graph(&ex, 8000000, &storage, &filled), EXPLORE_OK);
    graph_round_trip(&filled, &g);
    assert_int_equal(g.utime, 8000000);
    assert_true(g.node_count >= 2);
    assert_int_equal(g.edge_count, (int)explorer_impl(&ex)->maps.graph.count); /* the core's edges, none stale */
    check_graph(&g);
    explore_place_graph_t_decode_cleanup(&g);

    /* Edges between the places of the two landmarks: a fresh one in each direction, and one
     * whose source place has been replaced since (a stale handle), which is left out. */
    place_handle_t pa[EXPLORE_MAX_PLACES_PER_LANDMARK], pb[EXPLORE_MAX_PLACES_PER_LANDMARK];
    uint32_t na = 0, nb = 0;
    assert_int_equal(places_list(&explorer_impl(&ex)->maps.places, 0, pa, EXPLORE_MAX_PLACES_PER_LANDMARK, &na),
                     EXPLORE_OK);
    assert_int_equal(places_list(&explorer_impl(&ex)->maps.places, 1, pb, EXPLORE_MAX_PLACES_PER_LANDMARK, &nb),
                     EXPLORE_OK);
    assert_true(na >= 1 && nb >= 1);
    const place_handle_t a = pa[0], b = pb[0]; /* place 0 of landmark 42, of landmark 7 */
    const uint16_t before = (uint16_t)explorer_impl(&ex)->maps.graph.count;
    add_edge(a, 0, b, 1, 1234, 5);
    add_edge(b, 1, a, 0, 2500, 7);
    place_handle_t stale = a;
    stale.generation = (uint8_t)(stale.generation + 1u);
    add_edge(stale, 0, b, 1, 999, 3);

    assert_int_equal(telemetry_fill_place_graph(&ex, 0, &storage, &filled), EXPLORE_OK);
    graph_round_trip(&filled, &g);
    assert_int_equal(g.edge_count, before + 2);
    check_graph(&g);
    int forward = 0, backward = 0;
    for (int e = before; e < g.edge_count; ++e) {
        const int32_t from_id = g.node_landmark_id[g.edge_from[e]];
        const int32_t to_id = g.node_landmark_id[g.edge_to[e]];
        if (from_id == 42 && to_id == 7) {
            forward++;
            assert_true(fabs((double)g.edge_cost_m[e] - 1.234) < 1e-6);
            assert_int_equal(g.edge_region_cells[e], 5);
            assert_int_equal(g.node_place[g.edge_from[e]], 0);
            assert_int_equal(g.node_place[g.edge_to[e]], 0);
        } else if (from_id == 7 && to_id == 42) {
            backward++;
            assert_true(fabs((double)g.edge_cost_m[e] - 2.5) < 1e-6);
            assert_int_equal(g.edge_region_cells[e], 7);
        }
    }
    assert_int_equal(forward, 1);
    assert_int_equal(backward, 1);
    explore_place_graph_t_decode_cleanup(&g);
}

static void test_place_graph_empty(void **state)
{
    (void)state;
    explorer_def_t def = explorer_default_def();
    assert_int_equal(explorer_init(&ex, &def), EXPLORE_OK);
    static telemetry_graph_storage_t storage;
    explore_place_graph_t filled;
    assert_int_equal(telemetry_fill_place_graph(&ex, 0, &storage, &filled), EXPLORE_OK);
    assert_int_equal(filled.node_count, 0);
    assert_int_equal(filled.edge_count, 0);
    assert_int_equal(filled.plan_count, 0);
    /* Encoded only: the generated C decoder of an EMPTY int8_t array calls memcpy on the NULL
     * that lcm_malloc(0) returns, which UBSan (host-asan) rejects; the firmware never decodes. */
    assert_ptr_equal(filled.node_place, storage.node_place); /* never NULL: memcpy-safe to encode */
    assert_int_equal(explore_place_graph_t_encoded_size(&filled), PLACE_GRAPH_HEADER_BYTES);
    assert_int_equal(explore_place_graph_t_encode(wire, 0, (int)sizeof wire, &filled),
                     PLACE_GRAPH_HEADER_BYTES);
    assert_int_equal(telemetry_fill_place_graph(&ex, 0, NULL, &filled), EXPLORE_ERR_ARG);
    assert_int_equal(telemetry_fill_place_graph(NULL, 0, &storage, &filled), EXPLORE_ERR_ARG);
}

static void test_mm_to_m_rounds_outward(void **state)
{
    (void)state;
    for (int32_t mm = -300000; mm <= 300000; ++mm) {
        const double lo = telemetry_mm_to_m_lo(mm), hi = telemetry_mm_to_m_hi(mm);
        const double a = (double)mm;
        /* lo·1000 <= mm <= hi·1000 exactly (fma: one rounding, sign kept) ... */
        assert_true(fma(lo, 1000.0, -a) <= 0.0);
        assert_true(fma(hi, 1000.0, -a) >= 0.0);
        /* ... and tight: the next double out is on the wrong side. */
        assert_true(fma(nextafter(lo, INFINITY), 1000.0, -a) > 0.0 || lo == hi);
        assert_true(fma(nextafter(hi, -INFINITY), 1000.0, -a) < 0.0 || lo == hi);
        if (mm % 125 == 0) {
            assert_true(lo == hi); /* mm/1000 is a dyadic rational then: exact */
        }
    }
    assert_true(telemetry_mm_to_m_lo(1000) == 1.0 && telemetry_mm_to_m_hi(-2500) == -2.5);
    assert_true(isinf(telemetry_mm_to_m_lo(-INTERVAL_INF)) && telemetry_mm_to_m_lo(-INTERVAL_INF) < 0);
    assert_true(isinf(telemetry_mm_to_m_hi(INTERVAL_INF)) && telemetry_mm_to_m_hi(INTERVAL_INF) > 0);
    assert_true(isfinite(telemetry_mm_to_m_lo(INTERVAL_INF - 1)));
}

static void test_bam_to_rad_rounds_outward(void **state)
{
    (void)state;
    /* A reference π far more precise than a double (x87 or binary128 long double); the scale
     * (π_lo is 1.2e-16 below π) leaves a margin of about 4e-17 relative, far above the
     * reference's own error. */
    const long double pi_l = 3.14159265358979323846264338327950288L;
    for (int32_t bam = -32768; bam <= 65536; ++bam) {
        const double lo = telemetry_bam_to_rad_lo(bam), hi = telemetry_bam_to_rad_hi(bam);
        const long double exact = (long double)bam * pi_l / 32768.0L;
        assert_true((long double)lo <= exact);
        assert_true((long double)hi >= exact);
        if (bam == 0) {
            assert_true(lo == 0.0 && hi == 0.0);
        } else {
            assert_true(lo < hi);
            assert_true(hi - lo <= 4.0 * DBL_EPSILON * fabs(hi)); /* a few ulp */
        }
    }
    assert_true(telemetry_bam_to_rad_hi(32768) >= PI && telemetry_bam_to_rad_lo(-32768) <= -PI);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_two_landmarks),
        cmocka_unit_test(test_status_search_target_unseen),
        cmocka_unit_test(test_status_counts_every_full_pool),
        cmocka_unit_test(test_status_fresh_explorer_has_no_travel),
        cmocka_unit_test(test_status_travel_is_the_explorers),
        cmocka_unit_test(test_status_planned_travel),
        cmocka_unit_test(test_relations_hold_the_truth),
        cmocka_unit_test(test_relations_empty_map),
        cmocka_unit_test(test_local_map_is_the_grid),
        cmocka_unit_test(test_local_map_places),
        cmocka_unit_test(test_local_map_refuses_bad_slots),
        cmocka_unit_test(test_place_graph_nodes_and_edges),
        cmocka_unit_test(test_place_graph_empty),
        cmocka_unit_test(test_mm_to_m_rounds_outward),
        cmocka_unit_test(test_bam_to_rad_rounds_outward),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
