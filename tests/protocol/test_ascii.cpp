// ASCII async messages: numbers, every message type, S/T fields, errors, real lines.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/number.hpp"
#include "test_data.hpp"

namespace p = imuwb::protocol;

namespace {

constexpr double kPi = std::numbers::pi;
// Decimal text -> double is correctly rounded, and the SI conversions are one multiplication:
// a few ulps of the value cover it.
constexpr double kConvTol = 1e-12;
// The reference quotes converted quaternions to 5 decimals.
constexpr double kRefQuatTol = 1e-5;

double rad(double deg) {
    return deg * kPi / 180.0;
}

std::string line_xor(const std::string& body) {
    return p::frame_ascii(body, p::ChecksumMode::Xor8);
}
std::string line_crc(const std::string& body) {
    return p::frame_ascii(body, p::ChecksumMode::Crc16);
}

p::Sample parse_ok(const std::string& line) {
    p::Sample s;
    std::string err;
    EXPECT_TRUE(p::parse_ascii_sample(line, s, &err)) << line << ": " << err;
    return s;
}

std::string parse_err(const std::string& line) {
    p::Sample s;
    std::string err;
    EXPECT_FALSE(p::parse_ascii_sample(line, s, &err)) << line;
    EXPECT_EQ(s.fields, 0u) << "a failed parse must leave the sample reset";
    return err;
}

}  // namespace

// ---- codes ---------------------------------------------------------------------------------

TEST(ProtocolAscii, KindFromCode) {
    EXPECT_EQ(p::kind_from_code("YMR"), p::MessageKind::YMR);
    EXPECT_EQ(p::kind_from_code("DTV"), p::MessageKind::DTV);
    EXPECT_EQ(p::kind_from_code("RRG"), p::MessageKind::Unknown);
    EXPECT_EQ(p::kind_from_code("ymr"), p::MessageKind::Unknown);
    EXPECT_EQ(p::kind_from_code("YMRX"), p::MessageKind::Unknown);
    EXPECT_EQ(p::kind_from_code(""), p::MessageKind::Unknown);
    EXPECT_TRUE(p::is_async_data_code("IMU"));
    EXPECT_FALSE(p::is_async_data_code("ERR"));
    EXPECT_FALSE(p::is_async_data_code("DMR")) << "there is no VNDMR (reference section 1.3)";
    for (const char* c :
         {"YPR", "QTN", "QMR", "MAG", "ACC", "GYR", "MAR", "YMR", "YBA", "YIA", "IMU", "DTV"}) {
        const p::MessageKind k = p::kind_from_code(c);
        EXPECT_NE(k, p::MessageKind::Unknown) << c;
        EXPECT_EQ(p::code_of(k), c);
        EXPECT_STREQ(p::to_string(k), c);
    }
    EXPECT_EQ(p::data_field_count(p::MessageKind::YMR), 12u);
    EXPECT_EQ(p::data_field_count(p::MessageKind::QMR), 13u);
    EXPECT_EQ(p::data_field_count(p::MessageKind::IMU), 11u);
    EXPECT_EQ(p::data_field_count(p::MessageKind::DTV), 7u);
    EXPECT_EQ(p::register_of(p::MessageKind::YMR), 27);
}

// ---- real lines from the reference (section 2.5) -----------------------------------------------

TEST(ProtocolAscii, ReferenceYmrLine) {
    const std::string line =
        "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551*69";
    const p::Sample s = parse_ok(line + "\r\n");
    EXPECT_EQ(s.kind, p::MessageKind::YMR);
    EXPECT_EQ(s.raw, line) << "raw keeps the line without its ending";
    EXPECT_EQ(s.raw.size() + 2, 122u) << "the reference says 122 bytes with CR LF";
    EXPECT_TRUE(s.has(p::field::Ypr | p::field::Quaternion | p::field::Mag | p::field::Accel |
                      p::field::Gyro));
    EXPECT_FALSE(s.has(p::field::Status) || s.has(p::field::Count) ||
                 s.has(p::field::Uncompensated));
    EXPECT_NEAR(s.ypr_rad[0], rad(100.949), kConvTol);
    EXPECT_NEAR(s.ypr_rad[1], rad(-7.330), kConvTol);
    EXPECT_NEAR(s.ypr_rad[2], rad(0.715), kConvTol);
    EXPECT_NEAR(s.mag_T[0], -0.0049e-4, kConvTol);
    EXPECT_NEAR(s.mag_T[1], -0.2449e-4, kConvTol);
    EXPECT_NEAR(s.mag_T[2], 0.5397e-4, kConvTol);
    EXPECT_NEAR(s.mag_gauss()[2], 0.5397, kConvTol);
    EXPECT_NEAR(s.accel[0], -1.258, kConvTol);
    EXPECT_NEAR(s.accel[2], -9.701, kConvTol);
    EXPECT_NEAR(s.gyro[0], -0.000018, kConvTol);
    EXPECT_NEAR(s.gyro[1], 0.001122, kConvTol);
    EXPECT_NEAR(s.gyro[2], -0.000551, kConvTol);
    // The derived quaternion is the 3-2-1 rotation of the angles.
    const Eigen::Quaterniond q = Eigen::AngleAxisd(rad(100.949), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(rad(-7.330), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(rad(0.715), Eigen::Vector3d::UnitX());
    EXPECT_NEAR(std::abs(s.quat.dot(q)), 1.0, kConvTol);

    // The same body with CRC-16 is *C251 (reference section 2.5).
    const std::string body = line.substr(1, line.find('*') - 1);
    p::Sample crc;
    EXPECT_TRUE(p::parse_ascii_sample("$" + body + "*C251", crc));
    EXPECT_EQ(crc.ypr_rad, s.ypr_rad);
}

TEST(ProtocolAscii, ReferenceSecondYmrLineAndLf) {
    const p::Sample s = parse_ok(
        "$VNYMR,-095.878,+008.933,-009.419,+00.1785,+00.1474,+00.5479,+00.252,-03.706,-03.874,"
        "-01.012502,-00.234810,+00.247165*66\n");
    EXPECT_NEAR(s.ypr_rad[0], rad(-95.878), kConvTol);
    EXPECT_NEAR(s.gyro[0], -1.012502, kConvTol);
    EXPECT_NEAR(s.gyro[2], 0.247165, kConvTol);
}

// Each firmware's number widths (reference section 1.2 table).
TEST(ProtocolAscii, YmrEveryFirmwareWidth) {
    // UM001 register-27 widths: sign+3.3, sign+1.4, sign+2.3, sign+1.6.
    p::Sample a = parse_ok(
        line_xor("VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,"
                 "-0.001222,-0.000450,-0.001218"));
    EXPECT_NEAR(a.ypr_rad[0], rad(6.380), kConvTol);
    EXPECT_NEAR(a.mag_T[0], 1.0640e-4, kConvTol);
    EXPECT_NEAR(a.gyro[0], -0.001222, kConvTol);
    // Older unit: 2-decimal angles, 4-decimal gyro (%+07.2f, %+07.4f, %+07.3f, %+08.4f).
    p::Sample b = parse_ok(line_xor(
        "VNYMR,-170.94,+007.34,-001.20,-1.7866,+0.1234,+0.4321,-00.085,+00.120,-09.801,+00.0003,"
        "-00.0012,+00.0001"));
    EXPECT_NEAR(b.ypr_rad[0], rad(-170.94), kConvTol);
    EXPECT_NEAR(b.ypr_rad[1], rad(7.34), kConvTol);
    EXPECT_NEAR(b.mag_T[0], -1.7866e-4, kConvTol);
    EXPECT_NEAR(b.gyro[0], 0.0003, kConvTol);
    // Current async widths (sign+3.3, sign+2.4, sign+2.3, sign+2.6), CRC-16 checksum.
    p::Sample c = parse_ok(line_crc(
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551"));
    EXPECT_NEAR(c.accel[1], -0.100, kConvTol);
}

// Manual example angles vs its quaternion (reference section 7.1 cross-check).
TEST(ProtocolAscii, YprFillsQuaternionLikeReference) {
    const p::Sample s = parse_ok(line_xor("VNYPR,+006.380,+000.023,-001.953"));
    EXPECT_EQ(s.kind, p::MessageKind::YPR);
    ASSERT_TRUE(s.has(p::field::Quaternion));
    EXPECT_NEAR(s.quat.x(), -0.01703, kRefQuatTol);
    EXPECT_NEAR(s.quat.y(), -0.00075, kRefQuatTol);
    EXPECT_NEAR(s.quat.z(), 0.05564, kRefQuatTol);
    EXPECT_NEAR(s.quat.w(), 0.99831, kRefQuatTol);
    EXPECT_FALSE(s.has(p::field::Mag));
}

TEST(ProtocolAscii, QuaternionMessagesVectorFirst) {
    // Manual RRG,9 values: x, y, z, then the scalar.
    const p::Sample q = parse_ok(line_xor("VNQTN,-0.017386,-0.000303,+0.055490,+0.998308"));
    EXPECT_EQ(q.kind, p::MessageKind::QTN);
    EXPECT_EQ(q.quat.w(), 0.998308);
    EXPECT_EQ(q.quat.x(), -0.017386);
    EXPECT_EQ(q.quat.y(), -0.000303);
    EXPECT_EQ(q.quat.z(), 0.055490);
    ASSERT_TRUE(q.has(p::field::Ypr));
    // Independent: yaw of a near-level quaternion is about 2*atan2(z, w).
    constexpr double kSmallTiltTol = 1e-3;  // roll/pitch of ~2 deg couple in at this level
    EXPECT_NEAR(q.ypr_rad[0], 2 * std::atan2(0.055490, 0.998308), kSmallTiltTol);
    EXPECT_NEAR(q.ypr_rad[2], 2 * std::atan2(-0.017386, 0.998308), kSmallTiltTol);

    const p::Sample m = parse_ok(line_crc(
        "VNQMR,-0.017060,-0.000770,+0.056530,+0.998260,+1.0647,-0.2498,+3.0628,+00.013,+00.354,"
        "-09.801,+0.002112,-0.000362,-0.000876"));
    EXPECT_EQ(m.kind, p::MessageKind::QMR);
    EXPECT_EQ(m.quat.w(), 0.998260);
    EXPECT_NEAR(m.mag_T[2], 3.0628e-4, kConvTol);
    EXPECT_NEAR(m.accel[2], -9.801, kConvTol);
    EXPECT_NEAR(m.gyro[0], 0.002112, kConvTol);
    EXPECT_TRUE(m.has(p::field::Ypr | p::field::Quaternion | p::field::Mag | p::field::Accel |
                      p::field::Gyro));
}

TEST(ProtocolAscii, SingleSensorMessages) {
    const p::Sample mag = parse_ok(line_xor("VNMAG,+1.0647,-0.2498,+3.0628"));
    EXPECT_EQ(mag.kind, p::MessageKind::MAG);
    EXPECT_EQ(mag.fields, p::field::Mag);
    EXPECT_NEAR(mag.mag_T[1], -0.2498e-4, kConvTol);
    const p::Sample acc = parse_ok(line_xor("VNACC,+00.013,+00.354,-09.801"));
    EXPECT_EQ(acc.fields, p::field::Accel);
    EXPECT_NEAR(acc.accel[1], 0.354, kConvTol);
    const p::Sample gyr = parse_ok(line_xor("VNGYR,+0.002112,-0.000362,-0.000876"));
    EXPECT_EQ(gyr.fields, p::field::Gyro);
    EXPECT_NEAR(gyr.gyro[2], -0.000876, kConvTol);
    const p::Sample mar = parse_ok(line_xor(
        "VNMAR,+1.0647,-0.2498,+3.0628,+00.013,+00.354,-09.801,+0.002112,-0.000362,-0.000840"));
    EXPECT_EQ(mar.fields, p::field::Mag | p::field::Accel | p::field::Gyro);
    EXPECT_NEAR(mar.gyro[2], -0.000840, kConvTol);
}

TEST(ProtocolAscii, LinearAccelerationMessages) {
    const p::Sample yba = parse_ok(line_xor(
        "VNYBA,+010.000,-005.000,+002.500,+00.120,-00.050,+00.981,+0.010000,-0.020000,+0.030000"));
    EXPECT_EQ(yba.kind, p::MessageKind::YBA);
    EXPECT_TRUE(
        yba.has(p::field::LinearAccelBody | p::field::Ypr | p::field::Quaternion | p::field::Gyro));
    EXPECT_FALSE(yba.has(p::field::LinearAccelNed) || yba.has(p::field::Accel));
    EXPECT_NEAR(yba.lin_accel[2], 0.981, kConvTol);
    EXPECT_NEAR(yba.ypr_rad[1], rad(-5.0), kConvTol);
    EXPECT_NEAR(yba.gyro[1], -0.02, kConvTol);
    const p::Sample yia = parse_ok(line_crc(
        "VNYIA,+010.000,-005.000,+002.500,+00.120,-00.050,+00.981,+0.010000,-0.020000,+0.030000"));
    EXPECT_EQ(yia.kind, p::MessageKind::YIA);
    EXPECT_TRUE(yia.has(p::field::LinearAccelNed));
    EXPECT_FALSE(yia.has(p::field::LinearAccelBody));
    EXPECT_NEAR(yia.lin_accel[0], 0.12, kConvTol);
}

TEST(ProtocolAscii, ImuMessageIsUncompensated) {
    const p::Sample s = parse_ok(line_xor(
        "VNIMU,+0.4561,-0.1234,+2.9876,+00.023,-00.110,-09.812,+0.001000,-0.002000,+0.003000,"
        "+024.5,+101.325"));
    EXPECT_EQ(s.kind, p::MessageKind::IMU);
    EXPECT_TRUE(s.has(p::field::Uncompensated | p::field::Mag | p::field::Accel | p::field::Gyro |
                      p::field::Temperature | p::field::Pressure));
    EXPECT_FALSE(s.has(p::field::Ypr));
    EXPECT_NEAR(s.mag_T[0], 0.4561e-4, kConvTol);
    EXPECT_NEAR(s.accel[2], -9.812, kConvTol);
    EXPECT_NEAR(s.gyro[2], 0.003, kConvTol);
    EXPECT_NEAR(s.temperature_C, 24.5, kConvTol);
    EXPECT_NEAR(s.pressure_Pa, 101325.0, 1e-9);  // kPa x 1000, one rounding of 1e5 magnitude
}

TEST(ProtocolAscii, DtvMessage) {
    const p::Sample s =
        parse_ok(line_xor("VNDTV,+0.025000,+0.0573,-0.1146,+0.0000,+0.0025,-0.0012,-0.2452"));
    EXPECT_EQ(s.kind, p::MessageKind::DTV);
    EXPECT_TRUE(s.has(p::field::DeltaTheta | p::field::DeltaVelocity));
    EXPECT_NEAR(s.dt, 0.025, kConvTol);
    EXPECT_NEAR(s.delta_theta[0], rad(0.0573), kConvTol);
    EXPECT_NEAR(s.delta_theta[1], rad(-0.1146), kConvTol);
    EXPECT_NEAR(s.delta_vel[2], -0.2452, kConvTol);
}

// ---- S and T fields (reference section 1.1) ----------------------------------------------------

TEST(ProtocolAscii, ReferenceStatusAndCountExamples) {
    const p::Sample t = parse_ok("$VNYPR,+010.071,+000.278,-002.026,T1162704*2F");
    EXPECT_TRUE(t.has(p::field::Count));
    EXPECT_FALSE(t.has(p::field::Status));
    EXPECT_EQ(t.count, 1162704u);
    EXPECT_NEAR(t.ypr_rad[2], rad(-2.026), kConvTol);
    const p::Sample s = parse_ok("$VNYPR,+010.071,+000.278,-002.026,S0000*1F");
    EXPECT_TRUE(s.has(p::field::Status));
    EXPECT_FALSE(s.has(p::field::Count));
    EXPECT_EQ(s.status, 0u);
}

TEST(ProtocolAscii, StatusThenCountAndReversed) {
    const p::Sample a = parse_ok(line_xor("VNACC,+00.013,+00.354,-09.801,S1A2F,T42"));
    EXPECT_EQ(a.status, 0x1A2F);
    EXPECT_EQ(a.count, 42u);
    EXPECT_TRUE(a.has(p::field::Status | p::field::Count));
    const p::Sample b =
        parse_ok(line_xor("VNACC,+00.013,+00.354,-09.801,T18446744073709551615,SFFFF"));
    EXPECT_EQ(b.count, 18446744073709551615u);
    EXPECT_EQ(b.status, 0xFFFF);
    const p::Sample c = parse_ok(line_xor(
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551,S0010,T7"));
    EXPECT_EQ(c.status, 0x0010);
    EXPECT_EQ(c.count, 7u);
}

TEST(ProtocolAscii, BadStatusAndCountFields) {
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,-09.801,S00")).find("field 4"),
              std::string::npos);
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,-09.801,S00G0")).find("4 hex"),
              std::string::npos);
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,-09.801,T")).find("count"),
              std::string::npos);
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,-09.801,T-1")).find("field 4"),
              std::string::npos);
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,-09.801,S0000,S0001")).find("second"),
              std::string::npos);
    // Three trailers: only two are S/T slots, the third counts as a data field.
    EXPECT_NE(parse_err(line_xor("VNACC,+00.013,+00.354,S0000,T1,T2")).find("field 3 (accel z)"),
              std::string::npos);
}

// ---- errors --------------------------------------------------------------------------------

TEST(ProtocolAscii, ErrorsNameTheField) {
    const std::string ymr_head = "VNYMR,+100.949,-007.330,+000.715,-00.0049,";
    std::string e = parse_err(line_xor(ymr_head + "xyz,+00.5397,-01.258,-00.100,-09.701,-00.000018,"
                                                  "+00.001122,-00.000551"));
    EXPECT_NE(e.find("field 5 (mag y)"), std::string::npos) << e;
    EXPECT_NE(e.find("'xyz'"), std::string::npos) << e;
    e = parse_err(
        line_xor(ymr_head + ",+00.5397,-01.258,-00.100,-09.701,-00.000018,+00.001122,-00.000551"));
    EXPECT_NE(e.find("field 5"), std::string::npos) << e;
    EXPECT_NE(e.find("empty"), std::string::npos) << e;
    e = parse_err(line_xor(
        ymr_head + "nan,+00.5397,-01.258,-00.100,-09.701,-00.000018,+00.001122,-00.000551"));
    EXPECT_NE(e.find("NaN"), std::string::npos) << e;
    e = parse_err(line_xor("VNYMR,+100.949,-007.330,+000.715"));
    EXPECT_NE(e.find("expected 12 data fields"), std::string::npos) << e;
    EXPECT_NE(e.find("got 3"), std::string::npos) << e;
    e = parse_err(line_xor("VNGYR,+0.002112,-0.000362,-0.000876,+1.0"));
    EXPECT_NE(e.find("expected 3"), std::string::npos) << e;
    e = parse_err(line_xor("VNGYR"));
    EXPECT_NE(e.find("no data fields"), std::string::npos) << e;
    e = parse_err(line_xor("VNGYR,+0.002112,-0.000362,+inf"));
    EXPECT_NE(e.find("field 3 (gyro z)"), std::string::npos) << e;
}

TEST(ProtocolAscii, RejectsBadFramingAndChecksum) {
    // Reference failing vectors are register replies; a corrupted YMR checksum likewise fails.
    std::string e = parse_err(
        "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551*68");
    EXPECT_NE(e.find("bad checksum"), std::string::npos) << e;
    EXPECT_NE(e.find("68"), std::string::npos) << e;
    EXPECT_NE(e.find("69"), std::string::npos) << e;
    e = parse_err("VNYMR,+1,+2,+3*00");
    EXPECT_NE(e.find("malformed"), std::string::npos) << e;
    e = parse_err("$VNRRG,07,40*4C");  // reference: should be *5C
    EXPECT_NE(e.find("bad checksum"), std::string::npos) << e;
    e = parse_err("$VNRRG,06,0*69");  // a valid line, but not async data
    EXPECT_NE(e.find("not an async data message"), std::string::npos) << e;
    e = parse_err(line_xor("VNDMR,+1,+2,+3"));
    EXPECT_NE(e.find("VNDMR"), std::string::npos) << e;
    parse_err("");
    parse_err("$");
}

TEST(ProtocolAscii, NoChecksumAccepted) {
    const p::Sample s = parse_ok("$VNGYR,+0.1,+0.2,+0.3*XX");
    EXPECT_NEAR(s.gyro[2], 0.3, kConvTol);
}

TEST(ProtocolAscii, ReusedSampleIsFullyReset) {
    p::Sample s;
    ASSERT_TRUE(p::parse_ascii_sample(line_xor("VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,"
                                               "+00.5397,-01.258,-00.100,-09.701,-00.000018,"
                                               "+00.001122,-00.000551,S0001,T5"),
                                      s));
    const std::size_t cap = s.raw.capacity();
    const std::string acc = line_xor("VNACC,+00.013,+00.354,-09.801");
    ASSERT_TRUE(p::parse_ascii_sample(acc, s));
    EXPECT_EQ(s.fields, p::field::Accel);
    EXPECT_EQ(s.mag_T, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.status, 0u);
    EXPECT_EQ(s.count, 0u);
    EXPECT_EQ(s.raw, acc);
    EXPECT_GE(s.raw.capacity(), cap) << "raw keeps its buffer";
    EXPECT_FALSE(p::parse_ascii_sample("garbage", s));
    EXPECT_TRUE(s.raw.empty());
    EXPECT_EQ(s.kind, p::MessageKind::Unknown);
}

// Register read replies share the message layouts (reference section 1.3 and 2.5).
TEST(ProtocolAscii, RegisterReplyFields) {
    p::Sample s;
    std::string err;
    ASSERT_TRUE(p::parse_ascii_fields(p::MessageKind::YPR, "+006.271,+000.031,-002.000", s, &err))
        << err;
    EXPECT_NEAR(s.ypr_rad[0], rad(6.271), kConvTol);
    ASSERT_TRUE(p::parse_ascii_fields(p::MessageKind::MAG, "+1.0647,-0.2498,+3.0628", s, &err));
    EXPECT_NEAR(s.mag_T[2], 3.0628e-4, kConvTol);
    ASSERT_TRUE(p::parse_ascii_fields(p::MessageKind::ACC, "+00.013,+00.354,-09.801", s, &err));
    EXPECT_NEAR(s.accel[2], -9.801, kConvTol);
    EXPECT_TRUE(s.raw.empty());
    EXPECT_FALSE(p::parse_ascii_fields(p::MessageKind::Binary, "1,2,3", s, &err));
    EXPECT_FALSE(p::parse_ascii_fields(p::MessageKind::GYR, "1,2", s, &err));
    // The manual's garbled MAR example "-0.0.000840" is not a number.
    EXPECT_FALSE(p::parse_ascii_fields(p::MessageKind::MAR,
                                       "+1.0,+1.0,+1.0,+1.0,+1.0,+1.0,+0.001,-0.0.000840,-0.000466",
                                       s, &err));
    EXPECT_NE(err.find("field 8 (gyro y)"), std::string::npos) << err;
}

// ---- real recordings ----------------------------------------------------------------------

namespace {
struct FileCount {
    std::size_t ok = 0, bad = 0;
};
FileCount parse_file_lines(const std::filesystem::path& path) {
    const std::string data = imuwb::test::read_file(path);
    FileCount n;
    p::Sample s;
    std::size_t pos = 0;
    while (pos < data.size()) {
        std::size_t nl = data.find('\n', pos);
        if (nl == std::string::npos) nl = data.size();
        std::string_view line(data.data() + pos, nl - pos);
        pos = nl + 1;
        while (!line.empty() && (line.back() == '\r'))
            line.remove_suffix(1);
        if (line.empty()) continue;
        if (p::parse_ascii_sample(line, s)) {
            ++n.ok;
            EXPECT_EQ(s.kind, p::MessageKind::YMR);
        } else {
            ++n.bad;
        }
    }
    return n;
}
}  // namespace

TEST(ProtocolAsciiShared, CourseSampleAllLinesParse) {
    IMUWB_REQUIRE_SHARED(path, "vnymr-course-sample/imu_data.txt");
    const FileCount n = parse_file_lines(path);
    EXPECT_EQ(n.ok, 163u) << "README: 163 raw $VNYMR lines";
    EXPECT_EQ(n.bad, 0u);
}

TEST(ProtocolAsciiShared, MovingLogGoodAndTruncatedLines) {
    IMUWB_REQUIRE_SHARED(path, "moving-raw/0513test.bin");
    const FileCount n = parse_file_lines(path);
    // README: 3902 good lines + 1 bad (truncated) line; the file also starts with a partial record.
    EXPECT_EQ(n.ok, 3902u);
    EXPECT_GE(n.bad, 1u);
    EXPECT_LE(n.bad, 2u);
}

// Regression: an empty field text (a default string_view, data() == nullptr) reached memchr with
// a null pointer, which UBSan reports; found by the fuzz replay on register replies with no values.
TEST(ProtocolAscii, RegressionEmptyFieldTextNullPointerToMemchr) {
    p::Sample s;
    std::string err;
    EXPECT_FALSE(p::parse_ascii_fields(p::MessageKind::YMR, std::string_view(), s, &err));
    EXPECT_NE(err.find("expected 12 data fields"), std::string::npos) << err;
    EXPECT_FALSE(p::parse_ascii_fields(p::MessageKind::GYR, std::string_view(), s, &err));
}

// ---- ascii_sample_ok: the verdict without the values -------------------------------------

namespace {

// ascii_sample_ok must say what parse_ascii_sample says, error message included.
void expect_same_verdict(const std::string& line) {
    p::Sample a, b;
    std::string ea = "untouched", eb = "untouched";
    const bool parsed = p::parse_ascii_sample(line, a, &ea);
    const bool ok = p::ascii_sample_ok(line, p::check_line(line), b, &eb);
    EXPECT_EQ(ok, parsed) << line;
    EXPECT_EQ(eb, ea) << line;
}

}  // namespace

TEST(ProtocolAscii, SampleOkGivesTheParsersVerdictAndMessage) {
    const std::string ymr =
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551";
    const std::vector<std::string> bodies = {
        ymr,
        ymr + ",S0000",
        ymr + ",T123",
        ymr + ",S00A0,T42",
        ymr + ",T42,S00A0",
        ymr + ",S0000,S0001",
        ymr + ",T1,T2",
        ymr + ",S0000,T1,T2",
        ymr + ",S00G0",
        ymr + ",S000",
        ymr + ",T",
        ymr + ",T-1",
        ymr + ",T+1",
        ymr + ",X1",
        ymr + ",",
        ymr + ",+1.0",
        "VNYMR,100.949,7.330,0.715,0.0049,0.2449,0.5397,1.258,0.100,9.701,0.000018,0.001122,0.5",
        "VNYMR,+0000000000000000000100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,"
        "-00.100,-09.701,-00.000018,+00.001122,-00.000551",
        "VNYMR,+1.00000000000000000000001,-1e5,+2E-3,-3.5e+02,1e23,1e-30,1e400,-1e-400,.5,+.5,-5.,"
        "0",
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,,+00.5397,-01.258,-00.100,-09.701,-00.000018,"
        "+00.001122,-00.000551",
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,nan,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551",
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,+inf,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551",
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,+-1,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551",
        "VNYMR,+100.949,-007.330,+000.715,-00.0049,1.2.3,+00.5397,-01.258,-00.100,-09.701,"
        "-00.000018,+00.001122,-00.000551",
        "VNYMR,+100.949,-007.330,+000.715",
        "VNYMR",
        "VNYMR,",
        "VNGYR,+0.002112,-0.000362,-0.000876",
        "VNGYR,+0.002112,-0.000362,-0.000876,+1.0",
        "VNQTN,+0.1,-0.2,+0.3,+0.9",
        "VNQMR,+0.1,-0.2,+0.3,+0.9,+1,+2,+3,+4,+5,+6,+7,+8,+9",
        "VNIMU,+1,+2,+3,+4,+5,+6,+7,+8,+9,+25.5,+101.3",
        "VNDTV,+0.005,+1,+2,+3,+4,+5,+6",
        "VNRRG,27,+1,+2,+3,+4,+5,+6,+7,+8,+9,+10,+11,+12",
        "VNERR,03",
        "VNDMR,+1,+2,+3",
    };
    for (const auto& body : bodies) {
        expect_same_verdict(line_xor(body));
        expect_same_verdict(line_crc(body));
        expect_same_verdict("$" + body + "*XX");
        expect_same_verdict(line_xor(body) + "\r\n");
        // A wrong checksum, and a corrupted byte the checksum catches.
        std::string bad = line_xor(body);
        bad[bad.size() - 1] = bad[bad.size() - 1] == '0' ? '1' : '0';
        expect_same_verdict(bad);
        std::string flipped = line_xor(body);
        flipped[flipped.size() / 2] = flipped[flipped.size() / 2] == '1' ? '2' : '1';
        expect_same_verdict(flipped);
    }
    for (const std::string raw : {"", "$", "VNYMR,+1,+2,+3*00", "$VNYMR,+1*", "$VNYMR,+1*GG",
                                  "$VNYMR,+1*123", "$VNRRG,06,0*69", "$VNRRG,07,40*4C"})
        expect_same_verdict(raw);
}

// check_line reads the body sixteen and eight bytes at a time: every byte value at every offset
// (through both block sizes and the tail) is judged as one byte at a time would, and the XOR is
// the bytewise one.
TEST(ProtocolLine, EveryByteAtEveryOffsetOfTheBody) {
    const std::string base = "VNYMR,+041.995,-001.195,+000.797,+00.1648,-00.1202";
    for (int b = 0; b < 256; ++b) {
        for (std::size_t at = 6; at < base.size(); ++at) {
            std::string body = base;
            body[at] = static_cast<char>(b);
            unsigned x = 0;
            for (unsigned char c : body)
                x ^= c;
            char hex[4];
            std::snprintf(hex, sizeof hex, "%02X", x);
            const std::string line = "$" + body + "*" + hex;
            const p::LineCheck c = p::check_line(line);
            const bool printable = b >= 0x20 && b <= 0x7E && b != '$' && b != '*';
            if (printable) {
                EXPECT_EQ(c.status, p::LineStatus::Ok) << "byte " << b << " at " << at;
                EXPECT_EQ(c.computed, x);
            } else {
                EXPECT_EQ(c.status, p::LineStatus::Malformed) << "byte " << b << " at " << at;
            }
        }
    }
}

// A sample reused after a failed parse is exactly a fresh Sample (every member reset).
TEST(ProtocolAscii, FailedParseLeavesAFreshSample) {
    p::Sample s;
    s.kind = p::MessageKind::IMU;
    s.fields = 0xFFFFFFFFu;
    s.ypr_rad = Eigen::Vector3d(1, 2, 3);
    s.quat = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
    s.mag_T = s.accel = s.gyro = s.lin_accel = s.delta_theta = s.delta_vel =
        Eigen::Vector3d(4, 5, 6);
    s.dt = s.temperature_C = s.pressure_Pa = 7;
    s.status = 8;
    s.count = 9;
    s.time_startup_ns = 10;
    s.raw = "old";
    EXPECT_FALSE(p::parse_ascii_sample("garbage", s));
    const p::Sample fresh;
    EXPECT_EQ(s.kind, fresh.kind);
    EXPECT_EQ(s.fields, fresh.fields);
    EXPECT_EQ(s.ypr_rad, fresh.ypr_rad);
    EXPECT_EQ(s.quat.coeffs(), fresh.quat.coeffs());
    EXPECT_EQ(s.mag_T, fresh.mag_T);
    EXPECT_EQ(s.accel, fresh.accel);
    EXPECT_EQ(s.gyro, fresh.gyro);
    EXPECT_EQ(s.lin_accel, fresh.lin_accel);
    EXPECT_EQ(s.delta_theta, fresh.delta_theta);
    EXPECT_EQ(s.delta_vel, fresh.delta_vel);
    EXPECT_EQ(s.dt, fresh.dt);
    EXPECT_EQ(s.temperature_C, fresh.temperature_C);
    EXPECT_EQ(s.pressure_Pa, fresh.pressure_Pa);
    EXPECT_EQ(s.status, fresh.status);
    EXPECT_EQ(s.count, fresh.count);
    EXPECT_EQ(s.time_startup_ns, fresh.time_startup_ns);
    EXPECT_TRUE(s.raw.empty());
}
