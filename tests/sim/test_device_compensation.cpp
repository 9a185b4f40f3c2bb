// The virtual VN-100's registers 23, 25 and 84 (output = C (measured - B)) and its distorted,
// tumbling magnetometer: the register round trip in single precision, every error case, flash and
// factory reset, a compensation that undoes a known hard and soft iron, and a tumble whose gyro
// integrates to the attitude the unit reports.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/protocol/sample.hpp"
#include "sim_test_util.hpp"

namespace p = imuwb::protocol;
using namespace imuwb::sim;
using namespace imuwb::sim::test;

namespace {

constexpr double kGaussPerTesla = 1e4;

p::Compensation read_comp(VirtualVn100& dev, int reg) {
    std::string reply;
    for (const auto& l : lines_of(ask(dev, p::encode_read_register(reg))))
        if (l.starts_with("$VNRRG")) reply = l;  // after any async lines
    p::RegisterReply r;
    p::Compensation c;
    std::string err;
    EXPECT_TRUE(p::parse_register_reply(reply, r, &err)) << reply;
    EXPECT_EQ(r.id, reg);
    EXPECT_TRUE(p::parse_compensation(r.values, c, &err)) << reply << ": " << err;
    return c;
}

// The async lines of `bytes`, decoded.
std::vector<p::Sample> samples_of(const std::string& bytes) {
    std::vector<p::Sample> out;
    for (const auto& l : lines_of(bytes)) {
        p::Sample s;
        if (p::parse_ascii_sample(l, s)) out.push_back(s);
    }
    return out;
}

}  // namespace

TEST(SimCompensation, RegistersStartAsIdentityAndHoldSinglePrecision) {
    VirtualVn100 dev(quiet_options());
    for (int reg : {23, 25, 84})
        EXPECT_TRUE(read_comp(dev, reg).is_identity()) << reg;
    const std::string values =
        "0.935385,-0.039207,0.000051,-0.039207,1.062875,0.000170,0.000051,0.000170,1.007395,"
        "0.120090,-0.069945,0.039594";
    const std::string echo = ask(dev, p::encode_write_register(23, values));
    EXPECT_EQ(echo, p::frame_ascii("VNWRG,23," + values, p::ChecksumMode::Xor8) + "\r\n");
    p::Compensation written;
    ASSERT_TRUE(p::parse_compensation(values, written));
    const p::Compensation back = read_comp(dev, 23);
    EXPECT_TRUE(p::compensation_matches(written, back));
    // More digits than a float holds come back rounded, within the comparison's precision.
    ask(dev, p::encode_write_register(25, "1.23456789,0,0,0,1,0,0,0,1,0.000123456,0,0"));
    const p::Compensation acc = read_comp(dev, 25);
    EXPECT_DOUBLE_EQ(acc.c[0], 1.234568);
    EXPECT_DOUBLE_EQ(acc.b[0], 0.000123);
    EXPECT_TRUE(read_comp(dev, 84).is_identity());  // the others untouched
}

TEST(SimCompensation, EveryErrorCase) {
    VirtualVn100 dev(quiet_options());
    EXPECT_EQ(ask(dev, p::encode_write_register(84, "1,0,0,0,1,0,0,0,1,0,0")),
              "$VNERR,05*74\r\n");  // not enough parameters
    EXPECT_EQ(ask(dev, p::encode_write_register(84, "1,0,0,0,1,0,0,0,1,0,0,0,0")),
              "$VNERR,06*77\r\n");  // too many
    EXPECT_EQ(ask(dev, p::encode_write_register(25, "1,0,0,0,1,0,0,0,1,0,zero,0")),
              "$VNERR,07*76\r\n");  // invalid parameter
    for (int reg : {23, 25, 84})
        EXPECT_TRUE(read_comp(dev, reg).is_identity()) << reg;
}

TEST(SimCompensation, FlashKeepsItAndFactoryResetClearsIt) {
    VirtualVn100 dev(quiet_options());
    ask(dev, p::encode_write_register(84, "1,0,0,0,1,0,0,0,1,0.001,-0.002,0.003"));
    ask(dev, p::encode_write_settings(), 600ms);
    ask(dev, p::encode_write_register(84, "1,0,0,0,1,0,0,0,1,0.5,0.5,0.5"));  // volatile
    ask(dev, p::encode_reset(), 300ms);
    dev.advance(300ms);
    dev.read();
    const p::Compensation saved = read_comp(dev, 84);
    EXPECT_NEAR(saved.b[0], 0.001, 1e-9);
    EXPECT_NEAR(saved.b[2], 0.003, 1e-9);
    ask(dev, p::encode_restore_factory(), 400ms);
    dev.advance(300ms);
    dev.read();
    EXPECT_TRUE(read_comp(dev, 84).is_identity());
}

TEST(SimCompensation, Register23UndoesAKnownHardAndSoftIron) {
    // Tolerance: the magnetometer's white noise per 40 Hz sample is about 1.5 mG; the mean of
    // 400 samples is within 0.5 mG of the truth with a wide margin (bias instability included).
    constexpr double kMeanTolGauss = 1.5e-3;
    SimOptions o = quiet_options("YMR");
    NoiseModel m = default_vn100_model();
    apply_overrides(m,
                    "hard_x_uT=12,hard_y_uT=-7,hard_z_uT=4,soft_xx=1.08,soft_yy=0.95,"
                    "soft_zz=1.02,soft_xy=0.04,soft_yz=-0.03");
    o.model = m;
    VirtualVn100 dev(o);
    dev.advance(std::chrono::seconds(1));
    dev.read();
    const auto mean_mag = [&] {
        dev.advance(std::chrono::seconds(10));
        const auto s = samples_of(dev.read());
        EXPECT_GT(s.size(), 300u);
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const auto& x : s)
            sum += x.mag_T * kGaussPerTesla;
        return Eigen::Vector3d(sum / static_cast<double>(s.size()));
    };
    const Eigen::Matrix3d r_bn =
        p::quat_from_ypr({m.yaw_rad, m.pitch_rad, m.roll_rad}).toRotationMatrix().transpose();
    const Eigen::Vector3d truth = r_bn * m.earth_field_ned_T * kGaussPerTesla;
    const Eigen::Vector3d raw = mean_mag();
    const Eigen::Vector3d expected_raw =
        m.mag_soft_iron * truth + m.mag_hard_iron_T * kGaussPerTesla;
    EXPECT_LT((raw - expected_raw).cwiseAbs().maxCoeff(), kMeanTolGauss) << raw.transpose();
    EXPECT_GT((raw - truth).cwiseAbs().maxCoeff(), 0.05);  // the distortion is real
    // C = S^-1, B = h: the output is the true field again.
    const Eigen::Matrix3d c = m.mag_soft_iron.inverse();
    p::Compensation comp;
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k)
            comp.c[static_cast<std::size_t>(3 * i + k)] = c(i, k);
        comp.b[static_cast<std::size_t>(i)] = m.mag_hard_iron_T[i] * kGaussPerTesla;
    }
    dev.write(p::encode_write_register(23, *p::format_compensation(comp)));
    dev.advance(std::chrono::seconds(1));
    dev.read();
    const Eigen::Vector3d corrected = mean_mag();
    EXPECT_LT((corrected - truth).cwiseAbs().maxCoeff(), kMeanTolGauss) << corrected.transpose();
}

TEST(SimCompensation, ATumblesGyroIntegratesToItsReportedAttitude) {
    // 20 s of a 40 deg/s tumble at 200 Hz, gyro integrated sample by sample (first order in
    // the rotation vector): the attitude after it agrees with the unit's reported attitude to
    // well under a degree (the reported attitude jitters by 0.02 deg; the integration error of
    // rates up to ~1.5 rad/s at 5 ms steps is ~0.1 deg).
    constexpr double kAngleTolDeg = 0.5;
    SimOptions o = quiet_options("YMR");
    o.rate_hz = 200;
    o.baud = 921600;
    NoiseModel m = default_vn100_model();
    apply_overrides(m, "tumble=40");
    o.model = m;
    VirtualVn100 dev(o);
    dev.advance(std::chrono::seconds(20));
    const auto s = samples_of(dev.read());
    ASSERT_GT(s.size(), 3900u);
    Eigen::Quaterniond q = p::quat_from_ypr(s.front().ypr_rad);
    double max_rate = 0;
    for (std::size_t i = 1; i < s.size(); ++i) {
        const Eigen::Vector3d w = 0.5 * (s[i - 1].gyro + s[i].gyro);
        max_rate = std::max(max_rate, w.norm());
        const Eigen::Vector3d dtheta = w / 200.0;
        const double a = dtheta.norm();
        if (a > 0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(a, dtheta / a));
        q.normalize();
    }
    EXPECT_GT(max_rate, 0.6);  // it really turned
    const Eigen::Quaterniond reported = p::quat_from_ypr(s.back().ypr_rad);
    const double err_deg = reported.angularDistance(q) * 180.0 / std::numbers::pi;
    EXPECT_LT(err_deg, kAngleTolDeg);
    // And gravity turned with it: the accelerometer's direction covers both hemispheres of z.
    double zmin = 1, zmax = -1;
    for (const auto& x : s) {
        zmin = std::min(zmin, x.accel.z() / x.accel.norm());
        zmax = std::max(zmax, x.accel.z() / x.accel.norm());
    }
    EXPECT_LT(zmin, -0.5);
    EXPECT_GT(zmax, 0.5);
}
