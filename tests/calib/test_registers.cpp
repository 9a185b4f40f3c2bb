// Calibration register values (calib/registers.hpp): a fit made through an existing compensation,
// combined with it (sensor-calibration.md 1.5), calibrates the raw data as a fit on the raw data
// does; the file form round-trips and names what is wrong.
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "imuwb/calib/magnetometer.hpp"
#include "imuwb/calib/registers.hpp"

using namespace imuwb;

namespace {

protocol::Compensation comp_of(const Eigen::Matrix3d& c, const Eigen::Vector3d& b) {
    protocol::Compensation out;
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k)
            out.c[static_cast<std::size_t>(3 * i + k)] = c(i, k);
        out.b[static_cast<std::size_t>(i)] = b[i];
    }
    return out;
}

Eigen::Vector3d apply(const protocol::Compensation& c, const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            m(i, k) = c.c[static_cast<std::size_t>(3 * i + k)];
    return m * (v - Eigen::Vector3d(c.b[0], c.b[1], c.b[2]));
}

}  // namespace

TEST(CalibRegisters, AFitThroughAnOldCompensationCombinesIntoTheRawCalibration) {
    // Noise-free points: the combined calibration maps the raw data onto a sphere to rounding.
    constexpr double kSphereTol = 1e-9;
    Eigen::Matrix3d s;
    s << 1.08, 0.04, 0.0, 0.04, 0.95, -0.03, 0.0, -0.03, 1.02;
    const Eigen::Vector3d h(0.12, -0.07, 0.04);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0, 1);
    std::vector<Eigen::Vector3d> raw;
    for (int i = 0; i < 2000; ++i) {
        Eigen::Vector3d u(n(rng), n(rng), n(rng));
        raw.push_back(s * (0.48 * u.normalized()) + h);
    }
    // An old, wrong compensation (a rotation and a partial offset) the data went through.
    const Eigen::Matrix3d c_old =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * 1.1;
    const protocol::Compensation old_value = comp_of(c_old, Eigen::Vector3d(0.05, 0.01, -0.02));
    std::vector<Eigen::Vector3d> through;
    for (const auto& v : raw)
        through.push_back(apply(old_value, v));
    const auto fit = calib::fit_magnetometer(through, {});
    ASSERT_EQ(fit.status, Status::Ok) << fit.message;
    const auto combined = calib::on_top_of(old_value, comp_of(fit.matrix, fit.offset));
    double lo = 1e9, hi = 0;
    for (const auto& v : raw) {
        const double r = apply(combined, v).norm();
        lo = std::min(lo, r);
        hi = std::max(hi, r);
    }
    EXPECT_LT((hi - lo) / hi, kSphereTol);
    // The combined offset is the raw hard iron itself.
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(combined.b[static_cast<std::size_t>(i)], h[i], 1e-9);
    // Identity as the old value changes nothing.
    const auto same = calib::on_top_of({}, comp_of(fit.matrix, fit.offset));
    EXPECT_TRUE(same == comp_of(fit.matrix, fit.offset));
    protocol::Compensation singular;
    singular.c = {1, 0, 0, 0, 0, 0, 0, 0, 1};
    EXPECT_THROW(calib::on_top_of(singular, same), std::invalid_argument);
}

TEST(CalibRegisters, FileFormRoundTripsAndNamesBadEntries) {
    protocol::Compensation a;
    a.b = {0.001, -0.002, 0.003};
    const auto j = calib::registers_json({{84, a}, {25, protocol::Compensation{}}});
    EXPECT_EQ(j["84"]["unit"], "rad/s");
    EXPECT_EQ(j["25"]["unit"], "m/s^2");
    const auto back = calib::registers_from_json(j);
    ASSERT_EQ(back.size(), 2u);
    for (const auto& v : back)
        EXPECT_TRUE(v.reg == 84 ? v.value == a : v.value.is_identity());
    auto bad = j;
    bad["84"]["B"][1] = "x";
    try {
        calib::registers_from_json(bad);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "/registers/84/B/1: expected a number");
    }
    EXPECT_THROW(calib::registers_from_json(nlohmann::json::object()), std::invalid_argument);
    EXPECT_THROW(calib::registers_from_json({{"23x", j["84"]}}), std::invalid_argument);
}
