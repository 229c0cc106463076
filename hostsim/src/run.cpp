// run.cpp — the lockstep loop, the recorder and the summary (docs/DESIGN.md#lockstep-and-its-timeout,
// docs/DESIGN.md#the-run-summary).
//
// Lockstep: publish frame k, log truth k and frame k while the firmware steps, wait for the
// command that echoes k (timeout: the robot stops for this period and the miss is counted), then
// step the physics. Every message of the run goes into log.lcm with the simulated time as its
// timestamp, in the order the simulator handled it, so the same world and seed give the same
// log, bit for bit: the firmware publishes what a change of state made it say about frame k
// before the command for k, and its periodic telemetry of frame k after it, which one socket
// read in order then hands over before the command for k+1 (see lcm_bridge.c).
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
#include <vector>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "explore/control_t.hpp"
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
    /// Hand what is buffered to the system (a kill then loses nothing written before).
    void flush()
    {
        if (std::fflush(log_.getFilePtr()) != 0) {
            errors_++;
        }
    }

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
    // Where the commands came from. Frames are published with seq 1, 2, ...: one command for
    // each is the firmware's answer; a second one for a frame already answered, or one for a
    // frame never published, comes from somewhere else (a second publisher on the channel).
    int64_t published = 0;             ///< the highest seq published
    std::vector<uint8_t> answered;     ///< answered[seq]: a command for that frame has come
    std::vector<uint8_t> extra;        ///< extra[seq]: answers still due to copies the faults sent
    bool starting = true;              ///< frame 1 is being resent: its repeated answers are expected
    uint64_t duplicate_cmds = 0;
    uint64_t unexpected_cmds = 0;
    bool any_cmd = false;
    Clock::time_point last_cmd_time{};
    // What the answers said about the frames (motion_cmd_t.frame_status and reject_reason).
    uint64_t refused_bridge = 0;
    uint64_t refused_core = 0;
    uint64_t link_failed = 0;
    std::map<int, uint64_t> refused_by_reason;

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
        if (c.seq < 1 || c.seq > published) {
            unexpected_cmds++;  // for a frame never published: not the firmware's
            return;
        }
        const size_t at = static_cast<size_t>(c.seq);
        if (answered.size() <= at) {
            answered.resize(at + 1024, 0);
        }
        if (answered[at] != 0) {
            if (at < extra.size() && extra[at] > 0) {
                extra[at]--;  // the answer to a copy of the frame the faults sent
            } else if (!(starting && c.seq == 1)) {
                duplicate_cmds++;  // a second answer to one frame
            }
            return;
        }
        answered[at] = 1;
        any_cmd = true;
        last_cmd_time = Clock::now();
        last_cmd = c;
        switch (c.frame_status) {
        case explore::motion_cmd_t::FRAME_OK: break;
        case explore::motion_cmd_t::FRAME_REJECTED_BRIDGE:
            refused_bridge++;
            refused_by_reason[c.reject_reason]++;
            break;
        case explore::motion_cmd_t::FRAME_REJECTED_CORE: refused_core++; break;
        default: link_failed++; break;
        }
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
    case explore::landmark_report_t::REASON_STOPPED: return "still to visit when the operator stopped the run";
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

/// How a run ended, beyond its outcome.
struct RunEnd {
    std::string outcome;
    std::string aborted_reason;      ///< why an aborted run ended; "" otherwise
    std::string peer = "answering";  ///< the firmware at the end: answering, silent, died, never
    uint64_t unconfirmed_done = 0;   ///< DONE commands without the firmware's status saying so
    uint64_t control_unanswered = 0; ///< scripted control steps the firmware did not answer
    uint64_t control_steps = 0;      ///< scripted control steps sent (--control; those due before the end)
    uint64_t log_errors = 0;         ///< events of log.lcm that could not be written
};

/// The name of an explorer_status_t.REJECT_* code.
std::string reject_name(int code)
{
    switch (code) {
    case explore::explorer_status_t::REJECT_DECODE: return "decode";
    case explore::explorer_status_t::REJECT_NOT_FINITE: return "not_finite";
    case explore::explorer_status_t::REJECT_SEQ: return "seq";
    case explore::explorer_status_t::REJECT_UTIME: return "utime";
    case explore::explorer_status_t::REJECT_ODOMETRY: return "odometry";
    case explore::explorer_status_t::REJECT_RANGE_COUNT: return "range_count";
    case explore::explorer_status_t::REJECT_RANGE_MAX: return "range_max";
    case explore::explorer_status_t::REJECT_BEAM: return "beam";
    case explore::explorer_status_t::REJECT_OBS_COUNT: return "obs_count";
    case explore::explorer_status_t::REJECT_OBS_ID: return "obs_id";
    case explore::explorer_status_t::REJECT_OBS_RANGE: return "obs_range";
    case explore::explorer_status_t::REJECT_OBS_ANGLE: return "obs_angle";
    case explore::explorer_status_t::REJECT_TRAILING: return "trailing";
    default: return "code_" + std::to_string(code);
    }
}

/// A share of the frames that is more than noise: at least 5, and at least 1 %.
bool significant(uint64_t n, uint64_t frames)
{
    return n >= 5 && n * 100 >= frames;
}

/// The reasons this run could not do its job that its outcome alone does not say
/// (docs/DESIGN.md#the-run-summary): each {kind, detail}. Empty for a sound run.
nlohmann::json problems_of(const World &w, const Simulator &sim, const Inbox &in, const RunEnd &end,
                           uint64_t misses, uint64_t frames)
{
    using nlohmann::json;
    json p = json::array();
    auto add = [&](const char *kind, const std::string &detail) { p.push_back({{"kind", kind}, {"detail", detail}}); };
    if (!end.aborted_reason.empty() && end.peer != "answering") {
        add("firmware", end.aborted_reason);
    }
    const uint64_t refused = in.refused_bridge + in.refused_core + in.link_failed;
    if (significant(refused, frames)) {
        std::string why;
        for (const auto &[code, n] : in.refused_by_reason) {
            why += (why.empty() ? "" : ", ") + reject_name(code) + " " + std::to_string(n);
        }
        if (in.refused_core > 0) why += (why.empty() ? "" : ", ") + std::string("by the core ") + std::to_string(in.refused_core);
        if (in.link_failed > 0) why += (why.empty() ? "" : ", ") + std::string("link failed ") + std::to_string(in.link_failed);
        add("frames_refused", std::to_string(refused) + " of " + std::to_string(frames) + " frames refused (" + why + ")");
    }
    if (significant(misses, frames)) {
        add("lockstep_misses", std::to_string(misses) + " of " + std::to_string(frames) +
                                   " frames got no command in time (the robot stopped for each)");
    }
    if (in.have_status && in.status.pool_full > 0) {
        add("capacity", "a fixed pool of the core ran out " + std::to_string(in.status.pool_full) +
                            " times (pool_full): what it could not hold was not explored");
    }
    const uint64_t foreign = in.duplicate_cmds + in.unexpected_cmds + end.unconfirmed_done;
    if (foreign > 0) {
        add("second_publisher", "commands not from the firmware's answers: " + std::to_string(in.duplicate_cmds) +
                                    " second answers to a frame, " + std::to_string(in.unexpected_cmds) +
                                    " for frames never sent, " + std::to_string(end.unconfirmed_done) +
                                    " DONE without the firmware's status");
    }
    if (end.control_unanswered > 0) {
        add("control", std::to_string(end.control_unanswered) + " of " + std::to_string(end.control_steps) +
                           " scripted control steps were not answered by the firmware");
    } else if (in.have_status && in.status.control_accepted + in.status.control_refused <
                                     static_cast<int64_t>(end.control_steps)) {
        add("control", "the firmware answered " +
                           std::to_string(in.status.control_accepted + in.status.control_refused) + " of the " +
                           std::to_string(end.control_steps) + " scripted control steps");
    }
    if (in.have_status && in.status.control_foreign + in.status.control_malformed > 0) {
        add("control_refused", std::to_string(in.status.control_foreign) + " control commands from another source and " +
                                   std::to_string(in.status.control_malformed) + " malformed ones refused");
    }
    if (in.undecodable > 0) {
        add("undecodable", std::to_string(in.undecodable) + " messages on the command and status channels did not decode");
    }
    if (end.log_errors > 0) {
        add("log", std::to_string(end.log_errors) + " events of log.lcm could not be written (disk full?)");
    }
    if (end.outcome == "complete" && in.have_status) {
        // done by the explorer's word: every landmark vision recognised is in its report, and none
        // it knows is left merely seen
        std::set<int> reported;
        std::string undone;
        for (int k = 0; k < in.status.landmark_count && k < explore::explorer_status_t::MAX_LANDMARKS; ++k) {
            const auto &r = in.status.landmarks[static_cast<size_t>(k)];
            reported.insert(r.id);
            if (r.state == explore::landmark_report_t::STATE_SEEN || r.state == explore::landmark_report_t::STATE_UNSEEN) {
                undone += (undone.empty() ? "" : ", ") + std::to_string(r.id);
            }
        }
        if (!undone.empty()) {
            add("undone", "the explorer finished with landmarks it knows not visited and no reason given: " + undone);
        }
        std::string missing;
        for (int id : sim.seen_landmarks()) {
            if (reported.count(id) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
        }
        if (!missing.empty()) {
            add("unreported", "landmarks recognised by vision but not in the explorer's report: " + missing);
        }
    }
    (void)w;
    return p;
}

bool write_summary(const std::string &path, const World &w, const RunOptions &opt, const Simulator &sim,
                   const Inbox &in, const RunEnd &end, double wall_s, uint64_t misses, uint64_t frames,
                   const Faults *faults, nlohmann::json *problems_out)
{
    using nlohmann::json;
    const std::string &outcome = end.outcome;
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
    s["aborted_reason"] = end.aborted_reason.empty() ? json(nullptr) : json(end.aborted_reason);
    s["peer"] = end.peer;
    json by_reason = json::object();
    for (const auto &[code, n] : in.refused_by_reason) by_reason[reject_name(code)] = n;
    s["refused"] = {{"bridge", in.refused_bridge}, {"core", in.refused_core}, {"link", in.link_failed},
                    {"bridge_by_reason", by_reason}};
    {
        double l = 0.0, r = 0.0, wb = 0.0;
        if (sim.wheel_errors(&l, &r, &wb)) {  // the systematic odometry error this run drew
            s["odometry_systematic"] = {{"wheel_left_frac", l}, {"wheel_right_frac", r}, {"wheelbase_frac", wb}};
        }
    }
    s["pool_full"] = in.have_status ? json(in.status.pool_full) : json(nullptr);
    if (in.have_status) {
        static const char *const home_names[] = {"none", "going", "arrived", "failed"};
        const int hs = static_cast<unsigned char>(in.status.home_state);
        const auto &start = w.robot.start;
        const auto &p = sim.pose();
        s["control"] = {{"scripted", opt.control.size()}, {"sent", end.control_steps}, {"accepted", in.status.control_accepted},
                        {"refused", in.status.control_refused}, {"malformed", in.status.control_malformed},
                        {"foreign", in.status.control_foreign}, {"paused", in.status.paused != 0},
                        {"estop", in.status.estop != 0}, {"stopped", in.status.stopped != 0}};
        s["home"] = {{"state", hs >= 0 && hs <= 3 ? home_names[hs] : "unknown"},
                     {"landmark", in.status.home_id},
                     {"dist_m", in.status.home_dist_m < 0 ? json(nullptr) : json(std::round(in.status.home_dist_m * 1000.0) / 1000.0)},
                     {"bound_m", in.status.home_dist_m < 0 ? json(nullptr) : json(std::round(in.status.home_bound_m * 1000.0) / 1000.0)},
                     {"true_dist_m", std::round(std::hypot(p.x_m - start.x, p.y_m - start.y) * 1000.0) / 1000.0}};
    }
    // the core's frame rule (frame.h), from the last status
    s["frame_rule"] = in.have_status
        ? json({{"repeated", in.status.frames_repeated}, {"out_of_sequence", in.status.frames_out_of_sequence},
                {"time_backwards", in.status.frames_time_backwards}, {"seq_gaps", in.status.seq_gaps},
                {"frames_missed", in.status.frames_missed}, {"seq_resyncs", in.status.seq_resyncs},
                {"obs_repeated", in.status.obs_repeated}})
        : json(nullptr);
    s["command_sources"] = {{"second_answers", in.duplicate_cmds}, {"unsent_frames", in.unexpected_cmds},
                            {"unconfirmed_done", end.unconfirmed_done}};
    const json problems = problems_of(w, sim, in, end, misses, frames);
    s["problems"] = problems;
    if (problems_out != nullptr) *problems_out = problems;
    if (faults != nullptr && faults->spec().any()) {
        const FaultSpec &f = faults->spec();
        const FaultCounts &n = faults->counts();
        s["faults"] = {
            {"spec", {{"frame_drop", f.frame_drop}, {"frame_duplicate", f.frame_duplicate}, {"frame_delay", f.frame_delay},
                      {"frame_delay_ms", f.frame_delay_ms}, {"frame_reorder", f.frame_reorder},
                      {"sonar_dropout", f.sonar_dropout}, {"sonar_garbage", f.sonar_garbage},
                      {"sonar_stuck", f.sonar_stuck}, {"vision_miss", f.vision_miss},
                      {"vision_misrecognition", f.vision_misrecognition}, {"odom_bias_scale", f.odom_bias_scale},
                      {"odom_bias_deg_per_m", f.odom_bias_deg_per_m}, {"odom_slip", f.odom_slip},
                      {"odom_slip_frac", f.odom_slip_frac}, {"kidnap_at_s", f.kidnap_at_s}}},
            {"injected", {{"frames_dropped", n.frames_dropped}, {"frames_duplicated", n.frames_duplicated},
                          {"frames_delayed", n.frames_delayed}, {"frames_reordered", n.frames_reordered},
                          {"beams_dropped", n.beams_dropped}, {"beams_garbage", n.beams_garbage},
                          {"beams_stuck", n.beams_stuck}, {"sightings_missed", n.sightings_missed},
                          {"sightings_misrecognised", n.sightings_misrecognised},
                          {"frames_slipped", n.frames_slipped}, {"kidnaps", n.kidnaps}}}};
        // what the core made of it: its relational map's inconsistencies, from the last status
        s["faults"]["inconsistencies"] = in.have_status ? json(in.status.inconsistencies) : json(nullptr);
    }
    {
        std::ofstream f(path + ".tmp");
        f << s.dump(2) << "\n";
        f.close();
        if (!f) {
            std::fprintf(stderr, "hostsim: cannot write %s.tmp (disk full?)\n", path.c_str());
            return false;
        }
    }
    std::error_code ec;
    std::filesystem::rename(path + ".tmp", path, ec);  // never a half-written summary
    if (ec) {
        std::fprintf(stderr, "hostsim: cannot write %s: %s\n", path.c_str(), ec.message().c_str());
        return false;
    }
    return true;
}

/// The firmware process `pid` has ended (gone, or a zombie its parent has not reaped yet).
bool process_gone(long pid)
{
    if (pid <= 0) return false;
    std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
    if (!f) return true;
    std::string line;
    std::getline(f, line);
    const size_t r = line.rfind(')');  // the state follows the command name in parentheses
    if (r == std::string::npos || r + 2 >= line.size()) return false;
    const char state = line[r + 2];
    return state == 'Z' || state == 'X';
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

/// The scripted control's command words and their control_t codes (the one table of them).
const std::map<std::string, int8_t> &control_commands()
{
    using C = explore::control_t;
    static const std::map<std::string, int8_t> cmds = {
        {"explore", int8_t{C::CMD_EXPLORE}}, {"search", int8_t{C::CMD_SEARCH}}, {"pause", int8_t{C::CMD_PAUSE}},
        {"resume", int8_t{C::CMD_RESUME}}, {"stop", int8_t{C::CMD_STOP}}, {"return_home", int8_t{C::CMD_RETURN_HOME}},
        {"estop", int8_t{C::CMD_ESTOP}}, {"reset", int8_t{C::CMD_RESET}}};
    return cmds;
}

const char *control_name(int cmd)
{
    for (const auto &[word, code] : control_commands()) {
        if (code == cmd) return word.c_str();
    }
    return "?";
}

std::string outcome_of(const Inbox &in, const RunOptions &opt)
{
    if (!in.have_status) return "complete";
    if (in.status.stopped) return "stopped";  // an operator's stop: what is left says so
    if (in.status.home_state == explore::explorer_status_t::HOME_ARRIVED) return "returned_home";
    if (in.status.home_state == explore::explorer_status_t::HOME_FAILED) return "home_failed";
    if (opt.mode == "search") {
        if (in.status.search_result == explore::explorer_status_t::SEARCH_FOUND) return "target_found";
        if (in.status.search_result == explore::explorer_status_t::SEARCH_ABSENT) return "target_absent";
    }
    return "complete";
}

}  // namespace

void request_stop() { g_stop = true; }

bool parse_control_script(const std::string &text, std::vector<ControlStep> *out, std::string *error)
{
    const std::map<std::string, int8_t> &cmds = control_commands();
    out->clear();
    std::stringstream all(text);
    std::string step;
    int n = 0;
    while (std::getline(all, step, ';')) {
        ++n;
        std::stringstream words(step);
        std::string t, name, extra;
        if (!(words >> t)) continue;  // an empty step (a trailing ';')
        auto fail = [&](const std::string &why) {
            *error = "control step " + std::to_string(n) + " ('" + step + "'): " + why;
            return false;
        };
        if (t.rfind("t=", 0) != 0) return fail("must start with t=SECONDS");
        char *end = nullptr;
        const double s = std::strtod(t.c_str() + 2, &end);
        if (end == t.c_str() + 2 || *end != '\0' || !std::isfinite(s) || s < 0.0 || s > 1e7)
            return fail("the time must be seconds in 0..1e7");
        if (!(words >> name)) return fail("no command after the time");
        auto it = cmds.find(name);
        if (it == cmds.end())
            return fail("unknown command (explore, search ID, pause, resume, stop, return_home, estop, reset)");
        ControlStep c;
        c.utime = static_cast<int64_t>(std::llround(s * 1e6));
        c.cmd = it->second;
        if (c.cmd == explore::control_t::CMD_SEARCH) {
            long long id = 0;
            if (!(words >> id) || id < 1 || id > 65535) return fail("search needs a landmark id in 1..65535");
            c.arg = static_cast<int32_t>(id);
        }
        if (words >> extra) return fail("unexpected '" + extra + "'");
        if (!out->empty() && c.utime < out->back().utime) return fail("earlier than the step before");
        out->push_back(c);
    }
    return true;
}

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
    if (fs::exists(log_path, ec) || fs::exists(summary_path, ec)) {
        std::fprintf(stderr, "hostsim: %s holds a run already (log.lcm or summary.json): give another --out; "
                             "nothing was changed\n", opt.out_dir.c_str());
        return 2;
    }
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
    FaultSpec fault_spec = world.faults;  // the world's block, then --fault over it
    for (const std::string &text : opt.faults) {
        parse_fault(text, fault_spec);      // checked when the option was read
    }
    Faults faults(fault_spec, opt.seed);
    if (fault_spec.any()) {
        sim.inject(&faults);
    }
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
    RunEnd end;
    size_t next_control = 0;
    explore::sensor_frame_t last_frame{};
    std::vector<uint8_t> buf;
    int exit_code = 0;
    auto last_flush = t0;

    auto encode = [](std::vector<uint8_t> &into, const auto &msg) {
        into.resize(static_cast<size_t>(msg.getEncodedSize()));
        msg.encode(into.data(), 0, static_cast<int>(into.size()));
    };
    auto publish = [&](const std::string &channel, const auto &msg) {
        encode(buf, msg);
        rec.write(now_utime, channel, buf.data(), static_cast<int32_t>(buf.size()));
        if (channel != opt.truth_channel || opt.publish_truth) {
            lcm.publish(channel, buf.data(), static_cast<unsigned int>(buf.size()));
        }
    };
    // A frame of the lockstep: out on the bus first, and only then its truth and itself into
    // the log (in that order, as publish() would have written them), so that the truth and the
    // log cost nothing on the loop's critical path: they are done while the firmware steps.
    std::vector<uint8_t> frame_buf;
    auto publish_frame = [&](const explore::sensor_frame_t &frame, int64_t k) {
        encode(frame_buf, frame);
        lcm.publish(opt.sensor_channel, frame_buf.data(), static_cast<unsigned int>(frame_buf.size()));
        publish(opt.truth_channel, sim.truth(k));
        rec.write(now_utime, opt.sensor_channel, frame_buf.data(), static_cast<int32_t>(frame_buf.size()));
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
        in.published = 1;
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
            end.outcome = "aborted";
            end.peer = "never";
            end.aborted_reason = "the firmware never answered frame 1";
            write_summary(summary_path, world, opt, sim, in, end, seconds_since(t0), 0, frames, &faults, nullptr);
            return 1;
        }
        in.starting = false;
    }

    for (int64_t k = 1;; ++k) {
        if (k > 1) {
            if (g_stop) { end.outcome = "aborted"; end.aborted_reason = "stopped by a signal"; break; }
            if (sim.sim_time_s() >= opt.max_sim_time_s) { end.outcome = "time_limit"; break; }
            now_utime = sim.utime();
            // scripted control due by now: published before this frame, each answer awaited so
            // that the firmware has taken it before the frame (deterministic)
            while (next_control < opt.control.size() && opt.control[next_control].utime <= now_utime) {
                explore::control_t c;
                c.utime = now_utime;
                c.seq = static_cast<int64_t>(next_control + 1);
                c.source = opt.control_source;
                c.cmd = opt.control[next_control].cmd;
                c.arg = opt.control[next_control].arg;
                publish(opt.control_channel, c);
                ++next_control;
                end.control_steps++;
                const auto deadline = Clock::now() + std::chrono::milliseconds(opt.timeout_ms);
                while (!g_stop && !(in.have_status && in.status.control_seq >= c.seq) && Clock::now() < deadline) {
                    if (lcm.handleTimeout(20) < 0) break;
                }
                if (!(in.have_status && in.status.control_seq >= c.seq)) {
                    std::fprintf(stderr, "hostsim: control step %lld (%s at %.1f s) not answered by the firmware\n",
                                 static_cast<long long>(c.seq), control_name(c.cmd), static_cast<double>(now_utime) / 1e6);
                    end.control_unanswered++;
                }
            }
            in.published = k;
            const explore::sensor_frame_t frame = sim.sense(k);
            const FaultSpec &fs = faults.spec();
            bool sent = true;
            if (faults.happens(fs.frame_drop)) {
                sent = false;  // lost on the bus: no command comes, the robot stops for the period
                faults.counts().frames_dropped++;
                publish(opt.truth_channel, sim.truth(k));
            } else {
                if (faults.happens(fs.frame_delay)) {
                    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(fs.frame_delay_ms * 1000.0)));
                    faults.counts().frames_delayed++;
                }
                publish_frame(frame, k);
                frames++;
                auto expect_extra = [&](int64_t seq) {
                    const size_t at = static_cast<size_t>(seq);
                    if (in.extra.size() <= at) in.extra.resize(at + 1024, 0);
                    in.extra[at]++;
                };
                if (faults.happens(fs.frame_duplicate)) {
                    publish(opt.sensor_channel, frame);
                    expect_extra(k);
                    faults.counts().frames_duplicated++;
                }
                if (k > 2 && faults.happens(fs.frame_reorder)) {
                    publish(opt.sensor_channel, last_frame);  // an old frame, late
                    expect_extra(k - 1);
                    faults.counts().frames_reordered++;
                }
            }
            last_frame = frame;
            in.got_cmd = false;
            const auto deadline = opt.realtime
                ? t0 + std::chrono::microseconds(now_utime + static_cast<int64_t>(sim.period_s() * 1e6))
                : Clock::now() + std::chrono::milliseconds(opt.timeout_ms);
            if (sent && !await_cmd(k, deadline)) {
                misses++;
                // the peer: dead, or silent for longer than the limit, ends the run (the robot stopped)
                if (process_gone(opt.peer_pid)) {
                    end.outcome = "aborted";
                    end.peer = "died";
                    end.aborted_reason = "the firmware (process " + std::to_string(opt.peer_pid) +
                                         ") died; the robot was stopped at frame " + std::to_string(k);
                    break;
                }
                const double silent = std::chrono::duration<double>(Clock::now() - in.last_cmd_time).count();
                if (opt.peer_timeout_s > 0 && silent > opt.peer_timeout_s) {
                    char text[160];
                    std::snprintf(text, sizeof text, "the firmware stopped answering: no command for %.1f s "
                                  "(limit %.1f s); the robot was stopped at frame %lld", silent,
                                  opt.peer_timeout_s, static_cast<long long>(k));
                    end.outcome = "aborted";
                    end.peer = "silent";
                    end.aborted_reason = text;
                    break;
                }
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
            // the firmware publishes its status before the command of a step that changed its
            // state: a DONE it did not also report is not its own
            if (in.have_status && in.status.seq == in.cmd.seq &&
                in.status.state == explore::motion_cmd_t::STATE_DONE) {
                end.outcome = outcome_of(in, opt);
                break;
            }
            end.unconfirmed_done++;
        }
        if (seconds_since(last_flush) >= 0.05) {  // a kill loses at most the last 50 ms of the log
            last_flush = Clock::now();
            rec.flush();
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
    rec.flush();
    end.log_errors = rec.errors();
    if (rec.errors() != 0) {
        std::fprintf(stderr, "hostsim: %llu log events could not be written\n",
                     static_cast<unsigned long long>(rec.errors()));
        exit_code = 1;
    }
    if (!end.aborted_reason.empty() && end.peer != "answering") {
        std::fprintf(stderr, "hostsim: %s\n", end.aborted_reason.c_str());
        exit_code = 1;
    }
    nlohmann::json problems;
    if (!write_summary(summary_path, world, opt, sim, in, end, wall, misses, frames, &faults, &problems)) {
        return 1;
    }
    if (!problems.empty()) {
        for (const auto &pr : problems) {
            std::fprintf(stderr, "hostsim: problem: %s: %s\n", pr["kind"].get<std::string>().c_str(),
                         pr["detail"].get<std::string>().c_str());
        }
        if (exit_code == 0) exit_code = EXIT_PROBLEMS;
    }
    return exit_code;
}

}  // namespace hostsim
