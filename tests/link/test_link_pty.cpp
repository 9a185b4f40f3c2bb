// The link over real pseudo-terminals against the virtual VN-100 (sim::PtyDevice): auto-baud
// from every rate, identify, configure in the safe order, and a recording equal, line for
// line, to what the simulator emitted.
#include <algorithm>

#include <gtest/gtest.h>

#include "imuwb/protocol/registers.hpp"
#include "pty_fixture.hpp"

using namespace imuwb;
using namespace imuwb::link;
using namespace imuwb::link::test;

namespace {

sim::SimOptions simAt(std::uint32_t baud, double rate_hz) {
    sim::SimOptions o;
    o.baud = baud;
    o.rate_hz = rate_hz;
    return o;
}

}  // namespace

class AutoBaud : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(AutoBaud, DetectsTheRateAndIdentifiesTheUnit) {
    app();
    const std::uint32_t baud = GetParam();
    PtyRig rig("autobaud_" + std::to_string(baud), simAt(baud, 5));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), std::nullopt);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 15000))
        << "no result";
    ASSERT_TRUE(rec.streaming()) << rec.errorText();
    ASSERT_TRUE(rec.identity.has_value());
    EXPECT_EQ(rec.identity->baud, baud);
    EXPECT_TRUE(std::find(rec.states.begin(), rec.states.end(), LinkState::Detecting) !=
                rec.states.end());
    const auto model = rig.dev->with_device([](sim::VirtualVn100& d) { return d.model(); });
    EXPECT_EQ(rec.identity->model, model);
    link.shutdown();
}

INSTANTIATE_TEST_SUITE_P(EveryRate, AutoBaud, ::testing::ValuesIn(protocol::kBaudRates),
                         [](const auto& p) { return std::to_string(p.param); });

TEST(LinkPty, IdentifyReadsTheFourIdentityRegisters) {
    app();
    PtyRig rig("identify", simAt(115200, 40));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    ASSERT_TRUE(rec.identity.has_value()) << rec.errorText();
    const auto [model, serial, fw, hw] = rig.dev->with_device([](sim::VirtualVn100& d) {
        return std::make_tuple(d.model(), d.serial_number(), d.firmware_version(),
                               std::to_string(d.hardware_revision()));
    });
    EXPECT_EQ(rec.identity->model, model);
    EXPECT_EQ(rec.identity->serial, serial);
    EXPECT_EQ(rec.identity->firmware, fw);
    EXPECT_EQ(rec.identity->hardware_revision, hw);
    ASSERT_FALSE(rec.configs.empty());
    EXPECT_EQ(rec.configs.back().async_type.value_or(""), "YMR");
    EXPECT_EQ(rec.configs.back().rate_hz.value_or(0), 40.0);
    // Samples flow into the ring.
    ASSERT_TRUE(waitUntil([&] { return link.samples().size() >= 10; }, 3000));
    std::vector<LiveSample> got;
    link.samples().pop_all(got);
    ASSERT_FALSE(got.empty());
    EXPECT_TRUE(std::all_of(got.begin(), got.end(), [](const LiveSample& s) {
        return s.sample.kind == protocol::MessageKind::YMR;
    }));
    link.shutdown();
}

TEST(LinkPty, ConfigureFollowsTheSafeOrderAndSwitchesTheHostRate) {
    app();
    PtyRig rig("configure", simAt(115200, 40));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    ASSERT_TRUE(rec.streaming()) << rec.errorText();
    const std::size_t before =
        rig.dev->with_device([](sim::VirtualVn100& d) { return d.command_log().size(); });
    DeviceConfig cfg;
    cfg.async_type = "YMR";
    cfg.rate_hz = 100;
    cfg.baud = 230400;
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000)) << rec.errorText();
    EXPECT_TRUE(rec.errors.empty()) << rec.errorText();
    EXPECT_EQ(rec.configs.back().baud.value_or(0), 230400u);
    EXPECT_EQ(rec.configs.back().rate_hz.value_or(0), 100.0);
    const auto [log, baud, rate, paused] = rig.dev->with_device([](sim::VirtualVn100& d) {
        return std::make_tuple(d.command_log(), d.baud(), d.async_rate_hz(), d.async_paused());
    });
    EXPECT_EQ(baud, 230400u);
    EXPECT_EQ(rate, 100.0);
    EXPECT_FALSE(paused);
    // The commands after the open, in order: pause, baud (faster: first, so that 100 Hz fits),
    // verify at the new rate, ADOR, ADOF, resume.
    std::vector<std::string> sent(log.begin() + static_cast<std::ptrdiff_t>(before), log.end());
    auto find = [&](const std::string& prefix, std::size_t from) {
        for (std::size_t i = from; i < sent.size(); ++i)
            if (sent[i].rfind(prefix, 0) == 0) return i;
        return sent.size();
    };
    std::string all;
    for (const auto& s : sent)
        all += s + "\n";
    const std::size_t pause = find("$VNASY,0", 0);
    const std::size_t wbaud = find("$VNWRG,05,230400", pause);
    const std::size_t verify = find("$VNRRG,01", wbaud);
    const std::size_t ador = find("$VNWRG,06,14", verify);
    const std::size_t adof = find("$VNWRG,07,100", ador);
    const std::size_t resume = find("$VNASY,1", adof);
    EXPECT_EQ(pause, 0u) << all;
    EXPECT_LT(resume, sent.size()) << all;
    EXPECT_EQ(resume, sent.size() - 1) << all;
    // Data flows at the new rate through the new baud.
    const quint64 good0 = rec.health.empty() ? 0 : rec.health.back().lines_good;
    spin(1000);
    ASSERT_FALSE(rec.health.empty());
    EXPECT_GT(rec.health.back().lines_good - good0, 70u);
    link.shutdown();
}

TEST(LinkPty, ConfigureWarnsWhenTheRateDoesNotFitTheBaud) {
    app();
    PtyRig rig("nofit", simAt(115200, 40));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    DeviceConfig cfg;
    cfg.rate_hz = 200;  // 200 Hz of YMR needs 460800
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000));
    ASSERT_FALSE(rec.warnings.empty());
    EXPECT_TRUE(rec.warnings.front().contains("does not fit 115200 baud"))
        << rec.warnings.front().toStdString();
    link.shutdown();
}

TEST(LinkPty, ConfigureReportsADeviceErrorByName) {
    app();
    PtyRig rig("vnerr", simAt(115200, 40));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    DeviceConfig cfg;
    protocol::BinaryOutputConfig bo;
    bo.async_mode = 1;
    bo.rate_divisor = 1;
    bo.groups = 0x01;
    bo.masks[0] = 0x0FFF;  // every Common field at 800 Hz: far more than 115200 baud carries
    cfg.binary_outputs[0] = bo;
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000));
    ASSERT_TRUE(rec.hasError(LinkError::Kind::DeviceError)) << rec.errorText();
    EXPECT_TRUE(rec.errors.front().message.contains("binary output 1")) << rec.errorText();
    EXPECT_TRUE(rec.errors.front().message.contains("device error")) << rec.errorText();
    // The unit was resumed anyway.
    EXPECT_FALSE(rig.dev->with_device([](sim::VirtualVn100& d) { return d.async_paused(); }));
    link.shutdown();
}

TEST(LinkPty, RecordingEqualsWhatTheSimulatorEmittedLineForLine) {
    app();
    PtyRig rig("record", simAt(115200, 50));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    link.open(rig.port(), 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    ASSERT_TRUE(rec.streaming()) << rec.errorText();
    const auto file = rig.dir / "rec.imuwb";
    link.startRecording(QString::fromStdString(file.string()), "line-for-line test");
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    spin(2500);
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    const FileContents fc = readSessionFile(file);
    ASSERT_TRUE(fc.error.empty()) << fc.error;
    EXPECT_TRUE(fc.closed_cleanly);
    const auto recorded = asyncLines(fc.lines);
    const auto emitted = rig.emitted->snapshot();
    ASSERT_GE(recorded.size(), 100u);
    const auto first = std::find(emitted.begin(), emitted.end(), recorded.front());
    ASSERT_NE(first, emitted.end());
    const auto k = static_cast<std::size_t>(first - emitted.begin());
    ASSERT_LE(k + recorded.size(), emitted.size());
    for (std::size_t i = 0; i < recorded.size(); ++i)
        ASSERT_EQ(recorded[i], emitted[k + i]) << "record " << i;
    // A clean stream: the file holds nothing but whole lines and their CR LF, no Bytes records.
    std::string expect;
    for (const auto& l : fc.lines)
        expect += l + "\r\n";
    EXPECT_EQ(fc.received, expect);
    EXPECT_TRUE(fc.markers.empty());
    EXPECT_EQ(rec.stopped.front().second, fc.lines.size());
    link.shutdown();
}
