#include "decimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imuwb::ui {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Appends the first, min, max, last of [i0, i1) in time order (duplicates dropped).
template <typename MinMax>
void emit_column(std::span<const double> t, Samples y, std::size_t i0, std::size_t i1, double scale,
                 MinMax&& min_max, QList<QPointF>& out, bool extremes_only) {
    if (i0 >= i1) return;
    double lo = kInf, hi = -kInf;
    std::size_t ilo = i0, ihi = i0;
    min_max(i0, i1, lo, hi, ilo, ihi);
    if (!(lo <= hi)) return;  // no finite value in the column
    std::size_t idx[4] = {i0, std::min(ilo, ihi), std::max(ilo, ihi), i1 - 1};
    std::size_t last = std::numeric_limits<std::size_t>::max();
    for (std::size_t n = extremes_only ? 1 : 0; n < (extremes_only ? 3u : 4u); ++n) {
        const std::size_t k = idx[n];
        if (k == last || !std::isfinite(y[k])) continue;
        out.append(QPointF(t[k], y[k] * scale));
        last = k;
    }
}

void scan(Samples y, std::size_t i0, std::size_t i1, double& lo, double& hi, std::size_t& ilo,
          std::size_t& ihi) {
    for (std::size_t i = i0; i < i1; ++i) {
        const double v = y[i];
        if (v < lo) {
            lo = v;
            ilo = i;
        }
        if (v > hi) {
            hi = v;
            ihi = i;
        }
    }
}

std::pair<std::size_t, std::size_t> index_range(std::span<const double> t, double t0, double t1) {
    auto b = std::lower_bound(t.begin(), t.end(), t0);
    auto e = std::upper_bound(b, t.end(), t1);
    std::size_t i0 = static_cast<std::size_t>(b - t.begin());
    std::size_t i1 = static_cast<std::size_t>(e - t.begin());
    if (i0 > 0) --i0;         // one sample before, so the line reaches the left edge
    if (i1 < t.size()) ++i1;  // and one after
    return {i0, i1};
}

// `edge_of(begin, end, time)`: the first sample index in [begin, end) at or after `time` (a
// column's end), or a nearby block edge where the caller's columns are whole blocks.
template <typename MinMax, typename EdgeOf>
QList<QPointF> decimate(std::span<const double> t, Samples y, double t0, double t1, int pixels,
                        double scale, MinMax&& min_max, bool extremes_only, EdgeOf&& edge_of) {
    QList<QPointF> out;
    if (t.empty() || !(t1 > t0)) return out;
    pixels = std::max(pixels, 1);
    const auto [i0, i1] = index_range(t, t0, t1);
    const std::size_t n = i1 - i0;
    if (n <= static_cast<std::size_t>(pixels) * 4) {
        out.reserve(static_cast<qsizetype>(n));
        for (std::size_t i = i0; i < i1; ++i)
            if (std::isfinite(y[i])) out.append(QPointF(t[i], y[i] * scale));
        return out;
    }
    out.reserve(static_cast<qsizetype>(pixels) * 4 + 4);
    const double dt = (t1 - t0) / pixels;
    std::size_t begin = i0;
    for (int p = 0; p < pixels && begin < i1; ++p) {
        const std::size_t end = p == pixels - 1 ? i1 : edge_of(begin, i1, t0 + dt * (p + 1));
        emit_column(t, y, begin, end, scale, min_max, out, extremes_only);
        begin = end;
    }
    return out;
}

std::size_t exact_edge(std::span<const double> t, std::size_t begin, std::size_t end, double time) {
    const auto it = std::lower_bound(t.begin() + static_cast<std::ptrdiff_t>(begin),
                                     t.begin() + static_cast<std::ptrdiff_t>(end), time);
    return static_cast<std::size_t>(it - t.begin());
}

}  // namespace

Decimator::Decimator(std::span<const double> time, Samples values)
    : time_(time), values_(values.subspan(0, std::min(values.size(), time.size()))) {
    time_ = time_.first(values_.size());
    const std::size_t n = values_.size();
    // Indices are 32-bit (a block's extremes): past 4e9 samples only the exact scan is used.
    const bool indexable = n < std::numeric_limits<std::uint32_t>::max();
    long double sum = 0.0L;
    std::size_t finite = 0;
    if (indexable && n >= kBlock) {
        Level first;
        first.block = kBlock;
        const std::size_t blocks = (n + kBlock - 1) / kBlock;
        first.min.assign(blocks, kInf);
        first.max.assign(blocks, -kInf);
        first.imin.assign(blocks, 0);
        first.imax.assign(blocks, 0);
        block_time_.resize(blocks);
        for (std::size_t b = 0; b < blocks; ++b) {
            const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
            block_time_[b] = time_[i0];
            std::size_t ilo = i0, ihi = i0;
            scan(values_, i0, i1, first.min[b], first.max[b], ilo, ihi);
            first.imin[b] = static_cast<std::uint32_t>(ilo);
            first.imax[b] = static_cast<std::uint32_t>(ihi);
            double s = 0.0;  // a block's sum in double, the blocks' in long double
            for (std::size_t i = i0; i < i1; ++i)
                if (const double v = values_[i]; std::isfinite(v)) {
                    s += v;
                    ++finite;
                }
            sum += s;
        }
        levels_.push_back(std::move(first));
        // Each next level from the one below, until a level has fewer than kFanout blocks.
        while (levels_.back().min.size() >= 2 * kFanout) {
            const Level& below = levels_.back();
            Level up;
            up.block = below.block * kFanout;
            const std::size_t count = (below.min.size() + kFanout - 1) / kFanout;
            up.min.assign(count, kInf);
            up.max.assign(count, -kInf);
            up.imin.assign(count, 0);
            up.imax.assign(count, 0);
            for (std::size_t b = 0; b < count; ++b) {
                up.imin[b] = up.imax[b] = static_cast<std::uint32_t>(b * up.block);
                const std::size_t k1 = std::min(below.min.size(), (b + 1) * kFanout);
                for (std::size_t k = b * kFanout; k < k1; ++k) {
                    if (below.min[k] < up.min[b]) {
                        up.min[b] = below.min[k];
                        up.imin[b] = below.imin[k];
                    }
                    if (below.max[k] > up.max[b]) {
                        up.max[b] = below.max[k];
                        up.imax[b] = below.imax[k];
                    }
                }
            }
            levels_.push_back(std::move(up));
        }
    } else {
        for (std::size_t i = 0; i < n; ++i)
            if (const double v = values_[i]; std::isfinite(v)) {
                sum += v;
                ++finite;
            }
    }
    if (finite) mean_ = static_cast<double>(sum / static_cast<long double>(finite));
}

void Decimator::blocks_min_max(std::size_t level, std::size_t b0, std::size_t b1, double& lo,
                               double& hi, std::size_t& ilo, std::size_t& ihi) const {
    const Level& l = levels_[level];
    auto take = [&](std::size_t a, std::size_t b) {
        for (std::size_t k = a; k < b; ++k) {
            if (l.min[k] < lo) {
                lo = l.min[k];
                ilo = l.imin[k];
            }
            if (l.max[k] > hi) {
                hi = l.max[k];
                ihi = l.imax[k];
            }
        }
    };
    if (level + 1 < levels_.size() && b1 - b0 >= 2 * kFanout) {
        // Whole blocks of the next level in the middle, this level's at the two ends.
        const std::size_t c0 = (b0 + kFanout - 1) / kFanout, c1 = b1 / kFanout;
        take(b0, c0 * kFanout);
        blocks_min_max(level + 1, c0, c1, lo, hi, ilo, ihi);
        take(c1 * kFanout, b1);
        return;
    }
    take(b0, b1);
}

void Decimator::min_max(std::size_t i0, std::size_t i1, double& lo, double& hi, std::size_t& ilo,
                        std::size_t& ihi) const {
    const std::size_t b0 = (i0 + kBlock - 1) / kBlock, b1 = i1 / kBlock;
    if (levels_.empty() || b0 >= b1) {
        scan(values_, i0, i1, lo, hi, ilo, ihi);
        return;
    }
    scan(values_, i0, b0 * kBlock, lo, hi, ilo, ihi);
    blocks_min_max(0, b0, b1, lo, hi, ilo, ihi);
    scan(values_, b1 * kBlock, i1, lo, hi, ilo, ihi);
}

QList<QPointF> Decimator::points(double t0, double t1, int pixels, double scale,
                                 bool extremes_only) const {
    auto mm = [this](std::size_t a, std::size_t b, double& lo, double& hi, std::size_t& ilo,
                     std::size_t& ihi) { min_max(a, b, lo, hi, ilo, ihi); };
    // Zoomed out (two blocks or more a column): each column's end moves to the block edge at or
    // after it (less than half a column away), found among the blocks' start times (a small
    // array in cache, not a search through the whole time column), so that a column is whole
    // blocks of the pyramid and no sample is read but the extremes.
    const double span_s = time_.empty() ? 0.0 : time_.back() - time_.front();
    const double per_column =
        span_s > 0 ? static_cast<double>(time_.size()) * (t1 - t0) / (span_s * std::max(pixels, 1))
                   : 0.0;
    if (!block_time_.empty() && per_column >= 2.0 * kBlock)
        return decimate(time_, values_, t0, t1, pixels, scale, mm, extremes_only,
                        [this](std::size_t begin, std::size_t end, double time) {
                            const auto it =
                                std::lower_bound(block_time_.begin(), block_time_.end(), time);
                            const auto b = static_cast<std::size_t>(it - block_time_.begin());
                            return std::clamp(b * kBlock, begin, end);
                        });
    return decimate(time_, values_, t0, t1, pixels, scale, mm, extremes_only,
                    [this](std::size_t begin, std::size_t end, double time) {
                        return exact_edge(time_, begin, end, time);
                    });
}

bool Decimator::range(double t0, double t1, double& lo, double& hi) const {
    if (time_.empty()) return false;
    auto b = std::lower_bound(time_.begin(), time_.end(), t0);
    auto e = std::upper_bound(b, time_.end(), t1);
    lo = kInf;
    hi = -kInf;
    std::size_t ilo = 0, ihi = 0;
    min_max(static_cast<std::size_t>(b - time_.begin()),
            static_cast<std::size_t>(e - time_.begin()), lo, hi, ilo, ihi);
    return lo <= hi;
}

QList<QPointF> decimate_buffer(std::span<const double> t, std::span<const double> y, double t0,
                               double t1, int pixels, double scale, bool extremes_only) {
    const std::size_t n = std::min(t.size(), y.size());
    t = t.first(n);
    y = y.first(n);
    return decimate(
        t, y, t0, t1, pixels, scale,
        [y](std::size_t a, std::size_t b, double& lo, double& hi, std::size_t& ilo,
            std::size_t& ihi) { scan(y, a, b, lo, hi, ilo, ihi); },
        extremes_only,
        [t](std::size_t begin, std::size_t end, double time) {
            return exact_edge(t, begin, end, time);
        });
}

QList<QPointF> decimate_buffer(std::span<const double> t, std::span<const double> y,
                               const BlockIndex& bi, double t0, double t1, int pixels,
                               double scale) {
    const std::size_t n = std::min(t.size(), y.size());
    t = t.first(n);
    y = y.first(n);
    const std::size_t B = bi.block;
    const std::size_t blocks =
        std::min({bi.time.size(), bi.min.size(), bi.max.size(), bi.imin.size(), bi.imax.size()});
    // Blocks [0, whole) are complete; the last may be filling (its extremes so far are right).
    auto mm = [&](std::size_t a, std::size_t b, double& lo, double& hi, std::size_t& ilo,
                  std::size_t& ihi) {
        const std::size_t b0 = (a + B - 1) / B, b1 = std::min(b / B, blocks);
        if (b0 >= b1) {
            scan(y, a, b, lo, hi, ilo, ihi);
            return;
        }
        scan(y, a, b0 * B, lo, hi, ilo, ihi);
        for (std::size_t k = b0; k < b1; ++k) {
            if (bi.min[k] < lo) {
                lo = bi.min[k];
                ilo = k * B + bi.imin[k];
            }
            if (bi.max[k] > hi) {
                hi = bi.max[k];
                ihi = k * B + bi.imax[k];
            }
        }
        scan(y, b1 * B, b, lo, hi, ilo, ihi);
    };
    const double span_s = n > 1 ? t.back() - t.front() : 0.0;
    const double per_column =
        span_s > 0 ? static_cast<double>(n) * (t1 - t0) / (span_s * std::max(pixels, 1)) : 0.0;
    if (B > 1 && blocks > 0 && per_column >= 2.0 * static_cast<double>(B))
        return decimate(t, y, t0, t1, pixels, scale, mm, true,
                        [&](std::size_t begin, std::size_t end, double time) {
                            const auto times = bi.time.first(blocks);
                            const auto it = std::lower_bound(times.begin(), times.end(), time);
                            const auto k = static_cast<std::size_t>(it - times.begin());
                            return std::clamp(k * B, begin, end);
                        });
    return decimate(t, y, t0, t1, pixels, scale, mm, true,
                    [t](std::size_t begin, std::size_t end, double time) {
                        return exact_edge(t, begin, end, time);
                    });
}

}  // namespace imuwb::ui
