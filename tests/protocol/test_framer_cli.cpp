// `imuwb info` run in-process through imuwb::cli::run.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli.hpp"
#include "test_data.hpp"

namespace {

struct Result {
    int code;
    std::string out, err;
};

Result info(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    std::vector<std::string> a = {"info"};
    a.insert(a.end(), args.begin(), args.end());
    const int code = imuwb::cli::run(a, out, err);
    return {code, out.str(), err.str()};
}

TEST(InfoCommand, TextSummaryOfASharedLog) {
    IMUWB_REQUIRE_SHARED(path, "moving-raw/0513test.bin");
    const Result r = info({path.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("VNYMR: 3902"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("samples: 3902"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("first line: byte 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("last line: byte"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("duration: unknown"), std::string::npos) << r.out;
}

TEST(InfoCommand, JsonSummaryOfBothStreams) {
    IMUWB_REQUIRE_SHARED(path, "serial-captures/both-streams.bin");
    const Result r = info({path.string(), "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["file"], path.string());
    EXPECT_EQ(j["bytes"], std::filesystem::file_size(path));
    EXPECT_EQ(j["messages"]["YMR"]["good"], 40);
    EXPECT_GT(j["binary_packets"].get<int>(), 100);
    EXPECT_EQ(j["errors"]["checksum_failures"], 0);
    EXPECT_EQ(j["errors"]["binary_crc_failures"], 0);
    EXPECT_EQ(j["samples"].get<int>(), 40 + j["binary_packets"].get<int>());
    EXPECT_TRUE(j["duration_s"].is_number());
    EXPECT_TRUE(j["rate_hz"].is_number());
    EXPECT_TRUE(j["truncated_first"].is_null());
    for (const char* key :
         {"good_lines", "bytes_by_kind", "ascii_samples", "binary_samples", "truncated_last"})
        EXPECT_TRUE(j.contains(key)) << key;
}

// A table of numbers under names that are no IMU channel's (a bare column of gyro samples, as
// allantools reads) is described, with how to tell the analysis commands what it holds; it
// used to be refused as "no VectorNav data", which it never claimed to be.
TEST(InfoCommand, ABareTableIsDescribedWithHowToAnalyseIt) {
    const auto dir = imuwb::test::scratch_dir("info_bare_table");
    const auto p = dir / "table.csv";
    std::ofstream(p) << "a,b,c\n1,2,3\n4,5,6\n";
    const Result r = info({p.string()});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("file: " + p.string()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("samples: 2"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("channels: a b c"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--quantity gyro"), std::string::npos) << r.out;
}

// Text that is not a table at all still fails, naming the file and what was expected.
TEST(InfoCommand, TextThatIsNoTableFailsNamingTheFile) {
    const auto dir = imuwb::test::scratch_dir("info_not_vectornav");
    const auto p = dir / "notes.txt";
    std::ofstream(p) << "meeting notes\nnothing numeric here\n";
    const Result r = info({p.string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
}

TEST(InfoCommand, MissingFileFailsNamingTheFile) {
    const auto p = imuwb::test::scratch_dir("info_missing") / "absent.bin";
    const Result r = info({p.string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
}

TEST(InfoCommand, UsageErrors) {
    EXPECT_EQ(info({}).code, 2);
    EXPECT_EQ(info({"a", "b"}).code, 2);
    EXPECT_EQ(info({"a", "--bogus"}).code, 2);
    const Result h = info({"--help"});
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("truncated_first"), std::string::npos);  // the JSON keys are documented
}

}  // namespace
