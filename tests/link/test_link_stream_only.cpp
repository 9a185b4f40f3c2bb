// Devices that stream but never answer a command: the EECE5554 course's VN-100 emulator (a script
// that writes a real capture's $VNYMR lines to a pseudo-terminal at 200 Hz and never reads), a
// unit wired TX-only, a replay, a logger in between. The link must record what they send,
// verbatim and in order, at a fixed and at an automatic baud; identity and configuration are
// "unknown: the device does not answer commands", and a command is refused at once.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "imuwb/protocol/checksum.hpp"
#include "pty_fixture.hpp"

using namespace imuwb::link;
using namespace imuwb::link::test;

namespace {

// A pseudo-terminal whose master side only writes: `lines` of YMR at `rate_hz`, never a read.
class WriteOnlyEmulator {
  public:
    explicit WriteOnlyEmulator(double rate_hz) {
        master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
        if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
        slave_ = ::ptsname(master_);
        thread_ = std::thread([this, rate_hz] {
            const auto period = std::chrono::duration<double>(1.0 / rate_hz);
            auto next = std::chrono::steady_clock::now();
            for (int i = 0; !stop_; ++i) {
                char body[160];
                std::snprintf(body, sizeof body,
                              "VNYMR,%+08.3f,-001.234,+002.345,+0.4012,+0.1234,-0.2345,"
                              "+00.012,-00.034,-09.807,+0.001234,-0.002345,%+09.6f",
                              -180.0 + (i % 36000) * 0.01, (i % 1000) * 1e-6);
                const std::string line =
                    imuwb::protocol::frame_ascii(body, imuwb::protocol::ChecksumMode::Xor8) +
                    "\r\n";
                if (::write(master_, line.data(), line.size()) ==
                    static_cast<ssize_t>(line.size())) {
                    const std::lock_guard lock(mu_);
                    sent_.push_back(line.substr(0, line.size() - 2));
                }
                next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
                std::this_thread::sleep_until(next);
            }
        });
    }
    ~WriteOnlyEmulator() {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
        if (master_ >= 0) ::close(master_);
    }
    QString port() const { return QString::fromStdString(slave_); }
    std::vector<std::string> sent() const {
        const std::lock_guard lock(mu_);
        return sent_;
    }

  private:
    int master_ = -1;
    std::string slave_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    mutable std::mutex mu_;
    std::vector<std::string> sent_;
};

void recordsVerbatim(std::optional<std::uint32_t> baud, const std::string& name) {
    app();
    WriteOnlyEmulator emu(200);
    ASSERT_FALSE(emu.port().isEmpty());
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(emu.port(), baud);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 15000));
    ASSERT_TRUE(rec.streaming()) << rec.errorText();
    ASSERT_TRUE(rec.identity.has_value());
    EXPECT_FALSE(rec.identity->answers_commands);
    EXPECT_EQ(rec.identity->model, kNoCommandsReason);
    EXPECT_EQ(rec.identity->baud, baud.value_or(115200));  // auto: the first rate tried streams

    const auto file = imuwb::test::scratch_dir("link/stream_only_" + name) / "rec.imuwb";
    link.startRecording(QString::fromStdString(file.string()), "write-only emulator");
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    // A command on such a device is refused at once and the recording goes on.
    const auto errors_before = rec.errors.size();
    DeviceConfig c;
    c.rate_hz = 50;
    link.configure(c);
    ASSERT_TRUE(waitUntil([&] { return rec.errors.size() > errors_before; }, 1000));
    EXPECT_NE(rec.errors.back().message.toStdString().find(kNoCommandsReason), std::string::npos)
        << rec.errors.back().message.toStdString();
    spin(1500);
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    link.shutdown();

    const FileContents fc = readSessionFile(file);
    ASSERT_TRUE(fc.error.empty()) << fc.error;
    EXPECT_TRUE(fc.closed_cleanly);
    const auto recorded = asyncLines(fc.lines);
    const auto sent = emu.sent();
    ASSERT_GE(recorded.size(), 200u) << "1.5 s at 200 Hz";
    const auto first = std::find(sent.begin(), sent.end(), recorded.front());
    ASSERT_NE(first, sent.end());
    const auto k = static_cast<std::size_t>(first - sent.begin());
    ASSERT_LE(k + recorded.size(), sent.size());
    for (std::size_t i = 0; i < recorded.size(); ++i)
        ASSERT_EQ(recorded[i], sent[k + i]) << "record " << i;
}

}  // namespace

TEST(LinkStreamOnly, WriteOnlyDeviceIsRecordedVerbatimAtAFixedBaud) {
    recordsVerbatim(230400, "fixed");
}

TEST(LinkStreamOnly, WriteOnlyDeviceIsRecordedVerbatimAtAutoBaud) {
    recordsVerbatim(std::nullopt, "auto");
}
