// Histograms: bin rules, counts, fitted normal curve (statistics.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/statistics.hpp"

namespace ia = imuwb::analysis;

namespace {

std::uint64_t total(const ia::Histogram& h) {
    return std::accumulate(h.counts.begin(), h.counts.end(), std::uint64_t{0});
}

double phi(double z) {
    return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace

TEST(Histogram, FreedmanDiaconisWidthFormula) {
    // h = 2 IQR / n^(1/3): IQR 3, n = 1000 -> 0.6.
    EXPECT_DOUBLE_EQ(ia::freedman_diaconis_width(3.0, 1000), 0.6);
    EXPECT_EQ(ia::freedman_diaconis_width(3.0, 0), 0.0);
}

TEST(Histogram, FreedmanDiaconisOnOneToHundred) {
    // 1..100: IQR = 75.25 - 25.75 = 49.5 (type 7), h = 99 / cbrt(100) = 21.33;
    // bins = ceil(99 / h) = ceil(cbrt(100)) = 5, each 99 / 5 = 19.8 wide.
    std::vector<double> x(100);
    for (int i = 0; i < 100; ++i)
        x[static_cast<std::size_t>(i)] = i + 1;
    const ia::Histogram h = ia::make_histogram(x);
    EXPECT_EQ(h.rule, ia::BinRule::FreedmanDiaconis);
    ASSERT_EQ(h.bins(), 5u);
    EXPECT_DOUBLE_EQ(h.lo, 1.0);
    EXPECT_DOUBLE_EQ(h.width, 19.8);
    // Bin i holds the integers in [1 + 19.8 i, 1 + 19.8 (i+1)), the last one closed: 20, 20,
    // 20, 20, 20.
    for (std::size_t i = 0; i < 5; ++i)
        EXPECT_EQ(h.counts[i], 20u) << i;
    EXPECT_EQ(total(h), 100u);
    EXPECT_TRUE(h.note.empty());
}

TEST(Histogram, ZeroIqrFallsBackToScott) {
    // 80 zeros and 1..20: q1 = q3 = 0 (type 7 at h = 24.75 and 74.25) -> Scott:
    // h = 3.49 s / cbrt(100).
    std::vector<double> x(80, 0.0);
    for (int i = 1; i <= 20; ++i)
        x.push_back(i);
    ia::HistogramOptions o;
    o.snap_to_quantum = false;  // integers: would snap (tested below)
    const ia::Histogram h = ia::make_histogram(x, o);
    EXPECT_EQ(h.rule, ia::BinRule::Scott);
    EXPECT_FALSE(h.note.empty());
    const ia::ChannelStats s = ia::compute_stats(x);
    const double width = 3.49 * s.stddev / std::cbrt(100.0);
    EXPECT_EQ(h.bins(), static_cast<std::size_t>(std::ceil(20.0 / width)));
    EXPECT_EQ(total(h), 100u);
    EXPECT_GE(h.counts[0], 80u);
}

TEST(Histogram, QuantizedValuesSnapToTheirGrid) {
    // Text logs print 3 decimals: 5000 values k * 0.001 spread uniformly over 9.8 +- 0.007.
    // Freedman-Diaconis asks for h = 2 IQR / cbrt(5000) ~ 2 * 0.007 / 17.1 = 0.0008 < 0.001,
    // which leaves some bins empty; snapped, every bin spans a whole number of grid steps and the
    // grid values sit at the bin centres.
    std::vector<double> x;
    for (int i = 0; i < 5000; ++i) {
        const double u = std::sin(i * 12.9898) * 43758.5453;
        const double noise = std::round(((u - std::floor(u)) - 0.5) * 0.014 / 0.001);  // steps
        x.push_back((9800.0 + noise) / 1000.0);  // printed as %.3f
    }
    const ia::Histogram h = ia::make_histogram(x);
    EXPECT_NEAR(h.quantum, 0.001, 1e-12);
    EXPECT_FALSE(h.note.empty());
    const double steps = h.width / 0.001;
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
    EXPECT_GE(std::round(steps), 1.0);
    for (std::size_t i = 0; i < h.bins(); ++i)
        EXPECT_GT(h.counts[i], 0u) << "bin " << i;
    EXPECT_EQ(total(h), 5000u);
    // Each value is half a step from the edges around it or more: no value sits on an edge.
    for (double v : x) {
        const double t = (v - h.lo) / 0.001;
        EXPECT_NEAR(t - std::floor(t), 0.5, 1e-6);
    }
    // Not snapped on request, or for a fixed bin count.
    ia::HistogramOptions off;
    off.snap_to_quantum = false;
    const ia::Histogram raw = ia::make_histogram(x, off);
    EXPECT_EQ(raw.quantum, 0.0);
    EXPECT_LT(raw.width, 0.001);
    EXPECT_NE(std::find(raw.counts.begin(), raw.counts.end(), 0u), raw.counts.end());
    ia::HistogramOptions fixed;
    fixed.bins = 10;
    EXPECT_EQ(ia::make_histogram(x, fixed).quantum, 0.0);
}

TEST(Histogram, RequestedBinsAndSturges) {
    std::vector<double> x(1000);
    for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = std::sin(0.01 * static_cast<double>(i));
    ia::HistogramOptions fixed;
    fixed.bins = 7;
    const ia::Histogram h = ia::make_histogram(x, fixed);
    EXPECT_EQ(h.rule, ia::BinRule::Fixed);
    EXPECT_EQ(h.bins(), 7u);
    EXPECT_EQ(total(h), 1000u);
    ia::HistogramOptions sturges;
    sturges.rule = ia::BinRule::Sturges;
    const ia::Histogram hs = ia::make_histogram(x, sturges);
    EXPECT_EQ(hs.rule, ia::BinRule::Sturges);
    EXPECT_EQ(hs.bins(), 11u);  // ceil(log2 1000) + 1 = 10 + 1
}

// A fixed bin count is binned without sorting (the live view's hour of samples): the same
// bins, counts and normal curve as the sorted path, NaNs skipped alike.
TEST(Histogram, FixedBinsUnsortedMatchTheSortedPath) {
    std::vector<double> x(50001);
    std::uint64_t s = 42;
    for (auto& v : x) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        v = 1e-3 * (static_cast<double>(s >> 11) * 0x1p-53 - 0.3);
    }
    x[17] = std::numeric_limits<double>::quiet_NaN();
    x[4000] = 5e-3;  // the maximum lands in the last bin
    ia::HistogramOptions o;
    o.bins = 40;
    const ia::Histogram fast = ia::make_histogram(x, o);
    std::vector<double> sorted;
    for (double v : x)
        if (std::isfinite(v)) sorted.push_back(v);
    std::sort(sorted.begin(), sorted.end());
    const ia::Histogram ref = ia::make_histogram_sorted(sorted, o);
    ASSERT_EQ(fast.bins(), 40u);
    EXPECT_EQ(fast.rule, ref.rule);
    EXPECT_EQ(fast.count, ref.count);
    EXPECT_EQ(fast.lo, ref.lo);
    EXPECT_EQ(fast.width, ref.width);
    EXPECT_EQ(fast.counts, ref.counts);
    EXPECT_EQ(total(fast), 50000u);
    ASSERT_EQ(fast.normal_expected.size(), ref.normal_expected.size());
    for (std::size_t i = 0; i < fast.bins(); ++i)
        EXPECT_NEAR(fast.normal_expected[i], ref.normal_expected[i],
                    1e-9 * std::max(1.0, ref.normal_expected[i]))
            << i;
}

TEST(Histogram, CapIsReported) {
    // 999 values in [0, 1e-6] and one at 1: FD asks for ~1e7 bins.
    std::vector<double> x(999);
    for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = 1e-9 * static_cast<double>(i);
    x.push_back(1.0);
    ia::HistogramOptions o;
    o.max_bins = 500;
    const ia::Histogram h = ia::make_histogram(x, o);
    EXPECT_TRUE(h.capped);
    EXPECT_EQ(h.bins(), 500u);
    EXPECT_FALSE(h.note.empty());
    EXPECT_EQ(total(h), 1000u);
    EXPECT_EQ(h.counts.back(), 1u);
}

TEST(Histogram, EveryValueLandsInItsBin) {
    std::vector<double> x;
    for (int i = 0; i < 997; ++i)
        x.push_back(std::fmod(i * 0.6180339887, 1.0) * 3.0 - 1.0);
    const ia::Histogram h = ia::make_histogram(x);
    std::vector<std::uint64_t> recount(h.bins(), 0);
    for (double v : x) {
        std::size_t i = 0;
        while (i + 1 < h.bins() && v >= h.edge(i + 1))
            ++i;
        ++recount[i];
    }
    EXPECT_EQ(recount, h.counts);
}

TEST(Histogram, NormalCurveExpectedCounts) {
    std::vector<double> x;
    for (int i = 0; i < 500; ++i)
        x.push_back(std::sin(i * 1.3) + 0.2 * std::cos(i * 0.7));
    const ia::Histogram h = ia::make_histogram(x);
    const ia::ChannelStats s = ia::compute_stats(x);
    ASSERT_EQ(h.normal_expected.size(), h.bins());
    EXPECT_NEAR(h.mean, s.mean, 1e-15);  // summed in another order (sorted)
    EXPECT_NEAR(h.stddev, s.stddev, 1e-15);
    double sum = 0.0;
    for (std::size_t i = 0; i < h.bins(); ++i) {
        const double want = 500.0 * (phi((h.edge(i + 1) - s.mean) / s.stddev) -
                                     phi((h.edge(i) - s.mean) / s.stddev));
        EXPECT_NEAR(h.normal_expected[i], want, 1e-9) << i;
        sum += h.normal_expected[i];
    }
    // The curve covers [min, max] only: its total is 500 (Phi(zmax) - Phi(zmin)).
    const double covered = phi((s.max - s.mean) / s.stddev) - phi((s.min - s.mean) / s.stddev);
    EXPECT_NEAR(sum, 500.0 * covered, 1e-9);
}

TEST(Histogram, DegenerateInputs) {
    const ia::Histogram empty = ia::make_histogram(std::vector<double>{});
    EXPECT_EQ(empty.bins(), 0u);
    EXPECT_EQ(empty.count, 0u);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const ia::Histogram nans = ia::make_histogram(std::vector<double>{nan, nan});
    EXPECT_EQ(nans.bins(), 0u);
    const ia::Histogram one = ia::make_histogram(std::vector<double>{4.0});
    EXPECT_EQ(one.rule, ia::BinRule::Single);
    ASSERT_EQ(one.bins(), 1u);
    EXPECT_EQ(one.counts[0], 1u);
    EXPECT_GT(one.width, 0.0);
    EXPECT_LT(one.edge(0), 4.0);
    EXPECT_GT(one.edge(1), 4.0);
    const ia::Histogram constant = ia::make_histogram(std::vector<double>(30, -9.8));
    ASSERT_EQ(constant.bins(), 1u);
    EXPECT_EQ(constant.counts[0], 30u);
    EXPECT_EQ(constant.normal_expected[0], 30.0);
    const ia::Histogram two = ia::make_histogram(std::vector<double>{0.0, nan, 1.0});
    EXPECT_EQ(two.count, 2u);
    EXPECT_EQ(total(two), 2u);
    const ia::Histogram huge = ia::make_histogram(std::vector<double>{-1.7e308, 1.7e308});
    EXPECT_EQ(huge.bins(), 0u);
    EXPECT_FALSE(huge.note.empty());
}
