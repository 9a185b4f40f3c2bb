// `imuwb record` as a separate process over a pseudo-terminal: a kill -9 mid-recording leaves a
// loadable file holding what was flushed; SIGINT (Ctrl-C) ends the recording cleanly.
#include <csignal>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "imuwb/session/reader.hpp"
#include "pty_fixture.hpp"

using namespace imuwb;
using namespace imuwb::link::test;

namespace {

std::filesystem::path imuwbBinary() {
    return ::imuwb::test::binary_dir() / "app" / "imuwb";
}

pid_t startRecorder(const std::filesystem::path& dir, const QString& port,
                    const std::filesystem::path& out) {
    const std::string bin = imuwbBinary().string();
    const std::string p = port.toStdString(), o = out.string();
    const std::string log = (dir / "recorder.log").string();
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            ::dup2(fd, 1);
            ::dup2(fd, 2);
        }
        ::execl(bin.c_str(), "imuwb", "record", "--port", p.c_str(), "--baud", "115200",
                "--duration", "60", "--out", o.c_str(), "--quiet", static_cast<char*>(nullptr));
        ::_exit(127);
    }
    return pid;
}

// Waits until the file holds at least `n` YMR lines.
bool waitForLines(const std::filesystem::path& file, std::size_t n, int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
        if (std::filesystem::exists(file) && asyncLines(readSessionFile(file).lines).size() >= n)
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
}

sim::SimOptions sim50() {
    sim::SimOptions o;
    o.baud = 115200;
    o.rate_hz = 50;
    return o;
}

}  // namespace

TEST(LinkKill, KillNineOfTheRecorderLeavesALoadableFile) {
    ASSERT_TRUE(std::filesystem::exists(imuwbBinary())) << imuwbBinary();
    PtyRig rig("kill9", sim50());
    const auto file = rig.dir / "killed.imuwb";
    const pid_t pid = startRecorder(rig.dir, rig.port(), file);
    ASSERT_GT(pid, 0);
    const bool got = waitForLines(file, 60, 15000);
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(got) << ::imuwb::test::read_file(rig.dir / "recorder.log");
    EXPECT_TRUE(WIFSIGNALED(status));
    const FileContents fc = readSessionFile(file);
    ASSERT_TRUE(fc.error.empty()) << fc.error;
    EXPECT_FALSE(fc.closed_cleanly);
    const auto recorded = asyncLines(fc.lines);
    const auto emitted = rig.emitted->snapshot();
    const auto first = std::find(emitted.begin(), emitted.end(), recorded.front());
    ASSERT_NE(first, emitted.end());
    for (std::size_t i = 0; i < recorded.size(); ++i)
        ASSERT_EQ(recorded[i], *(first + static_cast<std::ptrdiff_t>(i))) << "record " << i;
    const auto loaded = session::load_session(file);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    EXPECT_FALSE(loaded.session.report.closed_cleanly);
    EXPECT_GE(loaded.session.size(), 60u);
}

TEST(LinkKill, SigintEndsTheRecordingCleanly) {
    ASSERT_TRUE(std::filesystem::exists(imuwbBinary())) << imuwbBinary();
    PtyRig rig("sigint", sim50());
    const auto file = rig.dir / "interrupted.imuwb";
    const pid_t pid = startRecorder(rig.dir, rig.port(), file);
    ASSERT_GT(pid, 0);
    const bool got = waitForLines(file, 30, 15000);
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::string log = ::imuwb::test::read_file(rig.dir / "recorder.log");
    ASSERT_TRUE(got) << log;
    ASSERT_TRUE(WIFEXITED(status)) << log;
    EXPECT_EQ(WEXITSTATUS(status), 0) << log;
    EXPECT_NE(log.find("recorded "), std::string::npos) << log;
    const FileContents fc = readSessionFile(file);
    EXPECT_TRUE(fc.closed_cleanly);
    EXPECT_GE(asyncLines(fc.lines).size(), 30u);
}
