// test_sensors.cpp — the simulator's physics and sensors (hostsim/src/sim.cpp) on hand-built
// worlds (paper §2 and §5): vision recognition (transparent obstacles do not occlude,
// opaque ones and the landmark's own obstacle do, the half-angle and range limits), the range
// ring (nearest surface, transparent obstacles echo, nothing → range_max), bumper and contact
// count, walls that hold, odometry, every noise draw inside its bound (and using it), and
// determinism of whole frames.
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
// cmocka 1.1 declares its functions without extern "C" guards.
extern "C" {
#include <cmocka.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <box2d/box2d.h>

#include "rng.hpp"
#include "sim.hpp"
#include "world.hpp"

using namespace hostsim;

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
    double r = std::remainder(a, 2.0 * kPi);
    return r <= -kPi ? r + 2.0 * kPi : r;
}

#define ASSERT_NEAR(a, b, tol)                                                                    \
    do {                                                                                          \
        const double a_ = (a), b_ = (b), t_ = (tol);                                              \
        if (!(std::fabs(a_ - b_) <= t_)) {                                                        \
            fail_msg("%s = %.12g, expected %s = %.12g (tolerance %g)", #a, a_, #b, b_, t_);       \
        }                                                                                         \
    } while (0)

NoiseSpec zero_noise() {
    NoiseSpec n;
    n.k_r_per_m = 0.0;
    n.k_a_rad_per_m = 0.0;
    n.range_noise_m = 0.0;
    n.odom_trans_frac = 0.0;
    n.odom_rot_frac = 0.0;
    n.odom_rot_per_m_rad = 0.0;
    n.control_v_frac = 0.0;
    n.control_omega_frac = 0.0;
    return n;
}

Obstacle box(const std::string &id, ObstacleKind kind, double x0, double y0, double x1, double y1) {
    Obstacle o;
    o.id = id;
    o.kind = kind;
    o.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return o;
}

Obstacle room(double x0, double y0, double x1, double y1) {
    Obstacle o = box("walls", ObstacleKind::Opaque, x0, y0, x1, y1);
    o.encloses_start = true;
    return o;
}

Obstacle disc(const std::string &id, ObstacleKind kind, double cx, double cy, double r) {
    Obstacle o;
    o.id = id;
    o.kind = kind;
    o.is_circle = true;
    o.center = {cx, cy};
    o.radius_m = r;
    return o;
}

Landmark landmark(int id, const std::string &obstacle, double x, double y, double facing_rad) {
    Landmark l;
    l.id = id;
    l.obstacle = obstacle;
    l.position = {x, y};
    l.facing_rad = facing_rad;
    return l;
}

/// A 20 m × 20 m room around the origin, robot at (x, y, theta), no noise.
World base_world(double x = 0.0, double y = 0.0, double theta = 0.0) {
    World w;
    w.name = "test";
    w.robot.start = {x, y};
    w.robot.start_theta_rad = theta;
    w.obstacles.push_back(room(-10, -10, 10, 10));
    w.noise = zero_noise();
    return w;
}

bool sees(const World &w, int id) {
    Simulator sim(w, 1);
    const std::vector<int> vis = sim.visible_landmarks();
    const explore::sensor_frame_t f = sim.sense(0);
    bool in_frame = false;
    for (int i = 0; i < f.obs_count; ++i) {
        in_frame = in_frame || f.obs[i].id == id;
    }
    const bool in_truth = std::find(vis.begin(), vis.end(), id) != vis.end();
    if (in_frame != in_truth) {
        fail_msg("landmark %d: frame says %d, truth says %d", id, in_frame, in_truth);
    }
    return in_frame;
}

// --- vision ----------------------------------------------------------------------------------

/// An opaque box with landmark 1 on its face at x = 4, facing the robot at the origin.
World vision_world() {
    World w = base_world();
    w.obstacles.push_back(box("target", ObstacleKind::Opaque, 4, -0.5, 5, 0.5));
    w.landmarks.push_back(landmark(1, "target", 4, 0, kPi));
    return w;
}

void test_vision_basic(void **state) {
    (void)state;
    const World w = vision_world();
    Simulator sim(w, 1);
    const explore::sensor_frame_t f = sim.sense(7);
    assert_int_equal(f.seq, 7);
    assert_int_equal(f.obs_count, 1);
    assert_int_equal(f.obs[0].id, 1);
    ASSERT_NEAR(f.obs[0].range_m, 4.0, 1e-6);
    // The robot is straight in front of the landmark, facing it: bearing 0, heading π.
    ASSERT_NEAR(f.obs[0].bearing_rad, 0.0, 1e-6);
    ASSERT_NEAR(std::fabs(f.obs[0].heading_rad), kPi, 1e-6);
    assert_true(f.obs[0].heading_rad > -kPi);  // wrapped into (-π, π]
    const explore::truth_t t = sim.truth(7);
    assert_int_equal(t.visible_count, 1);
    assert_int_equal(t.visible_ids[0], 1);
    assert_int_equal(sim.seen_landmarks().size(), 1);
}

void test_transparent_does_not_occlude(void **state) {
    (void)state;
    World w = vision_world();
    w.obstacles.push_back(box("desk", ObstacleKind::Transparent, 1.5, -0.5, 2.5, 0.5));
    assert_true(sees(w, 1));
}

void test_opaque_occludes(void **state) {
    (void)state;
    World w = vision_world();
    w.obstacles.push_back(box("shelf", ObstacleKind::Opaque, 1.5, -0.5, 2.5, 0.5));
    assert_false(sees(w, 1));
    // A circle too.
    World c = vision_world();
    c.obstacles.push_back(disc("pillar", ObstacleKind::Opaque, 2.0, 0.05, 0.3));
    assert_false(sees(c, 1));
    Simulator sim(c, 1);
    assert_int_equal(sim.sense(0).obs_count, 0);
    assert_int_equal(sim.seen_landmarks().size(), 0);
}

void test_own_obstacle_occludes_from_behind(void **state) {
    (void)state;
    // Viewable from all round (half-angle π), so only occlusion can hide it.
    for (int shape = 0; shape < 2; ++shape) {
        World w = base_world();
        w.sensors.vision_half_angle_rad = kPi;
        if (shape == 0) {
            w.obstacles.push_back(box("target", ObstacleKind::Opaque, 4, -0.5, 5, 0.5));
        } else {
            w.obstacles.push_back(disc("target", ObstacleKind::Opaque, 4.5, 0, 0.5));
        }
        w.landmarks.push_back(landmark(1, "target", 4, 0, kPi));
        assert_true(sees(w, 1));  // in front
        World behind = w;
        behind.robot.start = {7.0, 0.0};
        assert_false(sees(behind, 1));  // its own obstacle is in the way
        World beside = w;
        beside.robot.start = {3.5, 2.0};  // off to the side, still in front of its face
        assert_true(sees(beside, 1));
        // The same landmark on a transparent obstacle is seen through it.
        World glass = behind;
        glass.obstacles[1].kind = ObstacleKind::Transparent;
        assert_true(sees(glass, 1));
        // The loader lets a landmark sit up to 2 cm off its contour, inside or outside: the
        // same answers (its position inside its own obstacle does not hide it).
        for (double off : {-0.019, 0.019}) {
            World shifted = w;
            shifted.landmarks[0].position.x = 4.0 + off;  // off > 0: inside the obstacle
            assert_true(sees(shifted, 1));
            World shifted_beside = shifted;
            shifted_beside.robot.start = {3.5, 2.0};
            assert_true(sees(shifted_beside, 1));
            World shifted_behind = shifted;
            shifted_behind.robot.start = {7.0, 0.0};
            assert_false(sees(shifted_behind, 1));
        }
    }
}

/// Landmark 1 at the origin on the face of a box, facing +x; robot at range r, bearing b.
World angle_world(double r, double bearing, double half_angle) {
    World w = base_world(r * std::cos(bearing), r * std::sin(bearing), 0.0);
    w.sensors.vision_half_angle_rad = half_angle;
    w.obstacles.push_back(box("target", ObstacleKind::Opaque, -1, -0.5, 0, 0.5));
    w.landmarks.push_back(landmark(1, "target", 0, 0, 0.0));
    return w;
}

void test_half_angle_limit(void **state) {
    (void)state;
    const double half = 60.0 * kPi / 180.0;
    assert_true(sees(angle_world(3.0, half - 0.01, half), 1));
    assert_false(sees(angle_world(3.0, half + 0.01, half), 1));
    assert_true(sees(angle_world(3.0, -(half - 0.01), half), 1));
    assert_false(sees(angle_world(3.0, -(half + 0.01), half), 1));
    // The bearing reported is the robot's direction in the landmark frame.
    Simulator sim(angle_world(3.0, half - 0.01, half), 1);
    const explore::sensor_frame_t f = sim.sense(0);
    ASSERT_NEAR(f.obs[0].bearing_rad, half - 0.01, 1e-6);
    ASSERT_NEAR(f.obs[0].heading_rad, 0.0, 1e-6);
}

void test_vision_range_limit(void **state) {
    (void)state;
    World in = angle_world(5.99, 0.0, kPi / 2);
    in.sensors.vision_range_m = 6.0;
    World out = angle_world(6.01, 0.0, kPi / 2);
    out.sensors.vision_range_m = 6.0;
    assert_true(sees(in, 1));
    assert_false(sees(out, 1));
}

void test_at_most_16_nearest_first(void **state) {
    (void)state;
    World w = base_world();
    w.sensors.vision_half_angle_rad = kPi;
    // 20 landmarks on pillars around the robot at ranges 1.0, 1.2, ... (ids in reverse order).
    for (int i = 0; i < 20; ++i) {
        const double a = 2.0 * kPi * i / 20.0;
        const double r = 1.0 + 0.2 * i;
        const std::string id = "p" + std::to_string(i);
        w.obstacles.push_back(disc(id, ObstacleKind::Opaque, (r + 0.05) * std::cos(a), (r + 0.05) * std::sin(a), 0.05));
        w.landmarks.push_back(landmark(100 - i, id, r * std::cos(a), r * std::sin(a), a + kPi));
    }
    Simulator sim(w, 1);
    const explore::sensor_frame_t f = sim.sense(0);
    assert_int_equal(f.obs_count, 16);
    for (int i = 0; i < 16; ++i) {
        assert_int_equal(f.obs[i].id, 100 - i);
        ASSERT_NEAR(f.obs[i].range_m, 1.0 + 0.2 * i, 1e-5);
    }
    assert_int_equal(sim.truth(0).visible_count, 20);
    const std::vector<int> &seen = sim.seen_landmarks();
    assert_int_equal(seen.size(), 16);
    assert_true(std::is_sorted(seen.begin(), seen.end()));
    assert_int_equal(seen.front(), 85);
}

// --- range ring ------------------------------------------------------------------------------

void test_range_ring_nearest_surface(void **state) {
    (void)state;
    World w;
    w.robot.start = {0, 0};
    w.noise = zero_noise();
    w.sensors.range_count = 16;
    w.sensors.range_max_m = 3.0;
    w.obstacles.push_back(room(-10, -2.5, 10, 10));
    // Ahead: the farther wall is created first, the nearer one must still win.
    w.obstacles.push_back(box("far", ObstacleKind::Opaque, 2.0, -1.0, 2.5, 1.0));
    w.obstacles.push_back(box("near", ObstacleKind::Opaque, 1.0, -0.3, 1.2, 0.3));
    // To the left, a transparent desk: it blocks beams although it does not block vision.
    w.obstacles.push_back(box("desk", ObstacleKind::Transparent, -0.3, 1.5, 0.3, 1.8));
    // Behind, at 45°: a circle.
    w.obstacles.push_back(disc("pillar", ObstacleKind::Opaque, -1.5, -1.5, 0.3));
    Simulator sim(w, 1);
    const explore::sensor_frame_t f = sim.sense(0);
    assert_int_equal(f.range_count, 16);
    ASSERT_NEAR(f.range_max_m, 3.0, 0.0);
    ASSERT_NEAR(f.range_m[0], 1.0, 1e-5);                       // beam 0 ahead: the near wall
    ASSERT_NEAR(f.range_m[4], 1.5, 1e-5);                       // beam 4 left: the transparent desk
    ASSERT_NEAR(f.range_m[8], 3.0, 0.0);                        // beam 8 behind: nothing within 3 m
    ASSERT_NEAR(f.range_m[10], std::sqrt(4.5) - 0.3, 1e-5);     // beam 10 (225°): the pillar
    ASSERT_NEAR(f.range_m[12], 2.5, 1e-5);                      // beam 12 right: the room wall
    for (int i = 16; i < 32; ++i) {
        ASSERT_NEAR(f.range_m[i], 0.0, 0.0);
    }
    // Turned by 90°, the ring turns with the robot: beam 0 now sees the desk.
    World turned = w;
    turned.robot.start_theta_rad = kPi / 2;
    Simulator sim2(turned, 1);
    const explore::sensor_frame_t g = sim2.sense(0);
    ASSERT_NEAR(g.range_m[0], 1.5, 1e-5);
    ASSERT_NEAR(g.range_m[12], 1.0, 1e-5);
}

void test_range_no_hit_reads_max(void **state) {
    (void)state;
    World w;  // no obstacles at all
    w.sensors.range_count = 32;
    w.sensors.range_max_m = 2.0;
    Simulator sim(w, 5);  // default noise: no echo is still exactly range_max
    for (int k = 0; k < 10; ++k) {
        const explore::sensor_frame_t f = sim.sense(k);
        assert_int_equal(f.range_count, 32);
        for (int i = 0; i < 32; ++i) {
            assert_true(f.range_m[i] == 2.0);
        }
    }
}

// --- bumper, contacts, walls -----------------------------------------------------------------

void test_bumper_and_contacts(void **state) {
    (void)state;
    World w = base_world();
    w.obstacles.push_back(box("wall", ObstacleKind::Opaque, 1.0, -2.0, 2.0, 2.0));
    Simulator sim(w, 1);
    assert_false(sim.sense(0).bumper);
    assert_false(sim.truth(0).in_contact);
    assert_int_equal(sim.contacts(), 0);
    for (int k = 1; k <= 30; ++k) {  // 1.5 m of travel commanded, 0.8 m free
        sim.step(0.5, 0.0);
    }
    const explore::sensor_frame_t f = sim.sense(30);
    const explore::truth_t t = sim.truth(30);
    assert_true(f.bumper);
    assert_true(t.in_contact);
    assert_int_equal(sim.contacts(), 1);
    assert_int_equal(t.contacts, 1);
    assert_true(sim.pose().x_m <= 0.8 + 0.011);
    assert_true(sim.pose().x_m >= 0.8 - 0.011);
    // Back off: released.
    for (int k = 0; k < 5; ++k) {
        sim.step(-0.3, 0.0);
    }
    assert_false(sim.sense(35).bumper);
    assert_false(sim.truth(35).in_contact);
    assert_int_equal(sim.contacts(), 1);
    // And again: a second hit.
    for (int k = 0; k < 10; ++k) {
        sim.step(0.5, 0.0);
    }
    assert_true(sim.sense(45).bumper);
    assert_int_equal(sim.contacts(), 2);
    // Sliding along the wall across the polygon's corner vertex is still one hit: drive at 45°.
    World slide = base_world(0.0, 0.0, kPi / 4);
    slide.obstacles.push_back(box("wall", ObstacleKind::Opaque, 1.0, -2.0, 2.0, 1.5));
    Simulator s2(slide, 1);
    for (int k = 0; k < 80; ++k) {
        s2.step(0.5, 0.0);
    }
    assert_int_equal(s2.contacts(), 1);
    assert_true(s2.pose().y_m > 1.5);  // it slid past the corner
}

void test_walls_hold(void **state) {
    (void)state;
    // A thin wall (2 cm), a pillar and the room corner, each pushed into for 2000 periods.
    {
        World w = base_world(0.0, 0.0, 0.0);
        w.obstacles.push_back(box("thin", ObstacleKind::Transparent, 1.0, -3.0, 1.02, 3.0));
        Simulator sim(w, 1);
        for (int k = 0; k < 2000; ++k) {
            sim.step(0.5, 0.0);
            assert_true(sim.pose().x_m < 1.0 - 0.2 + 0.011);
        }
    }
    {
        World w = base_world(0.0, 0.0, 0.0);
        w.obstacles.push_back(disc("pillar", ObstacleKind::Opaque, 1.0, 0.0, 0.3));
        Simulator sim(w, 1);
        for (int k = 0; k < 2000; ++k) {
            // Keep aiming at the pillar's centre.
            const Pose &p = sim.pose();
            const double aim = wrap(std::atan2(-p.y_m, 1.0 - p.x_m) - p.theta_rad);
            sim.step(0.5, std::max(-1.5, std::min(1.5, 5.0 * aim)));
            assert_true(std::hypot(sim.pose().x_m - 1.0, sim.pose().y_m) > 0.5 - 0.011);
        }
    }
    {
        World w = base_world(8.0, 8.0, kPi / 4);  // at the room's corner (10, 10)
        Simulator sim(w, 1);
        for (int k = 0; k < 2000; ++k) {
            sim.step(0.5, 0.0);
            assert_true(sim.pose().x_m < 10.0 - 0.2 + 0.011 && sim.pose().y_m < 10.0 - 0.2 + 0.011);
        }
        assert_true(sim.pose().x_m > 9.7 && sim.pose().y_m > 9.7);
        assert_true(sim.sense(1).bumper);
        assert_int_equal(sim.contacts(), 1);
    }
}

void test_circular_room(void **state) {
    (void)state;
    // A round room (a circle that encloses the start): the robot stays in, beams see the wall
    // all round, and a landmark on the wall is seen from inside.
    World w;
    w.robot.start = {0.3, 0.0};
    w.noise = zero_noise();
    w.sensors.range_count = 16;
    w.sensors.range_max_m = 3.0;
    Obstacle o = disc("walls", ObstacleKind::Opaque, 0.3, 0.0, 2.0);
    o.encloses_start = true;
    w.obstacles.push_back(o);
    w.landmarks.push_back(landmark(5, "walls", 2.3, 0.0, kPi));
    assert_true(sees(w, 5));
    Simulator sim(w, 1);
    const explore::sensor_frame_t f = sim.sense(0);
    for (int i = 0; i < 16; ++i) {
        ASSERT_NEAR(f.range_m[i], 2.0, 1e-3);
    }
    for (int k = 0; k < 300; ++k) {
        sim.step(0.5, k < 100 ? 0.0 : 0.4);
        assert_true(std::hypot(sim.pose().x_m - 0.3, sim.pose().y_m) < 2.0 - 0.2 + 0.011);
    }
    assert_int_equal(sim.contacts(), 1);
}

// --- odometry --------------------------------------------------------------------------------

/// The true motion from pose a to pose b in the frame of a.
void true_increment(const Pose &a, const Pose &b, double *dx, double *dy, double *dth) {
    const double c = std::cos(a.theta_rad), s = std::sin(a.theta_rad);
    *dx = c * (b.x_m - a.x_m) + s * (b.y_m - a.y_m);
    *dy = -s * (b.x_m - a.x_m) + c * (b.y_m - a.y_m);
    *dth = wrap(b.theta_rad - a.theta_rad);
}

void test_odometry_without_noise_is_true_motion(void **state) {
    (void)state;
    World w = base_world();
    w.obstacles.push_back(box("wall", ObstacleKind::Opaque, 2.0, -3.0, 3.0, 3.0));
    Simulator sim(w, 1);
    double path = 0.0;
    for (int k = 0; k < 200; ++k) {
        // Arcs, turning on the spot, reversing, and pushing along the wall (k 40..80).
        const double v = k < 40 ? 0.5 : k < 80 ? 0.4 : k < 120 ? -0.3 : 0.2;
        const double om = k < 40 ? 0.0 : k < 80 ? 0.3 : k < 120 ? 0.8 : -1.5;
        const Pose a = sim.pose();
        sim.step(v, om);
        const Pose b = sim.pose();
        double dx, dy, dth;
        true_increment(a, b, &dx, &dy, &dth);
        path += std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
        const explore::sensor_frame_t f = sim.sense(k);
        ASSERT_NEAR(f.dx_m, dx, 1e-9);
        ASSERT_NEAR(f.dy_m, dy, 1e-9);
        ASSERT_NEAR(f.dtheta_rad, dth, 1e-9);
        const explore::truth_t t = sim.truth(k);
        ASSERT_NEAR(t.v_m_s, v, 0.0);
        ASSERT_NEAR(t.omega_rad_s, om, 0.0);
        assert_int_equal(f.utime, 100000 * (k + 1));
    }
    assert_true(sim.contacts() >= 1);  // it did meet the wall
    // Path length: sum of sub-step chords, at least the sum of period chords.
    assert_true(sim.path_length_m() >= path - 1e-9);
    assert_true(sim.path_length_m() <= path * 1.01);
    // Increments accumulate until the next frame: two periods without sense().
    const Pose a = sim.pose();
    sim.step(0.5, 1.0);
    sim.step(0.5, 1.0);
    double dx, dy, dth;
    true_increment(a, sim.pose(), &dx, &dy, &dth);
    const explore::sensor_frame_t f = sim.sense(999);
    ASSERT_NEAR(f.dx_m, dx, 1e-9);
    ASSERT_NEAR(f.dy_m, dy, 1e-9);
    ASSERT_NEAR(f.dtheta_rad, dth, 1e-9);
    const explore::sensor_frame_t g = sim.sense(1000);  // then reset
    ASSERT_NEAR(g.dx_m, 0.0, 0.0);
    ASSERT_NEAR(g.dtheta_rad, 0.0, 0.0);
    // In free space the turn rate is exact and the arc is followed: 0.1 s at 1 rad/s.
    ASSERT_NEAR(dth, 0.2, 1e-5);
}

// --- noise bounds ----------------------------------------------------------------------------

/// Worst and mean |error| / bound over a sample, and the count.
struct Usage {
    double worst = 0.0;
    double sum = 0.0;
    long n = 0;
    void add(double err, double bound, const char *what) {
        const double tol = 1e-12 + 1e-12 * bound;
        if (!(std::fabs(err) <= bound + tol)) {
            fail_msg("%s: |error| %.17g beyond its bound %.17g", what, std::fabs(err), bound);
        }
        if (bound > 0.0) {
            worst = std::max(worst, std::fabs(err) / bound);
            sum += std::fabs(err) / bound;
            ++n;
        }
    }
    /// At least `min_n` samples, the bound nearly reached, |error| spread uniformly (mean 1/2).
    void check(long min_n, const char *what) const {
        const double mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
        std::printf("  %-22s n=%ld worst=%.5f mean=%.4f of the bound\n", what, n, worst, mean);
        if (n < min_n || worst < 0.99 || mean < 0.48 || mean > 0.52) {
            fail_msg("%s: n=%ld worst=%.4f mean=%.4f", what, n, worst, mean);
        }
    }
};

void test_vision_noise_within_bounds(void **state) {
    (void)state;
    World w = base_world(0.3, -0.2, 0.7);
    w.noise = NoiseSpec{};  // defaults: k_r = 0.01 /m, k_a = 2°/m
    w.sensors.range_count = 4;
    // Ten landmarks on pillars at 0.5..5.9 m, facing off the robot's direction by up to ±60°.
    // Landmark 10 faces so that the robot's heading in its frame is close to π (wrap-around).
    for (int i = 0; i < 10; ++i) {
        const double a = 2.0 * kPi * i / 10.0 + 0.1;
        const double r = 0.5 + 0.6 * i;
        const double lx = 0.3 + r * std::cos(a), ly = -0.2 + r * std::sin(a);
        const std::string id = "p" + std::to_string(i);
        w.obstacles.push_back(disc(id, ObstacleKind::Opaque, 0.3 + (r + 0.1) * std::cos(a),
                                   -0.2 + (r + 0.1) * std::sin(a), 0.1));
        double facing = a + kPi + (i % 5 - 2) * 0.5;
        if (i == 9) {
            facing = wrap(0.7 - kPi + 0.005);
        }
        w.landmarks.push_back(landmark(i + 1, id, lx, ly, facing));
    }
    w.sensors.vision_half_angle_rad = kPi;
    Simulator sim(w, 42);
    const Pose p = sim.pose();
    Usage ur, ub, uh;
    for (int k = 0; k < 10000; ++k) {
        const explore::sensor_frame_t f = sim.sense(k);
        assert_int_equal(f.obs_count, 10);
        for (int i = 0; i < f.obs_count; ++i) {
            const explore::landmark_observation_t &o = f.obs[i];
            const Landmark &lm = w.landmarks[static_cast<std::size_t>(o.id - 1)];
            const double r = std::hypot(p.x_m - lm.position.x, p.y_m - lm.position.y);
            const double beta = wrap(std::atan2(p.y_m - lm.position.y, p.x_m - lm.position.x) - lm.facing_rad);
            const double phi = wrap(p.theta_rad - lm.facing_rad);
            ASSERT_NEAR(o.range_bound_m, w.noise.k_r_per_m * r * r, 1e-15);
            ASSERT_NEAR(o.bearing_bound_rad, w.noise.k_a_rad_per_m * r, 1e-15);
            ASSERT_NEAR(o.heading_bound_rad, w.noise.k_a_rad_per_m * r, 1e-15);
            assert_true(o.bearing_rad > -kPi && o.bearing_rad <= kPi);
            assert_true(o.heading_rad > -kPi && o.heading_rad <= kPi);
            ur.add(o.range_m - r, o.range_bound_m, "vision range");
            ub.add(wrap(o.bearing_rad - beta), o.bearing_bound_rad, "vision bearing");
            uh.add(wrap(o.heading_rad - phi), o.heading_bound_rad, "vision heading");
        }
    }
    ur.check(100000, "vision range");
    ub.check(100000, "vision bearing");
    uh.check(100000, "vision heading");
}

void test_range_noise_within_bounds(void **state) {
    (void)state;
    // A 4 m × 4 m room: every beam of the ring has an echo (corners at 2.83 m < 3 m).
    World w;
    w.robot.start = {0.05, -0.1};
    w.robot.start_theta_rad = 0.3;
    w.obstacles.push_back(room(-2, -2, 2, 2));
    w.obstacles.push_back(disc("pillar", ObstacleKind::Transparent, 1.0, 0.8, 0.2));
    w.sensors.range_count = 32;
    w.sensors.range_max_m = 3.0;
    w.noise = zero_noise();
    Simulator exact(w, 1);
    const explore::sensor_frame_t truth = exact.sense(0);
    w.noise.range_noise_m = 0.02;
    Simulator sim(w, 9);
    Usage u;
    for (int k = 0; k < 3200; ++k) {
        const explore::sensor_frame_t f = sim.sense(k);
        for (int i = 0; i < 32; ++i) {
            assert_true(truth.range_m[i] < 2.9);
            assert_true(f.range_m[i] >= 0.0 && f.range_m[i] <= 3.0);
            u.add(f.range_m[i] - truth.range_m[i], w.noise.range_noise_m, "range beam");
        }
    }
    u.check(100000, "range beam");
}

void test_odometry_and_control_noise_within_bounds(void **state) {
    (void)state;
    World w;  // open space: nothing to bump into
    w.sensors.range_count = 4;
    w.noise = NoiseSpec{};
    w.noise.odom_rot_per_m_rad = 0.05;  // make the distance term matter against the turn term
    Simulator sim(w, 77);
    Rng cmd(2024);  // the test's own commands
    Usage uv, uw, ut, ur;
    for (int k = 0; k < 100000; ++k) {
        // Commands within the limits and sometimes beyond (clamped before the noise).
        const double v = cmd.symmetric(0.6);
        const double om = cmd.symmetric(1.8);
        const double vc = std::max(-0.5, std::min(0.5, v));
        const double omc = std::max(-1.5, std::min(1.5, om));
        const Pose a = sim.pose();
        sim.step(v, om);
        const explore::truth_t t = sim.truth(k);
        uv.add(t.v_m_s - vc, w.noise.control_v_frac * std::fabs(vc), "control v");
        uw.add(t.omega_rad_s - omc, w.noise.control_omega_frac * std::fabs(omc), "control omega");
        double dx, dy, dth;
        true_increment(a, sim.pose(), &dx, &dy, &dth);
        const explore::sensor_frame_t f = sim.sense(k);
        const double d = std::hypot(dx, dy);
        ut.add(std::hypot(f.dx_m - dx, f.dy_m - dy), w.noise.odom_trans_frac * d, "odometry translation");
        ur.add(wrap(f.dtheta_rad - dth),
               w.noise.odom_rot_frac * std::fabs(dth) + w.noise.odom_rot_per_m_rad * d, "odometry rotation");
    }
    uv.check(90000, "control v");
    uw.check(90000, "control omega");
    // The translation error is a scale error, so its |error| / bound is uniform on [0, 1].
    ut.check(90000, "odometry translation");
    ur.check(90000, "odometry rotation");
}

// --- determinism -----------------------------------------------------------------------------

World scripted_world() {
    World w;
    w.name = "scripted";
    w.robot.start = {1.0, 1.0};
    w.obstacles.push_back(room(0, 0, 8, 6));
    w.obstacles.push_back(box("desk", ObstacleKind::Transparent, 3, 2, 4.5, 3));
    w.obstacles.push_back(disc("pillar", ObstacleKind::Opaque, 6, 4, 0.4));
    w.obstacles.push_back(box("shelf", ObstacleKind::Opaque, 1.5, 4, 3, 4.4));
    w.landmarks.push_back(landmark(1, "desk", 4.5, 2.5, 0.0));
    w.landmarks.push_back(landmark(2, "pillar", 6, 3.6, -kPi / 2));
    w.landmarks.push_back(landmark(3, "shelf", 2.25, 4, -kPi / 2));
    w.landmarks.push_back(landmark(4, "walls", 8, 3, kPi));
    return w;  // default sensors and noise
}

/// A few hundred periods of a reactive scripted drive; every frame and truth record encoded.
std::vector<std::vector<uint8_t>> scripted_run(uint64_t seed, int *contacts, int *sightings) {
    const World w = scripted_world();
    Simulator sim(w, seed);
    std::vector<std::vector<uint8_t>> out;
    *sightings = 0;
    for (int k = 0; k < 400; ++k) {
        const explore::truth_t t = sim.truth(k);
        const explore::sensor_frame_t f = sim.sense(k);
        *sightings += f.obs_count;
        std::vector<uint8_t> buf(static_cast<std::size_t>(f.getEncodedSize() + t.getEncodedSize()));
        const int n = f.encode(buf.data(), 0, static_cast<int>(buf.size()));
        assert_true(n == f.getEncodedSize());
        assert_true(t.encode(buf.data(), n, static_cast<int>(buf.size()) - n) == t.getEncodedSize());
        out.push_back(std::move(buf));
        // Wander; back off and turn when bumped or when something is close ahead.
        const bool blocked = f.bumper || f.range_m[0] < 0.35;
        const double v = blocked ? -0.2 : 0.45;
        const double om = blocked ? 1.2 : 0.6 * std::sin(k / 17.0);
        sim.step(v, om);
    }
    *contacts = sim.contacts();
    return out;
}

void test_same_seed_same_frames(void **state) {
    (void)state;
    int c1, c2, c3, s1, s2, s3;
    const auto a = scripted_run(11, &c1, &s1);
    const auto b = scripted_run(11, &c2, &s2);
    const auto c = scripted_run(12, &c3, &s3);
    std::printf("  scripted drive: %d contacts, %d sightings\n", c1, s1);
    assert_true(s1 > 100);  // the drive does exercise vision
    assert_int_equal(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a[k] != b[k]) {
            fail_msg("seed 11 twice: frame %zu differs", k);
        }
    }
    assert_int_equal(c1, c2);
    std::size_t same = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        same += a[k] == c[k] ? 1U : 0U;
    }
    assert_true(same < a.size() / 10);
}

// The simulator's own b2Timer (end of sim.cpp) is the one Box2D's step calls: a pile of 400
// circles in contact under gravity, stepped 100 times (each step well over the microsecond the
// wall clock resolves), profiles zero in every phase of every step. With the library's own
// timer bound instead, the profile adds up to milliseconds.
void test_box2d_profile_timers_read_nothing(void **state) {
    (void)state;
    b2World w(b2Vec2(0.0f, -10.0f));
    b2BodyDef ground_def;
    b2Body *ground = w.CreateBody(&ground_def);
    b2PolygonShape floor;
    floor.SetAsBox(20.0f, 0.5f);
    ground->CreateFixture(&floor, 0.0f);
    b2CircleShape c;
    c.m_radius = 0.2f;
    for (int k = 0; k < 400; ++k) {
        b2BodyDef def;
        def.type = b2_dynamicBody;
        def.position.Set(-8.0f + 0.41f * static_cast<float>(k % 40), 0.8f + 0.41f * static_cast<float>(k / 40));
        w.CreateBody(&def)->CreateFixture(&c, 1.0f);
    }
    double total_ms = 0.0;
    for (int k = 0; k < 100; ++k) {
        w.Step(0.025f, 8, 3);
        const b2Profile &p = w.GetProfile();
        total_ms += static_cast<double>(p.step) + p.collide + p.solve + p.solveInit + p.solveVelocity +
                    p.solvePosition + p.broadphase + p.solveTOI;
    }
    assert_true(w.GetContactCount() > 400);  // they did collide
    if (total_ms != 0.0) {
        fail_msg("Box2D's profile adds up to %.3f ms: its own timers are bound, not the simulator's", total_ms);
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vision_basic),
        cmocka_unit_test(test_transparent_does_not_occlude),
        cmocka_unit_test(test_opaque_occludes),
        cmocka_unit_test(test_own_obstacle_occludes_from_behind),
        cmocka_unit_test(test_half_angle_limit),
        cmocka_unit_test(test_vision_range_limit),
        cmocka_unit_test(test_at_most_16_nearest_first),
        cmocka_unit_test(test_range_ring_nearest_surface),
        cmocka_unit_test(test_range_no_hit_reads_max),
        cmocka_unit_test(test_bumper_and_contacts),
        cmocka_unit_test(test_walls_hold),
        cmocka_unit_test(test_circular_room),
        cmocka_unit_test(test_odometry_without_noise_is_true_motion),
        cmocka_unit_test(test_vision_noise_within_bounds),
        cmocka_unit_test(test_range_noise_within_bounds),
        cmocka_unit_test(test_odometry_and_control_noise_within_bounds),
        cmocka_unit_test(test_same_seed_same_frames),
        cmocka_unit_test(test_box2d_profile_timers_read_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
