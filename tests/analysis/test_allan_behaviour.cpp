// compute_allan behaviour: errors, cancellation and progress, numerical stability with a large
// bias, thread-count independence, white noise of known sigma, and the confidence wiring.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/uncertainty.hpp"

namespace imuwb::analysis {
namespace {

// Gaussian white noise from mt19937_64 by Box-Muller (portable, unlike
// std::normal_distribution).
std::vector<double> white(std::size_t n, double sigma, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    auto u = [&gen] { return (static_cast<double>(gen() >> 11) + 0.5) / 9007199254740992.0; };
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; i += 2) {
        const double r = std::sqrt(-2.0 * std::log(u()));
        const double a = 6.283185307179586 * u();
        y[i] = sigma * r * std::cos(a);
        if (i + 1 < n) y[i + 1] = sigma * r * std::sin(a);
    }
    return y;
}

AllanOptions plain(Estimator e = Estimator::OADEV) {
    AllanOptions o;
    o.estimator = e;
    o.confidence = false;
    return o;
}

TEST(AllanErrors, TooFewSamples) {
    const std::vector<double> y{1.0, 2.0, 3.0};
    const AllanResult r = compute_allan(y, plain());
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("too few samples"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("at least 4"), std::string::npos) << r.message;
    EXPECT_TRUE(r.points.empty());
    EXPECT_EQ(compute_allan({}, plain()).status, Status::Error);
}

TEST(AllanErrors, NonPositiveOrNonFiniteTau0) {
    const std::vector<double> y(100, 1.0);
    for (const double tau0 : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::infinity()}) {
        AllanOptions o = plain();
        o.tau0 = tau0;
        const AllanResult r = compute_allan(y, o);
        EXPECT_EQ(r.status, Status::Error);
        EXPECT_NE(r.message.find("tau0"), std::string::npos) << r.message;
        EXPECT_TRUE(r.points.empty());
    }
}

TEST(AllanErrors, NanNamesTheFirstIndex) {
    std::vector<double> y(100, 1.0);
    y[17] = std::numeric_limits<double>::quiet_NaN();
    y[50] = std::numeric_limits<double>::quiet_NaN();
    const AllanResult r = compute_allan(y, plain());
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("NaN"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("index 17 "), std::string::npos) << r.message;
    y[17] = 1.0;
    y[50] = -std::numeric_limits<double>::infinity();
    const AllanResult inf = compute_allan(y, plain());
    EXPECT_EQ(inf.status, Status::Error);
    EXPECT_NE(inf.message.find("index 50 "), std::string::npos) << inf.message;
}

TEST(AllanErrors, InvalidExplicitFactorAndLevel) {
    const std::vector<double> y = white(100, 1.0, 1);
    AllanOptions o = plain();
    o.grid.kind = TauGrid::Kind::Explicit;
    o.grid.m = {1, 80};
    const AllanResult r = compute_allan(y, o);
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("m = 80"), std::string::npos) << r.message;
    AllanOptions c;
    c.ci_level = 1.5;
    EXPECT_EQ(compute_allan(y, c).status, Status::Error);
}

TEST(AllanCancel, CancelledRunReturnsPromptlyWithNoPoints) {
    const std::vector<double> y = white(1 << 20, 1.0, 2);
    AllanOptions o = plain();
    o.grid.kind = TauGrid::Kind::Dense;
    o.grid.extend_to_n2 = true;
    // CPU time of the process (every thread), not wall time: a busy machine that deschedules the
    // test must not make it fail (it did, once, while the whole suite ran beside other builds).
    const auto cpu_s = [] {
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
               1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    };
    const double t0 = cpu_s();
    const AllanResult full = compute_allan(y, o);
    const double full_s = cpu_s() - t0;
    ASSERT_EQ(full.status, Status::Ok) << full.message;

    int calls = 0;
    const double t1 = cpu_s();
    const AllanResult r = compute_allan(y, o, [&calls](double) { return ++calls < 2; });
    const double cancel_s = cpu_s() - t1;
    EXPECT_EQ(r.status, Status::Cancelled);
    EXPECT_FALSE(r.message.empty());
    EXPECT_TRUE(r.points.empty());
    EXPECT_EQ(calls, 2);
    // Cancelled after ~2e6 of ~6e7 terms: a run that ignored the request would take as long as
    // the full one; half of it is a generous bound on a loaded machine.
    EXPECT_LT(cancel_s, 0.5 * full_s) << "cancel " << cancel_s << " s, full " << full_s << " s";
}

TEST(AllanCancel, ProgressIsMonotoneAndEndsAtOne) {
    const std::vector<double> y = white(1 << 20, 1.0, 3);
    AllanOptions o;  // with confidence: two phases share one fraction
    std::vector<double> seen;
    const AllanResult r = compute_allan(y, o, [&seen](double f) {
        seen.push_back(f);
        return true;
    });
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    ASSERT_GE(seen.size(), 3u);
    for (std::size_t i = 1; i < seen.size(); ++i)
        EXPECT_GE(seen[i], seen[i - 1]);
    EXPECT_GE(seen.front(), 0.0);
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

TEST(AllanCancel, ThrowingProgressCallbackGivesErrorNotCrash) {
    const std::vector<double> y = white(1 << 20, 1.0, 9);
    AllanOptions o = plain();
    o.threads = 2;
    // Every call throws: the calling thread reports at least once while it computes, but how
    // often depends on how the two threads share the work (throwing on the second call only
    // failed when the helper thread had done it all and the second call was the final one,
    // after the answer was complete, where a callback's failure changes nothing).
    int calls = 0;
    const AllanResult r = compute_allan(y, o, [&calls](double) -> bool {
        ++calls;
        throw std::runtime_error("callback failed");
    });
    EXPECT_GE(calls, 1);
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("exception"), std::string::npos) << r.message;
    EXPECT_TRUE(r.points.empty());
}

TEST(AllanStability, LargeBiasLosesNoDigits) {
    // 1e6 samples (~83 min at 200 Hz) with unit noise: adding a bias of 1e3 must not change any
    // estimator beyond 1e-9 relative (without the mean removal and the long double phase, the
    // phase would reach 1e3 * 1e6 * tau0 and the second differences would lose ~9 digits).
    const std::vector<double> y = white(1000000, 1.0, 4);
    std::vector<double> biased = y;
    for (double& v : biased)
        v += 1e3;
    for (const Estimator e : {Estimator::OADEV, Estimator::MDEV, Estimator::HDEV, Estimator::OHDEV,
                              Estimator::TOTDEV}) {
        SCOPED_TRACE(to_string(e));
        AllanOptions o = plain(e);
        o.tau0 = 0.005;
        const AllanResult a = compute_allan(y, o);
        const AllanResult b = compute_allan(biased, o);
        ASSERT_EQ(a.status, Status::Ok) << a.message;
        ASSERT_EQ(b.status, Status::Ok) << b.message;
        ASSERT_EQ(a.points.size(), b.points.size());
        for (std::size_t i = 0; i < a.points.size(); ++i)
            EXPECT_NEAR(b.points[i].dev, a.points[i].dev, 1e-9 * a.points[i].dev)
                << "m = " << a.points[i].m;
    }
}

TEST(AllanStability, PhaseWithLargeFrequencyOffsetMatchesRate) {
    // The same record as phase with a frequency offset of 1e3 (phase up to 1e3 * N * tau0):
    // the phase path removes the end-point line and must agree with the rate path to 1e-9.
    const double tau0 = 0.005;
    const std::vector<double> y = white(200000, 1.0, 5);
    std::vector<double> x{0.0};
    long double acc = 0.0L;
    for (const double v : y) {
        acc += static_cast<long double>(v + 1e3) * tau0;
        x.push_back(static_cast<double>(acc));
    }
    AllanOptions o = plain();
    o.tau0 = tau0;
    const AllanResult a = compute_allan(y, o);
    o.input = InputKind::Phase;
    const AllanResult b = compute_allan(x, o);
    ASSERT_EQ(a.status, Status::Ok);
    ASSERT_EQ(b.status, Status::Ok);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i)
        EXPECT_NEAR(b.points[i].dev, a.points[i].dev, 1e-9 * a.points[i].dev);
}

TEST(AllanThreads, ResultsIdenticalForOneAndTwoThreads) {
    const std::vector<double> y = white(300000, 0.3, 6);
    for (const Estimator e : {Estimator::OADEV, Estimator::MDEV, Estimator::TOTDEV}) {
        AllanOptions o = plain(e);
        o.grid.kind = TauGrid::Kind::Dense;
        o.threads = 1;
        const AllanResult one = compute_allan(y, o);
        o.threads = 2;
        const AllanResult two = compute_allan(y, o);
        ASSERT_EQ(one.status, Status::Ok);
        ASSERT_EQ(two.status, Status::Ok);
        ASSERT_EQ(one.points.size(), two.points.size());
        for (std::size_t i = 0; i < one.points.size(); ++i)
            EXPECT_EQ(one.points[i].dev, two.points[i].dev) << to_string(e) << " i = " << i;
    }
}

// The dense grid's short factors are summed in batches (one pass over the phase for many m) and
// its long ones in batches sharing a stream: each point must still be the plain definition,
// here summed term by term in long double from the phase (NIST SP 1065 eq. 11).
TEST(AllanBatches, EveryFactorOfADenseGridIsThePlainSum) {
    const std::vector<double> y = white(120000, 0.3, 11);
    AllanOptions o = plain();
    o.grid.kind = TauGrid::Kind::Dense;
    o.grid.dense_count = 60;
    const AllanResult r = compute_allan(y, o);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    ASSERT_GT(r.points.size(), 40u);
    ASSERT_GT(r.points.back().m, 8192);  // both kinds of batch
    std::vector<long double> x(y.size() + 1, 0.0L);
    for (std::size_t i = 0; i < y.size(); ++i)
        x[i + 1] = x[i] + y[i];  // tau0 = 1
    constexpr double kRelTol = 1e-12;
    for (const AllanPoint& p : r.points) {
        const auto m = static_cast<std::size_t>(p.m);
        long double sum = 0.0L;
        std::size_t n = 0;
        for (std::size_t k = 0; k + 2 * m < x.size(); ++k, ++n) {
            const long double d = x[k + 2 * m] - 2.0L * x[k + m] + x[k];
            sum += d * d;
        }
        ASSERT_EQ(static_cast<std::size_t>(p.n), n) << "m = " << m;
        const auto want =
            static_cast<double>(std::sqrt(sum / (2.0L * static_cast<long double>(n) * m * m)));
        EXPECT_NEAR(p.dev, want, kRelTol * want) << "m = " << m;
    }
}

TEST(AllanWhiteNoise, OadevFollowsSigmaOverRootM) {
    // White rate noise of sigma = 0.02 at 200 Hz: OADEV(tau) = sigma sqrt(tau0 / tau). The
    // estimate is chi-square distributed; SP 1065 Table 5 gives for white FM OADEV
    //   edf = (3 (N - 1) / (2 m) - 2 (N - 2) / N) * 4 m^2 / (4 m^2 + 5),
    // and a deviation's relative standard error is about 1 / sqrt(2 edf). We allow 4.5 of
    // them (a two-sided 4.5-sigma band: a false alarm ~7e-6 per tau, ~1e-4 over the grid).
    const double sigma = 0.02, tau0 = 0.005;
    const std::size_t n = 200000;
    const std::vector<double> y = white(n, sigma, 7);
    AllanOptions o = plain();
    o.tau0 = tau0;
    const AllanResult r = compute_allan(y, o);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    ASSERT_GE(r.points.size(), 15u);
    const double N = static_cast<double>(n);
    for (const AllanPoint& p : r.points) {
        const double m = static_cast<double>(p.m);
        const double edf =
            (3.0 * (N - 1.0) / (2.0 * m) - 2.0 * (N - 2.0) / N) * 4.0 * m * m / (4.0 * m * m + 5.0);
        const double expected = sigma * std::sqrt(tau0 / p.tau);
        EXPECT_NEAR(p.dev / expected, 1.0, 4.5 / std::sqrt(2.0 * edf)) << "m = " << p.m;
    }
}

TEST(AllanConfidence, IntervalsComeFromUncertaintyFunctions) {
    const std::vector<double> y = white(20000, 1.0, 8);
    for (const Estimator e : {Estimator::OADEV, Estimator::HDEV, Estimator::TOTDEV}) {
        SCOPED_TRACE(to_string(e));
        AllanOptions o;
        o.estimator = e;
        o.tau0 = 0.01;
        o.ci_level = 0.9;
        const AllanResult r = compute_allan(y, o);
        ASSERT_EQ(r.status, Status::Ok) << r.message;
        EXPECT_DOUBLE_EQ(r.ci_level, 0.9);
        int previous = 0;
        bool any_known = false;
        for (const AllanPoint& p : r.points) {
            const NoiseId id = identify_noise_lag1(y, InputKind::Rate, p.m, noise_id_dmax(e));
            if (id.known) {
                EXPECT_TRUE(p.alpha_known) << "m = " << p.m;
                EXPECT_EQ(p.noise_id, AllanPoint::NoiseIdMethod::Lag1) << "m = " << p.m;
                EXPECT_EQ(p.alpha, id.alpha);
                any_known = true;
            } else if (p.noise_id == AllanPoint::NoiseIdMethod::B1) {
                // Too few points for the lag-1 method: B1 and R(n) (their own tests below and
                // Stable32's tables in test_allan_stable32_tables.cpp).
                EXPECT_TRUE(p.alpha_known) << "m = " << p.m;
            } else {
                EXPECT_EQ(p.noise_id, AllanPoint::NoiseIdMethod::Assumed) << "m = " << p.m;
                EXPECT_FALSE(p.alpha_known) << "m = " << p.m;
                if (any_known) {
                    EXPECT_EQ(p.alpha, previous) << "unknown alpha takes the previous tau's";
                }
            }
            previous = p.alpha;
            const double edf = estimator_edf(e, p.alpha, p.m, 20001, 0.01);
            EXPECT_DOUBLE_EQ(p.edf, edf);
            const ConfidenceInterval ci = confidence_interval(p.dev, edf, 0.9);
            EXPECT_DOUBLE_EQ(p.lo, ci.lo);
            EXPECT_DOUBLE_EQ(p.hi, ci.hi);
            EXPECT_LE(p.lo, p.dev);
            EXPECT_GE(p.hi, p.dev);
        }
    }
}

}  // namespace
}  // namespace imuwb::analysis
