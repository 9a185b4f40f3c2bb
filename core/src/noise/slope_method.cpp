// The IEEE 952 / MATLAB slope read-off, made robust (noise_params.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "imuwb/noise/noise_params.hpp"
#include "noise/detail.hpp"

namespace imuwb::noise {
namespace {

using detail::fmt;
using detail::Pt;

// Local slope of ln sigma against ln tau: least squares over the points within an octave on each
// side (at least the immediate neighbours), which smooths the scatter of a dense grid.
std::vector<double> local_slopes(const std::vector<Pt>& pts) {
    const std::size_t n = pts.size();
    std::vector<double> lt(n), ls(n), out(n, detail::kNaN);
    for (std::size_t i = 0; i < n; ++i) {
        lt[i] = std::log(pts[i].tau);
        ls[i] = std::log(pts[i].dev);
    }
    const double half = std::numbers::ln2;
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t a = i, b = i;
        while (a > 0 && lt[i] - lt[a - 1] <= half + 1e-12)
            --a;
        while (b + 1 < n && lt[b + 1] - lt[i] <= half + 1e-12)
            ++b;
        if (a == i && i > 0) --a;
        if (b == i && i + 1 < n) ++b;
        if (b == a) continue;
        double mx = 0, my = 0;
        for (std::size_t j = a; j <= b; ++j) {
            mx += lt[j];
            my += ls[j];
        }
        const double cnt = static_cast<double>(b - a + 1);
        mx /= cnt;
        my /= cnt;
        double sxx = 0, sxy = 0;
        for (std::size_t j = a; j <= b; ++j) {
            sxx += (lt[j] - mx) * (lt[j] - mx);
            sxy += (lt[j] - mx) * (ls[j] - my);
        }
        if (sxx > 0) out[i] = sxy / sxx;
    }
    return out;
}

const char* hint(Term t) {
    switch (t) {
        case Term::Quantization:
            return "no quantization-dominated span at short tau";
        case Term::RandomWalk:
            return "no random-walk-dominated span";
        case Term::BiasInstability:
            return "the curve never flattens";
        case Term::RateRandomWalk:
            return "the record is too short (or the sensor too good) to show rate random walk";
        case Term::RateRamp:
            return "no rate ramp is visible in the record";
    }
    return "";
}

// A span's read-off above the curve's bound by at most this factor is limited to the bound
// (the other terms' share of the span); above it, the span is not a lower asymptote.
constexpr double kMaxClamp = 1.25;

struct Run {
    std::size_t a = 0, len = 0;
    double ratio = 0.0;  // tau_hi / tau_lo
};

// The asymptote over one span: edf-weighted mean of ln(sigma^2 / basis).
TermEstimate read_span(const std::vector<Pt>& pts, const Run& run, Term t, SensorQuantity q) {
    // E[ln(chi2_v / v)] ~ -1/v: add it back so the log mean is not biased low. A rate ramp
    // is a deterministic drift, not a chi-square quantity: no correction.
    const bool chi2 = t != Term::RateRamp;
    auto log_coef = [&](const Pt& p) {
        return std::log(p.dev * p.dev / term_basis(t, p.tau)) + (chi2 ? 1.0 / p.edf : 0.0);
    };
    double sw = 0, swl = 0, best_edf = 0;
    for (std::size_t i = run.a; i < run.a + run.len; ++i) {
        sw += pts[i].edf;
        swl += pts[i].edf * log_coef(pts[i]);
        best_edf = std::max(best_edf, pts[i].edf);
    }
    const double mean = swl / sw;
    double spread2 = 0;
    for (std::size_t i = run.a; i < run.a + run.len; ++i) {
        const double d = log_coef(pts[i]) - mean;
        spread2 += pts[i].edf * d * d;
    }
    spread2 /= sw;
    TermEstimate e;
    e.term = t;
    e.resolved = true;
    e.unit = si_unit(t, q);
    e.value = std::exp(0.5 * mean);
    // sd(ln sigma^2) = sqrt(2/edf); sd(ln p) is half of it.
    e.uncertainty = e.value * 0.5 * std::sqrt(2.0 / best_edf + spread2);
    e.upper_bound = detail::kNaN;
    e.tau_lo = pts[run.a].tau;
    e.tau_hi = pts[run.a + run.len - 1].tau;
    e.points = run.len;
    e.evidence = detail::kNaN;
    return e;
}

}  // namespace

MethodResult slope_method(const analysis::AllanResult& allan, SensorQuantity quantity,
                          const NoiseOptions& o, const PeriodicTerm* avoid) {
    MethodResult r;
    r.method = "slope";
    const auto pts = detail::usable_points(allan);
    const auto slopes = local_slopes(pts);
    bool any_fallback = false;
    std::vector<bool> eligible(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        eligible[i] = pts[i].edf >= o.min_edf &&
                      pts[i].n >= static_cast<std::int64_t>(o.min_terms) &&
                      std::isfinite(slopes[i]);
        any_fallback = any_fallback || pts[i].edf_fallback;
        // Where the sinusoid gives more than a tenth of the curve's variance, the slopes are
        // its bump's, not a noise term's.
        if (avoid && avoid->found) {
            const double s = avoid->amplitude * periodic_dev(avoid->frequency_hz, pts[i].tau);
            if (s * s > 0.1 * pts[i].dev * pts[i].dev) eligible[i] = false;
        }
    }
    if (avoid && avoid->found) {
        r.periodic = *avoid;
        r.notes.push_back("no span is read where the fit's " + fmt(avoid->frequency_hz) +
                          " Hz sinusoid gives more than a tenth of the curve's variance");
    } else {
        r.periodic.unit = si_unit(Term::BiasInstability, quantity);
        r.periodic.frequency_hz = r.periodic.amplitude = r.periodic.amplitude_uncertainty =
            r.periodic.tau_peak = detail::kNaN;
        r.periodic.reason = "the slope method does not look for one (the fit does)";
    }
    r.notes.push_back("local slope: least squares of ln sigma on ln tau over one octave each side");
    r.notes.push_back("read only where |slope - ideal| <= " + fmt(o.slope_window) + ", edf >= " +
                      fmt(o.min_edf) + " and at least " + std::to_string(o.min_terms) +
                      " terms; asymptote = edf-weighted mean of ln(sigma^2/basis) over the span");
    r.notes.push_back(
        "uncertainty: chi-square spread of the best point in the span (overlapping "
        "taus are strongly correlated, so the span is not counted as independent) "
        "combined with the scatter of the span");
    if (any_fallback) r.notes.push_back("some points had no edf: white-FM edf (SP 1065 Table 5)");

    r.notes.push_back(detail::bound_note() +
                      "; a span whose line would rise above it is not a lower asymptote (the "
                      "side of a bump, a transition) and the next longest span is tried");

    for (std::size_t k = 0; k < kTermCount; ++k) {
        const Term t = static_cast<Term>(k);
        const double ideal = ideal_slope(t);
        // Contiguous runs of qualifying points, longest first (then widest).
        std::vector<Run> runs;
        for (std::size_t i = 0; i < pts.size();) {
            if (!(eligible[i] && std::abs(slopes[i] - ideal) <= o.slope_window)) {
                ++i;
                continue;
            }
            std::size_t j = i;
            while (j < pts.size() && eligible[j] && std::abs(slopes[j] - ideal) <= o.slope_window)
                ++j;
            const Run run{i, j - i, pts[j - 1].tau / pts[i].tau};
            if (run.len >= o.min_span_points && run.ratio >= o.min_span_ratio) runs.push_back(run);
            i = j;
        }
        std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
            return a.len != b.len ? a.len > b.len : a.ratio > b.ratio;
        });
        const double bound = detail::curve_upper_bound(pts, t);
        if (runs.empty()) {
            double smin = detail::kNaN, smax = detail::kNaN;
            for (std::size_t i = 0; i < pts.size(); ++i) {
                if (!eligible[i]) continue;
                if (std::isnan(smin) || slopes[i] < smin) smin = slopes[i];
                if (std::isnan(smax) || slopes[i] > smax) smax = slopes[i];
            }
            std::string reason =
                std::string(hint(t)) + ": no span of >= " + std::to_string(o.min_span_points) +
                " points over a factor " + fmt(o.min_span_ratio) + " in tau with slope " +
                fmt(ideal) + " +- " + fmt(o.slope_window) + " and edf >= " + fmt(o.min_edf);
            if (!std::isnan(smin))
                reason += " (usable slopes range from " + fmt(smin) + " to " + fmt(smax) + ")";
            else
                reason += " (no point has enough edf)";
            r[t] = detail::unresolved(t, quantity, std::move(reason), bound);
            continue;
        }
        std::string rejected;
        bool found = false;
        for (const Run& run : runs) {
            TermEstimate e = read_span(pts, run, t, quantity);
            const detail::BoundCheck check = detail::bound_check(pts, t, e.value);
            if (check.ratio <= 1.0) {
                r[t] = e;
                found = true;
                break;
            }
            if (check.ratio <= kMaxClamp) {
                // The neighbouring terms add to every point of a span, so a read-off over-reads
                // a little; where that puts the line above the curve, the largest value the
                // curve allows is the estimate.
                e.note = "limited to the curve's 99.9 % upper bound (the span read " +
                         fmt(e.value) + ", " + fmt(check.ratio) + " times it, at tau " +
                         fmt(check.tau) + " s: the neighbouring terms add to the span)";
                e.value = bound;
                r[t] = e;
                found = true;
                break;
            }
            if (rejected.empty())
                rejected = "the slope " + fmt(ideal) + " span at tau " + fmt(e.tau_lo) + " to " +
                           fmt(e.tau_hi) + " s reads " + symbol(t) + " = " + fmt(e.value) +
                           ", whose line rises to " + fmt(check.ratio) +
                           " times the curve's 99.9 % upper bound at tau " + fmt(check.tau) +
                           " s: not a lower asymptote (the side of a bump or a transition)";
        }
        if (!found) {
            if (runs.size() > 1)
                rejected +=
                    "; nor does any of the other " + std::to_string(runs.size() - 1) + " spans";
            r[t] = detail::unresolved(t, quantity, std::move(rejected), bound);
        }
    }
    return r;
}

}  // namespace imuwb::noise
