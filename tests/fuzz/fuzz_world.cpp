// fuzz_world.cpp — hostsim's world loader (world.hpp: parse_world, the entry point load_world
// reads a file into) on arbitrary text; world.dict gives libFuzzer the format's keys and JSON's
// tokens, the seed corpus the world suite and generated worlds.
//
// Checked: the loader either returns a world or throws WorldError, nothing else (no other
// exception, no crash, no leak, within libFuzzer's time and memory limits); the error is one
// line beginning with the source's name ("FILE: ELEMENT: PROBLEM"); a world it returns is what
// world.hpp promises: every number finite, radii and rates positive, 4..32 beams, polygons of at
// least 3 vertices counter-clockwise, landmark ids 0..65535 and distinct, each on an obstacle of
// the world within 2 cm of its contour, facing in (-π, π]; and the odometry check answers "" or
// one line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <set>
#include <string>
#include <typeinfo>

#include "fuzz_support.h"
#include "world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kSource = "fuzz.json";

bool finite(hostsim::Vec2 p)
{
    return std::isfinite(p.x) && std::isfinite(p.y);
}

bool one_line(const std::string &s)
{
    return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos;
}

void check_world(const hostsim::World &w)
{
    FUZZ_CHECK(finite(w.robot.start) && std::isfinite(w.robot.start_theta_rad));
    FUZZ_CHECK(w.robot.radius_m > 0.0 && std::isfinite(w.robot.radius_m));
    FUZZ_CHECK(w.robot.max_speed_m_s > 0.0 && std::isfinite(w.robot.max_speed_m_s));
    FUZZ_CHECK(w.robot.max_turn_rad_s > 0.0 && std::isfinite(w.robot.max_turn_rad_s));
    const hostsim::SensorSpec &s = w.sensors;
    FUZZ_CHECK(s.range_count >= 4 && s.range_count <= 32);
    FUZZ_CHECK(s.range_max_m > 0.0 && std::isfinite(s.range_max_m));
    FUZZ_CHECK(s.vision_range_m > 0.0 && std::isfinite(s.vision_range_m));
    FUZZ_CHECK(s.vision_half_angle_rad > 0.0 && s.vision_half_angle_rad <= kPi + 1e-12);
    FUZZ_CHECK(s.control_rate_hz > 0.0 && std::isfinite(s.control_rate_hz));
    const hostsim::NoiseSpec &n = w.noise;
    for (double v : {n.k_r_per_m, n.k_a_rad_per_m, n.range_noise_m, n.odom_trans_frac, n.odom_rot_frac,
                     n.odom_rot_per_m_rad, n.control_v_frac, n.control_omega_frac}) {
        FUZZ_CHECK(std::isfinite(v) && v >= 0.0);
    }
    for (const hostsim::Obstacle &o : w.obstacles) {
        FUZZ_CHECK(!o.id.empty());
        if (o.is_circle) {
            FUZZ_CHECK(finite(o.center) && o.radius_m > 0.0 && std::isfinite(o.radius_m));
        } else {
            FUZZ_CHECK(o.polygon.size() >= 3);
            for (const hostsim::Vec2 &p : o.polygon) {
                FUZZ_CHECK(finite(p));
            }
            FUZZ_CHECK(hostsim::polygon_signed_area(o.polygon) > 0.0);
        }
    }
    std::set<int> ids;
    for (const hostsim::Landmark &l : w.landmarks) {
        FUZZ_CHECK(l.id >= 0 && l.id <= 65535);
        FUZZ_CHECK(ids.insert(l.id).second);
        FUZZ_CHECK(w.landmark_index(l.id) >= 0);
        FUZZ_CHECK(finite(l.position));
        FUZZ_CHECK(l.facing_rad > -kPi - 1e-12 && l.facing_rad <= kPi + 1e-12);
        const int k = w.obstacle_index(l.obstacle);
        FUZZ_CHECK(k >= 0);
        FUZZ_CHECK(hostsim::obstacle_boundary_distance(w.obstacles[static_cast<size_t>(k)], l.position) <= 0.02 + 1e-9);
    }
    FUZZ_CHECK(one_line(hostsim::check_odometry_bounds(w, hostsim::OdometryBounds{})));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    try {
        const hostsim::World w = hostsim::parse_world(text, kSource);
        check_world(w);
    } catch (const hostsim::WorldError &e) {
        const std::string what = e.what();
        FUZZ_CHECK(one_line(what));
        FUZZ_CHECK(what.compare(0, kSource.size() + 2, kSource + ": ") == 0);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "fuzz: parse_world threw %s, not WorldError: %s\n", typeid(e).name(), e.what());
        fuzz_fail(__FILE__, __LINE__, "parse_world throws WorldError only");
    }
    return 0;
}
