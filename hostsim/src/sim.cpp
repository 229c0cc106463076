// sim.cpp — the robot in its world (paper §2 and §5): Box2D physics of a circular
// robot among static obstacles, and the sensors the exploration core is built for — vision that
// returns the robot's pose in every recognised landmark's frame with bounded errors, a range
// ring, a bumper and odometry — plus the control noise the paper adds to the commanded (v, ω).
//
// Physics. Every obstacle is a static body: polygons are b2ChainShape loops, circles
// b2CircleShape. Box2D 2.4 chain edges COLLIDE ONE-SIDED (only with shapes on their right-hand
// side), so a loop is wound counter-clockwise for an obstacle the robot stays outside and
// clockwise for the room wall the robot stays inside; a room given as a circle becomes a
// circumscribed polygon (≤ 0.5 mm outside the true circle). The robot is a
// dynamic circle with fixed rotation: its heading is exactly the integral of the applied turn
// rate (the wheels on the floor, not the walls, turn a circular robot), and its linear velocity
// is set at every sub-step along the mid-sub-step heading, so that in free space it follows the
// commanded arc, while against a wall Box2D's contact solver removes the normal component and
// the robot slides along the wall.
//
// Sensing. Every ray starts at the robot centre, which is always in free space, and keeps the
// closest hit: so the first surface met is the right one whether edges are hit from both sides
// (Box2D 2.4.1) or from their right-hand side only (later 2.4.x), and a circle, which Box2D
// never hits from inside, is always entered from outside. Vision tests the segment from the
// robot to the landmark's sight point — the landmark snapped onto its obstacle's contour (the
// loader lets it sit up to 2 cm off it) — stopped kVisionEndGapM short: the landmark's own
// boundary at the landmark does not hide it, but the far side of its own obstacle does when the
// robot is behind it. Range, bearing and heading are measured from the landmark's position.
//
// Determinism. The control period is cut into a fixed number of equal sub-steps with fixed
// solver iterations, nothing depends on wall-clock time, landmarks are visited in id order,
// and all noise comes from one Rng drawn in a fixed order:
//   step():  e_v, e_ω (control), then e_trans, e_rot (odometry) — always these four;
//   sense(): for each recognised landmark in id order e_r, e_β, e_φ, then one draw per beam.
#include "sim.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <string>

namespace hostsim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

/// Longest physics sub-step, s (10 Hz control → 4 sub-steps of 25 ms).
constexpr double kMaxSubstepS = 0.025;
/// Box2D solver iterations per sub-step (its documented defaults), fixed for determinism.
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
/// The robot: about the mass of a Labmate-class base, kg; low friction so that it slides along
/// walls; no bounce.
constexpr double kRobotMassKg = 50.0;
constexpr float kRobotFriction = 0.1f;
constexpr float kObstacleFriction = 0.1f;
/// Vision rays stop this short of the landmark, m (see the file comment). Far larger than the
/// float rounding of Box2D coordinates (~1e-6 m), far smaller than any occluder that matters.
constexpr double kVisionEndGapM = 1e-3;
/// Polygon vertices closer than this to the previous kept one are dropped, m (Box2D's chain
/// shapes need neighbouring vertices further apart than b2_linearSlop = 5 mm).
constexpr double kMinVertexGapM = 1.2 * static_cast<double>(b2_linearSlop);
/// A circular room wall is a circumscribed polygon within this of the true circle, m.
constexpr double kRoomCircleTolM = 5e-4;

/// Wrap an angle into (-π, π].
double wrap_angle(double a) {
    double r = std::remainder(a, kTwoPi);  // [-π, π]
    if (r <= -kPi) {
        r += kTwoPi;
    }
    return r;
}

double clamp_command(double x, double limit) {
    if (std::isnan(x)) {
        return 0.0;  // bad data from outside: stop rather than propagate NaN into Box2D
    }
    return std::min(std::max(x, -limit), limit);
}

b2Vec2 to_b2(double x, double y) {
    return b2Vec2(static_cast<float>(x), static_cast<float>(y));
}

/// What an obstacle fixture's user data points at.
struct FixtureTag {
    int obstacle_index = -1;
    bool opaque = true;
};

const FixtureTag *tag_of(const b2Fixture *f) {
    // The robot's fixture carries no tag (pointer 0).
    return reinterpret_cast<const FixtureTag *>(const_cast<b2Fixture *>(f)->GetUserData().pointer);
}

/// Counts bumper hits: a "contact" is the robot going from touching no obstacle to touching
/// one. Box2D reports one b2Contact per chain edge, so counting b2Contacts would count a single
/// slide along a wall once per vertex passed; counting rising edges of "touching anything"
/// matches what a bumper switch reports.
class ContactCounter : public b2ContactListener {
public:
    void BeginContact(b2Contact *c) override {
        if (robot_vs_obstacle(c)) {
            if (touching_ == 0) {
                ++contacts_;
                began_since_sense_ = true;
            }
            ++touching_;
        }
    }
    void EndContact(b2Contact *c) override {
        if (robot_vs_obstacle(c) && touching_ > 0) {
            --touching_;
        }
    }

    const b2Fixture *robot = nullptr;
    int touching_ = 0;              ///< touching robot–obstacle b2Contacts now
    int contacts_ = 0;              ///< rising edges of touching_ since the start
    bool began_since_sense_ = false;

private:
    bool robot_vs_obstacle(const b2Contact *c) const {
        const b2Fixture *a = c->GetFixtureA();
        const b2Fixture *b = c->GetFixtureB();
        return (a == robot && tag_of(b) != nullptr) || (b == robot && tag_of(a) != nullptr);
    }
};

/// Closest hit along a ray over every obstacle (opaque or transparent: both echo): the callback
/// clips the ray to each hit, so Box2D goes on looking only for closer ones, and the minimum is
/// kept in any case.
class ClosestHit : public b2RayCastCallback {
public:
    float ReportFixture(b2Fixture *f, const b2Vec2 &, const b2Vec2 &, float fraction) override {
        if (tag_of(f) == nullptr) {
            return -1.0f;  // the robot itself: ignore
        }
        hit = true;
        fraction_ = std::min(fraction_, fraction);
        return fraction_;
    }
    bool hit = false;
    float fraction_ = 1.0f;
};

/// Any opaque obstacle on the segment: stops at the first one found.
class AnyOpaque : public b2RayCastCallback {
public:
    float ReportFixture(b2Fixture *f, const b2Vec2 &, const b2Vec2 &, float) override {
        const FixtureTag *t = tag_of(f);
        if (t == nullptr || !t->opaque) {
            return -1.0f;
        }
        blocked = true;
        return 0.0f;
    }
    bool blocked = false;
};

double signed_area(const std::vector<b2Vec2> &v) {
    double a = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const b2Vec2 &p = v[i];
        const b2Vec2 &q = v[(i + 1) % v.size()];
        a += static_cast<double>(p.x) * static_cast<double>(q.y) -
             static_cast<double>(q.x) * static_cast<double>(p.y);
    }
    return 0.5 * a;
}

/// A noise-free recognition: the landmark's index in World::landmarks and its true range.
struct Sighting {
    std::size_t landmark = 0;
    double range_m = 0.0;
};

}  // namespace

struct Simulator::Impl {
    World world;
    Rng rng;
    ContactCounter listener;       // declared before the b2World: outlives it
    std::vector<FixtureTag> tags;  // one per obstacle; fixtures point into it (never resized)
    std::unique_ptr<b2World> b2w;
    b2Body *robot = nullptr;

    std::vector<std::size_t> landmark_order;  ///< indices into world.landmarks, by id
    std::vector<Vec2> sight_points;            ///< per landmark: its nearest contour point
    int substeps = 1;
    float substep_s = 0.1f;
    double period_s = 0.1;
    int range_count = 0;

    int64_t steps = 0;
    Pose pose;
    double v_applied = 0.0;
    double omega_applied = 0.0;
    double path_m = 0.0;
    /// Odometry accumulated since the last sense(), in the robot frame at its start.
    double odo_dx = 0.0, odo_dy = 0.0, odo_dth = 0.0;
    std::vector<int> seen;  ///< sorted
    Faults *faults = nullptr;        ///< injected faults (not owned), or none
    std::vector<double> stuck_m;     ///< the stuck beams' values (sonar_stuck), -1 until read
    bool kidnapped = false;
    /// Systematic odometry error (NoiseSpec::odom_wheel_*): the wheels' radius errors and the
    /// wheelbase error, drawn once from a generator of their own (none drawn when both are off,
    /// so that the run is the ordinary one bit for bit).
    bool wheels = false;
    double wheel_left_frac = 0.0, wheel_right_frac = 0.0, wheelbase_frac = 0.0;

    Impl(const World &w, uint64_t seed) : world(w), rng(seed) {
        const NoiseSpec &n = w.noise;
        if (n.odom_wheel_radius_frac > 0.0 || n.odom_wheelbase_frac > 0.0) {
            Rng sys(seed ^ 0x5E1F0D0B1A5ull);
            wheels = true;
            wheel_left_frac = sys.symmetric(n.odom_wheel_radius_frac);
            wheel_right_frac = sys.symmetric(n.odom_wheel_radius_frac);
            wheelbase_frac = sys.symmetric(n.odom_wheelbase_frac);
        }
    }
    void apply_faults(explore::sensor_frame_t &f);

    void build();
    void add_polygon(b2Body *body, const Obstacle &o, std::size_t index);
    void add_circle(b2Body *body, const Obstacle &o, std::size_t index);
    void update_pose();
    std::vector<Sighting> recognise() const;
    bool opaque_between(double x0, double y0, double x1, double y1) const;
    double beam_true_m(double angle_rad) const;  ///< nearest hit, or a negative value for none
};

void Simulator::Impl::build() {
    const SensorSpec &s = world.sensors;
    if (!(s.control_rate_hz > 0.0) || !std::isfinite(s.control_rate_hz)) {
        throw std::invalid_argument("Simulator: control_rate_hz must be positive");
    }
    if (!(world.robot.radius_m > 0.0)) {
        throw std::invalid_argument("Simulator: robot radius must be positive");
    }
    period_s = 1.0 / s.control_rate_hz;
    // ceil with a tolerance, so that 0.1 / 0.025 is 4 and not 5 after rounding.
    substeps = std::max(1, static_cast<int>(std::ceil(period_s / kMaxSubstepS - 1e-9)));
    substep_s = static_cast<float>(period_s / substeps);
    range_count = std::min(std::max(s.range_count, 0), static_cast<int>(explore::sensor_frame_t::MAX_RANGE_BEAMS));
    if (range_count > 0 && !(s.range_max_m > 0.0 && std::isfinite(s.range_max_m))) {
        throw std::invalid_argument("Simulator: range_max_m must be positive");
    }

    landmark_order.resize(world.landmarks.size());
    std::iota(landmark_order.begin(), landmark_order.end(), std::size_t{0});
    std::stable_sort(landmark_order.begin(), landmark_order.end(), [this](std::size_t a, std::size_t b) {
        return world.landmarks[a].id < world.landmarks[b].id;
    });
    sight_points.reserve(world.landmarks.size());
    for (const Landmark &lm : world.landmarks) {
        Vec2 q = lm.position;
        const int oi = world.obstacle_index(lm.obstacle);
        if (oi >= 0) {
            obstacle_boundary_distance(world.obstacles[static_cast<std::size_t>(oi)], lm.position, &q);
        }
        sight_points.push_back(q);
    }

    b2w = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
    b2w->SetAllowSleeping(false);  // a sleeping robot would skip contact updates
    b2w->SetContactListener(&listener);

    tags.resize(world.obstacles.size());
    for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
        const Obstacle &o = world.obstacles[i];
        tags[i].obstacle_index = static_cast<int>(i);
        tags[i].opaque = o.kind == ObstacleKind::Opaque;
        b2BodyDef bd;
        bd.type = b2_staticBody;
        b2Body *body = b2w->CreateBody(&bd);
        if (o.is_circle && !o.encloses_start) {
            add_circle(body, o, i);
        } else {
            add_polygon(body, o, i);
        }
    }

    b2BodyDef rd;
    rd.type = b2_dynamicBody;
    rd.position = to_b2(world.robot.start.x, world.robot.start.y);
    rd.angle = static_cast<float>(world.robot.start_theta_rad);
    rd.fixedRotation = true;
    rd.allowSleep = false;
    robot = b2w->CreateBody(&rd);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(world.robot.radius_m);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = static_cast<float>(kRobotMassKg / (kPi * world.robot.radius_m * world.robot.radius_m));
    fd.friction = kRobotFriction;
    fd.restitution = 0.0f;
    fd.userData.pointer = 0;
    listener.robot = robot->CreateFixture(&fd);

    // Find the contacts of the start pose, so that the first frame's bumper is right.
    b2w->Step(0.0f, kVelocityIterations, kPositionIterations);
    listener.began_since_sense_ = false;
    update_pose();
}

void Simulator::Impl::add_polygon(b2Body *body, const Obstacle &o, std::size_t index) {
    std::vector<b2Vec2> v;
    if (o.is_circle) {
        // A circular room: a circumscribed regular polygon, so the free space is never smaller
        // than the true circle and a landmark on the circle stays on the free side of the wall.
        const double r = o.radius_m;
        double n = kPi / std::acos(1.0 - std::min(kRoomCircleTolM / r, 1.0));
        n = std::min(std::max(std::ceil(n), 16.0), 1024.0);
        const double rc = r / std::cos(kPi / n);
        for (int k = 0; k < static_cast<int>(n); ++k) {
            const double a = kTwoPi * k / n;
            v.push_back(to_b2(o.center.x + rc * std::cos(a), o.center.y + rc * std::sin(a)));
        }
    } else {
        const double gap2 = kMinVertexGapM * kMinVertexGapM;
        for (const Vec2 &p : o.polygon) {
            const b2Vec2 q = to_b2(p.x, p.y);
            if (!v.empty() && static_cast<double>(b2DistanceSquared(v.back(), q)) <= gap2) {
                continue;
            }
            v.push_back(q);
        }
        while (v.size() > 1 && static_cast<double>(b2DistanceSquared(v.back(), v.front())) <= gap2) {
            v.pop_back();
        }
    }
    if (v.size() < 3) {
        throw std::invalid_argument("Simulator: obstacle '" + o.id + "' has fewer than 3 distinct vertices");
    }
    // Right-hand side of every edge = the side the robot is on (see the file comment).
    const bool ccw = signed_area(v) > 0.0;
    if (ccw == o.encloses_start) {
        std::reverse(v.begin(), v.end());
    }
    b2ChainShape chain;
    chain.CreateLoop(v.data(), static_cast<int32>(v.size()));
    b2FixtureDef fd;
    fd.shape = &chain;
    fd.friction = kObstacleFriction;
    fd.restitution = 0.0f;
    fd.userData.pointer = reinterpret_cast<uintptr_t>(&tags[index]);
    body->CreateFixture(&fd);
}

void Simulator::Impl::add_circle(b2Body *body, const Obstacle &o, std::size_t index) {
    b2CircleShape c;
    c.m_p = to_b2(o.center.x, o.center.y);
    c.m_radius = static_cast<float>(o.radius_m);
    b2FixtureDef fd;
    fd.shape = &c;
    fd.friction = kObstacleFriction;
    fd.restitution = 0.0f;
    fd.userData.pointer = reinterpret_cast<uintptr_t>(&tags[index]);
    body->CreateFixture(&fd);
}

void Simulator::Impl::update_pose() {
    const b2Vec2 p = robot->GetPosition();
    pose.x_m = static_cast<double>(p.x);
    pose.y_m = static_cast<double>(p.y);
    pose.theta_rad = wrap_angle(static_cast<double>(robot->GetAngle()));
}

bool Simulator::Impl::opaque_between(double x0, double y0, double x1, double y1) const {
    AnyOpaque cb;
    b2w->RayCast(&cb, to_b2(x0, y0), to_b2(x1, y1));
    return cb.blocked;
}

std::vector<Sighting> Simulator::Impl::recognise() const {
    std::vector<Sighting> out;
    const SensorSpec &s = world.sensors;
    for (std::size_t li : landmark_order) {
        const Landmark &lm = world.landmarks[li];
        const double dx = pose.x_m - lm.position.x;
        const double dy = pose.y_m - lm.position.y;
        const double r = std::hypot(dx, dy);
        if (r > s.vision_range_m) {
            continue;
        }
        if (r > 0.0) {
            const double bearing = wrap_angle(std::atan2(dy, dx) - lm.facing_rad);
            if (std::fabs(bearing) > s.vision_half_angle_rad) {
                continue;
            }
        }
        // From the robot (free space) to just short of the sight point.
        const Vec2 &q = sight_points[li];
        const double qx = q.x - pose.x_m, qy = q.y - pose.y_m;
        const double rq = std::hypot(qx, qy);
        if (rq > kVisionEndGapM) {
            const double f = (rq - kVisionEndGapM) / rq;
            if (opaque_between(pose.x_m, pose.y_m, pose.x_m + f * qx, pose.y_m + f * qy)) {
                continue;
            }
        }
        out.push_back(Sighting{li, r});
    }
    return out;
}

double Simulator::Impl::beam_true_m(double angle_rad) const {
    const double range_max = world.sensors.range_max_m;
    ClosestHit cb;
    b2w->RayCast(&cb, to_b2(pose.x_m, pose.y_m),
                 to_b2(pose.x_m + range_max * std::cos(angle_rad), pose.y_m + range_max * std::sin(angle_rad)));
    return cb.hit ? static_cast<double>(cb.fraction_) * range_max : -1.0;
}

Simulator::Simulator(const World &world, uint64_t seed) : impl_(std::make_unique<Impl>(world, seed)) {
    impl_->build();
}

Simulator::~Simulator() = default;

void Simulator::inject(Faults *faults) {
    impl_->faults = faults;
    impl_->stuck_m.assign(static_cast<std::size_t>(faults != nullptr ? faults->spec().sonar_stuck : 0), -1.0);
}

// The faults of what the sensors report (faults.hpp), drawn from the faults' own generator.
void Simulator::Impl::apply_faults(explore::sensor_frame_t &f) {
    const FaultSpec &fs = faults->spec();
    FaultCounts &n = faults->counts();
    // odometry: a systematic error, and now and then a slip
    if (fs.odom_bias_scale != 0.0 || fs.odom_bias_deg_per_m != 0.0) {
        const double d = std::hypot(f.dx_m, f.dy_m);
        f.dx_m *= 1.0 + fs.odom_bias_scale;
        f.dy_m *= 1.0 + fs.odom_bias_scale;
        f.dtheta_rad = wrap_angle(f.dtheta_rad + fs.odom_bias_deg_per_m * kPi / 180.0 * d);
    }
    if (faults->happens(fs.odom_slip)) {
        const double k = 1.0 + (2.0 * faults->unit() - 1.0) * fs.odom_slip_frac;
        f.dx_m *= k;
        f.dy_m *= k;
        f.dtheta_rad = wrap_angle(f.dtheta_rad * k);
        n.frames_slipped++;
    }
    // vision: misses and another landmark's id
    int kept = 0;
    for (int i = 0; i < f.obs_count; ++i) {
        explore::landmark_observation_t o = f.obs[static_cast<std::size_t>(i)];
        if (faults->happens(fs.vision_miss)) {
            n.sightings_missed++;
            continue;
        }
        if (world.landmarks.size() > 1 && faults->happens(fs.vision_misrecognition)) {
            const std::size_t pick = static_cast<std::size_t>(faults->unit() * static_cast<double>(world.landmarks.size() - 1));
            std::size_t idx = 0;
            for (std::size_t j = 0, other = 0; j < world.landmarks.size(); ++j) {
                if (world.landmarks[j].id == o.id) continue;
                if (other++ == pick) { idx = j; break; }
            }
            o.id = world.landmarks[idx].id;
            n.sightings_misrecognised++;
        }
        f.obs[static_cast<std::size_t>(kept++)] = o;
    }
    f.obs_count = static_cast<int16_t>(kept);
    // sonar: stuck beams (spread round the ring), dropouts and garbage
    for (int i = 0; i < f.range_count; ++i) {
        double &r = f.range_m[static_cast<std::size_t>(i)];
        bool stuck = false;
        for (std::size_t j = 0; j < stuck_m.size(); ++j) {
            if (static_cast<int>(j * static_cast<std::size_t>(f.range_count) / stuck_m.size()) == i) {
                if (stuck_m[j] < 0.0) stuck_m[j] = r;
                r = stuck_m[j];
                n.beams_stuck++;
                stuck = true;
            }
        }
        if (stuck) continue;
        if (faults->happens(fs.sonar_dropout)) {
            r = f.range_max_m;
            n.beams_dropped++;
        } else if (faults->happens(fs.sonar_garbage)) {
            r = faults->unit() * f.range_max_m;
            n.beams_garbage++;
        }
    }
}

void Simulator::step(double v_m_s, double omega_rad_s) {
    Impl &m = *impl_;
    const RobotSpec &rs = m.world.robot;
    const NoiseSpec &ns = m.world.noise;

    // A kidnap: the robot is carried back to its start pose, unseen by its odometry.
    if (m.faults != nullptr && !m.kidnapped && m.faults->spec().kidnap_at_s >= 0.0 &&
        sim_time_s() >= m.faults->spec().kidnap_at_s) {
        m.kidnapped = true;
        m.robot->SetTransform(to_b2(rs.start.x, rs.start.y), static_cast<float>(rs.start_theta_rad));
        m.robot->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
        m.robot->SetAngularVelocity(0.0f);
        m.update_pose();
        m.faults->counts().kidnaps++;
    }

    // Control: clamp to the robot's limits, then perturb once for the whole period.
    const double v = clamp_command(v_m_s, rs.max_speed_m_s);
    const double w = clamp_command(omega_rad_s, rs.max_turn_rad_s);
    const double e_v = m.rng.symmetric(ns.control_v_frac);
    const double e_w = m.rng.symmetric(ns.control_omega_frac);
    m.v_applied = v * (1.0 + e_v);
    m.omega_applied = w * (1.0 + e_w);

    const double x0 = m.pose.x_m, y0 = m.pose.y_m;
    const double th0 = static_cast<double>(m.robot->GetAngle());
    const float wf = static_cast<float>(m.omega_applied);
    const double half_turn = 0.5 * m.omega_applied * static_cast<double>(m.substep_s);
    double px = x0, py = y0;
    for (int i = 0; i < m.substeps; ++i) {
        // Velocity along the heading at the middle of the sub-step: the chord of the arc.
        const double heading = static_cast<double>(m.robot->GetAngle()) + half_turn;
        m.robot->SetLinearVelocity(to_b2(m.v_applied * std::cos(heading), m.v_applied * std::sin(heading)));
        m.robot->SetAngularVelocity(wf);
        m.b2w->Step(m.substep_s, kVelocityIterations, kPositionIterations);
        const b2Vec2 p = m.robot->GetPosition();
        m.path_m += std::hypot(static_cast<double>(p.x) - px, static_cast<double>(p.y) - py);
        px = static_cast<double>(p.x);
        py = static_cast<double>(p.y);
    }
    // Box2D updates contact states at the START of a step: one step of zero length brings the
    // bumper and in_contact up to date with the final pose (it only runs the narrow phase).
    m.b2w->Step(0.0f, kVelocityIterations, kPositionIterations);
    ++m.steps;

    // Keep Box2D's (unwrapped, float) body angle small so that its precision does not decay
    // over long runs; the position is passed back unchanged. Done before the odometry, so that
    // the increment is measured between the very angles the body has (and pose() reports).
    if (std::fabs(m.robot->GetAngle()) > static_cast<float>(kTwoPi)) {
        m.robot->SetTransform(m.robot->GetPosition(),
                              static_cast<float>(wrap_angle(static_cast<double>(m.robot->GetAngle()))));
    }

    // Odometry: the true motion over the period in the robot frame at its start, with noise.
    // |dθ| over one period is far below π, so wrapping recovers it across a re-wrap.
    const double th1 = static_cast<double>(m.robot->GetAngle());
    const double c0 = std::cos(th0), s0 = std::sin(th0);
    const double tdx = c0 * (px - x0) + s0 * (py - y0);
    const double tdy = -s0 * (px - x0) + c0 * (py - y0);
    const double tdth = wrap_angle(th1 - th0);
    const double dist = std::hypot(tdx, tdy);
    const double e_t = m.rng.symmetric(ns.odom_trans_frac);
    const double e_r = m.rng.symmetric(ns.odom_rot_frac * std::fabs(tdth) + ns.odom_rot_per_m_rad * dist);
    // The wheels: each wheel's travel (the forward motion and the turn's share of the wheelbase
    // b) scaled by its radius error, the turn measured over the wheelbase the odometry assumes.
    double fdx = tdx, fdth = tdth;
    if (m.wheels) {
        const double b = 2.0 * m.world.robot.radius_m;
        const double dl = (tdx - tdth * b / 2.0) * (1.0 + m.wheel_left_frac);
        const double dr = (tdx + tdth * b / 2.0) * (1.0 + m.wheel_right_frac);
        fdx = (dl + dr) / 2.0;
        fdth = (dr - dl) / (b * (1.0 + m.wheelbase_frac));
    }
    const double idx = fdx * (1.0 + e_t);
    const double idy = tdy * (1.0 + e_t);
    const double idth = fdth + e_r;
    // Compose onto what has accumulated since the last frame.
    const double ca = std::cos(m.odo_dth), sa = std::sin(m.odo_dth);
    m.odo_dx += ca * idx - sa * idy;
    m.odo_dy += sa * idx + ca * idy;
    m.odo_dth += idth;

    m.update_pose();
}

explore::sensor_frame_t Simulator::sense(int64_t seq) {
    Impl &m = *impl_;
    const SensorSpec &s = m.world.sensors;
    const NoiseSpec &ns = m.world.noise;
    explore::sensor_frame_t f{};
    f.seq = seq;
    f.utime = utime();

    f.dx_m = m.odo_dx;
    f.dy_m = m.odo_dy;
    f.dtheta_rad = wrap_angle(m.odo_dth);
    m.odo_dx = m.odo_dy = m.odo_dth = 0.0;

    // Vision: noise for every recognised landmark in id order, then the nearest
    // MAX_OBSERVATIONS if there are more.
    const std::vector<Sighting> sightings = m.recognise();
    std::vector<std::pair<double, explore::landmark_observation_t>> obs;
    obs.reserve(sightings.size());
    for (const Sighting &sg : sightings) {
        const Landmark &lm = m.world.landmarks[sg.landmark];
        const double r = sg.range_m;
        const double bearing = std::atan2(m.pose.y_m - lm.position.y, m.pose.x_m - lm.position.x) - lm.facing_rad;
        const double heading = m.pose.theta_rad - lm.facing_rad;
        explore::landmark_observation_t o{};
        o.id = lm.id;
        o.range_bound_m = ns.k_r_per_m * r * r;
        o.bearing_bound_rad = std::min(ns.k_a_rad_per_m * r, kPi);
        o.heading_bound_rad = o.bearing_bound_rad;
        o.range_m = std::max(0.0, r + m.rng.symmetric(o.range_bound_m));
        o.bearing_rad = wrap_angle(bearing + m.rng.symmetric(o.bearing_bound_rad));
        o.heading_rad = wrap_angle(heading + m.rng.symmetric(o.heading_bound_rad));
        obs.emplace_back(r, o);
    }
    if (obs.size() > static_cast<std::size_t>(explore::sensor_frame_t::MAX_OBSERVATIONS)) {
        std::stable_sort(obs.begin(), obs.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        obs.resize(static_cast<std::size_t>(explore::sensor_frame_t::MAX_OBSERVATIONS));
    }
    f.obs_count = static_cast<int16_t>(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) {
        f.obs[i] = obs[i].second;
        const int id = obs[i].second.id;
        const auto it = std::lower_bound(m.seen.begin(), m.seen.end(), id);
        if (it == m.seen.end() || *it != id) {
            m.seen.insert(it, id);
        }
    }

    // Range ring from the robot centre; every beam draws its noise, echo or not.
    f.range_count = static_cast<int16_t>(m.range_count);
    f.range_max_m = s.range_max_m;
    for (int i = 0; i < m.range_count; ++i) {
        const double d = m.beam_true_m(m.pose.theta_rad + kTwoPi * i / m.range_count);
        const double e = m.rng.symmetric(ns.range_noise_m);
        f.range_m[i] = d < 0.0 ? s.range_max_m : std::min(std::max(d + e, 0.0), s.range_max_m);
    }

    // Pressed while touching, and latched until this frame for a touch that began and ended
    // within the period (a switch sampled at 10 Hz would otherwise miss it).
    f.bumper = m.listener.touching_ > 0 || m.listener.began_since_sense_;
    m.listener.began_since_sense_ = false;
    if (m.faults != nullptr) {
        m.apply_faults(f);
    }
    return f;
}

explore::truth_t Simulator::truth(int64_t seq) const {
    const Impl &m = *impl_;
    explore::truth_t t{};
    t.utime = utime();
    t.seq = seq;
    t.x_m = m.pose.x_m;
    t.y_m = m.pose.y_m;
    t.theta_rad = m.pose.theta_rad;
    t.v_m_s = m.v_applied;
    t.omega_rad_s = m.omega_applied;
    t.contacts = m.listener.contacts_;
    t.in_contact = m.listener.touching_ > 0;
    const std::vector<int> ids = visible_landmarks();
    t.visible_ids.assign(ids.begin(), ids.end());
    t.visible_count = static_cast<int16_t>(t.visible_ids.size());
    return t;
}

const Pose &Simulator::pose() const { return impl_->pose; }

double Simulator::sim_time_s() const { return static_cast<double>(impl_->steps) * impl_->period_s; }

int64_t Simulator::utime() const {
    // From the step count, not from a running sum of periods: no drift.
    return std::llround(static_cast<double>(impl_->steps) * 1e6 / impl_->world.sensors.control_rate_hz);
}

int Simulator::contacts() const { return impl_->listener.contacts_; }

double Simulator::path_length_m() const { return impl_->path_m; }

bool Simulator::wheel_errors(double *left_frac, double *right_frac, double *wheelbase_frac) const {
    *left_frac = impl_->wheel_left_frac;
    *right_frac = impl_->wheel_right_frac;
    *wheelbase_frac = impl_->wheelbase_frac;
    return impl_->wheels;
}

double Simulator::period_s() const { return impl_->period_s; }

std::vector<int> Simulator::visible_landmarks() const {
    std::vector<int> ids;
    for (const Sighting &sg : impl_->recognise()) {
        ids.push_back(impl_->world.landmarks[sg.landmark].id);
    }
    return ids;
}

const std::vector<int> &Simulator::seen_landmarks() const { return impl_->seen; }

}  // namespace hostsim

// Box2D's profiling timers. b2World::Step times each of its phases for b2World::GetProfile
// with b2Timer, which reads gettimeofday: at four sub-steps a control period, about a quarter of
// the simulator's physics time, on the lockstep's critical path. The simulator never reads the
// profile (nothing may depend on wall-clock time, see Determinism above), so it defines the
// timer's three members here, and the dynamic linker binds Box2D's own calls to them (the
// library calls them through its PLT) instead of the library's: the profile then reads zero.
// Nothing else of Box2D changes.
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }
