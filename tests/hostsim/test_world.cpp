// test_world.cpp — loading and validating explore-world/1 files (hostsim/src/world.cpp, docs/DESIGN.md#world-files).
//
// 1. The world suite: every hostsim/worlds/*.json loads, and is what the suite promises (room wall
//    around everything, 1 m clearances, landmarks on boundaries that can be seen from free space
//    the robot can reach, the Figure 3 chain, the search target).
// 2. Every kind of bad file is refused with one line "FILE: ELEMENT: PROBLEM".
// 3. What loading does to good files: orientation, defaults and overrides, degrees to radians.
// 4. Hostile files: every limit and range refused with a line naming it and the value found;
//    files that are not world files (a directory, unreadable, empty, another encoding); the
//    sweep of the layout and contour checks gives the answers of checking every pair; and the
//    load time of large worlds, printed as a figure.
//
// Run with `--validate PATH...` (files or folders) it is a validator instead: it loads each world
// and prints "ok" or the error, failing if any world is refused.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "explore/config.h"
#include "world.hpp"

// cmocka last: it defines macros (fail, ...) that clash with the standard library's members.
// cmocka 1.1 declares its functions without extern "C" guards.
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
extern "C" {
#include <cmocka.h>
}

#ifndef EXPLORE_WORLDS_DIR
#error "EXPLORE_WORLDS_DIR must name hostsim/worlds (tests/hostsim/CMakeLists.txt sets it)"
#endif

namespace fs = std::filesystem;
using hostsim::Landmark;
using hostsim::Obstacle;
using hostsim::Vec2;
using hostsim::World;
using hostsim::WorldError;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------------
// Helpers.

void expect_near(double got, double want, double tol, const char *what) {
    if (!(std::fabs(got - want) <= tol)) {
        fail_msg("%s: got %.9g, want %.9g (tolerance %g)", what, got, want, tol);
    }
}

std::vector<fs::path> suite_files() {
    std::vector<fs::path> files;
    for (const auto &entry : fs::directory_iterator(EXPLORE_WORLDS_DIR)) {
        if (entry.is_regular_file() && entry.path().extension() == ".json") {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

World load_suite(const char *name) {
    const std::string path = std::string(EXPLORE_WORLDS_DIR) + "/" + name + ".json";
    try {
        return hostsim::load_world(path);
    } catch (const WorldError &e) {
        fail_msg("%s", e.what());
    }
    return World{};
}

/// A world's JSON from its parts; each test writes the part it breaks.
std::string doc(const std::string &robot, const std::string &obstacles, const std::string &landmarks,
                const std::string &extra = "") {
    return R"({"format": "explore-world/1", "name": "t", )" + extra + R"("robot": )" + robot +
           R"(, "obstacles": )" + obstacles + R"(, "landmarks": )" + landmarks + "}";
}

const char *const kRobot = R"({"start": [1, 1, 0], "radius": 0.2})";
const char *const kRoom = R"({"id": "walls", "kind": "opaque", "polygon": [[0,0],[10,0],[10,8],[0,8]]})";
const char *const kDesk = R"({"id": "desk", "kind": "transparent", "polygon": [[3,2],[5,2],[5,3],[3,3]]})";
const char *const kPillar = R"({"id": "pillar", "kind": "opaque", "circle": {"center": [8,5], "radius": 0.4}})";

std::string obstacles_with(const std::string &extra) {
    return std::string("[") + kRoom + ", " + kDesk + ", " + kPillar + (extra.empty() ? "" : ", " + extra) + "]";
}

const std::string kGoodLandmarks =
    R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 90},
        {"id": 2, "obstacle": "pillar", "position": [8, 5.4], "facing_deg": 90}])";

/// The one-line error parse_world gives for `text`, or "" if it accepts it.
std::string error_of(const std::string &text) {
    try {
        (void)hostsim::parse_world(text, "bad.json");
    } catch (const WorldError &e) {
        return e.what();
    }
    return "";
}

/// `text` must be refused with "bad.json: ELEMENT: ..." whose problem contains `problem`.
void expect_error(const std::string &text, const std::string &element, const std::string &problem) {
    const std::string msg = error_of(text);
    if (msg.empty()) {
        fail_msg("accepted a bad world; wanted \"bad.json: %s: ...%s...\"", element.c_str(), problem.c_str());
    }
    const std::string prefix = "bad.json: " + element + ": ";
    if (msg.rfind(prefix, 0) != 0 || msg.find(problem, prefix.size()) == std::string::npos ||
        msg.find('\n') != std::string::npos) {
        fail_msg("got     \"%s\"\nwanted  \"%s...%s...\"", msg.c_str(), prefix.c_str(), problem.c_str());
    }
}

/// The one-line error load_world gives for the file at `path`, or "" if it accepts it.
std::string error_of_file(const std::string &path) {
    try {
        (void)hostsim::load_world(path);
    } catch (const WorldError &e) {
        return e.what();
    }
    return "";
}

World parse_ok(const std::string &text) {
    try {
        return hostsim::parse_world(text, "good.json");
    } catch (const WorldError &e) {
        fail_msg("refused a good world: %s", e.what());
    }
    return World{};
}

// ---------------------------------------------------------------------------------------------
// Ground-truth visibility and reachability, computed independently of the simulator, to check
// the suite: a landmark is recognised within vision range and half-angle of its facing, with no
// opaque contour in between (paper §2: opaque obstacles occlude, transparent ones do not).

double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
Vec2 sub(Vec2 a, Vec2 b) { return Vec2{a.x - b.x, a.y - b.y}; }

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    const double d1 = cross(sub(b, a), sub(c, a)), d2 = cross(sub(b, a), sub(d, a));
    const double d3 = cross(sub(d, c), sub(a, c)), d4 = cross(sub(d, c), sub(b, c));
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 ab = sub(b, a);
    const double len2 = ab.x * ab.x + ab.y * ab.y;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - (a.x + t * ab.x), p.y - (a.y + t * ab.y));
}

bool occluded(const World &w, Vec2 from, Vec2 to) {
    for (const Obstacle &o : w.obstacles) {
        if (o.kind != hostsim::ObstacleKind::Opaque) {
            continue;
        }
        if (o.is_circle) {
            if (point_segment_distance(o.center, from, to) < o.radius_m) {
                return true;
            }
            continue;
        }
        const size_t n = o.polygon.size();
        for (size_t i = 0; i < n; ++i) {
            if (segments_cross(from, to, o.polygon[i], o.polygon[(i + 1) % n])) {
                return true;
            }
        }
    }
    return false;
}

bool sees(const World &w, const Landmark &l, Vec2 p) {
    const Vec2 d = sub(p, l.position);
    const double r = std::hypot(d.x, d.y);
    if (r < 1e-9 || r > w.sensors.vision_range_m) {
        return false;
    }
    const double off = std::remainder(std::atan2(d.y, d.x) - l.facing_rad, 2 * kPi);
    if (std::fabs(off) > w.sensors.vision_half_angle_rad) {
        return false;
    }
    // Stop 2 cm short of the landmark: it sits on a contour.
    const Vec2 end{l.position.x + 0.02 * d.x / r, l.position.y + 0.02 * d.y / r};
    return !occluded(w, p, end);
}

/// Free space on a 10 cm grid: cells whose robot disc clears every obstacle, and which of them
/// the robot can reach from its start.
struct Reach {
    double x0 = 0, y0 = 0, step = 0.1;
    size_t nx = 0, ny = 0;
    std::vector<char> free, reached;

    bool in(Vec2 p, size_t *ix, size_t *iy) const {
        const double fx = std::floor((p.x - x0) / step), fy = std::floor((p.y - y0) / step);
        if (fx < 0 || fy < 0 || fx >= static_cast<double>(nx) || fy >= static_cast<double>(ny)) {
            return false;
        }
        *ix = static_cast<size_t>(fx);
        *iy = static_cast<size_t>(fy);
        return true;
    }
    Vec2 centre(size_t ix, size_t iy) const {
        return Vec2{x0 + (static_cast<double>(ix) + 0.5) * step, y0 + (static_cast<double>(iy) + 0.5) * step};
    }
};

bool disc_free(const World &w, Vec2 p, double margin) {
    for (const Obstacle &o : w.obstacles) {
        const bool inside = hostsim::obstacle_contains(o, p);
        if (inside != o.encloses_start) {
            return false;
        }
        if (hostsim::obstacle_boundary_distance(o, p) < w.robot.radius_m + margin) {
            return false;
        }
    }
    return true;
}

Reach reach(const World &w) {
    Reach r;
    const Obstacle &room = w.obstacles[static_cast<size_t>(w.room_index())];
    double x1 = -1e9, y1 = -1e9;
    r.x0 = r.y0 = 1e9;
    for (const Vec2 &v : room.polygon) {
        r.x0 = std::min(r.x0, v.x);
        r.y0 = std::min(r.y0, v.y);
        x1 = std::max(x1, v.x);
        y1 = std::max(y1, v.y);
    }
    r.nx = static_cast<size_t>(std::ceil((x1 - r.x0) / r.step));
    r.ny = static_cast<size_t>(std::ceil((y1 - r.y0) / r.step));
    r.free.assign(r.nx * r.ny, 0);
    r.reached.assign(r.nx * r.ny, 0);
    for (size_t iy = 0; iy < r.ny; ++iy) {
        for (size_t ix = 0; ix < r.nx; ++ix) {
            r.free[iy * r.nx + ix] = disc_free(w, r.centre(ix, iy), 0.02) ? 1 : 0;
        }
    }
    size_t sx = 0, sy = 0;
    assert_true(r.in(w.robot.start, &sx, &sy));
    assert_true(r.free[sy * r.nx + sx]);
    std::deque<size_t> queue{sy * r.nx + sx};
    r.reached[sy * r.nx + sx] = 1;
    while (!queue.empty()) {
        const size_t c = queue.front();
        queue.pop_front();
        const size_t ix = c % r.nx, iy = c / r.nx;
        const size_t next[4] = {ix > 0 ? c - 1 : c, ix + 1 < r.nx ? c + 1 : c, iy > 0 ? c - r.nx : c,
                                iy + 1 < r.ny ? c + r.nx : c};
        for (const size_t k : next) {
            if (r.free[k] && !r.reached[k]) {
                r.reached[k] = 1;
                queue.push_back(k);
            }
        }
    }
    return r;
}

/// Points a boundary-following robot passes: the contour offset by radius + 15 cm into free space.
std::vector<Vec2> offset_contour(const World &w, const Obstacle &o) {
    const double off = w.robot.radius_m + 0.15;
    const double side = o.encloses_start ? -1.0 : 1.0;
    std::vector<Vec2> pts;
    if (o.is_circle) {
        const double rr = o.radius_m + off;
        const int n = static_cast<int>(std::ceil(2 * kPi * rr / 0.1));
        for (int i = 0; i < n; ++i) {
            const double a = 2 * kPi * i / n;
            pts.push_back(Vec2{o.center.x + rr * std::cos(a), o.center.y + rr * std::sin(a)});
        }
        return pts;
    }
    const size_t n = o.polygon.size();
    for (size_t i = 0; i < n; ++i) {
        const Vec2 a = o.polygon[i], b = o.polygon[(i + 1) % n];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        const Vec2 normal{side * (b.y - a.y) / len, -side * (b.x - a.x) / len};  // outward (CCW)
        for (double t = 0; t <= len; t += 0.1) {
            pts.push_back(Vec2{a.x + (b.x - a.x) * t / len + off * normal.x,
                               a.y + (b.y - a.y) * t / len + off * normal.y});
        }
    }
    return pts;
}

// ---------------------------------------------------------------------------------------------
// 1. The suite.

void test_every_suite_world_loads(void **) {
    const std::vector<fs::path> files = suite_files();
    assert_true(files.size() >= 6);
    for (const fs::path &f : files) {
        try {
            const World w = hostsim::load_world(f.string());
            assert_string_equal(w.file.c_str(), f.string().c_str());
            // The name in the file is the file's stem, so runs and files are easy to match.
            assert_string_equal(w.name.c_str(), f.stem().string().c_str());
        } catch (const WorldError &e) {
            fail_msg("%s", e.what());
        }
    }
    for (const char *name : {"fig5_room", "fig3_corridor", "office", "concave", "cluttered", "search"}) {
        assert_true(fs::exists(std::string(EXPLORE_WORLDS_DIR) + "/" + name + ".json"));
    }
}

/// What every suite world promises (hostsim/worlds/README.md).
void check_suite_world(const World &w) {
    print_message("checking %s\n", w.name.c_str());
    const int room_i = w.room_index();
    assert_true(room_i >= 0);
    const size_t room = static_cast<size_t>(room_i);
    assert_true(w.landmarks.size() <= 32);  // EXPLORE_MAX_LANDMARKS
    // 1 m between any two contours, the room wall included, so a 0.2 m robot passes anywhere.
    for (size_t i = 0; i < w.obstacles.size(); ++i) {
        for (size_t k = i + 1; k < w.obstacles.size(); ++k) {
            const double gap = hostsim::obstacle_contour_gap(w.obstacles[i], w.obstacles[k]);
            if (gap < 1.0 - 1e-9) {
                fail_msg("%s: %s and %s are %.3f m apart (< 1 m)", w.name.c_str(), w.obstacles[i].id.c_str(),
                         w.obstacles[k].id.c_str(), gap);
            }
        }
    }
    // Landmarks exactly on their contours (the loader allows 2 cm; the suite is exact).
    for (const Landmark &l : w.landmarks) {
        const Obstacle &o = w.obstacles[static_cast<size_t>(w.obstacle_index(l.obstacle))];
        if (hostsim::obstacle_boundary_distance(o, l.position) > 1e-3) {
            fail_msg("%s: landmark %d is off its contour", w.name.c_str(), l.id);
        }
    }
    // Every landmark is recognisable from somewhere the robot can reach, and no place sees more
    // landmarks at once than a sensor frame carries (sensor_frame_t.MAX_OBSERVATIONS = 16).
    const Reach r = reach(w);
    std::vector<bool> seen(w.landmarks.size(), false);
    for (size_t iy = 0; iy < r.ny; ++iy) {
        for (size_t ix = 0; ix < r.nx; ++ix) {
            if (!r.reached[iy * r.nx + ix] || (ix + iy) % 2 != 0) {
                continue;
            }
            size_t count = 0;
            for (size_t k = 0; k < w.landmarks.size(); ++k) {
                if (sees(w, w.landmarks[k], r.centre(ix, iy))) {
                    seen[k] = true;
                    ++count;
                }
            }
            assert_true(count <= 16);
        }
    }
    for (size_t k = 0; k < w.landmarks.size(); ++k) {
        if (!seen[k]) {
            fail_msg("%s: landmark %d is seen from nowhere the robot can reach", w.name.c_str(), w.landmarks[k].id);
        }
    }
    // Every obstacle can be circumnavigated: its free offset contour is all reachable.
    for (const Obstacle &o : w.obstacles) {
        for (const Vec2 &p : offset_contour(w, o)) {
            size_t ix = 0, iy = 0;
            if (!disc_free(w, p, 0.05) || !r.in(p, &ix, &iy)) {
                continue;
            }
            if (!r.reached[iy * r.nx + ix]) {
                fail_msg("%s: (%.2f, %.2f) beside %s is free but unreachable", w.name.c_str(), p.x, p.y,
                         o.id.c_str());
            }
        }
    }
    (void)room;
}

void test_suite_worlds_keep_their_promises(void **) {
    for (const fs::path &f : suite_files()) {
        check_suite_world(load_suite(f.stem().string().c_str()));
    }
}

size_t count_kind(const World &w, hostsim::ObstacleKind kind, bool circle) {
    size_t n = 0;
    for (const Obstacle &o : w.obstacles) {
        n += (o.kind == kind && o.is_circle == circle && !o.encloses_start) ? 1u : 0u;
    }
    return n;
}

size_t landmarks_on(const World &w, const std::string &obstacle) {
    size_t n = 0;
    for (const Landmark &l : w.landmarks) {
        n += l.obstacle == obstacle ? 1u : 0u;
    }
    return n;
}

void test_fig5_room(void **) {
    const World w = load_suite("fig5_room");
    const Obstacle &room = w.obstacles[static_cast<size_t>(w.room_index())];
    expect_near(std::fabs(hostsim::polygon_signed_area(room.polygon)), 140.0, 1e-9, "room area, m²");
    assert_true(w.obstacles.size() - 1 >= 5 && w.obstacles.size() - 1 <= 6);
    for (const Obstacle &o : w.obstacles) {
        if (!o.encloses_start) {
            assert_true(landmarks_on(w, o.id) >= 1 && landmarks_on(w, o.id) <= 3);
        }
    }
    assert_true(landmarks_on(w, room.id) >= 2);
    // Mixed shapes and kinds.
    assert_true(count_kind(w, hostsim::ObstacleKind::Opaque, true) + count_kind(w, hostsim::ObstacleKind::Transparent, true) >= 1);
    assert_true(count_kind(w, hostsim::ObstacleKind::Transparent, false) + count_kind(w, hostsim::ObstacleKind::Transparent, true) >= 1);
}

void test_fig3_corridor_chain(void **) {
    const World w = load_suite("fig3_corridor");
    assert_int_equal(w.landmarks.size(), 15);
    const Reach r = reach(w);
    std::vector<const Landmark *> chain;
    for (int id = 1; id <= 15; ++id) {
        const int k = w.landmark_index(id);
        assert_true(k >= 0);
        chain.push_back(&w.landmarks[static_cast<size_t>(k)]);
    }
    // Each landmark is in view together with the next from some reachable place.
    for (size_t k = 0; k + 1 < chain.size(); ++k) {
        bool both = false;
        for (size_t iy = 0; iy < r.ny && !both; ++iy) {
            for (size_t ix = 0; ix < r.nx && !both; ++ix) {
                const Vec2 p = r.centre(ix, iy);
                both = r.reached[iy * r.nx + ix] && sees(w, *chain[k], p) && sees(w, *chain[k + 1], p);
            }
        }
        if (!both) {
            fail_msg("landmarks %d and %d are never in view together", chain[k]->id, chain[k + 1]->id);
        }
    }
    // 15 is far from 1: no place sees both, by a wide margin.
    const double d = std::hypot(chain[14]->position.x - chain[0]->position.x,
                                chain[14]->position.y - chain[0]->position.y);
    assert_true(d > 4.0 * w.sensors.vision_range_m);
}

void test_office(void **) {
    const World w = load_suite("office");
    size_t transparent_desks = 0, opaque_shelves = 0;
    for (const Obstacle &o : w.obstacles) {
        transparent_desks += (o.id.rfind("desk", 0) == 0 && o.kind == hostsim::ObstacleKind::Transparent) ? 1u : 0u;
        opaque_shelves += (o.id.rfind("shelf", 0) == 0 && o.kind == hostsim::ObstacleKind::Opaque) ? 1u : 0u;
    }
    assert_true(transparent_desks >= 3);
    assert_true(opaque_shelves >= 2);
}

/// A landmark inside an obstacle's convex hull but outside the obstacle sits on an inner boundary.
bool inside_hull(const Obstacle &o, Vec2 p) {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Vec2 &v : o.polygon) {
        x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    }
    return p.x > x0 + 1e-6 && p.x < x1 - 1e-6 && p.y > y0 + 1e-6 && p.y < y1 - 1e-6;  // the shapes are rectilinear
}

void test_concave(void **) {
    const World w = load_suite("concave");
    size_t concave = 0, inner_landmarks = 0;
    for (const Obstacle &o : w.obstacles) {
        if (o.is_circle || o.encloses_start) {
            continue;
        }
        const size_t n = o.polygon.size();
        bool reflex = false;
        for (size_t i = 0; i < n; ++i) {
            reflex = reflex || cross(sub(o.polygon[i], o.polygon[(i + n - 1) % n]),
                                     sub(o.polygon[(i + 1) % n], o.polygon[i])) < 0;
        }
        concave += reflex ? 1u : 0u;
    }
    for (const Landmark &l : w.landmarks) {
        const Obstacle &o = w.obstacles[static_cast<size_t>(w.obstacle_index(l.obstacle))];
        inner_landmarks += (!o.encloses_start && inside_hull(o, l.position)) ? 1u : 0u;
    }
    assert_true(concave >= 4);
    assert_true(inner_landmarks >= 4);
}

void test_cluttered(void **) {
    const World w = load_suite("cluttered");
    assert_true(w.obstacles.size() - 1 >= 20);
    size_t with_landmarks = 0, transparent = 0, circles = 0;
    for (const Obstacle &o : w.obstacles) {
        if (o.encloses_start) {
            continue;
        }
        with_landmarks += landmarks_on(w, o.id) > 0 ? 1u : 0u;
        transparent += o.kind == hostsim::ObstacleKind::Transparent ? 1u : 0u;
        circles += o.is_circle ? 1u : 0u;
    }
    const size_t n = w.obstacles.size() - 1;
    assert_true(with_landmarks * 3 >= n && with_landmarks * 3 <= 2 * n);  // about half
    assert_true(transparent >= 4);
    assert_true(circles >= 5 && n - circles >= 5);
    assert_true(w.landmark_index(0) >= 0 && w.landmark_index(65535) >= 0);  // the id extremes
}

void test_search(void **) {
    // hostsim/worlds/README.md: search for 42 (present, hidden from the start), or for 99 (absent).
    const World w = load_suite("search");
    assert_true(w.landmark_index(42) >= 0);
    assert_true(w.landmark_index(99) < 0);
    const Landmark &target = w.landmarks[static_cast<size_t>(w.landmark_index(42))];
    assert_false(sees(w, target, w.robot.start));
}

// ---------------------------------------------------------------------------------------------
// 2. Bad files.

void test_good_base_world_loads(void **) {
    const World w = parse_ok(doc(kRobot, obstacles_with(""), kGoodLandmarks));
    assert_int_equal(w.obstacles.size(), 3);
    assert_int_equal(w.landmarks.size(), 2);
}

void test_malformed_json(void **) {
    expect_error("{\n  \"format\": \"explore-world/1\",\n  \"robot\": {\"start\": [1, 1, 0] \"radius\": 0.2}\n}",
                 "line 3, column 39", "malformed JSON: syntax error while parsing object - unexpected string literal");
    expect_error("", "file", "is empty");
    expect_error(" \n\t ", "file", "holds only white space");
    expect_error("\n\n  x", "line 3, column 3", "malformed JSON");
    expect_error("{\"format\": \"explore-world/1\", \"name\": \"t\",", "line 1, column 43", "unexpected end of input");
    expect_error(R"({"format": "explore-world/1", "x": 1e999})", "JSON", "number overflow");
    expect_error("[1, 2]", "top level", "must be a JSON object, got array");
}

void test_bad_format_tag(void **) {
    expect_error(R"({"format": "explore-world/2", "robot": {}})", "format",
                 "\"explore-world/2\" is not supported (expected \"explore-world/1\")");
    expect_error(R"({"format": 1})", "format", "1 is not supported");
    expect_error(R"({"robot": {}, "obstacles": [], "landmarks": []})", "top level",
                 "missing \"format\" (expected \"explore-world/1\")");
}

void test_unknown_keys(void **) {
    expect_error(doc(kRobot, obstacles_with(""), kGoodLandmarks, R"("obstacels": [], )"), "top level",
                 "unknown key \"obstacels\" (did you mean \"obstacles\"?)");
    expect_error(doc(R"({"start": [1, 1, 0], "radius": 0.2, "max_sped": 1})", obstacles_with(""), kGoodLandmarks),
                 "robot", "unknown key \"max_sped\" (did you mean \"max_speed\"?)");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "box", "kind": "opaque", "colour": "red",
                                               "polygon": [[6,6],[7,6],[7,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"box\"", "unknown key \"colour\"");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing": 90}])"),
                 "landmarks[0] (id 1)", "unknown key \"facing\" (did you mean \"facing_deg\"?)");
    expect_error(doc(kRobot, obstacles_with(""), kGoodLandmarks, R"("sensors": {"vision_rang": 5}, )"), "sensors",
                 "unknown key \"vision_rang\" (did you mean \"vision_range\"?)");
    expect_error(doc(kRobot, obstacles_with(""), kGoodLandmarks, R"("noise": {"k_r": 0.01, "kr": 0.02}, )"),
                 "noise", "unknown key \"kr\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "c", "kind": "opaque", "circle": {"centre": [6,6], "radius": 1}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"c\" circle", "unknown key \"centre\" (did you mean \"center\"?)");
}

void test_duplicate_json_key(void **) {
    expect_error(doc(kRobot, obstacles_with(R"({"id": "box", "kind": "opaque", "kind": "transparent",
                                               "polygon": [[6,6],[7,6],[7,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3]", "duplicate key \"kind\"");
    expect_error(doc(kRobot, obstacles_with(""), kGoodLandmarks, R"("name": "again", )"), "top level",
                 "duplicate key \"name\"");
}

void test_missing_and_ill_typed_fields(void **) {
    expect_error(doc(R"({"start": [1, 1, 0]})", obstacles_with(""), kGoodLandmarks), "robot", "missing \"radius\"");
    expect_error(doc(R"({"start": [1, 1], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "\"start\" must be [x, y, theta_deg]");
    expect_error(doc(R"({"start": [1, "one", 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "\"start\" y must be a number, got string \"one\"");
    expect_error(doc(R"({"start": [1, 1, 0], "radius": true})", obstacles_with(""), kGoodLandmarks), "robot",
                 "\"radius\" must be a number, got boolean");
    expect_error(R"({"format": "explore-world/1", "robot": {"start": [1, 1, 0], "radius": 0.2}, "landmarks": []})",
                 "top level", "missing \"obstacles\"");
    expect_error(doc(kRobot, obstacles_with(R"({"kind": "opaque", "polygon": [[6,6],[7,6],[7,7]]})"), kGoodLandmarks),
                 "obstacles[3]", "missing \"id\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "box", "kind": "opaque"})"), kGoodLandmarks),
                 "obstacles[3] \"box\"", "needs a shape");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "box", "kind": "opaque", "polygon": [[6,6],[7,6],[7,7]],
                                               "circle": {"center": [6, 6], "radius": 1}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"box\"", "has both \"polygon\" and \"circle\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "box", "kind": "opaque", "polygon": [[6,6],[7,6,1],[7,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"box\"", "polygon vertex 1 must be [x, y] in metres");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "desk", "position": [4, 3]}])"),
                 "landmarks[0] (id 1)", "missing \"facing_deg\"");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": "one", "obstacle": "desk", "position": [4, 3], "facing_deg": 90}])"),
                 "landmarks[0]", "\"id\" must be an integer in 0..65535, got string");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": 1.5, "obstacle": "desk", "position": [4, 3], "facing_deg": 90}])"),
                 "landmarks[0]", "\"id\" must be an integer in 0..65535, got number 1.5");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": 70000, "obstacle": "desk", "position": [4, 3], "facing_deg": 90}])"),
                 "landmarks[0]", "\"id\" must be an integer in 0..65535, got 70000");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": -1, "obstacle": "desk", "position": [4, 3], "facing_deg": 90}])"),
                 "landmarks[0]", "\"id\" must be an integer in 0..65535, got -1");
    expect_error(doc(kRobot, obstacles_with(""), R"({"id": 1})"), "landmarks", "must be an array, got object");
}

void test_unknown_kind(void **) {
    expect_error(doc(kRobot, obstacles_with(R"({"id": "glass", "kind": "translucent", "polygon": [[6,6],[7,6],[7,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"glass\"", "unknown kind \"translucent\"; expected \"opaque\" or \"transparent\"");
}

void test_too_few_vertices(void **) {
    expect_error(doc(kRobot, obstacles_with(R"({"id": "desk2", "kind": "opaque", "polygon": [[6,6],[7,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"desk2\"", "polygon has 2 vertices, needs at least 3");
    // A closing repeat of the first vertex does not count.
    expect_error(doc(kRobot, obstacles_with(R"({"id": "desk2", "kind": "opaque", "polygon": [[6,6],[7,6],[6,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"desk2\"", "polygon has 2 vertices, needs at least 3");
}

void test_degenerate_contours(void **) {
    // Self-intersecting: a bow tie.
    expect_error(doc(kRobot, obstacles_with(R"({"id": "tie", "kind": "opaque", "polygon": [[6,5],[7,6],[7,5],[6,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"tie\"", "contour is self-intersecting: edge 0 (6, 5)-(7, 6) meets edge 2 (7, 5)-(6, 6)");
    // A vertex touching a non-adjacent edge is not simple either.
    expect_error(doc(kRobot, obstacles_with(R"({"id": "pinch", "kind": "opaque",
                                               "polygon": [[5,5],[7,5],[6,6],[7,7],[5,7],[7,5.0005]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"pinch\"", "contour is self-intersecting");
    // Folding back along itself: the edge after the spike starts on the edge before it.
    expect_error(doc(kRobot, obstacles_with(R"({"id": "spike", "kind": "opaque", "polygon": [[5,5],[7,5],[7,6],[7,5.5],[5,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"spike\"", "contour is self-intersecting: edge 1 (7, 5)-(7, 6) meets edge 3 (7, 5.5)-(5, 6)");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "flat", "kind": "opaque", "polygon": [[5,5],[6,5],[7,5]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"flat\"", "contour has zero area");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "dup", "kind": "opaque", "polygon": [[5,5],[6,5],[6,5],[6,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"dup\"", "polygon edge from vertex 1 (6, 5) to vertex 2 (6, 5) is 0 m long");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "dot", "kind": "opaque", "circle": {"center": [6,6], "radius": 0}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"dot\" circle", "\"radius\" must be in [0.01, 1000] m, got 0");
    expect_error(doc(R"({"start": [1, 1, 0], "radius": -0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "\"radius\" must be in [0.05, 2] m, got -0.2");
}

void test_obstacle_layout(void **) {
    expect_error(doc(kRobot, obstacles_with(R"({"id": "desk", "kind": "opaque", "polygon": [[6,6],[7,6],[7,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"desk\"", "duplicate obstacle id (obstacles[1] has it too)");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "over", "kind": "opaque", "polygon": [[4,2.5],[6,2.5],[6,4]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"over\"", "touches or crosses obstacles[1] \"desk\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "inner", "kind": "opaque", "circle": {"center": [8,5], "radius": 0.1}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"inner\"", "lies inside obstacles[2] \"pillar\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "outside", "kind": "opaque", "polygon": [[11,1],[12,1],[12,2]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"outside\"", "lies outside the room wall obstacles[0] \"walls\"");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "shelf", "kind": "opaque", "polygon": [[9,6],[10,6],[10,7],[9,7]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"shelf\"", "touches or crosses the room wall obstacles[0] \"walls\"");
}

void test_landmark_checks(void **) {
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "desk", "position": [4, 3.1], "facing_deg": 90}])"),
                 "landmarks[0] (id 1)",
                 "position (4, 3.1) is 0.1 m from the boundary of obstacles[1] \"desk\" (a landmark sits on its "
                 "obstacle's boundary, within 0.02 m)");
    // 1.5 cm off is within the tolerance.
    parse_ok(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "desk", "position": [4, 3.015], "facing_deg": 90}])"));
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "pillar", "position": [8, 5], "facing_deg": 90}])"),
                 "landmarks[0] (id 1)", "position (8, 5) is 0.4 m from the boundary of obstacles[2] \"pillar\"");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 90},
                         {"id": 1, "obstacle": "pillar", "position": [8, 5.4], "facing_deg": 90}])"),
                 "landmarks[1] (id 1)", "duplicate landmark id 1 (landmarks[0] has it too)");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "sofa", "position": [4, 3], "facing_deg": 90}])"),
                 "landmarks[0] (id 1)", "unknown obstacle \"sofa\"");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 270}])"),
                 "landmarks[0] (id 1)",
                 "facing 270° points into obstacles[1] \"desk\"; a landmark faces out of its obstacle (the "
                 "boundary's normal there is 90°)");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 0}])"),
                 "landmarks[0] (id 1)", "facing 0° points along the boundary of obstacles[1] \"desk\"");
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "pillar", "position": [8, 4.6], "facing_deg": 45}])"),
                 "landmarks[0] (id 1)", "facing 45° points into obstacles[2] \"pillar\"");
    // On the room wall, out means into the room.
    expect_error(doc(kRobot, obstacles_with(""),
                     R"([{"id": 1, "obstacle": "walls", "position": [10, 4], "facing_deg": 0}])"),
                 "landmarks[0] (id 1)",
                 "facing 0° points out of the room through obstacles[0] \"walls\"; a landmark faces into the room "
                 "(the boundary's normal there is 180°)");
    parse_ok(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "walls", "position": [10, 4], "facing_deg": 150}])"));
    // At a convex corner any direction between the two edge normals is out.
    parse_ok(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "desk", "position": [5, 3], "facing_deg": 45}])"));
}

void test_start_checks(void **) {
    expect_error(doc(R"({"start": [4, 2.5, 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "start (4, 2.5) is inside obstacles[1] \"desk\"");
    expect_error(doc(R"({"start": [8.1, 5, 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "start (8.1, 5) is inside obstacles[2] \"pillar\"");
    expect_error(doc(R"({"start": [4, 3.1, 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "robot disc (radius 0.2 m) at start (4, 3.1) overlaps obstacles[1] \"desk\" (its contour is 0.1 m away)");
    expect_error(doc(R"({"start": [0.1, 1, 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "robot disc (radius 0.2 m) at start (0.1, 1) touches the room wall obstacles[0] \"walls\"");
    expect_error(doc(R"({"start": [-1, 1, 0], "radius": 0.2})", obstacles_with(""), kGoodLandmarks), "robot",
                 "start (-1, 1) is outside the room wall obstacles[0] \"walls\"");
    // A round room: the circle that holds the start is its wall.
    const World round = parse_ok(doc(kRobot,
                                     R"([{"id": "tower", "kind": "opaque", "circle": {"center": [2, 2], "radius": 6}},
                                         {"id": "box", "kind": "opaque", "polygon": [[3,3],[4,3],[4,4],[3,4]]}])",
                                     R"([{"id": 1, "obstacle": "tower", "position": [8, 2], "facing_deg": 180},
                                         {"id": 2, "obstacle": "box", "position": [4, 3.5], "facing_deg": 0}])"));
    assert_int_equal(round.room_index(), 0);
    expect_error(doc(kRobot, R"([{"id": "tower", "kind": "opaque", "circle": {"center": [2, 2], "radius": 6}}])",
                     R"([{"id": 1, "obstacle": "tower", "position": [8, 2], "facing_deg": 0}])"),
                 "landmarks[0] (id 1)", "facing 0° points out of the room through obstacles[0] \"tower\"");
    // Without a room wall the world is open, and the start need only be clear.
    const World open = parse_ok(doc(R"({"start": [-1, 1, 0], "radius": 0.2})", std::string("[") + kDesk + ", " + kPillar + "]",
                                    kGoodLandmarks));
    assert_int_equal(open.room_index(), -1);
}

void test_sensor_and_noise_ranges(void **) {
    const auto with = [](const char *extra) { return doc(kRobot, obstacles_with(""), kGoodLandmarks, extra); };
    expect_error(with(R"("sensors": {"range_count": 3}, )"), "sensors", "\"range_count\" must be an integer in 4..32, got 3");
    expect_error(with(R"("sensors": {"range_count": 33}, )"), "sensors", "\"range_count\" must be an integer in 4..32, got 33");
    expect_error(with(R"("sensors": {"range_count": 8.5}, )"), "sensors", "\"range_count\" must be an integer in 4..32");
    expect_error(with(R"("sensors": {"range_count": 18446744073709551615}, )"), "sensors",
                 "\"range_count\" must be an integer in 4..32, got 18446744073709551615");
    expect_error(with(R"("sensors": {"vision_half_angle_deg": 0}, )"), "sensors",
                 "\"vision_half_angle_deg\" must be in (0, 180]°, got 0");
    expect_error(with(R"("sensors": {"vision_half_angle_deg": 181}, )"), "sensors",
                 "\"vision_half_angle_deg\" must be in (0, 180]°, got 181");
    expect_error(with(R"("sensors": {"vision_range": -6}, )"), "sensors", "\"vision_range\" must be in [0.1, 30] m, got -6");
    expect_error(with(R"("sensors": {"range_max": 0}, )"), "sensors", "\"range_max\" must be in [0.1, 65.535] m, got 0");
    expect_error(with(R"("sensors": {"range_max": 70}, )"), "sensors", "\"range_max\" must be in [0.1, 65.535] m, got 70");
    expect_error(with(R"("sensors": {"control_rate_hz": 0}, )"), "sensors", "\"control_rate_hz\" must be in [1, 100] Hz, got 0");
    expect_error(with(R"("sensors": [], )"), "sensors", "must be an object, got array");
    expect_error(with(R"("noise": {"k_r": -0.01}, )"), "noise", "\"k_r\" must be in [0, 1] /m, got -0.01");
    expect_error(with(R"("noise": {"control_v_frac": 1.0}, )"), "noise", "\"control_v_frac\" must be in [0, 1), got 1");
    expect_error(with(R"("noise": {"odom_rot_frac": "small"}, )"), "noise", "\"odom_rot_frac\" must be a number, got string");
    parse_ok(with(R"("sensors": {"vision_half_angle_deg": 180, "range_count": 32}, "noise": {"k_r": 0}, )"));
}

void test_load_world_errors_name_the_file(void **) {
    try {
        (void)hostsim::load_world("/nonexistent/dir/x.json");
        fail_msg("loaded a file that does not exist");
    } catch (const WorldError &e) {
        assert_string_equal(e.what(), "/nonexistent/dir/x.json: file: cannot open (No such file or directory)");
    }
    const fs::path tmp = fs::temp_directory_path() / "explore_test_world_bad.json";
    {
        std::FILE *f = std::fopen(tmp.string().c_str(), "w");
        assert_non_null(f);
        std::fputs(R"({"format": "explore-world/1", "robot": {"start": [1, 1, 0], "radius": 0.2},
  "obstacles": [{"id": "desk", "kind": "opaque", "polygon": [[3, 2], [5, 2]]}], "landmarks": []})", f);
        std::fclose(f);
    }
    try {
        (void)hostsim::load_world(tmp.string());
        fail_msg("loaded a bad file");
    } catch (const WorldError &e) {
        const std::string want = tmp.string() + ": obstacles[0] \"desk\": polygon has 2 vertices, needs at least 3";
        assert_string_equal(e.what(), want.c_str());
    }
    fs::remove(tmp);
}

// ---------------------------------------------------------------------------------------------
// 3. What loading does.

void test_polygons_become_counter_clockwise(void **) {
    // The desk clockwise, the room clockwise: both come out counter-clockwise, same vertices.
    const World w = parse_ok(doc(kRobot,
                                 R"([{"id": "walls", "kind": "opaque", "polygon": [[0,0],[0,8],[10,8],[10,0]]},
                                     {"id": "desk", "kind": "transparent", "polygon": [[3,2],[3,3],[5,3],[5,2],[3,2]]}])",
                                 R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 90}])"));
    for (const Obstacle &o : w.obstacles) {
        assert_true(hostsim::polygon_signed_area(o.polygon) > 0);
    }
    expect_near(hostsim::polygon_signed_area(w.obstacles[0].polygon), 80.0, 1e-12, "room area");
    const std::vector<Vec2> &desk = w.obstacles[1].polygon;
    assert_int_equal(desk.size(), 4);  // closing repeat dropped
    const double want[4][2] = {{5, 2}, {5, 3}, {3, 3}, {3, 2}};
    for (size_t i = 0; i < 4; ++i) {
        expect_near(desk[i].x, want[i][0], 0, "desk x");
        expect_near(desk[i].y, want[i][1], 0, "desk y");
    }
    assert_true(w.obstacles[0].encloses_start);
    assert_false(w.obstacles[1].encloses_start);
    assert_int_equal(w.room_index(), 0);
    assert_true(w.obstacles[1].kind == hostsim::ObstacleKind::Transparent);
    // Already counter-clockwise: untouched.
    const World w2 = parse_ok(doc(kRobot, obstacles_with(""), kGoodLandmarks));
    expect_near(w2.obstacles[1].polygon[0].x, 3, 0, "desk x0");
    expect_near(w2.obstacles[1].polygon[1].x, 5, 0, "desk x1");
}

void test_defaults_when_absent(void **) {
    const World w = parse_ok(doc(kRobot, obstacles_with(""), kGoodLandmarks));
    const hostsim::SensorSpec s;
    const hostsim::NoiseSpec n;
    const hostsim::RobotSpec r;
    expect_near(w.sensors.vision_range_m, s.vision_range_m, 0, "vision range");
    expect_near(w.sensors.vision_half_angle_rad, s.vision_half_angle_rad, 0, "half angle");
    assert_int_equal(w.sensors.range_count, s.range_count);
    expect_near(w.sensors.range_max_m, s.range_max_m, 0, "range max");
    expect_near(w.sensors.control_rate_hz, s.control_rate_hz, 0, "rate");
    expect_near(w.noise.k_r_per_m, n.k_r_per_m, 0, "k_r");
    expect_near(w.noise.k_a_rad_per_m, n.k_a_rad_per_m, 0, "k_a");
    expect_near(w.noise.control_omega_frac, n.control_omega_frac, 0, "omega frac");
    expect_near(w.robot.max_speed_m_s, r.max_speed_m_s, 0, "max speed");
    expect_near(w.robot.max_turn_rad_s, r.max_turn_rad_s, 0, "max turn");
    assert_string_equal(w.name.c_str(), "t");
    assert_string_equal(w.file.c_str(), "");
    // Without "name", the source's stem names the world.
    const World unnamed = hostsim::parse_world(
        R"({"format": "explore-world/1", "robot": {"start": [1, 1, 0], "radius": 0.2}, "obstacles": [], "landmarks": []})",
        "some/dir/my_world.json");
    assert_string_equal(unnamed.name.c_str(), "my_world");
}

void test_overrides_and_units(void **) {
    const World w = parse_ok(doc(
        R"({"start": [1.5, 2.5, 90], "radius": 0.25, "max_speed": 0.8, "max_turn_deg_s": 60})", obstacles_with(""),
        R"([{"id": 7, "obstacle": "desk", "position": [4, 3], "facing_deg": 90},
            {"id": 65535, "obstacle": "pillar", "position": [8, 4.6], "facing_deg": -90},
            {"id": 0, "obstacle": "pillar", "position": [7.6, 5], "facing_deg": 540}])",
        R"("sensors": {"vision_range": 5, "vision_half_angle_deg": 45, "range_count": 24, "range_max": 4.5,
                       "control_rate_hz": 20},
           "noise": {"k_r": 0.02, "k_a_deg": 3, "range_noise": 0.03, "odom_trans_frac": 0.04,
                     "odom_rot_frac": 0.05, "odom_rot_per_m_deg": 1.5, "control_v_frac": 0.1,
                     "control_omega_frac": 0.2}, )"));
    expect_near(w.robot.start.x, 1.5, 0, "start x");
    expect_near(w.robot.start.y, 2.5, 0, "start y");
    expect_near(w.robot.start_theta_rad, kPi / 2, 1e-12, "start theta, rad");
    expect_near(w.robot.radius_m, 0.25, 0, "radius");
    expect_near(w.robot.max_speed_m_s, 0.8, 0, "max speed");
    expect_near(w.robot.max_turn_rad_s, 60 * kDeg, 1e-12, "max turn, rad/s");
    expect_near(w.sensors.vision_range_m, 5, 0, "vision range");
    expect_near(w.sensors.vision_half_angle_rad, 45 * kDeg, 1e-12, "half angle, rad");
    assert_int_equal(w.sensors.range_count, 24);
    expect_near(w.sensors.range_max_m, 4.5, 0, "range max");
    expect_near(w.sensors.control_rate_hz, 20, 0, "rate");
    expect_near(w.noise.k_r_per_m, 0.02, 0, "k_r");
    expect_near(w.noise.k_a_rad_per_m, 3 * kDeg, 1e-12, "k_a, rad/m");
    expect_near(w.noise.range_noise_m, 0.03, 0, "range noise");
    expect_near(w.noise.odom_trans_frac, 0.04, 0, "odom trans");
    expect_near(w.noise.odom_rot_frac, 0.05, 0, "odom rot");
    expect_near(w.noise.odom_rot_per_m_rad, 1.5 * kDeg, 1e-12, "odom rot per m, rad/m");
    expect_near(w.noise.control_v_frac, 0.1, 0, "control v");
    expect_near(w.noise.control_omega_frac, 0.2, 0, "control omega");
    // Facings in radians, wrapped to (-pi, pi].
    expect_near(w.landmarks[0].facing_rad, kPi / 2, 1e-12, "facing 90°");
    expect_near(w.landmarks[1].facing_rad, -kPi / 2, 1e-12, "facing -90°");
    expect_near(w.landmarks[2].facing_rad, kPi, 1e-12, "facing 540°");
    assert_int_equal(w.landmarks[1].id, 65535);
    assert_int_equal(w.landmarks[2].id, 0);
    assert_string_equal(w.landmarks[1].obstacle.c_str(), "pillar");
    assert_int_equal(w.landmark_index(65535), 1);
    assert_int_equal(w.obstacle_index("pillar"), 2);
    assert_int_equal(w.obstacle_index("sofa"), -1);
    const Obstacle &pillar = w.obstacles[2];
    assert_true(pillar.is_circle);
    expect_near(pillar.center.x, 8, 0, "pillar x");
    expect_near(pillar.radius_m, 0.4, 0, "pillar r");
}

void test_geometry_helpers(void **) {
    Obstacle c;
    c.is_circle = true;
    c.center = Vec2{1, 1};
    c.radius_m = 1;
    Vec2 q;
    expect_near(hostsim::obstacle_boundary_distance(c, Vec2{4, 1}, &q), 2, 1e-12, "circle distance");
    expect_near(q.x, 2, 1e-12, "nearest x");
    assert_true(hostsim::obstacle_contains(c, Vec2{1.5, 1}));
    Obstacle p;
    p.polygon = {{3, 0}, {5, 0}, {5, 2}, {3, 2}};
    expect_near(hostsim::obstacle_contour_gap(c, p), 1, 1e-12, "circle-box gap");
    Obstacle big;
    big.polygon = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
    expect_near(hostsim::obstacle_contour_gap(big, p), 5, 1e-12, "box inside room gap");
    Obstacle c2 = c;
    c2.center = Vec2{1.2, 1};
    c2.radius_m = 0.5;
    expect_near(hostsim::obstacle_contour_gap(c, c2), 0.3, 1e-12, "nested circles gap");
}


// ---------------------------------------------------------------------------------------------
// 4. Hostile files.

static_assert(hostsim::kMaxLandmarks == EXPLORE_MAX_LANDMARKS, "the loader refuses what the core cannot hold");

/// A file under the temporary directory (named after this process, so that test runs side by
/// side do not meet), removed at the end of the test.
struct TempPath {
    fs::path path;
    explicit TempPath(const std::string &name)
        : path(fs::temp_directory_path() / ("explore_test_world_" + std::to_string(::getpid()) + "_" + name)) {}
    TempPath(const std::string &name, const std::string &bytes) : TempPath(name) {
        std::FILE *f = std::fopen(path.string().c_str(), "wb");
        assert_non_null(f);
        assert_int_equal(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
        assert_int_equal(std::fclose(f), 0);
    }
    ~TempPath() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string str() const { return path.string(); }
};

/// load_world(path) must be refused with exactly `want`.
void expect_load_error(const std::string &path, const std::string &want) {
    try {
        (void)hostsim::load_world(path);
    } catch (const WorldError &e) {
        if (want != e.what()) {
            fail_msg("got     \"%s\"\nwanted  \"%s\"", e.what(), want.c_str());
        }
        return;
    }
    fail_msg("loaded %s; wanted \"%s\"", path.c_str(), want.c_str());
}

std::string good_world() { return doc(kRobot, obstacles_with(""), kGoodLandmarks); }

void test_files_that_are_not_worlds(void **) {
    expect_load_error("/nonexistent/dir/x.json", "/nonexistent/dir/x.json: file: cannot open (No such file or directory)");
    const TempPath plain("plain.json", good_world());
    (void)hostsim::load_world(plain.str());
    expect_load_error(plain.str() + "/x.json", plain.str() + "/x.json: file: cannot open (Not a directory)");
    const TempPath dir("dir");
    assert_true(fs::create_directory(dir.path));
    expect_load_error(dir.str(), dir.str() + ": file: is a directory, not a world file");
    // /proc/self/mem opens, but reading it at offset 0 fails: nothing is mapped there.
    expect_load_error("/proc/self/mem", "/proc/self/mem: file: cannot read (Input/output error)");
    const TempPath empty("empty.json", "");
    expect_load_error(empty.str(), empty.str() + ": file: is empty");
    const TempPath blank("blank.json", "\n  \n");
    expect_load_error(blank.str(), blank.str() + ": file: holds only white space");
    // One byte over the limit: refused by its size, unread (the file is sparse).
    const TempPath big("big.json", "");
    fs::resize_file(big.path, hostsim::kMaxWorldFileBytes + 1);
    expect_load_error(big.str(), big.str() + ": file: is 16777217 bytes, more than the limit of 16777216 (16 MiB)");
    // At the limit it is read, and refused for what it holds (zero bytes are not JSON).
    fs::resize_file(big.path, hostsim::kMaxWorldFileBytes);
    const std::string msg = error_of_file(big.str());
    assert_true(msg.rfind(big.str() + ": line 1, column 1: malformed JSON", 0) == 0);
    // A stream without a size is read up to one byte past the limit.
    expect_load_error("/dev/zero", "/dev/zero: file: is more than 16777216 bytes, the limit (16 MiB)");
    // Text handed to parse_world has the same limit.
    expect_error(std::string(hostsim::kMaxWorldFileBytes + 1, ' '), "file",
                 "is 16777217 bytes, more than the limit of 16777216 (16 MiB)");
}

void test_byte_order_marks(void **) {
    // A UTF-8 byte order mark at the start is skipped, by load_world and parse_world alike
    // (tools/explore_tools/world.py reads such files the same way).
    const std::string bom = "\xEF\xBB\xBF";
    const World plain = parse_ok(good_world());
    const World marked = parse_ok(bom + good_world());
    assert_int_equal(marked.obstacles.size(), plain.obstacles.size());
    assert_int_equal(marked.landmarks.size(), plain.landmarks.size());
    assert_string_equal(marked.name.c_str(), plain.name.c_str());
    const TempPath file("bom.json", bom + good_world());
    assert_int_equal(hostsim::load_world(file.str()).landmarks.size(), plain.landmarks.size());
    // Positions count from the character after it.
    expect_error(bom + "{\n  x", "line 2, column 3", "malformed JSON");
    // Only at the start.
    expect_error(" " + bom + good_world(), "line 1, column 2", "malformed JSON");
    expect_error(bom, "file", "holds only a UTF-8 byte order mark");
    // The other marks: not UTF-8.
    expect_error(std::string("\xFF\xFE{\0", 4), "file", "is UTF-16 (byte order mark FF FE); a world file is UTF-8");
    expect_error(std::string("\xFE\xFF\0{", 4), "file", "is UTF-16 (byte order mark FE FF); a world file is UTF-8");
    expect_error(std::string("\xFF\xFE\0\0{\0\0\0", 8), "file", "is UTF-32 (byte order mark FF FE 00 00)");
    expect_error(std::string("\0\0\xFE\xFF\0\0\0{", 8), "file", "is UTF-32 (byte order mark 00 00 FE FF)");
}

std::string nested(size_t depth, char open = '[', char close = ']') {
    return std::string(depth, open) + std::string(depth, close);
}

long peak_rss_kb() {
    struct rusage u;
    assert_int_equal(getrusage(RUSAGE_SELF, &u), 0);
    return u.ru_maxrss;
}

void test_nesting_depth(void **) {
    const std::string head = R"({"format": "explore-world/1", "description": )";  // 45 characters
    // 64 levels (the top-level object and 63 arrays) parse: the file is refused for what it holds.
    expect_error(head + nested(63) + "}", "top level", "\"description\" must be a string, got array");
    // 65: refused where the 65th level opens, the 64th '['.
    expect_error(head + nested(64) + "}", "line 1, column 109", "arrays and objects nested more than 64 deep (the limit)");
    std::string objects;
    for (int i = 0; i < 64; ++i) {
        objects += "{\"a\": ";
    }
    expect_error(objects + "1" + std::string(64, '}'), "top level", "missing \"format\"");  // 64 objects parse
    expect_error("{\"a\": " + objects + "1" + std::string(65, '}'), "line 1, column 385",
                 "arrays and objects nested more than 64 deep (the limit)");
    // Brackets inside strings are text.
    expect_error(head + "\"" + nested(1000) + "\\\"]]\", \"x\": " + nested(70) + "}", "line 1, column 2122",
                 "nested more than 64 deep");
    // The hostile file: 400 KB of arrays nested 200,000 deep is refused at once, its tree never built.
    const long rss0 = peak_rss_kb();
    const auto t0 = std::chrono::steady_clock::now();
    expect_error(nested(200000), "line 1, column 65", "arrays and objects nested more than 64 deep (the limit)");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_message("arrays nested 200000 deep (400 KB): refused in %.4f s, peak RSS +%ld KB\n", s, peak_rss_kb() - rss0);
}

void test_count_limits(void **) {
    // Obstacles: refused by their count before any is read.
    std::string many = "[{}";
    for (size_t i = 1; i <= hostsim::kMaxObstacles; ++i) {
        many += ",{}";
    }
    expect_error(doc(kRobot, many + "]", "[]"), "obstacles", "50001 obstacles, more than the limit of 50000");
    // Vertices of one polygon: 1000 make a valid room (a regular 1000-gon), 1001 are refused.
    const auto ngon = [](size_t n) {
        std::string p = "[";
        for (size_t i = 0; i < n; ++i) {
            char v[64];
            const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
            std::snprintf(v, sizeof v, "%s[%.17g, %.17g]", i ? ", " : "", 50 * std::cos(a), 50 * std::sin(a));
            p += v;
        }
        return p + "]";
    };
    const World round = parse_ok(doc(kRobot, R"([{"id": "hall", "kind": "opaque", "polygon": )" + ngon(1000) + "}]", "[]"));
    assert_int_equal(round.obstacles[0].polygon.size(), 1000);
    expect_error(doc(kRobot, R"([{"id": "hall", "kind": "opaque", "polygon": )" + ngon(1001) + "}]", "[]"),
                 "obstacles[0] \"hall\"", "polygon has 1001 vertices, more than the limit of 1000");
    // Vertices in all, counted before any obstacle is read: 250 polygons of 1000 pass the count
    // (and are then refused for their contents), 251 do not.
    std::string zeros = "[[0,0]";
    for (size_t i = 1; i < hostsim::kMaxPolygonVertices; ++i) {
        zeros += ",[0,0]";
    }
    zeros += "]";
    const auto polygons = [&zeros](size_t n) {
        std::string o = "[";
        for (size_t i = 0; i < n; ++i) {
            o += std::string(i ? ", " : "") + R"({"id": "p)" + std::to_string(i) + R"(", "kind": "opaque", "polygon": )" +
                 zeros + "}";
        }
        return o + "]";
    };
    expect_error(doc(kRobot, polygons(250), "[]"), "obstacles[0] \"p0\"", "is 0 m long");
    expect_error(doc(kRobot, polygons(251), "[]"), "obstacles", "251000 polygon vertices in all, more than the limit of 250000");
    // Landmarks: the explorer's capacity, 32.
    const auto on_wall = [](size_t n) {
        std::string l = "[";
        for (size_t i = 0; i < n; ++i) {
            char v[128];
            std::snprintf(v, sizeof v, R"(%s{"id": %zu, "obstacle": "walls", "position": [%.2f, 0], "facing_deg": 90})",
                          i ? ", " : "", i, 0.25 + 0.3 * static_cast<double>(i));
            l += v;
        }
        return l + "]";
    };
    assert_int_equal(parse_ok(doc(kRobot, obstacles_with(""), on_wall(32))).landmarks.size(), 32);
    expect_error(doc(kRobot, obstacles_with(""), on_wall(33)), "landmarks",
                 "33 landmarks, more than the explorer can hold (32, EXPLORE_MAX_LANDMARKS): the run could not "
                 "classify them all");
    // Pairs whose bounding boxes meet, counted before they are tested one by one: 1500 long
    // diagonal bars side by side (1.4 mm apart, none touching) meet in 1,125,750 pairs.
    std::string bars = R"([{"id": "walls", "kind": "opaque", "polygon": [[-5,-5],[400,-5],[400,110],[-5,110]]})";
    for (int i = 0; i < 1500; ++i) {
        char b[160];
        const double x = 1 + i * 0.0135;
        std::snprintf(b, sizeof b, R"(, {"id": "bar%d", "kind": "opaque", "polygon": [[%.4f,0],[%.4f,0],[%.4f,100],[%.4f,100]]})", i,
                      x, x + 0.011, x + 100.011, x + 100);
        bars += b;
    }
    expect_error(doc(R"({"start": [-4, 50, 0], "radius": 0.2})", bars + "]", "[]"), "obstacles",
                 "more than 1000000 pairs of obstacles whose bounding boxes meet, the limit (long obstacles side by "
                 "side: split them)");
    // The same within one polygon: a zigzag of 1000 long edges side by side.
    std::string zigzag = R"([{"id": "zig", "kind": "opaque", "polygon": [)";
    for (int i = 0; i < 500; ++i) {
        char v[96];
        const double x = 1 + i * 0.03;
        std::snprintf(v, sizeof v, i % 2 == 0 ? "%s[%.2f,1],[%.2f,51]" : "%s[%.2f,51],[%.2f,1]", i ? "," : "",
                      i % 2 == 0 ? x : x + 50, i % 2 == 0 ? x + 50 : x);
        zigzag += v;
    }
    expect_error(doc(R"({"start": [-4, 50, 0], "radius": 0.2})", zigzag + "]}]", "[]"), "obstacles[0] \"zig\"",
                 "more than 100000 pairs of polygon edges whose bounding boxes meet, the limit");
    // JSON values in all: the root, "format", the array and its zeros.
    const auto values = [](size_t n) {
        std::string t = R"({"format": "explore-world/1", "x": [0)";
        for (size_t i = 4; i < n; ++i) {
            t += ",0";
        }
        return t + "]}";
    };
    expect_error(values(hostsim::kMaxJsonValues), "top level", "unknown key \"x\"");
    expect_error(values(hostsim::kMaxJsonValues + 1), "file",
                 "holds more than 2000000 JSON values (numbers, strings, arrays, objects...), the limit");
    // Names and ids: 64 bytes.
    const std::string id64(64, 'n');
    const World long_names = parse_ok(R"({"format": "explore-world/1", "name": ")" + id64 + R"(", "robot": )" + kRobot +
                                      R"(, "obstacles": )" +
                                      obstacles_with(R"({"id": ")" + id64 +
                                                     R"(", "kind": "opaque", "circle": {"center": [6,6], "radius": 0.3}})") +
                                      R"(, "landmarks": [{"id": 1, "obstacle": ")" + id64 +
                                      R"(", "position": [6, 6.3], "facing_deg": 90}]})");
    assert_string_equal(long_names.name.c_str(), id64.c_str());
    assert_string_equal(long_names.landmarks[0].obstacle.c_str(), id64.c_str());
    expect_error(doc(kRobot, obstacles_with(R"({"id": ")" + id64 + R"(n", "kind": "opaque", "circle": {"center": [6,6], "radius": 0.3}})"),
                     kGoodLandmarks),
                 "obstacles[3]", "\"id\" \"nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn... is 65 bytes long, more than the limit of 64");
    expect_error(R"({"format": "explore-world/1", "name": ")" + id64 + R"(n"})", "top level",
                 "\"name\" \"nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn... is 65 bytes long");
    // A long unknown key is shortened in the message, and no edit distance is computed for it.
    expect_error(doc(kRobot, obstacles_with(""), kGoodLandmarks, "\"" + std::string(100000, 'k') + R"(": 1, )"), "top level",
                 "unknown key \"kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk...\"; allowed: ");
}

void test_numeric_ranges(void **) {
    const auto robot = [](const std::string &r) { return doc(r, obstacles_with(""), kGoodLandmarks); };
    const auto with = [](const std::string &extra) { return doc(kRobot, obstacles_with(""), kGoodLandmarks, extra); };
    // robot
    expect_error(robot(R"({"start": [1000.5, 1, 0], "radius": 0.2})"), "robot", "\"start\" x must be in [-1000, 1000] m, got 1000.5");
    expect_error(robot(R"({"start": [1, -1e300, 0], "radius": 0.2})"), "robot", "\"start\" y must be in [-1000, 1000] m, got -1e+300");
    expect_error(robot(R"({"start": [1, 1, 721], "radius": 0.2})"), "robot", "\"start\" theta_deg must be in [-720, 720]°, got 721");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 0.04})"), "robot", "\"radius\" must be in [0.05, 2] m, got 0.04");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 2.5})"), "robot", "\"radius\" must be in [0.05, 2] m, got 2.5");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 0.2, "max_speed": 0})"), "robot",
                 "\"max_speed\" must be in [0.01, 5] m/s, got 0");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 0.2, "max_speed": 5.5})"), "robot",
                 "\"max_speed\" must be in [0.01, 5] m/s, got 5.5");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 0.2, "max_turn_deg_s": 0.5})"), "robot",
                 "\"max_turn_deg_s\" must be in [1, 720]°/s, got 0.5");
    expect_error(robot(R"({"start": [1, 1, 0], "radius": 0.2, "max_turn_deg_s": 800})"), "robot",
                 "\"max_turn_deg_s\" must be in [1, 720]°/s, got 800");
    // The bounds themselves are in range.
    parse_ok(robot(R"({"start": [1, 1, -720], "radius": 0.05, "max_speed": 0.01, "max_turn_deg_s": 1})"));
    parse_ok(doc(R"({"start": [5, 4, 720], "radius": 2, "max_speed": 5, "max_turn_deg_s": 720})", std::string("[") + kRoom + "]", "[]"));
    // sensors
    expect_error(with(R"("sensors": {"vision_range": 0.05}, )"), "sensors", "\"vision_range\" must be in [0.1, 30] m, got 0.05");
    expect_error(with(R"("sensors": {"vision_range": 1e308}, )"), "sensors", "\"vision_range\" must be in [0.1, 30] m, got 1e+308");
    expect_error(with(R"("sensors": {"range_max": 0.05}, )"), "sensors", "\"range_max\" must be in [0.1, 65.535] m, got 0.05");
    expect_error(with(R"("sensors": {"control_rate_hz": 0.5}, )"), "sensors", "\"control_rate_hz\" must be in [1, 100] Hz, got 0.5");
    expect_error(with(R"("sensors": {"control_rate_hz": 1e-300}, )"), "sensors",
                 "\"control_rate_hz\" must be in [1, 100] Hz, got 1e-300");
    expect_error(with(R"("sensors": {"control_rate_hz": 101}, )"), "sensors", "\"control_rate_hz\" must be in [1, 100] Hz, got 101");
    parse_ok(with(R"("sensors": {"vision_range": 30, "range_max": 0.1, "control_rate_hz": 1}, )"));
    parse_ok(with(R"("sensors": {"vision_range": 0.1, "range_max": 65.535, "control_rate_hz": 100}, )"));
    // noise
    expect_error(with(R"("noise": {"k_r": 1e308}, )"), "noise", "\"k_r\" must be in [0, 1] /m, got 1e+308");
    expect_error(with(R"("noise": {"k_r": 1.5}, )"), "noise", "\"k_r\" must be in [0, 1] /m, got 1.5");
    expect_error(with(R"("noise": {"k_a_deg": 5.5}, )"), "noise", "\"k_a_deg\" must be in [0, 5]°/m, got 5.5");
    expect_error(with(R"("noise": {"range_noise": 1.5}, )"), "noise", "\"range_noise\" must be in [0, 1] m, got 1.5");
    expect_error(with(R"("noise": {"odom_trans_frac": 1}, )"), "noise", "\"odom_trans_frac\" must be in [0, 1), got 1");
    expect_error(with(R"("noise": {"odom_rot_frac": -0.1}, )"), "noise", "\"odom_rot_frac\" must be in [0, 1), got -0.1");
    expect_error(with(R"("noise": {"odom_rot_per_m_deg": 11}, )"), "noise", "\"odom_rot_per_m_deg\" must be in [0, 10]°/m, got 11");
    expect_error(with(R"("noise": {"control_omega_frac": 1.5}, )"), "noise", "\"control_omega_frac\" must be in [0, 1), got 1.5");
    parse_ok(with(R"("noise": {"k_r": 1, "k_a_deg": 5, "range_noise": 1, "odom_rot_per_m_deg": 10}, )"));
    expect_error(with(R"("noise": {"odom_wheel_radius_frac": 0.06}, )"), "noise", "\"odom_wheel_radius_frac\" must be in [0, 0.05], got 0.06");
    expect_error(with(R"("noise": {"odom_wheelbase_frac": -0.01}, )"), "noise", "\"odom_wheelbase_frac\" must be in [0, 0.1], got -0.01");
    {
        const World w = parse_ok(with(R"("noise": {"odom_wheel_radius_frac": 0.05, "odom_wheelbase_frac": 0.1}, )"));
        assert_true(w.noise.odom_wheel_radius_frac == 0.05 && w.noise.odom_wheelbase_frac == 0.1);
        // at their worst, in the core's terms: w(1 + t) more of the translation, (w + e)/(1 - e)
        // of the rotation, 2w/(b(1 - e)) per metre (b = 2 · robot radius)
        const hostsim::OdometryErrorTerms t = hostsim::odometry_error_terms(w);
        expect_near(t.trans_frac, 0.02 + 0.05 * 1.02, 1e-12, "trans_frac");
        expect_near(t.rot_frac, 0.02 + 0.15 / 0.9, 1e-12, "rot_frac");
        expect_near(t.rot_per_m_rad, 0.01 + 0.1 / (2.0 * w.robot.radius_m * 0.9), 1e-12, "rot_per_m");
        assert_false(hostsim::check_odometry_bounds(w, hostsim::OdometryBounds{}).empty());
    }
    // One period's turn joins three fields: 720°/s at 1 Hz with 5 % control noise is 756°.
    expect_error(doc(R"({"start": [1, 1, 0], "radius": 0.2, "max_turn_deg_s": 720})", obstacles_with(""), kGoodLandmarks,
                     R"("sensors": {"control_rate_hz": 1}, )"),
                 "robot",
                 "\"max_turn_deg_s\" 720 turns the robot up to 756° in one period (control_rate_hz 1, control_omega_frac "
                 "0.05); at most 120° a period");
    expect_error(doc(R"({"start": [1, 1, 0], "radius": 0.2, "max_turn_deg_s": 600})", obstacles_with(""), kGoodLandmarks,
                     R"("sensors": {"control_rate_hz": 5}, )"),
                 "robot", "turns the robot up to 126° in one period");
    parse_ok(doc(R"({"start": [1, 1, 0], "radius": 0.2, "max_turn_deg_s": 500})", obstacles_with(""), kGoodLandmarks,
                 R"("sensors": {"control_rate_hz": 5}, )"));
    // obstacles and landmarks
    expect_error(doc(kRobot, obstacles_with(R"({"id": "far", "kind": "opaque", "polygon": [[1001,5],[1002,5],[1002,6]]})"),
                     kGoodLandmarks),
                 "obstacles[3] \"far\"", "polygon vertex 0 x must be in [-1000, 1000] m, got 1001");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "dot", "kind": "opaque", "circle": {"center": [6,6], "radius": 0.005}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"dot\" circle", "\"radius\" must be in [0.01, 1000] m, got 0.005");
    expect_error(doc(kRobot, obstacles_with(R"({"id": "moon", "kind": "opaque", "circle": {"center": [999,0], "radius": 2}})"),
                     kGoodLandmarks),
                 "obstacles[3] \"moon\" circle", "reaches 1001 m from the origin along an axis, more than the limit of 1000 m");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "desk", "position": [4, 3], "facing_deg": 721}])"),
                 "landmarks[0] (id 1)", "\"facing_deg\" must be in [-720, 720]°, got 721");
    expect_error(doc(kRobot, obstacles_with(""), R"([{"id": 1, "obstacle": "desk", "position": [4, 1e9], "facing_deg": 90}])"),
                 "landmarks[0] (id 1)", "\"position\" y must be in [-1000, 1000] m, got 1e+09");
    // JSON has no NaN or infinity; a number too large for a double is refused by the parser.
    expect_error(with(R"("noise": {"k_r": NaN}, )"), "line 1, column 61", "malformed JSON: syntax error while parsing value - invalid literal");
    expect_error(with(R"("noise": {"k_r": -1e999}, )"), "JSON", "number overflow");
}

void test_contacts_at_the_tolerance(void **) {
    // Contours closer than 1 mm touch; the boxes the sweep compares must not miss such pairs.
    const auto pair = [](const std::string &a, const std::string &b) {
        return doc(kRobot, std::string("[") + kRoom + ", " + a + ", " + b + "]", "[]");
    };
    const std::string box = R"({"id": "a", "kind": "opaque", "polygon": [[3,3],[4,3],[4,4],[3,4]]})";
    const char *const touch = "touches or crosses obstacles[1] \"a\"";
    // A shared edge, a shared corner, 0.5 mm apart: touching. 1.5 mm apart: separate.
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4,3],[5,3],[5,4],[4,4]]})"), "obstacles[2] \"b\"", touch);
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4,4],[5,4],[5,5],[4,5]]})"), "obstacles[2] \"b\"", touch);
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4.0005,3],[5,3],[5,4],[4.0005,4]]})"),
                 "obstacles[2] \"b\"", touch);
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4.0005,4.0005],[5,4.0005],[5,5],[4.0005,5]]})"),
                 "obstacles[2] \"b\"", touch);
    parse_ok(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4.0015,3],[5,3],[5,4],[4.0015,4]]})"));
    parse_ok(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[4.0015,4.0015],[5,4.0015],[5,5],[4.0015,5]]})"));
    // A circle tangent to the box, 0.5 mm off it, 1.5 mm off it; two circles the same way.
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "circle": {"center": [3.5, 4.5], "radius": 0.5}})"),
                 "obstacles[2] \"b\"", touch);
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "circle": {"center": [3.5, 4.5005], "radius": 0.5}})"),
                 "obstacles[2] \"b\"", touch);
    parse_ok(pair(box, R"({"id": "b", "kind": "opaque", "circle": {"center": [3.5, 4.5015], "radius": 0.5}})"));
    const std::string disc = R"({"id": "a", "kind": "opaque", "circle": {"center": [5, 5], "radius": 1}})";
    expect_error(pair(disc, R"({"id": "b", "kind": "opaque", "circle": {"center": [7.0005, 5], "radius": 1}})"),
                 "obstacles[2] \"b\"", touch);
    parse_ok(pair(disc, R"({"id": "b", "kind": "opaque", "circle": {"center": [7.0015, 5], "radius": 1}})"));
    // The room wall, from inside: 0.5 mm off it touches, 1.5 mm does not.
    expect_error(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[9,6],[9.9995,6],[9.9995,7],[9,7]]})"),
                 "obstacles[2] \"b\"", "touches or crosses the room wall obstacles[0] \"walls\"");
    parse_ok(pair(box, R"({"id": "b", "kind": "opaque", "polygon": [[9,6],[9.9985,6],[9.9985,7],[9,7]]})"));
    // Within one contour: a notch down to 0.5 mm above the bottom edge meets it; 1.5 mm does not.
    const auto notch = [](const char *depth) {
        return std::string(R"({"id": "b", "kind": "opaque", "polygon": [[6,3],[9,3],[9,6],[7,6],[7,)") + depth +
               R"(],[6.5,6],[6,3]]})";
    };
    expect_error(pair(box, notch("3.0005")), "obstacles[2] \"b\"",
                 "contour is self-intersecting: edge 0 (6, 3)-(9, 3) meets edge 3 (7, 6)-(7, 3.0005)");
    parse_ok(pair(box, notch("3.0015")));
}

// The layout rules and the contour's simplicity, checked over every pair as a plain double loop
// (the rules of world.cpp without its sweep), to compare the loader's answers with.

Vec2 point_of(const Obstacle &o) { return o.is_circle ? Vec2{o.center.x + o.radius_m, o.center.y} : o.polygon.front(); }

std::string element_of(const std::vector<Obstacle> &obs, size_t i) {
    return "obstacles[" + std::to_string(i) + "] \"" + obs[i].id + "\"";
}

/// The first layout failure as "ELEMENT: PROBLEM" (the room wall is obs[room], or none for -1), or "".
std::string layout_by_every_pair(const std::vector<Obstacle> &obs, int room) {
    const double tol = 0.001;
    for (size_t k = 0; k < obs.size(); ++k) {
        const std::string e = element_of(obs, k) + ": ";
        if (room >= 0 && static_cast<size_t>(room) != k) {
            const Obstacle &r = obs[static_cast<size_t>(room)];
            if (hostsim::obstacle_contour_gap(r, obs[k]) < tol) {
                return e + "touches or crosses the room wall " + element_of(obs, static_cast<size_t>(room)) +
                       "; make it part of the wall's contour or leave a gap";
            }
            if (!hostsim::obstacle_contains(r, point_of(obs[k]))) {
                return e + "lies outside the room wall " + element_of(obs, static_cast<size_t>(room));
            }
        }
        for (size_t i = 0; i < k; ++i) {
            if (static_cast<int>(i) == room || static_cast<int>(k) == room) {
                continue;
            }
            if (hostsim::obstacle_contour_gap(obs[i], obs[k]) < tol) {
                return e + "touches or crosses " + element_of(obs, i) +
                       "; obstacles are separate simple contours: merge them into one or leave a gap";
            }
            if (hostsim::obstacle_contains(obs[i], point_of(obs[k]))) {
                return e + "lies inside " + element_of(obs, i);
            }
            if (hostsim::obstacle_contains(obs[k], point_of(obs[i]))) {
                return e + "encloses " + element_of(obs, i);
            }
        }
    }
    return "";
}

/// Without a room: the first obstacle that holds all the others (the start is outside it), as
/// the robot's failure, or "".
std::string start_outside_by_every_pair(const std::vector<Obstacle> &obs, Vec2 start) {
    for (size_t i = 0; i < obs.size() && obs.size() > 1; ++i) {
        bool holds_all = true;
        for (size_t k = 0; k < obs.size() && holds_all; ++k) {
            holds_all = k == i || (hostsim::obstacle_contains(obs[i], point_of(obs[k])) &&
                                   hostsim::obstacle_contour_gap(obs[i], obs[k]) >= 0.001);
        }
        if (holds_all) {
            char p[64];
            std::snprintf(p, sizeof p, "(%.6g, %.6g)", start.x, start.y);
            return std::string("robot: start ") + p + " is outside the room wall " + element_of(obs, i) +
                   " (it encloses every other obstacle)";
        }
    }
    return "";
}

std::string obstacle_json(const Obstacle &o) {
    char buf[128];
    std::string j = R"({"id": ")" + o.id + R"(", "kind": "opaque", )";
    if (o.is_circle) {
        std::snprintf(buf, sizeof buf, R"("circle": {"center": [%.17g, %.17g], "radius": %.17g}})", o.center.x, o.center.y,
                      o.radius_m);
        return j + buf;
    }
    j += "\"polygon\": [";
    for (size_t i = 0; i < o.polygon.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", i ? ", " : "", o.polygon[i].x, o.polygon[i].y);
        j += buf;
    }
    return j + "]}";
}

std::string world_json(const std::vector<Obstacle> &obs) {
    std::string list = "[";
    for (size_t i = 0; i < obs.size(); ++i) {
        list += (i ? ", " : "") + obstacle_json(obs[i]);
    }
    return doc(kRobot, list + "]", "[]");
}

void test_layout_sweep_matches_every_pair(void **) {
    // Random worlds full of crossings, touches (shared edges), nesting and obstacles outside the
    // room: the loader's verdict, word for word, is the plain loop's.
    std::mt19937_64 rng(20240613);
    const auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    size_t refused = 0, by_kind[6] = {0, 0, 0, 0, 0, 0};
    for (int world = 0; world < 400; ++world) {
        std::vector<Obstacle> obs;
        const bool with_room = world % 4 != 3;
        const size_t count = 2 + static_cast<size_t>(rng() % 10);
        for (size_t n = 0; n < count; ++n) {
            Obstacle o;
            o.id = "o" + std::to_string(n);
            // Centres at least 3 m from the origin's corner keep every contour clear of the start
            // (1, 1); beyond 14 m they cross the room wall or lie outside it.
            Vec2 c{uniform(3.0, 16.0), uniform(3.0, 16.0)};
            double size = uniform(0.2, 2.0);
            const unsigned how = static_cast<unsigned>(rng() % 6);
            if (world % 5 == 0) {
                // Apart: one obstacle to a cell of a 2 m grid, most of these worlds are accepted.
                c = Vec2{3.0 + 2.0 * static_cast<double>(n % 6), 3.0 + 2.0 * static_cast<double>(n / 6)};
                size = uniform(0.2, 1.2);
            } else if (!obs.empty() && how < 2) {
                // Around the centre of an earlier one, smaller (inside it) or larger (around it).
                const Obstacle &e = obs[rng() % obs.size()];
                c = e.is_circle ? e.center : Vec2{(e.polygon[0].x + e.polygon[2].x) / 2, (e.polygon[0].y + e.polygon[2].y) / 2};
                size = how == 0 ? uniform(0.05, 0.3) : uniform(3.0, 6.0);
            } else if (!obs.empty() && how == 2) {
                c = point_of(obs[rng() % obs.size()]);  // on an earlier contour
            } else if (how == 3) {
                c.x = std::round(c.x * 2) / 2;  // on a half-metre grid: shared edges and corners
                c.y = std::round(c.y * 2) / 2;
                size = 0.5 * static_cast<double>(1 + rng() % 3);
            }
            c.x = std::max(c.x, 3.0);
            c.y = std::max(c.y, 3.0);
            size = std::min(size, 2 * (std::min(c.x, c.y) - 1.6));  // still clear of the start
            if (rng() % 3 == 0) {
                o.is_circle = true;
                o.center = c;
                o.radius_m = size / 2;
            } else {
                const double w = size, h = rng() % 2 ? size : size * uniform(0.3, 1.0);
                const double a = rng() % 2 ? 0.0 : uniform(0.0, kPi);
                const double ca = std::cos(a), sa = std::sin(a);
                for (const Vec2 d : {Vec2{-w / 2, -h / 2}, Vec2{w / 2, -h / 2}, Vec2{w / 2, h / 2}, Vec2{-w / 2, h / 2}}) {
                    o.polygon.push_back(Vec2{c.x + ca * d.x - sa * d.y, c.y + sa * d.x + ca * d.y});
                }
            }
            obs.push_back(o);
        }
        int room = -1;
        if (with_room) {
            Obstacle r;
            r.id = "walls";
            r.polygon = {{0, 0}, {14, 0}, {14, 14}, {0, 14}};
            room = static_cast<int>(rng() % (obs.size() + 1));
            obs.insert(obs.begin() + room, r);
        } else if (world % 8 == 7) {
            // An open world with a wall around all but the start.
            Obstacle r;
            r.id = "walls";
            r.polygon = {{1.5, 1.5}, {25, 1.5}, {25, 25}, {1.5, 25}};
            obs.insert(obs.begin() + static_cast<long>(rng() % (obs.size() + 1)), r);
        }
        std::string want;
        if (!with_room) {
            want = start_outside_by_every_pair(obs, Vec2{1, 1});
        }
        if (want.empty()) {
            want = layout_by_every_pair(obs, room);
        }
        const std::string got = error_of(world_json(obs));
        const std::string want_line = want.empty() ? "" : "bad.json: " + want;
        if (got != want_line) {
            fail_msg("world %d:\ngot     \"%s\"\nwanted  \"%s\"", world, got.c_str(), want_line.c_str());
        }
        if (!want.empty()) {
            ++refused;
            const char *kinds[] = {"touches or crosses the room", "lies outside", "touches or crosses obstacles",
                                   "lies inside", "encloses obstacles", "is outside the room wall"};
            for (size_t k = 0; k < 6; ++k) {
                by_kind[k] += want.find(kinds[k]) != std::string::npos ? 1u : 0u;
            }
        }
    }
    print_message("400 random worlds, %zu accepted, %zu refused: %zu touch the wall, %zu outside it, %zu touch, %zu inside, "
                  "%zu enclose, %zu start outside\n",
                  400 - refused, refused, by_kind[0], by_kind[1], by_kind[2], by_kind[3], by_kind[4], by_kind[5]);
    for (const size_t k : by_kind) {
        assert_true(k > 0);  // every rule was reached
    }
    assert_true(refused < 360);  // and many worlds pass them all
}

void test_contour_sweep_matches_every_pair(void **) {
    // Random polygons, simple (vertices by angle about a centre) or not (a few swapped): the
    // first crossing the loader names is the plain loop's first (i, k).
    std::mt19937_64 rng(7);
    const auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    size_t crossed = 0, simple = 0;
    for (int poly = 0; poly < 400; ++poly) {
        const size_t n = 4 + static_cast<size_t>(rng() % 40);
        std::vector<double> angles(n);
        for (double &a : angles) {
            a = uniform(0, 2 * kPi);
        }
        std::sort(angles.begin(), angles.end());
        Obstacle o;
        o.id = "p";
        for (const double a : angles) {
            const double r = uniform(0.5, 3.0);
            o.polygon.push_back(Vec2{6 + r * std::cos(a), 6 + r * std::sin(a)});
        }
        for (size_t swaps = rng() % 3; swaps > 0; --swaps) {
            std::swap(o.polygon[rng() % n], o.polygon[rng() % n]);
        }
        bool short_edge = false;
        for (size_t i = 0; i < n; ++i) {
            const Vec2 a = o.polygon[i], b = o.polygon[(i + 1) % n];
            short_edge = short_edge || std::hypot(b.x - a.x, b.y - a.y) < 0.02;
        }
        if (short_edge) {
            continue;  // refused before the crossing test
        }
        long first_i = -1, first_k = -1;
        for (size_t i = 0; i < n && first_i < 0; ++i) {
            for (size_t k = i + 2; k < n; ++k) {
                if (i == 0 && k == n - 1) {
                    continue;
                }
                Obstacle s1, s2;  // two one-edge "polygons": their contour gap is the edges' distance
                s1.polygon = {o.polygon[i], o.polygon[(i + 1) % n]};
                s2.polygon = {o.polygon[k], o.polygon[(k + 1) % n]};
                if (hostsim::obstacle_contour_gap(s1, s2) < 0.001) {
                    first_i = static_cast<long>(i);
                    first_k = static_cast<long>(k);
                    break;
                }
            }
        }
        Obstacle room;
        room.id = "walls";
        room.polygon = {{0, 0}, {16, 0}, {16, 16}, {0, 16}};
        const std::string got = error_of(world_json({room, o}));
        if (first_i >= 0) {
            ++crossed;
            const std::string want = "contour is self-intersecting: edge " + std::to_string(first_i) + " (";
            const std::string want_k = " meets edge " + std::to_string(first_k) + " (";
            if (got.find("bad.json: obstacles[1] \"p\": " + want) != 0 || got.find(want_k) == std::string::npos) {
                fail_msg("polygon %d: got \"%s\", wanted edges %ld and %ld", poly, got.c_str(), first_i, first_k);
            }
        } else {
            ++simple;
            if (got.find("self-intersecting") != std::string::npos) {
                fail_msg("polygon %d: got \"%s\", wanted no crossing", poly, got.c_str());
            }
        }
    }
    print_message("random polygons: %zu with crossings, %zu simple\n", crossed, simple);
    assert_true(crossed > 50 && simple > 50);
}

/// A room holding `n` obstacles on a 1.5 m grid, two boxes to every circle.
std::string grid_world(size_t n) {
    const size_t side = static_cast<size_t>(std::ceil(std::sqrt(static_cast<double>(n + 1))));
    const double pitch = 1.5, extent = static_cast<double>(side) * pitch;
    char buf[256];
    std::snprintf(buf, sizeof buf, R"([{"id": "walls", "kind": "opaque", "polygon": [[-1,-1],[%g,-1],[%g,%g],[-1,%g]]})",
                  extent + 1, extent + 1, extent + 1, extent + 1);
    std::string list = buf;
    for (size_t k = 0, cell = 1; k < n; ++k, ++cell) {  // cell 0 holds the start
        const double x = static_cast<double>(cell % side) * pitch + 0.5, y = static_cast<double>(cell / side) * pitch + 0.5;
        if (k % 3 == 2) {
            std::snprintf(buf, sizeof buf, R"(, {"id": "c%zu", "kind": "transparent", "circle": {"center": [%g, %g], "radius": 0.25}})",
                          k, x + 0.25, y + 0.25);
        } else {
            std::snprintf(buf, sizeof buf, R"(, {"id": "b%zu", "kind": "opaque", "polygon": [[%g,%g],[%g,%g],[%g,%g],[%g,%g]]})", k,
                          x, y, x + 0.5, y, x + 0.5, y + 0.5, x, y + 0.5);
        }
        list += buf;
    }
    return doc(R"({"start": [0, 0, 0], "radius": 0.2})", list + "]", "[]");
}

void test_large_worlds_load_time(void **) {
    // A figure, not an assertion: the load time grows about linearly with the obstacles.
    for (const size_t n : {5000u, 10000u, 20000u}) {
        const std::string text = grid_world(n);
        const auto t0 = std::chrono::steady_clock::now();
        const World w = parse_ok(text);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        assert_int_equal(w.obstacles.size(), n + 1);
        assert_int_equal(w.room_index(), 0);
        print_message("%zu obstacles (%zu KB of JSON): loaded in %.3f s\n", n, text.size() / 1024, s);
    }
}
}  // namespace

// ---------------------------------------------------------------------------------------------

static int validate(int argc, char **argv) {
    int refused = 0, loaded = 0;
    for (int i = 2; i < argc; ++i) {
        std::vector<fs::path> files;
        if (fs::is_directory(argv[i])) {
            for (const auto &entry : fs::directory_iterator(argv[i])) {
                if (entry.path().extension() == ".json") {
                    files.push_back(entry.path());
                }
            }
            std::sort(files.begin(), files.end());
        } else {
            files.emplace_back(argv[i]);
        }
        for (const fs::path &f : files) {
            try {
                const World w = hostsim::load_world(f.string());
                std::printf("ok  %s: \"%s\", %zu obstacles, %zu landmarks\n", f.string().c_str(), w.name.c_str(),
                            w.obstacles.size(), w.landmarks.size());
                ++loaded;
            } catch (const WorldError &e) {
                std::printf("BAD %s\n", e.what());
                ++refused;
            }
        }
    }
    std::printf("%d world(s) loaded, %d refused\n", loaded, refused);
    return (refused == 0 && loaded > 0) ? 0 : 1;
}

/// The odometry contract: every suite world's noise is within the core's default bounds; noise
/// beyond a bound is refused with a message naming the field and the limit; bounds that cover
/// it (what tools/explore hands both programs) accept it.
void test_odometry_bounds_cover_the_noise(void **) {
    const hostsim::OdometryBounds core;  // the core's defaults
    for (const fs::path &f : suite_files()) {
        const World w = hostsim::load_world(f.string());
        const std::string why = hostsim::check_odometry_bounds(w, core);
        if (!why.empty()) fail_msg("suite world refused: %s", why.c_str());
    }
    World w = hostsim::load_world(suite_files().front().string());
    w.noise.odom_trans_frac = 0.05;
    std::string why = hostsim::check_odometry_bounds(w, core);
    assert_true(why.find("noise.odom_trans_frac 0.05 exceeds the explorer's odometry bound 0.03") !=
                std::string::npos);
    assert_true(why.find("--odom-bound-trans-permille 30") != std::string::npos);
    hostsim::OdometryBounds wide = core;
    wide.trans_permille = 50;
    assert_string_equal(hostsim::check_odometry_bounds(w, wide).c_str(), "");
    wide.trans_permille = 49;
    assert_false(hostsim::check_odometry_bounds(w, wide).empty());

    w = hostsim::load_world(suite_files().front().string());
    w.noise.odom_rot_frac = 0.031;
    why = hostsim::check_odometry_bounds(w, core);
    assert_true(why.find("noise.odom_rot_frac 0.031") != std::string::npos);
    wide = core;
    wide.rot_permille = 31;
    assert_string_equal(hostsim::check_odometry_bounds(w, wide).c_str(), "");

    // per metre: the core's 100 BAM/m (0.0096 rad/m) is below the default 0.01 rad/m, the 19 BAM
    // of the constant term left after rounding cover the difference over one frame (at most
    // 0.5 m/s · 1.05 / 10 Hz); 1 rad/m is far beyond them
    w = hostsim::load_world(suite_files().front().string());
    assert_string_equal(hostsim::check_odometry_bounds(w, core).c_str(), "");
    w.noise.odom_rot_per_m_rad = 1.0;
    why = hostsim::check_odometry_bounds(w, core);
    assert_true(why.find("noise.odom_rot_per_m_deg") != std::string::npos);
    wide = core;
    wide.rot_bam_per_m = 10431;  // >= 1 rad/m
    assert_string_equal(hostsim::check_odometry_bounds(w, wide).c_str(), "");
}

/// A world's "faults" block: the names and ranges of hostsim's --fault, each checked; absent, no
/// fault; --fault settings go over it one by one.
void test_faults_block(void **) {
    const auto with = [](const std::string &extra) { return doc(kRobot, obstacles_with(""), kGoodLandmarks, extra); };
    World w = parse_ok(with(""));
    assert_false(w.faults.any());
    w = parse_ok(with(R"("faults": {"frame_drop": 0.05, "sonar_stuck": 2, "odom_bias_scale": -0.03, "kidnap_at_s": 200}, )"));
    assert_true(w.faults.any());
    expect_near(w.faults.frame_drop, 0.05, 0, "frame_drop");
    assert_int_equal(w.faults.sonar_stuck, 2);
    expect_near(w.faults.odom_bias_scale, -0.03, 0, "odom_bias_scale");
    expect_near(w.faults.kidnap_at_s, 200, 0, "kidnap_at_s");
    expect_near(w.faults.vision_miss, 0, 0, "vision_miss stays off");
    // --fault over the block: the named setting changes, the others stay
    hostsim::FaultSpec spec = w.faults;
    assert_string_equal(hostsim::parse_fault("frame_drop=0.2", spec).c_str(), "");
    expect_near(spec.frame_drop, 0.2, 0, "frame_drop overridden");
    assert_int_equal(spec.sonar_stuck, 2);

    expect_error(with(R"("faults": [0.1], )"), "faults", "must be an object, got array");
    expect_error(with(R"("faults": {"frame_dorp": 0.1}, )"), "faults", "unknown key \"frame_dorp\"; allowed: frame_delay");
    expect_error(with(R"("faults": {"frame_drop": "often"}, )"), "faults", "\"frame_drop\" must be a number, got string");
    expect_error(with(R"("faults": {"frame_drop": true}, )"), "faults", "\"frame_drop\" must be a number, got boolean");
    expect_error(with(R"("faults": {"frame_drop": 1.5}, )"), "faults", "frame_drop: 1.5 is not in 0..1");
    expect_error(with(R"("faults": {"sonar_stuck": 2.5}, )"), "faults", "sonar_stuck: 2.5 is not a whole number in 0..64");
    expect_error(with(R"("faults": {"odom_bias_deg_per_m": -50}, )"), "faults", "odom_bias_deg_per_m: -50 is not in -45..45");
    expect_error(with(R"("faults": {"kidnap_at_s": 1e308}, )"), "faults", "kidnap_at_s: 1e+308 is not in 0..1e+07");
}

int main(int argc, char **argv) {
    if (argc >= 2 && std::strcmp(argv[1], "--validate") == 0) {
        return validate(argc, argv);
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_suite_world_loads),
        cmocka_unit_test(test_suite_worlds_keep_their_promises),
        cmocka_unit_test(test_fig5_room),
        cmocka_unit_test(test_fig3_corridor_chain),
        cmocka_unit_test(test_office),
        cmocka_unit_test(test_concave),
        cmocka_unit_test(test_cluttered),
        cmocka_unit_test(test_search),
        cmocka_unit_test(test_good_base_world_loads),
        cmocka_unit_test(test_malformed_json),
        cmocka_unit_test(test_bad_format_tag),
        cmocka_unit_test(test_unknown_keys),
        cmocka_unit_test(test_duplicate_json_key),
        cmocka_unit_test(test_missing_and_ill_typed_fields),
        cmocka_unit_test(test_unknown_kind),
        cmocka_unit_test(test_too_few_vertices),
        cmocka_unit_test(test_degenerate_contours),
        cmocka_unit_test(test_obstacle_layout),
        cmocka_unit_test(test_landmark_checks),
        cmocka_unit_test(test_start_checks),
        cmocka_unit_test(test_sensor_and_noise_ranges),
        cmocka_unit_test(test_faults_block),
        cmocka_unit_test(test_load_world_errors_name_the_file),
        cmocka_unit_test(test_polygons_become_counter_clockwise),
        cmocka_unit_test(test_defaults_when_absent),
        cmocka_unit_test(test_overrides_and_units),
        cmocka_unit_test(test_geometry_helpers),
        cmocka_unit_test(test_odometry_bounds_cover_the_noise),
        cmocka_unit_test(test_files_that_are_not_worlds),
        cmocka_unit_test(test_byte_order_marks),
        cmocka_unit_test(test_nesting_depth),
        cmocka_unit_test(test_count_limits),
        cmocka_unit_test(test_numeric_ranges),
        cmocka_unit_test(test_contacts_at_the_tolerance),
        cmocka_unit_test(test_layout_sweep_matches_every_pair),
        cmocka_unit_test(test_contour_sweep_matches_every_pair),
        cmocka_unit_test(test_large_worlds_load_time),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
