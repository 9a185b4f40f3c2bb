// The virtual VN-100's command/reply table: every $VNERR case, both checksum modes and 'XX',
// register round trips, pause/resume, save/reset/restore factory.
#include <algorithm>

#include <gtest/gtest.h>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/errors.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/registers.hpp"
#include "sim_test_util.hpp"

namespace p = imuwb::protocol;
using namespace imuwb::sim;
using namespace imuwb::sim::test;

namespace {

std::string line_for(std::string_view body, p::ChecksumMode m = p::ChecksumMode::Xor8) {
    return p::frame_ascii(body, m) + "\r\n";
}

}  // namespace

// Replies whose bytes the reference lists as verified device lines (section 2.5).
TEST(SimCommands, RepliesMatchReferenceDeviceLines) {
    VirtualVn100 dev(quiet_options());
    EXPECT_EQ(ask(dev, "$VNRRG,05*76\r\n"), "$VNRRG,05,115200*5D\r\n");
    EXPECT_EQ(ask(dev, "$VNRRG,30*70\r\n"), "$VNRRG,30,0,0,0,0,1,0,1*6C\r\n");
    EXPECT_EQ(ask(dev, "$VNWRG,06,0*6C\r\n"), "$VNWRG,06,0*6C\r\n");
    EXPECT_EQ(ask(dev, "$VNRRG,06*75\r\n"), "$VNRRG,06,0*69\r\n");
    EXPECT_EQ(ask(dev, "$VNRRG,07,40*4C\r\n"), "$VNERR,03*72\r\n");  // reference BAD vector
    EXPECT_EQ(ask(dev, "$VNWNV*57\r\n", 600ms), "$VNWNV*57\r\n");
    EXPECT_EQ(ask(dev, "$VNRST*4D\r\n", 300ms), "$VNRST*4D\r\n");
    // After a restore factory the device streams YMR again: the echo comes first.
    EXPECT_EQ(ask(dev, "$VNRFS*5F\r\n", 300ms).substr(0, 11), "$VNRFS*5F\r\n");
}

TEST(SimCommands, IdentityRegisters) {
    VirtualVn100 dev(quiet_options());
    EXPECT_EQ(ask(dev, p::encode_read_register(1)), line_for("VNRRG,01,VN-100T"));
    EXPECT_EQ(ask(dev, p::encode_read_register(2)), line_for("VNRRG,02,4"));
    EXPECT_EQ(ask(dev, p::encode_read_register(4)), line_for("VNRRG,04,2.1.0.0"));
    const std::string serial = ask(dev, p::encode_read_register(3));
    p::RegisterReply r;
    ASSERT_TRUE(p::parse_register_reply(serial, r)) << serial;
    EXPECT_EQ(r.id, 3);
    EXPECT_EQ(r.values.size(), 24u);
    EXPECT_EQ(std::string(r.values), dev.serial_number());
    // The unpadded id of the manual's example is answered with the id as sent.
    EXPECT_EQ(ask(dev, "$VNRRG,5*46\r\n"), line_for("VNRRG,5,115200"));
    // Another seed, another serial number.
    SimOptions o = quiet_options();
    o.seed = 2;
    EXPECT_NE(VirtualVn100(o).serial_number(), dev.serial_number());
}

TEST(SimCommands, ChecksumModesAndUncheckedCommands) {
    VirtualVn100 dev(quiet_options());
    const std::string expect = line_for("VNRRG,01,VN-100T");
    EXPECT_EQ(ask(dev, "$VNRRG,01*72\r\n"), expect);    // XOR-8
    EXPECT_EQ(ask(dev, "$VNRRG,01*E15F\r\n"), expect);  // CRC-16
    EXPECT_EQ(ask(dev, "$VNRRG,01*XX\r\n"), expect);    // unchecked
    EXPECT_EQ(ask(dev, "$VNRRG,01*XXXX\r\n"), expect);
    EXPECT_EQ(ask(dev, "$VNRRG,01*73\r\n"), "$VNERR,03*72\r\n");
    EXPECT_EQ(ask(dev, "$VNRRG,01*E15E\r\n"), "$VNERR,03*72\r\n");
    EXPECT_EQ(ask(dev, "$VNRRG,01*xx\r\n"), "$VNERR,03*72\r\n");  // the manual: uppercase X
    EXPECT_EQ(ask(dev, "$VNRRG,01*7\r\n"), "$VNERR,03*72\r\n");
    // Split anywhere, LF only, noise before the '$'.
    dev.write("\x01garbage$VNR");
    dev.write("RG,0");
    dev.advance(10ms);
    EXPECT_EQ(dev.read(), "");
    EXPECT_EQ(ask(dev, "1*72\n"), expect);
}

TEST(SimCommands, Crc16OutputAfterRegister30Write) {
    VirtualVn100 dev(quiet_options());  // SerialChecksum 2 = CRC-16 (VNPL, UM004)
    EXPECT_EQ(ask(dev, p::encode_write_register(30, "0,0,0,0,2,0,1")),
              line_for("VNWRG,30,0,0,0,0,2,0,1"));  // the reply still in the old mode
    EXPECT_EQ(dev.output_checksum(), p::ChecksumMode::Crc16);
    const std::string r = ask(dev, p::encode_read_register(30));
    EXPECT_EQ(r, line_for("VNRRG,30,0,0,0,0,2,0,1", p::ChecksumMode::Crc16));
    EXPECT_EQ(r.substr(r.find('*')).size(), 7u);  // "*hhhh\r\n"
    EXPECT_EQ(ask(dev, p::encode_write_register(30, "0,0,0,0,1,0,1")),
              line_for("VNWRG,30,0,0,0,0,1,0,1", p::ChecksumMode::Crc16));
    EXPECT_EQ(dev.output_checksum(), p::ChecksumMode::Xor8);
}

// The CRC-16 value of SerialChecksum is unverified on real firmware (2 per VNPL/UM004, 3 per
// VNSDK): the simulator plays either, and takes the other value as 8-bit.
TEST(SimCommands, Crc16ValueIsTheFirmwaresChoice) {
    SimOptions o = quiet_options();
    o.crc16_serial_checksum = 3;
    VirtualVn100 dev(o);
    ask(dev, p::encode_write_register(30, "0,0,0,0,2,0,1"));
    EXPECT_EQ(dev.output_checksum(), p::ChecksumMode::Xor8);
    const std::string r = ask(dev, p::encode_read_register(30));
    EXPECT_EQ(r, line_for("VNRRG,30,0,0,0,0,2,0,1"));  // what was written, in 8-bit mode
    ask(dev, p::encode_write_register(30, "0,0,0,0,3,0,1"));
    EXPECT_EQ(dev.output_checksum(), p::ChecksumMode::Crc16);
    ask(dev, p::encode_write_register(30, "0,0,0,0,0,0,1", p::ChecksumMode::Crc16));
    EXPECT_EQ(dev.output_checksum(), p::ChecksumMode::None);
}

// Every $VNERR the simulator produces, with the command that provokes it.
TEST(SimCommands, EveryErrorCase) {
    VirtualVn100 dev(quiet_options());
    struct Case {
        std::string command;
        std::string code;
    };
    const std::string long_line = "$VNWRG,00," + std::string(300, 'A') + "*XX\r\n";
    const std::vector<Case> cases = {
        {long_line, "02"},                          // input buffer overflow
        {"$VNRRG,01*00\r\n", "03"},                 // bad checksum
        {line_for("VNXYZ"), "04"},                  // unknown command
        {line_for("VNTAR"), "04"},                  // tare: not on this firmware
        {line_for("XXRRG,01"), "04"},               // not a VN command
        {line_for("VNRRG"), "05"},                  // no register id
        {line_for("VNWRG,07"), "05"},               // no value
        {line_for("VNWRG,30,0,0,1"), "05"},         // register 30 has 7 fields
        {line_for("VNWRG,75,1,16,15,0001"), "05"},  // a mask per group
        {line_for("VNASY"), "05"},
        {line_for("VNBOM"), "05"},
        {line_for("VNRRG,01,1"), "06"},  // port only for 5-7
        {line_for("VNRRG,05,1,2"), "06"},
        {line_for("VNWRG,07,40,1,2"), "06"},
        {line_for("VNWRG,30,0,0,0,0,1,0,1,9"), "06"},
        {line_for("VNWNV,1"), "06"},
        {line_for("VNASY,1,1"), "06"},
        {line_for("VNWRG,07,33"), "07"},             // not an ADOF value
        {line_for("VNWRG,05,12345"), "07"},          // not a baud rate
        {line_for("VNWRG,06,99"), "07"},             // not an ADOR code
        {line_for("VNWRG,06,20"), "07"},             // GNSS: not a VN-100 output
        {line_for("VNWRG,30,0,0,0,0,7,0,1"), "07"},  // no such checksum mode
        {line_for("VNWRG,75,9,1,01,0001"), "07"},    // async mode 9
        {line_for("VNASY,2"), "07"},
        {line_for("VNBOM,4"), "07"},
        {line_for("VNBOM,1"), "07"},   // output 1 not configured
        {line_for("VNRRG,99"), "08"},  // no such register
        {line_for("VNRRG,XY"), "08"},
        {line_for("VNWRG,99,1"), "08"},
        {line_for("VNWRG,01,VN-200"), "09"},  // model: read-only
        {line_for("VNWRG,27,1,2,3"), "09"},   // a measurement: read-only
        {line_for("VNWRG,07,200"), "0C"},     // 122-byte YMR at 200 Hz needs > 115200 baud...
    };
    // ... once YMR is the async type: set it first (40 Hz fits).
    ASSERT_EQ(ask(dev, line_for("VNWRG,06,14")), line_for("VNWRG,06,14"));
    ASSERT_EQ(ask(dev, line_for("VNASY,0")), line_for("VNASY,0"));
    for (const auto& c : cases) {
        const std::string reply = ask(dev, c.command);
        EXPECT_EQ(reply, line_for("VNERR," + c.code)) << "command " << c.command;
        p::DeviceErrorReply e;
        EXPECT_TRUE(p::parse_error_reply(reply, e)) << reply;
    }
    EXPECT_EQ(dev.counters().errors, cases.size());
    // Nothing was changed by a rejected write.
    EXPECT_EQ(dev.async_rate_hz(), 40);
    EXPECT_EQ(dev.baud(), 115200u);
    EXPECT_EQ(dev.model(), "VN-100T");
}

TEST(SimCommands, ErrorModeIgnoreAndAdorOff) {
    VirtualVn100 dev(quiet_options("YMR"));
    ASSERT_EQ(ask(dev, line_for("VNASY,0")), line_for("VNASY,0"));
    ask(dev, line_for("VNWRG,30,0,0,0,0,1,0,0"));
    EXPECT_EQ(ask(dev, line_for("VNXYZ")), "");  // errors ignored
    ask(dev, line_for("VNWRG,30,0,0,0,0,1,0,2"));
    EXPECT_EQ(dev.async_type(), "YMR");
    EXPECT_EQ(ask(dev, line_for("VNXYZ")), line_for("VNERR,04"));
    EXPECT_EQ(dev.async_type(), "OFF");  // error mode 2 also turns ADOR off
}

TEST(SimCommands, RegisterRoundTrips) {
    VirtualVn100 dev(quiet_options());
    ask(dev, p::encode_async_output(false));  // only replies come back
    struct Rt {
        int id;
        std::string value;
    };
    const std::vector<Rt> rts = {
        {0, "bench-unit-7"},
        {6, "19"},
        {7, "25"},
        {6, "14"},
        {7, "10"},
        {30, "1,1,0,0,1,0,1"},
        {75, "1,16,15,0001,000C,0014"},
        {76, "0,0,01,0321"},
        {77, "3,400,01,0321"},
    };
    for (const auto& rt : rts) {
        const std::string id = p::format_register_id(rt.id);
        EXPECT_EQ(ask(dev, p::encode_write_register(rt.id, rt.value)),
                  line_for("VNWRG," + id + "," + rt.value))
            << "register " << rt.id;
        EXPECT_EQ(ask(dev, p::encode_read_register(rt.id)),
                  line_for("VNRRG," + id + "," + rt.value))
            << "register " << rt.id;
    }
    EXPECT_EQ(dev.user_tag(), "bench-unit-7");
    EXPECT_EQ(dev.async_rate_hz(), 10);
    EXPECT_EQ(dev.async_type(), "YMR");
    EXPECT_EQ(dev.binary_output(3).rate_divisor, 400);
    // With a port, the reply includes it.
    EXPECT_EQ(ask(dev, line_for("VNWRG,07,20,1")), line_for("VNWRG,07,20,1"));
    EXPECT_EQ(ask(dev, line_for("VNRRG,07,1")), line_for("VNRRG,07,20,1"));
}

TEST(SimCommands, MeasurementRegistersParse) {
    VirtualVn100 dev(quiet_options());
    for (auto kind :
         {p::MessageKind::YPR, p::MessageKind::QTN, p::MessageKind::QMR, p::MessageKind::MAG,
          p::MessageKind::ACC, p::MessageKind::GYR, p::MessageKind::MAR, p::MessageKind::YMR,
          p::MessageKind::YBA, p::MessageKind::YIA, p::MessageKind::IMU, p::MessageKind::DTV}) {
        const int id = p::register_of(kind);
        const std::string reply = ask(dev, p::encode_read_register(id));
        p::RegisterReply r;
        ASSERT_TRUE(p::parse_register_reply(reply, r)) << reply;
        p::Sample s;
        std::string err;
        EXPECT_TRUE(p::parse_ascii_fields(kind, r.values, s, &err))
            << p::to_string(kind) << ": " << err << " in " << reply;
        if (kind == p::MessageKind::YMR) {
            EXPECT_NEAR(s.accel.norm(), 9.80665, 0.1);  // gravity, at rest
            EXPECT_NEAR(s.mag_T.norm(), dev.noise_model().earth_field_ned_T.norm(), 2e-6);
        }
    }
}

TEST(SimCommands, PauseResumeStopsAndRestartsAllOutput) {
    VirtualVn100 dev(quiet_options("YMR"));
    ASSERT_EQ(ask(dev, p::encode_write_register(75, "1,16,01,0029"), 5ms),  // 50 Hz binary too
              line_for("VNWRG,75,1,16,01,0029"));
    dev.advance(1s);
    EXPECT_FALSE(dev.read().empty());
    EXPECT_EQ(ask(dev, p::encode_async_output(false)), line_for("VNASY,0"));
    EXPECT_TRUE(dev.async_paused());
    dev.advance(2s);
    EXPECT_EQ(dev.read(), "");  // neither ASCII nor binary
    EXPECT_EQ(ask(dev, p::encode_async_output(true), 1ms), line_for("VNASY,1"));
    dev.advance(1s);
    const auto c0 = dev.counters();
    EXPECT_FALSE(dev.read().empty());
    EXPECT_GE(c0.async_lines, 79u);
    EXPECT_GE(c0.binary_packets, 99u);
}

TEST(SimCommands, SaveResetAndRestoreFactory) {
    VirtualVn100 dev(quiet_options());
    ask(dev, p::encode_write_register(7, "10"));
    ask(dev, p::encode_write_register(0, "saved-tag"));
    // Write settings: the echo comes after the flash write (about 500 ms); a command sent
    // meanwhile is answered afterwards.
    dev.write(p::encode_write_settings());
    dev.write(p::encode_read_register(7));
    dev.advance(400ms);
    EXPECT_EQ(dev.read(), "");
    dev.advance(200ms);
    EXPECT_EQ(dev.read(), line_for("VNWNV") + line_for("VNRRG,07,10"));
    ask(dev, p::encode_write_register(7, "50"));
    // Reset: back to the saved settings (volatile change lost), silent while booting.
    EXPECT_EQ(ask(dev, p::encode_reset(), 5ms), line_for("VNRST"));
    EXPECT_EQ(ask(dev, p::encode_read_register(7), 50ms), "");  // lost while booting
    dev.advance(300ms);
    EXPECT_EQ(ask(dev, p::encode_read_register(7)), line_for("VNRRG,07,10"));
    EXPECT_EQ(dev.user_tag(), "saved-tag");
    // Restore factory: YMR at 40 Hz, 115200, empty tag, and it resets.
    ask(dev, p::encode_write_register(5, "230400"));
    dev.read();
    EXPECT_EQ(dev.baud(), 230400u);
    EXPECT_EQ(ask(dev, p::encode_restore_factory(), 400ms).substr(0, 11), line_for("VNRFS"));
    EXPECT_EQ(dev.baud(), 115200u);
    EXPECT_EQ(dev.async_type(), "YMR");
    EXPECT_EQ(dev.async_rate_hz(), 40);
    EXPECT_EQ(dev.user_tag(), "");
    EXPECT_EQ(dev.counters().resets, 2u);
}

TEST(SimCommands, CommandLogKeepsEveryLineInOrder) {
    VirtualVn100 dev(quiet_options());
    ask(dev, p::encode_async_output(false));
    ask(dev, "$VNRRG,01*00\r\n");
    ask(dev, p::encode_write_register(7, "20"));
    const auto& log = dev.command_log();
    ASSERT_EQ(log.size(), 3u);
    EXPECT_EQ(log[0], "$VNASY,0*4F");
    EXPECT_EQ(log[1], "$VNRRG,01*00");
    EXPECT_EQ(log[2], "$VNWRG,07,20*5F");
}

TEST(SimCommands, BadOptionsAreRejectedClearly) {
    SimOptions o;
    o.rate_hz = 33;
    EXPECT_THROW(VirtualVn100{o}, std::invalid_argument);
    o = {};
    o.baud = 1234;
    EXPECT_THROW(VirtualVn100{o}, std::invalid_argument);
    o = {};
    o.async_type = "GPS";
    EXPECT_THROW(VirtualVn100{o}, std::invalid_argument);
    o = {};
    o.rate_hz = 100;  // 122-byte YMR at 100 Hz needs more than 115200 baud
    try {
        VirtualVn100 d(o);
        FAIL() << "accepted YMR at 100 Hz on 115200 baud";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("115200"), std::string::npos) << e.what();
    }
    o.baud = 230400;
    EXPECT_NO_THROW(VirtualVn100{o});
    o = {};
    o.profile = "no-such-imu";
    EXPECT_THROW(VirtualVn100{o}, std::invalid_argument);
}

// `imuwb simulate` without --baud: the slowest standard rate from the factory 115200 up that the
// unit itself accepts for the output (the one below it is refused), 0 when none carries it.
TEST(SimCommands, SlowestFittingBaudIsTheFirstTheUnitAccepts) {
    for (const double rate : {1.0, 40.0, 100.0, 200.0}) {
        SCOPED_TRACE(rate);
        SimOptions o;
        o.rate_hz = rate;
        const std::uint32_t b = slowest_fitting_baud(o);
        ASSERT_NE(b, 0u);
        ASSERT_GE(b, 115200u);
        o.baud = b;
        EXPECT_NO_THROW(VirtualVn100{o});
        const auto it = std::find(p::kBaudRates.begin(), p::kBaudRates.end(), b);
        ASSERT_NE(it, p::kBaudRates.end());
        if (b > 115200u) {
            o.baud = *(it - 1);
            EXPECT_THROW(VirtualVn100{o}, std::invalid_argument);
        }
    }
    SimOptions fast;
    fast.rate_hz = 200;
    EXPECT_GT(slowest_fitting_baud(fast), 115200u);  // the README's `--rate 200` example
    EXPECT_EQ(slowest_fitting_baud(fast, 9600), slowest_fitting_baud(fast));
    SimOptions slow;
    slow.rate_hz = 1;
    EXPECT_LT(slowest_fitting_baud(slow, 9600), 115200u);
}
