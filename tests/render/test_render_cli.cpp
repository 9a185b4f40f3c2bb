// `imuwb report` against `imuwb analyze --json` for the same file and options: the report
// carries exactly the numbers of analyze; on a simulated log and on a file of ../shared/data.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "render_test_util.hpp"
#include "test_data.hpp"
#include "vn_log.hpp"

using namespace imuwb;

namespace {

void report_matches_analyze(const std::filesystem::path& file, const std::string& out_name,
                            std::vector<std::string> extra) {
    const auto out = test::scratch_dir("render_cli_" + out_name) / out_name;
    std::vector<std::string> rep = {"report", file.string(), "--out", out.string()};
    std::vector<std::string> ana = {"analyze", file.string(), "--json"};
    rep.insert(rep.end(), extra.begin(), extra.end());
    ana.insert(ana.end(), extra.begin(), extra.end());
    const auto r = test::imuwb_run(rep);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(out.string()), std::string::npos) << r.out;
    const auto a = test::imuwb_run(ana);
    ASSERT_EQ(a.code, 0) << a.err;
    const auto j = nlohmann::json::parse(a.out);
    const bool pdf = out.extension() == ".pdf";
    const std::string text = pdf ? test::pdf_text(out) : test::read_file(out);
    for (const auto& s : test::report_sections())
        EXPECT_NE(text.find(s), std::string::npos) << "section '" << s << "' missing";
    test::expect_numbers_in(text, j);
    if (pdf) {
        EXPECT_TRUE(test::pdf_images(out).empty()) << "plots must be vector";
    }
}

}  // namespace

TEST(RenderCli, SimulatedLogReportHasTheNumbersOfAnalyze) {
    const auto dir = test::scratch_dir("render_cli_sim");
    const auto log = dir / "vn100_sim.txt";
    test::write_vn_log(log);
    report_matches_analyze(log, "sim.pdf", {"--datasheet", "vn100"});
    report_matches_analyze(log, "sim.html", {"--datasheet", "vn100", "--range", "20:180"});
}

TEST(RenderCli, SharedCsvExportReportHasTheNumbersOfAnalyze) {
    IMUWB_REQUIRE_SHARED(file, "csv-export/stationary_data_5min_0.csv");
    report_matches_analyze(file, "stationary.pdf", {"--datasheet", "vn100"});
}

TEST(RenderCli, SharedRos1BagReportHasTheNumbersOfAnalyze) {
    IMUWB_REQUIRE_SHARED(file, "ros1-bag-custom-msg/nitin.bag");
    report_matches_analyze(file, "nitin.pdf", {"--channels", "gyro,accel"});
}

TEST(RenderCli, UsageErrors) {
    const auto dir = test::scratch_dir("render_cli_usage");
    const auto log = dir / "small.txt";
    test::VnLogSpec spec;
    spec.lines = 300;
    test::write_vn_log(log, spec);
    auto r = test::imuwb_run({"report", log.string()});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
    r = test::imuwb_run({"report", log.string(), "--out", (dir / "x.docx").string()});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(".pdf or .html"), std::string::npos) << r.err;
    r = test::imuwb_run(
        {"report", (dir / "missing.txt").string(), "--out", (dir / "x.pdf").string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("missing.txt"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.pdf"));
    r = test::imuwb_run({"report", "--help"});
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("--datasheet"), std::string::npos);
}

// The installed-style use: the real executable, no display and no Qt platform chosen; the
// command must pick the offscreen platform itself.
TEST(RenderCli, ExecutableRendersWithoutDisplayOrPlatform) {
    const auto exe = test::binary_dir() / "app" / "imuwb";
    ASSERT_TRUE(std::filesystem::exists(exe)) << exe << " is not built (cmake --build: imuwb)";
    const auto dir = test::scratch_dir("render_cli_nodisplay");
    const auto log = dir / "vn100.txt";
    test::write_vn_log(log);
    const auto out = dir / "report.pdf";
    int code = -1;
    const std::string msg =
        test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM '" + exe.string() +
                              "' report '" + log.string() + "' --out '" + out.string() + "' 2>&1",
                          &code);
    ASSERT_EQ(code, 0) << msg;
    EXPECT_NE(test::pdf_text(out).find("4. Allan deviation"), std::string::npos);
}
