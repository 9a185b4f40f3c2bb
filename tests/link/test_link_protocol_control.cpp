// Register 30 over a real pseudo-terminal: the ",T" serial count and the sequence gaps the link
// counts from it, and the switch to CRC-16 whichever SerialChecksum value the firmware takes.
#include <algorithm>
#include <iostream>
#include <set>

#include <gtest/gtest.h>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/session/builder.hpp"
#include "imuwb/session/reader.hpp"
#include "pty_fixture.hpp"
#include "sanitizers.hpp"

using namespace imuwb;
using namespace imuwb::link;
using namespace imuwb::link::test;

namespace {

sim::SimOptions sim50(const std::string& faults = "", std::uint8_t crc16_code = 2) {
    sim::SimOptions o;
    o.baud = 115200;
    o.rate_hz = 50;
    o.seed = 11;
    o.faults = sim::parse_faults(faults);
    o.crc16_serial_checksum = crc16_code;
    return o;
}

// The count field of an emitted "$VN...,T<n>*hh" line, or -1.
long long countOf(const std::string& line) {
    protocol::Sample s;
    if (!protocol::parse_ascii_sample(line, s) || !s.has(protocol::field::Count)) return -1;
    return static_cast<long long>(s.count);
}

// The register 30 writes among the commands the simulator received.
std::vector<std::string> reg30Writes(PtyRig& rig) {
    const auto log = rig.dev->with_device([](sim::VirtualVn100& d) { return d.command_log(); });
    std::vector<std::string> w;
    for (const auto& c : log)
        if (c.rfind("$VNWRG,30,", 0) == 0) w.push_back(c);
    return w;
}

// Opens the link on the rig and turns the ",T" serial count on (register 30); true when the
// unit took it.
bool streamWithSerialCount(Link& link, Recorder& rec, PtyRig& rig) {
    if (!openAndStream(link, rec, rig.port())) return false;
    DeviceConfig cfg;
    cfg.serial_count = 1;
    link.configure(cfg);
    return waitUntil([&] { return rec.configs.size() >= 2; }, 8000) && rec.errors.empty() &&
           rec.configs.back().serial_count.value_or(0) == 1;
}

// Opens the link on the rig with the serial count on, records `ms` of its stream to a file and
// loads it (a failed step leaves a test failure and an empty result).
session::LoadResult recordCounted(PtyRig& rig, const std::string& name, int ms) {
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    if (!streamWithSerialCount(link, rec, rig)) {
        ADD_FAILURE() << rec.errorText();
        return {};
    }
    spin(300);  // every line from here on has its count
    const auto file = rig.dir / (name + ".imuwb");
    link.startRecording(QString::fromStdString(file.string()));
    EXPECT_TRUE(waitUntil([&] { return !rec.started.empty(); }, 2000));
    spin(ms);
    link.stopRecording();
    EXPECT_TRUE(waitUntil([&] { return !rec.stopped.empty(); }, 3000));
    link.shutdown();
    return session::load_session(file);
}

}  // namespace

TEST(LinkProtocolControl, SequenceGapsFromTheSerialCountEqualTheLinesTheUnitDropped) {
    app();
    PtyRig rig("seqgaps", sim50("drop=0.05"));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(streamWithSerialCount(link, rec, rig)) << rec.errorText();
    spin(3000);  // ~150 lines at 50 Hz, ~7 of them dropped
    rig.dev->set_stalled(true);
    spin(300);
    const std::size_t seen = rec.health.size();
    ASSERT_TRUE(waitUntil([&] { return rec.health.size() > seen + 1; }, 2000));
    const Health h = rec.health.back();

    // The truth: the counts the simulator put on the lines it sent. Between the first and the
    // last counted line the link received, every count not sent is a dropped line.
    std::vector<LiveSample> got;
    link.samples().pop_all(got);
    long long first = -1, last = -1;
    for (const auto& s : got) {
        if (!s.sample.has(protocol::field::Count)) continue;
        if (first < 0) first = static_cast<long long>(s.sample.count);
        last = static_cast<long long>(s.sample.count);
    }
    ASSERT_GT(first, 0) << "no counted line reached the link";
    ASSERT_GT(last - first, 100);
    std::set<long long> sent;
    for (const auto& l : rig.emitted->snapshot())
        if (const long long c = countOf(l); c >= first && c <= last) sent.insert(c);
    const auto dropped =
        static_cast<quint64>((last - first + 1) - static_cast<long long>(sent.size()));
    EXPECT_GT(dropped, 0u) << "the drop fault dropped nothing in the window: no test";
    EXPECT_EQ(h.sequence_gaps, dropped);
    EXPECT_LE(h.sequence_gaps,
              rig.dev->with_device([](sim::VirtualVn100& d) { return d.counters().dropped; }));
    link.shutdown();
}

TEST(LinkProtocolControl, Crc16OnAFirmwareThatTakesTwo) {
    app();
    PtyRig rig("crc2", sim50("", 2));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    EXPECT_EQ(rec.configs.back().checksum.value_or(protocol::ChecksumMode::None),
              protocol::ChecksumMode::Xor8);
    DeviceConfig cfg;
    cfg.checksum = protocol::ChecksumMode::Crc16;
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000)) << rec.errorText();
    ASSERT_TRUE(rec.errors.empty()) << rec.errorText();
    EXPECT_EQ(rec.configs.back().checksum, protocol::ChecksumMode::Crc16);
    const auto writes = reg30Writes(rig);
    ASSERT_EQ(writes.size(), 1u);
    EXPECT_NE(writes[0].find(",2,"), std::string::npos) << writes[0];
    const auto before = rig.emitted->snapshot().size();
    spin(600);
    const auto lines = rig.emitted->snapshot();
    ASSERT_GT(lines.size(), before + 10);
    EXPECT_EQ(protocol::check_line(lines.back()).mode, protocol::ChecksumMode::Crc16)
        << lines.back();
    ASSERT_FALSE(rec.health.empty());
    EXPECT_EQ(rec.health.back().checksum_failures, 0u);
    link.shutdown();
}

// Regression for the unverified register 30 value: on a firmware that takes 3 for CRC-16, the
// link wrote 2, the unit stayed in 8-bit mode, and the link reported CRC-16 on.
TEST(LinkProtocolControl, Crc16OnAFirmwareThatTakesThreeIsFoundByItsReplies) {
    app();
    PtyRig rig("crc3", sim50("", 3));
    Link link(nullptr, fastOptions());
    Recorder rec(link);
    ASSERT_TRUE(openAndStream(link, rec, rig.port())) << rec.errorText();
    DeviceConfig cfg;
    cfg.checksum = protocol::ChecksumMode::Crc16;
    link.configure(cfg);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 2; }, 8000)) << rec.errorText();
    ASSERT_TRUE(rec.errors.empty()) << rec.errorText();
    EXPECT_EQ(rec.configs.back().checksum, protocol::ChecksumMode::Crc16);
    const auto writes = reg30Writes(rig);
    ASSERT_EQ(writes.size(), 2u);
    EXPECT_NE(writes[0].find(",2,"), std::string::npos) << writes[0];
    EXPECT_NE(writes[1].find(",3,"), std::string::npos) << writes[1];
    EXPECT_TRUE(std::any_of(rec.warnings.begin(), rec.warnings.end(),
                            [](const QString& w) { return w.contains("SerialChecksum = 3"); }));
    EXPECT_EQ(rig.dev->with_device([](sim::VirtualVn100& d) { return d.output_checksum(); }),
              protocol::ChecksumMode::Crc16);
    // Commands still work in the new mode: a rate change afterwards succeeds.
    DeviceConfig rate;
    rate.rate_hz = 20;
    link.configure(rate);
    ASSERT_TRUE(waitUntil([&] { return rec.configs.size() >= 3; }, 8000)) << rec.errorText();
    EXPECT_TRUE(rec.errors.empty()) << rec.errorText();
    EXPECT_EQ(rig.dev->with_device([](sim::VirtualVn100& d) { return d.async_rate_hz(); }), 20.0);
    link.shutdown();
}

// Honest gaps in a recording (issue 14, item 5): with the ",T" serial count on, the session
// file's gaps are the lines the unit dropped, counted from the count (the truth: what the
// simulator put on the lines it sent), and nothing else, whatever the pty's timing did.
TEST(LinkProtocolControl, ARecordingWithTheSerialCountHasItsDroppedLinesAsItsOnlyGaps) {
    app();
    PtyRig rig("countgaps", sim50("drop=0.05"));
    const auto loaded = recordCounted(rig, "countgaps", 3000);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto* count = loaded.session.find("count");
    ASSERT_NE(count, nullptr);
    ASSERT_GT(count->values.size(), 100u);
    const auto first = static_cast<long long>(count->values.front());
    const auto last = static_cast<long long>(count->values.back());
    std::set<long long> sent;
    for (const auto& l : rig.emitted->snapshot())
        if (const long long c = countOf(l); c >= first && c <= last) sent.insert(c);
    std::uint64_t missing = 0, runs = 0;
    for (long long c = first; c <= last; ++c)
        if (!sent.count(c)) {
            ++missing;
            if (c == first || sent.count(c - 1)) ++runs;
        }
    ASSERT_GT(missing, 0u) << "the drop fault dropped nothing: no test";
    EXPECT_EQ(loaded.session.report.gaps, runs);
    EXPECT_EQ(loaded.session.report.duplicates, 0u);
    const std::string said = "(" + std::to_string(missing) + " sample(s) missing)";
    const auto& w = loaded.session.report.warnings;
    EXPECT_TRUE(std::any_of(w.begin(), w.end(), [&](const std::string& x) {
        return x.find(said) != std::string::npos;
    })) << said;
}

// Honest gaps without a counter (issue 14, item 5): a 200 Hz recording over the pty with 5 % of
// the lines dropped. Its receive times alone (the count set aside) must give exactly the lines
// the unit dropped, through the scheduler's jitter and the pty's bursts; the count, which the
// test above checks against the simulator, is the truth.
TEST(LinkProtocolControl, DroppedLinesWithoutACounterAreCountedFromTheArrivalFloor) {
    app();
    sim::SimOptions o = sim50("drop=0.05");
    o.rate_hz = 200;
    o.async_type = "YPR";  // short lines: 200 Hz fits the link's 115200 baud
    PtyRig rig("floorgaps", o);
    const auto loaded = recordCounted(rig, "floorgaps", 4000);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto* count = loaded.session.find("count");
    ASSERT_NE(count, nullptr);
    const auto& c = count->values;
    const auto& t = loaded.session.time_s;
    const std::size_t n = t.size();
    ASSERT_GT(n, 500u);
    // The truth where the floor looks (not within kArrivalFloorEdge samples of either end).
    std::uint64_t runs = 0, missing = 0, pauses = 0;
    for (std::size_t i = 1; i < n; ++i) {
        if (t[i] - t[i - 1] > 1.5 / 200.0) ++pauses;
        if (i < session::kArrivalFloorEdge || n - i < session::kArrivalFloorEdge) continue;
        if (const double d = c[i] - c[i - 1]; d > 1) {
            ++runs;
            missing += static_cast<std::uint64_t>(d - 1);
        }
    }
    ASSERT_GT(missing, 0u) << "the drop fault dropped nothing: no test";
    session::LoadReport rep;
    const double rate = session::check_time_base(t, 0.0, rep, nullptr);
    // How far the host fell behind the unit: each line's delay over the least delay, from the
    // sensor's own count (the truth). Behind by more than the floor's window (64 lines, 320 ms)
    // the backlog lifts the floor like a lost line: a sanitizer's slowed reader did it (TSan in
    // CI: 42 lines for 41), and so did a machine running a build beside the tests (41 for 40,
    // 23 runs for 39). In the release build: the runs and the lines within 1 when the host
    // kept up; within 2 when it did not, and then said.
    double least = 1e300, most = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
        const double delay = (t[i] - t[0]) - (c[i] - c[0]) / 200.0;
        least = std::min(least, delay);
        most = std::max(most, delay);
    }
    constexpr double kWindowS = 64 / 200.0;
#if defined(IMUWB_UNDER_TSAN) || defined(IMUWB_UNDER_ASAN)
    // Under a sanitizer the floor has missed by one even with the host within the window (CI,
    // TSan: 38 runs for 39, 41 lines for 40, less than 320 ms behind): the slowed reader's timing
    // is not what the floor was built for. Within 2 there, always.
    const bool kept_up = false;
#else
    const bool kept_up = most - least < kWindowS;
#endif
    if (kept_up) {
        // The runs and the lines to within one each: a pause is a count of periods only to
        // within the scheduler's jitter. A line delayed by half a period beside a lost one reads
        // as one more (fresh-machine check, a build beside it: 41 lines for 40, 39 runs for 39),
        // and two runs one line apart can read as one (fresh-machine check, nothing beside it:
        // 40 runs for 41, 42 lines for 42); both times the host was inside the floor's window.
        constexpr std::uint64_t kJitterSlack = 1;
        EXPECT_LE(rep.gaps, runs + kJitterSlack);
        EXPECT_GE(rep.gaps + kJitterSlack, runs);
        EXPECT_LE(rep.missing_samples, missing + kJitterSlack);
        EXPECT_GE(rep.missing_samples + kJitterSlack, missing);
    } else {
        constexpr std::uint64_t kBacklogSlack = 2;
        std::cout << "  the host fell " << (most - least) * 1e3
                  << " ms behind the unit (the floor's window: " << kWindowS * 1e3 << " ms)\n";
        EXPECT_LE(rep.gaps, runs + kBacklogSlack);
        EXPECT_GE(rep.gaps + kBacklogSlack, runs);
        EXPECT_LE(rep.missing_samples, missing + kBacklogSlack);
        EXPECT_GE(rep.missing_samples + kBacklogSlack, missing);
    }
    EXPECT_EQ(rep.duplicates, 0u);
    EXPECT_NEAR(rate, 200.0, 0.5);
    std::cout << "  receive pauses > 1.5 periods: " << pauses << "; lost runs " << runs << " ("
              << missing << " lines); the floor: " << rep.gaps << " (" << rep.missing_samples
              << ")\n";
}
