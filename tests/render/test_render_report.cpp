// The report of a simulated VN-100 log and of a real one: sections, the numbers of the analysis
// (as `imuwb analyze --json` writes them), vector plots, self-contained HTML.
#include <gtest/gtest.h>

#include "imuwb/io/open.hpp"
#include "imuwb/pipeline/json.hpp"
#include "imuwb/render/report.hpp"
#include "render_test_util.hpp"
#include "test_data.hpp"
#include "vn_log.hpp"

using namespace imuwb;

namespace {

struct Analysed {
    session::Session session;
    pipeline::AnalysisReport report;
    nlohmann::json json;
};

Analysed analyse(const std::filesystem::path& file, const std::string& datasheet) {
    Analysed a;
    io::OpenOptions oo;
    auto r = io::open_session(file, oo);
    EXPECT_TRUE(r.ok()) << r.message;
    a.session = std::move(r.session);
    pipeline::AnalyzeOptions opt;  // the defaults of imuwb analyze
    opt.datasheet = datasheet;
    a.report = pipeline::analyze(a.session, opt);
    EXPECT_EQ(a.report.status, Status::Ok) << a.report.message;
    a.json = pipeline::to_json(a.report, true);
    return a;
}

std::filesystem::path sim_log(const std::string& name) {
    const auto dir = test::scratch_dir(name);
    const auto p = dir / "sim_vn100.txt";
    test::write_vn_log(p);
    return p;
}

}  // namespace

TEST(RenderReport, PdfHasEverySectionAndTheNumbersOfAnalyze) {
    test::ensure_gui_app();
    const auto log = sim_log("render_pdf_sections");
    const auto a = analyse(log, "vn100");
    const auto out = log.parent_path() / "report.pdf";
    const auto r = render::write_report(a.session, a.report, out);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    EXPECT_GE(r.pages, 3);
    const std::string text = test::pdf_text(out);
    for (const auto& s : test::report_sections())
        EXPECT_NE(text.find(s), std::string::npos) << "section '" << s << "' missing";
    test::expect_numbers_in(text, a.json);
    EXPECT_NE(text.find("vectornav-raw"), std::string::npos) << "the loader is named";
    EXPECT_NE(text.find("datasheet figure"), std::string::npos) << "the reading compares";
}

TEST(RenderReport, PdfPlotsAreVectorGraphics) {
    test::ensure_gui_app();
    const auto log = sim_log("render_pdf_vector");
    const auto a = analyse(log, "");
    const auto out = log.parent_path() / "report.pdf";
    ASSERT_EQ(render::write_report(a.session, a.report, out).status, Status::Ok);
    const auto images = test::pdf_images(out);
    EXPECT_TRUE(images.empty()) << "raster images in the PDF: " << images.size()
                                << ", first: " << (images.empty() ? "" : images.front());
    // 9 time series + 9 histograms + 3 Allan plots drawn as paths: a page of vector drawing is
    // many kilobytes even compressed, while an empty layout is a few.
    EXPECT_GT(std::filesystem::file_size(out), 60000u);
}

TEST(RenderReport, HtmlIsSelfContainedWithInlineSvgPlots) {
    test::ensure_gui_app();
    const auto log = sim_log("render_html");
    const auto a = analyse(log, "vn100");
    const auto out = log.parent_path() / "report.html";
    ASSERT_EQ(render::write_report(a.session, a.report, out).status, Status::Ok);
    const std::string html = test::read_file(out);
    for (const char* bad : {"src=", "href=", "<link", "url(", "@import", "<script"})
        EXPECT_EQ(html.find(bad), std::string::npos) << "external reference '" << bad << "'";
    std::size_t svgs = 0;
    for (auto p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1))
        ++svgs;
    EXPECT_EQ(svgs, 9u + 9u + 3u + 3u)
        << "time series + histograms + Allan plots + |f|, tilt and |B| over time";
    EXPECT_NE(html.find("<path"), std::string::npos);
    for (const auto& s : test::report_sections())
        EXPECT_NE(html.find(s), std::string::npos) << "section '" << s << "' missing";
    test::expect_numbers_in(html, a.json);
}

TEST(RenderReport, RealRawLogWithDatasheet) {
    IMUWB_REQUIRE_SHARED(file, "raw-logs/dead_reckoning_circle.txt");
    test::ensure_gui_app();
    const auto a = analyse(file, "vn100");
    const auto out = test::scratch_dir("render_real") / "dead_reckoning_circle.pdf";
    const auto r = render::write_report(a.session, a.report, out);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    const std::string text = test::pdf_text(out);
    for (const auto& s : test::report_sections())
        EXPECT_NE(text.find(s), std::string::npos) << "section '" << s << "' missing";
    test::expect_numbers_in(text, a.json);
    EXPECT_TRUE(test::pdf_images(out).empty());
}

TEST(RenderReport, UnwritablePathIsAnErrorNamingIt) {
    test::ensure_gui_app();
    const auto log = sim_log("render_bad_path");
    test::VnLogSpec small;
    small.lines = 400;
    test::write_vn_log(log, small);
    const auto a = analyse(log, "");
    const auto r = render::write_report(a.session, a.report, "/nonexistent-dir/x/report.pdf");
    EXPECT_EQ(r.status, Status::Error);
    EXPECT_NE(r.message.find("/nonexistent-dir/x/report.pdf"), std::string::npos) << r.message;
    const auto r2 = render::write_report(a.session, a.report, log.parent_path() / "report.docx");
    EXPECT_EQ(r2.status, Status::Error);
    EXPECT_NE(r2.message.find(".pdf or .html"), std::string::npos) << r2.message;
}

TEST(RenderReport, CancelLeavesNoPartialFile) {
    test::ensure_gui_app();
    const auto log = sim_log("render_cancel");
    const auto a = analyse(log, "");
    const auto out = log.parent_path() / "report.pdf";
    int calls = 0;
    const auto r =
        render::write_report(a.session, a.report, out, {}, [&](double) { return ++calls < 5; });
    EXPECT_EQ(r.status, Status::Cancelled);
    EXPECT_FALSE(std::filesystem::exists(out));
}

// Bug: Qt shaped "fi"/"ff" into ligature glyphs, so the PDF text read "ﬁeld" and a search (or a
// copy and paste) for "field" failed. Fonts now turn ligatures off.
TEST(RenderReport, PdfTextHasNoLigatures) {
    test::ensure_gui_app();
    const auto log = sim_log("render_ligatures");
    const auto a = analyse(log, "");
    const auto out = log.parent_path() / "report.pdf";
    ASSERT_EQ(render::write_report(a.session, a.report, out).status, Status::Ok);
    const std::string text = test::pdf_text(out);
    for (const char* lig : {"\xef\xac\x80", "\xef\xac\x81", "\xef\xac\x82"})  // U+FB00..02
        EXPECT_EQ(text.find(lig), std::string::npos) << "a ligature glyph in the PDF text";
    EXPECT_NE(text.find("Tilt and field magnitude"), std::string::npos);
    EXPECT_NE(text.find("fit"), std::string::npos);
}
