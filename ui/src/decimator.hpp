#pragma once
// Display decimation of a long time series: for every pixel column of the visible time range the
// first, minimum, maximum and last sample (in time order), so that spikes are never lost and a
// line drawn through the points looks like the full-resolution trace. A min/max pyramid (levels
// of blocks of 256, 2048, 16384, ... samples, built once) keeps each redraw O(pixels * levels)
// instead of O(samples): a zoom or pan on a day-long record reads a few thousand blocks.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <QList>
#include <QPointF>

#include "imuwb/common/samples.hpp"

namespace imuwb::ui {

class Decimator {
  public:
    static constexpr std::size_t kBlock = 256;  // samples in a block of the first level
    static constexpr std::size_t kFanout = 8;   // blocks of a level in one of the next

    Decimator() = default;
    // `time` ascending (seconds), `values` the same length (NaN where a sample is missing).
    // Both must outlive the decimator (they are a loaded session's columns).
    Decimator(std::span<const double> time, Samples values);

    std::size_t size() const noexcept { return time_.size(); }
    // Mean of the finite values (NaN when there is none): the offset a plot can remove.
    double mean() const noexcept { return mean_; }
    // Points for [t0, t1] over `pixels` columns (at most 4 per column, plus the samples just
    // outside the range so that the line reaches the edges). `scale` multiplies every value
    // (unit conversion for display).
    QList<QPointF> points(double t0, double t1, int pixels, double scale = 1.0,
                          bool extremes_only = false) const;
    // Minimum and maximum finite value in [t0, t1]; false when there is none.
    bool range(double t0, double t1, double& lo, double& hi) const;

  private:
    // Exact minimum and maximum of samples [i0, i1) and where they are.
    void min_max(std::size_t i0, std::size_t i1, double& lo, double& hi, std::size_t& ilo,
                 std::size_t& ihi) const;
    // The same over blocks [b0, b1) of `level`.
    void blocks_min_max(std::size_t level, std::size_t b0, std::size_t b1, double& lo, double& hi,
                        std::size_t& ilo, std::size_t& ihi) const;

    struct Level {
        std::size_t block = 0;  // samples per block
        std::vector<double> min, max;
        std::vector<std::uint32_t> imin, imax;  // sample indices of the extremes
    };
    std::span<const double> time_;
    Samples values_;
    std::vector<Level> levels_;
    std::vector<double> block_time_;  // the time of each first-level block's first sample
    double mean_ = std::numeric_limits<double>::quiet_NaN();
};

// The same per-column rule for a small in-memory buffer (the live view): decimates `y` sampled at
// `t` into `pixels` columns over [t0, t1].
// `extremes_only`: 2 points a column (min and max in time order) instead of 4.
QList<QPointF> decimate_buffer(std::span<const double> t, std::span<const double> y, double t0,
                               double t1, int pixels, double scale = 1.0,
                               bool extremes_only = false);

// One level of blocks over a buffer that grows (the live view's): per `block` samples, the time
// of the first, the extremes and their offsets in the block.
struct BlockIndex {
    std::size_t block = Decimator::kBlock;
    std::span<const double> time;
    std::span<const double> min, max;
    std::span<const std::uint16_t> imin, imax;
};
// decimate_buffer's rule (2 points a column) reading whole blocks where a column holds two or
// more: a frame of millions of samples reads thousands of blocks.
QList<QPointF> decimate_buffer(std::span<const double> t, std::span<const double> y,
                               const BlockIndex& blocks, double t0, double t1, int pixels,
                               double scale = 1.0);

}  // namespace imuwb::ui
