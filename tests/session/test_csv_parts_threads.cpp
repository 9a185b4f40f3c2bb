// The CSV loader reads a large file in two parts at once (csv_stream.cpp): threaded code, so
// it is in the `threads` executable, which the ThreadSanitizer stage runs.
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

// ~10 MB of plain numbers (the fast path) with, in both halves of the file, what a real log
// holds: comments, blank lines, CR LF ends, a row cut short, a word among numbers, a quoted
// number, an exponent, NUL bytes, more problems than are listed one by one.
std::string numeric_csv_with_problems(std::size_t rows) {
    std::string s = "t,gyro_x,gyro_y,gyro_z\n";
    s.reserve(rows * 48);
    char buf[160];
    for (std::size_t i = 0; i < rows; ++i) {
        const double x = static_cast<double>(i);
        std::snprintf(buf, sizeof buf, "%.4f,%.9f,%.6e,%+.5f", 0.005 * x, 1e-3 * std::sin(0.1 * x),
                      2e-4 * std::cos(0.07 * x), 1e-2 * static_cast<double>(i % 13));
        s += buf;
        // Sparse in the first half, so that the second part's problems are among the listed.
        switch (i % (i < rows / 2 ? 40009 : 20011)) {
            case 7:
                s += "\r";
                break;
            case 101:
                s += "\n# a comment";
                break;
            case 202:
                s += "\n";
                break;
            case 303:
                s += "\n1.0,2.0";
                break;
            case 404:
                s += "\n1.0,oops,2.0,3.0";
                break;
            case 505:
                s += "\n1.0,\"2.5\",3.0, 4.0";
                break;
            case 606:
                s += std::string("\n1.0,2.0\0,3.0,4.0", 17);
                break;
            case 707:
                s += "\n1.0,,3.0,4.0";
                break;
            default:
                break;
        }
        s += '\n';
    }
    return s;
}

void expect_same(const LoadResult& a, const LoadResult& b, const char* what) {
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    const Session& x = a.session;
    const Session& y = b.session;
    ASSERT_EQ(x.size(), y.size()) << what;
    EXPECT_EQ(x.report.lines_total, y.report.lines_total) << what;
    EXPECT_EQ(x.report.lines_bad, y.report.lines_bad) << what;
    EXPECT_EQ(x.report.lines_good, y.report.lines_good) << what;
    EXPECT_EQ(x.report.warnings, y.report.warnings) << what;
    EXPECT_EQ(x.rate_hz, y.rate_hz) << what;
    ASSERT_EQ(x.channels.size(), y.channels.size()) << what;
    for (std::size_t c = 0; c < x.channels.size(); ++c) {
        ASSERT_EQ(x.channels[c].name, y.channels[c].name) << what;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double u = x.channels[c].values[i], v = y.channels[c].values[i];
            ASSERT_TRUE(u == v || (std::isnan(u) && std::isnan(v)))
                << what << ": " << x.channels[c].name << " row " << i << ": " << u << " vs " << v;
        }
    }
    for (std::size_t i = 0; i < x.size(); ++i)
        ASSERT_EQ(x.time_s[i], y.time_s[i]) << what << " row " << i;
}

void write_file(const std::filesystem::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary) << s;
}

}  // namespace

// The fast path (rows of plain numbers) and the two parts read at once give what the line-by-line
// reader of the same text in memory gives: values, counts, and every warning with its line.
TEST(CsvParts, TwoPartsAndTheFastPathGiveTheLineByLineResult) {
    const std::string text = numeric_csv_with_problems(240'000);
    ASSERT_GT(text.size(), std::size_t{9} << 20);
    const auto p = imuwb::test::scratch_dir("csv_stream_parts") / "numbers.csv";
    write_file(p, text);
    const LoadResult mem = load_csv_text(text, p.string());
    CsvOptions one;
    one.threads = 1;
    CsvOptions two;
    two.threads = 2;
    const LoadResult seq = load_csv(p, one);
    const LoadResult par = load_csv(p, two);
    ASSERT_TRUE(par.ok()) << par.message;
    EXPECT_EQ(seq.session.metadata.at("csv").at("parts"), 1);
    EXPECT_EQ(par.session.metadata.at("csv").at("parts"), 2)
        << "the file was not read in two parts";
    expect_same(mem, seq, "one reader");
    expect_same(mem, par, "two parts");
    // The problems are there to be found, in both halves, and beyond the listed ones.
    const auto& w = par.session.report.warnings;
    // Rounds of a short row, a word and a NUL line: 3 in the first half, 6 in the second.
    EXPECT_EQ(par.session.report.lines_bad, 27u);
    EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& x) {
        return x.find("7 more problem(s) not listed") != std::string::npos;
    }));
    // Some listed problems are the second part's: their line numbers are past the middle.
    std::size_t second_half = 0;
    for (const auto& x : w) {
        const auto a = x.find(".csv:");
        if (a == std::string::npos || a + 5 >= x.size() ||
            !std::isdigit(static_cast<unsigned char>(x[a + 5])))
            continue;
        if (std::stoull(x.substr(a + 5)) > 120'000) ++second_half;
    }
    EXPECT_GE(second_half, 5u);
    // A row with an empty cell keeps NaN there, as the reader always did.
    std::size_t nans = 0;
    for (double v : par.session.channels.at(0).values)
        nans += std::isnan(v) ? 1 : 0;
    EXPECT_GT(nans, 5u);
}
