// world.cpp — loading and validating explore-world/1 files (docs/DESIGN.md#world-files; the
// format reference is hostsim/worlds/README.md).
//
// A world is the paper's model (§2): obstacles are simple closed contours, opaque or
// transparent; landmarks sit on obstacle boundaries and face out into free space; the room's
// outer wall is an obstacle followed from inside. The loader refuses any file that breaks that
// model, and says where in one line, "FILE: ELEMENT: PROBLEM", so a typo in a hand-written world
// never turns into a silently different experiment: unknown keys and duplicate keys are errors
// too. Angles are degrees in the file and radians in World; lengths are metres in both.
#include "world.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <set>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace hostsim {

namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

/// A landmark may sit this far from its obstacle's contour (m): hand-placed positions on
/// circles and slanted edges are rounded.
constexpr double kOnBoundaryTol_m = 0.02;
/// Contours closer than this (m) touch: two obstacles, or two non-adjacent edges of one contour.
constexpr double kContactTol_m = 0.001;
/// Shortest polygon edge (m). Box2D's chain shapes need edges well above its 5 mm linear slop.
constexpr double kMinEdge_m = 0.01;
/// Smallest polygon area (m²); below it the contour is degenerate.
constexpr double kMinArea_m2 = 1e-4;
/// A landmark's facing is probed this far (m) from the nearest contour point ...
constexpr double kFacingProbe_m = 0.005;
/// ... and must be at least this far from tangent to the contour (rad): a landmark that looks
/// along its own wall is seen from nowhere.
constexpr double kMinFacingOffTangent_rad = 5.0 * kDegToRad;
/// The range ring's maximum range is sent to the firmware as millimetres in a uint16 (LCM
/// sensor_frame_t: range_max_m in (0, 65.535]).
constexpr double kMaxRangeMax_m = 65.535;
constexpr int kMinRangeCount = 4;
constexpr int kMaxRangeCount = 32;  // sensor_frame_t.MAX_RANGE_BEAMS
constexpr int64_t kMaxLandmarkId = 65535;  // EXPLORE_MAX_LANDMARK_ID

// ---------------------------------------------------------------------------------------------
// Small vector algebra (file-local).

Vec2 sub(Vec2 a, Vec2 b) { return Vec2{a.x - b.x, a.y - b.y}; }
Vec2 add(Vec2 a, Vec2 b) { return Vec2{a.x + b.x, a.y + b.y}; }
Vec2 scale(Vec2 a, double s) { return Vec2{a.x * s, a.y * s}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2 a) { return std::hypot(a.x, a.y); }

/// Distance from p to segment ab; the closest point goes to *nearest when given.
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b, Vec2 *nearest) {
    const Vec2 ab = sub(b, a);
    const double len2 = dot(ab, ab);
    double t = len2 > 0.0 ? dot(sub(p, a), ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec2 q = add(a, scale(ab, t));
    if (nearest != nullptr) {
        *nearest = q;
    }
    return norm(sub(p, q));
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

/// Distance between segments ab and cd: 0 when they cross properly, else the least
/// endpoint-to-segment distance (which also covers touching and collinear overlap).
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    const int o1 = sign(cross(sub(b, a), sub(c, a)));
    const int o2 = sign(cross(sub(b, a), sub(d, a)));
    const int o3 = sign(cross(sub(d, c), sub(a, c)));
    const int o4 = sign(cross(sub(d, c), sub(b, c)));
    if (o1 * o2 < 0 && o3 * o4 < 0) {
        return 0.0;
    }
    return std::min({point_segment_distance(a, c, d, nullptr), point_segment_distance(b, c, d, nullptr),
                     point_segment_distance(c, a, b, nullptr), point_segment_distance(d, a, b, nullptr)});
}

/// Even-odd crossing test; points on the contour may go either way.
bool polygon_contains(const std::vector<Vec2> &poly, Vec2 p) {
    bool inside = false;
    const size_t n = poly.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2 a = poly[i];
        const Vec2 b = poly[j];
        if ((a.y > p.y) != (b.y > p.y)) {
            const double x_cross = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (p.x < x_cross) {
                inside = !inside;
            }
        }
    }
    return inside;
}

/// Distance between a circle's contour and a segment's points.
double circle_segment_gap(Vec2 c, double r, Vec2 a, Vec2 b) {
    const double d_min = point_segment_distance(c, a, b, nullptr);
    const double d_max = std::max(norm(sub(a, c)), norm(sub(b, c)));
    if (d_min <= r && r <= d_max) {
        return 0.0;  // the segment crosses or touches the circle
    }
    return r < d_min ? d_min - r : r - d_max;
}

/// A point of the obstacle's contour (for containment tests between contours that do not meet).
Vec2 contour_point(const Obstacle &o) {
    return o.is_circle ? Vec2{o.center.x + o.radius_m, o.center.y} : o.polygon.front();
}

double enclosed_area(const Obstacle &o) {
    return o.is_circle ? kPi * o.radius_m * o.radius_m : std::fabs(polygon_signed_area(o.polygon));
}

double wrap_pi(double a) {
    a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
    return a <= -kPi ? a + 2.0 * kPi : a;
}

// ---------------------------------------------------------------------------------------------
// Formatting for messages.

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string pt(Vec2 p) { return "(" + num(p.x) + ", " + num(p.y) + ")"; }

std::string in_quotes(const std::string &s) { return "\"" + s + "\""; }

/// A JSON value, shortened, for "got ..." in messages.
std::string shown(const json &v) {
    std::string s = v.dump();
    if (s.size() > 40) {
        s = s.substr(0, 37) + "...";
    }
    return s;
}

std::string obstacle_element(size_t index, const std::string &id) {
    std::string e = "obstacles[" + std::to_string(index) + "]";
    return id.empty() ? e : e + " " + in_quotes(id);
}

std::string landmark_element(size_t index, int64_t id, bool id_known) {
    std::string e = "landmarks[" + std::to_string(index) + "]";
    return id_known ? e + " (id " + std::to_string(id) + ")" : e;
}

/// Edit distance, to suggest the key a typo meant.
size_t edit_distance(const std::string &a, const std::string &b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) {
        row[j] = j;
    }
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            const size_t cost = a[i - 1] == b[j - 1] ? 0u : 1u;
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
            diag = up;
        }
    }
    return row[b.size()];
}

// ---------------------------------------------------------------------------------------------
// Duplicate keys: nlohmann keeps the last of two equal keys silently, so a parse callback
// tracks the keys of every open object and the path to it (for the message).

class DuplicateKeyFinder {
public:
    bool operator()(int /*depth*/, json::parse_event_t event, json &parsed) {
        switch (event) {
        case json::parse_event_t::object_start:
        case json::parse_event_t::array_start:
            frames_.push_back(Frame{event == json::parse_event_t::array_start, 0, child_path(), "", {}});
            break;
        case json::parse_event_t::object_end:
        case json::parse_event_t::array_end:
            if (!frames_.empty()) {
                frames_.pop_back();
            }
            break;
        case json::parse_event_t::key:
            if (!frames_.empty() && parsed.is_string()) {
                Frame &f = frames_.back();
                f.last_key = parsed.get<std::string>();
                if (!f.keys.insert(f.last_key).second && !found_) {
                    found_ = true;
                    where_ = f.path.empty() ? "top level" : f.path;
                    key_ = f.last_key;
                }
            }
            break;
        case json::parse_event_t::value:
            if (!frames_.empty() && frames_.back().is_array) {
                ++frames_.back().index;
            }
            break;
        }
        return true;
    }

    bool found() const { return found_; }
    const std::string &where() const { return where_; }
    const std::string &key() const { return key_; }

private:
    struct Frame {
        bool is_array;
        size_t index;  ///< next element's index (arrays)
        std::string path;
        std::string last_key;
        std::set<std::string> keys;
    };

    /// Path of a container that starts now, and count it as an element of its parent.
    std::string child_path() {
        if (frames_.empty()) {
            return "";
        }
        Frame &parent = frames_.back();
        if (parent.is_array) {
            return parent.path + "[" + std::to_string(parent.index++) + "]";
        }
        return parent.path.empty() ? parent.last_key : parent.path + "." + parent.last_key;
    }

    std::vector<Frame> frames_;
    bool found_ = false;
    std::string where_;
    std::string key_;
};

// ---------------------------------------------------------------------------------------------
// The loader: JSON → World, every check on the way. Each failure throws one WorldError line.

class Loader {
public:
    explicit Loader(std::string source) : source_(std::move(source)) {}

    World load(const std::string &text);

private:
    [[noreturn]] void fail(const std::string &element, const std::string &problem) const {
        std::string msg = source_ + ": " + element + ": " + problem;
        std::replace(msg.begin(), msg.end(), '\n', ' ');
        std::replace(msg.begin(), msg.end(), '\r', ' ');
        throw WorldError(msg);
    }

    json parse_json(const std::string &text) const;

    // Field access: `element` names the object holding `key` in messages.
    void require_object(const json &v, const std::string &element) const;
    void check_keys(const json &obj, const std::string &element,
                    std::initializer_list<const char *> allowed) const;
    const json &member(const json &obj, const char *key, const std::string &element) const;
    double number(const json &v, const std::string &what, const std::string &element) const;
    double positive(const json &obj, const char *key, const std::string &element) const;
    double non_negative(const json &obj, const char *key, const std::string &element) const;
    double fraction(const json &obj, const char *key, const std::string &element) const;
    Vec2 point(const json &v, const std::string &what, const std::string &element) const;
    std::string identifier(const json &v, const std::string &what, const std::string &element) const;

    void load_robot(const json &j, RobotSpec &robot) const;
    void load_sensors(const json &j, SensorSpec &sensors) const;
    void load_noise(const json &j, NoiseSpec &noise) const;
    Obstacle load_obstacle(const json &j, size_t index) const;
    void check_polygon(std::vector<Vec2> &poly, const std::string &element) const;
    void check_start(World &w) const;
    void check_obstacle_layout(const World &w) const;
    Landmark load_landmark(const json &j, size_t index, const World &w) const;

    std::string source_;
};

json Loader::parse_json(const std::string &text) const {
    DuplicateKeyFinder dups;
    json root;
    try {
        root = json::parse(text, std::ref(dups));
    } catch (const json::parse_error &e) {
        // nlohmann's byte is the 1-based offset of the character it stopped at.
        const size_t stop = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        size_t line = 1;
        size_t line_start = 0;
        for (size_t i = 0; i < stop; ++i) {
            if (text[i] == '\n') {
                ++line;
                line_start = i + 1;
            }
        }
        const size_t column = stop - line_start + 1;
        std::string what = e.what();
        const size_t colon = what.find(": ", what.find("column"));
        if (colon != std::string::npos) {
            what = what.substr(colon + 2);
        }
        fail("line " + std::to_string(line) + ", column " + std::to_string(column),
             "malformed JSON: " + what);
    } catch (const json::exception &e) {
        std::string what = e.what();
        const size_t bracket = what.find("] ");
        if (bracket != std::string::npos) {
            what = what.substr(bracket + 2);
        }
        fail("JSON", "malformed JSON: " + what);
    }
    if (dups.found()) {
        fail(dups.where(), "duplicate key " + in_quotes(dups.key()) + " (JSON would keep only the last)");
    }
    return root;
}

void Loader::require_object(const json &v, const std::string &element) const {
    if (!v.is_object()) {
        fail(element, std::string("must be an object, got ") + v.type_name());
    }
}

void Loader::check_keys(const json &obj, const std::string &element,
                        std::initializer_list<const char *> allowed) const {
    for (const auto &item : obj.items()) {
        const std::string &key = item.key();
        bool known = false;
        for (const char *a : allowed) {
            known = known || key == a;
        }
        if (known) {
            continue;
        }
        std::string expected;
        std::string suggestion;
        size_t best = 3;  // suggest keys within two edits, or that the typo begins
        for (const char *a : allowed) {
            expected += (expected.empty() ? "" : ", ") + std::string(a);
            const std::string candidate = a;
            const size_t d = key.size() >= 3 && candidate.rfind(key, 0) == 0 ? 1 : edit_distance(key, candidate);
            if (d < best) {
                best = d;
                suggestion = a;
            }
        }
        fail(element, "unknown key " + in_quotes(key) +
                          (suggestion.empty() ? "" : " (did you mean " + in_quotes(suggestion) + "?)") +
                          "; allowed: " + expected);
    }
}

const json &Loader::member(const json &obj, const char *key, const std::string &element) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
        fail(element, "missing " + in_quotes(key));
    }
    return *it;
}

double Loader::number(const json &v, const std::string &what, const std::string &element) const {
    if (!v.is_number()) {
        fail(element, what + " must be a number, got " + v.type_name() + " " + shown(v));
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
        fail(element, what + " must be finite");
    }
    return d;
}

double Loader::positive(const json &obj, const char *key, const std::string &element) const {
    const double d = number(member(obj, key, element), in_quotes(key), element);
    if (!(d > 0.0)) {
        fail(element, in_quotes(key) + " must be positive, got " + num(d));
    }
    return d;
}

double Loader::non_negative(const json &obj, const char *key, const std::string &element) const {
    const double d = number(member(obj, key, element), in_quotes(key), element);
    if (d < 0.0) {
        fail(element, in_quotes(key) + " must be >= 0, got " + num(d));
    }
    return d;
}

double Loader::fraction(const json &obj, const char *key, const std::string &element) const {
    const double d = non_negative(obj, key, element);
    if (!(d < 1.0)) {
        fail(element, in_quotes(key) + " must be a fraction in [0, 1), got " + num(d));
    }
    return d;
}

Vec2 Loader::point(const json &v, const std::string &what, const std::string &element) const {
    if (!v.is_array() || v.size() != 2) {
        fail(element, what + " must be [x, y] in metres, got " + shown(v));
    }
    return Vec2{number(v[0], what + " x", element), number(v[1], what + " y", element)};
}

std::string Loader::identifier(const json &v, const std::string &what, const std::string &element) const {
    if (!v.is_string()) {
        fail(element, what + " must be a string, got " + v.type_name() + " " + shown(v));
    }
    const std::string s = v.get<std::string>();
    if (s.empty()) {
        fail(element, what + " must not be empty");
    }
    for (const char c : s) {
        if (static_cast<unsigned char>(c) < 0x20 || c == '"' || c == 0x7f) {
            fail(element, what + " " + shown(v) + " must not hold quotes or control characters");
        }
    }
    return s;
}

void Loader::load_robot(const json &j, RobotSpec &robot) const {
    const std::string e = "robot";
    require_object(j, e);
    check_keys(j, e, {"start", "radius", "max_speed", "max_turn_deg_s"});
    const json &start = member(j, "start", e);
    if (!start.is_array() || start.size() != 3) {
        fail(e, "\"start\" must be [x, y, theta_deg], got " + shown(start));
    }
    robot.start = Vec2{number(start[0], "\"start\" x", e), number(start[1], "\"start\" y", e)};
    robot.start_theta_rad = wrap_pi(number(start[2], "\"start\" theta_deg", e) * kDegToRad);
    robot.radius_m = positive(j, "radius", e);
    if (j.contains("max_speed")) {
        robot.max_speed_m_s = positive(j, "max_speed", e);
    }
    if (j.contains("max_turn_deg_s")) {
        robot.max_turn_rad_s = positive(j, "max_turn_deg_s", e) * kDegToRad;
    }
}

void Loader::load_sensors(const json &j, SensorSpec &s) const {
    const std::string e = "sensors";
    require_object(j, e);
    check_keys(j, e, {"vision_range", "vision_half_angle_deg", "range_count", "range_max", "control_rate_hz"});
    if (j.contains("vision_range")) {
        s.vision_range_m = positive(j, "vision_range", e);
    }
    if (j.contains("vision_half_angle_deg")) {
        const double half = positive(j, "vision_half_angle_deg", e);
        if (half > 180.0) {
            fail(e, "\"vision_half_angle_deg\" must be in (0, 180], got " + num(half));
        }
        s.vision_half_angle_rad = half * kDegToRad;
    }
    if (j.contains("range_count")) {
        const json &v = j["range_count"];
        if (!v.is_number_integer() || v.get<int64_t>() < kMinRangeCount || v.get<int64_t>() > kMaxRangeCount) {
            fail(e, "\"range_count\" must be an integer in " + std::to_string(kMinRangeCount) + ".." +
                        std::to_string(kMaxRangeCount) + ", got " + shown(v));
        }
        s.range_count = static_cast<int>(v.get<int64_t>());
    }
    if (j.contains("range_max")) {
        s.range_max_m = positive(j, "range_max", e);
        if (s.range_max_m > kMaxRangeMax_m) {
            fail(e, "\"range_max\" must be at most " + num(kMaxRangeMax_m) + " m (the firmware's limit), got " +
                        num(s.range_max_m));
        }
    }
    if (j.contains("control_rate_hz")) {
        s.control_rate_hz = positive(j, "control_rate_hz", e);
        if (s.control_rate_hz > 1000.0) {
            fail(e, "\"control_rate_hz\" must be at most 1000, got " + num(s.control_rate_hz));
        }
    }
}

void Loader::load_noise(const json &j, NoiseSpec &n) const {
    const std::string e = "noise";
    require_object(j, e);
    check_keys(j, e, {"k_r", "k_a_deg", "range_noise", "odom_trans_frac", "odom_rot_frac", "odom_rot_per_m_deg",
                      "control_v_frac", "control_omega_frac"});
    if (j.contains("k_r")) {
        n.k_r_per_m = non_negative(j, "k_r", e);
    }
    if (j.contains("k_a_deg")) {
        n.k_a_rad_per_m = non_negative(j, "k_a_deg", e) * kDegToRad;
    }
    if (j.contains("range_noise")) {
        n.range_noise_m = non_negative(j, "range_noise", e);
    }
    if (j.contains("odom_trans_frac")) {
        n.odom_trans_frac = fraction(j, "odom_trans_frac", e);
    }
    if (j.contains("odom_rot_frac")) {
        n.odom_rot_frac = fraction(j, "odom_rot_frac", e);
    }
    if (j.contains("odom_rot_per_m_deg")) {
        n.odom_rot_per_m_rad = non_negative(j, "odom_rot_per_m_deg", e) * kDegToRad;
    }
    if (j.contains("control_v_frac")) {
        n.control_v_frac = fraction(j, "control_v_frac", e);
    }
    if (j.contains("control_omega_frac")) {
        n.control_omega_frac = fraction(j, "control_omega_frac", e);
    }
}

void Loader::check_polygon(std::vector<Vec2> &poly, const std::string &e) const {
    // A closing repeat of the first vertex is a common convention; drop it.
    if (poly.size() >= 2 && poly.front().x == poly.back().x && poly.front().y == poly.back().y) {
        poly.pop_back();
    }
    const size_t n = poly.size();
    if (n < 3) {
        fail(e, "polygon has " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") + ", needs at least 3");
    }
    for (size_t i = 0; i < n; ++i) {
        const size_t k = (i + 1) % n;
        const double len = norm(sub(poly[k], poly[i]));
        if (len < kMinEdge_m) {
            fail(e, "polygon edge from vertex " + std::to_string(i) + " " + pt(poly[i]) + " to vertex " +
                        std::to_string(k) + " " + pt(poly[k]) + " is " + num(len) + " m long, needs at least " +
                        num(kMinEdge_m) + " m");
        }
    }
    // Simple contour: no two non-adjacent edges meet (O(n²), worlds are small). This also
    // catches an edge folding back over its neighbour: the next edge then starts on it.
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = i + 2; k < n; ++k) {
            if (i == 0 && k == n - 1) {
                continue;  // adjacent through vertex 0
            }
            const Vec2 a = poly[i], b = poly[(i + 1) % n], c = poly[k], d = poly[(k + 1) % n];
            if (segment_distance(a, b, c, d) < kContactTol_m) {
                fail(e, "contour is self-intersecting: edge " + std::to_string(i) + " " + pt(a) + "-" + pt(b) +
                            " meets edge " + std::to_string(k) + " " + pt(c) + "-" + pt(d));
            }
        }
    }
    const double area = polygon_signed_area(poly);
    if (std::fabs(area) < kMinArea_m2) {
        fail(e, "contour has zero area (" + num(std::fabs(area)) + " m²)");
    }
    if (area < 0.0) {
        std::reverse(poly.begin(), poly.end());  // normalise to counter-clockwise
    }
}

Obstacle Loader::load_obstacle(const json &j, size_t index) const {
    Obstacle o;
    std::string e = obstacle_element(index, "");
    require_object(j, e);
    o.id = identifier(member(j, "id", e), "\"id\"", e);
    e = obstacle_element(index, o.id);
    check_keys(j, e, {"id", "kind", "polygon", "circle"});
    const json &kind = member(j, "kind", e);
    if (!kind.is_string()) {
        fail(e, std::string("\"kind\" must be \"opaque\" or \"transparent\", got ") + kind.type_name() + " " +
                    shown(kind));
    }
    const std::string k = kind.get<std::string>();
    if (k == "opaque") {
        o.kind = ObstacleKind::Opaque;
    } else if (k == "transparent") {
        o.kind = ObstacleKind::Transparent;
    } else {
        fail(e, "unknown kind " + in_quotes(k) + "; expected \"opaque\" or \"transparent\"");
    }
    const bool has_polygon = j.contains("polygon");
    const bool has_circle = j.contains("circle");
    if (has_polygon == has_circle) {
        fail(e, has_polygon ? "has both \"polygon\" and \"circle\"; give one shape"
                            : "needs a shape: \"polygon\" [[x, y], ...] or \"circle\" {\"center\", \"radius\"}");
    }
    if (has_polygon) {
        const json &p = j["polygon"];
        if (!p.is_array()) {
            fail(e, std::string("\"polygon\" must be an array of [x, y], got ") + p.type_name());
        }
        for (size_t i = 0; i < p.size(); ++i) {
            o.polygon.push_back(point(p[i], "polygon vertex " + std::to_string(i), e));
        }
        check_polygon(o.polygon, e);
    } else {
        const json &c = j["circle"];
        const std::string ce = e + " circle";
        require_object(c, ce);
        check_keys(c, ce, {"center", "radius"});
        o.is_circle = true;
        o.center = point(member(c, "center", ce), "\"center\"", ce);
        o.radius_m = positive(c, "radius", ce);
    }
    return o;
}

void Loader::check_start(World &w) const {
    const RobotSpec &r = w.robot;
    const std::string e = "robot";
    // The contour that holds the start is the room's wall (a polygon, or a circle for a round
    // room); with several, the largest is the room and the start is inside one of the others.
    std::vector<size_t> holders;
    for (size_t i = 0; i < w.obstacles.size(); ++i) {
        if (obstacle_contains(w.obstacles[i], r.start)) {
            holders.push_back(i);
        }
    }
    int room = -1;
    for (const size_t i : holders) {
        if (room < 0 || enclosed_area(w.obstacles[i]) > enclosed_area(w.obstacles[static_cast<size_t>(room)])) {
            room = static_cast<int>(i);
        }
    }
    for (const size_t i : holders) {
        if (static_cast<int>(i) != room) {
            fail(e, "start " + pt(r.start) + " is inside " + obstacle_element(i, w.obstacles[i].id));
        }
    }
    if (room >= 0) {
        w.obstacles[static_cast<size_t>(room)].encloses_start = true;
    } else {
        // An obstacle that holds all the others is a room wall the robot starts outside of.
        for (size_t i = 0; i < w.obstacles.size() && w.obstacles.size() > 1; ++i) {
            const Obstacle &o = w.obstacles[i];
            bool holds_all = true;
            for (size_t k = 0; k < w.obstacles.size() && holds_all; ++k) {
                holds_all = k == i || (obstacle_contains(o, contour_point(w.obstacles[k])) &&
                                       obstacle_contour_gap(o, w.obstacles[k]) >= kContactTol_m);
            }
            if (holds_all) {
                fail(e, "start " + pt(r.start) + " is outside the room wall " + obstacle_element(i, o.id) +
                            " (it encloses every other obstacle)");
            }
        }
    }
    for (size_t i = 0; i < w.obstacles.size(); ++i) {
        const Obstacle &o = w.obstacles[i];
        const double d = obstacle_boundary_distance(o, r.start);
        if (d < r.radius_m) {
            fail(e, "robot disc (radius " + num(r.radius_m) + " m) at start " + pt(r.start) +
                        (o.encloses_start ? " touches the room wall " : " overlaps ") + obstacle_element(i, o.id) +
                        " (its contour is " + num(d) + " m away)");
        }
    }
}

void Loader::check_obstacle_layout(const World &w) const {
    const int room = w.room_index();
    for (size_t k = 0; k < w.obstacles.size(); ++k) {
        const Obstacle &b = w.obstacles[k];
        const std::string e = obstacle_element(k, b.id);
        if (room >= 0 && static_cast<size_t>(room) != k) {
            const size_t ri = static_cast<size_t>(room);
            const Obstacle &r = w.obstacles[ri];
            if (obstacle_contour_gap(r, b) < kContactTol_m) {
                fail(e, "touches or crosses the room wall " + obstacle_element(ri, r.id) +
                            "; make it part of the wall's contour or leave a gap");
            }
            if (!obstacle_contains(r, contour_point(b))) {
                fail(e, "lies outside the room wall " + obstacle_element(ri, r.id));
            }
        }
        for (size_t i = 0; i < k; ++i) {
            const Obstacle &a = w.obstacles[i];
            if (static_cast<int>(i) == room || static_cast<int>(k) == room) {
                continue;
            }
            if (obstacle_contour_gap(a, b) < kContactTol_m) {
                fail(e, "touches or crosses " + obstacle_element(i, a.id) +
                            "; obstacles are separate simple contours: merge them into one or leave a gap");
            }
            if (obstacle_contains(a, contour_point(b))) {
                fail(e, "lies inside " + obstacle_element(i, a.id));
            }
            if (obstacle_contains(b, contour_point(a))) {
                fail(e, "encloses " + obstacle_element(i, a.id));
            }
        }
    }
}

Landmark Loader::load_landmark(const json &j, size_t index, const World &w) const {
    Landmark l;
    std::string e = landmark_element(index, 0, false);
    require_object(j, e);
    const json &id = member(j, "id", e);
    if (!id.is_number_integer()) {
        fail(e, std::string("\"id\" must be an integer in 0..65535, got ") + id.type_name() + " " + shown(id));
    }
    const int64_t id_value = id.is_number_unsigned() && id.get<uint64_t>() > uint64_t{kMaxLandmarkId}
                                 ? kMaxLandmarkId + 1
                                 : id.get<int64_t>();
    if (id_value < 0 || id_value > kMaxLandmarkId) {
        fail(e, "\"id\" must be an integer in 0..65535, got " + shown(id));
    }
    l.id = static_cast<int>(id_value);
    e = landmark_element(index, id_value, true);
    check_keys(j, e, {"id", "obstacle", "position", "facing_deg"});
    const int earlier = w.landmark_index(l.id);
    if (earlier >= 0) {
        fail(e, "duplicate landmark id " + std::to_string(l.id) + " (landmarks[" + std::to_string(earlier) +
                    "] has it too)");
    }
    l.obstacle = identifier(member(j, "obstacle", e), "\"obstacle\"", e);
    l.position = point(member(j, "position", e), "\"position\"", e);
    const double facing_deg = number(member(j, "facing_deg", e), "\"facing_deg\"", e);
    l.facing_rad = wrap_pi(facing_deg * kDegToRad);

    const int oi = w.obstacle_index(l.obstacle);
    if (oi < 0) {
        fail(e, "unknown obstacle " + in_quotes(l.obstacle));
    }
    const Obstacle &o = w.obstacles[static_cast<size_t>(oi)];
    const std::string oe = obstacle_element(static_cast<size_t>(oi), o.id);
    Vec2 q;
    const double d = obstacle_boundary_distance(o, l.position, &q);
    if (d > kOnBoundaryTol_m) {
        fail(e, "position " + pt(l.position) + " is " + num(d) + " m from the boundary of " + oe +
                    " (a landmark sits on its obstacle's boundary, within " + num(kOnBoundaryTol_m) + " m)");
    }
    // Facing out of the obstacle (into the room for the room's wall): a short step from the
    // nearest contour point along the facing lands in free space, clear of the contour.
    const Vec2 f{std::cos(l.facing_rad), std::sin(l.facing_rad)};
    const Vec2 probe = add(q, scale(f, kFacingProbe_m));
    const bool in_free_space = o.encloses_start ? obstacle_contains(o, probe) : !obstacle_contains(o, probe);
    const bool off_tangent =
        obstacle_boundary_distance(o, probe) >= kFacingProbe_m * std::sin(kMinFacingOffTangent_rad);
    if (!in_free_space || !off_tangent) {
        // The normal pointing into free space at the nearest contour point, for the message.
        Vec2 n;
        if (o.is_circle) {
            n = sub(q, o.center);
        } else {
            size_t best = 0;
            double best_d = -1.0;
            for (size_t i = 0; i < o.polygon.size(); ++i) {
                const double di = point_segment_distance(l.position, o.polygon[i],
                                                         o.polygon[(i + 1) % o.polygon.size()], nullptr);
                if (best_d < 0.0 || di < best_d) {
                    best_d = di;
                    best = i;
                }
            }
            const Vec2 edge = sub(o.polygon[(best + 1) % o.polygon.size()], o.polygon[best]);
            n = Vec2{edge.y, -edge.x};  // outward for a counter-clockwise contour
        }
        if (o.encloses_start) {
            n = scale(n, -1.0);
        }
        const double normal_deg = std::atan2(n.y, n.x) * kRadToDeg;
        const std::string side = o.encloses_start ? "faces into the room" : "faces out of its obstacle";
        fail(e, "facing " + num(facing_deg) + "° points " +
                    (off_tangent ? (o.encloses_start ? "out of the room through " : "into ") + oe
                                 : "along the boundary of " + oe) +
                    "; a landmark " + side + " (the boundary's normal there is " + num(std::round(normal_deg) + 0.0) +
                    "°)");
    }
    return l;
}

World Loader::load(const std::string &text) {
    const json root = parse_json(text);
    if (!root.is_object()) {
        fail("top level", std::string("must be a JSON object, got ") + root.type_name());
    }
    World w;
    const auto fmt = root.find("format");
    if (fmt == root.end()) {
        fail("top level", "missing \"format\" (expected \"" + std::string(kWorldFormat) + "\")");
    }
    if (!fmt->is_string() || fmt->get<std::string>() != kWorldFormat) {
        fail("format", shown(*fmt) + " is not supported (expected \"" + std::string(kWorldFormat) + "\")");
    }
    check_keys(root, "top level",
               {"format", "name", "description", "robot", "obstacles", "landmarks", "sensors", "noise"});
    if (root.contains("name")) {
        w.name = identifier(root["name"], "\"name\"", "top level");
    } else {
        // The file's stem names the world.
        std::string stem = source_;
        const size_t slash = stem.find_last_of("/\\");
        if (slash != std::string::npos) {
            stem = stem.substr(slash + 1);
        }
        const size_t dot = stem.rfind('.');
        if (dot != std::string::npos && dot > 0) {
            stem = stem.substr(0, dot);
        }
        w.name = stem.empty() ? "world" : stem;
    }
    if (root.contains("description") && !root["description"].is_string()) {
        fail("top level", std::string("\"description\" must be a string, got ") + root["description"].type_name());
    }
    load_robot(member(root, "robot", "top level"), w.robot);
    if (root.contains("sensors")) {
        load_sensors(root["sensors"], w.sensors);
    }
    if (root.contains("noise")) {
        load_noise(root["noise"], w.noise);
    }

    const json &obstacles = member(root, "obstacles", "top level");
    if (!obstacles.is_array()) {
        fail("obstacles", std::string("must be an array, got ") + obstacles.type_name());
    }
    for (size_t i = 0; i < obstacles.size(); ++i) {
        Obstacle o = load_obstacle(obstacles[i], i);
        const int earlier = w.obstacle_index(o.id);
        if (earlier >= 0) {
            fail(obstacle_element(i, o.id),
                 "duplicate obstacle id (obstacles[" + std::to_string(earlier) + "] has it too)");
        }
        w.obstacles.push_back(std::move(o));
    }
    check_start(w);
    check_obstacle_layout(w);

    const json &landmarks = member(root, "landmarks", "top level");
    if (!landmarks.is_array()) {
        fail("landmarks", std::string("must be an array, got ") + landmarks.type_name());
    }
    for (size_t i = 0; i < landmarks.size(); ++i) {
        w.landmarks.push_back(load_landmark(landmarks[i], i, w));
    }
    return w;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public face.

int World::obstacle_index(const std::string &id) const {
    for (size_t i = 0; i < obstacles.size(); ++i) {
        if (obstacles[i].id == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

int World::landmark_index(int id) const {
    for (size_t i = 0; i < landmarks.size(); ++i) {
        if (landmarks[i].id == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

int World::room_index() const {
    for (size_t i = 0; i < obstacles.size(); ++i) {
        if (obstacles[i].encloses_start) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

double polygon_signed_area(const std::vector<Vec2> &polygon) {
    double twice = 0.0;
    const size_t n = polygon.size();
    for (size_t i = 0; i < n; ++i) {
        twice += cross(polygon[i], polygon[(i + 1) % n]);
    }
    return 0.5 * twice;
}

bool obstacle_contains(const Obstacle &obstacle, Vec2 p) {
    if (obstacle.is_circle) {
        return norm(sub(p, obstacle.center)) < obstacle.radius_m;
    }
    return obstacle.polygon.size() >= 3 && polygon_contains(obstacle.polygon, p);
}

double obstacle_boundary_distance(const Obstacle &obstacle, Vec2 p, Vec2 *nearest) {
    if (obstacle.is_circle) {
        const Vec2 d = sub(p, obstacle.center);
        const double len = norm(d);
        if (nearest != nullptr) {
            *nearest = len > 0.0 ? add(obstacle.center, scale(d, obstacle.radius_m / len))
                                 : Vec2{obstacle.center.x + obstacle.radius_m, obstacle.center.y};
        }
        return std::fabs(len - obstacle.radius_m);
    }
    double best = INFINITY;
    const size_t n = obstacle.polygon.size();
    for (size_t i = 0; i < n; ++i) {
        Vec2 q;
        const double d = point_segment_distance(p, obstacle.polygon[i], obstacle.polygon[(i + 1) % n], &q);
        if (d < best) {
            best = d;
            if (nearest != nullptr) {
                *nearest = q;
            }
        }
    }
    return best;
}

double obstacle_contour_gap(const Obstacle &a, const Obstacle &b) {
    if (a.is_circle && b.is_circle) {
        const double d = norm(sub(a.center, b.center));
        if (d >= a.radius_m + b.radius_m) {
            return d - a.radius_m - b.radius_m;
        }
        const double inner = std::fabs(a.radius_m - b.radius_m);
        return d <= inner ? inner - d : 0.0;
    }
    if (a.is_circle || b.is_circle) {
        const Obstacle &c = a.is_circle ? a : b;
        const Obstacle &p = a.is_circle ? b : a;
        double best = INFINITY;
        const size_t n = p.polygon.size();
        for (size_t i = 0; i < n; ++i) {
            best = std::min(best, circle_segment_gap(c.center, c.radius_m, p.polygon[i], p.polygon[(i + 1) % n]));
        }
        return best;
    }
    double best = INFINITY;
    const size_t na = a.polygon.size();
    const size_t nb = b.polygon.size();
    for (size_t i = 0; i < na; ++i) {
        for (size_t k = 0; k < nb; ++k) {
            best = std::min(best, segment_distance(a.polygon[i], a.polygon[(i + 1) % na], b.polygon[k],
                                                   b.polygon[(k + 1) % nb]));
        }
    }
    return best;
}

World load_world(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw WorldError(path + ": file: cannot open (" + std::strerror(errno) + ")");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        throw WorldError(path + ": file: cannot read (" + std::strerror(errno) + ")");
    }
    World w = Loader(path).load(text.str());
    w.file = path;
    return w;
}

World parse_world(const std::string &json_text, const std::string &source) {
    return Loader(source).load(json_text);
}

}  // namespace hostsim

namespace hostsim {

std::string check_odometry_bounds(const World &world, const OdometryBounds &b)
{
    constexpr double kBamToRad = 2.0 * kPi / 65536.0;
    const NoiseSpec &n = world.noise;
    const std::string where = (world.file.empty() ? world.name : world.file) + ": ";
    char buf[512];
    const double trans_bound = b.trans_permille / 1000.0;
    if (n.odom_trans_frac > trans_bound) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_trans_frac %g exceeds the explorer's odometry bound %g "
                      "(--odom-bound-trans-permille %d)",
                      n.odom_trans_frac, trans_bound, b.trans_permille);
        return where + buf;
    }
    const double rot_bound = b.rot_permille / 1000.0;
    if (n.odom_rot_frac > rot_bound) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_rot_frac %g exceeds the explorer's odometry bound %g "
                      "(--odom-bound-rot-permille %d)",
                      n.odom_rot_frac, rot_bound, b.rot_permille);
        return where + buf;
    }
    // The most one frame travels; the constant term, less one BAM for rounding, covers the
    // part of the per-metre noise above the per-metre bound over that distance.
    const double frame_m = world.robot.max_speed_m_s * (1.0 + n.control_v_frac) / world.sensors.control_rate_hz;
    const double per_m_bound =
        b.rot_bam_per_m * kBamToRad + (frame_m > 0.0 ? (b.rot_bam - 1) * kBamToRad / frame_m : 0.0);
    if (n.odom_rot_per_m_rad > per_m_bound) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_rot_per_m_deg %g exceeds the explorer's odometry bound %g deg/m "
                      "(--odom-bound-rot-bam-per-m %d with --odom-bound-rot-bam %d over at most %g m a frame)",
                      n.odom_rot_per_m_rad * kRadToDeg, per_m_bound * kRadToDeg, b.rot_bam_per_m, b.rot_bam,
                      frame_m);
        return where + buf;
    }
    return "";
}

}  // namespace hostsim
