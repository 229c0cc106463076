// sim.hpp — the robot in its world: Box2D physics of a circular robot among static obstacles,
// and the paper's sensors (paper §2 and §5): vision with bounded errors, a range ring, a bumper and
// odometry. One seeded generator drives all noise: the same world and seed give the same run.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "explore/sensor_frame_t.hpp"
#include "explore/truth_t.hpp"
#include "faults.hpp"
#include "rng.hpp"
#include "world.hpp"

namespace hostsim {

/// The true pose of the robot, world frame.
struct Pose {
    double x_m = 0.0;
    double y_m = 0.0;
    double theta_rad = 0.0;
};

class Simulator {
public:
    /// Build the Box2D world for `world`; all noise from `seed`.
    Simulator(const World &world, uint64_t seed);
    ~Simulator();
    Simulator(const Simulator &) = delete;
    Simulator &operator=(const Simulator &) = delete;

    /// What the robot senses now: vision of every recognised landmark (with bounds), the range
    /// ring, the bumper, and the odometry increment accumulated since the last frame (which is
    /// then reset). `seq` and `utime` are written into the frame. Observations are in id order,
    /// or the MAX_OBSERVATIONS nearest, nearest first, when more are recognised. The bumper is
    /// pressed while the robot touches an obstacle, and also when a touch began (and ended)
    /// since the last frame.
    explore::sensor_frame_t sense(int64_t seq);

    /// Apply the command (v m/s, omega rad/s) for one control period: clamp to the robot's
    /// limits, perturb it (control noise), integrate the motion with Box2D against the
    /// obstacles, and accumulate the true motion into the odometry (with odometry noise).
    void step(double v_m_s, double omega_rad_s);

    /// Ground truth for frame `seq`: pose, velocity, contacts, visible landmark ids (every
    /// landmark recognisable from the true pose, in id order: the ids of the frame's
    /// observations unless more than MAX_OBSERVATIONS are in view). Draws no noise.
    explore::truth_t truth(int64_t seq) const;

    const Pose &pose() const;
    double sim_time_s() const;         ///< simulated time since the start
    int64_t utime() const;             ///< sim_time_s in microseconds
    /// Contacts begun with any obstacle so far: bumper hits, i.e. times the robot went from
    /// touching no obstacle to touching one (one per hit, however many edges it slides along).
    int contacts() const;
    double path_length_m() const;      ///< true distance travelled
    double period_s() const;           ///< 1 / control rate
    /// The systematic odometry error drawn for this run (NoiseSpec::odom_wheel_*): left and right
    /// wheel radius and wheelbase, fractions; false when the world has none.
    bool wheel_errors(double *left_frac, double *right_frac, double *wheelbase_frac) const;
    /// Ids of the landmarks recognisable from the current true pose (no noise).
    std::vector<int> visible_landmarks() const;
    /// Every landmark seen at least once so far (reported in a sense() frame), ids ascending.
    const std::vector<int> &seen_landmarks() const;

    /// Inject `faults` (not owned; nullptr: none) into what the sensors report from now on: the
    /// sonar, vision and odometry faults of its spec in sense(), the kidnap in step(). Counted in
    /// faults->counts(). Landmarks count as seen (seen_landmarks) by what vision truly recognised.
    void inject(Faults *faults);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hostsim
