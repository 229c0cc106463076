// fuzz_world.cpp — hostsim's world loader (world.hpp: parse_world, the entry point load_world
// reads a file into) on arbitrary text; world.dict gives libFuzzer the format's keys and JSON's
// tokens, the seed corpus the world suite and generated worlds. FUZZ_TRACE=1 prints whether each
// input was accepted, or its error.
//
// Checked: the loader either returns a world or throws WorldError, nothing else (no other
// exception, no crash, no leak, within libFuzzer's time and memory limits); the error is one
// line beginning with the source's name ("FILE: ELEMENT: PROBLEM"); a world it returns is within
// every range and limit of world.hpp and hostsim/worlds/README.md (robot, sensors and noise in
// their ranges, the turn per period at most 120°, at most kMaxObstacles obstacles with distinct
// ids of 1..64 bytes, polygons of 3..1000 vertices counter-clockwise with edges >= 1 cm and area
// >= 1 cm², circles of 0.01..1000 m, everything within ±1000 m, at most one room wall, at most
// 32 landmarks with distinct ids 0..65535, each within 2 cm of its obstacle's contour, facing in
// (-π, π]); and the odometry check answers "" or one line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz_support.h"
#include "world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kEps = 1e-9;  // relative slack of the range checks (degrees to radians)
const std::string kSource = "fuzz.json";

bool one_line(const std::string &s)
{
    return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos;
}

bool in(double v, double lo, double hi)
{
    return std::isfinite(v) && v >= lo - kEps * (1.0 + std::fabs(lo)) && v <= hi + kEps * (1.0 + std::fabs(hi));
}

bool in_box(hostsim::Vec2 p)
{
    return in(p.x, -hostsim::kMaxCoordinate_m, hostsim::kMaxCoordinate_m) &&
           in(p.y, -hostsim::kMaxCoordinate_m, hostsim::kMaxCoordinate_m);
}

// What world.hpp and hostsim/worlds/README.md ("The format", "Limits") promise of a loaded world.
void check_world(const hostsim::World &w)
{
    FUZZ_CHECK(!w.name.empty() && w.name.size() <= hostsim::kMaxIdentifierBytes);
    FUZZ_CHECK(in_box(w.robot.start) && std::isfinite(w.robot.start_theta_rad));
    FUZZ_CHECK(in(w.robot.radius_m, 0.05, 2.0));
    FUZZ_CHECK(in(w.robot.max_speed_m_s, 0.01, 5.0));
    FUZZ_CHECK(in(w.robot.max_turn_rad_s, 1.0 * kDeg, 720.0 * kDeg));
    const hostsim::SensorSpec &s = w.sensors;
    FUZZ_CHECK(s.range_count >= 4 && s.range_count <= 32);
    FUZZ_CHECK(in(s.range_max_m, 0.1, 65.535));
    FUZZ_CHECK(in(s.vision_range_m, 0.1, 30.0));
    FUZZ_CHECK(s.vision_half_angle_rad > 0.0 && in(s.vision_half_angle_rad, 0.0, kPi));
    FUZZ_CHECK(in(s.control_rate_hz, 1.0, 100.0));
    const hostsim::NoiseSpec &n = w.noise;
    FUZZ_CHECK(in(n.k_r_per_m, 0.0, 1.0));
    FUZZ_CHECK(in(n.k_a_rad_per_m, 0.0, 5.0 * kDeg));
    FUZZ_CHECK(in(n.range_noise_m, 0.0, 1.0));
    FUZZ_CHECK(in(n.odom_rot_per_m_rad, 0.0, 10.0 * kDeg));
    FUZZ_CHECK(in(n.odom_wheel_radius_frac, 0.0, 0.05) && in(n.odom_wheelbase_frac, 0.0, 0.1));
    for (double f : {n.odom_trans_frac, n.odom_rot_frac, n.control_v_frac, n.control_omega_frac}) {
        FUZZ_CHECK(in(f, 0.0, 1.0) && f < 1.0);
    }
    const hostsim::FaultSpec &f = w.faults;  // the "faults" block: hostsim --fault's ranges
    for (double p : {f.frame_drop, f.frame_duplicate, f.frame_delay, f.frame_reorder, f.sonar_dropout, f.sonar_garbage,
                     f.vision_miss, f.vision_misrecognition, f.odom_slip, f.odom_slip_frac}) {
        FUZZ_CHECK(in(p, 0.0, 1.0));
    }
    FUZZ_CHECK(in(f.frame_delay_ms, 0.0, 10000.0));
    FUZZ_CHECK(f.sonar_stuck >= 0 && f.sonar_stuck <= 64);
    FUZZ_CHECK(in(f.odom_bias_scale, -0.5, 0.5) && in(f.odom_bias_deg_per_m, -45.0, 45.0));
    FUZZ_CHECK(f.kidnap_at_s == -1.0 || in(f.kidnap_at_s, 0.0, 1e7));
    // the most the robot may turn in one period
    FUZZ_CHECK(w.robot.max_turn_rad_s * (1.0 + n.control_omega_frac) / s.control_rate_hz <= 120.0 * kDeg * (1.0 + kEps));

    FUZZ_CHECK(w.obstacles.size() <= hostsim::kMaxObstacles);
    std::set<std::string> obstacle_ids;
    int rooms = 0;
    for (const hostsim::Obstacle &o : w.obstacles) {
        FUZZ_CHECK(!o.id.empty() && o.id.size() <= hostsim::kMaxIdentifierBytes);
        FUZZ_CHECK(obstacle_ids.insert(o.id).second);
        rooms += o.encloses_start ? 1 : 0;
        if (o.is_circle) {
            FUZZ_CHECK(in(o.radius_m, 0.01, hostsim::kMaxCoordinate_m));
            FUZZ_CHECK(in_box(hostsim::Vec2{std::fabs(o.center.x) + o.radius_m, std::fabs(o.center.y) + o.radius_m}));
        } else {
            FUZZ_CHECK(o.polygon.size() >= 3 && o.polygon.size() <= hostsim::kMaxPolygonVertices);
            for (size_t i = 0; i < o.polygon.size(); ++i) {
                const hostsim::Vec2 a = o.polygon[i], b = o.polygon[(i + 1) % o.polygon.size()];
                FUZZ_CHECK(in_box(a));
                FUZZ_CHECK(std::hypot(b.x - a.x, b.y - a.y) >= 0.01 * (1.0 - kEps));
            }
            FUZZ_CHECK(hostsim::polygon_signed_area(o.polygon) >= 1e-4 * (1.0 - kEps)); // counter-clockwise, >= 1 cm²
        }
    }
    FUZZ_CHECK(rooms <= 1);
    FUZZ_CHECK(w.room_index() == -1 || w.obstacles[static_cast<size_t>(w.room_index())].encloses_start);

    FUZZ_CHECK(w.landmarks.size() <= hostsim::kMaxLandmarks);
    std::set<int> ids;
    for (const hostsim::Landmark &l : w.landmarks) {
        FUZZ_CHECK(l.id >= 0 && l.id <= 65535);
        FUZZ_CHECK(ids.insert(l.id).second);
        FUZZ_CHECK(w.landmark_index(l.id) >= 0);
        FUZZ_CHECK(in_box(l.position));
        FUZZ_CHECK(l.facing_rad > -kPi - kEps && l.facing_rad <= kPi + kEps);
        const int k = w.obstacle_index(l.obstacle);
        FUZZ_CHECK(k >= 0);
        FUZZ_CHECK(hostsim::obstacle_boundary_distance(w.obstacles[static_cast<size_t>(k)], l.position) <= 0.02 + kEps);
    }
    FUZZ_CHECK(one_line(hostsim::check_odometry_bounds(w, hostsim::OdometryBounds{})));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const bool trace = [] {
        const char *t = std::getenv("FUZZ_TRACE");
        return t != nullptr && t[0] == '1';
    }();
    const std::string text(reinterpret_cast<const char *>(data), size);
    try {
        const hostsim::World w = hostsim::parse_world(text, kSource);
        if (trace) {
            std::fprintf(stderr, "accepted: %zu obstacles, %zu landmarks\n", w.obstacles.size(), w.landmarks.size());
        }
        check_world(w);
    } catch (const hostsim::WorldError &e) {
        const std::string what = e.what();
        if (trace) {
            std::fprintf(stderr, "refused: %s\n", what.c_str());
        }
        FUZZ_CHECK(one_line(what));
        FUZZ_CHECK(what.compare(0, kSource.size() + 2, kSource + ": ") == 0);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "fuzz: parse_world threw %s, not WorldError: %s\n", typeid(e).name(), e.what());
        fuzz_fail(__FILE__, __LINE__, "parse_world throws WorldError only");
    }
    return 0;
}
