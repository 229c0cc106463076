/*
 * test_nav.c — nav.c: the range-ring queries, the motion primitives and the pose tracks
 * (odometry growth and dropping, sightings intersected, the point estimate).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "nav.h"
#include "trig.h"
#include "explorer_script.h"

/* the explorer's default odometry bounds (set in main from explorer_default_def) */
static explorer_odometry_bounds_t odom_default;

/* an interval end within one unit of outward rounding of the exact value */
#define assert_lo(got, want) assert_true((got) <= (want) && (got) >= (want) - 1)
#define assert_hi(got, want) assert_true((got) >= (want) && (got) <= (want) + 1)

static const nav_def_t nav = {350, 350};

static ipose_t box(int32_t x, int32_t y, int32_t th, uint32_t r_mm, uint32_t r_bam)
{
    return ipose_make(interval_around(x, r_mm), interval_around(y, r_mm), interval_angle_around(th, r_bam));
}

static void test_min_range_and_range_toward(void **state)
{
    (void)state;
    sensor_frame_t f = script_frame(1, 3000);
    f.range_mm[0] = 900;   /* ahead */
    f.range_mm[4] = 800;   /* left, 90° */
    f.range_mm[12] = 700;  /* right, -90° */
    f.range_mm[8] = 600;   /* behind, 180° = -180° */
    assert_int_equal(nav_min_range(&f, -SCRIPT_DEG(30), SCRIPT_DEG(30)), 900);
    assert_int_equal(nav_min_range(&f, 0, SCRIPT_DEG(100)), 800);
    assert_int_equal(nav_min_range(&f, -SCRIPT_DEG(100), 0), 700);
    assert_int_equal(nav_min_range(&f, -SCRIPT_DEG(180), -SCRIPT_DEG(170)), 600); /* 180° wraps to -180° */
    assert_int_equal(nav_min_range(&f, SCRIPT_DEG(10), SCRIPT_DEG(20)), 4000);    /* no beam: range_max */
    assert_int_equal(nav_range_toward(&f, 0), 900);
    assert_int_equal(nav_range_toward(&f, SCRIPT_DEG(85)), 800);   /* nearest beam */
    assert_int_equal(nav_range_toward(&f, -SCRIPT_DEG(95)), 700);
    assert_int_equal(nav_range_toward(&f, SCRIPT_DEG(270)), 700);  /* any turn */
    assert_int_equal(nav_range_toward(&f, SCRIPT_DEG(11)), 900);   /* nearer beam 0 than beam 1 (22.5°) */
    assert_int_equal(nav_range_toward(&f, SCRIPT_DEG(12)), 3000);
    f.range_count = 0;
    assert_int_equal(nav_range_toward(&f, 0), 4000);
    assert_int_equal(nav_min_range(&f, -32768, 32767), 4000);
}

static void test_blocked_ahead(void **state)
{
    (void)state;
    sensor_frame_t f = script_frame(1, 3000);
    assert_false(nav_blocked_ahead(&f, 500));
    f.range_mm[1] = 499; /* 22.5°: inside ±30° */
    assert_true(nav_blocked_ahead(&f, 500));
    assert_false(nav_blocked_ahead(&f, 499));
    f = script_frame(1, 3000);
    f.range_mm[2] = 100; /* 45°: outside */
    assert_false(nav_blocked_ahead(&f, 500));
    f.bumper = true;
    assert_true(nav_blocked_ahead(&f, 0));
}

static void test_go_to_and_go_toward(void **state)
{
    (void)state;
    nav_cmd_t c = nav_go_to(&nav, 2000, 0);
    assert_int_equal(c.v_mm_s, 350);
    assert_int_equal(c.omega_bam_s, 0);
    c = nav_go_to(&nav, 500, 0); /* near: half speed */
    assert_int_equal(c.v_mm_s, 175);
    c = nav_go_to(&nav, 2000, 2000); /* 45° left: a third, turning left */
    assert_int_equal(c.v_mm_s, 116);
    assert_true(c.omega_bam_s > 0);
    c = nav_go_to(&nav, 0, -2000); /* 90° right: turn on the spot, capped at 1 rad/s */
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, -NAV_BAM_PER_RAD);
    c = nav_go_to(&nav, 2000, 350); /* ~10°: full speed, turn 2 rad/s per rad */
    assert_int_equal(c.v_mm_s, 350);
    assert_true(c.omega_bam_s > 3000 && c.omega_bam_s < 4000);
    nav_cmd_t a = nav_go_toward(&nav, 2000, SCRIPT_DEG(45));
    nav_cmd_t b = nav_go_to(&nav, 1414, 1414);
    assert_int_equal(a.v_mm_s, b.v_mm_s);
    assert_true(a.omega_bam_s - b.omega_bam_s <= 4 && b.omega_bam_s - a.omega_bam_s <= 4);
    a = nav_go_toward(&nav, 3000, SCRIPT_DEG(180));
    assert_int_equal(a.v_mm_s, 0);
}

/* A straight wall on the robot's right, `dist_mm` from its centre, the heading turned
 * `tilt_bam` into it (> 0: towards it): every beam that meets it reads its range. */
static void wall_on_right(sensor_frame_t *f, int32_t dist_mm, int32_t tilt_bam)
{
    for (uint32_t k = 0; k < f->range_count; ++k) {
        const int32_t a = (int32_t)((k * 65536u) / f->range_count);
        const int32_t c = trig_cos(a + SCRIPT_DEG(90) - tilt_bam);
        if (c > 0 && (int64_t)dist_mm * 32768 / c < f->range_max_mm) {
            f->range_mm[k] = (uint16_t)((int64_t)dist_mm * 32768 / c);
        }
    }
}

/* The ring of `f` mirrored about the heading: beam k read as beam -k. */
static sensor_frame_t mirrored(const sensor_frame_t *f)
{
    sensor_frame_t m = *f;
    for (uint32_t k = 0; k < f->range_count; ++k) {
        m.range_mm[k] = f->range_mm[(f->range_count - k) % f->range_count];
    }
    return m;
}

static void test_follow_left_is_the_mirror_of_follow_right(void **state)
{
    (void)state;
    /* a wall ahead: turn right on the spot */
    sensor_frame_t f = script_frame(1, 3000);
    script_wall(&f, -SCRIPT_DEG(25), SCRIPT_DEG(25), 450);
    nav_cmd_t c = nav_follow_left(&nav, &f);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, -NAV_BAM_PER_RAD);
    /* nothing on the left: curve left round the corner */
    f = script_frame(1, 3000);
    c = nav_follow_left(&nav, &f);
    assert_int_equal(c.v_mm_s, 210);
    assert_int_equal(c.omega_bam_s, NAV_BAM_PER_RAD * 9 / 10);
    /* a wall on the left (the right one mirrored) at the follow distance: straight on; too far
     * from it: turn left towards it */
    f = script_frame(1, 3000);
    wall_on_right(&f, 350, 0);
    sensor_frame_t m = mirrored(&f);
    c = nav_follow_left(&nav, &m);
    assert_int_equal(c.v_mm_s, 280);
    assert_true(c.omega_bam_s >= -100 && c.omega_bam_s <= 100);
    f = script_frame(1, 3000);
    wall_on_right(&f, 500, SCRIPT_DEG(10));
    m = mirrored(&f);
    c = nav_follow_left(&nav, &m);
    assert_true(c.omega_bam_s > NAV_BAM_PER_RAD / 4);
    /* on every one of these rings, left is right mirrored: the same speed, the turn reversed */
    const int32_t tilts[] = {-SCRIPT_DEG(30), 0, SCRIPT_DEG(20), SCRIPT_DEG(45)};
    for (size_t i = 0; i < sizeof tilts / sizeof tilts[0]; ++i) {
        for (int32_t d = 200; d <= 800; d += 150) {
            f = script_frame(1, 3000);
            wall_on_right(&f, d, tilts[i]);
            m = mirrored(&f);
            const nav_cmd_t r = nav_follow_right(&nav, &f);
            const nav_cmd_t l = nav_follow_left(&nav, &m);
            assert_int_equal(l.v_mm_s, r.v_mm_s);
            assert_int_equal(l.omega_bam_s, -r.omega_bam_s);
        }
    }
    /* the nearest return ahead */
    f = script_frame(1, 3000);
    script_wall(&f, SCRIPT_DEG(30), SCRIPT_DEG(50), 400);
    const int32_t a = nav_nearest_front_bearing(&f);
    assert_true(a >= SCRIPT_DEG(30) && a <= SCRIPT_DEG(50));
    m = mirrored(&f);
    const int32_t am = nav_nearest_front_bearing(&m);
    assert_true(am >= -SCRIPT_DEG(50) && am <= -SCRIPT_DEG(30));
    f = script_frame(1, 3000);
    assert_int_equal(nav_nearest_front_bearing(&f), 0); /* nothing near: every beam reads the max */
}

static void test_estimate_dead_reckoning_has_no_drift_of_its_own(void **state)
{
    (void)state;
    /* 4000 frames (400 s) of varied increments, out of sight: the point estimate against the
     * same composition kept exactly (Q15). Rounded down to the mm at each increment, it lost
     * half a mm along both axes on average: over 2 m off along each (the next room). */
    nav_track_t t;
    memset(&t, 0, sizeof t);
    const ipose_t start = ipose_make(interval_point(1000), interval_point(-500), interval_point(3000));
    nav_track_set_estimate(&t, &start);
    int64_t xq = (int64_t)1000 * 32768 + 16384, yq = (int64_t)-500 * 32768 + 16384;
    int32_t th = 3000;
    uint32_t r = 12345u;
    for (uint32_t k = 0; k < 4000u; ++k) {
        r = r * 1103515245u + 12345u;
        nav_odometry_t o;
        memset(&o, 0, sizeof o);
        o.dx_mm = 20 + (int32_t)((r >> 16) % 21u);       /* 20..40 mm */
        o.dy_mm = (int32_t)((r >> 8) % 5u) - 2;          /* -2..2 mm */
        o.dtheta_bam = (int32_t)((r >> 4) % 301u) - 150; /* about ±0.8° */
        const int64_t c = trig_cos(th), sn = trig_sin(th);
        xq += c * o.dx_mm - sn * o.dy_mm;
        yq += sn * o.dx_mm + c * o.dy_mm;
        th = trig_wrap_bam(th + o.dtheta_bam);
        nav_track_odometry_by(&t, &o);
    }
    assert_true(t.est.valid);
    assert_int_equal(t.est.theta_bam, th);
    /* the estimate is the exact composition, to the mm, and it went far (over 100 m) */
    assert_int_equal((int64_t)t.est.x_mm * 32768 + t.est.x_frac, xq);
    assert_int_equal((int64_t)t.est.y_mm * 32768 + t.est.y_frac, yq);
    assert_true(xq / 32768 - 1000 > 50000 || xq / 32768 - 1000 < -50000 || yq / 32768 + 500 > 50000 ||
                yq / 32768 + 500 < -50000);
}

static void test_follow_right(void **state)
{
    (void)state;
    sensor_frame_t f = script_frame(1, 3000);
    f.bumper = true;
    nav_cmd_t c = nav_follow_right(&nav, &f);
    assert_int_equal(c.v_mm_s, -100); /* back off */
    assert_true(c.omega_bam_s > 0);
    /* a wall ahead within follow + 150: turn left on the spot */
    f = script_frame(1, 3000);
    script_wall(&f, -SCRIPT_DEG(25), SCRIPT_DEG(25), 450);
    c = nav_follow_right(&nav, &f);
    assert_int_equal(c.v_mm_s, 0);
    assert_int_equal(c.omega_bam_s, NAV_BAM_PER_RAD);
    /* closing in on the front right: veer left, slower */
    f = script_frame(1, 3000);
    script_wall(&f, -SCRIPT_DEG(70), -SCRIPT_DEG(25), 250);
    c = nav_follow_right(&nav, &f);
    assert_true(c.v_mm_s > 0 && c.v_mm_s < 280);
    assert_true(c.omega_bam_s >= NAV_BAM_PER_RAD / 2);
    /* nothing on the right: curve right round the corner */
    f = script_frame(1, 3000);
    c = nav_follow_right(&nav, &f);
    assert_int_equal(c.v_mm_s, 210);
    assert_int_equal(c.omega_bam_s, -(NAV_BAM_PER_RAD * 9 / 10));
    /* only a far return on the right (beyond twice the follow distance): lost, the same curve */
    script_wall(&f, -SCRIPT_DEG(115), -SCRIPT_DEG(65), 800);
    c = nav_follow_right(&nav, &f);
    assert_int_equal(c.omega_bam_s, -(NAV_BAM_PER_RAD * 9 / 10));
    /* a straight wall on the right at the follow distance: straight on at follow speed */
    f = script_frame(1, 3000);
    wall_on_right(&f, 350, 0);
    c = nav_follow_right(&nav, &f);
    assert_int_equal(c.v_mm_s, 280);
    assert_true(c.omega_bam_s >= -100 && c.omega_bam_s <= 100);
    /* too far from it: turn right towards it; too near: turn left */
    f = script_frame(1, 3000);
    wall_on_right(&f, 500, 0);
    c = nav_follow_right(&nav, &f);
    assert_true(c.omega_bam_s < -NAV_BAM_PER_RAD / 4);
    f = script_frame(1, 3000);
    wall_on_right(&f, 280, 0);
    c = nav_follow_right(&nav, &f);
    assert_true(c.omega_bam_s > NAV_BAM_PER_RAD / 4);
    /* at the right distance but heading into it, or away from it: turn back parallel (the
     * heading is read between the beams, from the line through two neighbouring hits) */
    f = script_frame(1, 3000);
    wall_on_right(&f, 350, SCRIPT_DEG(10));
    c = nav_follow_right(&nav, &f);
    assert_true(c.omega_bam_s > NAV_BAM_PER_RAD / 4);
    f = script_frame(1, 3000);
    wall_on_right(&f, 350, -SCRIPT_DEG(10));
    c = nav_follow_right(&nav, &f);
    assert_true(c.omega_bam_s < -NAV_BAM_PER_RAD / 4);
    /* a doorway 0.9 m wide: 100 mm past the end of the slab followed on the right (its face
     * 350 mm away, seen only behind), the far slab's end across the gap ahead on the right.
     * The gap is not bridged: the robot turns right round the end, into the doorway. */
    f = script_frame(1, 3000);
    f.range_mm[9] = 915;   /* -157.5°: the slab followed */
    f.range_mm[10] = 495;  /* -135° */
    f.range_mm[11] = 379;  /* -112.5° */
    f.range_mm[15] = 920;  /* -22.5°: the far slab's end */
    c = nav_follow_right(&nav, &f);
    assert_true(c.v_mm_s > 0);
    assert_true(c.omega_bam_s <= -NAV_BAM_PER_RAD / 2);
    /* in the doorway, going round the end at the follow distance (the end abeam, 350 mm; the
     * far slab 550 mm away on the left, unseen by the follower): on at follow speed, not
     * turning away from the end */
    f = script_frame(1, 3000);
    f.range_mm[12] = 350;  /* -90°: the slab's end */
    f.range_mm[11] = 400;  /* -112.5°: its face behind */
    f.range_mm[4] = 550;   /* 90°: the far slab */
    f.range_mm[3] = 600;   /* 67.5° */
    c = nav_follow_right(&nav, &f);
    assert_int_equal(c.v_mm_s, 280);
    assert_true(c.omega_bam_s <= 0);
}

static void test_track_odometry_grows_and_drops(void **state)
{
    (void)state;
    nav_track_t t;
    memset(&t, 0, sizeof t);
    nav_track_odometry(&t, &odom_default, 100, 0, 0); /* not valid: untouched */
    assert_int_equal(t.valid, 0);
    assert_int_equal(interval_width(t.pose.x), 0);
    const ipose_t meas = box(1000, 0, 0, 10, 50);
    nav_track_sighting(&t, &meas, 7);
    assert_int_equal(t.valid, 1);
    assert_int_equal(t.seen_frame, 7);
    const uint32_t w0 = interval_width(t.pose.x);
    /* 100 mm forward: moved, and wider by at least 2 × (3 % + 5 mm) */
    nav_track_odometry(&t, &odom_default, 100, 0, 0);
    assert_true(interval_mid(t.pose.x) >= 1095 && interval_mid(t.pose.x) <= 1105);
    assert_true(interval_width(t.pose.x) >= w0 + 16u);
    const uint32_t w1 = interval_width(t.pose.x), th1 = interval_width(t.pose.theta);
    nav_track_odometry(&t, &odom_default, 0, 0, SCRIPT_DEG(90)); /* a turn widens the heading */
    assert_true(interval_width(t.pose.theta) > th1);
    assert_true(interval_width(t.pose.x) >= w1);
    /* bounds keep growing until the box is too wide to act on: dropped */
    int steps = 0;
    while (t.valid && steps < 1000) {
        nav_track_odometry(&t, &odom_default, 1000, 0, 0);
        ++steps;
    }
    assert_int_equal(t.valid, 0);
    assert_true(steps > 3);
    assert_true(interval_width(t.pose.x) > NAV_TRACK_MAX_WIDTH_MM || interval_width(t.pose.y) > NAV_TRACK_MAX_WIDTH_MM ||
                interval_angle_is_full(t.pose.theta));
}

/* The default bounds, written out: 3 % of the translation + 5 mm; 3 % of the rotation
 * + 0.1 BAM per mm travelled + 20 BAM (each term rounded down). */
static void test_track_odometry_default_bounds_exact(void **state)
{
    (void)state;
    nav_track_t t;
    memset(&t, 0, sizeof t);
    const ipose_t meas = box(1000, 0, 0, 0, 0);
    nav_track_sighting(&t, &meas, 1);
    /* 1234 mm forward, 1000 BAM left: e_t = 37 + 5 = 42 mm, e_r = 30 + 123 + 20 = 173 BAM */
    nav_track_odometry(&t, &odom_default, 1234, 0, 1000);
    assert_lo(t.pose.x.lo, 1000 + 1234 - 42);
    assert_hi(t.pose.x.hi, 1000 + 1234 + 42);
    assert_lo(t.pose.y.lo, -42);
    assert_hi(t.pose.y.hi, 42);
    assert_lo(t.pose.theta.lo, 1000 - 173);
    assert_hi(t.pose.theta.hi, 1000 + 173);
}

/* Custom bounds: the same formula with other coefficients, and wider bounds grow the box
 * faster, so it is dropped after fewer steps. */
static void test_track_odometry_custom_bounds(void **state)
{
    (void)state;
    explorer_odometry_bounds_t wide = odom_default;
    wide.trans_permille = 100;  /* 10 % */
    wide.trans_mm = 8;
    wide.rot_permille = 50;
    wide.rot_bam_per_m = 400;
    wide.rot_bam = 30;
    nav_track_t t;
    memset(&t, 0, sizeof t);
    const ipose_t meas = box(1000, 0, 0, 0, 0);
    nav_track_sighting(&t, &meas, 1);
    /* e_t = 123 + 8 = 131 mm; e_r = 50 + 493 + 30 = 573 BAM */
    nav_track_odometry(&t, &wide, 1234, 0, 1000);
    assert_lo(t.pose.x.lo, 1000 + 1234 - 131);
    assert_hi(t.pose.x.hi, 1000 + 1234 + 131);
    assert_hi(t.pose.y.hi, 131);
    assert_lo(t.pose.theta.lo, 1000 - 573);
    assert_hi(t.pose.theta.hi, 1000 + 573);

    int steps[2];
    const explorer_odometry_bounds_t *bounds[2] = {&odom_default, &wide};
    for (int k = 0; k < 2; ++k) {
        memset(&t, 0, sizeof t);
        nav_track_sighting(&t, &meas, 1);
        steps[k] = 0;
        while (t.valid && steps[k] < 1000) {
            nav_track_odometry(&t, bounds[k], 500, 0, 100);
            ++steps[k];
        }
        assert_int_equal(t.valid, 0);
    }
    assert_true(steps[1] < steps[0]);
    /* zero proportional terms: only the constants remain */
    explorer_odometry_bounds_t flat = odom_default;
    flat.trans_permille = 0;
    flat.rot_permille = 0;
    flat.rot_bam_per_m = 0;
    memset(&t, 0, sizeof t);
    nav_track_sighting(&t, &meas, 1);
    nav_track_odometry(&t, &flat, 1234, 0, 1000);
    assert_true(interval_width(t.pose.y) >= 2 * 5 && interval_width(t.pose.y) <= 2 * 5 + 2);
    assert_true(interval_width(t.pose.theta) >= 2 * 20 && interval_width(t.pose.theta) <= 2 * 20 + 2);
}

static void test_track_sighting_intersects(void **state)
{
    (void)state;
    nav_track_t t;
    memset(&t, 0, sizeof t);
    const ipose_t wide = box(1000, 0, 0, 200, 500);
    nav_track_sighting(&t, &wide, 1);
    const ipose_t narrow = box(1100, 50, 100, 150, 300);
    nav_track_sighting(&t, &narrow, 2);
    /* the intersection: x in [950, 1200] ∩ ... = [950, 1200]; y [-100, 200] ∩ [-200, 200] */
    assert_int_equal(t.pose.x.lo, 950);
    assert_int_equal(t.pose.x.hi, 1200);
    assert_int_equal(t.pose.y.lo, -100);
    assert_int_equal(t.pose.y.hi, 200);
    assert_int_equal(t.seen_frame, 2);
    /* disjoint: the new sighting alone */
    const ipose_t far = box(3000, 0, 0, 10, 50);
    nav_track_sighting(&t, &far, 3);
    assert_int_equal(t.pose.x.lo, 2990);
    assert_int_equal(t.pose.x.hi, 3010);
    assert_int_equal(t.valid, 1);
}

static void test_track_landmark_and_estimate(void **state)
{
    (void)state;
    nav_track_t t;
    memset(&t, 0, sizeof t);
    int32_t d = -1, b = -1, dx = -1, dy = -1;
    assert_false(nav_track_estimate_landmark(&t, &d, &b));
    assert_false(nav_track_estimate_to_robot(&t, 0, 0, &dx, &dy));
    assert_int_equal(d, -1);
    assert_int_equal(dx, -1);
    /* the robot at (3000, 0) facing the landmark: 3 m dead ahead */
    const ipose_t meas = box(3000, 0, SCRIPT_DEG(180), 10, 50);
    nav_track_sighting(&t, &meas, 1);
    nav_track_landmark(&t, &d, &b);
    assert_int_equal(d, 3000);
    assert_true(b >= -2 && b <= 2);
    assert_true(nav_track_estimate_landmark(&t, &d, &b));
    assert_int_equal(d, 3000);
    assert_true(b >= -2 && b <= 2);
    /* at (0, 2000) facing +x: the landmark is to the right */
    const ipose_t side = box(0, 2000, 0, 10, 50);
    nav_track_sighting(&t, &side, 2);
    nav_track_landmark(&t, &d, &b);
    assert_int_equal(d, 2000);
    assert_true(b >= -SCRIPT_DEG(90) - 3 && b <= -SCRIPT_DEG(90) + 3);
    /* the landmark frame's point (0, 1000) seen from the robot: 1 m to its right */
    assert_true(nav_track_estimate_to_robot(&t, 0, 1000, &dx, &dy));
    assert_true(dx >= -2 && dx <= 2);
    assert_true(dy >= -1002 && dy <= -998);
    /* the estimate survives a dropped box, carried without bounds */
    for (int k = 0; k < 50 && t.valid; ++k) {
        nav_track_odometry(&t, &odom_default, 1000, 0, 0);
    }
    assert_int_equal(t.valid, 0);
    assert_true(nav_track_estimate_landmark(&t, &d, &b));
    assert_true(d > 2000);
    /* set_estimate: the middle of any box, the box itself untouched */
    const ipose_t carried = box(-500, 400, 0, 5000, 20000);
    nav_track_set_estimate(&t, &carried);
    assert_int_equal(t.est.x_mm, -500);
    assert_int_equal(t.est.y_mm, 400);
    assert_int_equal(t.valid, 0);
}

int main(void)
{
    odom_default = explorer_default_def().odom;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_min_range_and_range_toward),
        cmocka_unit_test(test_blocked_ahead),
        cmocka_unit_test(test_go_to_and_go_toward),
        cmocka_unit_test(test_estimate_dead_reckoning_has_no_drift_of_its_own),
        cmocka_unit_test(test_follow_right),
        cmocka_unit_test(test_follow_left_is_the_mirror_of_follow_right),
        cmocka_unit_test(test_track_odometry_grows_and_drops),
        cmocka_unit_test(test_track_odometry_default_bounds_exact),
        cmocka_unit_test(test_track_odometry_custom_bounds),
        cmocka_unit_test(test_track_sighting_intersects),
        cmocka_unit_test(test_track_landmark_and_estimate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
