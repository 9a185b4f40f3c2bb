#pragma once
// The samples of the live view: the last `capacity` samples of every displayed channel, in
// contiguous arrays (trimmed from the front in chunks, so spans stay valid between trims), on
// host time in seconds since the first sample.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "imuwb/link/types.hpp"

namespace imuwb::ui {

class LiveBuffer {
  public:
    // Channel order: gyro x y z, accel x y z, mag x y z, yaw pitch roll (SI: rad/s, m/s^2, T, rad).
    static constexpr std::size_t kChannels = 12;

    explicit LiveBuffer(std::size_t capacity = 800000) : capacity_(capacity) {}

    void append(const link::LiveSample& s);
    void clear();
    void setCapacity(std::size_t c) { capacity_ = c; }

    std::size_t size() const noexcept { return t_.size(); }
    std::uint64_t total() const noexcept { return total_; }  // samples ever appended
    double latest() const noexcept { return t_.empty() ? 0.0 : t_.back(); }
    std::span<const double> time() const noexcept { return t_; }
    std::span<const double> channel(std::size_t i) const noexcept { return ch_[i]; }
    // The samples with time >= t0 of one channel (for statistics and histograms).
    std::span<const double> since(std::size_t channel, double t0) const;

  private:
    std::size_t capacity_;
    std::vector<double> t_;
    std::array<std::vector<double>, kChannels> ch_;
    std::int64_t t0_ns_ = 0;
    std::uint64_t total_ = 0;
};

}  // namespace imuwb::ui
