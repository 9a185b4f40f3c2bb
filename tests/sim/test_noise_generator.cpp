// The noise generator term by term: each IEEE 952 term alone has the Allan deviation it should.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/sim/noise_model.hpp"

namespace a = imuwb::analysis;
using namespace imuwb::sim;

namespace {

a::AllanResult allan_of(const AxisNoise& n, double rate, std::size_t count, std::uint64_t seed) {
    NoiseGenerator g(n, rate, seed);
    std::vector<double> x(count);
    for (auto& v : x)
        v = g.next();
    a::AllanOptions o;
    o.tau0 = 1.0 / rate;
    o.grid.kind = a::TauGrid::Kind::Octave;
    o.threads = 1;
    auto r = a::compute_allan(x, o);
    EXPECT_EQ(r.status, imuwb::Status::Ok) << r.message;
    return r;
}

// Within `k` times the 1-sigma chi-square half-width of the point (1 / sqrt(2 edf)) plus `sys`.
void expect_dev(const a::AllanPoint& p, double expected, double k, double sys) {
    const double rel = 1.0 / std::sqrt(2.0 * p.edf);
    EXPECT_NEAR(p.dev / expected, 1.0, k * rel + sys)
        << "tau " << p.tau << " dev " << p.dev << " expected " << expected << " edf " << p.edf;
}

}  // namespace

TEST(SimNoiseGenerator, RngIsDeterministicAndNormal) {
    Rng a1(42), a2(42), b(43);
    double sum = 0, sum2 = 0, sum4 = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double x = a1.normal();
        EXPECT_EQ(x, a2.normal());
        sum += x;
        sum2 += x * x;
        sum4 += x * x * x * x;
    }
    EXPECT_NE(Rng(42).normal(), b.normal());
    EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
    EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
    EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
    // std::mt19937_64 is specified by the standard: its 10000th output is 9981545732273789042.
    Rng c(5489);
    std::uint64_t v = 0;
    for (int i = 0; i < 10000; ++i)
        v = c.next_u64();
    EXPECT_EQ(v, 9981545732273789042ull);
}

TEST(SimNoiseGenerator, WhiteNoiseIsNOverSqrtTau) {
    AxisNoise n;
    n.white = 2e-3;
    const auto r = allan_of(n, 100.0, 400000, 1);
    for (const auto& p : r.points)
        if (p.edf > 20) expect_dev(p, n.white / std::sqrt(p.tau), 4.0, 0.01);
}

TEST(SimNoiseGenerator, RateRandomWalkIsKSqrtTauOver3) {
    AxisNoise n;
    n.rate_random_walk = 1e-4;
    const auto r = allan_of(n, 10.0, 400000, 2);
    for (const auto& p : r.points)
        if (p.edf > 20 && p.tau >= 1.0)
            expect_dev(p, n.rate_random_walk * std::sqrt(p.tau / 3.0), 4.0, 0.03);
}

TEST(SimNoiseGenerator, BiasInstabilityHasAFlatFloorAt0664B) {
    AxisNoise n;
    n.bias_instability = 1e-4;
    NoiseGenerator g(n, 10.0, 3);
    ASSERT_EQ(g.correlation_times().size(), 11u);            // 0.4 s ... 1e5 s, a half-decade apart
    EXPECT_NEAR(g.correlation_times().front(), 0.4, 1e-12);  // max(4 / rate, 0.1 s)
    const auto r = allan_of(n, 10.0, 2000000, 3);            // 55 h at 10 Hz
    int checked = 0;
    for (const auto& p : r.points) {
        if (p.tau < 2.0 || p.tau > 3000.0) continue;  // 3x the shortest correlation time and up
        // 8 % for the ripple of a sum of Lorentzians one half-decade apart.
        expect_dev(p, 0.66428 * n.bias_instability, 4.0, 0.08);
        ++checked;
    }
    EXPECT_GE(checked, 10);
}

TEST(SimNoiseGenerator, QuantizationIsSqrt3QOverTau) {
    // Quantization uses no random numbers, so the same seed with and without Q differs by the
    // quantization alone: d_k = (e_k - e_{k-1}) / dt with e the rounding error of the integral.
    // With enough signal noise (white noise moving the integral by several steps per sample)
    // e is white and uniform, variance step^2 / 12 = Q^2, and the Allan deviation of d is
    // sqrt(3) Q / tau.
    AxisNoise with_q;
    with_q.white = 1e-3;  // the integral moves by 1e-4 rad per sample, about 3 steps
    with_q.quantization = 1e-5;
    AxisNoise without_q = with_q;
    without_q.quantization = 0;
    const double rate = 100.0;
    NoiseGenerator gq(with_q, rate, 4), g0(without_q, rate, 4);
    std::vector<double> d(400000);
    double integral = 0, max_err = 0;
    for (auto& v : d) {
        v = gq.next() - g0.next();
        integral += v / rate;
        max_err = std::max(max_err, std::fabs(integral));
    }
    // The quantized output never strays more than half a step from the true integral.
    EXPECT_LE(max_err, std::sqrt(12.0) * with_q.quantization / 2 * (1 + 1e-6));
    a::AllanOptions o;
    o.tau0 = 1.0 / rate;
    o.grid.kind = a::TauGrid::Kind::Octave;
    o.threads = 1;
    const auto r = a::compute_allan(d, o);
    ASSERT_EQ(r.status, imuwb::Status::Ok) << r.message;
    int checked = 0;
    for (const auto& p : r.points) {
        if (p.edf < 20) continue;
        expect_dev(p, std::sqrt(3.0) * with_q.quantization / p.tau, 4.0, 0.03);
        ++checked;
    }
    EXPECT_GE(checked, 8);
}

TEST(SimNoiseGenerator, VariableStepKeepsTheStatistics) {
    // White noise sampled with alternating steps: each sample is the average over its step.
    AxisNoise n;
    n.white = 1e-3;
    NoiseGenerator g(n, 100.0, 5);
    double s_short = 0, s_long = 0;
    const int count = 100000;
    for (int i = 0; i < count; ++i) {
        const double a = g.next_dt(0.01), b = g.next_dt(0.04);
        s_short += a * a;
        s_long += b * b;
    }
    EXPECT_NEAR(std::sqrt(s_short / count), n.white / std::sqrt(0.01), 0.02 * n.white / 0.1);
    EXPECT_NEAR(std::sqrt(s_long / count), n.white / std::sqrt(0.04), 0.02 * n.white / 0.2);
}

TEST(SimNoiseModel, ProfilesJsonAndOverrides) {
    const NoiseModel m = noise_model_for_profile("vn100");
    // vn100.json: gyro 0.0035 deg/s/sqrt(Hz), sigma_min 10 deg/h; accel 0.14 mg/sqrt(Hz).
    EXPECT_NEAR(m.gyro[0].white, 0.0035 * M_PI / 180, 1e-9);
    EXPECT_NEAR(m.gyro[2].bias_instability * 0.66428, 10 * M_PI / 180 / 3600, 1e-9);
    EXPECT_NEAR(m.accel[1].white, 0.14e-3 * 9.80665, 1e-9);
    EXPECT_NEAR(m.accel[1].rate_random_walk, 5e-5, 1e-12);
    EXPECT_NEAR(m.mag[0].white, 140e-6 * 1e-4, 1e-15);
    EXPECT_NO_THROW(noise_model_for_profile("VN-200"));
    try {
        noise_model_for_profile("imaginary-9000");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("imaginary-9000"), std::string::npos);
    }
    const NoiseModel back = noise_model_from_json(to_json(m));
    EXPECT_EQ(to_json(back), to_json(m));
    NoiseModel o = m;
    apply_overrides(o, "gyro.N=1e-4, gyro_z.bias=0.5,roll_deg=90,temp_drift=2,accel.K=0");
    EXPECT_EQ(o.gyro[1].white, 1e-4);
    EXPECT_EQ(o.gyro[2].bias, 0.5);
    EXPECT_EQ(o.gyro[0].bias, m.gyro[0].bias);
    EXPECT_NEAR(o.roll_rad, M_PI / 2, 1e-12);
    EXPECT_EQ(o.temperature_drift_C_per_h, 2);
    EXPECT_EQ(o.accel[2].rate_random_walk, 0);
    for (const char* bad : {"gyro.X=1", "gyro", "gyro.N=abc", "foo.N=1", "gyro.N=-1", "wobble=3"})
        EXPECT_THROW(apply_overrides(o, bad), std::invalid_argument) << bad;
    EXPECT_THROW(noise_model_from_json(nlohmann::json{{"gyro", 3}}), std::invalid_argument);
}
