// The desktop integration files of the package, checked in the source tree (the installed ones
// are checked by packaging/ci-package-check.sh): they validate, use one reverse-DNS id, and the
// MIME magic matches the first line the session writer writes.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "imuwb/session/format.hpp"
#include "run_command.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

const std::string kId = "io.github.imuwb.ImuWorkbench";

std::filesystem::path res(const std::string& rel) {
    return test::source_dir() / "resources" / rel;
}

}  // namespace

TEST(PackagingFiles, DesktopFileValidatesAndOpensSessions) {
    const auto f = res("desktop/" + kId + ".desktop");
    int code = -1;
    const auto out = test::run_command("desktop-file-validate '" + f.string() + "' 2>&1", &code);
    EXPECT_EQ(code, 0) << out;
    EXPECT_TRUE(out.empty()) << "warnings: " << out;
    const std::string d = test::read_file(f);
    EXPECT_NE(d.find("Icon=" + kId + "\n"), std::string::npos);
    EXPECT_NE(d.find("MimeType=application/x-imuwb-session;"), std::string::npos);
    EXPECT_NE(d.find("Exec=imu-workbench %f"), std::string::npos);
}

TEST(PackagingFiles, MetainfoValidatesOffline) {
    const auto f = res("desktop/" + kId + ".metainfo.xml");
    int code = -1;
    const auto out =
        test::run_command("appstreamcli validate --no-net '" + f.string() + "' 2>&1", &code);
    EXPECT_EQ(code, 0) << out;
    const std::string m = test::read_file(f);
    EXPECT_NE(m.find("<id>" + kId + "</id>"), std::string::npos);
    EXPECT_NE(m.find("<launchable type=\"desktop-id\">" + kId + ".desktop</launchable>"),
              std::string::npos);
    EXPECT_NE(m.find("<release version=\"" IMUWB_VERSION "\""), std::string::npos)
        << "the metainfo names the project version";
}

TEST(PackagingFiles, MimeMagicMatchesTheSessionFormat) {
    const std::string m = test::read_file(res("desktop/" + kId + ".mime.xml"));
    std::smatch match;
    ASSERT_TRUE(std::regex_search(m, match,
                                  std::regex("match type=\"string\" offset=\"0\" "
                                             "value=\"([^\"]*)\"")));
    EXPECT_TRUE(std::string(session::format::kMagic).starts_with(match[1].str()))
        << "magic '" << match[1] << "' vs the format's '" << session::format::kMagic << "'";
    EXPECT_NE(m.find("<glob pattern=\"*.imuwb\"/>"), std::string::npos);
    EXPECT_NE(m.find("type=\"application/x-imuwb-session\""), std::string::npos);
}

TEST(PackagingFiles, HicolorIconsExistForEverySize) {
    EXPECT_TRUE(std::filesystem::exists(res("icons/hicolor/scalable/apps/" + kId + ".svg")));
    for (int s : {16, 32, 48, 64, 128, 256}) {
        const auto p = res("icons/hicolor/" + std::to_string(s) + "x" + std::to_string(s) +
                           "/apps/" + kId + ".png");
        ASSERT_TRUE(std::filesystem::exists(p)) << p;
        const std::string png = test::read_file(p);
        ASSERT_GT(png.size(), 24u);
        // PNG IHDR: width and height, big-endian, at bytes 16..23.
        auto be32 = [&](std::size_t o) {
            return (static_cast<unsigned char>(png[o]) << 24) |
                   (static_cast<unsigned char>(png[o + 1]) << 16) |
                   (static_cast<unsigned char>(png[o + 2]) << 8) |
                   static_cast<unsigned char>(png[o + 3]);
        };
        EXPECT_EQ(be32(16), s) << p;
        EXPECT_EQ(be32(20), s) << p;
    }
}
