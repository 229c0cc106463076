// faults.hpp — faults injected into a run, on purpose and seeded: what the bus does to frames,
// what a failing sonar, a confused camera and slipping wheels report, and a kidnapped robot
// (docs/DESIGN.md#fault-injection). Every fault is off by default; a run with none is the
// ordinary run, bit for bit (the faults draw from a generator of their own).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rng.hpp"

namespace hostsim {

/// The faults of a run. Probabilities are per frame (frame_*, odom_slip), per beam (sonar_*)
/// or per sighting (vision_*), in [0, 1].
struct FaultSpec {
    double frame_drop = 0.0;       ///< the frame is not sent: no command, the robot stops for the period
    double frame_duplicate = 0.0;  ///< the frame is sent twice
    double frame_delay = 0.0;      ///< the frame is held frame_delay_ms of wall time before it is sent
    double frame_delay_ms = 20.0;  ///< how long, ms (0..10000)
    double frame_reorder = 0.0;    ///< the previous frame is sent again after this one (an old frame, late)
    double sonar_dropout = 0.0;    ///< the beam reads the maximum range (no echo)
    double sonar_garbage = 0.0;    ///< the beam reads a uniform value in [0, range_max]
    int sonar_stuck = 0;           ///< beams (0..range_count) that read their first value for ever
    double vision_miss = 0.0;      ///< the landmark is not reported
    double vision_misrecognition = 0.0;  ///< it is reported with another landmark's id
    double odom_bias_scale = 0.0;  ///< the odometry's distances are (1 + this) times the truth (-0.5..0.5)
    double odom_bias_deg_per_m = 0.0;  ///< and it turns this much per metre more than the robot (-45..45)
    double odom_slip = 0.0;        ///< the frame's odometry is off by up to odom_slip_frac of itself
    double odom_slip_frac = 0.5;   ///< (0..1)
    double kidnap_at_s = -1.0;     ///< at this simulated time the robot is carried back to its start pose; < 0: never

    bool any() const;
};

/// Set the fault `name` of `spec` to `value`: "" when the name is known and the value within its
/// range, else the message ("NAME: VALUE is not in LO..HI", "unknown fault 'NAME' (names: ...)").
std::string set_fault(const std::string &name, double value, FaultSpec &spec);

/// Parse one "NAME=VALUE" of --fault into `spec`; "" when it is good, else the message.
std::string parse_fault(const std::string &text, FaultSpec &spec);

/// Whether `name` is a fault's name.
bool fault_known(const std::string &name);

/// The faults' names, sorted, joined by ", " (for messages).
std::string fault_names();

/// What was injected, counted.
struct FaultCounts {
    uint64_t frames_dropped = 0;
    uint64_t frames_duplicated = 0;
    uint64_t frames_delayed = 0;
    uint64_t frames_reordered = 0;
    uint64_t beams_dropped = 0;
    uint64_t beams_garbage = 0;
    uint64_t beams_stuck = 0;
    uint64_t sightings_missed = 0;
    uint64_t sightings_misrecognised = 0;
    uint64_t frames_slipped = 0;
    uint64_t kidnaps = 0;
};

/// The run's faults and their generator (seeded from the run's seed, apart from the noise).
class Faults {
public:
    Faults(const FaultSpec &spec, uint64_t seed);
    const FaultSpec &spec() const { return spec_; }
    FaultCounts &counts() { return counts_; }
    const FaultCounts &counts() const { return counts_; }
    /// True with probability p (draws nothing when p is 0, so that a fault that is off changes
    /// nothing else).
    bool happens(double p);
    /// Uniform in [0, 1).
    double unit() { return rng_.unit(); }

private:
    FaultSpec spec_;
    Rng rng_;
    FaultCounts counts_;
};

}  // namespace hostsim
