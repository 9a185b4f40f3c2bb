#include "live_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imuwb::ui {

void LiveBuffer::add(std::size_t c, double v) {
    const std::size_t i = ch_[c].size();
    ch_[c].push_back(v);
    Blocks& b = blocks_[c];
    if (i % kBlock == 0) {
        b.min.push_back(std::numeric_limits<double>::infinity());
        b.max.push_back(-std::numeric_limits<double>::infinity());
        b.mean.push_back(0.0);
        b.m2.push_back(0.0);
        b.count.push_back(0);
        b.imin.push_back(0);
        b.imax.push_back(0);
    }
    if (!std::isfinite(v)) return;
    const std::size_t k = b.min.size() - 1;
    const auto off = static_cast<std::uint16_t>(i % kBlock);
    if (v < b.min[k]) {
        b.min[k] = v;
        b.imin[k] = off;
    }
    if (v > b.max[k]) {
        b.max[k] = v;
        b.imax[k] = off;
    }
    // Welford, within the block
    const double n = ++b.count[k];
    const double d = v - b.mean[k];
    b.mean[k] += d / n;
    b.m2[k] += d * (v - b.mean[k]);
}

void LiveBuffer::append(const link::LiveSample& s) {
    if (total_ == 0) t0_ns_ = s.host_ns;
    ++total_;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const auto& m = s.sample;
    namespace f = protocol::field;
    if (t_.size() % kBlock == 0)
        block_time_.push_back(static_cast<double>(s.host_ns - t0_ns_) * 1e-9);
    t_.push_back(static_cast<double>(s.host_ns - t0_ns_) * 1e-9);
    const bool g = m.fields & f::Gyro, a = m.fields & f::Accel, b = m.fields & f::Mag,
               y = m.fields & f::Ypr;
    for (std::size_t i = 0; i < 3; ++i) {
        add(i, g ? m.gyro[i] : nan);
        add(3 + i, a ? m.accel[i] : nan);
        add(6 + i, b ? m.mag_T[i] : nan);
        add(9 + i, y ? m.ypr_rad[i] : nan);
    }
    if (t_.size() > capacity_ + capacity_ / 4) trim();
}

void LiveBuffer::trim() {
    // Whole blocks only, so that the block index stays aligned with the samples.
    const std::size_t blocks = (t_.size() - capacity_) / kBlock;
    if (blocks == 0) return;
    const auto drop = static_cast<std::ptrdiff_t>(blocks * kBlock);
    const auto bd = static_cast<std::ptrdiff_t>(blocks);
    t_.erase(t_.begin(), t_.begin() + drop);
    block_time_.erase(block_time_.begin(), block_time_.begin() + bd);
    for (auto& c : ch_)
        c.erase(c.begin(), c.begin() + drop);
    for (Blocks& b : blocks_) {
        for (auto* v : {&b.min, &b.max, &b.mean, &b.m2})
            v->erase(v->begin(), v->begin() + bd);
        b.count.erase(b.count.begin(), b.count.begin() + bd);
        b.imin.erase(b.imin.begin(), b.imin.begin() + bd);
        b.imax.erase(b.imax.begin(), b.imax.begin() + bd);
    }
}

void LiveBuffer::setCapacity(std::size_t c) {
    if (c == capacity_) return;
    capacity_ = c;
    // Room for the trim's slack at once: no reallocation (a copy of everything) mid-stream.
    const std::size_t room = c + c / 4 + kBlock;
    if (room <= t_.capacity()) return;
    t_.reserve(room);
    for (auto& ch : ch_)
        ch.reserve(room);
}

void LiveBuffer::clear() {
    t_.clear();
    block_time_.clear();
    for (auto& c : ch_)
        c.clear();
    for (Blocks& b : blocks_)
        b = Blocks{};
    total_ = 0;
}

std::span<const double> LiveBuffer::since(std::size_t channel, double t0) const {
    const auto it = std::lower_bound(t_.begin(), t_.end(), t0);
    const auto i = static_cast<std::size_t>(it - t_.begin());
    return std::span<const double>(ch_[channel]).subspan(i);
}

QList<QPointF> LiveBuffer::points(std::size_t channel, double t0, double t1, int pixels,
                                  double scale) const {
    const Blocks& b = blocks_[channel];
    BlockIndex index{kBlock, block_time_, b.min, b.max, b.imin, b.imax};
    return decimate_buffer(t_, ch_[channel], index, t0, t1, pixels, scale);
}

LiveBuffer::Stats LiveBuffer::stats(std::size_t channel, double t0) const {
    Stats s;
    const auto first =
        static_cast<std::size_t>(std::lower_bound(t_.begin(), t_.end(), t0) - t_.begin());
    const std::vector<double>& y = ch_[channel];
    const Blocks& b = blocks_[channel];
    double n = 0.0, mean = 0.0, m2 = 0.0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    // Chan et al.: two sets' count, mean and M2 combined exactly (up to rounding).
    auto merge = [&](double nb, double mb, double m2b) {
        if (nb <= 0) return;
        const double total = n + nb, d = mb - mean;
        mean += d * nb / total;
        m2 += m2b + d * d * n * nb / total;
        n = total;
    };
    const std::size_t whole = (first + kBlock - 1) / kBlock;  // the first whole block
    const std::size_t head_end = std::min(y.size(), whole * kBlock);
    for (std::size_t i = first; i < head_end; ++i)  // the partial block's samples, one by one
        if (const double v = y[i]; std::isfinite(v)) {
            merge(1.0, v, 0.0);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    for (std::size_t k = whole; k < b.min.size(); ++k) {
        merge(b.count[k], b.mean[k], b.m2[k]);
        lo = std::min(lo, b.min[k]);
        hi = std::max(hi, b.max[k]);
    }
    s.count = static_cast<std::size_t>(n);
    if (s.count == 0) return s;
    s.mean = mean;
    s.stddev = s.count > 1 ? std::sqrt(std::max(0.0, m2 / (n - 1.0))) : 0.0;
    s.min = lo;
    s.max = hi;
    return s;
}

}  // namespace imuwb::ui
