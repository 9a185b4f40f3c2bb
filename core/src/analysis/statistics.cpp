// Descriptive statistics of one channel (statistics.hpp).
#include "imuwb/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace imuwb::analysis {
namespace {

constexpr std::size_t kMinNormalityCount = 8;

// Neumaier's compensated sum.
struct CompensatedSum {
    double sum = 0.0;
    double carry = 0.0;
    void add(double v) {
        const double t = sum + v;
        if (std::fabs(sum) >= std::fabs(v)) {
            carry += (sum - t) + v;
        } else {
            carry += (v - t) + sum;
        }
        sum = t;
    }
    double value() const { return sum + carry; }
};

}  // namespace

double quantile_sorted(Samples sorted, double p) {
    if (sorted.empty()) return 0.0;
    p = std::clamp(p, 0.0, 1.0);
    const double h = p * static_cast<double>(sorted.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(h));
    if (i + 1 >= sorted.size()) return sorted.back();
    const double frac = h - static_cast<double>(i);
    return sorted[i] + frac * (sorted[i + 1] - sorted[i]);
}

ChannelStats compute_stats(Samples data, const StatsOptions& options) {
    if (!options.sorted) return compute_stats(data, {}, options);
    const std::vector<double> sorted = sorted_finite(data);
    return compute_stats(data, sorted, options);
}

ChannelStats compute_stats(Samples data, Samples sorted, const StatsOptions& options) {
    ChannelStats s;
    // Pass 1: counts, extremes, compensated mean.
    CompensatedSum sum;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (double v : data) {
        if (std::isnan(v)) {
            ++s.nan_count;
            continue;
        }
        if (std::isinf(v)) {
            ++s.inf_count;
            continue;
        }
        ++s.count;
        sum.add(v);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    if (s.count == 0) return s;
    const auto n = static_cast<double>(s.count);
    double mean = sum.value() / n;
    if (!std::isfinite(mean)) {  // the sum overflowed: average the scaled values instead
        CompensatedSum scaled;
        for (double v : data) {
            if (std::isfinite(v)) scaled.add(v / n);
        }
        mean = scaled.value();
    }
    mean = std::clamp(mean, lo, hi);
    s.min = lo;
    s.max = hi;
    s.range = hi - lo;
    s.mean = mean;
    if (s.count == 1) return s;

    // Pass 2: central moments of the deviations, scaled by the largest deviation.
    const double scale = std::max(hi - mean, mean - lo);
    s.spread_defined = true;
    if (!(scale > 0.0)) return s;  // constant data: stddev 0, shape undefined
    double d1 = 0.0, d2 = 0.0, d3 = 0.0, d4 = 0.0;
    for (double v : data) {
        if (!std::isfinite(v)) continue;
        const double d = (v - mean) / scale;
        const double dd = d * d;
        d1 += d;
        d2 += dd;
        d3 += dd * d;
        d4 += dd * dd;
    }
    // Corrected two-pass: remove the residual mean of the deviations.
    const double c = d1 / n;
    s.mean = mean + c * scale;
    const double m2 = d2 / n - c * c;
    const double m3 = d3 / n - 3.0 * c * d2 / n + 2.0 * c * c * c;
    const double m4 = d4 / n - 4.0 * c * d3 / n + 6.0 * c * c * d2 / n - 3.0 * c * c * c * c;
    if (!(m2 > 0.0)) return s;
    s.stddev = scale * std::sqrt(m2 * n / (n - 1.0));
    if (s.count >= 3) {
        s.skewness = m3 / (m2 * std::sqrt(m2));
        s.excess_kurtosis = m4 / (m2 * m2) - 3.0;
        s.skewness_adjusted = s.skewness * std::sqrt(n * (n - 1.0)) / (n - 2.0);
        if (s.count >= 4) {
            s.excess_kurtosis_adjusted =
                (n - 1.0) / ((n - 2.0) * (n - 3.0)) * ((n + 1.0) * s.excess_kurtosis + 6.0);
        }
        s.shape_defined = true;
    }
    if (s.count >= kMinNormalityCount) {
        s.jarque_bera =
            n / 6.0 * (s.skewness * s.skewness + 0.25 * s.excess_kurtosis * s.excess_kurtosis);
        s.jarque_bera_p = std::exp(-0.5 * s.jarque_bera);  // chi-square(2) survival function
        s.normality_defined = true;
    }

    if (options.sorted) {
        s.median = quantile_sorted(sorted, 0.5);
        s.q1 = quantile_sorted(sorted, 0.25);
        s.q3 = quantile_sorted(sorted, 0.75);
        s.quantiles_defined = true;
        if (s.count >= kMinNormalityCount) {
            const auto ad = anderson_darling_normal(sorted, s.mean, s.stddev);
            s.anderson_darling = ad.statistic;
            s.anderson_darling_p = ad.p;
            s.anderson_darling_defined = true;
        }
    }
    return s;
}

}  // namespace imuwb::analysis
