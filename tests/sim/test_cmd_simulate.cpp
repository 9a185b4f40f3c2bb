// `imuwb simulate`, run in-process: offline sessions, live pseudo-terminal mode, clear errors.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "cli/cli.hpp"
#include "imuwb/protocol/framer.hpp"
#include "imuwb/session/reader.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

struct CliRun {
    int code = -1;
    std::string out, err;
};

CliRun run(std::vector<std::string> args) {
    std::ostringstream out, err;
    CliRun r;
    r.code = imuwb::cli::run(args, out, err);
    r.out = out.str();
    r.err = err.str();
    return r;
}

}  // namespace

TEST(SimCli, OfflineSessionLoads) {
    const fs::path dir = imuwb::test::scratch_dir("sim_cli_offline");
    const fs::path f = dir / "s.imuwb";
    const auto r = run({"simulate", "--duration", "20", "--rate", "20", "--type", "IMU", "--seed",
                        "3", "--noise", "temp=30,temp_drift=36", "--out", f.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("400 records"), std::string::npos) << r.out;
    const auto loaded = imuwb::session::load_session(f);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    EXPECT_EQ(loaded.session.size(), 400u);
    const auto* t = loaded.session.find("temperature");
    ASSERT_NE(t, nullptr);
    // 36 degC/h for 20 s: from 30.0 to 30.2 degC.
    EXPECT_NEAR(t->values.front(), 30.0, 0.1);
    EXPECT_NEAR(t->values.back(), 30.2, 0.1);
    EXPECT_EQ(loaded.session.metadata["extra"]["seed"], 3);
}

TEST(SimCli, ClearErrors) {
    auto r = run({"simulate", "--out", "x.imuwb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--duration"), std::string::npos) << r.err;
    // A baud that cannot carry the output is refused, naming it; with no --baud the simulator
    // picks the slowest standard rate that does (SlowestFittingBaudIsTheFirstTheUnitAccepts).
    r = run(
        {"simulate", "--duration", "1", "--rate", "100", "--baud", "115200", "--out", "x.imuwb"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("115200"), std::string::npos) << r.err;
    r = run({"simulate", "--duration", "1", "--rate", "100", "--out", "x.imuwb"});
    EXPECT_EQ(r.code, 0) << r.err;
    r = run({"simulate", "--faults", "flood=1", "--duration", "1"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("flood"), std::string::npos) << r.err;
    r = run({"simulate", "--profile", "nope", "--duration", "1", "--out", "x.imuwb"});
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
    r = run({"simulate", "--bogus", "1"});
    EXPECT_EQ(r.code, 2);
    r = run({"simulate", "--help"});
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("--faults"), std::string::npos);
}

TEST(SimCli, LivePseudoTerminal) {
    const fs::path dir = imuwb::test::scratch_dir("sim_cli_live");
    const fs::path link = dir / "vn100";
    CliRun r;
    std::thread t([&] { r = run({"simulate", "--duration", "2", "--link", link.string()}); });
    const auto give_up = std::chrono::steady_clock::now() + 3s;
    while (!fs::is_symlink(link) && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(10ms);
    std::string got;
    const int fd = ::open(link.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
    if (fd >= 0) {
        const auto end = std::chrono::steady_clock::now() + 1s;
        char buf[4096];
        while (std::chrono::steady_clock::now() < end) {
            pollfd p{fd, POLLIN, 0};
            ::poll(&p, 1, 20);
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n > 0) got.append(buf, static_cast<std::size_t>(n));
        }
        ::close(fd);
    }
    t.join();
    ASSERT_GE(fd, 0);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("pty: /dev/pts/"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ready\n"), std::string::npos) << r.out;
    imuwb::protocol::StreamFramer f;
    f.feed(got);
    EXPECT_GE(f.counters().good_lines, 25u);
    EXPECT_EQ(f.counters().checksum_failures, 0u);
    EXPECT_FALSE(fs::exists(link));  // removed on exit
}

// `imuwb record` into a file that exists: refused before the port is opened, the file untouched;
// --replace records over it.
TEST(SimCli, RecordNeverReplacesAnExistingFileWithoutReplace) {
    const fs::path dir = imuwb::test::scratch_dir("sim_cli_record_kept");
    const fs::path f = dir / "kept.imuwb";
    auto r =
        run({"record", "--port", "sim:vn100", "--duration", "1", "--quiet", "--out", f.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string before = imuwb::test::read_file(f);
    ASSERT_GT(before.size(), 100u);
    r = run({"record", "--port", "sim:vn100", "--duration", "1", "--quiet", "--out", f.string()});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(f.string() + " already exists"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--replace"), std::string::npos) << r.err;
    EXPECT_EQ(imuwb::test::read_file(f), before);
    r = run({"record", "--port", "sim:vn100", "--duration", "1", "--quiet", "--replace", "--out",
             f.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto loaded = imuwb::session::load_session(f);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    EXPECT_TRUE(loaded.session.report.closed_cleanly);
}
