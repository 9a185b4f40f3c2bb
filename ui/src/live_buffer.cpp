#include "live_buffer.hpp"

#include <algorithm>
#include <limits>

namespace imuwb::ui {

void LiveBuffer::append(const link::LiveSample& s) {
    if (total_ == 0) t0_ns_ = s.host_ns;
    ++total_;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const auto& m = s.sample;
    namespace f = protocol::field;
    t_.push_back(static_cast<double>(s.host_ns - t0_ns_) * 1e-9);
    const bool g = m.fields & f::Gyro, a = m.fields & f::Accel, b = m.fields & f::Mag,
               y = m.fields & f::Ypr;
    for (int i = 0; i < 3; ++i) {
        ch_[static_cast<std::size_t>(i)].push_back(g ? m.gyro[i] : nan);
        ch_[static_cast<std::size_t>(3 + i)].push_back(a ? m.accel[i] : nan);
        ch_[static_cast<std::size_t>(6 + i)].push_back(b ? m.mag_T[i] : nan);
        ch_[static_cast<std::size_t>(9 + i)].push_back(y ? m.ypr_rad[i] : nan);
    }
    if (t_.size() > capacity_ + capacity_ / 4) {
        const auto drop = static_cast<std::ptrdiff_t>(t_.size() - capacity_);
        t_.erase(t_.begin(), t_.begin() + drop);
        for (auto& c : ch_)
            c.erase(c.begin(), c.begin() + drop);
    }
}

void LiveBuffer::clear() {
    t_.clear();
    for (auto& c : ch_)
        c.clear();
    total_ = 0;
}

std::span<const double> LiveBuffer::since(std::size_t channel, double t0) const {
    const auto it = std::lower_bound(t_.begin(), t_.end(), t0);
    const auto i = static_cast<std::size_t>(it - t_.begin());
    return std::span<const double>(ch_[channel]).subspan(i);
}

}  // namespace imuwb::ui
