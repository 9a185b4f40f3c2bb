// The whole-session analysis wires statistics, Allan, noise parameters and datasheets together.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/json.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

constexpr double kRate = 100.0;           // Hz
constexpr std::size_t kSamples = 200000;  // 2000 s
// Per-sample white-noise sigma of each gyro axis; the angle random walk is sigma / sqrt(rate).
constexpr double kSigma[3] = {1e-3, 2e-3, 4e-3};  // rad/s

session::Session synthetic_gyro_session(std::uint32_t seed) {
    session::Session s;
    s.source_path = "synthetic";
    s.rate_hz = kRate;
    s.time_s.resize(kSamples);
    for (std::size_t i = 0; i < kSamples; ++i)
        s.time_s[i] = static_cast<double>(i) / kRate;
    std::mt19937_64 rng(seed);
    const char* names[3] = {"gyro_x", "gyro_y", "gyro_z"};
    for (int a = 0; a < 3; ++a) {
        session::Channel c{names[a], session::Quantity::AngularRate, "rad/s", {}};
        std::normal_distribution<double> noise(0.01 * (a + 1), kSigma[a]);  // with a bias
        std::vector<double> vals(kSamples);
        for (auto& v : vals)
            v = noise(rng);
        c.values = std::move(vals);
        s.channels.push_back(std::move(c));
    }
    return s;
}

}  // namespace

TEST(Pipeline, RecoversAngleRandomWalkOfWhiteNoisePerAxis) {
    const auto s = synthetic_gyro_session(7);
    const auto r = pipeline::analyze(s, {});
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    ASSERT_EQ(r.channels.size(), 3u);
    for (int a = 0; a < 3; ++a) {
        const auto& c = r.channels[static_cast<std::size_t>(a)];
        ASSERT_TRUE(c.noise.has_value()) << c.name;
        const auto& n = c.noise->fit[noise::Term::RandomWalk];
        ASSERT_TRUE(n.resolved) << c.name << ": " << n.reason;
        const double expected = kSigma[a] / std::sqrt(kRate);
        // The fit is dominated by the short taus, where 2e5 samples give a relative standard
        // error of OADEV near 1/sqrt(2 * 1e5) = 0.2 %; 3 % leaves room for the model's other
        // terms absorbing a little of the white noise.
        EXPECT_NEAR(n.value / expected, 1.0, 0.03) << c.name;
        // Statistics are those of the channel's samples.
        const auto direct =
            analysis::compute_stats(s.channels[static_cast<std::size_t>(a)].values.to_vector());
        EXPECT_DOUBLE_EQ(c.stats.mean, direct.mean);
        EXPECT_DOUBLE_EQ(c.stats.stddev, direct.stddev);
    }
}

TEST(Pipeline, TimeRangeSelectsTheSamplesInside) {
    const auto s = synthetic_gyro_session(1);
    pipeline::AnalyzeOptions opt;
    opt.allan = false;
    opt.t_begin = 100.0;
    opt.t_end = 199.995;  // inclusive of the sample at 199.99
    const auto r = pipeline::analyze(s, opt);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    EXPECT_EQ(r.first_sample, 10000u);
    EXPECT_EQ(r.samples, 10000u);
    const session::DoubleView part(s.channels[0].values, 10000, 10000);
    EXPECT_DOUBLE_EQ(r.channels[0].stats.mean, analysis::compute_stats(part.span()).mean);
}

TEST(Pipeline, UnknownChannelIsNamedInTheError) {
    const auto s = synthetic_gyro_session(2);
    pipeline::AnalyzeOptions opt;
    opt.channels = {"gyro_q"};
    const auto r = pipeline::analyze(s, opt);
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("gyro_q"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("gyro_x"), std::string::npos) << r.message;
}

TEST(Pipeline, CancelReturnsNoPartialResults) {
    const auto s = synthetic_gyro_session(3);
    const auto r = pipeline::analyze(s, {}, [](double) { return false; });
    EXPECT_EQ(r.status, Status::Cancelled);
    EXPECT_TRUE(r.channels.empty());
}

TEST(Pipeline, DatasheetComparisonUsesTheProfile) {
    const auto s = synthetic_gyro_session(4);
    pipeline::AnalyzeOptions opt;
    opt.datasheet = "VN-100";
    opt.datasheet_dirs = {imuwb::test::source_dir() / "resources" / "datasheets"};
    auto r = pipeline::analyze(s, opt);
    if (r.status == Status::Error && r.message.find("no datasheet profile") != std::string::npos) {
        opt.datasheet = "vn100";
        r = pipeline::analyze(s, opt);
    }
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    EXPECT_FALSE(r.datasheet_model.empty());
    EXPECT_FALSE(r.channels[0].comparison.empty());
    const auto j = pipeline::to_json(r);
    EXPECT_EQ(j["channels"].size(), 3u);
    EXPECT_TRUE(j["channels"][0].contains("datasheet_comparison"));
}

TEST(Pipeline, SessionWithoutRateIsRefused) {
    auto s = synthetic_gyro_session(5);
    s.rate_hz = 0;
    const auto r = pipeline::analyze(s, {});
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("rate"), std::string::npos);
}
