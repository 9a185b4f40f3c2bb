// Offline simulation into a session file: loads with core's loader, every line intact, the
// metadata says what was simulated, and the file is byte-identical for the same options.
#include <algorithm>

#include <gtest/gtest.h>

#include "imuwb/session/reader.hpp"
#include "imuwb/session/stream_summary.hpp"
#include "imuwb/sim/offline.hpp"
#include "imuwb/sim/sample_session.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;
using namespace imuwb::sim;
using namespace std::chrono_literals;

namespace {

SimOptions faulty() {
    SimOptions o;
    o.seed = 11;
    o.faults = parse_faults("corrupt=0.01,garbage=0.01,drop=0.005");
    return o;
}

}  // namespace

TEST(SimOffline, SessionHoldsEveryByteTheDeviceSent) {
    const fs::path dir = imuwb::test::scratch_dir("sim_offline");
    const fs::path file = dir / "s.imuwb";
    const auto r = write_simulated_session(file, faulty(), 120.0);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_FALSE(fs::exists(file.string() + ".part"));

    // The same device in memory, for comparison.
    VirtualVn100 dev(faulty());
    std::string sent;
    std::vector<std::int64_t> times;
    for (int i = 0; i < 1200; ++i) {
        dev.advance(100ms);
        for (auto& c : dev.read_chunks()) {
            sent += c.bytes;
            times.push_back(c.time.count());
        }
    }
    std::string stored;
    std::vector<std::int64_t> stored_times;
    imuwb::session::SessionFileInfo info;
    imuwb::session::LoadReport report;
    const auto rr = imuwb::session::read_session_records(
        file,
        [&](const imuwb::session::format::Record& rec, std::uint64_t) {
            stored += imuwb::session::format::received_bytes(rec);
            if (rec.kind != imuwb::session::format::RecordKind::Marker)
                stored_times.push_back(rec.time_ns);
            return true;
        },
        info, report);
    ASSERT_EQ(rr.status, imuwb::Status::Ok) << rr.message;
    EXPECT_TRUE(info.closed_cleanly);
    EXPECT_EQ(stored, sent);
    // One record per chunk, or two when garbage came before the line (same time).
    EXPECT_EQ(stored_times.size(), times.size() + dev.counters().garbage_bursts);
    stored_times.erase(std::unique(stored_times.begin(), stored_times.end()), stored_times.end());
    EXPECT_EQ(stored_times, times);
    EXPECT_TRUE(std::is_sorted(stored_times.begin(), stored_times.end()));
    EXPECT_EQ(info.meta["extra"]["simulated"], true);
    EXPECT_EQ(info.meta["extra"]["seed"], 11);
    EXPECT_EQ(info.meta["device"]["model"], "VN-100T");
    EXPECT_EQ(info.meta["config"]["rate_hz"], 40.0);
    EXPECT_DOUBLE_EQ(info.meta["extra"]["noise_model"]["gyro"][0]["N"].get<double>(),
                     dev.noise_model().gyro[0].white);

    const auto loaded = imuwb::session::load_session(file);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto& c = dev.counters();
    EXPECT_EQ(loaded.session.size(), c.async_lines - c.corrupted);
    // Bad lines: the corrupted ones. The garbage bursts (each a record of its own) are no
    // lines: a warning says how many bytes in how many records (docs/session-format.md).
    EXPECT_EQ(loaded.session.report.lines_bad, c.corrupted);
    const std::string said = std::to_string(c.garbage_bytes) + " byte(s) in " +
                             std::to_string(c.garbage_bursts) + " record(s) that are neither";
    const auto& w = loaded.session.report.warnings;
    EXPECT_TRUE(std::any_of(w.begin(), w.end(), [&](const std::string& x) {
        return x.find(said) != std::string::npos;
    })) << said;
    // The received bytes, framed as the live link frames them: the simulator's faults exactly.
    const auto st = imuwb::session::summarize_session_stream(file);
    ASSERT_EQ(st.status, imuwb::Status::Ok) << st.message;
    EXPECT_EQ(st.counters.good_lines, c.async_lines - c.corrupted);
    EXPECT_EQ(st.counters.checksum_failures, c.corrupted);
    EXPECT_EQ(st.counters.skipped_bytes, c.garbage_bytes);
    EXPECT_EQ(st.counters.malformed_lines + st.counters.truncated_lines, 0u);
    EXPECT_NEAR(loaded.session.rate_hz, 40.0, 0.5);
    EXPECT_EQ(loaded.session.device.serial, dev.serial_number());
    ASSERT_NE(loaded.session.find("gyro_x"), nullptr);
}

TEST(SimOffline, ByteIdenticalForTheSameOptions) {
    const fs::path dir = imuwb::test::scratch_dir("sim_offline_det");
    ASSERT_TRUE(write_simulated_session(dir / "a.imuwb", faulty(), 30.0).ok());
    ASSERT_TRUE(write_simulated_session(dir / "b.imuwb", faulty(), 30.0).ok());
    SimOptions other = faulty();
    other.seed = 12;
    ASSERT_TRUE(write_simulated_session(dir / "c.imuwb", other, 30.0).ok());
    const auto a = imuwb::test::read_file(dir / "a.imuwb");
    EXPECT_EQ(a, imuwb::test::read_file(dir / "b.imuwb"));
    EXPECT_NE(a, imuwb::test::read_file(dir / "c.imuwb"));
}

TEST(SimOffline, ErrorsAndCancellationLeaveNothingBehind) {
    const fs::path dir = imuwb::test::scratch_dir("sim_offline_err");
    auto r = write_simulated_session(dir / "no-such-dir" / "x.imuwb", SimOptions{}, 10.0);
    EXPECT_EQ(r.status, imuwb::Status::Error);
    EXPECT_NE(r.message.find("x.imuwb"), std::string::npos) << r.message;
    r = write_simulated_session(dir / "x.imuwb", SimOptions{}, 100.0,
                                [](double f) { return f < 0.5; });
    EXPECT_EQ(r.status, imuwb::Status::Cancelled);
    EXPECT_FALSE(fs::exists(dir / "x.imuwb"));
    EXPECT_FALSE(fs::exists(dir / "x.imuwb.part"));
    SimOptions bad;
    bad.rate_hz = 7;
    r = write_simulated_session(dir / "y.imuwb", bad, 10.0);
    EXPECT_EQ(r.status, imuwb::Status::Error);
    EXPECT_NE(r.message.find("7"), std::string::npos) << r.message;
}

TEST(SimOffline, SampleSessionPathHonoursTheEnvironment) {
    const fs::path dir = imuwb::test::scratch_dir("sim_sample_path");
    const fs::path f = dir / "mine.imuwb";
    ASSERT_TRUE(write_simulated_session(f, SimOptions{}, 2.0).ok());
    ::setenv("IMUWB_SAMPLE_SESSION", f.c_str(), 1);
    EXPECT_EQ(sample_session_path(), f);
    ::unsetenv("IMUWB_SAMPLE_SESSION");
    // The build tree's sample (made by the imuwb_sample_session target) when it exists.
    // CTest's $IMUWB_DATA_DIR is the build tree's share/imu-workbench.
    const fs::path built =
        imuwb::test::binary_dir() / "share/imu-workbench/samples" / kSampleSessionName;
    ASSERT_TRUE(fs::exists(built)) << built;
    EXPECT_EQ(sample_session_path(), built);
    ::unsetenv("IMUWB_DATA_DIR");
    // An installed layout next to an executable.
    const fs::path prefix = dir / "prefix";
    fs::create_directories(prefix / "bin");
    fs::create_directories(prefix / "share/imu-workbench/samples");
    fs::copy_file(f, prefix / "share/imu-workbench/samples" / kSampleSessionName);
    EXPECT_EQ(sample_session_path(prefix / "bin"),
              prefix / "share/imu-workbench/samples" / kSampleSessionName);
    ::setenv("IMUWB_DATA_DIR", (imuwb::test::binary_dir() / "share/imu-workbench").c_str(), 1);
}

// A binary-only unit at power-up (register 75, async ASCII off): 800 Hz packets, stored as
// float32 columns (their wire type), the rate the register's and no "configured for 40 Hz".
TEST(SimOffline, BinaryOutputAtPowerUpIsTheSessionsRate) {
    const fs::path dir = imuwb::test::scratch_dir("sim_offline_binary");
    SimOptions o;
    o.async_type = "OFF";
    o.baud = 921600;                      // 800 packets of 58 bytes a second need more than 460800
    o.binary_outputs[0] = "1,1,01,0521";  // TimeStartup, AngularRate, Accel, MagPres
    const auto r = write_simulated_session(dir / "b.imuwb", o, 5.0);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.counters.binary_packets, 4000u);
    EXPECT_EQ(r.counters.async_lines, 0u);
    const auto loaded = imuwb::session::load_session(dir / "b.imuwb");
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto& s = loaded.session;
    EXPECT_EQ(s.size(), 4000u);
    EXPECT_EQ(s.rate_hz, 800.0);
    for (const auto& w : s.report.warnings)
        EXPECT_EQ(w.find("configured for"), std::string::npos) << w;
    const auto* gx = s.find("gyro_x");
    const auto* p = s.find("pressure");
    ASSERT_TRUE(gx && p);
    EXPECT_TRUE(gx->values.is_f32());
    EXPECT_GT(p->values[0], 9e4);  // Pa, from the packet's kPa

    SimOptions bad = o;
    bad.binary_outputs[0] = "1,1,01";  // a group without its field mask
    EXPECT_THROW(VirtualVn100{bad}, std::invalid_argument);
    bad.binary_outputs[0] = "1,1,01,0521";
    bad.baud = 9600;  // 800 x 58 bytes a second does not fit
    try {
        VirtualVn100 dev(bad);
        ADD_FAILURE() << "9600 baud accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("binary"), std::string::npos) << e.what();
    }
}
