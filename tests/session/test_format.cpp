// The session format: record encoding, writer -> reader round trip, hostile files.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include <stdexcept>
#include "imuwb/protocol/checksum.hpp"
#include "imuwb/session/format.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/session/recording_name.hpp"
#include "imuwb/session/writer.hpp"
#include "session_test_util.hpp"
#include "test_data.hpp"

using imuwb::test::ch;
using namespace imuwb::session;
namespace fmt = imuwb::session::format;

namespace {
// A verified real line (vectornav-protocol.md section 1.2, checksum OK).
const std::string kVerifiedYmrLine =
    "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,-00."
    "000018,+00."
    "001122,-00.000551*69";

void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

std::string header() {
    return std::string(fmt::kMagic) + "\n#META {\"format\":\"imuwb-session\",\"version\":1}\n";
}

bool has_warning(const LoadReport& r, const std::string& needle) {
    for (const auto& w : r.warnings)
        if (w.find(needle) != std::string::npos) return true;
    return false;
}
}  // namespace

TEST(SessionFormat, LineRecordForPrintableCrLf) {
    std::string out;
    fmt::append_received(out, 123, kVerifiedYmrLine + "\r\n");
    EXPECT_EQ(out, "123\t" + kVerifiedYmrLine + "\n");
    fmt::Record r;
    std::string err;
    ASSERT_TRUE(fmt::parse_record(std::string_view(out).substr(0, out.size() - 1), r, err)) << err;
    EXPECT_EQ(r.kind, fmt::RecordKind::Line);
    EXPECT_EQ(r.time_ns, 123);
    EXPECT_EQ(fmt::received_bytes(r), kVerifiedYmrLine + "\r\n");
}

TEST(SessionFormat, BytesRecordKeepsEverythingExactly) {
    const std::string odd[] = {
        kVerifiedYmrLine + "\n",         std::string("\xFA\x01\x28\x01\x00\xff", 6),
        "!looks like hex\r\n",           "~marker-like\r\n",
        std::string("$VN\0\x7f\r\n", 7), ""};
    for (const auto& bytes : odd) {
        std::string out;
        fmt::append_received(out, -5, bytes);
        ASSERT_EQ(out.back(), '\n');
        EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line per record";
        fmt::Record r;
        std::string err;
        ASSERT_TRUE(fmt::parse_record(std::string_view(out).substr(0, out.size() - 1), r, err))
            << err;
        EXPECT_EQ(fmt::received_bytes(r), bytes);
        EXPECT_EQ(r.time_ns, -5);
    }
}

TEST(SessionFormat, BadRecordsAreRejectedWithReason) {
    fmt::Record r;
    std::string err;
    EXPECT_FALSE(fmt::parse_record("no tab here", r, err));
    EXPECT_NE(err.find("TAB"), std::string::npos);
    EXPECT_FALSE(fmt::parse_record("12x\t$VN", r, err));
    EXPECT_FALSE(fmt::parse_record("1\t!abc", r, err));
    EXPECT_NE(err.find("odd"), std::string::npos);
    EXPECT_FALSE(fmt::parse_record("1\t!zz", r, err));
    EXPECT_FALSE(fmt::parse_record("1\t~", r, err));
    EXPECT_FALSE(fmt::parse_record("99999999999999999999999\tx", r, err));
}

TEST(SessionWriterReader, RoundTripKeepsEveryLineAndMetadata) {
    const auto dir = imuwb::test::scratch_dir("session_roundtrip");
    const auto path = dir / "a.imuwb";
    RecordingInfo info;
    info.device = {"VN-100", "2", "0100012345", "2.1.0.0"};
    info.config = {{"async_type", "YMR"}, {"rate_hz", 40}, {"baud", 115200}};
    info.notes = "bench test";
    const int n = 500;
    {
        SessionWriter w;
        w.open(path, info);
        for (int i = 0; i < n; ++i)
            w.write_line(1'000'000'000LL + i * 25'000'000LL, kVerifiedYmrLine);
        w.write_received(1'000'000'000LL + n * 25'000'000LL, std::string("\xFA\x00garbage", 9));
        w.write_marker(1'000'000'000LL + n * 25'000'000LL, "GAP", {{"reason", "reconnect"}});
        w.close();
    }
    LoadResult r = load_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    const Session& s = r.session;
    EXPECT_EQ(s.report.loader, "imuwb-session");
    EXPECT_EQ(s.report.clock, "host-monotonic");
    EXPECT_TRUE(s.report.closed_cleanly);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(s.report.lines_good, static_cast<std::uint64_t>(n));
    EXPECT_EQ(s.report.lines_total, static_cast<std::uint64_t>(n) + 1);  // + the garbage frame
    EXPECT_EQ(s.report.lines_bad, 1u);
    EXPECT_NEAR(s.rate_hz, 40.0, 1e-6);  // 1e-6: 25 ms steps written in integer ns
    EXPECT_NEAR(s.duration_s(), (n - 1) * 0.025, 1e-9);
    // gyro_z of the line is -00.000551 rad/s (the field as written), held as the nearest float
    // (the unit's 6 digits; session/column.hpp), and read back as that float exactly.
    EXPECT_TRUE(ch(s, "gyro_z").values.is_f32());
    EXPECT_EQ(ch(s, "gyro_z").values[0], static_cast<double>(-0.000551f));
    EXPECT_FLOAT_EQ(static_cast<float>(ch(s, "mag_x").values[0]), -0.0049e-4f);  // G -> T
    EXPECT_EQ(s.device.serial, "0100012345");
    EXPECT_EQ(s.metadata["config"]["baud"], 115200);
    EXPECT_EQ(s.metadata["notes"], "bench test");
    EXPECT_EQ(s.metadata["trailer"]["lines"], n);
    ASSERT_TRUE(s.metadata.contains("markers"));
    EXPECT_EQ(s.metadata["markers"][0]["type"], "GAP");

    // The raw records give back the exact bytes.
    std::string all;
    SessionFileInfo fi;
    LoadReport rep;
    auto rr = read_session_records(
        path,
        [&](const fmt::Record& rec, std::uint64_t) {
            all += fmt::received_bytes(rec);
            return true;
        },
        fi, rep);
    ASSERT_EQ(rr.status, imuwb::Status::Ok);
    std::string expect;
    for (int i = 0; i < n; ++i)
        expect += kVerifiedYmrLine + "\r\n";
    expect += std::string("\xFA\x00garbage", 9);
    EXPECT_EQ(all, expect);
}

TEST(SessionWriterReader, MissingTrailerMeansNotClosedCleanly) {
    const auto dir = imuwb::test::scratch_dir("session_unclosed");
    const auto path = dir / "b.imuwb";
    write_text(path, header() + "1000\t" + kVerifiedYmrLine + "\n2000\t" + kVerifiedYmrLine +
                         "\n3000\t$VNYMR,+100");
    LoadResult r = load_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.session.report.closed_cleanly);
    EXPECT_EQ(r.session.size(), 2u);
    EXPECT_TRUE(has_warning(r.session.report, "not closed cleanly"));
    EXPECT_TRUE(has_warning(r.session.report, ":5: truncated last record"));
}

TEST(SessionWriterReader, HostileFilesGiveClearErrors) {
    const auto dir = imuwb::test::scratch_dir("session_hostile");
    struct Case {
        std::string text, expect;
    } cases[] = {
        {"", "empty file"},
        {"hello\n", ":1: not an IMU Workbench session"},
        {"#IMUWB-SESSION 7\n#META {}\n", "unsupported session format version"},
        {std::string(fmt::kMagic) + "\n", "expected '#META"},
        {std::string(fmt::kMagic) + "\n#META {\"a\":\n", ":2: metadata is not valid JSON"},
        {std::string(fmt::kMagic) + "\n#META [1,2]\n", ":2: metadata must be a JSON object"},
        {std::string(fmt::kMagic) + "\nxx", "file ends inside the session header"},
    };
    int k = 0;
    for (const auto& c : cases) {
        const auto p = dir / ("h" + std::to_string(k++) + ".imuwb");
        write_text(p, c.text);
        LoadResult r = load_session(p);
        EXPECT_EQ(r.status, imuwb::Status::Error) << c.text;
        EXPECT_NE(r.message.find(c.expect), std::string::npos) << r.message;
        EXPECT_NE(r.message.find(p.string()), std::string::npos) << r.message;
    }
    EXPECT_EQ(load_session(dir / "does-not-exist").status, imuwb::Status::Error);
}

TEST(SessionWriterReader, BadRecordsAreSkippedNamedAndCounted) {
    const auto dir = imuwb::test::scratch_dir("session_badrecords");
    const auto p = dir / "c.imuwb";
    std::string bad_checksum = kVerifiedYmrLine;
    bad_checksum.back() = '0';
    write_text(p, header() + "1000\t" + kVerifiedYmrLine + "\nnonsense\n2000\t!0g\n3000\t" +
                      bad_checksum + "\n4000\t" + kVerifiedYmrLine + "\n#END {\"lines\":5}\n");
    LoadResult r = load_session(p);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.session.size(), 2u);
    EXPECT_EQ(r.session.report.lines_bad, 3u);
    EXPECT_TRUE(r.session.report.closed_cleanly);
    EXPECT_TRUE(has_warning(r.session.report, ":4: bad record"));
    EXPECT_TRUE(has_warning(r.session.report, ":6: BadChecksum") ||
                has_warning(r.session.report, ":6: bad"));
}

TEST(SessionWriterReader, ProgressAndCancel) {
    const auto dir = imuwb::test::scratch_dir("session_cancel");
    const auto p = dir / "d.imuwb";
    {
        SessionWriter w;
        w.open(p, {});
        for (int i = 0; i < 100; ++i)
            w.write_line(i, kVerifiedYmrLine);
    }
    int calls = 0;
    LoadResult r = load_session(p, [&](double f) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
        ++calls;
        return false;
    });
    EXPECT_EQ(r.status, imuwb::Status::Cancelled);
    EXPECT_GE(calls, 1);
}

TEST(SessionWriter, FlushesWithinTwoHundredMilliseconds) {
    const auto dir = imuwb::test::scratch_dir("session_flush");
    const auto p = dir / "e.imuwb";
    SessionWriter w;
    w.open(p, {});
    w.write_line(1, kVerifiedYmrLine);
    const auto before = std::filesystem::file_size(p);
    std::this_thread::sleep_for(
        std::chrono::milliseconds(450));  // 200 ms promise + scheduling slack
    const auto after = std::filesystem::file_size(p);
    EXPECT_EQ(after - before, std::string("1\t").size() + kVerifiedYmrLine.size() + 1);
    w.close();
}

TEST(SessionWriter, OpenFailureNamesTheFile) {
    SessionWriter w;
    try {
        w.open("/nonexistent-dir/x.imuwb", {});
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.imuwb"), std::string::npos);
    }
}

TEST(SessionWriter, NeverReplacesAnExistingRecordingUnlessAsked) {
    const auto dir = imuwb::test::scratch_dir("session_no_replace");
    const auto p = dir / "kept.imuwb";
    {
        SessionWriter w;
        w.open(p, {});
        for (int i = 0; i < 50; ++i)
            w.write_line(i, kVerifiedYmrLine);
    }
    const std::string before = imuwb::test::read_file(p);
    SessionWriter again;
    try {
        again.open(p, {});
        FAIL() << "an existing recording was opened for writing without being asked";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(p.string()), std::string::npos) << what;
        EXPECT_NE(what.find("already exists"), std::string::npos) << what;
    }
    EXPECT_FALSE(again.is_open());
    EXPECT_EQ(imuwb::test::read_file(p), before) << "the refused open changed the file";
    WriterOptions replace;
    replace.replace_existing = true;
    again.open(p, {}, replace);
    again.write_line(1, kVerifiedYmrLine);
    again.close();
    const LoadResult r = load_session(p);
    ASSERT_EQ(r.status, imuwb::Status::Ok) << r.message;
    EXPECT_EQ(r.session.size(), 1u);
}

TEST(RecordingName, ATakenNameGetsTheNextCounterAndTheFolderNeedNotExist) {
    const auto dir = imuwb::test::scratch_dir("session_names") / "not-yet";
    const auto when = std::chrono::system_clock::now();
    const std::string stamp = recording_stamp(when);
    ASSERT_EQ(stamp.size(), 15u) << stamp;  // YYYYMMDD-HHMMSS
    EXPECT_EQ(stamp[8], '-');
    const auto first = unique_recording_path(dir, "vn100", when);
    EXPECT_EQ(first, dir / ("vn100-" + stamp + ".imuwb"));
    std::filesystem::create_directories(dir);
    std::ofstream(first) << "taken";
    const auto second = unique_recording_path(dir, "vn100", when);
    EXPECT_EQ(second, dir / ("vn100-" + stamp + "-2.imuwb"));
    std::ofstream(second) << "taken";
    EXPECT_EQ(unique_recording_path(dir, "vn100", when), dir / ("vn100-" + stamp + "-3.imuwb"));
}
