// faults.cpp — parsing the --fault options and the faults' generator (faults.hpp).
#include "faults.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>

namespace hostsim {

namespace {

/// One fault setting: where it goes and its range.
struct Setting {
    double lo;
    double hi;
    std::function<void(FaultSpec &, double)> set;
    bool integer = false;
};

const std::map<std::string, Setting> &settings()
{
    static const std::map<std::string, Setting> s = {
        {"frame_drop", {0, 1, [](FaultSpec &f, double v) { f.frame_drop = v; }}},
        {"frame_duplicate", {0, 1, [](FaultSpec &f, double v) { f.frame_duplicate = v; }}},
        {"frame_delay", {0, 1, [](FaultSpec &f, double v) { f.frame_delay = v; }}},
        {"frame_delay_ms", {0, 10000, [](FaultSpec &f, double v) { f.frame_delay_ms = v; }}},
        {"frame_reorder", {0, 1, [](FaultSpec &f, double v) { f.frame_reorder = v; }}},
        {"sonar_dropout", {0, 1, [](FaultSpec &f, double v) { f.sonar_dropout = v; }}},
        {"sonar_garbage", {0, 1, [](FaultSpec &f, double v) { f.sonar_garbage = v; }}},
        {"sonar_stuck", {0, 64, [](FaultSpec &f, double v) { f.sonar_stuck = static_cast<int>(v); }, true}},
        {"vision_miss", {0, 1, [](FaultSpec &f, double v) { f.vision_miss = v; }}},
        {"vision_misrecognition", {0, 1, [](FaultSpec &f, double v) { f.vision_misrecognition = v; }}},
        {"odom_bias_scale", {-0.5, 0.5, [](FaultSpec &f, double v) { f.odom_bias_scale = v; }}},
        {"odom_bias_deg_per_m", {-45, 45, [](FaultSpec &f, double v) { f.odom_bias_deg_per_m = v; }}},
        {"odom_slip", {0, 1, [](FaultSpec &f, double v) { f.odom_slip = v; }}},
        {"odom_slip_frac", {0, 1, [](FaultSpec &f, double v) { f.odom_slip_frac = v; }}},
        {"kidnap_at_s", {0, 1e7, [](FaultSpec &f, double v) { f.kidnap_at_s = v; }}},
    };
    return s;
}

}  // namespace

bool FaultSpec::any() const
{
    return frame_drop > 0 || frame_duplicate > 0 || frame_delay > 0 || frame_reorder > 0 || sonar_dropout > 0 ||
           sonar_garbage > 0 || sonar_stuck > 0 || vision_miss > 0 || vision_misrecognition > 0 ||
           odom_bias_scale != 0 || odom_bias_deg_per_m != 0 || odom_slip > 0 || kidnap_at_s >= 0;
}

bool fault_known(const std::string &name) { return settings().count(name) != 0; }

std::string fault_names()
{
    std::string names;
    for (const auto &[name, s] : settings()) names += (names.empty() ? "" : ", ") + name;
    return names;
}

std::string set_fault(const std::string &name, double v, FaultSpec &spec)
{
    const auto it = settings().find(name);
    if (it == settings().end()) {
        return "unknown fault '" + name + "' (names: " + fault_names() + ")";
    }
    const Setting &s = it->second;
    if (!std::isfinite(v) || v < s.lo || v > s.hi || (s.integer && v != std::floor(v))) {
        char text[128];
        std::snprintf(text, sizeof text, "%s: %g is not %s %g..%g", name.c_str(), v,
                      s.integer ? "a whole number in" : "in", s.lo, s.hi);
        return text;
    }
    s.set(spec, v);
    return "";
}

std::string parse_fault(const std::string &text, FaultSpec &spec)
{
    const size_t eq = text.find('=');
    if (eq == std::string::npos) {
        return "--fault wants NAME=VALUE, not '" + text + "' (names: " + fault_names() + ")";
    }
    const std::string name = text.substr(0, eq);
    const std::string value = text.substr(eq + 1);
    if (settings().find(name) == settings().end()) {
        return "--fault: unknown fault '" + name + "' (names: " + fault_names() + ")";
    }
    errno = 0;
    char *end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(v)) {
        return "--fault " + name + ": '" + value + "' is not a number";
    }
    const std::string why = set_fault(name, v, spec);
    return why.empty() ? why : "--fault " + why;
}

Faults::Faults(const FaultSpec &spec, uint64_t seed) : spec_(spec), rng_(seed ^ 0xFA017FA017FA017Full) {}

bool Faults::happens(double p)
{
    if (!(p > 0.0)) {
        return false;
    }
    return rng_.unit() < p;
}

}  // namespace hostsim
