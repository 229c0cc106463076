// world.hpp — the simulated world: obstacles, landmarks, robot and sensor settings, loaded from
// an explore-world/1 JSON file (docs/DESIGN.md#world-files). Units here are SI: metres, radians, seconds
// (the file gives angles in degrees; the loader converts).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "faults.hpp"

namespace hostsim {

struct Vec2 {
    double x = 0.0;  ///< m
    double y = 0.0;  ///< m
};

/// Opaque obstacles block motion, range beams and vision; transparent ones block motion and
/// range beams only (paper §2).
enum class ObstacleKind { Opaque, Transparent };

/// One simple closed contour: a polygon (counter-clockwise after loading) or a circle.
struct Obstacle {
    std::string id;
    ObstacleKind kind = ObstacleKind::Opaque;
    bool is_circle = false;
    std::vector<Vec2> polygon;   ///< vertices, m, counter-clockwise, no repeat of the first (polygons)
    Vec2 center;                 ///< m (circles)
    double radius_m = 0.0;       ///< m (circles)
    bool encloses_start = false; ///< the robot starts inside it: the room's outer wall, followed from inside
};

/// A recognisable landmark on an obstacle's boundary (paper §2). Its frame: origin at the
/// landmark, x axis along its facing.
struct Landmark {
    int id = 0;                  ///< 0..65535
    std::string obstacle;        ///< id of the obstacle that holds it
    Vec2 position;               ///< m, on the obstacle's boundary (within 2 cm of the contour)
    double facing_rad = 0.0;     ///< direction it faces (out of the obstacle), rad, (-pi, pi]
};

struct RobotSpec {
    Vec2 start;                  ///< m
    double start_theta_rad = 0.0;
    double radius_m = 0.2;
    double max_speed_m_s = 0.5;       ///< |v| is clamped to this
    double max_turn_rad_s = 1.5;      ///< |omega| is clamped to this
};

struct SensorSpec {
    double vision_range_m = 6.0;
    double vision_half_angle_rad = 80.0 * 3.14159265358979323846 / 180.0; ///< about the landmark's facing
    int range_count = 16;             ///< beams of the ring, evenly spaced, beam 0 ahead; 4..32
    double range_max_m = 3.0;         ///< a beam that hits nothing reads this
    double control_rate_hz = 10.0;    ///< frames per simulated second
};

/// Noise model: the paper's vision bounds (|e_r| <= k_r·r², angles <= k_a·r; ±25 cm and ±10° at
/// 5 m with the defaults), range, odometry and control noise. Every error is drawn uniformly
/// within its bound, so bounds hold.
struct NoiseSpec {
    double k_r_per_m = 0.01;                                ///< |e_r| <= k_r·r²
    double k_a_rad_per_m = 2.0 * 3.14159265358979323846 / 180.0; ///< |e_bearing|, |e_heading| <= k_a·r
    double range_noise_m = 0.01;      ///< |e| of a range beam
    double odom_trans_frac = 0.02;    ///< |e| of an odometry translation increment, fraction of it
    double odom_rot_frac = 0.02;      ///< |e| of an odometry rotation increment, fraction of it
    double odom_rot_per_m_rad = 0.01; ///< extra |e| of the rotation increment per metre travelled
    double control_v_frac = 0.05;     ///< |e| of the applied forward speed, fraction of the command
    double control_omega_frac = 0.05; ///< |e| of the applied turn rate, fraction of the command
    /// Systematic odometry error (Borenstein's UMBmark): each wheel's radius is off by a fraction
    /// drawn once per run, uniform within ±this, and the wheelbase the odometry assumes (twice the
    /// robot's radius) by one within ±odom_wheelbase_frac. Off (0) by default.
    double odom_wheel_radius_frac = 0.0;
    double odom_wheelbase_frac = 0.0;
};

struct World {
    std::string name;
    std::string file;            ///< path it was loaded from ("" when parsed from text)
    RobotSpec robot;
    std::vector<Obstacle> obstacles;
    std::vector<Landmark> landmarks;
    SensorSpec sensors;
    NoiseSpec noise;
    /// Faults injected into every run of the world (its "faults" block, with hostsim's --fault
    /// names and ranges; none by default). --fault options override them one by one.
    FaultSpec faults;

    /// Index of obstacle `id` in `obstacles`, or -1.
    int obstacle_index(const std::string &id) const;
    /// Index of landmark `id` in `landmarks`, or -1.
    int landmark_index(int id) const;
    /// Index of the obstacle that encloses the start (the room's outer wall), or -1 (open world).
    int room_index() const;
};

/// The explorer's odometry error bounds, in the core's units (explorer_odometry_bounds_t of
/// firmware/core/include/explore/explorer.h; the defaults are the core's): per frame, dx and dy
/// may each be off by d·trans_permille/1000 + trans_mm mm, dθ by |dθ|·rot_permille/1000 +
/// d·rot_bam_per_m/1000 + rot_bam BAM (d = |(dx, dy)| mm, 65536 BAM = one turn).
struct OdometryBounds {
    int trans_permille = 30;
    int trans_mm = 5;
    int rot_permille = 30;
    int rot_bam_per_m = 100;
    int rot_bam = 20;
};

/// The most the simulated odometry of `world` is off by in one frame, in the terms of the core's
/// bounds: a fraction of the translation, an absolute translation (a turn's share through
/// unequal wheels), m, a fraction of the rotation and a rotation per metre; and the most one
/// frame travels, m. The random noise plus the systematic (wheel radius, wheelbase) error at
/// its worst.
struct OdometryErrorTerms {
    double trans_frac = 0.0;
    double trans_abs_m = 0.0;
    double rot_frac = 0.0;
    double rot_per_m_rad = 0.0;
    double frame_m = 0.0;
};
OdometryErrorTerms odometry_error_terms(const World &world);

/// Whether the explorer, configured with `b`, bounds the world's odometry noise on every
/// frame: "" when it does, else one line naming the noise field, its value and the limit.
/// The rule: odom_trans_frac <= trans_permille/1000; odom_rot_frac <= rot_permille/1000;
/// odom_rot_per_m_rad·d <= (rot_bam_per_m·d/1000 + rot_bam - 1) BAM for every d up to the
/// most one frame travels (max_speed·(1 + control_v_frac) / control_rate_hz): the constant
/// terms keep one unit (1 mm, 1 BAM) for the rounding at the wire.
std::string check_odometry_bounds(const World &world, const OdometryBounds &b);

/// The format tag a world file must carry.
inline constexpr const char *kWorldFormat = "explore-world/1";

// Limits of a world file (hostsim/worlds/README.md, "Limits"). Sizes are checked before
// contents, so a file beyond one is refused before the work it would cost is done; each refusal
// is one line naming the limit and the value found.

/// Largest world file (or text given to parse_world), bytes: 16 MiB.
inline constexpr std::size_t kMaxWorldFileBytes = std::size_t{16} << 20;
/// Deepest nesting of JSON arrays and objects (the top-level object is level 1; a world
/// needs 5). Checked while parsing, so a deeper file never builds its tree.
inline constexpr int kMaxJsonDepth = 64;
/// Most JSON values (numbers, strings, booleans, nulls, arrays and objects, each counted once)
/// in one file: twice what the largest world the other limits allow needs, and a bound on the
/// memory of the parsed tree (some 250 MB at most) whatever the file holds.
inline constexpr std::size_t kMaxJsonValues = 2000000;
/// Most obstacles in one world, the room wall included.
inline constexpr std::size_t kMaxObstacles = 50000;
/// Most vertices of one polygon, as written (a closing repeat of the first vertex counts).
inline constexpr std::size_t kMaxPolygonVertices = 1000;
/// Most polygon vertices of all obstacles together, as written.
inline constexpr std::size_t kMaxTotalVertices = 250000;
/// Most landmarks in one world: the explorer's capacity (EXPLORE_MAX_LANDMARKS of
/// firmware/core/include/explore/config.h). A world with more is refused: the run could
/// never classify the rest.
inline constexpr std::size_t kMaxLandmarks = 32;
/// Most pairs of obstacles whose bounding boxes (grown by the 1 mm contact tolerance) meet: the
/// pairs the layout rules test one by one (a room of boxes apart has one pair per obstacle, with
/// the wall). It bounds the load time of a hostile world of long thin obstacles side by side.
inline constexpr std::size_t kMaxObstaclePairs = 1000000;
/// Most pairs of edges of one polygon whose bounding boxes meet (the same, for the test that
/// its contour is simple; a regular 1000-gon has 2000).
inline constexpr std::size_t kMaxEdgePairs = 100000;
/// Longest name or obstacle id, bytes.
inline constexpr std::size_t kMaxIdentifierBytes = 64;
/// Every point of a world (start, vertices, circles, landmarks) lies within this distance
/// of the origin along each axis, m: Box2D's single-precision positions stay well under
/// a millimetre there.
inline constexpr double kMaxCoordinate_m = 1000.0;

/// A world file that breaks the format. what() is one line: "FILE: ELEMENT: PROBLEM".
class WorldError : public std::runtime_error {
public:
    explicit WorldError(const std::string &msg) : std::runtime_error(msg) {}
};

/// Load and validate the world in `path`; throws WorldError. A missing or unreadable file, a
/// directory, a file over kMaxWorldFileBytes and an empty file each have their own message
/// ("FILE: file: PROBLEM"). A UTF-8 byte order mark at the start is skipped.
World load_world(const std::string &path);

/// Parse and validate a world from JSON text (UTF-8, an optional byte order mark first);
/// `source` names it in errors; throws WorldError.
World parse_world(const std::string &json_text, const std::string &source);

// Geometry of obstacles, as the loader uses it (m). Helpful to the simulator and the tests.

/// Signed area of a polygon, m²: positive when its vertices run counter-clockwise.
double polygon_signed_area(const std::vector<Vec2> &polygon);

/// True when `p` lies inside the obstacle's contour (the room wall's inside is the room).
/// Points on the contour itself may go either way.
bool obstacle_contains(const Obstacle &obstacle, Vec2 p);

/// Distance from `p` to the obstacle's contour, m; `nearest`, when given, gets the closest
/// point of the contour.
double obstacle_boundary_distance(const Obstacle &obstacle, Vec2 p, Vec2 *nearest = nullptr);

/// Smallest distance between the contours of two obstacles, m (0 when they touch or cross;
/// a contour lying inside the other gives the gap between them too).
double obstacle_contour_gap(const Obstacle &a, const Obstacle &b);

}  // namespace hostsim
