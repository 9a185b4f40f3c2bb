// Histograms with automatic bin rules and a fitted normal curve (statistics.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "imuwb/analysis/special_functions.hpp"
#include "imuwb/analysis/statistics.hpp"

namespace imuwb::analysis {
namespace {

constexpr double kHardMaxBins = 1e6;  // even an explicit request is capped here

// Bin index of x for bins [lo + i w, lo + (i+1) w), the last one closed on the right.
// `inv_w` = 1 / w: a first guess by a product and a signed truncation (no division, no floor
// call: a bin a value for millions of values), then corrected to the edges exactly.
inline std::size_t bin_index(double x, double lo, double w, double inv_w, std::size_t k) {
    const double t = (x - lo) * inv_w;
    const auto last = static_cast<std::int64_t>(k) - 1;
    std::int64_t i =
        t > 0.0 ? static_cast<std::int64_t>(std::min(t, static_cast<double>(last))) : 0;
    // Make the result agree with the edges as edge(i) computes them.
    if (i > 0 && x < lo + w * static_cast<double>(i)) --i;
    if (i < last && x >= lo + w * static_cast<double>(i + 1)) ++i;
    return static_cast<std::size_t>(i);
}

// The grid step q when every value of `sorted` is min + k q for integers k (within rounding of
// printed decimals), else 0. Needs at least one repeated gap; O(n).
double grid_step(Samples sorted) {
    double q = std::numeric_limits<double>::infinity();
    std::size_t distinct = 1;
    for (std::size_t i = 1; i < sorted.size(); ++i) {
        const double gap = sorted[i] - sorted[i - 1];
        if (gap > 0.0) {
            q = std::min(q, gap);
            ++distinct;
        }
    }
    // Continuous data has (almost) as many distinct values as values: not a grid.
    if (!std::isfinite(q) || distinct * 2 > sorted.size()) return 0.0;
    const double lo = sorted.front();
    const double scale = std::max(std::fabs(lo), std::fabs(sorted.back()));
    const double tol = std::max(1e-6 * q, 64.0 * std::numeric_limits<double>::epsilon() * scale);
    for (std::size_t i = 1; i < sorted.size(); ++i) {
        if (sorted[i] == sorted[i - 1]) continue;
        const double k = std::round((sorted[i] - lo) / q);
        if (std::fabs(sorted[i] - (lo + k * q)) > tol) return 0.0;
    }
    return q;
}

}  // namespace

const char* to_string(BinRule r) noexcept {
    switch (r) {
        case BinRule::FreedmanDiaconis:
            return "Freedman-Diaconis";
        case BinRule::Scott:
            return "Scott";
        case BinRule::Sturges:
            return "Sturges";
        case BinRule::Fixed:
            return "fixed";
        case BinRule::Single:
            return "single";
    }
    return "?";
}

double freedman_diaconis_width(double iqr, std::size_t n) {
    if (n == 0) return 0.0;
    return 2.0 * iqr / std::cbrt(static_cast<double>(n));
}

FixedBinner::FixedBinner(int bins, const ChannelStats& st) : known_(st) {
    if (!(bins > 0 && static_cast<double>(bins) <= kHardMaxBins) || st.count == 0 ||
        !(st.max > st.min) || !std::isfinite(st.max - st.min))
        return;
    h_.rule = BinRule::Fixed;
    h_.mean = st.mean;
    h_.stddev = st.stddev;
    h_.lo = st.min;
    h_.width = (st.max - st.min) / static_cast<double>(bins);
    h_.counts.assign(static_cast<std::size_t>(bins), 0);
    inv_w_ = 1.0 / h_.width;
}

void FixedBinner::add(std::span<const double> values) {
    const std::size_t bins = h_.counts.size();
    if (bins == 0) return;
    for (const double x : values)
        if (std::isfinite(x)) ++h_.counts[bin_index(x, h_.lo, h_.width, inv_w_, bins)];
}

Histogram FixedBinner::finish() const {
    Histogram h = h_;
    const std::size_t bins = h.counts.size();
    h.count = 0;
    for (const auto c : h.counts)
        h.count += static_cast<std::size_t>(c);
    h.normal_expected.assign(bins, 0.0);
    const auto n = static_cast<double>(h.count);
    if (bins > 0 && known_.stddev > 0.0) {
        double prev = normal_cdf((h.edge(0) - known_.mean) / known_.stddev);
        for (std::size_t i = 0; i < bins; ++i) {
            const double right = i + 1 == bins ? known_.max : h.edge(i + 1);
            const double cur = normal_cdf((right - known_.mean) / known_.stddev);
            h.normal_expected[i] = n * (cur - prev);
            prev = cur;
        }
    }
    return h;
}

Histogram make_histogram(std::span<const double> data, const HistogramOptions& options,
                         const ChannelStats& st) {
    FixedBinner binner(options.bins, st);
    if (!binner.valid()) return make_histogram(data, options);
    binner.add(data);
    return binner.finish();
}

Histogram make_histogram(std::span<const double> data, const HistogramOptions& options) {
    if (options.bins > 0 && static_cast<double>(options.bins) <= kHardMaxBins) {
        // A fixed number of bins needs no order: the range, mean and spread in one pass, the
        // bins in another (the live view's hour at 800 Hz sorted 2.9 million values a frame).
        const ChannelStats st = compute_stats(data, StatsOptions{false});
        if (st.count > 0 && st.max > st.min && std::isfinite(st.max - st.min))
            return make_histogram(data, options, st);
    }
    const std::vector<double> sorted = sorted_finite(data);
    return make_histogram_sorted(sorted, options);
}

Histogram make_histogram_sorted(Samples sorted, const HistogramOptions& options) {
    Histogram h;
    h.count = sorted.size();
    if (sorted.empty()) {
        h.note = "no finite values";
        return h;
    }
    const ChannelStats st = compute_stats(sorted, StatsOptions{false});
    h.mean = st.mean;
    h.stddev = st.stddev;
    const auto n = static_cast<double>(sorted.size());
    const double lo = sorted.front();
    const double hi = sorted.back();

    if (hi == lo) {  // a single value or constant data
        h.rule = BinRule::Single;
        h.note = sorted.size() == 1 ? "a single value" : "constant data";
        h.width = std::max(std::fabs(lo) * 1e-6, 1e-12);
        h.lo = lo - 0.5 * h.width;
        h.counts.assign(1, sorted.size());
        h.normal_expected.assign(1, n);
        return h;
    }

    const double range = hi - lo;
    if (!std::isfinite(range)) {
        h.note = "the values span more than the floating-point range: no bins";
        return h;
    }

    double k = 1.0;
    if (options.bins > 0) {
        h.rule = BinRule::Fixed;
        k = options.bins;
    } else {
        const double cube = std::cbrt(n);
        BinRule rule = options.rule;
        if (rule != BinRule::Scott && rule != BinRule::Sturges) rule = BinRule::FreedmanDiaconis;
        if (rule == BinRule::FreedmanDiaconis) {
            const double iqr = quantile_sorted(sorted, 0.75) - quantile_sorted(sorted, 0.25);
            if (iqr > 0.0) {
                const double width = freedman_diaconis_width(iqr, sorted.size());
                k = std::ceil(range / width);
            } else {
                rule = BinRule::Scott;
                h.note = "IQR is 0 (at least half the values are equal): Scott's rule used";
            }
        }
        if (rule == BinRule::Scott) {
            // st.stddev > 0 here because hi > lo.
            const double width = 3.49 * st.stddev / cube;
            k = std::ceil(range / width);
        } else if (rule == BinRule::Sturges) {
            k = std::ceil(std::log2(n)) + 1.0;
        }
        h.rule = rule;
        if (!(k >= 1.0)) k = 1.0;
        if (k > options.max_bins && options.max_bins >= 1) {
            h.capped = true;
            if (!h.note.empty()) h.note += "; ";
            h.note += std::string(to_string(rule)) + " asked for " +
                      std::to_string(static_cast<long long>(std::min(k, 1e18))) +
                      " bins, capped at " + std::to_string(options.max_bins);
            k = options.max_bins;
        }
    }
    if (k > kHardMaxBins) {
        h.capped = true;
        if (!h.note.empty()) h.note += "; ";
        h.note += "capped at " + std::to_string(static_cast<long long>(kHardMaxBins)) + " bins";
        k = kHardMaxBins;
    }
    std::size_t bins = static_cast<std::size_t>(k);
    h.lo = lo;
    h.width = range / k;
    if (options.bins <= 0 && options.snap_to_quantum) {
        const double q = grid_step(sorted);
        if (q > 0.0) {
            // Whole steps per bin, grid values at bin centres: [lo - q/2, hi + q/2].
            const double steps = std::max(1.0, std::round(h.width / q));
            const double grid_points = std::round(range / q) + 1.0;
            const double b = std::ceil(grid_points / steps);
            if (b <= kHardMaxBins) {
                h.quantum = q;
                h.width = steps * q;
                h.lo = lo - 0.5 * q;
                bins = static_cast<std::size_t>(b);
                if (!h.note.empty()) h.note += "; ";
                char step[32];
                std::snprintf(step, sizeof step, "%.6g", q);
                h.note += std::string("values on a grid of ") + step + ": bins of " +
                          std::to_string(static_cast<long long>(steps)) + " grid step(s)";
            }
        }
    }
    h.counts.assign(bins, 0);
    const double inv_w = 1.0 / h.width;
    for (double x : sorted)
        ++h.counts[bin_index(x, h.lo, h.width, inv_w, bins)];

    h.normal_expected.assign(bins, 0.0);
    if (st.stddev > 0.0) {
        double prev = normal_cdf((h.edge(0) - st.mean) / st.stddev);
        for (std::size_t i = 0; i < bins; ++i) {
            const double right = (i + 1 == bins && h.quantum == 0.0) ? hi : h.edge(i + 1);
            const double cur = normal_cdf((right - st.mean) / st.stddev);
            h.normal_expected[i] = n * (cur - prev);
            prev = cur;
        }
    }
    return h;
}

}  // namespace imuwb::analysis
