// The whole magnetometer loop against a virtual VN-100 with a known hard and soft iron on a real
// pseudo-terminal, driven through `imuwb` as a user would: record a tumble, fit, apply (read
// first, write, read back), record again (the field's spread falls to the sensor's noise), refuse
// to write over a compensation without being told how, and roll back to what the unit held.
#include <fstream>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "../render/cli_run.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "imuwb/sim/pty_device.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

constexpr double kGaussPerTesla = 1e4;
// The fit's hard iron against the truth: the noise of 1500 samples puts it within 0.1 mG;
// 2 mG is what a user reads off to 3 digits.
constexpr double kHardIronTolGauss = 2e-3;
// C S = k I (up to the fit's noise) when the soft iron S is symmetric.
constexpr double kSoftIronTol = 0.01;
// After the calibration, the spread of |m| is the sensor's own noise: within 1.5x of the white
// noise per sample (bias instability and the fit's residual add a little).
constexpr double kNoiseFloorFactor = 1.5;

nlohmann::json read_json(const std::filesystem::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f);
}

test::CliRun record(const std::string& port, const std::filesystem::path& out) {
    return test::imuwb_run(
        {"record", "--port", port, "--duration", "15", "--out", out.string(), "--quiet"});
}

}  // namespace

TEST(CalibrationLoop, ADistortedUnitIsFittedAppliedCheckedAndRolledBack) {
    const auto dir = test::scratch_dir("calib_loop");
    sim::SimOptions o;
    o.rate_hz = 100;
    o.baud = 921600;
    sim::NoiseModel m = sim::default_vn100_model();
    sim::apply_overrides(m,
                         "tumble=120,hard_x_uT=12,hard_y_uT=-7,hard_z_uT=4,soft_xx=1.08,"
                         "soft_yy=0.95,soft_zz=1.02,soft_xy=0.04,soft_yz=-0.03");
    o.model = m;
    sim::PtyDevice dev(o, dir / "vn100");
    dev.start();
    const std::string port = dev.path();

    // 1. A tumble through the distortion, and its fit.
    auto r = record(port, dir / "raw.imuwb");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto cal = dir / "cal.json";
    r = test::imuwb_run({"calibrate", "mag", (dir / "raw.imuwb").string(), "--out", cal.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto fit = read_json(cal);
    ASSERT_TRUE(fit["quality"]["coverage_ok"].get<bool>()) << fit.dump(2);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(fit["offset_gauss"][i].get<double>(), m.mag_hard_iron_T[i] * kGaussPerTesla,
                    kHardIronTolGauss)
            << i;
    Eigen::Matrix3d c;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            c(i, k) = fit["matrix"][i][k].get<double>();
    const Eigen::Matrix3d cs = c * m.mag_soft_iron;
    EXPECT_LT((cs - (cs.trace() / 3) * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              kSoftIronTol)
        << cs;
    const double raw_std = fit["quality"]["raw_magnitude_std_gauss"].get<double>();

    // 2. Applied: what the unit holds is what the file says, and the file keeps what it held.
    r = test::imuwb_run({"calibrate", "apply", cal.string(), "--port", port});
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("read:"), std::string::npos) << r.out;
    const auto applied = read_json(cal);
    const auto held = dev.with_device([](sim::VirtualVn100& d) { return d.compensation(23); });
    protocol::Compensation want;
    for (std::size_t i = 0; i < 9; ++i)
        want.c[i] = applied["registers"]["23"]["C"][i].get<double>();
    for (std::size_t i = 0; i < 3; ++i)
        want.b[i] = applied["registers"]["23"]["B"][i].get<double>();
    EXPECT_TRUE(protocol::compensation_matches(want, held));
    EXPECT_EQ(applied["applied"]["before"]["23"]["C"][0].get<double>(), 1.0);
    EXPECT_EQ(applied["applied"]["saved"].get<bool>(), false);

    // 3. Recorded again through the compensation: the field is a sphere to the noise floor.
    r = record(port, dir / "after.imuwb");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto again = dir / "again.json";
    r = test::imuwb_run(
        {"calibrate", "mag", (dir / "after.imuwb").string(), "--out", again.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto after = read_json(again);
    const double sigma = m.mag[0].white * std::sqrt(o.rate_hz) * kGaussPerTesla;
    const double after_std = after["quality"]["raw_magnitude_std_gauss"].get<double>();
    EXPECT_LT(after_std, kNoiseFloorFactor * sigma) << "noise per sample " << sigma;
    EXPECT_GT(raw_std, 20 * after_std);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(after["offset_gauss"][i].get<double>(), 0.0, kHardIronTolGauss);

    // 4. The unit now holds a compensation: a second apply must be told how to combine.
    r = test::imuwb_run({"calibrate", "apply", again.string(), "--port", port});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--on-top"), std::string::npos) << r.err;
    EXPECT_TRUE(protocol::compensation_matches(
        want, dev.with_device([](sim::VirtualVn100& d) { return d.compensation(23); })));

    // 5. Rolled back to what the unit held before the first apply.
    r = test::imuwb_run({"calibrate", "apply", cal.string(), "--port", port, "--rollback"});
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_TRUE(
        dev.with_device([](sim::VirtualVn100& d) { return d.compensation(23); }).is_identity());
    EXPECT_TRUE(read_json(cal)["applied"].contains("rolled_back"));
    dev.stop();
}

TEST(CalibrationLoop, ApplyRefusesBadFilesBeforeTouchingAPort) {
    const auto dir = test::scratch_dir("calib_loop_bad");
    const auto f = dir / "bad.json";
    std::ofstream(f) << R"({"registers": {"23": {"C": [1, 0, 0], "B": [0, 0, 0]}}})";
    auto r = test::imuwb_run({"calibrate", "apply", f.string(), "--port", "/dev/null-none"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("/registers/23/C: expected an array of 9 numbers"), std::string::npos)
        << r.err;
    std::ofstream(f, std::ios::trunc) << R"({"registers": {"26": {"C": [], "B": []}}})";
    r = test::imuwb_run({"calibrate", "apply", f.string(), "--port", "/dev/null-none"});
    EXPECT_NE(r.err.find("not a compensation register"), std::string::npos) << r.err;
    std::ofstream(f, std::ios::trunc) << R"({"method": "x"})";
    r = test::imuwb_run({"calibrate", "apply", f.string(), "--port", "x", "--rollback"});
    EXPECT_NE(r.err.find("nothing to roll back"), std::string::npos) << r.err;
    std::ofstream(f, std::ios::trunc) << "{not json";
    r = test::imuwb_run({"calibrate", "apply", f.string(), "--port", "x"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("not JSON"), std::string::npos) << r.err;
}
