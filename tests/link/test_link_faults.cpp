// Faults over real pseudo-terminals: garbage and bad checksums are counted, skipped and kept in
// the file; a stalled device and an unplug are detected and reported; reconnecting resumes the
// recording in the same session file with the gap marked.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "imuwb/protocol/line.hpp"
#include "imuwb/session/reader.hpp"
#include <nlohmann/json.hpp>
#include "pty_fixture.hpp"

using namespace imuwb;
using namespace imuwb::link;
using namespace imuwb::link::test;

namespace {

sim::SimOptions simWith(const std::string& faults, double rate_hz = 50) {
    sim::SimOptions o;
    o.baud = 115200;
    o.rate_hz = rate_hz;
    o.faults = sim::parse_faults(faults);
    o.seed = 7;
    return o;
}

}  // namespace

TEST(LinkFaults, GarbageAndBadChecksumsAreCountedSkippedAndRecorded) {
    app();
    PtyRig rig("garbage", simWith("corrupt=0.1,garbage=0.1"));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    const auto file = rig.dir / "garbage.imuwb";
    link.startRecording(QString::fromStdString(file.string()));
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    spin(2500);
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    ASSERT_FALSE(rec.health.empty());
    const Health h = rec.health.back();
    EXPECT_GT(h.checksum_failures, 0u);
    EXPECT_GT(h.skipped_bytes, 0u);
    EXPECT_GT(h.lines_good, 80u);
    // Only verified lines reach the ring.
    std::vector<LiveSample> got;
    link.samples().pop_all(got);
    ASSERT_FALSE(got.empty());
    for (const auto& s : got)
        ASSERT_EQ(protocol::check_line(s.sample.raw).status, protocol::LineStatus::Ok)
            << s.sample.raw;
    // The file keeps the corrupt lines and the garbage: the emitted lines (corrupt ones too)
    // from the first recorded one on are all there, in order.
    const FileContents fc = readSessionFile(file);
    ASSERT_TRUE(fc.error.empty()) << fc.error;
    const auto emitted = rig.emitted->snapshot();
    const auto recorded = asyncLines(fc.lines);
    ASSERT_FALSE(recorded.empty());
    const auto first = std::find(emitted.begin(), emitted.end(), recorded.front());
    ASSERT_NE(first, emitted.end());
    std::size_t bad_in_file = 0;
    for (std::size_t i = 0; i < recorded.size(); ++i) {
        ASSERT_EQ(recorded[i], *(first + static_cast<std::ptrdiff_t>(i))) << "record " << i;
        if (protocol::check_line(recorded[i]).status != protocol::LineStatus::Ok) ++bad_in_file;
    }
    EXPECT_GT(bad_in_file, 0u);
    // The garbage is in the file too, as Bytes records between the lines.
    std::size_t line_bytes = 0;
    for (const auto& l : fc.lines)
        line_bytes += l.size() + 2;
    EXPECT_GT(fc.received.size(), line_bytes);
    link.shutdown();
}

TEST(LinkFaults, AStalledDeviceIsReportedAndTheRecoveryToo) {
    app();
    PtyRig rig("stall", simWith(""));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    spin(300);
    EXPECT_FALSE(rec.hasError(LinkError::Kind::Stalled));
    rig.dev->set_stalled(true);
    ASSERT_TRUE(waitUntil([&] { return rec.hasError(LinkError::Kind::Stalled); }, 3000));
    EXPECT_TRUE(rec.errors.back().message.contains(rig.port()));
    rig.dev->set_stalled(false);
    ASSERT_TRUE(waitUntil(
        [&] {
            return std::any_of(rec.warnings.begin(), rec.warnings.end(),
                               [](const QString& w) { return w.contains("flowing again"); });
        },
        3000));
    EXPECT_EQ(link.state(), LinkState::Streaming);
    link.shutdown();
}

TEST(LinkFaults, UnplugIsDetectedAndReconnectResumesTheSameSessionWithTheGapMarked) {
    app();
    PtyRig rig("unplug", simWith(""));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    const auto file = rig.dir / "unplug.imuwb";
    link.startRecording(QString::fromStdString(file.string()));
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    spin(800);
    rig.dev->unplug();
    ASSERT_TRUE(waitUntil([&] { return rec.hasError(LinkError::Kind::Disconnected); }, 3000));
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Reconnecting; }, 1000));
    // While the device is away the file is closed cleanly, with everything recorded so far.
    spin(250);
    const FileContents mid = readSessionFile(file);
    EXPECT_TRUE(mid.closed_cleanly) << "the file stayed open during the unplug";
    EXPECT_FALSE(std::filesystem::exists(rig.dev->path())) << "the port's name outlived the device";
    const std::size_t before = asyncLines(mid.lines).size();
    EXPECT_GT(before, 10u);
    spin(300);
    rig.dev->replug();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Streaming; }, 8000))
        << rec.errorText();
    spin(800);
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    const FileContents fc = readSessionFile(file);
    ASSERT_TRUE(fc.error.empty()) << fc.error;
    EXPECT_TRUE(fc.closed_cleanly);
    EXPECT_EQ(rec.started.size(), 1u);  // one session, not two
    ASSERT_GE(fc.markers.size(), 2u);
    EXPECT_NE(fc.markers[0].find("GAP"), std::string::npos) << fc.markers[0];
    EXPECT_NE(fc.markers[1].find("reconnected"), std::string::npos) << fc.markers[1];
    EXPECT_GT(asyncLines(fc.lines).size(), before + 10);
    // The session loads as one recording resumed once: no "records after #END" warning, the
    // trailer counting the whole file, and the sample times running on across the gap.
    const auto loaded = session::load_session(file);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    EXPECT_GT(loaded.session.size(), before + 10);
    EXPECT_TRUE(loaded.session.report.closed_cleanly);
    // One #RESUME per reopening of the port; a reopening whose probe got no answer (a slow,
    // loaded machine) is closed again and counts too.
    EXPECT_GE(loaded.session.metadata.value("resumes", 0), 1);
    for (const auto& w : loaded.session.report.warnings) {
        EXPECT_EQ(w.find("after the #END"), std::string::npos) << w;
        EXPECT_EQ(w.find("trailer counts"), std::string::npos) << w;
    }
    EXPECT_GT(loaded.session.report.gaps, 0u);
    link.shutdown();
}

TEST(LinkFaults, WithoutAutoReconnectAnUnplugClosesTheFileCleanly) {
    app();
    PtyRig rig("unplug_noreconnect", simWith(""));
    Link link(nullptr, fastOptions());
    link.setAutoReconnect(false);
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    const auto file = rig.dir / "closed.imuwb";
    link.startRecording(QString::fromStdString(file.string()));
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    spin(500);
    rig.dev->unplug();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    EXPECT_TRUE(rec.hasError(LinkError::Kind::Disconnected));
    EXPECT_TRUE(waitUntil([&] { return link.state() == LinkState::Error; }, 1000));
    const FileContents fc = readSessionFile(file);
    EXPECT_TRUE(fc.closed_cleanly);
    EXPECT_FALSE(asyncLines(fc.lines).empty());
    link.shutdown();
}

// One count for the same bytes (issue 12): a faulty simulator recorded over a real
// pseudo-terminal. The recording is bracketed by stalls of the simulator, so that nothing is in
// flight when it starts or ends; then the live counters over the recording (Health, as the
// workstation's live panel shows them), the counters `imuwb info --json` gives for the file
// (its `stream`), and the faults the simulator says it injected in that window are the same.
TEST(LinkFaults, LiveCountersTheFileAndTheSimulatorAgreeOnTheSameBytes) {
    app();
    PtyRig rig("onecount", simWith("corrupt=0.08,garbage=0.08,drop=0.02", 50));
    LinkOptions opts = fastOptions();
    opts.stall_timeout_ms = 5000;  // the brackets are stalls, not faults
    Link link(nullptr, opts);
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    auto settle = [&] {  // nothing in flight, and a health report taken after that
        spin(300);
        const std::size_t n = rec.health.size();
        EXPECT_TRUE(waitUntil([&] { return rec.health.size() >= n + 2; }, 3000));
        return rec.health.back();
    };
    auto sim = [&] {
        return rig.dev->with_device([](sim::VirtualVn100& d) { return d.counters(); });
    };
    rig.dev->set_stalled(true);
    const Health h0 = settle();
    const auto s0 = sim();
    const auto file = rig.dir / "onecount.imuwb";
    link.startRecording(QString::fromStdString(file.string()));
    ASSERT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    rig.dev->set_stalled(false);
    spin(4000);
    rig.dev->set_stalled(true);
    const Health h1 = settle();
    const auto s1 = sim();
    link.stopRecording();
    ASSERT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    link.shutdown();
    ASSERT_TRUE(rec.errors.empty()) << rec.errorText();

    // The simulator's truth in the window.
    const std::uint64_t sent = s1.async_lines - s0.async_lines;
    const std::uint64_t corrupted = s1.corrupted - s0.corrupted;
    const std::uint64_t garbage = s1.garbage_bytes - s0.garbage_bytes;
    ASSERT_EQ(s1.replies, s0.replies) << "a command reply in the window: not the test meant";
    ASSERT_GT(sent, 150u);
    ASSERT_GT(corrupted, 0u) << "no corrupt line in the window: no test";
    ASSERT_GT(garbage, 0u) << "no garbage in the window: no test";

    // The file, as `imuwb info --json` counts it.
    const std::string cmd = "'" + (::imuwb::test::binary_dir() / "app" / "imuwb").string() +
                            "' info --json '" + file.string() + "'";
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;)
            out.append(buf, n);
        ASSERT_EQ(::pclose(p), 0) << out;
    }
    const auto j = nlohmann::json::parse(out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << out;
    ASSERT_TRUE(j.contains("stream")) << out;
    const auto& st = j["stream"];
    const auto& e = st["errors"];
    const std::uint64_t f_good = st["good_lines"], f_bin = st["binary_packets"];
    const std::uint64_t f_cs = e["checksum_failures"], f_crc = e["binary_crc_failures"];
    const std::uint64_t f_mal = e["malformed_lines"], f_over = e["oversized_lines"],
                        f_trunc = e["truncated_lines"], f_skip = e["skipped_bytes"];

    // Live == file.
    EXPECT_EQ(h1.lines_good - h0.lines_good, f_good + f_bin);
    EXPECT_EQ(h1.checksum_failures - h0.checksum_failures, f_cs + f_crc);
    EXPECT_EQ(h1.malformed - h0.malformed, f_mal + f_over + f_trunc);
    EXPECT_EQ(h1.skipped_bytes - h0.skipped_bytes, f_skip);
    // File == simulator.
    EXPECT_EQ(f_cs, corrupted);
    EXPECT_EQ(f_good, sent - corrupted);
    EXPECT_EQ(f_skip, garbage);
    EXPECT_EQ(f_mal + f_over + f_trunc + f_crc + f_bin, 0u);
}
