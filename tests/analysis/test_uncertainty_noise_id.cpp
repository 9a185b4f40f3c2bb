// Lag-1 autocorrelation noise identification on synthetic power-law noise (Riley & Greenhall
// 2004). Each series comes from a seeded generator; the expected alpha is the one the series is
// built to have. For N = 4096 the lag-1 estimates scatter by ~1/sqrt(N/m) = 0.016 .. 0.06 around
// their theoretical values, while the decision boundaries (delta = +-0.25 around the theoretical
// delta) are >= 0.25 away, so the identification is not a coin toss for these seeds.
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/uncertainty.hpp"

namespace ia = imuwb::analysis;
using ia::InputKind;

namespace {

// Standard normal samples from mt19937_64 (portable) by Box-Muller.
std::vector<double> white(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; i += 2) {
        const double r = std::sqrt(-2.0 * std::log(uniform()));
        const double t = 2.0 * std::numbers::pi * uniform();
        v[i] = r * std::cos(t);
        if (i + 1 < n) v[i + 1] = r * std::sin(t);
    }
    return v;
}

std::vector<double> cumsum(const std::vector<double>& v) {
    std::vector<double> out(v.size());
    double s = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = s += v[i];
    return out;
}

std::vector<double> diff(const std::vector<double>& v) {
    std::vector<double> out;
    for (std::size_t i = 1; i < v.size(); ++i)
        out.push_back(v[i] - v[i - 1]);
    return out;
}

// Flicker noise (S ~ 1/f) by fractional integration of white noise, Kasdin & Walter (1992):
// h_0 = 1, h_k = h_{k-1} (k - 1 + d) / k with d = 1/2.
std::vector<double> flicker(std::size_t n, std::uint64_t seed) {
    const std::vector<double> w = white(n, seed);
    std::vector<double> h(n);
    h[0] = 1.0;
    for (std::size_t k = 1; k < n; ++k)
        h[k] = h[k - 1] * (static_cast<double>(k) - 0.5) / k;
    std::vector<double> out(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (std::size_t k = 0; k <= i; ++k)
            s += h[k] * w[i - k];
        out[i] = s;
    }
    return out;
}

constexpr std::size_t kN = 4096;

void expect_alpha(const std::vector<double>& data, InputKind input, int dmax, int want,
                  const char* what) {
    for (std::int64_t m : {1, 2, 4, 8, 16, 32}) {
        const ia::NoiseId id = ia::identify_noise_lag1(data, input, m, dmax);
        ASSERT_TRUE(id.known) << what << " m = " << m;
        EXPECT_EQ(id.alpha, want) << what << " m = " << m;
    }
}

}  // namespace

TEST(NoiseIdLag1, RateWhiteFmIsAlpha0) {
    expect_alpha(white(kN, 1), InputKind::Rate, 2, 0, "white FM (rate)");
}

TEST(NoiseIdLag1, RateRandomWalkFmIsAlphaMinus2) {
    expect_alpha(cumsum(white(kN, 2)), InputKind::Rate, 2, -2, "random-walk FM (rate)");
}

TEST(NoiseIdLag1, RateWhitePmIsAlpha2) {
    // White PM in rate form: first differences of white phase. Block means telescope to
    // differences of the decimated phase, so the series is white PM at every m.
    expect_alpha(diff(white(kN + 1, 3)), InputKind::Rate, 2, 2, "white PM (rate)");
}

TEST(NoiseIdLag1, RateFlickerFmIsAlphaMinus1) {
    const std::vector<double> y = flicker(kN, 4);
    for (std::int64_t m : {1, 2, 4, 8}) {
        const ia::NoiseId id = ia::identify_noise_lag1(y, InputKind::Rate, m, 2);
        ASSERT_TRUE(id.known);
        EXPECT_EQ(id.alpha, -1) << "flicker FM m = " << m;
    }
}

TEST(NoiseIdLag1, PhaseInput) {
    expect_alpha(white(kN, 5), InputKind::Phase, 2, 2, "white PM (phase)");
    expect_alpha(cumsum(white(kN, 6)), InputKind::Phase, 2, 0, "white FM (phase)");
    expect_alpha(cumsum(cumsum(white(kN, 7))), InputKind::Phase, 2, -2, "RW FM (phase)");
}

TEST(NoiseIdLag1, HadamardReachesAlphaMinus4) {
    // Random run FM (alpha -4): rate = doubly integrated white noise. dmax = 3 identifies it;
    // with the Allan family's dmax = 2 it is reported at the family's limit, -2.
    const std::vector<double> y = cumsum(cumsum(white(kN, 8)));
    EXPECT_EQ(ia::identify_noise_lag1(y, InputKind::Rate, 4, 3).alpha, -4);
    EXPECT_EQ(ia::identify_noise_lag1(y, InputKind::Rate, 4, 2).alpha, -2);
    const std::vector<double> fw = cumsum(white(kN, 9));  // alpha -2 with either dmax
    EXPECT_EQ(ia::identify_noise_lag1(fw, InputKind::Rate, 4, 3).alpha, -2);
}

TEST(NoiseIdLag1, TooFewPointsIsUnknown) {
    const std::vector<double> y = white(300, 10);
    EXPECT_TRUE(ia::identify_noise_lag1(y, InputKind::Rate, 10, 2).known);    // 30 blocks
    EXPECT_FALSE(ia::identify_noise_lag1(y, InputKind::Rate, 11, 2).known);   // 27 blocks
    EXPECT_TRUE(ia::identify_noise_lag1(y, InputKind::Phase, 10, 2).known);   // 30 points
    EXPECT_FALSE(ia::identify_noise_lag1(y, InputKind::Phase, 11, 2).known);  // 28 points
    EXPECT_FALSE(ia::identify_noise_lag1({}, InputKind::Rate, 1, 2).known);
    EXPECT_FALSE(ia::identify_noise_lag1(y, InputKind::Rate, 0, 2).known);
}

TEST(NoiseIdLag1, DegenerateDataIsUnknownNotNan) {
    const std::vector<double> constant(1000, 3.0);
    const ia::NoiseId c = ia::identify_noise_lag1(constant, InputKind::Rate, 1, 2);
    EXPECT_FALSE(c.known);
    EXPECT_EQ(c.alpha, 0);
    std::vector<double> y = white(1000, 11);
    y[500] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(ia::identify_noise_lag1(y, InputKind::Rate, 1, 2).known);
    // A linear ramp is removed by the detrending: nothing left, unknown.
    std::vector<double> ramp(997);
    for (std::size_t i = 0; i < ramp.size(); ++i)
        ramp[i] = 0.1 + 0.37 * static_cast<double>(i);
    EXPECT_FALSE(ia::identify_noise_lag1(ramp, InputKind::Rate, 1, 2).known);
    std::vector<double> parabola(997);
    for (std::size_t i = 0; i < parabola.size(); ++i) {
        const auto t = static_cast<double>(i);
        parabola[i] = 3.0 - 0.1 * t + 0.013 * t * t;
    }
    EXPECT_FALSE(ia::identify_noise_lag1(parabola, InputKind::Phase, 1, 2).known);
    // An alternating series (r1 = -1) must not divide by zero.
    std::vector<double> alt(1000);
    for (std::size_t i = 0; i < alt.size(); ++i)
        alt[i] = (i % 2 == 0) ? 1.0 : -1.0;
    const ia::NoiseId a = ia::identify_noise_lag1(alt, InputKind::Rate, 1, 2);
    EXPECT_TRUE(a.known);
    EXPECT_EQ(a.alpha, 2);
}

TEST(NoiseIdB1, TheoryKnownValues) {
    // Howe et al. 2000, Table 3, for M = 7 averages: white PM (mu = -2) (M^2 - 1) / (1.5 M (M -
    // 1)), white FM 1, flicker FM M ln M / (2 (M - 1) ln 2), RW FM M / 2.
    EXPECT_NEAR(ia::b1_theory(7, -2), 48.0 / 63.0, 1e-15);
    EXPECT_DOUBLE_EQ(ia::b1_theory(7, -1), 1.0);
    EXPECT_NEAR(ia::b1_theory(7, 0), 7.0 * std::log(7.0) / (12.0 * std::log(2.0)), 1e-15);
    EXPECT_DOUBLE_EQ(ia::b1_theory(7, 1), 3.5);
    EXPECT_DOUBLE_EQ(ia::b1_theory(7, 2), 7.0 * 8.0 / 6.0);
    EXPECT_TRUE(std::isnan(ia::b1_theory(1, 0)));
}

TEST(NoiseIdB1, BoundariesAndRn) {
    // M = 7: boundaries sqrt(B(-1) B(-2)) = 0.873, sqrt(B(0) B(-1)) = 1.280, sqrt(B(1) B(0))
    // = 2.394.
    EXPECT_EQ(ia::identify_noise_b1(1.0, 7, 0.5, 1000, 2).alpha, 0);
    EXPECT_EQ(ia::identify_noise_b1(1.5, 7, 0.5, 1000, 2).alpha, -1);
    EXPECT_EQ(ia::identify_noise_b1(3.0, 7, 0.5, 1000, 2).alpha, -2);
    // Steeper than RW FM: -3 for the Hadamard family, held at -2 for the Allan family.
    EXPECT_EQ(ia::identify_noise_b1(20.0, 7, 0.5, 1000, 3).alpha, -3);
    EXPECT_EQ(ia::identify_noise_b1(20.0, 7, 0.5, 1000, 2).alpha, -2);
    // Under white FM: R(n) = MVAR / AVAR is 1/m for white PM, 0.134 for flicker PM at m = 1000
    // and 1/2 for white FM (which B1 of a few averages can put under its boundary): the
    // boundaries are 0.0116 and 0.259.
    EXPECT_EQ(ia::identify_noise_b1(0.5, 7, 0.001, 1000, 2).alpha, 2);
    EXPECT_EQ(ia::identify_noise_b1(0.5, 7, 0.05, 1000, 2).alpha, 1);
    EXPECT_EQ(ia::identify_noise_b1(0.5, 7, 0.45, 1000, 2).alpha, 0);
    EXPECT_FALSE(ia::identify_noise_b1(0.5, 7, NAN, 1000, 2).known);
    EXPECT_FALSE(ia::identify_noise_b1(1.0, 1, 0.5, 1000, 2).known);
    EXPECT_FALSE(ia::identify_noise_b1(NAN, 7, 0.5, 1000, 2).known);
}

// b1_needs_rn says where identify_noise_b1 reads R(n): everywhere else any rn (NaN included)
// gives the same identification, so the MVAR pass that R(n) costs can be left out there.
TEST(NoiseIdB1, NeedsRnExactlyWhereRnChangesTheCall) {
    std::size_t needed = 0, not_needed = 0;
    for (const std::int64_t M : {2, 3, 5, 9, 17, 29}) {
        for (double b1 = 0.05; b1 < 40.0; b1 *= 1.07) {
            const bool needs = imuwb::analysis::b1_needs_rn(b1, M, 1000, 2);
            const auto base = imuwb::analysis::identify_noise_b1(b1, M, NAN, 1000, 2);
            bool changes = false;
            for (const double rn : {1e-4, 2e-3, 0.05, 0.3, 0.5, 2.0}) {
                const auto id = imuwb::analysis::identify_noise_b1(b1, M, rn, 1000, 2);
                changes = changes || id.alpha != base.alpha || id.known != base.known;
            }
            EXPECT_EQ(needs, changes) << "M " << M << " b1 " << b1;
            (needs ? needed : not_needed) += 1;
        }
    }
    EXPECT_GT(needed, 10u);  // both sides of the rule were tried
    EXPECT_GT(not_needed, 10u);
    EXPECT_FALSE(imuwb::analysis::b1_needs_rn(NAN, 5, 1000, 2));
    EXPECT_FALSE(imuwb::analysis::b1_needs_rn(0.1, 1, 1000, 2));
}
