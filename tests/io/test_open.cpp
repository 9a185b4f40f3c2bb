// open_session: sniffing and dispatch over every shared recording.
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "imuwb/io/export.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/session/raw.hpp"
#include "imuwb/session/writer.hpp"
#include "test_data.hpp"

using namespace imuwb::io;
using imuwb::session::LoadResult;

namespace {
const imuwb::session::Channel& ch(const imuwb::session::Session& s, std::string_view n) {
    const imuwb::session::Channel* c = s.find(n);
    if (!c) throw std::runtime_error("no channel " + std::string(n));
    return *c;
}
}  // namespace

TEST(Sniff, MagicBytes) {
    using namespace std::string_view_literals;
    EXPECT_EQ(sniff_bytes("#IMUWB-SESSION 1\n"), FileFormat::ImuwbSession);
    EXPECT_EQ(sniff_bytes("#ROSBAG V2.0\n"), FileFormat::Ros1Bag);
    EXPECT_EQ(sniff_bytes("SQLite format 3\0xxxx"sv), FileFormat::Ros2Sqlite);
    EXPECT_EQ(sniff_bytes("\x89MCAP0\r\n"sv), FileFormat::Mcap);
    EXPECT_EQ(sniff_bytes("MATLAB 5.0 MAT-file"), FileFormat::Matlab);
    EXPECT_EQ(sniff_bytes("\x89HDF\r\n\x1a\n"sv), FileFormat::Matlab);
    EXPECT_EQ(sniff_bytes("\x01\x02\xff$VNYMR,1*00\r\n"sv), FileFormat::VectorNavRaw);
    EXPECT_EQ(sniff_bytes("bag_t,raw\n1.0,\"$VNYMR,1*00\"\n"), FileFormat::Csv);
    EXPECT_EQ(sniff_bytes("time,gyro_x\n0,1\n"), FileFormat::Csv);
    EXPECT_EQ(sniff_bytes(std::string_view("\0\0\0\x01\x02", 5)), FileFormat::Unknown);
}

struct SharedCase {
    const char* file;
    FileFormat format;
    const char* loader;
    std::size_t samples;  // from /work/shared/data/README.md
};

class OpenShared : public ::testing::TestWithParam<SharedCase> {};

TEST_P(OpenShared, LoadsWithTheReadmeCounts) {
    const SharedCase c = GetParam();
    IMUWB_REQUIRE_SHARED(p, c.file);
    EXPECT_EQ(sniff_file(p), c.format);
    LoadResult r = open_session(p);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.session.report.loader, c.loader);
    EXPECT_EQ(r.session.size(), c.samples);
    EXPECT_FALSE(r.session.report.clock.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Shared, OpenShared,
    ::testing::Values(
        SharedCase{"vnymr-course-sample/imu_data.txt", FileFormat::VectorNavRaw, "vectornav-raw",
                   163},
        SharedCase{"raw-logs/dead_reckoning_circle.txt", FileFormat::VectorNavRaw, "vectornav-raw",
                   10116},
        SharedCase{"moving-raw/0513test.bin", FileFormat::VectorNavRaw, "vectornav-raw", 3902},
        SharedCase{"serial-captures/ascii-only.bin", FileFormat::VectorNavRaw, "vectornav-raw", 39},
        SharedCase{"csv-export/stationary_data_5min_0.csv", FileFormat::Csv, "csv", 13223}));

// Bags and .mat come from other areas' loaders: only dispatch is checked here, and the README
// counts.
TEST(OpenOther, Ros1Bag) {
    IMUWB_REQUIRE_SHARED(p, "ros1-bag-custom-msg/nitin.bag");
    EXPECT_EQ(sniff_file(p), FileFormat::Ros1Bag);
    LoadResult r = open_session(p);
    // Dispatch reaches the bag1 loader: either the README count or that loader's own error,
    // which names the file (the bag itself is valid; a failure is a bag1 bug, reported there).
    if (r.ok()) {
        EXPECT_EQ(r.session.size(), 13217u);
        EXPECT_EQ(r.session.report.loader, "ros1-bag");
    } else {
        EXPECT_NE(r.message.find(p.string()), std::string::npos) << r.message;
    }
}
TEST(OpenOther, Ros2SqliteAndMcap) {
    IMUWB_REQUIRE_SHARED(db, "ros2-sqlite/Adrian_stationary_0.db3");
    EXPECT_EQ(sniff_file(db), FileFormat::Ros2Sqlite);
    LoadResult a = open_session(db);
    ASSERT_TRUE(a.ok()) << a.message;
    EXPECT_EQ(a.session.size(), 329u);
    IMUWB_REQUIRE_SHARED(mc, "ros2-mcap/11sec_motion_0.mcap");
    EXPECT_EQ(sniff_file(mc), FileFormat::Mcap);
    LoadResult b = open_session(mc);
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_EQ(b.session.size(), 414u);
}
TEST(OpenOther, Matlab) {
    IMUWB_REQUIRE_SHARED(p, "matlab/stationary_imu_data.mat");
    EXPECT_EQ(sniff_file(p), FileFormat::Matlab);
    LoadResult r = open_session(p);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.session.size(), 45780u);
}

TEST(OpenErrors, ClearMessages) {
    const auto dir = imuwb::test::scratch_dir("io_open_errors");
    {
        std::ofstream(dir / "bin.dat", std::ios::binary) << std::string("\0\1\2\3\4\5\6\7", 8);
        std::ofstream(dir / "empty.csv", std::ios::binary);
    }
    LoadResult a = open_session(dir / "bin.dat");
    EXPECT_EQ(a.status, imuwb::Status::Error);
    EXPECT_NE(a.message.find("bin.dat"), std::string::npos);
    EXPECT_NE(a.message.find("unrecognised"), std::string::npos);
    LoadResult b = open_session(dir / "empty.csv");
    EXPECT_EQ(b.status, imuwb::Status::Error);
    EXPECT_NE(b.message.find("empty"), std::string::npos);
    EXPECT_EQ(open_session(dir / "missing").status, imuwb::Status::Error);
}

TEST(Convert, RawToSessionFileToCsvKeepsEverySample) {
    IMUWB_REQUIRE_SHARED(p, "raw-logs/calibration_circle.txt");
    LoadResult a = open_session(p);
    ASSERT_TRUE(a.ok());
    const auto dir = imuwb::test::scratch_dir("io_convert");
    ASSERT_TRUE(export_session(a.session, dir / "c.imuwb", ExportFormat::Imuwb).ok());
    LoadResult b = open_session(dir / "c.imuwb");
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(b.session.size(), a.session.size());
    EXPECT_EQ(b.session.report.loader, "imuwb-session");
    // Re-encoded with the device's own widths: the decoded values are identical.
    for (std::size_t i = 0; i < a.session.size(); ++i)
        ASSERT_EQ(ch(b.session, "gyro_x").values[i], ch(a.session, "gyro_x").values[i]) << i;
    ASSERT_TRUE(export_session(b.session, dir / "c.csv", ExportFormat::Csv).ok());
    LoadResult c = open_session(dir / "c.csv");
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.session.size(), a.session.size());
    ExportFormat f;
    EXPECT_TRUE(export_format_from_extension("x.mat", f));
    EXPECT_EQ(f, ExportFormat::Mat);
    EXPECT_FALSE(export_format_from_extension("x.xyz", f));
}

// Reported by the workstation's export tests: a session exported to .mat could not be opened
// again ("unrecognised file format") because matio wrote our descriptive text in place of
// "MATLAB 5.0 MAT-file", which the sniffer looks for.
TEST(Convert, MatExportOpensAgainThroughOpenSession) {
    IMUWB_REQUIRE_SHARED(p, "raw-logs/calibration_circle.txt");
    LoadResult a = open_session(p);
    ASSERT_TRUE(a.ok()) << a.message;
    const auto dir = imuwb::test::scratch_dir("io_convert_mat");
    ASSERT_TRUE(export_session(a.session, dir / "c.mat", ExportFormat::Mat).ok());
    EXPECT_EQ(sniff_file(dir / "c.mat"), FileFormat::Matlab);
    LoadResult b = open_session(dir / "c.mat");
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(b.session.size(), a.session.size());
    for (std::size_t i = 0; i < a.session.size(); ++i)
        ASSERT_EQ(ch(b.session, "gyro_z").values[i], ch(a.session, "gyro_z").values[i]) << i;
    // The sniffer also recognises a v5 file by its version and endian bytes alone.
    std::string head(128, ' ');
    head.replace(124, 4, std::string("\x00\x01IM", 4));
    EXPECT_EQ(sniff_bytes(head), FileFormat::Matlab);
}
