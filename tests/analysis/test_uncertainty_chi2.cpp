// Chi-square and normal quantiles, incomplete gamma function (special_functions.hpp,
// uncertainty.hpp). Known answers: printed tables, closed forms for 1 and 2 (and any even number
// of) degrees of freedom, and the Cornish-Fisher expansion for large dof.
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "imuwb/analysis/special_functions.hpp"
#include "imuwb/analysis/uncertainty.hpp"

namespace ia = imuwb::analysis;

namespace {

// Upper tail of chi-square with 2k dof in closed form: Q = e^-y sum_{j<k} y^j / j!, y = x/2,
// summed with terms from lgamma so that k in the hundreds works.
double chi2_sf_even(double x, int k) {
    const double y = 0.5 * x;
    double sum = 0.0;
    for (int j = 0; j < k; ++j)
        sum += std::exp(-y + j * std::log(y) - std::lgamma(j + 1.0));
    return sum;
}

// Lower tail of the same: P = e^-y sum_{j>=k} y^j / j! (accurate when P is small).
double chi2_cdf_even(double x, int k) {
    const double y = 0.5 * x;
    double sum = 0.0;
    for (int j = k; j < k + 2000; ++j) {
        const double term = std::exp(-y + j * std::log(y) - std::lgamma(j + 1.0));
        sum += term;
        if (j > y && term < 1e-18 * sum) break;
    }
    return sum;
}

}  // namespace

TEST(Chi2Quantile, PrintedTableValues) {
    // Standard chi-square tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4) give 6 significant
    // digits; the tolerance is half a unit of the last printed digit.
    EXPECT_NEAR(ia::chi2_quantile(0.975, 10), 20.4832, 0.5e-4);
    EXPECT_NEAR(ia::chi2_quantile(0.025, 10), 3.24697, 0.5e-5);
    EXPECT_NEAR(ia::chi2_quantile(0.95, 1), 3.84146, 0.5e-5);
    EXPECT_NEAR(ia::chi2_quantile(0.99, 5), 15.0863, 0.5e-4);
    EXPECT_NEAR(ia::chi2_quantile(0.01, 5), 0.554298, 0.5e-6);
    EXPECT_NEAR(ia::chi2_quantile(0.95, 100), 124.342, 0.5e-3);
    EXPECT_NEAR(ia::chi2_quantile(0.05, 100), 77.9295, 0.5e-4);
}

TEST(Chi2Quantile, TwoDofIsExponential) {
    // chi2(2) is exponential with mean 2: quantile = -2 ln(1 - p), exactly.
    constexpr double kRel = 1e-12;  // target accuracy ~1e-13, margin x10
    for (double p : {1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1 - 1e-6, 1 - 1e-12}) {
        const double want = -2.0 * std::log1p(-p);
        EXPECT_NEAR(ia::chi2_quantile(p, 2.0), want, kRel * want) << "p = " << p;
    }
}

TEST(Chi2Quantile, OneDofIsSquaredNormal) {
    // chi2(1) = Z^2: P(X > q) = erfc(sqrt(q / 2)); the inverse is checked through std::erfc,
    // relative to the tail probability (the well-conditioned quantity).
    constexpr double kRel = 1e-11;
    for (double p : {1e-10, 1e-4, 0.05, 0.3, 0.6827, 0.9, 0.999, 1 - 1e-9}) {
        const double q = ia::chi2_quantile(p, 1.0);
        const double tail = std::erfc(std::sqrt(0.5 * q));
        const double lower = std::erf(std::sqrt(0.5 * q));
        if (p < 0.5) {
            EXPECT_NEAR(lower, p, kRel * p) << "p = " << p;
        } else {
            EXPECT_NEAR(tail, 1.0 - p, kRel * (1.0 - p)) << "p = " << p;
        }
    }
    // 1.959963984540054^2: the 95 % two-sided normal point, squared.
    EXPECT_NEAR(ia::chi2_quantile(0.95, 1.0), 3.841458820694124, 1e-12 * 3.84);
}

TEST(Chi2Quantile, EvenDofAgainstClosedForm) {
    constexpr double kRel = 1e-10;  // the brief's accuracy target
    for (int k : {1, 3, 5, 20, 100, 300}) {
        for (double p : {1e-8, 0.025, 0.158655, 0.5, 0.841345, 0.975, 1 - 1e-8}) {
            const double q = ia::chi2_quantile(p, 2.0 * k);
            if (p < 0.5) {
                EXPECT_NEAR(chi2_cdf_even(q, k), p, kRel * p) << "dof " << 2 * k << " p " << p;
            } else {
                EXPECT_NEAR(chi2_sf_even(q, k), 1.0 - p, kRel * (1.0 - p))
                    << "dof " << 2 * k << " p " << p;
            }
        }
    }
}

TEST(Chi2Quantile, LargeDofFollowsCornishFisher) {
    // chi2_p(nu) = nu + z sqrt(2 nu) + 2/3 (z^2 - 1) + (z^3 - 7 z) / (9 sqrt(2 nu)) + R,
    // R = -(6 z^4 + 14 z^2 - 32) / (405 nu) + O(nu^-1.5). The tolerance is 3 |R| plus 1e-12
    // relative (the double precision floor).
    for (double nu : {1e4, 1e5, 1e6, 1e7}) {
        for (double p : {0.001, 0.025, 0.158655, 0.5, 0.841345, 0.975, 0.999}) {
            const double z = ia::normal_quantile(p);
            const double s = std::sqrt(2.0 * nu);
            const double cf =
                nu + z * s + 2.0 / 3.0 * (z * z - 1.0) + (z * z * z - 7.0 * z) / (9.0 * s);
            const double r = std::fabs(6.0 * z * z * z * z + 14.0 * z * z - 32.0) / (405.0 * nu);
            EXPECT_NEAR(ia::chi2_quantile(p, nu), cf, 3.0 * r + 1e-12 * nu)
                << "nu " << nu << " p " << p;
        }
    }
}

TEST(Chi2Quantile, RoundTripsThroughTheCdf) {
    for (double nu : {0.5, 1.0, 2.7, 10.0, 782.03, 1e5, 1e7}) {
        for (double p : {1e-9, 0.001, 0.158655, 0.5, 0.841345, 0.999, 1 - 1e-9}) {
            const double q = ia::chi2_quantile(p, nu);
            if (p < 0.5) {
                EXPECT_NEAR(ia::chi2_cdf(q, nu), p, 1e-10 * p) << nu << " " << p;
            } else {
                EXPECT_NEAR(ia::chi2_sf(q, nu), 1.0 - p, 1e-10 * (1.0 - p)) << nu << " " << p;
            }
        }
    }
}

TEST(Chi2Quantile, EdgeArguments) {
    EXPECT_EQ(ia::chi2_quantile(0.0, 3.0), 0.0);
    EXPECT_TRUE(std::isinf(ia::chi2_quantile(1.0, 3.0)));
    EXPECT_TRUE(std::isnan(ia::chi2_quantile(0.5, 0.0)));
    EXPECT_TRUE(std::isnan(ia::chi2_quantile(0.5, -1.0)));
    EXPECT_TRUE(std::isnan(ia::chi2_quantile(std::numeric_limits<double>::quiet_NaN(), 3.0)));
    EXPECT_TRUE(std::isnan(ia::chi2_cdf(1.0, 0.0)));
    EXPECT_EQ(ia::chi2_cdf(-1.0, 2.0), 0.0);
    EXPECT_EQ(ia::chi2_sf(0.0, 2.0), 1.0);
}

TEST(IncompleteGamma, KnownValues) {
    // P(1, x) = 1 - e^-x; P(1/2, x) = erf(sqrt x); Q(a, x) + P(a, x) = 1.
    for (double x : {1e-8, 0.1, 1.0, 5.0, 30.0}) {
        EXPECT_NEAR(ia::gamma_p(1.0, x), -std::expm1(-x), 1e-14 * -std::expm1(-x));
        EXPECT_NEAR(ia::gamma_q(1.0, x), std::exp(-x), 1e-13 * std::exp(-x));
        EXPECT_NEAR(ia::gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-13);
        EXPECT_NEAR(ia::gamma_q(0.5, x), std::erfc(std::sqrt(x)), 1e-12 * std::erfc(std::sqrt(x)));
    }
    // Median of Gamma(a) ~ a - 1/3 for large a (Choi 1994): P(a, a - 1/3 + 8/(405 a)) ~ 1/2.
    for (double a : {1e3, 1e5, 5e6}) {
        EXPECT_NEAR(ia::gamma_p(a, a - 1.0 / 3.0 + 8.0 / (405.0 * a)), 0.5, 1e-6 / a + 1e-12);
    }
}

TEST(NormalQuantile, KnownValues) {
    // Published values of the standard normal quantile (Abramowitz & Stegun 26.2 / NIST).
    EXPECT_NEAR(ia::normal_quantile(0.975), 1.959963984540054, 1e-14);
    EXPECT_NEAR(ia::normal_quantile(0.5), 0.0, 1e-15);
    EXPECT_NEAR(ia::normal_quantile(0.8413447460685429), 1.0, 1e-13);  // Phi(1)
    EXPECT_NEAR(ia::normal_quantile(1e-10), -6.361340902404056, 1e-12);
    EXPECT_NEAR(ia::normal_quantile(1.0 - 1e-10), 6.361340902404056, 1e-6);  // 1 - 1e-10 rounds
    EXPECT_TRUE(std::isinf(ia::normal_quantile(0.0)));
    EXPECT_TRUE(std::isnan(ia::normal_quantile(1.5)));
    EXPECT_NEAR(ia::normal_cdf(1.0) - ia::normal_cdf(-1.0), 0.682689492137086, 1e-15);
}

TEST(ConfidenceInterval, DegenerateArguments) {
    const auto ci = ia::confidence_interval(2.0, 0.0, 0.68);
    EXPECT_EQ(ci.lo, 2.0);
    EXPECT_EQ(ci.hi, 2.0);
    const auto bad = ia::confidence_interval(2.0, 10.0, 1.5);
    EXPECT_EQ(bad.lo, 2.0);
    EXPECT_EQ(bad.hi, 2.0);
}

TEST(ConfidenceInterval, MatchesTheChiSquareDefinition) {
    // sigma_lo = sigma sqrt(edf / chi2_{(1+p)/2}), sigma_hi = sigma sqrt(edf / chi2_{(1-p)/2})
    // with the 10-dof table values above.
    const auto ci = ia::confidence_interval(1.0, 10.0, 0.95);
    EXPECT_NEAR(ci.lo, std::sqrt(10.0 / 20.4832), 1e-5);
    EXPECT_NEAR(ci.hi, std::sqrt(10.0 / 3.24697), 1e-5);
}

// Every edf the product meets, finely spaced: the inverse is finite and inverts the CDF. The
// lower-tail inverse once diverged for edf 3825-3870 (a start far off for large a, a Newton
// step into overflow), leaving Allan points with no upper confidence bound (hi = 0) in real
// recordings.
TEST(Chi2Quantile, InvertsTheCdfForEveryEdfFromOneToAMillion) {
    constexpr double kRoundTripRel = 1e-9;
    int checked = 0;
    for (double p : {0.0005, 0.001, 0.158655253931457, 0.5, 0.841344746068543, 0.999}) {
        for (double dof = 1.0; dof < 1e6; dof *= 1.0007) {
            const double q = ia::chi2_quantile(p, dof);
            ASSERT_TRUE(q > 0 && std::isfinite(q)) << "p " << p << " dof " << dof << ": " << q;
            const double back = p <= 0.5 ? ia::chi2_cdf(q, dof) : 1.0 - ia::chi2_sf(q, dof);
            ASSERT_NEAR(back, p, kRoundTripRel * std::max(p, 1e-3)) << "p " << p << " dof " << dof;
            ++checked;
        }
    }
    EXPECT_GT(checked, 100000);
}
