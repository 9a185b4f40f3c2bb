#include "imuwb/noise/noise_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "imuwb/analysis/uncertainty.hpp"
#include "noise/detail.hpp"

namespace imuwb::noise {

const char* to_string(SensorQuantity q) noexcept {
    switch (q) {
        case SensorQuantity::AngularRate:
            return "angular_rate";
        case SensorQuantity::SpecificForce:
            return "specific_force";
        case SensorQuantity::MagneticField:
            return "magnetic_field";
    }
    return "?";
}

const char* to_string(Term t) noexcept {
    switch (t) {
        case Term::Quantization:
            return "quantization";
        case Term::RandomWalk:
            return "random_walk";
        case Term::BiasInstability:
            return "bias_instability";
        case Term::RateRandomWalk:
            return "rate_random_walk";
        case Term::RateRamp:
            return "rate_ramp";
    }
    return "?";
}

const char* symbol(Term t) noexcept {
    static constexpr const char* s[] = {"Q", "N", "B", "K", "R"};
    return s[static_cast<std::size_t>(t)];
}

double ideal_slope(Term t) noexcept {
    static constexpr double s[] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    return s[static_cast<std::size_t>(t)];
}

std::string si_unit(Term t, SensorQuantity q) {
    // The rate unit, then multiplied by s (Q), sqrt(s) (N), 1 (B), 1/sqrt(s) (K), 1/s (R).
    const char* rate = q == SensorQuantity::AngularRate     ? "rad/s"
                       : q == SensorQuantity::SpecificForce ? "m/s^2"
                                                            : "T";
    const std::string r = rate;
    switch (t) {
        case Term::Quantization:
            return q == SensorQuantity::AngularRate     ? "rad"
                   : q == SensorQuantity::SpecificForce ? "m/s"
                                                        : "T*s";
        case Term::RandomWalk:
            return r + "/sqrt(Hz)";
        case Term::BiasInstability:
            return r;
        case Term::RateRandomWalk:
            return q == SensorQuantity::AngularRate     ? "rad/s^2/sqrt(Hz)"
                   : q == SensorQuantity::SpecificForce ? "m/s^3/sqrt(Hz)"
                                                        : "T/s/sqrt(Hz)";
        case Term::RateRamp:
            return q == SensorQuantity::AngularRate     ? "rad/s^2"
                   : q == SensorQuantity::SpecificForce ? "m/s^3"
                                                        : "T/s";
    }
    return r;
}

double term_basis(Term t, double tau) noexcept {
    switch (t) {
        case Term::Quantization:
            return 3.0 / (tau * tau);
        case Term::RandomWalk:
            return 1.0 / tau;
        case Term::BiasInstability:
            return 2.0 * std::numbers::ln2 / std::numbers::pi;
        case Term::RateRandomWalk:
            return tau / 3.0;
        case Term::RateRamp:
            return tau * tau / 2.0;
    }
    return 0.0;
}

double model_avar(const std::array<double, kTermCount>& params, double tau) noexcept {
    double s = 0.0;
    for (std::size_t i = 0; i < kTermCount; ++i)
        s += params[i] * params[i] * term_basis(static_cast<Term>(i), tau);
    return s;
}

std::string describe(const PeriodicTerm& p) {
    if (!p.found) return "no sinusoid: " + p.reason;
    using detail::fmt;
    std::string s = "sinusoid " + fmt(p.frequency_hz) + " Hz (period " + fmt(1.0 / p.frequency_hz) +
                    " s), amplitude " + fmt(p.amplitude);
    if (std::isfinite(p.amplitude_uncertainty)) s += " +- " + fmt(p.amplitude_uncertainty, 2);
    s += " " + p.unit + ", bump top at tau " + fmt(p.tau_peak) + " s (kept out of the noise terms)";
    const auto& sp = p.spectrum;
    if (sp.checked && sp.found)
        s += "; the rate's spectrum shows it too: a peak at " + fmt(sp.frequency_hz) +
             " Hz, amplitude " + fmt(sp.amplitude) + " " + p.unit + ", " + fmt(sp.ratio, 2) +
             "x the background";
    else if (sp.checked)
        s += "; the rate's spectrum has no peak near it (the highest is " + fmt(sp.ratio, 2) +
             "x the background, " + fmt(sp.threshold, 2) +
             "x needed): a bump the spectrum does not confirm";
    return s;
}

std::string lower_asymptote_rule(double tau0) {
    return "every term is a lower asymptote: its line stays under the curve's 99.9 % upper "
           "bound from tau = " +
           detail::fmt(detail::kBoundMinFactor * tau0) +
           " s (10 samples) on; below that the sensor's own low-pass filter may pull the curve "
           "under the white-noise line";
}

double periodic_dev(double frequency_hz, double tau) noexcept {
    const double x = std::numbers::pi * frequency_hz * tau;
    if (!(x > 0)) return 0.0;
    const double s = std::sin(x);
    return s * s / x;
}

namespace detail {

std::vector<Pt> usable_points(const analysis::AllanResult& allan) {
    std::vector<Pt> pts;
    // Phase points: N + 1 for rate input (allan.hpp); fall back to n + 2m when samples is unset.
    for (const auto& p : allan.points) {
        if (!(p.tau > 0.0) || !(p.dev > 0.0) || !std::isfinite(p.tau) || !std::isfinite(p.dev))
            continue;
        Pt q;
        q.tau = p.tau;
        q.dev = p.dev;
        q.n = p.n;
        q.edf = p.edf;
        // NIST SP 1065 Table 5, OADEV, white FM:
        //   edf = [3(N-1)/(2m) - 2(N-2)/N] * 4m^2 / (4m^2 + 5), N phase points.
        const double mf = static_cast<double>(std::max<std::int64_t>(p.m, 1));
        const double Nph = allan.samples > 0 ? static_cast<double>(allan.samples) + 1.0
                                             : static_cast<double>(p.n) + 2.0 * mf;
        const double white_fm =
            std::max(1.0, (3.0 * (Nph - 1.0) / (2.0 * mf) - 2.0 * (Nph - 2.0) / Nph) * 4.0 * mf *
                              mf / (4.0 * mf * mf + 5.0));
        if (!(q.edf > 0.0) || !std::isfinite(q.edf)) {
            q.edf = white_fm;
            q.edf_fallback = true;
        }
        // A rate record's point gets no more edf than white rate noise would give it (the most
        // of any FM noise): a PM type identified on a bump or a sinusoid gave 500 times that.
        q.edf = std::min(q.edf, white_fm);
        // The upper end of the interval; without one, a 2-sigma chi-square approximation.
        q.hi = p.hi > p.dev ? p.hi : p.dev * (1.0 + 2.0 / std::sqrt(2.0 * q.edf));
        q.m = p.m > 0 ? static_cast<double>(p.m)
                      : (allan.tau0 > 0 ? std::round(p.tau / allan.tau0) : 0.0);
        const double q001 = analysis::chi2_quantile(1.0 - kBoundConfidence, q.edf);
        q.bound = q001 > 0 && std::isfinite(q001) ? p.dev * std::sqrt(q.edf / q001) : q.hi;
        q.bound = std::max(q.bound, q.hi);
        pts.push_back(q);
    }
    std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.tau < b.tau; });
    return pts;
}

namespace {
// Points held against a term: m >= kBoundMinFactor, or every point when none is.
bool any_checked(const std::vector<Pt>& pts) {
    return std::any_of(pts.begin(), pts.end(), [](const Pt& q) { return q.m >= kBoundMinFactor; });
}
}  // namespace

double curve_upper_bound(const std::vector<Pt>& pts, Term t) {
    const bool any = any_checked(pts);
    double best = kNaN;
    for (const auto& p : pts) {
        if (any && p.m < kBoundMinFactor) continue;
        const double b = p.bound / std::sqrt(term_basis(t, p.tau));
        if (std::isnan(best) || b < best) best = b;
    }
    return best;
}

BoundCheck bound_check(const std::vector<Pt>& pts, Term t, double value) {
    const bool any = any_checked(pts);
    BoundCheck worst{-1.0, kNaN};
    for (const auto& p : pts) {
        if (any && p.m < kBoundMinFactor) continue;
        const double ratio = value * std::sqrt(term_basis(t, p.tau)) / p.bound;
        if (ratio > worst.ratio) worst = {ratio, p.tau};
    }
    return worst;
}

std::string bound_note() {
    return "every reported term is a lower asymptote: its sigma(tau) line stays under the "
           "curve's one-sided 99.9 % upper confidence bound at every tau with m >= 10 (below "
           "m = 10 the sensor's own low-pass filter may pull the curve under the white-noise "
           "line, so those points are not held against a term)";
}

TermEstimate unresolved(Term t, SensorQuantity q, std::string reason, double upper_bound) {
    TermEstimate e;
    e.term = t;
    e.resolved = false;
    e.reason = std::move(reason);
    e.value = kNaN;
    e.uncertainty = kNaN;
    e.upper_bound = upper_bound;
    e.unit = si_unit(t, q);
    e.tau_lo = kNaN;
    e.tau_hi = kNaN;
    e.evidence = kNaN;
    return e;
}

std::string fmt(double v, int digits) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

}  // namespace detail

NoiseParams estimate_noise(const analysis::AllanResult& allan, SensorQuantity quantity,
                           const NoiseOptions& options) {
    NoiseParams r;
    r.quantity = quantity;
    r.tau0 = allan.tau0;
    r.samples = allan.samples;
    r.slope.method = "slope";
    r.fit.method = "fit";
    if (allan.status != Status::Ok) {
        r.status = allan.status;
        r.message = "Allan computation did not succeed: " +
                    (allan.message.empty() ? std::string(to_string(allan.status)) : allan.message);
        return r;
    }
    const auto pts = detail::usable_points(allan);
    if (pts.size() < 3) {
        r.status = Status::Error;
        r.message = "too few usable Allan points (" + std::to_string(pts.size()) +
                    ", need at least 3 with tau > 0 and dev > 0)";
        return r;
    }
    if (allan.estimator != analysis::Estimator::OADEV &&
        allan.estimator != analysis::Estimator::ADEV &&
        allan.estimator != analysis::Estimator::TOTDEV) {
        r.status = Status::Error;
        r.message = std::string(
                        "the IEEE 952 noise terms are defined on the Allan variance: they need "
                        "oadev, adev or totdev, and ") +
                    analysis::to_string(allan.estimator) +
                    " weights the terms differently (choose oadev to read them)";
        return r;
    }
    std::size_t imin = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
        if (pts[i].dev < pts[imin].dev) imin = i;
    r.sigma_min = pts[imin].dev;
    r.tau_at_min = pts[imin].tau;
    for (const auto& p : allan.points) {
        if (p.tau == r.tau_at_min) {
            r.sigma_min_lo = p.lo;
            r.sigma_min_hi = p.hi;
        }
    }
    r.b_from_sigma_min = r.sigma_min / kFlickerFloor;
    r.minimum_is_interior = imin + 1 < pts.size() && imin > 0;
    r.fit = fit_method(allan, quantity, options);
    r.slope =
        slope_method(allan, quantity, options, r.fit.periodic.found ? &r.fit.periodic : nullptr);
    return r;
}

const char* customary_unit(SensorQuantity q, Term t) noexcept {
    if (q == SensorQuantity::AngularRate) {
        switch (t) {
            case Term::Quantization:
                return "deg";
            case Term::RandomWalk:
                return "deg/sqrt(h)";
            case Term::BiasInstability:
                return "deg/h";
            case Term::RateRandomWalk:
                return "deg/h/sqrt(h)";
            case Term::RateRamp:
                return "deg/h^2";
        }
    }
    if (q == SensorQuantity::SpecificForce) {
        switch (t) {
            case Term::RandomWalk:
                return "m/s/sqrt(h)";
            case Term::BiasInstability:
                return "mg";
            default:
                return nullptr;
        }
    }
    if (q == SensorQuantity::MagneticField) {
        switch (t) {
            case Term::RandomWalk:
                return "uGauss/sqrt(Hz)";
            case Term::BiasInstability:
                return "uGauss";
            default:
                return nullptr;
        }
    }
    return nullptr;
}

}  // namespace imuwb::noise
