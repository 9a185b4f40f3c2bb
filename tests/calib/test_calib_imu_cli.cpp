// `imuwb calibrate imu` on a multi-position run the virtual VN-100 recorded, with a known
// accelerometer and gyro scale, misalignment and bias: registers 25 and 84 come back as M^-1 and
// the bias, the static |a| falls to the accelerometer's noise, and imu_tk's own files are written.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "../render/cli_run.hpp"
#include "imuwb/sim/noise_model.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

// 16 poses of 3 s (the first 100 samples of each fitted) at 100 Hz: the accelerometer's white
// noise (0.014 m/s^2 per sample) puts the scale within a few 1e-4 and the bias within a few mg.
constexpr double kAccelMatrixTol = 1e-3;
constexpr double kAccelBiasTol = 0.01;   // m/s^2
constexpr double kGyroMatrixTol = 3e-3;  // from 16 rotations of ~60-120 deg
constexpr double kGyroBiasTol = 2e-4;    // rad/s: the mean of the first 30 s, with bias drift

Eigen::Matrix3d matrix_of(const nlohmann::json& c) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            m(i, k) = c[static_cast<std::size_t>(3 * i + k)].get<double>();
    return m;
}

}  // namespace

TEST(CalibImuCli, AMultiPositionRunGivesRegisters25And84OfTheKnownDistortion) {
    const auto dir = test::scratch_dir("calib_imu_cli");
    const auto rec = dir / "poses.imuwb";
    const std::string spec =
        "poses=16,accel_m_xx=1.01,accel_m_yy=0.995,accel_m_xy=0.003,accel_x.bias=0.05,"
        "accel_z.bias=-0.08,gyro_m_zz=1.02,gyro_m_xz=0.004,gyro_y.bias=0.002";
    auto r = test::imuwb_run({"simulate", "--duration", "120", "--rate", "100", "--type", "IMU",
                              "--noise", spec, "--out", rec.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    sim::NoiseModel truth = sim::default_vn100_model();
    sim::apply_overrides(truth, spec);
    const auto prefix = (dir / "vn100").string();
    const auto html = dir / "imu.html";
    r = test::imuwb_run({"calibrate", "imu", rec.string(), "--latitude", "45", "--json", "--imu-tk",
                         prefix, "--report", html.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GE(j["poses"].size(), 16u);
    EXPECT_NEAR(j["gravity"].get<double>(), 9.806198, 1e-6);  // WGS-84 at 45 deg
    const auto& reg = j["registers"];
    ASSERT_TRUE(reg.contains("25") && reg.contains("84")) << reg.dump();
    const Eigen::Matrix3d ca = matrix_of(reg["25"]["C"]), cg = matrix_of(reg["84"]["C"]);
    EXPECT_LT((ca * truth.accel_matrix - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              kAccelMatrixTol)
        << ca * truth.accel_matrix;
    EXPECT_LT((cg * truth.gyro_matrix - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
              kGyroMatrixTol)
        << cg * truth.gyro_matrix;
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(reg["25"]["B"][i].get<double>(), truth.accel[i].bias, kAccelBiasTol) << i;
        EXPECT_NEAR(reg["84"]["B"][i].get<double>(), truth.gyro[i].bias, kGyroBiasTol) << i;
    }
    // |a| - g after: the accelerometer's own noise per sample, no more (a physical floor).
    const double sigma = truth.accel[0].white * std::sqrt(100.0);
    const auto& q = j["accel"]["quality"];
    EXPECT_LT(q["magnitude_error_rms_after"].get<double>(), 1.3 * sigma);
    EXPECT_GT(q["magnitude_error_rms_before"].get<double>(), 3 * sigma);
    for (const char* f : {"_acc.calib", "_gyro.calib"}) {
        std::ifstream in(prefix + f);
        std::stringstream text;
        text << in.rdbuf();
        EXPECT_GT(text.str().size(), 50u) << f;
    }
    std::ifstream page(html);
    std::stringstream report;
    report << page.rdbuf();
    EXPECT_NE(report.str().find("Accelerometer and gyro by static poses"), std::string::npos);
    EXPECT_NE(report.str().find(j["accel"]["register25"].get<std::string>()), std::string::npos);
    // Without the poses (a still record) it is an error that says what was expected.
    const auto still = dir / "still.imuwb";
    ASSERT_EQ(
        test::imuwb_run({"simulate", "--duration", "60", "--rate", "50", "--out", still.string()})
            .code,
        0);
    r = test::imuwb_run({"calibrate", "imu", still.string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("pose"), std::string::npos) << r.err;
}
