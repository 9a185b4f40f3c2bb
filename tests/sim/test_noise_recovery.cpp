// The noise-model test: a long simulated stationary record, sent by the virtual VN-100 as ASCII
// lines and parsed back, analysed with the analysis engine, returns the N, B and K it was given.
//
// Record: 8 h of $VNGYR at 50 Hz (1.44 million samples), N = 1e-4 rad/s/sqrt(Hz),
// B = 1.5e-4 rad/s (floor 0.664 B = 1e-4 rad/s), K = 1e-5 rad/s^2/sqrt(Hz). White noise crosses
// the floor at tau = (N / 0.664 B)^2 = 1 s, the floor meets the rate random walk at
// tau = 3 (0.664 B)^2 / K^2 = 300 s, and the record reaches tau = T/4 = 7200 s.
//
// Tolerances, from the equivalent degrees of freedom (edf) of the Allan points that carry each
// term: a point with edf v has a relative 1-sigma uncertainty of about 1 / sqrt(2 v) in sigma.
//  - N is read at tau <= 0.3 s, where every point has edf > 50000: 1-sigma < 0.4 %. Allowed:
//    3 times the estimator's own edf-weighted uncertainty + 5 %: the fit's constant B term
//    over-predicts the synthesised flicker below its shortest correlation time (0.1 s), which
//    pulls the fitted N down by about 3 % (seen with several seeds).
//  - B is read on the floor, tau = 3 ... 100 s, edf 150 ... 5000: 1-sigma about 4 % at its worst
//    point, plus the designed ripple of the flicker synthesis (8 %, see noise_model.hpp).
//    Allowed: 3 x uncertainty + 15 %.
//  - K is read at tau >= 1000 s, edf 3 ... 20: 1-sigma about 20 ... 40 %. Allowed: 3 x the
//    estimator's uncertainty + 25 %.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/noise/noise_params.hpp"
#include "imuwb/protocol/ascii.hpp"
#include "imuwb/sim/virtual_vn100.hpp"

namespace p = imuwb::protocol;
namespace nz = imuwb::noise;
using namespace imuwb::sim;
using namespace std::chrono_literals;

namespace {

void expect_term(const nz::NoiseParams& r, nz::Term t, double truth, double sys) {
    const auto& fit = r.fit[t];
    const auto& slope = r.slope[t];
    const nz::TermEstimate& e = fit.resolved ? fit : slope;
    ASSERT_TRUE(e.resolved) << nz::symbol(t) << ": " << fit.reason << " / " << slope.reason;
    const double tol = 3.0 * e.uncertainty + sys * truth;
    EXPECT_NEAR(e.value, truth, tol)
        << nz::symbol(t) << " (" << (fit.resolved ? "fit" : "slope") << ") = " << e.value << " +- "
        << e.uncertainty << ", given " << truth;
    std::cout << nz::symbol(t) << ": given " << truth << ", fit " << fit.value << " +- "
              << fit.uncertainty << ", slope " << slope.value << " +- " << slope.uncertainty
              << " (tolerance " << tol << ")\n";
}

}  // namespace

TEST(SimNoiseRecovery, AnalysisReturnsTheGivenNBK) {
    NoiseModel m;  // nothing but the gyro terms under test
    AxisNoise g;
    g.white = 1e-4;
    g.bias_instability = 1e-4 / 0.66428;
    g.rate_random_walk = 1e-5;
    m.gyro = {g, g, g};
    SimOptions o;
    o.model = m;
    o.async_type = "GYR";
    o.rate_hz = 50;
    o.seed = 2024;
    VirtualVn100 dev(o);

    std::vector<double> gx, gy;
    gx.reserve(1'440'000);
    gy.reserve(1'440'000);
    std::size_t bad = 0;
    dev.set_line_observer([&](std::string_view line) {
        p::Sample s;
        if (!p::parse_ascii_sample(line, s)) {
            ++bad;
            return;
        }
        gx.push_back(s.gyro.x());
        gy.push_back(s.gyro.y());
    });
    for (int i = 0; i < 8 * 3600; ++i) {
        dev.advance(1s);
        dev.read();
    }
    ASSERT_EQ(bad, 0u);
    ASSERT_EQ(gx.size(), 1'440'000u);

    for (const auto* x : {&gx, &gy}) {
        const auto r =
            nz::estimate_noise_from_rate(*x, 1.0 / 50.0, nz::SensorQuantity::AngularRate);
        ASSERT_EQ(r.status, imuwb::Status::Ok) << r.message;
        expect_term(r, nz::Term::RandomWalk, g.white, 0.05);
        expect_term(r, nz::Term::BiasInstability, g.bias_instability, 0.15);
        expect_term(r, nz::Term::RateRandomWalk, g.rate_random_walk, 0.25);
        // The floor read as the curve minimum is the datasheet-style figure.
        EXPECT_NEAR(r.b_from_sigma_min / g.bias_instability, 1.0, 0.25);
    }
}
