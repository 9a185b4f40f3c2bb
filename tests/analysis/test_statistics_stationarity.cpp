// Where a "stationary" record is not (stationarity.hpp): seeded records with a known burst, a
// step and a slow drift, clean white noise that must not raise an alarm, and the shared MATLAB
// recording whose first 240 s are disturbed (issue 13).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/stationarity.hpp"

namespace ia = imuwb::analysis;

namespace {

constexpr double kRate = 100.0;
constexpr double kSigma = 1e-3;
// A disturbance is reported to within its own window (5 s), the window before a step (both
// sides of a step are suspect) and the settling margin of one window: 15 s.
constexpr double kEdgeTolS = 15.0;

struct Record {
    std::vector<double> t, a, b;
};

Record white(double seconds, std::uint64_t seed) {
    Record r;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, kSigma);
    const auto n = static_cast<std::size_t>(seconds * kRate);
    for (std::size_t i = 0; i < n; ++i) {
        r.t.push_back(static_cast<double>(i) / kRate);
        r.a.push_back(g(rng));
        r.b.push_back(9.81 + 10 * g(rng));
    }
    return r;
}

ia::Stationarity check(const Record& r) {
    return ia::find_stationary_range(r.t,
                                     {std::span<const double>(r.a), std::span<const double>(r.b)});
}

}  // namespace

TEST(Stationarity, CleanWhiteNoiseAndASlowDriftRaiseNoAlarm) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        Record r = white(3600.0, seed);
        // A temperature drift: 20 sigma over the hour, smooth.
        for (std::size_t i = 0; i < r.b.size(); ++i)
            r.b[i] += 20 * 10 * kSigma * r.t[i] / 3600.0;
        const auto s = check(r);
        ASSERT_TRUE(s.checked);
        EXPECT_TRUE(s.stationary) << "seed " << seed << ": " << s.text;
        EXPECT_NEAR(s.proposed_fraction, 1.0, 1e-9);
    }
}

TEST(Stationarity, ABurstAndAStepAreFoundAndTheLongestCleanPartProposed) {
    Record r = white(1800.0, 7);
    // Someone touches the unit at 300-320 s (a burst ten times the noise) and tilts it at 1200 s
    // (a step of 30 sigma in the accelerometer's mean).
    std::mt19937_64 rng(99);
    std::normal_distribution<double> g(0.0, 10 * kSigma);
    for (std::size_t i = 0; i < r.t.size(); ++i) {
        if (r.t[i] >= 300 && r.t[i] < 320) r.a[i] += g(rng);
        if (r.t[i] >= 1200) r.b[i] += 30 * 10 * kSigma;
    }
    const auto s = check(r);
    ASSERT_TRUE(s.checked);
    EXPECT_FALSE(s.stationary);
    ASSERT_EQ(s.disturbed.size(), 2u) << s.text;
    EXPECT_NEAR(s.disturbed[0].begin, 300.0, kEdgeTolS);
    EXPECT_NEAR(s.disturbed[0].end, 320.0, kEdgeTolS);
    EXPECT_NEAR(s.disturbed[1].begin, 1200.0, kEdgeTolS);
    // The longest clean part: from the burst to the step (880 s) beats 0-300 and 1200-1800.
    EXPECT_NEAR(s.proposed.begin, 320.0, kEdgeTolS);
    EXPECT_NEAR(s.proposed.end, 1200.0, kEdgeTolS);
    EXPECT_NE(s.text.find("not stationary at"), std::string::npos) << s.text;
}

TEST(Stationarity, ARecordTooShortToTellSaysSo) {
    const Record r = white(12.0, 3);
    const auto s = check(r);
    EXPECT_FALSE(s.checked);
    EXPECT_NE(s.text.find("too short"), std::string::npos) << s.text;
    EXPECT_EQ(s.proposed.begin, r.t.front());
    EXPECT_EQ(s.proposed.end, r.t.back());
}
