// Static-interval detection and normal gravity (imu_static.hpp; sensor-calibration.md 3.3, 3.6).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "imuwb/calib/imu_static.hpp"
#include "text.hpp"

namespace imuwb::calib {
namespace {

constexpr int kMinWindow = 11;  // imu_tk's staticIntervalsDetector

using detail::fmt;

StaticDetector fail(StaticDetector d, std::string why) {
    d.status = Status::Error;
    d.message = std::move(why);
    return d;
}

// Norm of the per-axis variance of x[rows[first..last]] (n-1 or n).
double variance_norm(std::span<const Eigen::Vector3d> x, const std::vector<std::size_t>& rows,
                     std::size_t first, std::size_t last, bool sample) {
    const std::size_t n = last - first + 1;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = first; i <= last; ++i)
        mean += x[rows[i]];
    mean /= static_cast<double>(n);
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (std::size_t i = first; i <= last; ++i)
        var += (x[rows[i]] - mean).cwiseAbs2();
    const std::size_t div = sample ? n - 1 : n;
    if (div == 0) return 0.0;
    return (var / static_cast<double>(div)).norm();
}

}  // namespace

double normal_gravity(double latitude_deg, double height_m) {
    if (!std::isfinite(latitude_deg) || !std::isfinite(height_m) || std::abs(latitude_deg) > 90.0)
        return std::numeric_limits<double>::quiet_NaN();
    // WGS-84 (NIMA TR8350.2 as quoted in sensor-calibration.md 3.6).
    constexpr double gamma_e = 9.7803253359;  // m/s^2, at the equator
    constexpr double k_somigliana = 0.00193185265241;
    constexpr double e2 = 0.00669437999013;
    constexpr double a = 6378137.0;  // m
    constexpr double f = 1.0 / 298.257223563;
    constexpr double m = 0.00344978650684;  // omega^2 a^2 b / GM
    const double s = std::sin(latitude_deg * std::numbers::pi / 180.0);
    const double s2 = s * s;
    const double gamma = gamma_e * (1.0 + k_somigliana * s2) / std::sqrt(1.0 - e2 * s2);
    const double h = height_m;
    return gamma * (1.0 - 2.0 / a * (1.0 + f + m - 2.0 * f * s2) * h + 3.0 / (a * a) * h * h);
}

StaticDetector prepare_static_detector(std::span<const double> times,
                                       std::span<const Eigen::Vector3d> accel,
                                       std::span<const Eigen::Vector3d> gyro,
                                       const ImuStaticOptions& o) {
    StaticDetector d;
    if (accel.size() != times.size() || (!gyro.empty() && gyro.size() != times.size()))
        return fail(d, "times, accel and gyro must have one row each per sample (got " +
                           std::to_string(times.size()) + " times, " +
                           std::to_string(accel.size()) + " accel, " + std::to_string(gyro.size()) +
                           " gyro rows)");
    if (!std::isfinite(o.init_static_s) || !(o.init_static_s > 0))
        return fail(d, "the initial static period T_init must be a positive number of seconds");
    d.window = std::max(o.window, kMinWindow);
    if (d.window % 2 == 0) ++d.window;
    if (d.window != o.window)
        d.notes.push_back("window " + std::to_string(o.window) + " samples made " +
                          std::to_string(d.window) + " (odd, at least " +
                          std::to_string(kMinWindow) + ")");
    d.rows.reserve(times.size());
    for (std::size_t i = 0; i < times.size(); ++i)
        if (std::isfinite(times[i]) && accel[i].allFinite() &&
            (gyro.empty() || gyro[i].allFinite()))
            d.rows.push_back(i);
    const std::size_t skipped = times.size() - d.rows.size();
    if (skipped > 0)
        d.notes.push_back(std::to_string(skipped) + " rows with non-finite values skipped");
    const auto w = static_cast<std::size_t>(d.window);
    if (d.rows.size() <= w)
        return fail(d, "too few samples (" + std::to_string(d.rows.size()) +
                           " with finite values): the record must start with " +
                           fmt(o.init_static_s) + " s static, then hold at least " +
                           std::to_string(kMinPoses) + " poses");
    for (std::size_t p = 1; p < d.rows.size(); ++p)
        if (times[d.rows[p]] < times[d.rows[p - 1]])
            return fail(d, "times go backwards at row " + std::to_string(d.rows[p]) + " (" +
                               fmt(times[d.rows[p]], 10) + " s after " +
                               fmt(times[d.rows[p - 1]], 10) + " s): times must not decrease");
    const double t0 = times[d.rows.front()];
    const double span_s = times[d.rows.back()] - t0;
    if (span_s <= o.init_static_s)
        return fail(d, "the record lasts " + fmt(span_s) +
                           " s, no longer than the initial static " +
                           "period T_init = " + fmt(o.init_static_s) +
                           " s: it must start static for T_init, then hold at least " +
                           std::to_string(kMinPoses) + " poses");
    // The sample nearest t0 + T_init (imu_tk's DataInterval::initialInterval).
    const double t_end = t0 + o.init_static_s;
    const auto it = std::lower_bound(d.rows.begin(), d.rows.end(), t_end,
                                     [&](std::size_t r, double t) { return times[r] < t; });
    std::size_t e = static_cast<std::size_t>(it - d.rows.begin());
    if (e >= d.rows.size()) e = d.rows.size() - 1;
    if (e > 0 && t_end - times[d.rows[e - 1]] < times[d.rows[e]] - t_end) --e;
    if (e < 1) return fail(d, "the initial static period holds a single sample");
    d.init_last = e;
    d.init_variance_norm = variance_norm(accel, d.rows, 0, e, o.sample_variance);
    // Zero to rounding (a constant signal summed in floating point leaves ~1e-30).
    double level = 0.0;
    for (std::size_t p = 0; p <= e; ++p)
        level = std::max(level, accel[d.rows[p]].cwiseAbs().maxCoeff());
    if (!std::isfinite(d.init_variance_norm))
        return fail(d,
                    "the accelerometer values are too large to square (the variance "
                    "overflows): give m/s^2 or raw counts");
    if (!(std::sqrt(d.init_variance_norm) > 1e-12 * level))
        return fail(d,
                    "the accelerometer does not vary at all over the initial static period "
                    "(variance 0): a threshold relative to its noise cannot be set; give the "
                    "unquantised output of a real sensor");
    const std::size_t n = d.rows.size(), h = w / 2;
    d.window_norm.assign(n, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = h; i + h < n; ++i)
        d.window_norm[i] = variance_norm(accel, d.rows, i - h, i + h, o.sample_variance);
    return d;
}

std::vector<SampleInterval> StaticDetector::intervals(double k, std::size_t min_samples) const {
    std::vector<SampleInterval> out;
    if (status != Status::Ok || window <= 0) return out;
    const double threshold = k * init_variance_norm;
    const std::size_t n = window_norm.size(), h = static_cast<std::size_t>(window) / 2;
    if (n <= 2 * h) return out;
    bool open = false;
    SampleInterval cur;
    const auto close = [&](std::size_t last) {
        cur.last = last;
        if (cur.size() >= min_samples) out.push_back(cur);
        open = false;
    };
    for (std::size_t i = h; i + h < n; ++i) {
        const bool still = window_norm[i] < threshold;
        if (!open && still) {
            cur.first = i;
            open = true;
        } else if (open && !still) {
            close(i - 1);
        }
    }
    if (open) close(n - h - 1);
    return out;
}

StaticIntervals detect_static_intervals(std::span<const double> times,
                                        std::span<const Eigen::Vector3d> accel, double k,
                                        const ImuStaticOptions& o) {
    StaticIntervals r;
    const StaticDetector d = prepare_static_detector(times, accel, {}, o);
    if (d.status != Status::Ok) {
        r.status = d.status;
        r.message = d.message;
        return r;
    }
    if (!std::isfinite(k) || !(k > 0)) {
        r.status = Status::Error;
        r.message = "the threshold multiplier k must be positive";
        return r;
    }
    r.threshold = k * d.init_variance_norm;
    for (const auto& iv : d.intervals(k, std::max<std::size_t>(o.min_interval_samples, 1)))
        r.intervals.push_back({d.rows[iv.first], d.rows[iv.last]});
    return r;
}

}  // namespace imuwb::calib
