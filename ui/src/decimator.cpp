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

template <typename MinMax>
QList<QPointF> decimate(std::span<const double> t, Samples y, double t0, double t1, int pixels,
                        double scale, MinMax&& min_max, bool extremes_only = false) {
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
        const double edge = (p == pixels - 1) ? kInf : t0 + dt * (p + 1);
        const auto it = std::lower_bound(t.begin() + static_cast<std::ptrdiff_t>(begin),
                                         t.begin() + static_cast<std::ptrdiff_t>(i1), edge);
        const std::size_t end = static_cast<std::size_t>(it - t.begin());
        emit_column(t, y, begin, end, scale, min_max, out, extremes_only);
        begin = end;
    }
    return out;
}

}  // namespace

Decimator::Decimator(std::span<const double> time, Samples values)
    : time_(time), values_(values.subspan(0, std::min(values.size(), time.size()))) {
    time_ = time_.first(values_.size());
    const std::size_t blocks = (values_.size() + kBlock - 1) / kBlock;
    block_min_.assign(blocks, kInf);
    block_max_.assign(blocks, -kInf);
    block_imin_.assign(blocks, 0);
    block_imax_.assign(blocks, 0);
    long double sum = 0.0L;
    std::size_t finite = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t i0 = b * kBlock, i1 = std::min(values_.size(), i0 + kBlock);
        block_imin_[b] = block_imax_[b] = i0;
        scan(values_, i0, i1, block_min_[b], block_max_[b], block_imin_[b], block_imax_[b]);
        double s = 0.0;  // a block's sum in double, the blocks' in long double
        for (std::size_t i = i0; i < i1; ++i)
            if (const double v = values_[i]; std::isfinite(v)) {
                s += v;
                ++finite;
            }
        sum += s;
    }
    if (finite) mean_ = static_cast<double>(sum / static_cast<long double>(finite));
}

void Decimator::min_max(std::size_t i0, std::size_t i1, double& lo, double& hi, std::size_t& ilo,
                        std::size_t& ihi) const {
    const std::size_t b0 = (i0 + kBlock - 1) / kBlock, b1 = i1 / kBlock;
    if (b0 >= b1) {
        scan(values_, i0, i1, lo, hi, ilo, ihi);
        return;
    }
    scan(values_, i0, b0 * kBlock, lo, hi, ilo, ihi);
    for (std::size_t b = b0; b < b1; ++b) {
        if (block_min_[b] < lo) {
            lo = block_min_[b];
            ilo = block_imin_[b];
        }
        if (block_max_[b] > hi) {
            hi = block_max_[b];
            ihi = block_imax_[b];
        }
    }
    scan(values_, b1 * kBlock, i1, lo, hi, ilo, ihi);
}

QList<QPointF> Decimator::points(double t0, double t1, int pixels, double scale,
                                 bool extremes_only) const {
    return decimate(
        time_, values_, t0, t1, pixels, scale,
        [this](std::size_t a, std::size_t b, double& lo, double& hi, std::size_t& ilo,
               std::size_t& ihi) { min_max(a, b, lo, hi, ilo, ihi); },
        extremes_only);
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
        extremes_only);
}

}  // namespace imuwb::ui
