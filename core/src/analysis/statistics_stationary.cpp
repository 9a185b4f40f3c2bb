// Tilt, gravity and field magnitude of a stationary session (statistics.hpp).
#include <algorithm>
#include <cmath>

#include "imuwb/analysis/statistics.hpp"

namespace imuwb::analysis {
namespace {

// Mean of the rows whose three components are all finite; returns the row count.
std::size_t mean3(Samples x, Samples y, Samples z, Eigen::Vector3d& out) {
    const std::size_t n = std::min({x.size(), y.size(), z.size()});
    // Two passes (mean, then the mean deviation) keep full precision for offsets like 9.8.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(z[i])) continue;
        sum += Eigen::Vector3d(x[i], y[i], z[i]);
        ++used;
    }
    out = Eigen::Vector3d::Zero();
    if (used == 0) return 0;
    const Eigen::Vector3d first = sum / static_cast<double>(used);
    Eigen::Vector3d dev = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(z[i])) continue;
        dev += Eigen::Vector3d(x[i], y[i], z[i]) - first;
    }
    out = first + dev / static_cast<double>(used);
    return used;
}

}  // namespace

Tilt tilt_from_specific_force(const Eigen::Vector3d& f) {
    if (!f.allFinite() || f.squaredNorm() == 0.0) return {};
    Tilt t;
    t.roll = std::atan2(-f.y(), -f.z());
    t.pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
    return t;
}

StationarySummary stationary_summary(Samples ax, Samples ay, Samples az, Samples mx, Samples my,
                                     Samples mz) {
    StationarySummary s;
    s.accel_samples = mean3(ax, ay, az, s.mean_specific_force);
    s.accel_defined = s.accel_samples > 0;
    if (s.accel_defined) {
        s.tilt = tilt_from_specific_force(s.mean_specific_force);
        s.gravity = s.mean_specific_force.norm();
    }
    s.mag_samples = mean3(mx, my, mz, s.mean_field);
    s.mag_defined = s.mag_samples > 0;
    if (s.mag_defined) s.field = s.mean_field.norm();
    return s;
}

}  // namespace imuwb::analysis
