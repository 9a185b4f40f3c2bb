// From an analysis to the four numbers of the estimator noise model.
#include <cmath>
#include <limits>
#include <sstream>

#include "imuwb/calib/calib.hpp"

namespace imuwb::calib {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_sensor(const pipeline::ChannelAnalysis& c, const char* prefix) {
    return c.name.rfind(prefix, 0) == 0 && c.noise && c.noise->status == Status::Ok;
}

// Largest over the axes of `prefix` (gyro_, accel_); an upper bound when no axis resolves it.
bool pick(const pipeline::AnalysisReport& r, const char* prefix, noise::Term t, SensorValue& out,
          std::string& error) {
    bool any = false, any_resolved = false;
    double best = -1, best_ub = -1;
    std::string ch, ch_ub, method, unit, reasons;
    for (const auto& c : r.channels) {
        if (!is_sensor(c, prefix)) continue;
        any = true;
        const TermValue v = best_estimate(*c.noise, t);
        unit = v.unit;
        if (v.resolved) {
            any_resolved = true;
            if (v.value > best) {
                best = v.value;
                ch = c.name;
                method = v.method;
            }
        } else {
            if (std::isfinite(v.upper_bound) && v.upper_bound > best_ub) {
                best_ub = v.upper_bound;
                ch_ub = c.name;
            }
            reasons += (reasons.empty() ? "" : "; ") + c.name + ": " + v.reason;
        }
    }
    const std::string what = std::string(prefix) + "* " + noise::symbol(t);
    if (!any) {
        error = "no " + std::string(prefix) + "x/y/z channel with noise parameters in the analysis";
        return false;
    }
    out.unit = unit;
    if (any_resolved) {
        out = {best, unit, ch, method, false};
        return true;
    }
    if (best_ub > 0) {
        out = {best_ub, unit, ch_ub, "upper bound", true};
        return true;
    }
    error = what + " is resolved on no axis and has no upper bound (" + reasons + ")";
    return false;
}

}  // namespace

TermValue best_estimate(const noise::NoiseParams& p, noise::Term t) {
    const auto& f = p.fit[t];
    const auto& s = p.slope[t];
    TermValue v;
    v.unit = f.unit.empty() ? s.unit : f.unit;
    if (f.resolved) {
        v = {true, f.value, f.uncertainty, kNaN, "fit", v.unit, ""};
    } else if (s.resolved) {
        v = {true, s.value, s.uncertainty, kNaN, "slope", v.unit, ""};
    } else {
        v.resolved = false;
        v.value = v.uncertainty = kNaN;
        const double a = f.upper_bound, b = s.upper_bound;
        v.upper_bound = std::isfinite(a) && std::isfinite(b) ? std::min(a, b)
                        : std::isfinite(a)                   ? a
                                                             : b;
        v.reason = !f.reason.empty() ? f.reason : s.reason;
    }
    return v;
}

ModelResult noise_model(const pipeline::AnalysisReport& report, const ModelOptions& options,
                        const std::string& session_topic) {
    ModelResult r;
    auto& m = r.model;
    if (!(options.inflation > 0) || !std::isfinite(options.inflation)) {
        r.status = Status::Error;
        r.message = "the inflation factor must be a positive number";
        return r;
    }
    if (report.status != Status::Ok) {
        r.status = Status::Error;
        r.message = "the analysis failed: " + report.message;
        return r;
    }
    using noise::Term;
    std::string err;
    if (!pick(report, "gyro_", Term::RandomWalk, m.gyro_noise_density, err) ||
        !pick(report, "gyro_", Term::RateRandomWalk, m.gyro_random_walk, err) ||
        !pick(report, "accel_", Term::RandomWalk, m.accel_noise_density, err) ||
        !pick(report, "accel_", Term::RateRandomWalk, m.accel_random_walk, err)) {
        r.status = Status::Error;
        r.message = err;
        return r;
    }
    m.inflation = options.inflation;
    m.update_rate_hz = report.rate_hz;
    m.rostopic = !options.rostopic.empty() ? options.rostopic
                 : !session_topic.empty()  ? session_topic
                                           : "/imu0";
    if (m.rostopic.front() != '/') m.rostopic.insert(m.rostopic.begin(), '/');
    m.source = report.source;
    if (report.stationary && report.stationary->accel_defined)
        m.gravity = report.stationary->gravity;
    for (const SensorValue* v : {&m.gyro_noise_density, &m.gyro_random_walk, &m.accel_noise_density,
                                 &m.accel_random_walk}) {
        if (v->is_upper_bound)
            m.notes.push_back(v->channel.substr(0, v->channel.find('_')) +
                              " random walk is not resolved by this record: its upper bound (" +
                              v->channel + ") is used");
    }
    return r;
}

}  // namespace imuwb::calib
