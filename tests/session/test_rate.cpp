// The sample rate of a session whose times are host receive times: a USB serial adapter hands
// over several lines per read, all stamped alike, so many steps are zero and the positive ones
// are burst intervals. Known answers: 200 Hz delivered three lines per 15 ms read.
#include <cmath>

#include <gtest/gtest.h>

#include "imuwb/session/builder.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/session/writer.hpp"
#include "test_data.hpp"

using namespace imuwb::session;

namespace {
constexpr double kRate = 200.0;
constexpr int kPerRead = 3;               // lines per read
constexpr double kReadPeriod = 0.015;     // s: 3 lines of a 200 Hz stream
constexpr double kRateTolerance = 0.005;  // relative: one partial burst over 3000 samples

double burst_time(int i) {
    return std::floor(i / kPerRead) * kReadPeriod;
}

const std::string kLine =
    "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,-00."
    "000018,+00.001122,-00.000551*69";
}  // namespace

// Regression: the median positive step (15 ms) made this stream a 66.7 Hz one.
TEST(SessionRate, BurstsOfEqualTimesAreCountedNotTakenForThePeriod) {
    SessionBuilder b;
    const int n = 3000;
    for (int i = 0; i < n; ++i)
        b.add_row(burst_time(i), {{"gyro_x", 0.001 * i}});
    const Session s = b.finish(LoadReport{});
    EXPECT_NEAR(s.rate_hz, kRate, kRate * kRateTolerance);
    bool told = false;
    for (const auto& w : s.report.warnings)
        told = told || w.find("received in bursts") != std::string::npos;
    EXPECT_TRUE(told);
}

TEST(SessionRate, EvenTimesKeepTheMedianStepAndSayNothing) {
    SessionBuilder b;
    for (int i = 0; i < 1000; ++i)
        b.add_row(i / kRate, {{"gyro_x", 0.0}});
    const Session s = b.finish(LoadReport{});
    EXPECT_NEAR(s.rate_hz, kRate, 1e-9);  // 1e-9 Hz: exact steps
    for (const auto& w : s.report.warnings)
        EXPECT_EQ(w.find("bursts"), std::string::npos) << w;
}

TEST(SessionRate, ARecordingTakesTheUnitsConfiguredRateWhenTheSamplesAgree) {
    const auto dir = imuwb::test::scratch_dir("session_rate_config");
    auto record = [&](const std::filesystem::path& p, double configured) {
        RecordingInfo info;
        info.config = {{"async_type", "YMR"}, {"rate_hz", configured}};
        SessionWriter w;
        w.open(p, info);
        for (int i = 0; i < 3000; ++i)
            w.write_line(static_cast<std::int64_t>(1e9 + burst_time(i) * 1e9), kLine);
        w.close();
    };
    record(dir / "agree.imuwb", kRate);
    const LoadResult a = load_session(dir / "agree.imuwb");
    ASSERT_TRUE(a.ok()) << a.message;
    EXPECT_EQ(a.session.rate_hz, kRate);  // exactly the configured rate

    record(dir / "disagree.imuwb", 100.0);  // configured 100 Hz, 200 Hz arrived
    const LoadResult d = load_session(dir / "disagree.imuwb");
    ASSERT_TRUE(d.ok()) << d.message;
    EXPECT_NEAR(d.session.rate_hz, kRate, kRate * kRateTolerance);
    bool told = false;
    for (const auto& w : d.session.report.warnings)
        told = told || w.find("configured for 100") != std::string::npos;
    EXPECT_TRUE(told);
}
