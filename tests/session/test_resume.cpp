// A recording closed cleanly while the device is away and resumed into the same file
// (SessionWriter::resume): one session, "#END" then "#RESUME" in the file.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "imuwb/session/format.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/session/writer.hpp"
#include "test_data.hpp"

using namespace imuwb::session;

namespace {
const std::string kLine =
    "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,-00."
    "000018,+00.001122,-00.000551*69";
constexpr std::int64_t kStep = 25'000'000;  // 40 Hz in ns

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool has_warning(const LoadReport& r, const std::string& needle) {
    for (const auto& w : r.warnings)
        if (w.find(needle) != std::string::npos) return true;
    return false;
}
}  // namespace

TEST(SessionResume, ClosedThenResumedLoadsAsOneCleanSession) {
    const auto path = imuwb::test::scratch_dir("session_resume_r") / "r.imuwb";
    SessionWriter w;
    w.open(path, RecordingInfo{});
    for (int i = 0; i < 100; ++i)
        w.write_line(i * kStep, kLine);
    w.write_marker(100 * kStep, "GAP", {{"reason", "unplugged"}});
    w.close();
    // Closed while away: the file is whole.
    const LoadResult mid = load_session(path);
    ASSERT_TRUE(mid.ok()) << mid.message;
    EXPECT_TRUE(mid.session.report.closed_cleanly);
    EXPECT_EQ(mid.session.size(), 100u);

    w.resume({{"reason", "reconnected"}});
    EXPECT_TRUE(w.is_open());
    for (int i = 0; i < 60; ++i)
        w.write_line((200 + i) * kStep, kLine);  // 100 periods later
    w.close();

    const std::string text = slurp(path);
    const auto end1 = text.find("\n#END ");
    const auto resume = text.find("\n#RESUME {");
    ASSERT_NE(end1, std::string::npos);
    ASSERT_NE(resume, std::string::npos);
    EXPECT_LT(end1, resume);
    EXPECT_NE(text.find("\"reason\":\"reconnected\"", resume), std::string::npos);
    EXPECT_NE(text.find("\n#END ", resume), std::string::npos) << "no trailer after the resume";

    const LoadResult r = load_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    const Session& s = r.session;
    EXPECT_TRUE(s.report.closed_cleanly);
    EXPECT_EQ(s.size(), 160u);
    EXPECT_EQ(s.metadata.value("resumes", 0), 1);
    EXPECT_EQ(s.metadata["trailer"]["lines"], 160);  // the last trailer counts the whole file
    EXPECT_FALSE(has_warning(s.report, "after the #END")) << s.report.warnings.front();
    EXPECT_FALSE(has_warning(s.report, "trailer counts"));
    EXPECT_EQ(s.report.gaps, 1u);
    EXPECT_NEAR(s.time_s.back(), 259 * 0.025, 1e-9);  // 1e-9 s: integer ns stamps
}

TEST(SessionResume, KilledAfterTheResumeIsNotClosedCleanly) {
    const auto path = imuwb::test::scratch_dir("session_resume_k") / "k.imuwb";
    SessionWriter w;
    w.open(path, RecordingInfo{});
    for (int i = 0; i < 10; ++i)
        w.write_line(i * kStep, kLine);
    w.close();
    w.resume();
    for (int i = 0; i < 10; ++i)
        w.write_line((20 + i) * kStep, kLine);
    w.flush();
    // What a kill -9 leaves: no second #END. Copy the file as it is on disk now.
    const auto copy = path.parent_path() / "k-killed.imuwb";
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
    w.close();
    const LoadResult r = load_session(copy);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(r.session.report.closed_cleanly);
    EXPECT_EQ(r.session.size(), 20u);
    EXPECT_TRUE(has_warning(r.session.report, "not closed cleanly"));
}

TEST(SessionResume, RecordsAfterAnEndWithoutAResumeAreStillReported) {
    const auto path = imuwb::test::scratch_dir("session_resume_a") / "a.imuwb";
    {
        SessionWriter w;
        w.open(path, RecordingInfo{});
        w.write_line(0, kLine);
        w.close();
    }
    std::ofstream(path, std::ios::app) << "25000000\t" << kLine << "\n";
    const LoadResult r = load_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(has_warning(r.session.report, "after the #END"));
    EXPECT_FALSE(r.session.report.closed_cleanly);
}

TEST(SessionResume, ResumeBeforeAnyOpenIsRefusedAndWhileOpenIsANoOp) {
    SessionWriter w;
    EXPECT_THROW(w.resume(), std::runtime_error);
    const auto path = imuwb::test::scratch_dir("session_resume_n") / "n.imuwb";
    w.open(path, RecordingInfo{});
    w.write_line(0, kLine);
    w.resume();  // open: nothing happens
    w.close();
    EXPECT_EQ(slurp(path).find("#RESUME"), std::string::npos);
}
