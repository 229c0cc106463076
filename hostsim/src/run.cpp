// run.cpp — the lockstep loop, the recorder and the summary (docs/DESIGN.md#lockstep-and-its-timeout,
// docs/DESIGN.md#the-run-summary).
//
// Lockstep: publish frame k (and truth k), wait for the command that echoes k (timeout: the
// robot stops for this period and the miss is counted), then step the physics. Every message
// of the run goes into log.lcm with the simulated time as its timestamp, in the order the
// simulator handled it, so the same world and seed give the same log, bit for bit (the firmware
// publishes its telemetry for frame k before the command for k; see lcm_bridge.c).
//
// The summary holds raw facts only: per landmark what the explorer reported (state, reason,
// inside_of: the landmark whose obstacle it circled when it put this one inside) next to what
// the world file says (its obstacle) and what vision saw. Judging the run against the truth
// (classification in configuration space, relation containment) is the tools' job
// (explore_tools.grade, run by the launcher after hostsim exits).
#include "run.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "explore/explorer_status_t.hpp"
#include "explore/landmark_report_t.hpp"
#include "explore/motion_cmd_t.hpp"
#include "sim.hpp"

namespace hostsim {
namespace {

std::atomic<bool> g_stop{false};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The run's LCM log: every event timestamped with simulated time.
class Recorder {
public:
    explicit Recorder(const std::string &path) : log_(path, "w") {}
    bool good() const { return log_.good(); }
    void write(int64_t utime, const std::string &channel, const void *data, int32_t size)
    {
        lcm::LogEvent ev;
        ev.eventnum = 0;
        ev.timestamp = utime;
        ev.channel = channel;
        ev.datalen = size;
        ev.data = const_cast<void *>(data);
        if (log_.writeEvent(&ev) != 0) {
            errors_++;
        }
        events_++;
    }
    uint64_t events() const { return events_; }
    uint64_t errors() const { return errors_; }

private:
    lcm::LogFile log_;
    uint64_t events_ = 0;
    uint64_t errors_ = 0;
};

/// What the simulator hears from the core.
struct Inbox {
    Recorder *rec = nullptr;
    const int64_t *now_utime = nullptr;
    int64_t want_seq = -1;
    bool got_cmd = false;
    explore::motion_cmd_t cmd;
    explore::motion_cmd_t last_cmd;
    bool have_status = false;
    explore::explorer_status_t status;
    uint64_t stale_cmds = 0;
    uint64_t undecodable = 0;

    static void cmd_cb(const lcm_recv_buf_t *rb, const char *channel, void *user)
    {
        static_cast<Inbox *>(user)->on_cmd(rb, channel);
    }
    static void status_cb(const lcm_recv_buf_t *rb, const char *channel, void *user)
    {
        static_cast<Inbox *>(user)->on_status(rb, channel);
    }
    static void telemetry_cb(const lcm_recv_buf_t *rb, const char *channel, void *user)
    {
        static_cast<Inbox *>(user)->on_telemetry(rb, channel);
    }

    void on_cmd(const lcm_recv_buf_t *rb, const std::string &channel)
    {
        rec->write(*now_utime, channel, rb->data, static_cast<int32_t>(rb->data_size));
        explore::motion_cmd_t c;
        if (c.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0) {
            undecodable++;
            return;
        }
        last_cmd = c;
        if (c.seq == want_seq) {
            cmd = c;
            got_cmd = true;
        } else {
            stale_cmds++;  // an answer that came too late for its frame
        }
    }
    void on_status(const lcm_recv_buf_t *rb, const std::string &channel)
    {
        rec->write(*now_utime, channel, rb->data, static_cast<int32_t>(rb->data_size));
        if (status.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0) {
            undecodable++;
            have_status = false;
            return;
        }
        have_status = true;
    }
    void on_telemetry(const lcm_recv_buf_t *rb, const std::string &channel)
    {
        rec->write(*now_utime, channel, rb->data, static_cast<int32_t>(rb->data_size));
    }
};

std::string state_name(int8_t s)
{
    switch (s) {
    case explore::landmark_report_t::STATE_UNSEEN: return "unseen";
    case explore::landmark_report_t::STATE_SEEN: return "seen";
    case explore::landmark_report_t::STATE_VISITED: return "visited";
    case explore::landmark_report_t::STATE_UNREACHABLE: return "unreachable";
    case explore::landmark_report_t::STATE_LOST: return "lost";
    default: return "unknown";
    }
}

std::string reason_text(int8_t r)
{
    switch (r) {
    case explore::landmark_report_t::REASON_NONE: return "";
    case explore::landmark_report_t::REASON_NO_PATH: return "no way there: the travels to it ran out of tries or time";
    case explore::landmark_report_t::REASON_BLOCKED: return "boundary following could not close the circuit";
    case explore::landmark_report_t::REASON_NOT_REACQUIRED: return "not recognised again where it should be seen";
    case explore::landmark_report_t::REASON_CAPACITY: return "a fixed pool of the core ran out";
    case explore::landmark_report_t::REASON_INCONSISTENT: return "its relations were inconsistent";
    case explore::landmark_report_t::REASON_GAVE_UP: return "its obstacle circled without finding it inside, too often";
    default: return "reason code " + std::to_string(r);
    }
}

/// The planning counters of the last status (explorer_travel_counters_t, paper §4.3).
nlohmann::json travel_json(const explore::explorer_status_t &st)
{
    nlohmann::json t;
    t["selections"] = st.selections;
    t["selected_by_graph"] = st.selected_by_graph;
    t["global_plans"] = st.global_plans;
    t["global_replans"] = st.global_replans;
    t["local_plans"] = st.local_plans;
    t["local_replans"] = st.local_replans;
    t["stages_done"] = st.stages_done;
    t["reactive_fallbacks"] = st.reactive_fallbacks;
    t["out_of_view"] = st.out_of_view;
    t["out_of_view_planned"] = st.out_of_view_planned;
    t["blind_travels"] = st.blind_travels;
    t["frontier_trips"] = st.frontier_trips;
    return t;
}

void write_summary(const std::string &path, const World &w, const RunOptions &opt, const Simulator &sim,
                   const Inbox &in, const std::string &outcome, double wall_s, uint64_t misses,
                   uint64_t frames)
{
    using nlohmann::json;
    std::map<int, const explore::landmark_report_t *> reports;
    if (in.have_status) {
        for (int k = 0; k < in.status.landmark_count && k < explore::explorer_status_t::MAX_LANDMARKS; ++k) {
            const auto &r = in.status.landmarks[static_cast<size_t>(k)];
            reports[r.id] = &r;
        }
    }
    const auto &seen = sim.seen_landmarks();
    std::set<int> seen_set(seen.begin(), seen.end());
    json lms = json::array();
    for (const auto &l : w.landmarks) {
        json j;
        j["id"] = l.id;
        j["obstacle"] = l.obstacle;
        j["seen"] = seen_set.count(l.id) > 0;
        auto it = reports.find(l.id);
        if (it != reports.end()) {
            const auto &r = *it->second;
            j["state"] = state_name(r.state);
            j["inside_of"] = r.inside_obstacle_landmark >= 0 ? json(r.inside_obstacle_landmark) : json(nullptr);
            j["closest_approach_m"] = r.closest_approach_m >= 0.0f
                ? json(std::round(static_cast<double>(r.closest_approach_m) * 1000.0) / 1000.0) : json(nullptr);
            j["reason"] = reason_text(r.reason);
            j["tried"] = {{"travels", r.travels},
                          {"travel_s", std::round(static_cast<double>(r.travel_s) * 10.0) / 10.0},
                          {"looks", r.looks},
                          {"circuits", r.circuits}};
        } else {
            j["state"] = "unseen";
            j["inside_of"] = nullptr;
            j["closest_approach_m"] = nullptr;
            j["reason"] = seen_set.count(l.id) ? "recognised by vision but not in the explorer's report"
                                               : "never recognised";
        }
        lms.push_back(j);
    }
    json s;
    s["format"] = "explore-summary/1";
    s["world"] = w.name;
    s["world_file"] = w.file;
    s["seed"] = opt.seed;
    s["mode"] = opt.mode;
    s["search_target"] = opt.search_target >= 0 ? json(opt.search_target) : json(nullptr);
    s["outcome"] = outcome;
    s["landmarks"] = lms;
    s["path_length_m"] = std::round(sim.path_length_m() * 1000.0) / 1000.0;
    s["sim_time_s"] = std::round(sim.sim_time_s() * 1000.0) / 1000.0;
    s["wall_time_s"] = std::round(wall_s * 1000.0) / 1000.0;
    s["real_time_factor"] = wall_s > 0 ? std::round(sim.sim_time_s() / wall_s * 10.0) / 10.0 : 0.0;
    s["contacts"] = sim.contacts();
    s["lockstep_misses"] = misses;
    s["frames"] = frames;
    s["late_commands"] = in.stale_cmds;
    s["undecodable_messages"] = in.undecodable;
    s["explorer_state"] = in.have_status ? json(static_cast<int>(in.status.state)) : json(nullptr);
    s["travel"] = in.have_status ? travel_json(in.status) : json(nullptr);
    s["lcm_url"] = opt.lcm_url;
    s["realtime"] = opt.realtime;
    std::ofstream f(path + ".tmp");
    f << s.dump(2) << "\n";
    f.close();
    std::filesystem::rename(path + ".tmp", path);  // never a half-written summary
}

/// Landmarks the core reports as visited.
size_t visited_count(const Inbox &in)
{
    size_t n = 0;
    if (in.have_status) {
        for (int k = 0; k < in.status.landmark_count && k < explore::explorer_status_t::MAX_LANDMARKS; ++k) {
            n += in.status.landmarks[static_cast<size_t>(k)].state == explore::landmark_report_t::STATE_VISITED;
        }
    }
    return n;
}

void print_progress(const Simulator &sim, const World &world, const Inbox &in, double wall,
                    uint64_t misses, const char *end)
{
    std::fprintf(stderr, "\rhostsim: sim %7.1f s  %6.0fx real time  landmarks seen %zu/%zu visited %zu  "
                         "misses %llu   %s", sim.sim_time_s(), wall > 0 ? sim.sim_time_s() / wall : 0.0,
                 sim.seen_landmarks().size(), world.landmarks.size(), visited_count(in),
                 static_cast<unsigned long long>(misses), end);
}

std::string outcome_of(const Inbox &in, const RunOptions &opt)
{
    if (!in.have_status) return "complete";
    if (opt.mode == "search") {
        if (in.status.search_result == explore::explorer_status_t::SEARCH_FOUND) return "target_found";
        if (in.status.search_result == explore::explorer_status_t::SEARCH_ABSENT) return "target_absent";
    }
    return "complete";
}

}  // namespace

void request_stop() { g_stop = true; }

int run_simulation(const World &world, const RunOptions &opt)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(opt.out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "hostsim: cannot create %s: %s\n", opt.out_dir.c_str(), ec.message().c_str());
        return 1;
    }
    const std::string log_path = (fs::path(opt.out_dir) / "log.lcm").string();
    const std::string summary_path = (fs::path(opt.out_dir) / "summary.json").string();
    Recorder rec(log_path);
    if (!rec.good()) {
        std::fprintf(stderr, "hostsim: cannot write %s\n", log_path.c_str());
        return 1;
    }
    lcm::LCM lcm(opt.lcm_url);
    if (!lcm.good()) {
        std::fprintf(stderr, "hostsim: cannot join LCM at '%s' (udpm on loopback needs "
                             "'ip route add 224.0.0.0/4 dev lo')\n", opt.lcm_url.c_str());
        return 1;
    }
    Simulator sim(world, opt.seed);
    int64_t now_utime = 0;
    Inbox in;
    in.rec = &rec;
    in.now_utime = &now_utime;
    // Subscribed through the C API with plain trampolines (the C++ wrapper's member-function
    // subscriptions trip UBSan's vptr check on a type in an anonymous namespace).
    lcm_t *lc = lcm.getUnderlyingLCM();
    lcm_subscribe(lc, opt.cmd_channel.c_str(), &Inbox::cmd_cb, &in);
    lcm_subscribe(lc, opt.status_channel.c_str(), &Inbox::status_cb, &in);
    lcm_subscribe(lc, opt.telemetry_regex.c_str(), &Inbox::telemetry_cb, &in);

    const auto t0 = Clock::now();
    auto last_progress = t0;
    uint64_t misses = 0, frames = 0;
    std::string outcome;
    std::vector<uint8_t> buf;
    int exit_code = 0;

    auto publish = [&](const std::string &channel, const auto &msg) {
        buf.resize(static_cast<size_t>(msg.getEncodedSize()));
        msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
        rec.write(now_utime, channel, buf.data(), static_cast<int32_t>(buf.size()));
        lcm.publish(channel, buf.data(), static_cast<unsigned int>(buf.size()));
    };
    // Wait for the command of frame `seq` until `deadline`; true when it came.
    auto await_cmd = [&](int64_t seq, Clock::time_point deadline) {
        in.want_seq = seq;
        in.got_cmd = false;
        while (!in.got_cmd && !g_stop) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
            if (left <= 0) break;
            if (lcm.handleTimeout(static_cast<int>(std::min<long long>(left, 100))) < 0) break;
        }
        return in.got_cmd;
    };

    // Start-up: frame 1 again and again until the firmware answers (not counted as misses).
    {
        const auto give_up = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(opt.wait_firmware_s * 1000));
        bool up = false;
        const explore::sensor_frame_t f1 = sim.sense(1);
        const explore::truth_t t1 = sim.truth(1);
        publish(opt.truth_channel, t1);
        while (!up && !g_stop && Clock::now() < give_up) {
            if (frames == 0) {
                publish(opt.sensor_channel, f1);  // logged once; the resends are not
                frames = 1;
            } else {
                lcm.publish(opt.sensor_channel, &f1);
            }
            up = await_cmd(1, Clock::now() + std::chrono::milliseconds(200));
        }
        if (!up && !g_stop) {
            std::fprintf(stderr, "hostsim: no answer from the firmware on %s within %.1f s\n",
                         opt.cmd_channel.c_str(), opt.wait_firmware_s);
            write_summary(summary_path, world, opt, sim, in, "aborted", seconds_since(t0), 0, frames);
            return 1;
        }
    }

    for (int64_t k = 1;; ++k) {
        if (k > 1) {
            if (g_stop) { outcome = "aborted"; break; }
            if (sim.sim_time_s() >= opt.max_sim_time_s) { outcome = "time_limit"; break; }
            now_utime = sim.utime();
            publish(opt.truth_channel, sim.truth(k));
            publish(opt.sensor_channel, sim.sense(k));
            frames++;
            const auto deadline = opt.realtime
                ? t0 + std::chrono::microseconds(now_utime + static_cast<int64_t>(sim.period_s() * 1e6))
                : Clock::now() + std::chrono::milliseconds(opt.timeout_ms);
            if (!await_cmd(k, deadline)) {
                misses++;
            }
        }
        double v = 0.0, w = 0.0;
        if (in.got_cmd) {
            v = in.cmd.v_m_s;
            w = in.cmd.omega_rad_s;
        }
        if (opt.realtime) {  // free-running: hold the wall clock to simulated time
            const auto due = t0 + std::chrono::microseconds(sim.utime() + static_cast<int64_t>(sim.period_s() * 1e6));
            std::this_thread::sleep_until(due);
        }
        sim.step(v, w);
        if (in.got_cmd && in.cmd.state == explore::motion_cmd_t::STATE_DONE) {
            outcome = outcome_of(in, opt);
            break;
        }
        if (opt.progress && seconds_since(last_progress) >= 0.25) {
            last_progress = Clock::now();
            print_progress(sim, world, in, seconds_since(t0), misses, "");
        }
    }
    const double wall = seconds_since(t0);
    if (opt.progress) {
        print_progress(sim, world, in, wall, misses, "\n");
    }
    if (rec.errors() != 0) {
        std::fprintf(stderr, "hostsim: %llu log events could not be written\n",
                     static_cast<unsigned long long>(rec.errors()));
        exit_code = 1;
    }
    write_summary(summary_path, world, opt, sim, in, outcome, wall, misses, frames);
    return exit_code;
}

}  // namespace hostsim
