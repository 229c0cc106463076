// main.cpp — hostsim: the Box2D host simulator of the landmark explorer: the command line
// (docs/DESIGN.md#parts, docs/DESIGN.md#lockstep-and-its-timeout).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <chrono>

#include "run.hpp"
#include "sim.hpp"
#include "world.hpp"

namespace {

void usage(FILE *to)
{
    std::fputs(
        "usage: hostsim --world FILE --out DIR [options]\n"
        "\n"
        "Simulates a robot with the paper's vision, range ring, bumper and odometry in the world\n"
        "FILE and feeds the exploration core (explore-firmware) one sensor frame per control\n"
        "period over LCM, in lockstep: frame k out, command k back, then the physics steps.\n"
        "Writes DIR/log.lcm (every channel, simulated time stamps) and DIR/summary.json, also\n"
        "when stopped by SIGINT/SIGTERM or the time limit.\n"
        "\n"
        "options:\n"
        "  --world FILE          explore-world/1 JSON file (required)\n"
        "  --out DIR             run directory, created if missing (required); one that holds a\n"
        "                        run already (log.lcm or summary.json) is refused, never overwritten\n"
        "  --seed N              seed of all noise (default 1)\n"
        "  --max-sim-time S      end the run after S simulated seconds (default 3600)\n"
        "  --realtime            free-running at wall-clock speed, for watching live (the truth\n"
        "                        goes on the bus too)\n"
        "  --publish-truth       publish the truth on the bus (always in the log; off in lockstep,\n"
        "                        where nothing in the loop reads it)\n"
        "  --lcm-url URL         LCM URL (default: LCM's default, LCM_DEFAULT_URL)\n"
        "  --timeout-ms N        lockstep: wait this long for a command, then stop the robot\n"
        "                        for the period and count a miss (default 1000)\n"
        "  --wait-firmware S     resend the first frame until answered, at most S s (default 10)\n"
        "  --peer-timeout S      the firmware counts as gone when no command has come for S s of\n"
        "                        wall time: the robot is stopped and the run ends aborted\n"
        "                        (default 5; 0 = wait for ever)\n"
        "  --peer-pid PID        the firmware's process: its death ends the run at once (aborted)\n"
        "  --fault NAME=VALUE    inject a fault, seeded (repeatable; docs/DESIGN.md#fault-injection):\n"
        "                        frame_drop, frame_duplicate, frame_delay, frame_reorder (probability\n"
        "                        per frame), frame_delay_ms; sonar_dropout, sonar_garbage\n"
        "                        (probability per beam), sonar_stuck (beams); vision_miss,\n"
        "                        vision_misrecognition (probability per sighting); odom_bias_scale,\n"
        "                        odom_bias_deg_per_m, odom_slip (probability per frame),\n"
        "                        odom_slip_frac; kidnap_at_s (back to the start pose at that time).\n"
        "                        A world's \"faults\" block sets the same names; --fault overrides\n"
        "  --mode explore|search what the firmware was told to do (for the summary)\n"
        "  --search ID           the searched landmark id (implies --mode search)\n"
        "  --odom-bound-trans-permille N, --odom-bound-trans-mm MM, --odom-bound-rot-permille N,\n"
        "  --odom-bound-rot-bam-per-m N, --odom-bound-rot-bam N\n"
        "                        the odometry bounds explore-firmware was given (its --odom-*\n"
        "                        options, same units and ranges; default the core's 30, 5, 30,\n"
        "                        100, 20). A world whose odometry noise they do not cover is\n"
        "                        refused (exit 2): noise.odom_trans_frac <= trans/1000,\n"
        "                        odom_rot_frac <= rot/1000, odom_rot_per_m_deg within\n"
        "                        rot-bam-per-m plus what rot-bam - 1 covers over one frame\n"
        "  --quiet               no progress line\n"
        "  --control SCRIPT      scripted operator commands in simulated time, e.g.\n"
        "                        \"t=120 pause; t=150 resume; t=400 return_home\" (commands:\n"
        "                        explore, search ID, pause, resume, stop, return_home, estop,\n"
        "                        reset), each sent on the control channel before the first frame\n"
        "                        at or after its time, and its answer awaited\n"
        "  --control-source NAME the source the scripted commands carry (default hostsim)\n"
        "  --check               no run: load and check the world (with --fault and the odometry\n"
        "                        bounds) and say so; exit 0 when good, 2 with its one line when not\n"
        "  --bench-physics N     no LCM: time N periods of physics and sensing under a scripted\n"
        "                        drive (back off and turn on bumps) and print periods per second\n"
        "  -h, --help            this text\n"
        "\n"
        "Exit status: 0 when the run ended (see summary.json's outcome) with no problems; 3 when it\n"
        "ended with problems that summary.json's \"problems\" name (frames refused, a pool of the\n"
        "core full, commands from a second publisher, log errors, landmarks left undone); 1 on a\n"
        "run-time error (LCM, files, a firmware that never answered, died or fell silent); 2 on bad\n"
        "usage, a bad world file or a run directory in use.\n",
        to);
}

[[noreturn]] void bad(const std::string &msg)
{
    std::fprintf(stderr, "hostsim: %s (see --help)\n", msg.c_str());
    std::exit(2);
}

double parse_double(const char *opt, const char *v, double lo, double hi)
{
    char *end = nullptr;
    const double d = std::strtod(v, &end);
    if (end == v || *end != '\0' || !(d >= lo && d <= hi)) {
        bad(std::string(opt) + " needs a number within " + std::to_string(lo) + ".." + std::to_string(hi) +
            ", not '" + v + "'");
    }
    return d;
}

long long parse_int(const char *opt, const char *v, long long lo, long long hi)
{
    char *end = nullptr;
    const long long n = std::strtoll(v, &end, 10);
    if (end == v || *end != '\0' || n < lo || n > hi) {
        bad(std::string(opt) + " needs a whole number within " + std::to_string(lo) + ".." +
            std::to_string(hi) + ", not '" + v + "'");
    }
    return n;
}

extern "C" void on_signal(int) { hostsim::request_stop(); }

/// Physics and sensing alone, no LCM: N periods of a scripted drive, timed.
int bench_physics(const hostsim::World &world, uint64_t seed, long long periods)
{
    hostsim::Simulator sim(world, seed);
    const auto t0 = std::chrono::steady_clock::now();
    long long turning = 0;
    size_t observations = 0;
    for (long long k = 1; k <= periods; ++k) {
        const explore::sensor_frame_t f = sim.sense(k);
        const explore::truth_t t = sim.truth(k);
        observations += static_cast<size_t>(f.obs_count) + static_cast<size_t>(t.visible_count > 0);
        if (f.bumper || (f.range_count > 0 && f.range_m[0] < 0.4)) turning = 15;
        sim.step(turning > 0 ? -0.1 : 0.4, turning > 0 ? 1.0 : 0.1);
        if (turning > 0) --turning;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("bench-physics world=%s periods=%lld wall_s=%.3f periods_per_s=%.0f "
                "real_time_factor=%.0f path_m=%.1f contacts=%d observations=%zu\n",
                world.name.c_str(), periods, wall, static_cast<double>(periods) / wall,
                sim.sim_time_s() / wall, sim.path_length_m(), sim.contacts(), observations);
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    hostsim::RunOptions opt;
    long long bench_periods = 0;
    bool check_only = false;
    hostsim::OdometryBounds bounds;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char * {
            if (i + 1 >= argc) bad(a + " needs a value");
            return argv[++i];
        };
        if (a == "-h" || a == "--help") { usage(stdout); return 0; }
        else if (a == "--world") opt.world_file = value();
        else if (a == "--out") opt.out_dir = value();
        else if (a == "--seed") opt.seed = static_cast<uint64_t>(parse_int("--seed", value(), 0, INT64_MAX));
        else if (a == "--max-sim-time") opt.max_sim_time_s = parse_double("--max-sim-time", value(), 0.0, 1e7);
        else if (a == "--realtime") opt.realtime = opt.publish_truth = true;
        else if (a == "--publish-truth") opt.publish_truth = true;
        else if (a == "--lcm-url") opt.lcm_url = value();
        else if (a == "--timeout-ms") opt.timeout_ms = static_cast<int>(parse_int("--timeout-ms", value(), 1, 600000));
        else if (a == "--wait-firmware") opt.wait_firmware_s = parse_double("--wait-firmware", value(), 0.0, 3600.0);
        else if (a == "--peer-timeout") opt.peer_timeout_s = parse_double("--peer-timeout", value(), 0.0, 3600.0);
        else if (a == "--peer-pid") opt.peer_pid = static_cast<long>(parse_int("--peer-pid", value(), 1, 4194304));
        else if (a == "--fault") {
            hostsim::FaultSpec checked;
            const std::string text = value();
            const std::string why = hostsim::parse_fault(text, checked);
            if (!why.empty()) bad(why);
            opt.faults.push_back(text);
        }
        else if (a == "--mode") {
            opt.mode = value();
            if (opt.mode != "explore" && opt.mode != "search") bad("--mode is explore or search, not '" + opt.mode + "'");
        } else if (a == "--search") {
            opt.search_target = static_cast<int>(parse_int("--search", value(), 0, 65535));
            opt.mode = "search";
        } else if (a == "--quiet") opt.progress = false;
        else if (a == "--odom-bound-trans-permille")
            bounds.trans_permille = static_cast<int>(parse_int("--odom-bound-trans-permille", value(), 0, 990));
        else if (a == "--odom-bound-trans-mm")
            bounds.trans_mm = static_cast<int>(parse_int("--odom-bound-trans-mm", value(), 1, 1000));
        else if (a == "--odom-bound-rot-permille")
            bounds.rot_permille = static_cast<int>(parse_int("--odom-bound-rot-permille", value(), 0, 990));
        else if (a == "--odom-bound-rot-bam-per-m")
            bounds.rot_bam_per_m = static_cast<int>(parse_int("--odom-bound-rot-bam-per-m", value(), 0, 65536));
        else if (a == "--odom-bound-rot-bam")
            bounds.rot_bam = static_cast<int>(parse_int("--odom-bound-rot-bam", value(), 1, 16384));
        else if (a == "--check") check_only = true;
        else if (a == "--control") {
            std::string error;
            if (!hostsim::parse_control_script(value(), &opt.control, &error)) bad(error);
        }
        else if (a == "--control-source") opt.control_source = value();
        else if (a == "--bench-physics") bench_periods = parse_int("--bench-physics", value(), 1, 100000000);
        else bad("unknown option '" + a + "'");
    }
    if (opt.world_file.empty()) bad("--world FILE is required");
    if (opt.out_dir.empty() && bench_periods == 0 && !check_only) bad("--out DIR is required");
    if (opt.mode == "search" && opt.search_target < 0) bad("--mode search needs --search ID");

    hostsim::World world;
    try {
        world = hostsim::load_world(opt.world_file);
    } catch (const hostsim::WorldError &e) {
        std::fprintf(stderr, "hostsim: %s\n", e.what());
        return 2;
    }
    const std::string uncovered = hostsim::check_odometry_bounds(world, bounds);
    if (!uncovered.empty()) {
        std::fprintf(stderr, "hostsim: %s: the explorer could not bound this odometry; give both programs "
                             "bounds that cover it (tools/explore derives them from the world)\n",
                     uncovered.c_str());
        return 2;
    }
    if (check_only) {
        hostsim::FaultSpec faults = world.faults;
        for (const std::string &text : opt.faults) hostsim::parse_fault(text, faults);
        std::printf("hostsim: %s: a good world: %zu obstacles, %zu landmarks%s\n", opt.world_file.c_str(),
                    world.obstacles.size(), world.landmarks.size(), faults.any() ? ", faults injected" : "");
        return 0;
    }
    if (bench_periods > 0) {
        return bench_physics(world, opt.seed, bench_periods);
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit: the writes fail and are counted, as on a full disk
    return hostsim::run_simulation(world, opt);
}
