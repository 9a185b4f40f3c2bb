// CSV import (detection, mapping, the shared csv-export file) and export round trips.
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include <stdexcept>
#include "imuwb/session/builder.hpp"
#include "imuwb/session/csv.hpp"
#include "imuwb/session/raw.hpp"
#include "session_test_util.hpp"
#include "test_data.hpp"

using imuwb::test::ch;
using namespace imuwb::session;

TEST(CsvImport, SharedCsvExportUsesTheRawColumn) {
    IMUWB_REQUIRE_SHARED(p, "csv-export/stationary_data_5min_0.csv");
    LoadResult r = load_csv(p);
    ASSERT_TRUE(r.ok()) << r.message;
    const Session& s = r.session;
    // README: 13223 rows, 330.55 s, 40 Hz.
    EXPECT_EQ(s.size(), 13223u);
    EXPECT_EQ(s.report.lines_good, 13223u);
    EXPECT_NEAR(s.duration_s(), 330.55, 0.01);  // 0.01 s: the stamps jitter by a few ms
    EXPECT_NEAR(s.rate_hz, 40.0, 0.05);         // 0.05 Hz: median of jittered 25 ms steps
    EXPECT_EQ(s.report.clock, "file-time-column");
    EXPECT_EQ(s.metadata["csv"]["raw_column"], "raw");
    // First row's raw line ends "...,-00.005406,-00.000484,+00.000833*64": gyro_x = -0.005406
    // rad/s; the file's gyro_x column says -8.447e-06 (wrong, see README).
    EXPECT_DOUBLE_EQ(ch(s, "gyro_x").values[0], -0.005406);
    EXPECT_DOUBLE_EQ(ch(s, "accel_z").values[0], -9.851);
    EXPECT_DOUBLE_EQ(ch(s, "mag_y").values[0], 0.2479e-4);
}

TEST(CsvImport, RostopicEchoStyle) {
    const std::string text =
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.orientation.x,field."
        "orientation.y,"
        "field.orientation.z,field.orientation.w,field.angular_velocity.x,field.angular_velocity.y,"
        "field.angular_velocity.z,field.linear_acceleration.x,field.linear_acceleration.y,"
        "field.linear_acceleration.z\n"
        "1600000000000000000,1,1600000000000000000,imu,0,0,0,1,0.01,0.02,0.03,0.1,0.2,-9.8\n"
        "1600000000025000000,2,1600000000025000000,imu,0,0,0,1,0.01,0.02,0.03,0.1,0.2,-9.8\n"
        "1600000000050000000,3,1600000000050000000,imu,0,0,0,1,0.01,0.02,0.03,0.1,0.2,-9.8\n";
    LoadResult r = load_csv_text(text, "echo.csv");
    ASSERT_TRUE(r.ok()) << r.message;
    const Session& s = r.session;
    ASSERT_EQ(s.size(), 3u);
    EXPECT_NEAR(s.time_s[2], 0.05, 1e-6);  // 1e-6 s: ns epoch values rounded to double (ulp 256 ns)
    EXPECT_EQ(ch(s, "gyro_y").values[1], 0.02);
    EXPECT_EQ(ch(s, "accel_z").values[0], -9.8);
    ASSERT_NE(s.find("yaw"), nullptr);  // from the identity quaternion
    EXPECT_NEAR(ch(s, "yaw").values[0], 0.0, 1e-12);
}

TEST(CsvImport, DelimitersHeaderlessAndUnits) {
    // Semicolons, ms time column.
    LoadResult a =
        load_csv_text("time_ms;gyro_x;acc_z\n0;0.1;-9.8\n5;0.2;-9.7\n10;0.3;-9.6\n", "a");
    ASSERT_TRUE(a.ok()) << a.message;
    EXPECT_EQ(a.session.metadata["csv"]["delimiter"], ";");
    EXPECT_NEAR(a.session.time_s[2], 0.010, 1e-12);
    EXPECT_NEAR(a.session.rate_hz, 200.0, 1e-6);
    // Tabs, microseconds detected by the median step (2500 us).
    LoadResult b = load_csv_text("t\twx\n0\t1\n2500\t2\n5000\t3\n", "b");
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_NEAR(b.session.time_s[2], 0.005, 1e-12);
    EXPECT_NE(b.session.find("gyro_x"), nullptr);
    // Whitespace, no header: column 1 is time (it increases), others keep their names.
    LoadResult c = load_csv_text("0.0  1.5  2\n0.1  1.6  3\n0.2  1.7  4\n", "c");
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.session.size(), 3u);
    EXPECT_NE(c.session.find("col2"), nullptr);
    EXPECT_NEAR(c.session.rate_hz, 10.0, 1e-9);
    // Column map override and no time column: assumed 40 Hz.
    CsvOptions o;
    o.column_map = {{"foo", "gyro_z"}, {"bar", "-"}};
    o.time_column = "-";
    LoadResult d = load_csv_text("foo,bar\n1,2\n3,4\n", "d", o);
    ASSERT_TRUE(d.ok()) << d.message;
    EXPECT_EQ(d.session.report.clock, "assumed-rate");
    EXPECT_EQ(ch(d.session, "gyro_z").values[1], 3.0);
    EXPECT_EQ(d.session.find("bar"), nullptr);
    // Degrees and Gauss by magnitude.
    LoadResult e = load_csv_text("time,yaw,mag_x\n0,90,0.25\n1,180,0.3\n", "e");
    ASSERT_TRUE(e.ok());
    EXPECT_NEAR(ch(e.session, "yaw").values[1], std::numbers::pi, 1e-12);
    EXPECT_NEAR(ch(e.session, "mag_x").values[0], 0.25e-4, 1e-18);
}

TEST(CsvImport, GuessChannel) {
    EXPECT_EQ(guess_channel("field.angular_velocity.x"), "gyro_x");
    EXPECT_EQ(guess_channel("gyroZ"), "gyro_z");
    EXPECT_EQ(guess_channel("acc_y"), "accel_y");
    EXPECT_EQ(guess_channel("accel_x (m/s^2)"), "accel_x");
    EXPECT_EQ(guess_channel("field.magnetic_field.z"), "mag_z");
    EXPECT_EQ(guess_channel("field.orientation.w"), "quat_w");
    EXPECT_EQ(guess_channel("Yaw"), "yaw");
    EXPECT_EQ(guess_channel("bag_t"), "");
    EXPECT_EQ(guess_channel("index"), "");
}

TEST(CsvImport, BadRowsNamedAndSkipped) {
    LoadResult r = load_csv_text("time,gyro_x\n0,1\n0.1,abc\n0.2\n0.3,4\n", "bad.csv");
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.session.size(), 2u);
    EXPECT_EQ(r.session.report.lines_bad, 2u);
    bool l3 = false, l4 = false;
    for (const auto& w : r.session.report.warnings) {
        l3 |= w.find("bad.csv:3:") != std::string::npos;
        l4 |= w.find("bad.csv:4:") != std::string::npos;
    }
    EXPECT_TRUE(l3);
    EXPECT_TRUE(l4);
    EXPECT_EQ(load_csv_text("", "empty.csv").status, imuwb::Status::Error);
    EXPECT_EQ(load_csv_text("a,b\n", "hdr.csv").status, imuwb::Status::Error);
    EXPECT_EQ(load_csv("/nonexistent.csv").status, imuwb::Status::Error);
}

TEST(CsvRoundTrip, SessionToCsvToSessionKeepsEverySample) {
    SessionBuilder b;
    for (int i = 0; i < 1000; ++i) {
        const double t = i * 0.005;
        if (i % 7 == 3)  // rows lacking the magnetometer
            b.add_row(t, {{"gyro_x", std::sin(t) * 1e-3},
                          {"accel_z", -9.80665 + 1e-7 * i},
                          {"extra", i * 1.0}});
        else
            b.add_row(t, {{"gyro_x", std::sin(t) * 1e-3},
                          {"accel_z", -9.80665 + 1e-7 * i},
                          {"mag_x", 2.1e-5 + 1e-9 * i},
                          {"extra", i * 1.0}});
    }
    Session s = b.finish();
    std::ostringstream os;
    ASSERT_TRUE(write_csv(s, os));
    LoadResult r = load_csv_text(os.str(), "rt.csv");
    ASSERT_TRUE(r.ok()) << r.message;
    const Session& t = r.session;
    ASSERT_EQ(t.size(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        ASSERT_EQ(t.time_s[i], s.time_s[i]) << i;
    for (const auto& c : s.channels) {
        const Channel* d = t.find(c.name);
        ASSERT_NE(d, nullptr) << c.name;
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (std::isnan(c.values[i]))
                ASSERT_TRUE(std::isnan(d->values[i])) << c.name << i;
            else
                ASSERT_EQ(d->values[i], c.values[i])
                    << c.name << i;  // bit-exact (shortest round trip)
        }
    }
    EXPECT_EQ(t.channels.size(), s.channels.size());  // all-empty standard columns dropped
}

TEST(CsvRoundTrip, RawLogThroughCsvKeepsEverySample) {
    IMUWB_REQUIRE_SHARED(p, "vnymr-course-sample/imu_data.txt");
    LoadResult a = load_vectornav_raw(p);
    ASSERT_TRUE(a.ok());
    const auto dir = imuwb::test::scratch_dir("csv_roundtrip");
    ASSERT_TRUE(write_csv(a.session, dir / "x.csv"));
    LoadResult b = load_csv(dir / "x.csv");
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(b.session.size(), 163u);
    for (const auto* n : {"gyro_x", "accel_y", "mag_z", "yaw", "roll"})
        for (std::size_t i = 0; i < 163; ++i)
            ASSERT_EQ(ch(b.session, n).values[i], ch(a.session, n).values[i]);
}

// Regression (found by fuzz_session_csv): when the first complete row had a raw "$VN" line in a
// column whose header looks like time ("bag_t"), that column was taken as the time column while
// holding no numbers, and the loader read past an empty vector.
TEST(CsvImport, RawLineInATimeNamedColumnIsNotTakenForTime) {
    const std::string text =
        "bag_t,gyro_x\n"
        "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551*69,0.5\n";
    const auto r = imuwb::session::load_csv_text(text, "odd.csv");
    if (r.ok()) {
        EXPECT_EQ(r.session.report.clock.find("file-time-column"), std::string::npos);
    } else {
        EXPECT_NE(r.message.find("odd.csv"), std::string::npos) << r.message;
    }
}
