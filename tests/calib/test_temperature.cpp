// Bias against temperature (calib/temperature.hpp): seeded synthetic warm-up records of known
// truth (temperature rising exponentially from 20 to 45 degC over an hour at 100 Hz, bias a
// polynomial in T plus VN-100-like white noise), the order criterion's false-alarm rate over
// seeds, the clamped compensation, exports, and bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "imuwb/calib/temperature.hpp"

using imuwb::Status;
using imuwb::calib::compensate;
using imuwb::calib::evaluate;
using imuwb::calib::f_distribution_sf;
using imuwb::calib::fit_temperature;
using imuwb::calib::TempBinning;
using imuwb::calib::TempChannelFit;
using imuwb::calib::TempChannelInput;
using imuwb::calib::TemperatureCalibration;
using imuwb::calib::TempFitOptions;

namespace {

// The warm-up: T(t) = T_end - (T_end - T_start) exp(-t / tau), an hour at 100 Hz.
constexpr double kWarmupRateHz = 100.0;
constexpr double kWarmupDurationS = 3600.0;
constexpr double kWarmupTauS = 720.0;  // five time constants in the hour: 44.83 degC at the end
constexpr double kTStart = 20.0, kTEnd = 45.0;
constexpr double kWarmupTempNoise = 0.01;  // degC per sample, the temperature reading's own noise
// VN-100-like white noise per sample at 100 Hz.
constexpr double kWarmupGyroNoise = 1e-3;   // rad/s
constexpr double kWarmupAccelNoise = 1e-2;  // m/s^2
constexpr double kTruthTref = 32.5;         // degC, the truth polynomials' reference
constexpr double kWarmupGravity = 9.80665;

// Coefficients are within this many predicted sigmas of the truth (Gaussian: 5 sigma fails one
// coefficient in 1.7 million).
constexpr double kWarmupCoeffSigmas = 5.0;
// The reported sigma against the one predicted from the noise: the chi2/dof scaling (up to
// about 1 + 3 sqrt(2/100)) and the estimated per-bin standard errors.
constexpr double kWarmupSigmaRatioTol = 0.25;
constexpr double kWarmupAlpha = 0.01;

struct WarmupTruth {
    const char* name;
    const char* unit;
    std::vector<double> coeffs;  // around kTruthTref, unit / degC^k
    double noise;
};

struct WarmupRecord {
    std::vector<double> t, temp;
    std::vector<std::vector<double>> values;
    std::vector<double> true_temp;
    std::vector<TempChannelInput> inputs(const std::vector<WarmupTruth>& truths) const {
        std::vector<TempChannelInput> in;
        for (std::size_t c = 0; c < truths.size(); ++c)
            in.push_back({truths[c].name, truths[c].unit, values[c]});
        return in;
    }
};

double truth_poly(const std::vector<double>& c, double d) {
    double v = 0.0;
    for (auto it = c.rbegin(); it != c.rend(); ++it)
        v = v * d + *it;
    return v;
}

WarmupRecord warmup(const std::vector<WarmupTruth>& truths, std::uint64_t seed,
                    double t_start = kTStart, double t_end = kTEnd,
                    double duration = kWarmupDurationS) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    const auto n = static_cast<std::size_t>(duration * kWarmupRateHz);
    WarmupRecord r;
    r.t.resize(n);
    r.temp.resize(n);
    r.true_temp.resize(n);
    r.values.assign(truths.size(), std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) / kWarmupRateHz;
        const double T = t_end - (t_end - t_start) * std::exp(-t / kWarmupTauS);
        r.t[i] = t;
        r.true_temp[i] = T;
        r.temp[i] = T + kWarmupTempNoise * g(rng);
        for (std::size_t c = 0; c < truths.size(); ++c)
            r.values[c][i] =
                truth_poly(truths[c].coeffs, T - kTruthTref) + truths[c].noise * g(rng);
    }
    return r;
}

// The coefficients' covariance that white noise of `sigma` per sample gives a least-squares fit
// of order k on these temperatures: sigma^2 (sum_i phi_i phi_i^T)^-1, phi = (T - T_ref)^0..k.
Eigen::MatrixXd warmup_predicted_covariance(const std::vector<double>& temps, double t_ref, int k,
                                            double sigma) {
    const int p = k + 1;
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(p, p);
    Eigen::VectorXd phi(p);
    for (double T : temps) {
        double x = 1.0;
        for (int j = 0; j < p; ++j) {
            phi(j) = x;
            x *= T - t_ref;
        }
        N.noalias() += phi * phi.transpose();
    }
    return sigma * sigma * N.inverse();
}

// gyro x/y/z linear, quadratic, cubic; accel x constant, y linear, z quadratic about -g.
const std::vector<WarmupTruth>& six_channels() {
    static const std::vector<WarmupTruth> t = {
        {"gyro_x", "rad/s", {2e-3, 5e-5}, kWarmupGyroNoise},
        {"gyro_y", "rad/s", {-1e-3, 3e-5, 4e-6}, kWarmupGyroNoise},
        {"gyro_z", "rad/s", {5e-4, -2e-5, 1e-6, 3e-7}, kWarmupGyroNoise},
        {"accel_x", "m/s^2", {0.05}, kWarmupAccelNoise},
        {"accel_y", "m/s^2", {0.02, 4e-4}, kWarmupAccelNoise},
        {"accel_z", "m/s^2", {-kWarmupGravity + 0.03, 2e-4, 2e-5}, kWarmupAccelNoise},
    };
    return t;
}

constexpr std::uint64_t kWarmupSeed = 20240611;

const WarmupRecord& six_record() {
    static const WarmupRecord r = warmup(six_channels(), kWarmupSeed);
    return r;
}

TemperatureCalibration fit_six(const TempFitOptions& o) {
    const WarmupRecord& r = six_record();
    const auto in = r.inputs(six_channels());
    return fit_temperature(r.t, r.temp, in, o);
}

TempFitOptions truth_ref_options() {
    TempFitOptions o;
    o.t_ref_degc = kTruthTref;
    return o;
}

bool has_temp_note(const std::vector<std::string>& notes, const std::string& part) {
    return std::any_of(notes.begin(), notes.end(),
                       [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

// Binomial upper tail P(X >= m), X ~ B(n, p).
double warmup_binomial_tail(int n, double p, int m) {
    double tail = 0.0;
    for (int k = m; k <= n; ++k)
        tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                         k * std::log(p) + (n - k) * std::log1p(-p));
    return tail;
}

}  // namespace

TEST(TemperatureFDistribution, MatchesPublishedCriticalValues) {
    // Upper critical values of F (NIST/SEMATECH e-Handbook 1.3.6.7.3, five digits).
    constexpr double kTol = 2e-5;
    EXPECT_NEAR(f_distribution_sf(10.044, 1, 10), 0.01, kTol);
    EXPECT_NEAR(f_distribution_sf(4.965, 1, 10), 0.05, kTol);
    EXPECT_NEAR(f_distribution_sf(3.493, 2, 20), 0.05, kTol);
    EXPECT_NEAR(f_distribution_sf(5.636, 5, 10), 0.01, kTol);
    EXPECT_NEAR(f_distribution_sf(6.895, 1, 100), 0.01, kTol);
    // F(1, d) = t(d)^2: t_{0.975}(30) = 2.0423.
    EXPECT_NEAR(f_distribution_sf(2.0423 * 2.0423, 1, 30), 0.05, kTol);
    EXPECT_EQ(f_distribution_sf(0.0, 1, 10), 1.0);
    EXPECT_EQ(f_distribution_sf(std::numeric_limits<double>::infinity(), 1, 10), 0.0);
    EXPECT_TRUE(std::isnan(f_distribution_sf(std::nan(""), 1, 10)));
}

TEST(TemperatureFit, RecoversOrderAndCoefficientsOfEveryChannel) {
    const auto c = fit_six(truth_ref_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    ASSERT_EQ(c.channels.size(), six_channels().size());
    EXPECT_EQ(c.method, "binned-wls-ftest");
    EXPECT_EQ(c.t_ref, kTruthTref);
    for (std::size_t ch = 0; ch < six_channels().size(); ++ch) {
        const WarmupTruth& truth = six_channels()[ch];
        const TempChannelFit& f = c.channels[ch];
        const int order = static_cast<int>(truth.coeffs.size()) - 1;
        SCOPED_TRACE(f.name);
        EXPECT_EQ(f.name, truth.name);
        EXPECT_EQ(f.unit, truth.unit);
        EXPECT_EQ(f.max_supported_order, 3);
        ASSERT_EQ(f.order, order) << imuwb::calib::describe(c);
        ASSERT_EQ(f.coeffs.size(), truth.coeffs.size());
        const Eigen::MatrixXd cov =
            warmup_predicted_covariance(six_record().true_temp, kTruthTref, order, truth.noise);
        for (int k = 0; k <= order; ++k) {
            const auto u = static_cast<std::size_t>(k);
            const double sigma = std::sqrt(cov(k, k));
            EXPECT_NEAR(f.coeffs[u], truth.coeffs[u], kWarmupCoeffSigmas * sigma) << "c" << k;
            EXPECT_NEAR(f.sigmas[u] / sigma, 1.0, kWarmupSigmaRatioTol) << "sigma c" << k;
        }
        // The per-sample noise, pooled within the bins.
        EXPECT_NEAR(f.sample_std / truth.noise, 1.0, 0.01);
        EXPECT_NEAR(f.chi2_reduced, 1.0, 3.0 * std::sqrt(2.0 / f.dof));
        EXPECT_EQ(f.t_ref, kTruthTref);
        EXPECT_EQ(f.tests.size(), 3u);
    }
}

TEST(TemperatureFit, ReportsTheSlopeAtTRef) {
    const auto c = fit_six(truth_ref_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    for (const char* name : {"gyro_x", "gyro_y", "gyro_z", "accel_y", "accel_z"}) {
        SCOPED_TRACE(name);
        const auto* f = c.find(name);
        ASSERT_NE(f, nullptr);
        EXPECT_EQ(f->slope, f->coeffs[1]);
        EXPECT_EQ(f->slope_sigma, f->sigmas[1]);
        // d bias / dT at T_ref numerically, from evaluate().
        constexpr double kStep = 0.01;  // degC
        const double numeric =
            (evaluate(*f, kTruthTref + kStep) - evaluate(*f, kTruthTref - kStep)) / (2 * kStep);
        EXPECT_NEAR(numeric, f->slope, 1e-6 * std::abs(f->slope) + 1e-3 * f->slope_sigma);
    }
    EXPECT_EQ(c.find("nonesuch"), nullptr);
}

TEST(TemperatureFit, ConstantBiasGivesOrderZeroAndAnUnresolvedSlope) {
    const auto c = fit_six(truth_ref_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    const auto* f = c.find("accel_x");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->order, 0);
    ASSERT_EQ(f->coeffs.size(), 1u);
    // The weighted mean of the bins: the sample mean's sigma.
    const double sigma = kWarmupAccelNoise / std::sqrt(static_cast<double>(six_record().t.size()));
    EXPECT_NEAR(f->coeffs[0], 0.05, kWarmupCoeffSigmas * sigma);
    EXPECT_EQ(f->slope, 0.0);
    // The order-1 slope's sigma, as the noise predicts it.
    const Eigen::MatrixXd cov =
        warmup_predicted_covariance(six_record().true_temp, kTruthTref, 1, kWarmupAccelNoise);
    EXPECT_NEAR(f->slope_sigma / std::sqrt(cov(1, 1)), 1.0, kWarmupSigmaRatioTol);
    EXPECT_TRUE(has_temp_note(f->notes, "no significant temperature dependence")) << describe(c);
    EXPECT_EQ(f->rms_after, f->rms_before);
    for (const auto& t : f->tests)
        EXPECT_FALSE(t.significant) << "order " << t.order;
}

TEST(TemperatureFit, ResidualAfterIsNeverAboveBefore) {
    // Physical check: removing the fitted bias never widens its spread; where the truth has a
    // temperature term, the spread left is the bin means' noise.
    const auto c = fit_six({});
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    for (const auto& f : c.channels) {
        SCOPED_TRACE(f.name);
        EXPECT_LE(f.rms_after, f.rms_before);
        if (f.order > 0) {
            EXPECT_LT(f.rms_after, 0.2 * f.rms_before);
            // Compensated bin means: flat to within their noise (weighted RMS about 0 after
            // removing the bias at each bin's temperature).
            double s = 0, w = 0;
            for (const auto& b : f.bins) {
                const double r = compensate(f, b.mean, b.t_degc);
                s += r * r / (b.std_error * b.std_error);
                w += 1.0 / (b.std_error * b.std_error);
            }
            EXPECT_NEAR(std::sqrt(s / w), f.rms_after, 1e-9 * f.rms_before);
        }
    }
}

TEST(TemperatureFit, DefaultTRefIsMidRangeAndTheModelIsTheSame) {
    const auto mid = fit_six({});
    const auto given = fit_six(truth_ref_options());
    ASSERT_EQ(mid.status, Status::Ok) << mid.message;
    ASSERT_EQ(given.status, Status::Ok) << given.message;
    EXPECT_DOUBLE_EQ(mid.t_ref, 0.5 * (mid.t_min + mid.t_max));
    // The range: the record's, to within the temperature reading's noise (and a dropped bin).
    EXPECT_NEAR(mid.t_min, kTStart, 0.1);
    EXPECT_NEAR(mid.t_max, kTEnd - (kTEnd - kTStart) * std::exp(-kWarmupDurationS / kWarmupTauS),
                0.1);
    for (std::size_t ch = 0; ch < mid.channels.size(); ++ch) {
        const auto& a = mid.channels[ch];
        const auto& b = given.channels[ch];
        SCOPED_TRACE(a.name);
        ASSERT_EQ(a.order, b.order);
        // One polynomial, two reference temperatures: the same bias at every temperature.
        for (double T = 18.0; T <= 47.0; T += 0.5)
            EXPECT_NEAR(evaluate(a, T), evaluate(b, T), 1e-9 * (std::abs(evaluate(b, T)) + 1e-3));
    }
}

TEST(TemperatureFit, TimeWindowBinningAgrees) {
    TempFitOptions o = truth_ref_options();
    o.binning = TempBinning::Time;
    o.window_s = 30.0;
    const auto c = fit_six(o);
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    EXPECT_EQ(c.bins_used, 120u);
    for (std::size_t ch = 0; ch < six_channels().size(); ++ch) {
        const WarmupTruth& truth = six_channels()[ch];
        const auto& f = c.channels[ch];
        SCOPED_TRACE(f.name);
        const int order = static_cast<int>(truth.coeffs.size()) - 1;
        ASSERT_EQ(f.order, order);
        const Eigen::MatrixXd cov =
            warmup_predicted_covariance(six_record().true_temp, kTruthTref, order, truth.noise);
        for (int k = 0; k <= order; ++k)
            EXPECT_NEAR(f.coeffs[static_cast<std::size_t>(k)],
                        truth.coeffs[static_cast<std::size_t>(k)],
                        kWarmupCoeffSigmas * std::sqrt(cov(k, k)));
        EXPECT_LE(f.rms_after, f.rms_before);
    }
}

TEST(TemperatureFit, OrderIsNotInflatedOverSeedsOfALinearTruth) {
    // Backward nested F-tests at 1 %: a linear truth over-fits when the 3-vs-2 or the 2-vs-1 test
    // is a false alarm, p = 1 - (1 - alpha)^2 per record. The count over 50 seeds is binomial;
    // the bound is the smallest count whose upper tail is below 1e-3.
    constexpr int kSeeds = 50;
    constexpr double kTailProbability = 1e-3;
    const double p = 1.0 - (1.0 - kWarmupAlpha) * (1.0 - kWarmupAlpha);
    int bound = 0;
    while (warmup_binomial_tail(kSeeds, p, bound + 1) >= kTailProbability)
        ++bound;
    ASSERT_GE(bound, 1);
    ASSERT_LE(bound, 5);

    const std::vector<WarmupTruth> truth = {{"gyro_x", "rad/s", {2e-3, 5e-5}, kWarmupGyroNoise}};
    int over = 0, under = 0, slope_outside = 0;
    for (int s = 0; s < kSeeds; ++s) {
        const WarmupRecord r = warmup(truth, 1000 + static_cast<std::uint64_t>(s));
        const auto in = r.inputs(truth);
        const auto c = fit_temperature(r.t, r.temp, in, truth_ref_options());
        ASSERT_EQ(c.status, Status::Ok) << c.message;
        const auto& f = c.channels[0];
        over += f.order > 1;
        under += f.order < 1;
        EXPECT_LE(f.rms_after, f.rms_before) << "seed " << s;
        // The slope within 3 reported sigmas (0.27 % of seeds outside, if the sigma is right).
        slope_outside += std::abs(f.slope - truth[0].coeffs[1]) > 3.0 * f.slope_sigma;
    }
    RecordProperty("overfits", over);
    std::printf(
        "  linear truth, %d seeds: %d over-fitted (expected %.2f, bound %d), %d "
        "under-fitted, %d slopes outside 3 sigma\n",
        kSeeds, over, kSeeds * p, bound, under, slope_outside);
    EXPECT_LE(over, bound);
    EXPECT_EQ(under, 0) << "a 25-sigma slope must always be found";
    EXPECT_LE(slope_outside, 2);
}

TEST(TemperatureFit, SwingTooSmallIsAnErrorThatSaysSo) {
    // 30 to 30.5 degC: below the 1 degC minimum.
    const std::vector<WarmupTruth> truth = {{"gyro_x", "rad/s", {2e-3, 5e-5}, kWarmupGyroNoise}};
    const WarmupRecord r = warmup(truth, 7, 30.0, 30.5);
    const auto in = r.inputs(truth);
    const auto c = fit_temperature(r.t, r.temp, in, {});
    EXPECT_EQ(c.status, Status::Error);
    EXPECT_NE(c.message.find("no temperature dependence can be resolved"), std::string::npos)
        << c.message;
    EXPECT_NE(c.message.find("below 1 degC"), std::string::npos) << c.message;
    EXPECT_TRUE(c.channels.empty());
    // The minimum is an option: with 0.25 degC it fits (three bins of 0.25 would not: four
    // are needed to test a slope, so 0.1 degC bins).
    TempFitOptions o;
    o.min_swing_degc = 0.25;
    o.bin_width_degc = 0.1;
    const auto lower = fit_temperature(r.t, r.temp, in, o);
    EXPECT_EQ(lower.status, Status::Ok) << lower.message;
}

TEST(TemperatureFit, ANarrowSwingCapsTheOrderAndSaysWhy) {
    // 30 to 31.2 degC in 0.25 degC bins: at most 5 bins, so order 2 at most (k + 3 bins).
    const std::vector<WarmupTruth> truth = {{"gyro_x", "rad/s", {2e-3, 5e-4}, kWarmupGyroNoise}};
    const WarmupRecord r = warmup(truth, 11, 30.0, 31.2);
    const auto in = r.inputs(truth);
    const auto c = fit_temperature(r.t, r.temp, in, {});
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    const auto& f = c.channels[0];
    EXPECT_LE(f.max_supported_order, 2);
    EXPECT_LE(f.order, f.max_supported_order);
    EXPECT_EQ(f.order, 1);
    EXPECT_TRUE(has_temp_note(f.notes, "bins support order")) << describe(c);
    EXPECT_LE(f.rms_after, f.rms_before);
}

TEST(TemperatureFit, TwoTemperatureLevelsAreIllConditionedAboveOrderOne) {
    // Time windows over a record that sits at 20 degC, then at 25 degC: every window is at one of
    // two temperatures, which determine a line and nothing more.
    constexpr std::size_t kN = 60000;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> t(kN), temp(kN), v(kN);
    for (std::size_t i = 0; i < kN; ++i) {
        t[i] = static_cast<double>(i) / kWarmupRateHz;
        const double T = i < kN / 2 ? 20.0 : 25.0;
        temp[i] = T + kWarmupTempNoise * g(rng);
        v[i] = 1e-3 + 1e-4 * (T - 22.5) + kWarmupGyroNoise * g(rng);
    }
    const std::vector<TempChannelInput> in = {{"gyro_x", "rad/s", v}};
    TempFitOptions o;
    o.binning = TempBinning::Time;
    o.window_s = 10.0;
    const auto c = fit_temperature(t, temp, in, o);
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    const auto& f = c.channels[0];
    EXPECT_EQ(f.max_supported_order, 1);
    EXPECT_TRUE(has_temp_note(f.notes, "ill-conditioned")) << describe(c);
    EXPECT_EQ(f.order, 1);
    // Two means of kN / 2 samples 5 degC apart: sigma = 2 noise / sqrt(kN) / 5; 5 sigma.
    const double kSlopeTol =
        5.0 * 2.0 * kWarmupGyroNoise / std::sqrt(static_cast<double>(kN)) / 5.0;
    EXPECT_NEAR(f.slope, 1e-4, kSlopeTol);
}

TEST(TemperatureCompensation, EvaluateClampsToTheCalibratedRange) {
    TempChannelFit f;
    f.coeffs = {1.0, 2.0, 3.0};  // 1 + 2 d + 3 d^2
    f.t_ref = 10.0;
    f.t_min = 0.0;
    f.t_max = 20.0;
    EXPECT_DOUBLE_EQ(evaluate(f, 12.0), 1.0 + 2.0 * 2.0 + 3.0 * 4.0);
    EXPECT_DOUBLE_EQ(evaluate(f, 10.0), 1.0);
    EXPECT_DOUBLE_EQ(evaluate(f, 20.0), 1.0 + 20.0 + 300.0);
    EXPECT_DOUBLE_EQ(evaluate(f, 60.0), evaluate(f, 20.0)) << "no extrapolation above";
    EXPECT_DOUBLE_EQ(evaluate(f, -40.0), evaluate(f, 0.0)) << "no extrapolation below";
    EXPECT_DOUBLE_EQ(evaluate(f, -40.0), 1.0 - 20.0 + 300.0);
    EXPECT_DOUBLE_EQ(compensate(f, 5.0, 12.0), 5.0 - 17.0);
    EXPECT_DOUBLE_EQ(compensate(f, 5.0, 99.0), 5.0 - 321.0);
    EXPECT_TRUE(std::isnan(evaluate(f, std::nan(""))));
    EXPECT_EQ(evaluate(TempChannelFit{}, 25.0), 0.0);
}

TEST(TemperatureCompensation, CompensatedRecordIsFlat) {
    const auto c = fit_six({});
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    const WarmupRecord& r = six_record();
    for (std::size_t ch = 0; ch < c.channels.size(); ++ch) {
        const auto& f = c.channels[ch];
        SCOPED_TRACE(f.name);
        // Mean of the first and last 5 minutes (about 27 and 44.8 degC), compensated: equal to
        // within the noise of those means.
        constexpr std::size_t kWindow = 30000;
        double a = 0, b = 0;
        for (std::size_t i = 0; i < kWindow; ++i) {
            a += compensate(f, r.values[ch][i], r.temp[i]);
            b += compensate(f, r.values[ch][r.t.size() - 1 - i], r.temp[r.t.size() - 1 - i]);
        }
        a /= kWindow;
        b /= kWindow;
        const double noise = six_channels()[ch].noise;
        EXPECT_NEAR(a, 0.0, 6.0 * noise / std::sqrt(static_cast<double>(kWindow)));
        EXPECT_NEAR(b, 0.0, 6.0 * noise / std::sqrt(static_cast<double>(kWindow)));
    }
}

TEST(TemperatureExport, JsonDescribeAndTable) {
    const auto c = fit_six({});
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    const auto j = to_json(c);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["binning"], "temperature");
    EXPECT_EQ(j["alpha"], kWarmupAlpha);
    ASSERT_EQ(j["channels"].size(), 6u);
    for (std::size_t ch = 0; ch < 6; ++ch) {
        const auto& o = j["channels"][ch];
        const auto& f = c.channels[ch];
        EXPECT_EQ(o["name"], f.name);
        EXPECT_EQ(o["order"], f.order);
        EXPECT_EQ(o["coefficients"].size(), static_cast<std::size_t>(f.order + 1));
        EXPECT_EQ(o["covariance"].size(), static_cast<std::size_t>(f.order + 1));
        EXPECT_EQ(o["bins"]["t_degc"].size(), f.bins.size());
        EXPECT_EQ(o["bins"]["mean"].size(), f.bins.size());
        EXPECT_EQ(o["bins"]["std_error"].size(), f.bins.size());
        EXPECT_EQ(o["order_tests"].size(), f.tests.size());
        EXPECT_EQ(o["t_min_degc"], f.t_min);
        EXPECT_EQ(o["rms_after"], f.rms_after);
    }
    EXPECT_FALSE(j.dump().empty());

    const std::string d = describe(c);
    for (const auto& f : c.channels)
        EXPECT_NE(d.find(f.name + " [" + f.unit + "]: order " + std::to_string(f.order)),
                  std::string::npos)
            << d;
    EXPECT_NE(d.find("clamped"), std::string::npos);
    EXPECT_GE(std::count(d.begin(), d.end(), '\n'), 10);

    const std::string table = temperature_table(c);
    EXPECT_EQ(table, j["table"].get<std::string>());
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 7);
    const std::string header = table.substr(0, table.find('\n'));
    EXPECT_EQ(header,
              "channel,unit,order,t_ref_degc,t_min_degc,t_max_degc,c0,c1,c2,c3,sigma_c0,"
              "sigma_c1,sigma_c2,sigma_c3");
    // Every row has as many fields as the header.
    std::size_t start = 0;
    const auto fields = std::count(header.begin(), header.end(), ',');
    while (start < table.size()) {
        const std::size_t end = table.find('\n', start);
        const std::string row = table.substr(start, end - start);
        EXPECT_EQ(std::count(row.begin(), row.end(), ','), fields) << row;
        start = end + 1;
    }
    EXPECT_EQ(table.substr(header.size() + 1, 17), "gyro_x,rad/s,1,32");
}

TEST(TemperatureBadInput, ErrorsSayWhatWasExpected) {
    const std::vector<WarmupTruth> truth = {{"gyro_x", "rad/s", {2e-3, 5e-5}, kWarmupGyroNoise}};
    const WarmupRecord good = warmup(truth, 5, 20.0, 45.0, 600.0);
    auto run = [&](std::vector<double> t, std::vector<double> temp, std::vector<double> v,
                   const TempFitOptions& o = {}) {
        const std::vector<TempChannelInput> in = {{"gyro_x", "rad/s", v}};
        auto c = fit_temperature(t, temp, in, o);
        EXPECT_EQ(c.status, Status::Error);
        EXPECT_TRUE(c.channels.empty());
        EXPECT_EQ(to_json(c)["status"], "error");
        EXPECT_NE(describe(c).find(c.message), std::string::npos);
        return c.message;
    };
    const auto& T = good.t;
    const auto& K = good.temp;
    const auto& V = good.values[0];
    auto with = [](std::vector<double> v, std::size_t i, double x) {
        v[i] = x;
        return v;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();

    EXPECT_NE(run(T, with(K, 100, nan), V).find("temperature[100] is nan: expected finite degC"),
              std::string::npos);
    EXPECT_NE(run(T, K, with(V, 7, inf)).find("'gyro_x' value[7] is inf: expected finite"),
              std::string::npos);
    EXPECT_NE(run(with(T, 3, nan), K, V).find("time[3] is nan: expected finite seconds"),
              std::string::npos);
    EXPECT_NE(run(with(T, 500, 0.0), K, V).find("time goes back at sample 500"), std::string::npos);
    {
        std::vector<double> shorter(T.begin(), T.end() - 1);
        EXPECT_NE(run(shorter, K, V).find("expected one temperature per time"), std::string::npos);
        std::vector<double> vs(V.begin(), V.end() - 1);
        EXPECT_NE(run(T, K, vs).find("expected one value per sample"), std::string::npos);
    }
    EXPECT_NE(run(T, std::vector<double>(K.size(), 25.0), V).find("the same temperature (25.00"),
              std::string::npos);
    EXPECT_NE(run({0, 1, 2}, {20, 21, 22}, {0, 0, 0}).find("3 samples: expected at least 80"),
              std::string::npos);
    EXPECT_NE(run({}, {}, {}).find("0 samples: expected at least"), std::string::npos);
    {
        TempFitOptions o;
        o.bin_width_degc = 0.0;
        EXPECT_NE(run(T, K, V, o).find("bin_width_degc must be a positive"), std::string::npos);
        o = {};
        o.max_order = 9;
        EXPECT_NE(run(T, K, V, o).find("max_order must be 0..5"), std::string::npos);
        o = {};
        o.alpha = 0.0;
        EXPECT_NE(run(T, K, V, o).find("alpha"), std::string::npos);
        o = {};
        o.binning = TempBinning::Time;
        o.window_s = -1.0;
        EXPECT_NE(run(T, K, V, o).find("window_s must be a positive"), std::string::npos);
        o = {};
        o.bin_width_degc = 1e-300;  // more bins than samples, never allocated
        EXPECT_NE(run(T, K, V, o).find("expected wider bins"), std::string::npos);
        o = {};
        o.t_ref_degc = inf;
        EXPECT_NE(run(T, K, V, o).find("t_ref_degc must be finite"), std::string::npos);
        o = {};
        o.bin_width_degc = 20.0;  // two bins
        EXPECT_NE(run(T, K, V, o).find("expected at least 4 to test a slope"), std::string::npos);
    }
    {
        std::vector<double> huge = V;
        for (std::size_t i = 0; i < huge.size(); ++i)
            huge[i] = (i % 2 ? 1.0 : -1.0) * 1e300;
        EXPECT_NE(run(T, K, huge).find("overflow"), std::string::npos);
    }
    // No channels.
    const auto none = fit_temperature(T, K, std::span<const TempChannelInput>{}, {});
    EXPECT_EQ(none.status, Status::Error);
    EXPECT_NE(none.message.find("no channels"), std::string::npos);
}

TEST(TemperatureBadInput, ConstantChannelIsOrderZeroNotACrash) {
    // No noise at all: standard errors of zero must not weigh infinitely.
    const std::vector<WarmupTruth> truth = {{"flat", "", {0.125}, 0.0}};
    const WarmupRecord r = warmup(truth, 2, 20.0, 45.0, 600.0);
    const auto in = r.inputs(truth);
    const auto c = fit_temperature(r.t, r.temp, in, {});
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    EXPECT_EQ(c.channels[0].order, 0);
    EXPECT_NEAR(c.channels[0].coeffs[0], 0.125, 1e-15);
    EXPECT_NEAR(c.channels[0].rms_after, 0.0, 1e-15);
    EXPECT_TRUE(has_temp_note(c.channels[0].notes, "no scatter"));
}

TEST(TemperatureProgress, CancellationAndFractions) {
    const std::vector<WarmupTruth> truth = {{"gyro_x", "rad/s", {2e-3, 5e-5}, kWarmupGyroNoise}};
    const WarmupRecord r = warmup(truth, 9, 20.0, 45.0, 1200.0);
    const auto in = r.inputs(truth);
    std::vector<double> seen;
    const auto ok = fit_temperature(r.t, r.temp, in, {}, [&](double f) {
        seen.push_back(f);
        return true;
    });
    ASSERT_EQ(ok.status, Status::Ok) << ok.message;
    ASSERT_GE(seen.size(), 3u);
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_EQ(seen.front(), 0.0);
    EXPECT_EQ(seen.back(), 1.0);
    // Cancelled at every call in turn: Status::Cancelled, no partial results.
    for (std::size_t stop = 0; stop < seen.size(); ++stop) {
        std::size_t calls = 0;
        const auto c = fit_temperature(r.t, r.temp, in, {}, [&](double) { return calls++ < stop; });
        EXPECT_EQ(c.status, Status::Cancelled) << "stop at call " << stop;
        EXPECT_TRUE(c.channels.empty());
        EXPECT_EQ(to_json(c)["status"], "cancelled");
    }
}

TEST(TemperatureBadInput, ArbitraryInputsGiveAStatusNeverACrash) {
    // Random lengths, magnitudes from 1e-300 to 1e300, options at their edges: Ok or Error, and
    // an Ok fit has finite coefficients.
    constexpr int kCases = 400;
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> len(0, 3000), pick(0, 4);
    const double scales[] = {1e-300, 1e-3, 1.0, 1e6, 1e300};
    const double temp_scales[] = {1e-300, 1e-3, 3.0, 30.0, 1e300};
    const double widths[] = {1e-300, 0.1, 0.5, 2.0, 1e300};
    const double windows[] = {1e-300, 0.01, 1.0, 100.0, 1e300};
    int ok = 0;
    for (int k = 0; k < kCases; ++k) {
        const auto n = static_cast<std::size_t>(len(rng));
        const double ts = scales[pick(rng)], ks = temp_scales[pick(rng)];
        const double vs = scales[pick(rng)];
        std::vector<double> t(n), temp(n), v(n);
        double clock = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            clock += std::abs(u(rng)) * ts;
            t[i] = clock;
            temp[i] = 25.0 + u(rng) * ks;
            v[i] = u(rng) * vs;
        }
        TempFitOptions o;
        o.binning = k % 3 == 0 ? TempBinning::Time : TempBinning::Temperature;
        o.bin_width_degc = widths[pick(rng)];
        o.window_s = windows[pick(rng)];
        o.min_samples_per_bin = static_cast<std::size_t>(2 + pick(rng) * 5);
        o.max_order = pick(rng);
        const std::vector<TempChannelInput> in = {{"x", "", v}};
        const auto c = fit_temperature(t, temp, in, o);
        ASSERT_TRUE(c.status == Status::Ok || c.status == Status::Error) << k;
        EXPECT_FALSE(describe(c).empty());
        EXPECT_FALSE(to_json(c).dump().empty());
        if (c.status == Status::Error) {
            EXPECT_FALSE(c.message.empty()) << k;
            continue;
        }
        ++ok;
        ASSERT_EQ(c.channels.size(), 1u);
        for (double x : c.channels[0].coeffs)
            EXPECT_TRUE(std::isfinite(x)) << k << ": " << describe(c);
        EXPECT_LE(c.channels[0].order, o.max_order);
        EXPECT_LE(c.channels[0].rms_after, c.channels[0].rms_before) << k;
    }
    std::printf("  %d of %d arbitrary inputs fitted, the rest errors\n", ok, kCases);
    EXPECT_GE(ok, kCases / 20) << "some cases should reach the fit";
}
