// The virtual VN-100's output: rates, every async type, binary packets, baud switch timing,
// the baud budget, determinism with a seed, and faults as the protocol framer counts them.
#include <gtest/gtest.h>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/binary.hpp"
#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/framer.hpp"
#include "imuwb/protocol/line.hpp"
#include "sim_test_util.hpp"

namespace p = imuwb::protocol;
using namespace imuwb::sim;
using namespace imuwb::sim::test;

TEST(SimOutput, YmrAt40HzWithValidChecksums) {
    VirtualVn100 dev(SimOptions{});
    std::vector<std::string> observed;
    dev.set_line_observer([&](std::string_view l) { observed.emplace_back(l); });
    dev.advance(10s);
    const auto lines = lines_of(dev.read());
    ASSERT_EQ(lines.size(), 400u);  // 40 Hz for 10 s
    EXPECT_EQ(observed, lines);     // the observer sees exactly the bytes sent
    for (const auto& l : lines) {
        p::Sample s;
        std::string err;
        ASSERT_TRUE(p::parse_ascii_sample(l, s, &err)) << err << ": " << l;
        EXPECT_EQ(s.kind, p::MessageKind::YMR);
        EXPECT_EQ(l.size() + 2, 122u) << l;  // the size of a real unit's YMR line
    }
}

TEST(SimOutput, EveryAsyncTypeParses) {
    for (const char* type :
         {"YPR", "QTN", "QMR", "MAG", "ACC", "GYR", "MAR", "YMR", "YBA", "YIA", "IMU", "DTV"}) {
        SimOptions o;
        o.async_type = type;
        VirtualVn100 dev(o);
        EXPECT_EQ(dev.async_type(), type);
        dev.advance(1s);
        const auto lines = lines_of(dev.read());
        ASSERT_EQ(lines.size(), 40u) << type;
        for (const auto& l : lines) {
            p::Sample s;
            std::string err;
            ASSERT_TRUE(p::parse_ascii_sample(l, s, &err)) << type << ": " << err << ": " << l;
            EXPECT_EQ(p::code_of(s.kind), type);
        }
    }
}

TEST(SimOutput, StationaryPhysics) {
    SimOptions o;
    NoiseModel m = default_vn100_model();
    m.roll_rad = 0.1;
    m.pitch_rad = -0.2;
    o.model = m;
    VirtualVn100 dev(o);
    dev.advance(20s);
    Eigen::Vector3d acc = Eigen::Vector3d::Zero(), mag = Eigen::Vector3d::Zero(),
                    ypr = Eigen::Vector3d::Zero();
    const auto lines = lines_of(dev.read());
    for (const auto& l : lines) {
        p::Sample s;
        ASSERT_TRUE(p::parse_ascii_sample(l, s));
        acc += s.accel;
        mag += s.mag_T;
        ypr += s.ypr_rad;
    }
    const double n = static_cast<double>(lines.size());
    acc /= n;
    mag /= n;
    ypr /= n;
    // Specific force of a unit tilted by roll/pitch (NED, z down): -g rotated into the body.
    EXPECT_NEAR(acc.norm(), 9.80665, 0.05);
    EXPECT_NEAR(std::atan2(acc.y(), acc.z()), std::atan2(-std::sin(0.1), -std::cos(0.1)), 0.01);
    EXPECT_NEAR(std::asin(acc.x() / acc.norm()), -0.2, 0.01);  // f_x = g sin(pitch)
    EXPECT_NEAR(ypr[1], -0.2, 1e-3);
    EXPECT_NEAR(ypr[2], 0.1, 1e-3);
    EXPECT_NEAR(mag.norm(), m.earth_field_ned_T.norm(), 1e-7);
}

TEST(SimOutput, BinaryOutputDecodes) {
    SimOptions o;
    o.async_type = "OFF";
    VirtualVn100 dev(o);
    // Common group: TimeStartup, AngularRate, Accel, Imu at 800/16 = 50 Hz.
    ASSERT_EQ(ask(dev, p::encode_write_register(75, "1,16,01,0321"), 5ms),
              p::frame_ascii("VNWRG,75,1,16,01,0321", p::ChecksumMode::Xor8) + "\r\n");
    dev.advance(2s);
    std::size_t packets = 0;
    std::uint64_t last_t = 0;
    p::StreamFramer framer([&](const p::Frame& f) {
        ASSERT_EQ(f.kind, p::FrameKind::Binary);
        ASSERT_TRUE(f.good()) << f.reason;
        p::Sample s;
        std::string err;
        ASSERT_TRUE(p::decode_binary_packet(f.bytes, s, &err)) << err;
        EXPECT_NEAR(s.accel.norm(), 9.80665, 0.1);
        EXPECT_GT(s.time_startup_ns, last_t);
        last_t = s.time_startup_ns;
        ++packets;
    });
    framer.feed(dev.read());
    EXPECT_EQ(packets, 100u);
    // Polling output 1.
    const std::string polled = ask(dev, "$VNBOM,1*XX\r\n", 5ms);
    p::Sample s;
    EXPECT_TRUE(p::decode_binary_packet(
        std::span(reinterpret_cast<const std::uint8_t*>(polled.data()), polled.size()), s));
}

TEST(SimOutput, BaudSwitchTakesEffectAfterTheReply) {
    VirtualVn100 dev(quiet_options());
    dev.write(p::encode_write_register(5, "9600"));
    // The 20-byte reply takes 1.74 ms at 115200 baud; the device is still at 115200 before.
    dev.advance(1ms);
    EXPECT_EQ(dev.baud(), 115200u);
    dev.advance(1ms);
    EXPECT_EQ(dev.baud(), 9600u);
    const auto chunks = dev.read_chunks();
    ASSERT_EQ(chunks.size(), 1u);
    EXPECT_EQ(chunks[0].bytes, p::frame_ascii("VNWRG,05,9600", p::ChecksumMode::Xor8) + "\r\n");
    EXPECT_EQ(chunks[0].baud, 115200u);  // the reply went out at the old rate
    const auto next = ask(dev, p::encode_read_register(5));
    EXPECT_EQ(next, p::frame_ascii("VNRRG,05,9600", p::ChecksumMode::Xor8) + "\r\n");
}

TEST(SimOutput, BaudBudget) {
    // 9600 baud carries at most 7.9 YMR lines a second.
    SimOptions o;
    o.baud = 9600;
    o.rate_hz = 5;
    VirtualVn100 dev(o);
    ask(dev, p::encode_async_output(false));
    EXPECT_EQ(ask(dev, p::encode_write_register(7, "10")),
              p::frame_ascii("VNERR,0C", p::ChecksumMode::Xor8) + "\r\n");
    EXPECT_EQ(dev.async_rate_hz(), 5);
    // GYR lines (about 43 bytes) at 20 Hz fit 9600 baud.
    ask(dev, p::encode_write_register(6, "12"));
    EXPECT_EQ(ask(dev, p::encode_write_register(7, "20")),
              p::frame_ascii("VNWRG,07,20", p::ChecksumMode::Xor8) + "\r\n");
    // Lowering the baud below what the output needs is refused too.
    ask(dev, p::encode_write_register(7, "200"));  // refused at 9600 (200 x 43 bytes)
    EXPECT_EQ(dev.async_rate_hz(), 20);
    // Binary at 800 Hz (24+ bytes) does not fit 9600 baud either.
    EXPECT_EQ(ask(dev, p::encode_write_register(75, "1,1,01,0321")),
              p::frame_ascii("VNERR,0C", p::ChecksumMode::Xor8) + "\r\n");
    // The timing of the bytes respects the rate: 1 s of output never needs more than 960 bytes.
    ask(dev, p::encode_async_output(true));
    dev.read();
    dev.advance(10s);
    const auto chunks = dev.read_chunks();
    std::size_t bytes = 0;
    for (const auto& c : chunks)
        bytes += c.bytes.size();
    EXPECT_LE(static_cast<double>(bytes), 10.0 * 960.0 + 100);
    for (std::size_t i = 1; i < chunks.size(); ++i) {
        const double gap =
            static_cast<double>((chunks[i].time - chunks[i - 1].time).count()) * 1e-9;
        EXPECT_GE(gap + 1e-9, static_cast<double>(chunks[i].bytes.size()) * 10.0 / 9600.0);
    }
}

TEST(SimOutput, DeterministicWithASeed) {
    auto run = [](std::uint64_t seed) {
        SimOptions o;
        o.seed = seed;
        o.faults = parse_faults("corrupt=0.05,garbage=0.05,drop=0.05");
        VirtualVn100 dev(o);
        dev.advance(30s);
        return dev.read();
    };
    const std::string a = run(7), b = run(7), c = run(8);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    EXPECT_GT(a.size(), 100000u);
}

TEST(SimOutput, FaultsAsTheFramerCountsThem) {
    SimOptions o;
    o.faults = parse_faults("corrupt=0.02,garbage=0.03,drop=0.01");
    VirtualVn100 dev(o);
    p::StreamFramer framer;
    for (int i = 0; i < 600; ++i) {  // 10 minutes
        dev.advance(1s);
        framer.feed(dev.read());
    }
    framer.finish();
    const auto& c = dev.counters();
    const auto& f = framer.counters();
    EXPECT_EQ(c.async_lines + c.dropped, 24000u);
    EXPECT_EQ(f.good_lines, c.async_lines - c.corrupted);
    EXPECT_EQ(f.checksum_failures, c.corrupted);
    EXPECT_EQ(f.skipped_bytes, c.garbage_bytes);
    EXPECT_EQ(f.malformed_lines, 0u);
    EXPECT_TRUE(f.balanced());
    // Roughly the asked-for rates (binomial, 5 sigma).
    EXPECT_NEAR(static_cast<double>(c.corrupted), 0.02 * 24000, 5 * std::sqrt(0.02 * 24000));
    EXPECT_NEAR(static_cast<double>(c.garbage_bursts), 0.03 * 24000, 5 * std::sqrt(0.03 * 24000));
    EXPECT_NEAR(static_cast<double>(c.dropped), 0.01 * 24000, 5 * std::sqrt(0.01 * 24000));
}

TEST(SimOutput, StallAndDisconnectWindows) {
    SimOptions o;
    o.faults = parse_faults("stall=2:3,disconnect=10:2");
    VirtualVn100 dev(o);
    std::vector<std::int64_t> times;
    for (int i = 0; i < 150; ++i) {
        dev.advance(100ms);
        for (const auto& ch : dev.read_chunks())
            times.push_back(ch.time.count());
        if (i == 105) {
            EXPECT_FALSE(dev.connected());
        }
    }
    EXPECT_TRUE(dev.connected());
    std::size_t in_stall = 0, in_gap = 0;
    for (auto t : times) {
        if (t > 2'010'000'000 && t < 5'000'000'000) ++in_stall;
        if (t > 10'010'000'000 && t < 12'000'000'000) ++in_gap;
    }
    EXPECT_EQ(in_stall, 0u);
    EXPECT_EQ(in_gap, 0u);
    EXPECT_EQ(dev.counters().disconnects, 1u);
    EXPECT_EQ(dev.counters().stalled_samples, 120u);
    EXPECT_EQ(times.size(), 15u * 40u - 120u - 80u);
}

TEST(SimFaults, ParseAndErrors) {
    const auto f = parse_faults("corrupt=0.01,garbage=0.02,drop=0.001,stall=30:5,disconnect=60:3");
    EXPECT_DOUBLE_EQ(f.corrupt_checksum_prob, 0.01);
    EXPECT_DOUBLE_EQ(f.garbage_prob, 0.02);
    EXPECT_DOUBLE_EQ(f.drop_prob, 0.001);
    EXPECT_DOUBLE_EQ(f.stall_after_s, 30);
    EXPECT_DOUBLE_EQ(f.stall_for_s, 5);
    EXPECT_DOUBLE_EQ(f.disconnect_after_s, 60);
    EXPECT_DOUBLE_EQ(f.reconnect_after_s, 3);
    EXPECT_EQ(parse_faults(to_string(f)).stall_for_s, 5);
    EXPECT_EQ(to_string(parse_faults("none")), "none");
    for (const char* bad : {"corrupt=2", "corrupt", "stall=5", "stall=a:b", "flood=1", "drop=-0.1",
                            "disconnect=1:-1", ","}) {
        try {
            parse_faults(bad);
            ADD_FAILURE() << "accepted " << bad;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("--faults"), std::string::npos) << e.what();
        }
    }
}
