// Session -> .mat -> session keeps every sample, unit, quantity and the metadata; corrupt and
// truncated files give an error naming the file and the reason.
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "imuwb/matlab/mat_file.hpp"
#include "test_data.hpp"

using namespace imuwb::matlab;
using imuwb::session::Quantity;
using imuwb::session::Session;

namespace {

Session sample_session(std::size_t n) {
    Session s;
    s.source_path = "/data/run 7.txt";
    s.rate_hz = 40.0;
    s.device = {"VN-100T", "2", "0100012345", "2.1.0.0"};
    s.metadata = {{"operator", "b"}, {"notes", {"static", "bench"}}, {"baud", 115200}};
    s.report.loader = "vectornav-raw";
    s.report.clock = "assumed-rate";
    s.report.lines_total = n + 1;
    s.report.lines_bad = 1;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g;
    auto add = [&](const char* name, Quantity q, const char* unit) {
        imuwb::session::Channel c{name, q, unit, {}};
        for (std::size_t i = 0; i < n; ++i)
            c.values.push_back(g(rng));
        s.channels.push_back(std::move(c));
    };
    for (std::size_t i = 0; i < n; ++i)
        s.time_s.push_back(static_cast<double>(i) / 40.0);
    add("gyro_x", Quantity::AngularRate, "rad/s");
    add("accel_z", Quantity::SpecificForce, "m/s^2");
    add("mag_y", Quantity::MagneticField, "T");
    add("yaw", Quantity::Angle, "rad");
    add("odd name/with-chars", Quantity::Other, "counts");
    add("2nd", Quantity::Other, "");
    if (n > 5) {
        s.channels[0].values.set(3, std::numeric_limits<double>::quiet_NaN());  // a missing sample
        s.channels[1].values.set(5, -0.0);
    }
    return s;
}

void expect_same(const Session& a, const Session& b) {
    ASSERT_EQ(a.time_s.size(), b.time_s.size());
    for (std::size_t i = 0; i < a.time_s.size(); ++i)
        EXPECT_EQ(a.time_s[i], b.time_s[i]) << i;
    ASSERT_EQ(a.channels.size(), b.channels.size());
    for (std::size_t k = 0; k < a.channels.size(); ++k) {
        const auto& x = a.channels[k];
        const auto& y = b.channels[k];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.quantity, y.quantity) << x.name;
        EXPECT_EQ(x.unit, y.unit) << x.name;
        ASSERT_EQ(x.values.size(), y.values.size());
        for (std::size_t i = 0; i < x.values.size(); ++i) {
            if (std::isnan(x.values[i]))
                EXPECT_TRUE(std::isnan(y.values[i])) << x.name << " " << i;
            else
                EXPECT_EQ(x.values[i], y.values[i]) << x.name << " " << i;  // bit-exact doubles
        }
    }
    EXPECT_EQ(a.rate_hz, b.rate_hz);
    EXPECT_EQ(a.device.model, b.device.model);
    EXPECT_EQ(a.device.serial, b.device.serial);
    EXPECT_EQ(a.device.firmware, b.device.firmware);
    EXPECT_EQ(a.device.hardware_revision, b.device.hardware_revision);
    for (const auto& [k, v] : a.metadata.items())
        EXPECT_EQ(b.metadata.at(k), v) << k;
}

std::string error_of(const std::filesystem::path& p) {
    try {
        (void)read_mat(p);
    } catch (const MatError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(MatlabRoundTrip, V5KeepsEverySample) {
    const auto dir = imuwb::test::scratch_dir("matlab_roundtrip_v5");
    const Session s = sample_session(1000);
    write_mat(s, dir / "s.mat");
    const auto r = read_mat(dir / "s.mat");
    EXPECT_EQ(r.layout_kind, "imu-workbench");
    expect_same(s, r.session);
    EXPECT_EQ(r.session.report.loader, "matlab");
    EXPECT_EQ(r.session.report.clock, "file-time-column");
    EXPECT_EQ(r.session.metadata["matlab"]["original_report"]["loader"], "vectornav-raw");
    EXPECT_EQ(r.session.metadata["matlab"]["original_source_path"], "/data/run 7.txt");
    EXPECT_FALSE(std::filesystem::exists(dir / "s.mat.tmp"));
}

TEST(MatlabRoundTrip, V73AndUncompressedKeepEverySample) {
    const auto dir = imuwb::test::scratch_dir("matlab_roundtrip_v73");
    const Session s = sample_session(257);
    WriteOptions o;
    o.version = MatVersion::V73;
    write_mat(s, dir / "s73.mat", o);
    const auto r = read_mat(dir / "s73.mat");
    EXPECT_EQ(r.session.metadata["matlab"]["version"], "7.3");
    expect_same(s, r.session);
    WriteOptions plain;
    plain.compress = false;
    plain.variable = "my session";  // not an identifier: sanitised
    write_mat(s, dir / "plain.mat", plain);
    const auto p = read_mat(dir / "plain.mat");
    EXPECT_EQ(p.variable, "my_session");
    expect_same(s, p.session);
}

TEST(MatlabRoundTrip, EmptySessionAndMismatchedChannel) {
    const auto dir = imuwb::test::scratch_dir("matlab_roundtrip_edge");
    Session s = sample_session(3);
    s.channels[2].values.resize(s.channels[2].values.size() - 1);
    try {
        write_mat(s, dir / "bad.mat");
        FAIL();
    } catch (const MatError& e) {
        EXPECT_NE(std::string(e.what()).find("mag_y"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.mat"));
}

TEST(MatlabCorrupt, TruncatedAndGarbageFilesGiveAClearError) {
    const auto dir = imuwb::test::scratch_dir("matlab_corrupt");
    const Session s = sample_session(500);
    write_mat(s, dir / "good.mat");
    WriteOptions plain;
    plain.compress = false;
    write_mat(s, dir / "plain.mat", plain);
    for (const char* src : {"good.mat", "plain.mat"}) {
        const std::string bytes = imuwb::test::read_file(dir / src);
        for (std::size_t cut :
             {std::size_t{0}, std::size_t{10}, std::size_t{127}, std::size_t{128}, std::size_t{135},
              std::size_t{200}, bytes.size() / 2, bytes.size() - 1}) {
            const auto p = dir / ("cut_" + std::to_string(cut) + "_" + src);
            std::ofstream(p, std::ios::binary)
                .write(bytes.data(), static_cast<std::streamsize>(cut));
            const std::string m = error_of(p);
            EXPECT_NE(m.find(p.string()), std::string::npos) << cut << ": " << m;
            EXPECT_NE(m, "no error") << cut;
        }
        // A truncated file names the byte where it ends.
        const auto p = dir / ("half_" + std::string(src));
        std::ofstream(p, std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
        EXPECT_NE(error_of(p).find("truncated at byte " + std::to_string(bytes.size() / 2)),
                  std::string::npos)
            << error_of(p);
    }
    // Flipped bytes inside the (compressed) data: an error or a session, never a crash.
    std::string bytes = imuwb::test::read_file(dir / "good.mat");
    for (std::size_t i = 200; i < bytes.size(); i += 97)
        bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    std::ofstream(dir / "flipped.mat", std::ios::binary) << bytes;
    try {
        (void)read_mat(dir / "flipped.mat");
    } catch (const MatError& e) {
        EXPECT_NE(std::string(e.what()).find("flipped.mat"), std::string::npos);
    }
    std::ofstream(dir / "text.mat") << std::string(300, 'x');
    EXPECT_NE(error_of(dir / "text.mat").find("not a MATLAB v5/v7.3 MAT-file"), std::string::npos);
    EXPECT_NE(error_of(dir / "missing.mat").find("no such file"), std::string::npos);
}
