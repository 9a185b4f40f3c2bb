// The in-process simulated VN-100 ("sim:vn100", the GUI's "Simulated VN-100"): the same link,
// no pseudo-terminal.
#include <chrono>

#include <gtest/gtest.h>

#include "imuwb/session/reader.hpp"
#include "link_test_util.hpp"
#include "test_data.hpp"

using namespace imuwb;
using namespace imuwb::link;
using namespace imuwb::link::test;

TEST(LinkSim, AutoDetectsIdentifiesStreamsAndRecords) {
    app();
    LinkOptions o;
    o.listen_ms = 100;
    o.health_interval_ms = 200;
    Link link(nullptr, o);
    Recorder rec(link);
    link.open(kSimulatedPort, std::nullopt);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    ASSERT_TRUE(rec.streaming()) << rec.errorText();
    ASSERT_TRUE(rec.identity.has_value());
    EXPECT_EQ(rec.identity->model, "VN-100T");
    EXPECT_EQ(rec.identity->baud, 115200u);
    const auto file = ::imuwb::test::scratch_dir("link/sim") / "sim.imuwb";
    link.startRecording(QString::fromStdString(file.string()), "sim");
    spin(1000);
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    std::vector<LiveSample> got;
    link.samples().pop_all(got);
    EXPECT_GT(got.size(), 30u);
    ASSERT_FALSE(rec.health.empty());
    EXPECT_GT(rec.health.back().lines_per_s, 20.0);
    EXPECT_EQ(rec.health.back().configured_rate_hz, 40.0);
    const auto loaded = session::load_session(file);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    EXPECT_GT(loaded.session.size(), 30u);
    EXPECT_EQ(loaded.session.device.model, "VN-100T");
}

TEST(LinkSim, ConfigureChangesTheRateAndBaud) {
    app();
    LinkOptions o;
    o.health_interval_ms = 200;
    Link link(nullptr, o);
    Recorder rec(link);
    link.open(kSimulatedPort, 115200);
    ASSERT_TRUE(waitUntil([&] { return rec.streaming() || !rec.errors.empty(); }, 8000));
    DeviceConfig cfg;
    cfg.rate_hz = 200;
    cfg.baud = 921600;
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000));
    EXPECT_TRUE(rec.errors.empty()) << rec.errorText();
    EXPECT_EQ(rec.configs.back().baud.value_or(0), 921600u);
    const std::size_t n0 = rec.health.size();
    spin(1200);
    ASSERT_GT(rec.health.size(), n0 + 2);
    EXPECT_GT(rec.health.back().lines_per_s, 150.0);
}

TEST(LinkSim, ShutdownIsBoundedEvenWhileDetecting) {
    app();
    Link link;
    link.open("/dev/imuwb-does-not-exist", std::nullopt);
    Link busy;
    busy.open(kSimulatedPort, std::nullopt);
    spin(50);
    const auto t0 = std::chrono::steady_clock::now();
    busy.shutdown();
    link.shutdown();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(LinkSim, OpeningAMissingPortSaysNotFound) {
    app();
    Link link;
    Recorder rec(link);
    link.open("/dev/imuwb-does-not-exist", 115200);
    ASSERT_TRUE(waitUntil([&] { return !rec.errors.empty(); }, 3000));
    EXPECT_EQ(rec.errors.front().kind, LinkError::Kind::NotFound) << rec.errorText();
    EXPECT_TRUE(waitUntil([&] { return link.state() == LinkState::Error; }, 1000));
}
