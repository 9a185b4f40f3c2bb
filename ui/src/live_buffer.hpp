#pragma once
// The samples of the live view: the last `capacity` samples of every displayed channel, in
// contiguous arrays (trimmed from the front in chunks, so spans stay valid between trims), on
// host time in seconds since the first sample. Beside the samples, per block of
// Decimator::kBlock samples of each channel, its extremes and its count, mean and M2 (kept as the
// samples arrive), so that a frame of an hour at 800 Hz (2.9 million samples a channel) reads a
// few thousand blocks instead of every sample: the plots' decimation and the window's statistics.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "decimator.hpp"
#include "imuwb/link/types.hpp"

namespace imuwb::ui {

class LiveBuffer {
  public:
    // Channel order: gyro x y z, accel x y z, mag x y z, yaw pitch roll (SI: rad/s, m/s^2, T, rad).
    static constexpr std::size_t kChannels = 12;
    static constexpr std::size_t kBlock = Decimator::kBlock;

    explicit LiveBuffer(std::size_t capacity = 800000) { setCapacity(capacity); }

    void append(const link::LiveSample& s);
    void clear();
    // At least `c` samples are kept (the window times the rate: LivePage sets it).
    void setCapacity(std::size_t c);
    std::size_t capacity() const noexcept { return capacity_; }

    std::size_t size() const noexcept { return t_.size(); }
    std::uint64_t total() const noexcept { return total_; }  // samples ever appended
    // The absolute index (counted since the last clear) of the oldest sample held.
    std::uint64_t firstIndex() const noexcept { return total_ - t_.size(); }
    double latest() const noexcept { return t_.empty() ? 0.0 : t_.back(); }
    std::span<const double> time() const noexcept { return t_; }
    std::span<const double> channel(std::size_t i) const noexcept { return ch_[i]; }
    // The samples with time >= t0 of one channel (for statistics and histograms).
    std::span<const double> since(std::size_t channel, double t0) const;

    // Channel i's points for [t0, t1] over `pixels` columns, by the decimator's rule (min and
    // max of each column in time order, from the blocks when a column holds two or more).
    QList<QPointF> points(std::size_t channel, double t0, double t1, int pixels,
                          double scale = 1.0) const;
    // Count, mean, standard deviation (n - 1), min and max of the finite samples with time >= t0,
    // from the blocks (Chan's combination of their means and M2) and the samples of the first,
    // partial one.
    struct Stats {
        std::size_t count = 0;
        double mean = 0.0, stddev = 0.0, min = 0.0, max = 0.0;
    };
    Stats stats(std::size_t channel, double t0) const;

  private:
    struct Blocks {  // one entry per kBlock samples (the last one filling)
        std::vector<double> min, max, mean, m2;
        std::vector<std::uint32_t> count;
        std::vector<std::uint16_t> imin, imax;  // offsets in the block
    };
    void add(std::size_t channel, double v);
    void trim();

    std::size_t capacity_ = 0;
    std::vector<double> t_;
    std::vector<double> block_time_;  // the time of each block's first sample
    std::array<std::vector<double>, kChannels> ch_;
    std::array<Blocks, kChannels> blocks_;
    std::int64_t t0_ns_ = 0;
    std::uint64_t total_ = 0;
};

}  // namespace imuwb::ui
