// world.cpp — loading and validating explore-world/1 files (docs/DESIGN.md#world-files; the
// format reference is hostsim/worlds/README.md).
//
// A world is the paper's model (§2): obstacles are simple closed contours, opaque or
// transparent; landmarks sit on obstacle boundaries and face out into free space; the room's
// outer wall is an obstacle followed from inside. The loader refuses any file that breaks that
// model, and says where in one line, "FILE: ELEMENT: PROBLEM", so a typo in a hand-written world
// never turns into a silently different experiment: unknown keys and duplicate keys are errors
// too. Angles are degrees in the file and radians in World; lengths are metres in both.
//
// The loader is also the simulator's boundary against hostile files. Its work and memory are
// bounded by the limits of world.hpp (file size, nesting depth, counts), checked before the work
// they bound: the nesting while parsing, the counts before any obstacle is read. Every number has
// a range (hostsim/worlds/README.md) that keeps the simulation and the sensor frames it sends
// finite and within the wire's limits. The pairwise checks of the layout and of each contour's
// simplicity look only at pairs whose bounding boxes meet (a sweep along one axis), so loading
// grows with the number of obstacles times their near neighbours, not with its square, and
// refuses the same files with the same messages as checking every pair would; those pairs are
// counted, and limited, before they are tested.
#include "world.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <set>
#include <string_view>
#include <unordered_map>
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
/// Angles in the file (start heading, facings) lie within two turns either way, degrees.
constexpr double kMaxAngle_deg = 720.0;
/// The most the robot may turn in one control period, degrees: the simulator measures the
/// period's rotation as an angle difference wrapped to (-180°, 180°], so it must stay well
/// below half a turn (contacts add to the commanded turn).
constexpr double kMaxTurnPerFrame_deg = 120.0;

/// A numeric field's allowed interval and unit, for the check and its message.
struct Range {
    double lo;
    bool lo_open;  ///< lo itself is outside
    double hi;
    bool hi_open;  ///< hi itself is outside
    const char *unit;  ///< "" for none
};

// The ranges of hostsim/worlds/README.md. They keep what the simulator sends within the wire's
// limits (sensor_frame_t, landmark_observation_t): a range bound k_r·r² at most 900 m (the wire
// takes 1000 m) and an angle bound k_a·r at most 150° (the wire takes 180°) over the largest
// vision range, and within what explore-firmware accepts (its --robot-radius-mm is 50..2000).
constexpr Range kCoordinateRange{-kMaxCoordinate_m, false, kMaxCoordinate_m, false, "m"};
constexpr Range kAngleRange{-kMaxAngle_deg, false, kMaxAngle_deg, false, "°"};
constexpr Range kRobotRadiusRange{0.05, false, 2.0, false, "m"};
constexpr Range kMaxSpeedRange{0.01, false, 5.0, false, "m/s"};
constexpr Range kMaxTurnRange{1.0, false, 720.0, false, "°/s"};
constexpr Range kVisionRangeRange{0.1, false, 30.0, false, "m"};
constexpr Range kHalfAngleRange{0.0, true, 180.0, false, "°"};
constexpr Range kRangeMaxRange{0.1, false, kMaxRangeMax_m, false, "m"};
constexpr Range kControlRateRange{1.0, false, 100.0, false, "Hz"};
constexpr Range kKrRange{0.0, false, 1.0, false, "/m"};
constexpr Range kKaRange{0.0, false, 5.0, false, "°/m"};
constexpr Range kRangeNoiseRange{0.0, false, 1.0, false, "m"};
constexpr Range kFractionRange{0.0, false, 1.0, true, ""};
constexpr Range kOdomRotPerMRange{0.0, false, 10.0, false, "°/m"};
constexpr Range kWheelRadiusRange{0.0, false, 0.05, false, ""};
constexpr Range kWheelbaseRange{0.0, false, 0.1, false, ""};
constexpr Range kCircleRadiusRange{0.01, false, kMaxCoordinate_m, false, "m"};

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
// Bounding boxes and the sweep that finds the pairs of them that meet.

struct Box {
    double x0, y0, x1, y1;  ///< m

    bool meets(const Box &o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

Box segment_box(Vec2 a, Vec2 b, double margin) {
    return Box{std::min(a.x, b.x) - margin, std::min(a.y, b.y) - margin, std::max(a.x, b.x) + margin,
               std::max(a.y, b.y) + margin};
}

/// The obstacle's bounding box grown by `margin` on every side. Two contours closer than the
/// margin have boxes that meet, and so do two obstacles of which one contains a point of the other.
Box obstacle_box(const Obstacle &o, double margin) {
    if (o.is_circle) {
        const double r = o.radius_m + margin;
        return Box{o.center.x - r, o.center.y - r, o.center.x + r, o.center.y + r};
    }
    constexpr double inf = std::numeric_limits<double>::infinity();
    Box b{inf, inf, -inf, -inf};
    for (const Vec2 &v : o.polygon) {
        b.x0 = std::min(b.x0, v.x);
        b.y0 = std::min(b.y0, v.y);
        b.x1 = std::max(b.x1, v.x);
        b.y1 = std::max(b.y1, v.y);
    }
    return Box{b.x0 - margin, b.y0 - margin, b.x1 + margin, b.y1 + margin};
}

/// Calls visit(i, j), i < j, for every pair of boxes that meet (closed intervals), until it
/// returns false. The boxes are swept in order of their lower edge along the axis on which they
/// overlap least (the sum of their extents over the spread of the whole set): the work is
/// n log n plus the pairs that overlap along that axis, where checking every pair is n². The
/// order of the calls depends on the boxes alone (ties broken by index).
template <typename Visit>
void for_each_meeting_pair(const std::vector<Box> &boxes, Visit &&visit) {
    const size_t n = boxes.size();
    if (n < 2) {
        return;
    }
    constexpr double inf = std::numeric_limits<double>::infinity();
    double lo_x = inf, hi_x = -inf, lo_y = inf, hi_y = -inf, sum_x = 0.0, sum_y = 0.0;
    for (const Box &b : boxes) {
        lo_x = std::min(lo_x, b.x0);
        hi_x = std::max(hi_x, b.x1);
        lo_y = std::min(lo_y, b.y0);
        hi_y = std::max(hi_y, b.y1);
        sum_x += b.x1 - b.x0;
        sum_y += b.y1 - b.y0;
    }
    // sum_x / spread_x <= sum_y / spread_y, without dividing (spreads are positive: boxes are grown).
    const bool along_x = sum_x * (hi_y - lo_y) <= sum_y * (hi_x - lo_x);
    const auto lower = [&](size_t i) { return along_x ? boxes[i].x0 : boxes[i].y0; };
    const auto upper = [&](size_t i) { return along_x ? boxes[i].x1 : boxes[i].y1; };
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return lower(a) < lower(b) || (lower(a) == lower(b) && a < b);
    });
    for (size_t p = 0; p < n; ++p) {
        const size_t i = order[p];
        const double end = upper(i);
        for (size_t q = p + 1; q < n && lower(order[q]) <= end; ++q) {
            const size_t j = order[q];
            if (boxes[i].meets(boxes[j]) && !visit(std::min(i, j), std::max(i, j))) {
                return;
            }
        }
    }
}

/// The number of pairs of boxes that meet, counted up to limit + 1.
size_t meeting_pairs(const std::vector<Box> &boxes, size_t limit) {
    size_t pairs = 0;
    for_each_meeting_pair(boxes, [&](size_t, size_t) { return ++pairs <= limit; });
    return pairs;
}

/// Whether the contours of a and b come closer than `tol` (m): obstacle_contour_gap(a, b) < tol,
/// the same answer, but only edges near the other obstacle's box are measured. box_a and box_b
/// are the obstacles' boxes grown by tol.
bool contours_within(const Obstacle &a, const Box &box_a, const Obstacle &b, const Box &box_b, double tol) {
    if (!box_a.meets(box_b)) {
        return false;
    }
    if (a.is_circle && b.is_circle) {
        return obstacle_contour_gap(a, b) < tol;
    }
    // The edges of a polygon whose boxes (grown by tol) meet `other`: the only ones that can
    // come within tol of a contour inside it.
    const auto near_edges = [tol](const Obstacle &poly, const Box &other) {
        std::vector<size_t> edges;
        const size_t n = poly.polygon.size();
        for (size_t i = 0; i < n; ++i) {
            if (segment_box(poly.polygon[i], poly.polygon[(i + 1) % n], tol).meets(other)) {
                edges.push_back(i);
            }
        }
        return edges;
    };
    if (a.is_circle || b.is_circle) {
        const Obstacle &c = a.is_circle ? a : b;
        const Obstacle &p = a.is_circle ? b : a;
        const size_t n = p.polygon.size();
        for (const size_t i : near_edges(p, a.is_circle ? box_a : box_b)) {
            if (circle_segment_gap(c.center, c.radius_m, p.polygon[i], p.polygon[(i + 1) % n]) < tol) {
                return true;
            }
        }
        return false;
    }
    const std::vector<size_t> ea = near_edges(a, box_b);
    if (ea.empty()) {
        return false;
    }
    const std::vector<size_t> eb = near_edges(b, box_a);
    const size_t na = a.polygon.size();
    const size_t nb = b.polygon.size();
    for (const size_t i : ea) {
        for (const size_t k : eb) {
            if (segment_distance(a.polygon[i], a.polygon[(i + 1) % na], b.polygon[k], b.polygon[(k + 1) % nb]) < tol) {
                return true;
            }
        }
    }
    return false;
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

/// Text shortened for a message: at most 40 bytes, cut on a UTF-8 character boundary.
std::string shortened(const std::string &s) {
    if (s.size() <= 40) {
        return s;
    }
    size_t cut = 37;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0u) == 0x80u) {
        --cut;
    }
    return s.substr(0, cut) + "...";
}

/// A JSON value, shortened, for "got ..." in messages.
std::string shown(const json &v) {
    if (v.is_string()) {
        return shortened(json(shortened(v.get<std::string>())).dump());
    }
    return shortened(v.dump());
}

/// "[lo, hi] unit" for a range's messages.
std::string range_text(const Range &r) {
    std::string t = std::string(r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
    if (r.unit[0] == '\0') {
        return t;
    }
    return std::strncmp(r.unit, "°", std::strlen("°")) == 0 ? t + r.unit : t + " " + r.unit;
}

bool in_range(double v, const Range &r) {
    return (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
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
// Parsing: a SAX handler that builds the tree, with two checks nlohmann's own parser lacks.
// Duplicate keys: nlohmann keeps the last of two equal keys silently; the handler notes the
// first duplicate and the path to its object (for the message, each key in it shortened) and
// keeps the last value as nlohmann would, so that a syntax error further on is still the one
// reported. Nesting: an array or object that opens deeper than kMaxJsonDepth stops the parse
// before its contents are read, so the tree of a hostile file never gets deeper than the limit.
// Values: the parse stops past kMaxJsonValues, so the tree never gets larger than that either
// (a file of 16 MiB of empty objects would take some 600 MB; the limit stops it at 250 MB).
// (nlohmann's callback parser would give the depth too, but it looks through an array's
// elements each time one of them ends: quadratic in the length of the obstacle list.)

// The implicit destructor frees the tree through nlohmann's basic_json destructor, which
// clang-tidy sees reach an allocation (its iterative destroy keeps a stack); that destructor is
// noexcept by nlohmann's design, as in every json object.
class TreeBuilder : public nlohmann::json_sax<json> {  // NOLINT(bugprone-exception-escape): see above
public:
    bool null() override { return add(json(nullptr)); }
    bool boolean(bool v) override { return add(json(v)); }
    bool number_integer(number_integer_t v) override { return add(json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return add(json(v)); }
    bool number_float(number_float_t v, const string_t & /*text*/) override { return add(json(v)); }
    bool string(string_t &v) override { return add(json(std::move(v))); }
    bool binary(binary_t &v) override { return add(json::binary(std::move(v))); }

    bool start_object(std::size_t /*elements*/) override { return open(json::value_t::object); }
    bool start_array(std::size_t /*elements*/) override { return open(json::value_t::array); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t &k) override {
        Frame &f = frames_.back();
        if (!found_dup_ && f.value->contains(k)) {
            found_dup_ = true;
            dup_where_ = path_of(frames_.size() - 1);
            dup_key_ = k;
        }
        f.key = std::move(k);
        return true;
    }

    bool parse_error(std::size_t /*position*/, const std::string & /*last_token*/,
                     const nlohmann::detail::exception &ex) override {
        error_ = ex.what();
        const auto *pe = dynamic_cast<const json::parse_error *>(&ex);
        error_byte_ = pe != nullptr ? pe->byte : 0;
        error_positioned_ = pe != nullptr;
        return false;
    }

    json root;
    bool too_deep = false;
    bool too_many = false;

    bool found_dup() const { return found_dup_; }
    const std::string &dup_where() const { return dup_where_; }
    const std::string &dup_key() const { return dup_key_; }
    const std::string &error() const { return error_; }
    /// 1-based offset of the character the parser stopped at (0: not a syntax error).
    size_t error_byte() const { return error_byte_; }
    bool error_positioned() const { return error_positioned_; }

private:
    struct Frame {
        json *value;
        std::string key;  ///< objects: the key of the value that comes next
    };

    /// Where the next value goes: the root, the end of an array, or under an object's key.
    json *place(json v) {
        if (frames_.empty()) {
            root = std::move(v);
            return &root;
        }
        Frame &f = frames_.back();
        if (f.value->is_array()) {
            f.value->push_back(std::move(v));
            return &f.value->back();
        }
        json &slot = (*f.value)[f.key];
        slot = std::move(v);
        return &slot;
    }

    /// Counts a value; false (stop) past kMaxJsonValues.
    bool count() {
        if (++values_ > kMaxJsonValues) {
            too_many = true;
            return false;
        }
        return true;
    }

    bool add(json v) {
        if (!count()) {
            return false;
        }
        (void)place(std::move(v));
        return true;
    }

    bool open(json::value_t type) {
        if (frames_.size() >= static_cast<size_t>(kMaxJsonDepth)) {
            too_deep = true;
            return false;
        }
        if (!count()) {
            return false;
        }
        frames_.push_back(Frame{place(json(type)), ""});
        return true;
    }

    bool close() {
        frames_.pop_back();
        return true;
    }

    /// Path of frames_[level] for messages: "" for the top level, else like obstacles[3].circle.
    std::string path_of(size_t level) const {
        std::string path;
        for (size_t i = 1; i <= level; ++i) {
            const json &parent = *frames_[i - 1].value;
            if (parent.is_array()) {
                path += "[" + std::to_string(parent.size() - 1) + "]";
            } else {
                path += (path.empty() ? "" : ".") + shortened(frames_[i - 1].key);
            }
        }
        return path;
    }

    std::vector<Frame> frames_;
    size_t values_ = 0;
    bool found_dup_ = false;
    std::string dup_where_;
    std::string dup_key_;
    std::string error_;
    size_t error_byte_ = 0;
    bool error_positioned_ = false;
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

    /// The text's JSON, after its encoding and size are checked (a UTF-8 byte order mark skipped).
    std::string_view checked_text(const std::string &text) const;
    json parse_json(std::string_view text) const;
    [[noreturn]] void fail_too_deep(std::string_view text) const;
    /// The counts of kMaxObstacles, kMaxPolygonVertices, kMaxTotalVertices and kMaxLandmarks,
    /// before any obstacle or landmark is read.
    void check_sizes(const json &root) const;

    // Field access: `element` names the object holding `key` in messages.
    void require_object(const json &v, const std::string &element) const;
    void check_keys(const json &obj, const std::string &element,
                    std::initializer_list<const char *> allowed) const;
    const json &member(const json &obj, const char *key, const std::string &element) const;
    double number(const json &v, const std::string &what, const std::string &element) const;
    /// A number within `range`; `what` names it in the message.
    double ranged_value(const json &v, const std::string &what, const Range &range, const std::string &element) const;
    /// obj[key], a number within `range`.
    double ranged(const json &obj, const char *key, const Range &range, const std::string &element) const;
    Vec2 point(const json &v, const std::string &what, const std::string &element) const;
    std::string identifier(const json &v, const std::string &what, const std::string &element) const;

    void load_robot(const json &j, RobotSpec &robot) const;
    void load_sensors(const json &j, SensorSpec &sensors) const;
    void load_noise(const json &j, NoiseSpec &noise) const;
    void load_faults(const json &j, FaultSpec &faults) const;
    /// The ranges that join fields: one period's turn (robot, sensors, noise).
    void check_motion(const World &w) const;
    Obstacle load_obstacle(const json &j, size_t index) const;
    void check_polygon(std::vector<Vec2> &poly, const std::string &element) const;
    void check_start(World &w, const std::vector<Box> &boxes) const;
    void check_obstacle_layout(const World &w, const std::vector<Box> &boxes) const;
    Landmark load_landmark(const json &j, size_t index, const World &w) const;

    std::string source_;
};

std::string_view Loader::checked_text(const std::string &text) const {
    if (text.size() > kMaxWorldFileBytes) {
        fail("file", "is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                         std::to_string(kMaxWorldFileBytes) + " (16 MiB)");
    }
    std::string_view t(text);
    if (t.empty()) {
        fail("file", "is empty");
    }
    // Byte order marks: UTF-8's is allowed and skipped (editors on some systems write it); the
    // others mean the file is not UTF-8. UTF-32 LE begins like UTF-16 LE, so it is tested first.
    static const struct {
        std::string_view bytes;
        const char *name;
    } marks[] = {{std::string_view("\xFF\xFE\x00\x00", 4), "UTF-32 (byte order mark FF FE 00 00)"},
                 {std::string_view("\x00\x00\xFE\xFF", 4), "UTF-32 (byte order mark 00 00 FE FF)"},
                 {"\xFF\xFE", "UTF-16 (byte order mark FF FE)"},
                 {"\xFE\xFF", "UTF-16 (byte order mark FE FF)"}};
    const std::string_view utf8_bom("\xEF\xBB\xBF");
    if (t.substr(0, utf8_bom.size()) == utf8_bom) {
        t.remove_prefix(utf8_bom.size());
        if (t.empty()) {
            fail("file", "holds only a UTF-8 byte order mark");
        }
    } else {
        for (const auto &m : marks) {
            if (t.substr(0, m.bytes.size()) == m.bytes) {
                fail("file", std::string("is ") + m.name + "; a world file is UTF-8");
            }
        }
    }
    if (t.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        fail("file", "holds only white space");
    }
    return t;
}

void Loader::fail_too_deep(std::string_view text) const {
    // The parser stopped at the first array or object that opened too deep; find where it is
    // (brackets outside strings: the parser read the text up to there without a syntax error).
    int depth = 0;
    bool in_string = false;
    size_t line = 1;
    size_t line_start = 0;
    size_t i = 0;
    for (; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                in_string = false;
            }
            continue;
        }
        if (c == '\n') {
            ++line;
            line_start = i + 1;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                break;
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    fail("line " + std::to_string(line) + ", column " + std::to_string(i - line_start + 1),
         "arrays and objects nested more than " + std::to_string(kMaxJsonDepth) + " deep (the limit)");
}

json Loader::parse_json(std::string_view text) const {
    TreeBuilder tree;
    if (!json::sax_parse(text.begin(), text.end(), &tree)) {
        if (tree.too_deep) {
            fail_too_deep(text);
        }
        if (tree.too_many) {
            fail("file", "holds more than " + std::to_string(kMaxJsonValues) +
                             " JSON values (numbers, strings, arrays, objects...), the limit");
        }
        std::string what = tree.error();
        if (!tree.error_positioned()) {
            const size_t bracket = what.find("] ");
            if (bracket != std::string::npos) {
                what = what.substr(bracket + 2);
            }
            fail("JSON", "malformed JSON: " + what);
        }
        // nlohmann's byte is the 1-based offset of the character it stopped at.
        const size_t stop = std::min(tree.error_byte() > 0 ? tree.error_byte() - 1 : 0, text.size());
        size_t line = 1;
        size_t line_start = 0;
        for (size_t i = 0; i < stop; ++i) {
            if (text[i] == '\n') {
                ++line;
                line_start = i + 1;
            }
        }
        const size_t column = stop - line_start + 1;
        const size_t colon = what.find(": ", what.find("column"));
        if (colon != std::string::npos) {
            what = what.substr(colon + 2);
        }
        fail("line " + std::to_string(line) + ", column " + std::to_string(column), "malformed JSON: " + what);
    }
    if (tree.found_dup()) {
        fail(tree.dup_where().empty() ? "top level" : tree.dup_where(),
             "duplicate key " + in_quotes(shortened(tree.dup_key())) + " (JSON would keep only the last)");
    }
    return std::move(tree.root);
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
            if (key.size() > 2 * candidate.size() + 2) {
                continue;  // too long to be a typo of it (and the edit distance costs |key|·|candidate|)
            }
            const size_t d = key.size() >= 3 && candidate.rfind(key, 0) == 0 ? 1 : edit_distance(key, candidate);
            if (d < best) {
                best = d;
                suggestion = a;
            }
        }
        fail(element, "unknown key " + in_quotes(shortened(key)) +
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

double Loader::ranged_value(const json &v, const std::string &what, const Range &range,
                            const std::string &element) const {
    const double d = number(v, what, element);
    if (!in_range(d, range)) {
        fail(element, what + " must be in " + range_text(range) + ", got " + num(d));
    }
    return d;
}

double Loader::ranged(const json &obj, const char *key, const Range &range, const std::string &element) const {
    return ranged_value(member(obj, key, element), in_quotes(key), range, element);
}

Vec2 Loader::point(const json &v, const std::string &what, const std::string &element) const {
    if (!v.is_array() || v.size() != 2) {
        fail(element, what + " must be [x, y] in metres, got " + shown(v));
    }
    return Vec2{ranged_value(v[0], what + " x", kCoordinateRange, element),
                ranged_value(v[1], what + " y", kCoordinateRange, element)};
}

std::string Loader::identifier(const json &v, const std::string &what, const std::string &element) const {
    if (!v.is_string()) {
        fail(element, what + " must be a string, got " + v.type_name() + " " + shown(v));
    }
    const std::string s = v.get<std::string>();
    if (s.empty()) {
        fail(element, what + " must not be empty");
    }
    if (s.size() > kMaxIdentifierBytes) {
        fail(element, what + " " + shown(v) + " is " + std::to_string(s.size()) + " bytes long, more than the limit of " +
                          std::to_string(kMaxIdentifierBytes));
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
    robot.start = Vec2{ranged_value(start[0], "\"start\" x", kCoordinateRange, e),
                       ranged_value(start[1], "\"start\" y", kCoordinateRange, e)};
    robot.start_theta_rad = wrap_pi(ranged_value(start[2], "\"start\" theta_deg", kAngleRange, e) * kDegToRad);
    robot.radius_m = ranged(j, "radius", kRobotRadiusRange, e);
    if (j.contains("max_speed")) {
        robot.max_speed_m_s = ranged(j, "max_speed", kMaxSpeedRange, e);
    }
    if (j.contains("max_turn_deg_s")) {
        robot.max_turn_rad_s = ranged(j, "max_turn_deg_s", kMaxTurnRange, e) * kDegToRad;
    }
}

void Loader::load_sensors(const json &j, SensorSpec &s) const {
    const std::string e = "sensors";
    require_object(j, e);
    check_keys(j, e, {"vision_range", "vision_half_angle_deg", "range_count", "range_max", "control_rate_hz"});
    if (j.contains("vision_range")) {
        s.vision_range_m = ranged(j, "vision_range", kVisionRangeRange, e);
    }
    if (j.contains("vision_half_angle_deg")) {
        s.vision_half_angle_rad = ranged(j, "vision_half_angle_deg", kHalfAngleRange, e) * kDegToRad;
    }
    if (j.contains("range_count")) {
        const json &v = j["range_count"];
        if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t{kMaxRangeCount}) ||
            v.get<int64_t>() < kMinRangeCount || v.get<int64_t>() > kMaxRangeCount) {
            fail(e, "\"range_count\" must be an integer in " + std::to_string(kMinRangeCount) + ".." +
                        std::to_string(kMaxRangeCount) + ", got " + shown(v));
        }
        s.range_count = static_cast<int>(v.get<int64_t>());
    }
    if (j.contains("range_max")) {
        s.range_max_m = ranged(j, "range_max", kRangeMaxRange, e);
    }
    if (j.contains("control_rate_hz")) {
        s.control_rate_hz = ranged(j, "control_rate_hz", kControlRateRange, e);
    }
}

void Loader::load_faults(const json &j, FaultSpec &f) const {
    const std::string e = "faults";
    require_object(j, e);
    for (const auto &item : j.items()) {
        const std::string &key = item.key();
        if (!fault_known(key)) {
            fail(e, "unknown key " + in_quotes(shortened(key)) + "; allowed: " + fault_names());
        }
        if (!item.value().is_number()) {
            fail(e, in_quotes(key) + " must be a number, got " + item.value().type_name() + " " + shown(item.value()));
        }
        const std::string why = set_fault(key, item.value().get<double>(), f);
        if (!why.empty()) {
            fail(e, why);
        }
    }
}

void Loader::load_noise(const json &j, NoiseSpec &n) const {
    const std::string e = "noise";
    require_object(j, e);
    check_keys(j, e, {"k_r", "k_a_deg", "range_noise", "odom_trans_frac", "odom_rot_frac", "odom_rot_per_m_deg",
                      "control_v_frac", "control_omega_frac", "odom_wheel_radius_frac", "odom_wheelbase_frac"});
    if (j.contains("k_r")) {
        n.k_r_per_m = ranged(j, "k_r", kKrRange, e);
    }
    if (j.contains("k_a_deg")) {
        n.k_a_rad_per_m = ranged(j, "k_a_deg", kKaRange, e) * kDegToRad;
    }
    if (j.contains("range_noise")) {
        n.range_noise_m = ranged(j, "range_noise", kRangeNoiseRange, e);
    }
    if (j.contains("odom_trans_frac")) {
        n.odom_trans_frac = ranged(j, "odom_trans_frac", kFractionRange, e);
    }
    if (j.contains("odom_rot_frac")) {
        n.odom_rot_frac = ranged(j, "odom_rot_frac", kFractionRange, e);
    }
    if (j.contains("odom_rot_per_m_deg")) {
        n.odom_rot_per_m_rad = ranged(j, "odom_rot_per_m_deg", kOdomRotPerMRange, e) * kDegToRad;
    }
    if (j.contains("control_v_frac")) {
        n.control_v_frac = ranged(j, "control_v_frac", kFractionRange, e);
    }
    if (j.contains("control_omega_frac")) {
        n.control_omega_frac = ranged(j, "control_omega_frac", kFractionRange, e);
    }
    if (j.contains("odom_wheel_radius_frac")) {
        n.odom_wheel_radius_frac = ranged(j, "odom_wheel_radius_frac", kWheelRadiusRange, e);
    }
    if (j.contains("odom_wheelbase_frac")) {
        n.odom_wheelbase_frac = ranged(j, "odom_wheelbase_frac", kWheelbaseRange, e);
    }
}

void Loader::check_motion(const World &w) const {
    const double turn_deg =
        w.robot.max_turn_rad_s * kRadToDeg * (1.0 + w.noise.control_omega_frac) / w.sensors.control_rate_hz;
    if (turn_deg > kMaxTurnPerFrame_deg) {
        fail("robot", "\"max_turn_deg_s\" " + num(w.robot.max_turn_rad_s * kRadToDeg) + " turns the robot up to " +
                          num(turn_deg) + "° in one period (control_rate_hz " + num(w.sensors.control_rate_hz) +
                          ", control_omega_frac " + num(w.noise.control_omega_frac) + "); at most " +
                          num(kMaxTurnPerFrame_deg) + "° a period");
    }
}

void Loader::check_sizes(const json &root) const {
    const auto obstacles = root.find("obstacles");
    if (obstacles != root.end() && obstacles->is_array()) {
        if (obstacles->size() > kMaxObstacles) {
            fail("obstacles", std::to_string(obstacles->size()) + " obstacles, more than the limit of " +
                                  std::to_string(kMaxObstacles));
        }
        size_t total = 0;
        for (size_t i = 0; i < obstacles->size(); ++i) {
            const json &o = (*obstacles)[i];
            if (!o.is_object()) {
                continue;
            }
            const auto poly = o.find("polygon");
            if (poly == o.end() || !poly->is_array()) {
                continue;
            }
            const auto id = o.find("id");
            const bool named = id != o.end() && id->is_string() && id->get_ref<const std::string &>().size() <= kMaxIdentifierBytes;
            if (poly->size() > kMaxPolygonVertices) {
                fail(obstacle_element(i, named ? id->get<std::string>() : ""),
                     "polygon has " + std::to_string(poly->size()) + " vertices, more than the limit of " +
                         std::to_string(kMaxPolygonVertices));
            }
            total += poly->size();
        }
        if (total > kMaxTotalVertices) {
            fail("obstacles", std::to_string(total) + " polygon vertices in all, more than the limit of " +
                                  std::to_string(kMaxTotalVertices));
        }
    }
    const auto landmarks = root.find("landmarks");
    if (landmarks != root.end() && landmarks->is_array() && landmarks->size() > kMaxLandmarks) {
        fail("landmarks", std::to_string(landmarks->size()) + " landmarks, more than the explorer can hold (" +
                              std::to_string(kMaxLandmarks) + ", EXPLORE_MAX_LANDMARKS): the run could not classify them all");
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
    // Simple contour: no two non-adjacent edges meet. This also catches an edge folding back
    // over its neighbour: the next edge then starts on it. Only edges whose boxes (grown by the
    // tolerance) meet can meet; of the pairs that do, the message names the first in the order
    // (i, k) of the plain double loop.
    std::vector<Box> boxes(n);
    for (size_t i = 0; i < n; ++i) {
        boxes[i] = segment_box(poly[i], poly[(i + 1) % n], kContactTol_m);
    }
    if (meeting_pairs(boxes, kMaxEdgePairs) > kMaxEdgePairs) {
        fail(e, "more than " + std::to_string(kMaxEdgePairs) +
                    " pairs of polygon edges whose bounding boxes meet, the limit (long edges side by side: "
                    "split them)");
    }
    bool crossed = false;
    size_t first_i = 0, first_k = 0;
    for_each_meeting_pair(boxes, [&](size_t i, size_t k) {
        if (k == i + 1 || (i == 0 && k == n - 1)) {
            return true;  // adjacent edges share a vertex
        }
        if (crossed && (first_i < i || (first_i == i && first_k < k))) {
            return true;  // an earlier pair already fails
        }
        if (segment_distance(poly[i], poly[(i + 1) % n], poly[k], poly[(k + 1) % n]) < kContactTol_m) {
            crossed = true;
            first_i = i;
            first_k = k;
        }
        return true;
    });
    if (crossed) {
        const Vec2 a = poly[first_i], b = poly[(first_i + 1) % n], c = poly[first_k], d = poly[(first_k + 1) % n];
        fail(e, "contour is self-intersecting: edge " + std::to_string(first_i) + " " + pt(a) + "-" + pt(b) +
                    " meets edge " + std::to_string(first_k) + " " + pt(c) + "-" + pt(d));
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
        fail(e, "unknown kind " + shown(kind) + "; expected \"opaque\" or \"transparent\"");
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
        o.radius_m = ranged(c, "radius", kCircleRadiusRange, ce);
        const double reach = std::max(std::fabs(o.center.x), std::fabs(o.center.y)) + o.radius_m;
        if (reach > kMaxCoordinate_m) {
            fail(ce, "reaches " + num(reach) + " m from the origin along an axis, more than the limit of " +
                         num(kMaxCoordinate_m) + " m");
        }
    }
    return o;
}

void Loader::check_start(World &w, const std::vector<Box> &boxes) const {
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
    } else if (w.obstacles.size() > 1) {
        // An obstacle that holds all the others is a room wall the robot starts outside of. At
        // most one can (two simple contours that do not touch cannot each hold the other), and
        // it encloses more area than any other: only the first of the largest needs the test.
        size_t big = 0;
        for (size_t i = 1; i < w.obstacles.size(); ++i) {
            if (enclosed_area(w.obstacles[i]) > enclosed_area(w.obstacles[big])) {
                big = i;
            }
        }
        const Obstacle &o = w.obstacles[big];
        bool holds_all = true;
        for (size_t k = 0; k < w.obstacles.size() && holds_all; ++k) {
            holds_all = k == big || (obstacle_contains(o, contour_point(w.obstacles[k])) &&
                                     !contours_within(o, boxes[big], w.obstacles[k], boxes[k], kContactTol_m));
        }
        if (holds_all) {
            fail(e, "start " + pt(r.start) + " is outside the room wall " + obstacle_element(big, o.id) +
                        " (it encloses every other obstacle)");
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

void Loader::check_obstacle_layout(const World &w, const std::vector<Box> &boxes) const {
    // The rules, in the order a plain loop over every obstacle k and every earlier one i would
    // check them: k touches the room wall, k lies outside it; then for each i < k (neither the
    // room): they touch, k lies inside i, k encloses i. The first failure in that order is the
    // one reported. Only pairs whose boxes (grown by the contact tolerance) meet can fail a pair
    // rule, so the sweep visits those alone, and the failure with the smallest place in the
    // order wins.
    struct Failure {
        size_t k, phase, i, rule;  ///< phase 0: the room's rules for k; 1: the pair (i, k)
        bool operator<(const Failure &o) const {
            return k != o.k ? k < o.k : phase != o.phase ? phase < o.phase : i != o.i ? i < o.i : rule < o.rule;
        }
    };
    bool failed = false;
    Failure first{0, 0, 0, 0};
    const auto consider = [&](const Failure &f) {
        if (!failed || f < first) {
            failed = true;
            first = f;
        }
    };
    const int room_i = w.room_index();
    const size_t none = w.obstacles.size();
    const size_t room = room_i >= 0 ? static_cast<size_t>(room_i) : none;
    if (room != none) {
        // Every obstacle is inside the room: one point of each contour (a contour inside that
        // does not touch the wall lies inside as a whole).
        const Obstacle &r = w.obstacles[room];
        for (size_t k = 0; k < w.obstacles.size(); ++k) {
            if (k != room && !obstacle_contains(r, contour_point(w.obstacles[k]))) {
                consider(Failure{k, 0, 0, 1});
                break;  // the smallest k; the room's touch rule for a smaller k is found below
            }
        }
    }
    for_each_meeting_pair(boxes, [&](size_t i, size_t k) {
        const Obstacle &a = w.obstacles[i];
        const Obstacle &b = w.obstacles[k];
        if (i == room || k == room) {
            const size_t other = i == room ? k : i;
            const Failure f{other, 0, 0, 0};
            if ((!failed || f < first) &&
                contours_within(w.obstacles[room], boxes[room], w.obstacles[other], boxes[other], kContactTol_m)) {
                consider(f);
            }
            return true;
        }
        if (failed && !(Failure{k, 1, i, 0} < first)) {
            return true;  // nothing this pair could find comes before the failure already found
        }
        if (contours_within(a, boxes[i], b, boxes[k], kContactTol_m)) {
            consider(Failure{k, 1, i, 0});
        } else if (obstacle_contains(a, contour_point(b))) {
            consider(Failure{k, 1, i, 1});
        } else if (obstacle_contains(b, contour_point(a))) {
            consider(Failure{k, 1, i, 2});
        }
        return true;
    });
    if (!failed) {
        return;
    }
    const Obstacle &b = w.obstacles[first.k];
    const std::string e = obstacle_element(first.k, b.id);
    if (first.phase == 0) {
        const std::string wall = obstacle_element(room, w.obstacles[room].id);
        if (first.rule == 0) {
            fail(e, "touches or crosses the room wall " + wall + "; make it part of the wall's contour or leave a gap");
        }
        fail(e, "lies outside the room wall " + wall);
    }
    const std::string other = obstacle_element(first.i, w.obstacles[first.i].id);
    switch (first.rule) {
    case 0:
        fail(e, "touches or crosses " + other +
                    "; obstacles are separate simple contours: merge them into one or leave a gap");
    case 1:
        fail(e, "lies inside " + other);
    default:
        fail(e, "encloses " + other);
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
    const double facing_deg = ranged(j, "facing_deg", kAngleRange, e);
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
    const json root = parse_json(checked_text(text));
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
               {"format", "name", "description", "robot", "obstacles", "landmarks", "sensors", "noise", "faults"});
    check_sizes(root);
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
            stem.resize(dot);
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
    if (root.contains("faults")) {
        load_faults(root["faults"], w.faults);
    }
    check_motion(w);

    const json &obstacles = member(root, "obstacles", "top level");
    if (!obstacles.is_array()) {
        fail("obstacles", std::string("must be an array, got ") + obstacles.type_name());
    }
    std::unordered_map<std::string, size_t> ids;
    ids.reserve(obstacles.size());
    for (size_t i = 0; i < obstacles.size(); ++i) {
        Obstacle o = load_obstacle(obstacles[i], i);
        const auto earlier = ids.emplace(o.id, i);
        if (!earlier.second) {
            fail(obstacle_element(i, o.id),
                 "duplicate obstacle id (obstacles[" + std::to_string(earlier.first->second) + "] has it too)");
        }
        w.obstacles.push_back(std::move(o));
    }
    std::vector<Box> boxes;
    boxes.reserve(w.obstacles.size());
    for (const Obstacle &o : w.obstacles) {
        boxes.push_back(obstacle_box(o, kContactTol_m));
    }
    // The work of the pair checks is bounded before it is done.
    if (meeting_pairs(boxes, kMaxObstaclePairs) > kMaxObstaclePairs) {
        fail("obstacles", "more than " + std::to_string(kMaxObstaclePairs) +
                              " pairs of obstacles whose bounding boxes meet, the limit (long obstacles side by side: "
                              "split them)");
    }
    check_start(w, boxes);
    check_obstacle_layout(w, boxes);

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

namespace {

/// The bytes of the file at `path`, at most kMaxWorldFileBytes + 1 of them (more is refused by
/// the loader with the size it found); throws WorldError for a file that cannot be read, a
/// directory, or a regular file known to be over the limit before it is read.
std::string read_world_file(const std::string &path) {
    const auto file_error = [&path](const std::string &problem) { return WorldError(path + ": file: " + problem); };
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw file_error(std::string("cannot open (") + std::strerror(errno) + ")");
    }
    struct Closer {
        int fd;
        ~Closer() { (void)::close(fd); }
    } closer{fd};
    struct stat st;
    if (::fstat(fd, &st) != 0) {
        throw file_error(std::string("cannot read (") + std::strerror(errno) + ")");
    }
    if (S_ISDIR(st.st_mode)) {
        throw file_error("is a directory, not a world file");
    }
    if (S_ISREG(st.st_mode) && static_cast<uintmax_t>(st.st_size) > kMaxWorldFileBytes) {
        throw file_error("is " + std::to_string(static_cast<uintmax_t>(st.st_size)) +
                         " bytes, more than the limit of " + std::to_string(kMaxWorldFileBytes) + " (16 MiB)");
    }
    // Read to the end (a pipe has no size), one byte past the limit at most.
    std::string text;
    char buf[65536];
    while (text.size() <= kMaxWorldFileBytes) {
        const size_t want = std::min(sizeof buf, kMaxWorldFileBytes + 1 - text.size());
        const ssize_t got = ::read(fd, buf, want);
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got < 0) {
            throw file_error(std::string("cannot read (") + std::strerror(errno) + ")");
        }
        if (got == 0) {
            break;
        }
        text.append(buf, static_cast<size_t>(got));
    }
    if (text.size() > kMaxWorldFileBytes) {
        throw file_error("is more than " + std::to_string(kMaxWorldFileBytes) + " bytes, the limit (16 MiB)");
    }
    return text;
}

}  // namespace

World load_world(const std::string &path) {
    World w = Loader(path).load(read_world_file(path));
    w.file = path;
    return w;
}

World parse_world(const std::string &json_text, const std::string &source) {
    return Loader(source).load(json_text);
}

}  // namespace hostsim

namespace hostsim {

OdometryErrorTerms odometry_error_terms(const World &world)
{
    const NoiseSpec &n = world.noise;
    OdometryErrorTerms t;
    const double w = n.odom_wheel_radius_frac, e = n.odom_wheelbase_frac;
    const double b = 2.0 * world.robot.radius_m;
    // dx = ((1 + e_l)·d_l + (1 + e_r)·d_r) / 2 · (1 + e_t), d_l,r = dx_true ∓ dθ·b/2
    t.trans_frac = n.odom_trans_frac + w * (1.0 + n.odom_trans_frac);
    // dθ = ((1 + e_r)·d_r - (1 + e_l)·d_l) / (b·(1 + e_b)) + e_θ
    t.rot_frac = n.odom_rot_frac + (w + e) / (1.0 - e);
    t.rot_per_m_rad = n.odom_rot_per_m_rad + 2.0 * w / (b * (1.0 - e));
    t.frame_m = world.robot.max_speed_m_s * (1.0 + n.control_v_frac) / world.sensors.control_rate_hz;
    const double turn_rad = world.robot.max_turn_rad_s * (1.0 + n.control_omega_frac) / world.sensors.control_rate_hz;
    t.trans_abs_m = w * turn_rad * b / 2.0 * (1.0 + n.odom_trans_frac);  // a turn's share of dx
    return t;
}

std::string check_odometry_bounds(const World &world, const OdometryBounds &b)
{
    constexpr double kBamToRad = 2.0 * kPi / 65536.0;
    const NoiseSpec &n = world.noise;
    const OdometryErrorTerms t = odometry_error_terms(world);
    const bool wheels = n.odom_wheel_radius_frac > 0.0 || n.odom_wheelbase_frac > 0.0;
    const std::string where = (world.file.empty() ? world.name : world.file) + ": ";
    char with[160] = "";
    char buf[640];
    const double trans_bound = b.trans_permille / 1000.0;
    if (wheels) {
        std::snprintf(with, sizeof with, " with odom_wheel_radius_frac %g and odom_wheelbase_frac %g",
                      n.odom_wheel_radius_frac, n.odom_wheelbase_frac);
    }
    if (t.trans_frac > trans_bound) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_trans_frac %g%s (%g in all) exceeds the explorer's odometry bound %g "
                      "(--odom-bound-trans-permille %d)",
                      n.odom_trans_frac, with, t.trans_frac, trans_bound, b.trans_permille);
        if (!wheels) {
            std::snprintf(buf, sizeof buf,
                          "noise.odom_trans_frac %g exceeds the explorer's odometry bound %g "
                          "(--odom-bound-trans-permille %d)",
                          n.odom_trans_frac, trans_bound, b.trans_permille);
        }
        return where + buf;
    }
    if (t.trans_abs_m * 1000.0 > b.trans_mm - 1) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_wheel_radius_frac %g turns up to %g mm of one frame's turn into dx, more than "
                      "the explorer's constant odometry bound less 1 mm (--odom-bound-trans-mm %d)",
                      n.odom_wheel_radius_frac, t.trans_abs_m * 1000.0, b.trans_mm);
        return where + buf;
    }
    const double rot_bound = b.rot_permille / 1000.0;
    if (t.rot_frac > rot_bound) {
        if (wheels) {
            std::snprintf(buf, sizeof buf,
                          "noise.odom_rot_frac %g%s (%g in all) exceeds the explorer's odometry bound %g "
                          "(--odom-bound-rot-permille %d)",
                          n.odom_rot_frac, with, t.rot_frac, rot_bound, b.rot_permille);
        } else {
            std::snprintf(buf, sizeof buf,
                          "noise.odom_rot_frac %g exceeds the explorer's odometry bound %g "
                          "(--odom-bound-rot-permille %d)",
                          n.odom_rot_frac, rot_bound, b.rot_permille);
        }
        return where + buf;
    }
    // The most one frame travels; the constant term, less one BAM for rounding, covers the
    // part of the per-metre noise above the per-metre bound over that distance.
    const double per_m_bound =
        b.rot_bam_per_m * kBamToRad + (t.frame_m > 0.0 ? (b.rot_bam - 1) * kBamToRad / t.frame_m : 0.0);
    if (t.rot_per_m_rad > per_m_bound) {
        std::snprintf(buf, sizeof buf,
                      "noise.odom_rot_per_m_deg %g%s (%g deg/m in all) exceeds the explorer's odometry bound %g deg/m "
                      "(--odom-bound-rot-bam-per-m %d with --odom-bound-rot-bam %d over at most %g m a frame)",
                      n.odom_rot_per_m_rad * kRadToDeg, with, t.rot_per_m_rad * kRadToDeg, per_m_bound * kRadToDeg,
                      b.rot_bam_per_m, b.rot_bam, t.frame_m);
        if (!wheels) {
            std::snprintf(buf, sizeof buf,
                          "noise.odom_rot_per_m_deg %g exceeds the explorer's odometry bound %g deg/m "
                          "(--odom-bound-rot-bam-per-m %d with --odom-bound-rot-bam %d over at most %g m a frame)",
                          n.odom_rot_per_m_rad * kRadToDeg, per_m_bound * kRadToDeg, b.rot_bam_per_m, b.rot_bam,
                          t.frame_m);
        }
        return where + buf;
    }
    return "";
}

}  // namespace hostsim
