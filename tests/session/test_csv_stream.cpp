// The CSV loader reads files block by block: lines cut by a block boundary, CR LF endings, a
// last line without a newline, progress and cancel, and a file that has no lines at all.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "imuwb/session/csv.hpp"
#include "test_data.hpp"

using namespace imuwb::session;

namespace {

// A CSV of `rows` rows, about 50 bytes each, with CR LF line ends and no final newline; the
// loader's 4 MiB blocks cut lines at their boundaries.
std::string big_csv(std::size_t rows) {
    std::string s = "# written by test_csv_stream\r\ntime_s,gyro_x,gyro_y,accel_z,note\r\n";
    s.reserve(rows * 64);
    for (std::size_t i = 0; i < rows; ++i) {
        s += std::to_string(static_cast<double>(i) * 0.005) + "," +
             std::to_string(1e-3 * std::sin(0.1 * static_cast<double>(i))) + "," +
             std::to_string(static_cast<double>(i % 97) * 1e-4) + ",-9.80665,row" +
             std::to_string(i);
        if (i + 1 < rows) s += "\r\n";
    }
    return s;
}

void write_file(const std::filesystem::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary) << s;
}

}  // namespace

TEST(CsvStream, AFileOfManyBlocksLoadsLikeTheSameTextInMemory) {
    const std::string text = big_csv(250'000);  // ~12 MB: three 4 MiB blocks
    ASSERT_GT(text.size(), std::size_t{8} << 20);
    const auto p = imuwb::test::scratch_dir("csv_stream_big") / "big.csv";
    write_file(p, text);
    const LoadResult mem = load_csv_text(text, p.string());
    const LoadResult file = load_csv(p);
    ASSERT_TRUE(mem.ok()) << mem.message;
    ASSERT_TRUE(file.ok()) << file.message;
    ASSERT_EQ(file.session.size(), 250'000u);
    ASSERT_EQ(file.session.size(), mem.session.size());
    EXPECT_EQ(file.session.report.lines_bad, 0u);
    EXPECT_EQ(file.session.report.lines_total, 250'000u);
    ASSERT_EQ(file.session.channels.size(), mem.session.channels.size());
    for (std::size_t c = 0; c < mem.session.channels.size(); ++c) {
        const Channel& a = mem.session.channels[c];
        const Channel& b = file.session.channels[c];
        ASSERT_EQ(a.name, b.name);
        for (std::size_t i = 0; i < a.values.size(); ++i)
            ASSERT_EQ(a.values[i], b.values[i]) << a.name << " row " << i;
    }
    for (std::size_t i = 0; i < mem.session.size(); ++i)
        ASSERT_EQ(file.session.time_s[i], mem.session.time_s[i]) << i;
    // The last row has no newline and still counts.
    EXPECT_NEAR(file.session.time_s.back(), 249'999 * 0.005, 1e-9);  // 1e-9 s: 6-decimal text
}

TEST(CsvStream, ProgressRisesAndCancelStopsTheLoad) {
    const auto p = imuwb::test::scratch_dir("csv_stream_progress") / "progress.csv";
    write_file(p, big_csv(200'000));
    std::vector<double> seen;
    CsvOptions o;
    o.progress = [&](double f) {
        seen.push_back(f);
        return true;
    };
    ASSERT_TRUE(load_csv(p, o).ok());
    ASSERT_GE(seen.size(), 3u);  // one per 4 MiB block at least, then the build stage
    for (std::size_t i = 1; i < seen.size(); ++i)
        EXPECT_GE(seen[i], seen[i - 1]) << i;
    EXPECT_LE(seen.back(), 1.0);

    int calls = 0;
    o.progress = [&](double) { return ++calls < 2; };
    const LoadResult r = load_csv(p, o);
    EXPECT_EQ(r.status, imuwb::Status::Cancelled);
    EXPECT_EQ(calls, 2);  // stopped at the first refusal
    EXPECT_TRUE(r.session.time_s.empty());
}

TEST(CsvStream, AFileWithoutLinesIsRefusedWithItsOffset) {
    const auto p = imuwb::test::scratch_dir("csv_stream_oneline") / "oneline.csv";
    write_file(p, "time,gyro_x\n0,1\n" + std::string(std::size_t{17} << 20, '7'));
    const LoadResult r = load_csv(p);
    ASSERT_EQ(r.status, imuwb::Status::Error);
    EXPECT_NE(r.message.find(p.string() + ":3:"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("longer than 16 MiB"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("byte offset 16"), std::string::npos) << r.message;
}

TEST(CsvStream, ADirectoryOrMissingFileNamesThePath) {
    const auto dir = imuwb::test::scratch_dir("csv_stream_dir");
    const LoadResult a = load_csv(dir);
    ASSERT_EQ(a.status, imuwb::Status::Error);
    EXPECT_NE(a.message.find("is a directory"), std::string::npos) << a.message;
    const LoadResult b = load_csv(dir / "absent.csv");
    ASSERT_EQ(b.status, imuwb::Status::Error);
    EXPECT_NE(b.message.find("absent.csv: cannot open"), std::string::npos) << b.message;
}
