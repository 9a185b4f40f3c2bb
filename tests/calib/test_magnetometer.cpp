// Magnetometer hard and soft iron (calib/magnetometer.hpp) against a published known answer
// (jremington/ICM_20948-AHRS: mag3_raw.csv -> mag3_out.txt, tests/data/calibration), seeded
// synthetic ellipsoids and ellipses of known distortion, and the shared EECE5554 circle and
// square drives (sensor-calibration.md section 6).
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "imuwb/calib/magnetometer.hpp"
#include "imuwb/io/open.hpp"
#include "test_data.hpp"

using imuwb::calib::fit_magnetometer;
using imuwb::calib::MagFitOptions;

namespace {

std::vector<Eigen::Vector3d> read_xyz(const std::filesystem::path& p) {
    std::ifstream in(p);
    EXPECT_TRUE(in) << p;
    std::vector<Eigen::Vector3d> out;
    std::string line;
    while (std::getline(in, line)) {
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream ss(line);
        double x = 0, y = 0, z = 0;
        if (ss >> x >> y >> z) out.emplace_back(x, y, z);
    }
    return out;
}

// Points on a sphere of radius r (uniform directions), distorted: m = A^-1 h + b, plus noise.
std::vector<Eigen::Vector3d> distorted_sphere(const Eigen::Matrix3d& soft, const Eigen::Vector3d& b,
                                              double r, double noise, std::size_t n,
                                              std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<Eigen::Vector3d> out;
    const Eigen::Matrix3d inv = soft.inverse();
    for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector3d h(g(rng), g(rng), g(rng));
        h = r * h.normalized();
        out.push_back(inv * h + b + noise * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    return out;
}

}  // namespace

TEST(MagCalibration, ReproducesThePublishedLiGriffithsOutputOfMag3Raw) {
    // Printed in mag3_out.txt (F = 1000): to its printed digits.
    const auto pts = read_xyz(imuwb::test::source_dir() / "tests/data/calibration/mag3_raw.csv");
    ASSERT_EQ(pts.size(), 541u);
    MagFitOptions o;
    o.field_gauss = 1000.0;  // the script's normalisation, here in counts
    const auto c = fit_magnetometer(pts, o);
    ASSERT_EQ(c.status, imuwb::Status::Ok) << c.message;
    EXPECT_NEAR(c.offset.x(), 9955.151669, 5e-4);
    EXPECT_NEAR(c.offset.y(), -7948.26463057, 5e-4);
    EXPECT_NEAR(c.offset.z(), 8511.80447932, 5e-4);
    const double A[3][3] = {{0.25060005, 0.02941951, -0.02954944},
                            {0.02941951, 0.31691521, 0.00788726},
                            {-0.02954944, 0.00788726, 0.30592214}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(c.matrix(i, j), A[i][j], 5e-8) << i << "," << j;
    const Eigen::Vector3d first = c.apply(pts.front());
    EXPECT_NEAR(first.x(), 60.64654651, 1e-5);
    EXPECT_NEAR(first.y(), -372.98462916, 1e-5);
    EXPECT_NEAR(first.z(), -870.16095076, 1e-5);
    // The reference sheet's own computed spread of the corrected magnitude: 999.88 +- 15.52.
    EXPECT_NEAR(c.corrected_mean, 999.88, 0.01);
    EXPECT_NEAR(c.corrected_std, 15.52, 0.01);
}

TEST(MagCalibration, RecoversAKnownHardAndSymmetricSoftIron) {
    // A symmetric soft iron is recovered as itself by the symmetric square root (no rotation).
    Eigen::Matrix3d soft;
    soft << 1.10, 0.05, -0.02, 0.05, 0.92, 0.03, -0.02, 0.03, 1.04;
    const Eigen::Vector3d b(0.12, -0.34, 0.08);  // G
    const double field = 0.52;                   // G
    constexpr double kNoise = 1e-3;              // G, about a VN-100's
    const auto pts = distorted_sphere(soft, b, field, kNoise, 4000, 5);
    MagFitOptions o;
    o.field_gauss = field;
    const auto c = fit_magnetometer(pts, o);
    ASSERT_EQ(c.status, imuwb::Status::Ok) << c.message;
    EXPECT_LT((c.offset - b).norm(), 3 * kNoise);
    EXPECT_LT((c.matrix - soft).cwiseAbs().maxCoeff(), 0.01);
    EXPECT_NEAR(c.corrected_mean, field, 2 * kNoise);
    EXPECT_LT(c.corrected_std, 2 * kNoise) << "the corrected field should be the noise floor";
    EXPECT_GT(c.raw_std, 20 * c.corrected_std);
    EXPECT_TRUE(c.coverage_ok);
    EXPECT_GT(c.coverage, 0.95);
}

TEST(MagCalibration, PlanarFitRecoversAnEllipseAndLeavesZAlone) {
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g(0.0, 1e-3);
    const Eigen::Vector2d b(-0.11, 0.05);
    Eigen::Matrix2d soft;
    soft << 1.08, 0.06, 0.06, 0.95;
    const Eigen::Matrix2d inv = soft.inverse();
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 2000; ++i) {
        const double h = 2 * M_PI * i / 400.0;  // five turns
        const Eigen::Vector2d xy = inv * (0.2 * Eigen::Vector2d(std::cos(h), std::sin(h))) + b;
        pts.emplace_back(xy.x() + g(rng), xy.y() + g(rng), 0.3 + g(rng));
    }
    MagFitOptions o;
    o.planar = true;
    o.field_gauss = 0.2;
    const auto c = fit_magnetometer(pts, o);
    ASSERT_EQ(c.status, imuwb::Status::Ok) << c.message;
    EXPECT_LT((c.offset.head<2>() - b).norm(), 3e-3);
    EXPECT_EQ(c.offset.z(), 0.0);
    EXPECT_EQ(c.matrix(2, 2), 1.0);
    EXPECT_EQ(c.matrix(0, 2), 0.0);
    EXPECT_LT((c.matrix.topLeftCorner<2, 2>() - soft).cwiseAbs().maxCoeff(), 0.02);
    EXPECT_GT(c.heading_error_max_deg, 2.0) << "this distortion bends headings by degrees";
    bool said = false;
    for (const auto& n : c.notes)
        said = said || n.find("z is left alone") != std::string::npos;
    EXPECT_TRUE(said);
}

TEST(MagCalibration, TooFewDirectionsIsSaidAndDegenerateDataRefused) {
    // A quarter turn only: a fit, but flagged as not to be trusted.
    std::vector<Eigen::Vector3d> arc;
    for (int i = 0; i < 200; ++i) {
        const double h = 0.5 * M_PI * i / 200.0;
        arc.emplace_back(0.2 * std::cos(h) - 0.1, 0.18 * std::sin(h) + 0.05, 0.3);
    }
    MagFitOptions planar;
    planar.planar = true;
    const auto c = fit_magnetometer(arc, planar);
    if (c.status == imuwb::Status::Ok) {
        EXPECT_FALSE(c.coverage_ok);
        EXPECT_LT(c.coverage, 0.5);
    } else {
        EXPECT_FALSE(c.message.empty());
    }
    // A unit that never turned: refused with a reason.
    std::vector<Eigen::Vector3d> still(100, Eigen::Vector3d(0.1, 0.2, 0.3));
    const auto s = fit_magnetometer(still, MagFitOptions{});
    EXPECT_EQ(s.status, imuwb::Status::Error);
    EXPECT_FALSE(s.message.empty());
    // A still unit with noise (what the GUI test met: a stationary record fitted as a sphere of
    // 0.001 G around the field, "100 % coverage"): refused, saying the unit did not turn.
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, 6e-4);
    std::vector<Eigen::Vector3d> noisy;
    for (int i = 0; i < 6000; ++i)
        noisy.emplace_back(0.16 + noise(rng), -0.12 + noise(rng), 0.44 + noise(rng));
    for (const bool plane : {false, true}) {
        MagFitOptions o;
        o.planar = plane;
        const auto n = fit_magnetometer(noisy, o);
        EXPECT_EQ(n.status, imuwb::Status::Error) << plane;
        EXPECT_NE(n.message.find("did not turn"), std::string::npos) << n.message;
    }
    const auto few =
        fit_magnetometer(std::vector<Eigen::Vector3d>(3, Eigen::Vector3d::Ones()), MagFitOptions{});
    EXPECT_EQ(few.status, imuwb::Status::Error);
    EXPECT_NE(few.message.find("too few"), std::string::npos) << few.message;
}

TEST(MagCalibration, TheSharedCircleAndSquareDrivesAreCorrected) {
    // The reference sheet's computed Halir-Flusser centres (section 6.3), and the corrected |B_xy|
    // spread must fall well below the raw one.
    struct Drive {
        const char* file;
        double cx, cy, raw_std;
    };
    constexpr double kCentreTolG = 2e-3;
    for (const Drive& d : {Drive{"raw-logs/calibration_circle.txt", -0.1161, 0.0547, 0.0686},
                           Drive{"raw-logs/calibration_square.txt", -0.0799, -0.0345, 0.0609}}) {
        IMUWB_REQUIRE_SHARED(path, d.file);
        const auto r = imuwb::io::open_session(path);
        ASSERT_TRUE(r.ok()) << r.message;
        const auto* mx = r.session.find("mag_x");
        const auto* my = r.session.find("mag_y");
        const auto* mz = r.session.find("mag_z");
        ASSERT_TRUE(mx && my && mz);
        std::vector<Eigen::Vector3d> m;
        for (std::size_t i = 0; i < r.session.size(); ++i)
            m.emplace_back(mx->values[i] * 1e4, my->values[i] * 1e4, mz->values[i] * 1e4);
        MagFitOptions o;
        o.planar = true;
        const auto c = fit_magnetometer(m, o);
        ASSERT_EQ(c.status, imuwb::Status::Ok) << d.file << ": " << c.message;
        EXPECT_NEAR(c.offset.x(), d.cx, kCentreTolG) << d.file;
        EXPECT_NEAR(c.offset.y(), d.cy, kCentreTolG) << d.file;
        EXPECT_NEAR(c.raw_std, d.raw_std, 5e-4) << d.file;
        EXPECT_LT(c.corrected_std, 0.45 * c.raw_std) << d.file;
        EXPECT_TRUE(c.coverage_ok) << d.file;
        EXPECT_NE(imuwb::calib::register23_command(c).rfind("$VNWRG,23,", 0), std::string::npos);
    }
}
