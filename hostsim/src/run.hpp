// run.hpp — one simulated run: the lockstep loop over LCM with the firmware process
// (docs/DESIGN.md#lockstep-and-its-timeout), the recorder of every channel into the run's LCM
// log, and summary.json (explore-summary/1, docs/DESIGN.md#the-run-summary).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <explore/channels.hpp>

#include "faults.hpp"
#include "world.hpp"

namespace hostsim {

/// One step of a run's scripted control (--control): at simulated time utime, command cmd
/// (explore::control_t::CMD_*) with argument arg (a search's landmark id).
struct ControlStep {
    int64_t utime = 0;
    int8_t cmd = 0;
    int32_t arg = 0;
};

/// Parse a control script: steps "t=SECONDS COMMAND [ID]" separated by ';' (COMMAND: explore,
/// search ID, pause, resume, stop, return_home, estop, reset), in non-decreasing time. On an
/// error, false and *error says which step and why.
bool parse_control_script(const std::string &text, std::vector<ControlStep> *out, std::string *error);

struct RunOptions {
    std::string world_file;
    uint64_t seed = 1;
    std::string out_dir;
    double max_sim_time_s = 3600.0;   ///< the run ends with outcome time_limit here
    bool realtime = false;            ///< free-running at wall-clock speed instead of lockstep
    /// Publish the truth on the bus too (live viewers: explore-live, lcm-spy); it is always in
    /// the log. Off by default in lockstep: nothing in the loop reads it, and every process on
    /// the group would receive it each period. main() turns it on with --realtime.
    bool publish_truth = false;
    std::string lcm_url;              ///< "" = LCM's default
    int timeout_ms = 1000;            ///< lockstep: longest wait for the command of a frame
    double wait_firmware_s = 10.0;    ///< resend frame 1 until answered, at most this long
    /// The firmware counts as gone when no command has come for this long (wall time) after it
    /// first answered: the robot is stopped and the run ends "aborted"; 0 = wait for ever.
    double peer_timeout_s = 5.0;
    /// The firmware's process id, when known: its death ends the run at once ("aborted"). -1 = not known.
    long peer_pid = -1;
    /// Faults injected on purpose: the --fault settings ("NAME=VALUE", each checked when given),
    /// applied over the world's "faults" block (none by default).
    std::vector<std::string> faults;
    std::string mode = "explore";     ///< explore or search (for the summary)
    int search_target = -1;           ///< landmark id searched for, -1 = none
    bool progress = true;             ///< one-line progress on stderr
    std::string sensor_channel = explore::channels::SENSOR;
    std::string cmd_channel = explore::channels::CMD;
    std::string status_channel = explore::channels::STATUS;
    std::string truth_channel = explore::channels::TRUTH;
    std::string control_channel = explore::channels::CONTROL;
    /// Scripted control: each step published on control_channel (source control_source, seq 1,
    /// 2, ...) just before the first frame at or after its time, and its answer awaited.
    std::vector<ControlStep> control;
    std::string control_source = "hostsim";
    /// Channels of the core's other telemetry, logged as they come.
    std::string telemetry_regex = std::string("(") + explore::channels::MAP + "|" + explore::channels::GRAPH + "|" +
                                  explore::channels::RELATIONS + ").*";
};

/// Exit status of a run that ended but could not do its job for a reason the summary's
/// "problems" name (frames refused, a core pool full, a silent or second firmware, log errors).
constexpr int EXIT_PROBLEMS = 3;

/// Run `world` with `opt`; writes log.lcm and summary.json into opt.out_dir, which must not hold
/// a run already (no log.lcm, no summary.json). Returns the process exit status: 0 when the run
/// ended normally (whatever its outcome) with no problems, EXIT_PROBLEMS when it ended with
/// some, 1 on an error (LCM unusable, the firmware never answered or stopped answering, files not
/// writable, the run directory in use), each said on stderr and in the summary where there is one.
int run_simulation(const World &world, const RunOptions &opt);

/// Ask a running simulation to end (from a signal handler): it stops after the current
/// frame, writes its summary with outcome "aborted" and returns.
void request_stop();

}  // namespace hostsim
