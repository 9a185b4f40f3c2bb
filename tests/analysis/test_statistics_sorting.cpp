// sorted_finite against a plain filter + std::sort, and the sort-once entry points (compute_stats
// with a presorted span, make_histogram_sorted) against the plain ones.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/statistics.hpp"

namespace a = imuwb::analysis;

namespace {

std::vector<double> reference_sorted(const std::vector<double>& v) {
    std::vector<double> out;
    for (double x : v)
        if (std::isfinite(x)) out.push_back(x);
    std::sort(out.begin(), out.end());
    return out;
}

void expect_same_values(const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i)
        ASSERT_EQ(got[i], want[i]) << "index " << i;
}

}  // namespace

TEST(SortedFinite, DropsNonFiniteAndSortsMixedSignsAndMagnitudes) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> v;
    for (int i = 0; i < 100000; ++i)
        v.push_back(g(rng) * std::pow(10.0, (i % 41) - 20));
    v.insert(v.end(),
             {0.0, -0.0, std::numeric_limits<double>::denorm_min(),
              -std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
              std::numeric_limits<double>::lowest(), std::numeric_limits<double>::quiet_NaN(),
              std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
    expect_same_values(a::sorted_finite(v), reference_sorted(v));
}

TEST(SortedFinite, QuantizedSensorValuesWithManyDuplicates) {
    // A VN-100 prints gyro to 1e-6 rad/s: few distinct values, many repeats, one sign mostly.
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(-0.0021, 0.0005);
    std::vector<double> v(50000);
    for (double& x : v)
        x = std::round(g(rng) * 1e6) / 1e6;
    expect_same_values(a::sorted_finite(v), reference_sorted(v));
}

TEST(SortedFinite, SmallInputs) {
    const std::vector<double> v = {3.0, -1.0, std::nan(""), 2.0, -7.5};
    expect_same_values(a::sorted_finite(v), reference_sorted(v));
}

TEST(SortOnce, PresortedEntryPointsGiveTheSameStatisticsAndHistogram) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(9.81, 0.02);
    std::vector<double> v(20000);
    for (double& x : v)
        x = g(rng);
    const std::vector<double> sorted = a::sorted_finite(v);
    const a::ChannelStats plain = a::compute_stats(v);
    const a::ChannelStats once = a::compute_stats(v, sorted);
    EXPECT_EQ(plain.mean, once.mean);
    EXPECT_EQ(plain.median, once.median);
    EXPECT_EQ(plain.q1, once.q1);
    EXPECT_EQ(plain.q3, once.q3);
    EXPECT_EQ(plain.anderson_darling, once.anderson_darling);
    const a::Histogram h1 = a::make_histogram(v);
    const a::Histogram h2 = a::make_histogram_sorted(sorted);
    EXPECT_EQ(h1.counts, h2.counts);
    EXPECT_EQ(h1.lo, h2.lo);
    EXPECT_EQ(h1.width, h2.width);
}

// Float32 columns (session/column.hpp) sort as floats: the same order and values as std::sort,
// and the statistics from the float-sorted copy equal those from a double-sorted one.
TEST(SortedFinite, FloatSamplesSortAsFloatsWithTheSameStatistics) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<float> v;
    for (int i = 0; i < 60000; ++i)
        v.push_back(static_cast<float>(g(rng) * std::pow(10.0, (i % 21) - 10)));
    v.insert(v.end(),
             {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(),
              -std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max(),
              std::numeric_limits<float>::lowest(), std::numeric_limits<float>::quiet_NaN(),
              std::numeric_limits<float>::infinity()});
    const std::vector<float> got = a::sorted_finite_f32(v);
    std::vector<float> want;
    for (float x : v)
        if (std::isfinite(x)) want.push_back(x);
    std::sort(want.begin(), want.end());
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i)
        ASSERT_EQ(got[i], want[i]) << "index " << i;
    const std::vector<float> small = a::sorted_finite_f32(std::vector<float>{2.0f, -1.0f, NAN});
    EXPECT_EQ(small, (std::vector<float>{-1.0f, 2.0f}));

    const std::vector<double> as_double(v.begin(), v.end());
    const imuwb::Samples fs = std::span<const float>(v);
    const auto from_float = a::compute_stats(fs, std::span<const float>(got), {});
    const auto from_double = a::compute_stats(as_double, a::sorted_finite(as_double), {});
    EXPECT_EQ(from_float.median, from_double.median);
    EXPECT_EQ(from_float.q1, from_double.q1);
    EXPECT_EQ(from_float.mean, from_double.mean);
    EXPECT_EQ(from_float.stddev, from_double.stddev);
}
