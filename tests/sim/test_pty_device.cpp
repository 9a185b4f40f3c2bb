// The virtual VN-100 on a real pseudo-terminal: the path opens, lines arrive with valid
// checksums, commands are answered, the master sees the host's termios, a host at the wrong baud
// sees garbage, and unplug / replug behave like a USB cable.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/framer.hpp"
#include "imuwb/sim/pty_device.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
namespace p = imuwb::protocol;
using namespace imuwb::sim;
using namespace std::chrono_literals;

namespace {

int open_host(const std::string& path, speed_t speed) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return fd;
    termios t{};
    ::tcgetattr(fd, &t);
    ::cfmakeraw(&t);
    ::cfsetspeed(&t, speed);
    ::tcsetattr(fd, TCSANOW, &t);
    return fd;
}

void set_speed(int fd, speed_t speed) {
    termios t{};
    ::tcgetattr(fd, &t);
    ::cfsetspeed(&t, speed);
    ::tcsetattr(fd, TCSANOW, &t);
}

struct ReadResult {
    std::string bytes;
    bool hangup = false;
    int error = 0;
};

ReadResult read_for(int fd, std::chrono::milliseconds how_long) {
    ReadResult r;
    const auto end = std::chrono::steady_clock::now() + how_long;
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
        pollfd pf{fd, POLLIN, 0};
        ::poll(&pf, 1, 10);
        if (pf.revents & POLLIN) {
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n > 0) {
                r.bytes.append(buf, static_cast<std::size_t>(n));
                continue;
            }
            if (n < 0 && errno != EAGAIN) {
                r.error = errno;
                return r;
            }
        }
        if (pf.revents & (POLLHUP | POLLERR)) {
            r.hangup = true;
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0) r.error = errno;
            return r;
        }
    }
    return r;
}

// Reads until a line starting with `prefix` arrives (or the time is up).
std::string await_line(int fd, std::string_view prefix, std::chrono::milliseconds limit = 2000ms) {
    std::string all;
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
        all += read_for(fd, 20ms).bytes;
        const auto at = all.find(prefix);
        if (at != std::string::npos) {
            const auto e = all.find("\r\n", at);
            if (e != std::string::npos) return all.substr(at, e - at);
        }
    }
    return {};
}

p::FramerCounters frame(std::string_view bytes) {
    p::StreamFramer f;
    f.feed(bytes);
    f.finish();
    return f.counters();
}

}  // namespace

TEST(SimPty, PathOpensAndLinesArriveWithValidChecksums) {
    const fs::path dir = imuwb::test::scratch_dir("sim_pty_lines");
    PtyDevice dev(SimOptions{}, dir / "vn100");
    EXPECT_EQ(dev.path(), (dir / "vn100").string());
    EXPECT_EQ(fs::read_symlink(dir / "vn100").string(), dev.slave_path());
    EXPECT_EQ(dev.slave_path().rfind("/dev/pts/", 0), 0u) << dev.slave_path();
    dev.start();
    const int fd = open_host(dev.path(), B115200);
    ASSERT_GE(fd, 0) << std::strerror(errno);
    const auto r = read_for(fd, 1500ms);
    const auto c = frame(r.bytes);
    EXPECT_GE(c.good_lines, 40u);  // 40 Hz
    EXPECT_LE(c.good_lines, 62u);
    EXPECT_EQ(c.checksum_failures, 0u);
    EXPECT_LE(c.truncated_lines, 1u);  // the host may open in the middle of a line
    // A command over the line.
    ASSERT_EQ(::write(fd, "$VNRRG,01*72\r\n", 14), 14);
    const std::string reply = await_line(fd, "$VNRRG,01,");
    EXPECT_EQ(reply, p::frame_ascii("VNRRG,01,VN-100T", p::ChecksumMode::Xor8));
    ::close(fd);
    const auto t0 = std::chrono::steady_clock::now();
    dev.stop();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 1000ms);  // bounded (loaded CI: generous)
    EXPECT_FALSE(dev.running());
}

// On Linux, termios requests on the master act on the slave: tcgetattr on the master reports the
// speed the host set on the slave. The baud realism depends on it.
TEST(SimPty, MasterReportsTheHostsTermios) {
    PtyDevice dev(SimOptions{});
    dev.start();
    const int fd = open_host(dev.path(), B57600);
    ASSERT_GE(fd, 0);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(dev.host_baud(), 57600u);
    set_speed(fd, B921600);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(dev.host_baud(), 921600u);
    ::close(fd);
}

TEST(SimPty, WrongBaudGarblesBothDirections) {
    PtyDevice dev(SimOptions{});
    dev.start();
    const int fd = open_host(dev.path(), B9600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "$VNRRG,01*72\r\n", 14), 14);
    auto r = read_for(fd, 1000ms);
    auto c = frame(r.bytes);
    EXPECT_GT(r.bytes.size(), 100u);  // bytes do arrive ...
    EXPECT_EQ(c.good_lines, 0u);      // ... but nothing frames
    EXPECT_EQ(r.bytes.find("$VN"), std::string::npos);
    EXPECT_GT(dev.garbled_bytes(), 0u);
    EXPECT_TRUE(dev.with_device([](VirtualVn100& d) { return d.command_log().empty(); }));
    // At the right speed the same port works.
    set_speed(fd, B115200);
    read_for(fd, 100ms);
    r = read_for(fd, 1000ms);
    c = frame(r.bytes);
    EXPECT_GE(c.good_lines, 30u);
    EXPECT_EQ(c.checksum_failures, 0u);
    ::close(fd);
}

TEST(SimPty, BaudChangeOverThePort) {
    PtyDevice dev(SimOptions{});
    dev.start();
    const int fd = open_host(dev.path(), B115200);
    ASSERT_GE(fd, 0);
    const std::string cmd = p::encode_write_register(5, "230400");
    ASSERT_EQ(::write(fd, cmd.data(), cmd.size()), static_cast<ssize_t>(cmd.size()));
    // The reply comes at the old rate, intact.
    EXPECT_EQ(await_line(fd, "$VNWRG,05,"),
              p::frame_ascii("VNWRG,05,230400", p::ChecksumMode::Xor8));
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(dev.with_device([](VirtualVn100& d) { return d.baud(); }), 230400u);
    set_speed(fd, B230400);
    read_for(fd, 100ms);
    const auto c = frame(read_for(fd, 1000ms).bytes);
    EXPECT_GE(c.good_lines, 30u);
    EXPECT_EQ(c.checksum_failures, 0u);
    ::close(fd);
}

TEST(SimPty, UnplugGivesTheReaderAHangupRemovesTheLinkAndReplugMakesItAgain) {
    const fs::path dir = imuwb::test::scratch_dir("sim_pty_unplug");
    const fs::path link = dir / "vn100";
    PtyDevice dev(SimOptions{}, link);
    dev.start();
    const int fd = open_host(link.string(), B115200);
    ASSERT_GE(fd, 0);
    EXPECT_GE(frame(read_for(fd, 500ms).bytes).good_lines, 10u);
    const std::string old_slave = dev.slave_path();
    dev.unplug();
    EXPECT_FALSE(dev.plugged());
    EXPECT_FALSE(fs::exists(fs::symlink_status(link))) << "the port's name outlived the device";
    const auto r = read_for(fd, 500ms);
    EXPECT_TRUE(r.hangup || r.error == EIO) << "error " << r.error;
    dev.replug();
    EXPECT_TRUE(dev.plugged());
    EXPECT_NE(dev.slave_path(), old_slave);  // the old slave is still open here
    EXPECT_EQ(fs::read_symlink(link).string(), dev.slave_path());
    ::close(fd);
    const int fd2 = open_host(link.string(), B115200);
    ASSERT_GE(fd2, 0);
    EXPECT_GE(frame(read_for(fd2, 500ms).bytes).good_lines, 10u);
    ::close(fd2);
}

TEST(SimPty, DisconnectFaultUnplugsAndReturns) {
    const fs::path dir = imuwb::test::scratch_dir("sim_pty_fault");
    const fs::path link = dir / "vn100";
    SimOptions o;
    o.faults = parse_faults("disconnect=0.5:0.5");
    PtyDevice dev(o, link);
    dev.start();
    const int fd = open_host(link.string(), B115200);
    ASSERT_GE(fd, 0);
    const std::string old_slave = dev.slave_path();
    const auto r = read_for(fd, 1500ms);
    EXPECT_TRUE(r.hangup || r.error == EIO);
    std::this_thread::sleep_for(700ms);
    EXPECT_TRUE(dev.plugged());
    EXPECT_NE(dev.slave_path(), old_slave);
    EXPECT_EQ(fs::read_symlink(link).string(), dev.slave_path());
    ::close(fd);
    const int fd2 = open_host(link.string(), B115200);
    ASSERT_GE(fd2, 0);
    EXPECT_GE(frame(read_for(fd2, 500ms).bytes).good_lines, 10u);
    ::close(fd2);
    EXPECT_EQ(dev.with_device([](VirtualVn100& d) { return d.counters().disconnects; }), 1u);
}

TEST(SimPty, StalledSendsNothingThenResumes) {
    PtyDevice dev(SimOptions{});
    dev.start();
    const int fd = open_host(dev.path(), B115200);
    ASSERT_GE(fd, 0);
    read_for(fd, 200ms);
    dev.set_stalled(true);
    read_for(fd, 100ms);  // what was on the wire
    EXPECT_EQ(read_for(fd, 500ms).bytes, "");
    dev.set_stalled(false);
    EXPECT_GE(frame(read_for(fd, 500ms).bytes).good_lines, 10u);
    ::close(fd);
}
