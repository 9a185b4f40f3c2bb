// Disturbed windows of a stationary record (stationarity.hpp).
#include "imuwb/analysis/stationarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace imuwb::analysis {
namespace {

double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// 1.4826 MAD: the sd of a normal sample, robust to the disturbed windows themselves.
double robust_sd(const std::vector<double>& v) {
    const double m = median(v);
    std::vector<double> dev;
    dev.reserve(v.size());
    for (double x : v)
        if (std::isfinite(x)) dev.push_back(std::abs(x - m));
    return 1.4826 * median(std::move(dev));
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

}  // namespace

Stationarity find_stationary_range(std::span<const double> time,
                                   const std::vector<Samples>& channels,
                                   const StationarityOptions& o) {
    Stationarity r;
    r.window_s = o.window_s;
    const std::size_t n = time.size();
    if (n < 2) return r;
    r.proposed = {time.front(), time.back()};
    // Window edges (sample indices) of about window_s each, at least min_window_samples.
    std::vector<std::size_t> edges{0};
    for (std::size_t i = 1; i < n; ++i)
        if (time[i] - time[edges.back()] >= o.window_s && i - edges.back() >= o.min_window_samples)
            edges.push_back(i);
    if (edges.back() != n) edges.push_back(n);
    const std::size_t w = edges.size() - 1;
    if (w < 4) {
        r.text = "too short to tell whether it is stationary (" + std::to_string(w) +
                 " windows of " + num(o.window_s) + " s; at least 4 are needed)";
        return r;
    }
    r.checked = true;
    std::vector<bool> bad(w, false);
    for (const auto& ch : channels) {
        if (ch.size() != n) continue;
        std::vector<double> mean(w, NAN), sd(w, NAN);
        for (std::size_t k = 0; k < w; ++k) {
            double s = 0, s2 = 0;
            std::size_t c = 0;
            for (std::size_t i = edges[k]; i < edges[k + 1]; ++i) {
                if (!std::isfinite(ch[i])) continue;
                s += ch[i];
                ++c;
            }
            if (c < 2) continue;
            const double m = s / static_cast<double>(c);
            for (std::size_t i = edges[k]; i < edges[k + 1]; ++i)
                if (std::isfinite(ch[i])) s2 += (ch[i] - m) * (ch[i] - m);
            mean[k] = m;
            sd[k] = std::sqrt(s2 / static_cast<double>(c - 1));
        }
        // The last window may be short: judged like the others (its sd is still an estimate).
        std::vector<double> sds, steps;
        for (std::size_t k = 0; k < w; ++k) {
            if (std::isfinite(sd[k])) sds.push_back(sd[k]);
            if (k > 0 && std::isfinite(mean[k]) && std::isfinite(mean[k - 1]))
                steps.push_back(mean[k] - mean[k - 1]);
        }
        if (sds.size() < 4) continue;
        const double sd_med = median(sds);
        const double sd_limit =
            std::max(o.std_ratio * sd_med, sd_med + o.std_mads * robust_sd(sds));
        const double step_med = median(steps);
        const double step_sd = robust_sd(steps);
        for (std::size_t k = 0; k < w; ++k) {
            if (std::isfinite(sd[k]) && sd[k] > sd_limit) bad[k] = true;
            if (k > 0 && std::isfinite(mean[k]) && std::isfinite(mean[k - 1]) && step_sd > 0 &&
                std::abs(mean[k] - mean[k - 1] - step_med) > o.step_mads * step_sd) {
                bad[k] = true;  // a step between k-1 and k: both sides are suspect
                bad[k - 1] = true;
            }
        }
    }
    // The settling margin: one window on each side.
    std::vector<bool> grown = bad;
    for (std::size_t k = 0; k < w; ++k)
        if (bad[k]) {
            if (k > 0) grown[k - 1] = true;
            if (k + 1 < w) grown[k + 1] = true;
        }
    // Merged disturbed spans and the longest clean run.
    std::size_t best_a = 0, best_len = 0;
    for (std::size_t k = 0; k < w;) {
        std::size_t j = k;
        const bool b = grown[k];
        while (j < w && grown[j] == b)
            ++j;
        const TimeSpan span{time[edges[k]], time[edges[j] - 1]};
        if (b) {
            r.disturbed.push_back(span);
        } else if (j - k > best_len) {
            best_len = j - k;
            best_a = k;
        }
        k = j;
    }
    r.stationary = r.disturbed.empty();
    const double total = time.back() - time.front();
    if (best_len > 0) {
        r.proposed = {time[edges[best_a]], time[edges[best_a + best_len] - 1]};
    } else {
        r.proposed = {time.front(), time.front()};
    }
    r.proposed_fraction = total > 0 ? (r.proposed.end - r.proposed.begin) / total : 0.0;
    if (r.stationary) {
        r.text = "stationary throughout (no disturbed " + num(o.window_s) + " s window)";
    } else {
        r.text = "not stationary at ";
        for (std::size_t i = 0; i < r.disturbed.size(); ++i)
            r.text +=
                (i ? ", " : "") + num(r.disturbed[i].begin) + "-" + num(r.disturbed[i].end) + " s";
        if (best_len > 0)
            r.text += "; the longest stationary part is " + num(r.proposed.begin) + "-" +
                      num(r.proposed.end) + " s (" + num(100.0 * r.proposed_fraction) +
                      " % of the record)";
        else
            r.text += "; no stationary part";
    }
    return r;
}

}  // namespace imuwb::analysis
