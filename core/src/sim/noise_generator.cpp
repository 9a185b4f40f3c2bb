// Deterministic random numbers and the per-axis noise generator (noise_model.hpp).
#include <cmath>
#include <numbers>

#include "imuwb/sim/noise_model.hpp"

namespace imuwb::sim {

Rng::Rng(std::uint64_t seed) : engine_(seed) {}

std::uint64_t Rng::next_u64() {
    return engine_();
}

double Rng::uniform() {
    // 53 random bits -> [0, 1), exactly representable.
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::normal() {
    if (has_spare_) {
        has_spare_ = false;
        return spare_;
    }
    // Box-Muller on (0, 1] x [0, 1): the same numbers on every platform with an IEEE libm
    // (log, sqrt, cos and sin are correctly rounded or nearly so in glibc; the results are used
    // as noise, not compared bit for bit across libms).
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
}

namespace {
constexpr double kTauMax = 1e5;  // s, the longest bias-instability correlation time
constexpr double kTauRatio = 3.16227766016837933;  // sqrt(10)
}  // namespace

NoiseGenerator::NoiseGenerator(const AxisNoise& noise, double sample_rate_hz, std::uint64_t seed)
    : n_(noise), rate_(sample_rate_hz > 0 ? sample_rate_hz : 1.0), rng_(seed) {
    if (n_.bias_instability > 0) {
        const double tau_min = std::max(4.0 / rate_, 0.1);
        // Each process: variance B^2 ln(r) / pi. The two-sided spectrum of one is
        // 2 var T / (1 + (2 pi f T)^2); summed over T spaced by the ratio r they give
        // var / (ln(r) f), which is the two-sided flicker spectrum B^2 / (2 pi f) of IEEE 952.
        const double var =
            n_.bias_instability * n_.bias_instability * std::log(kTauRatio) / std::numbers::pi;
        for (double t = tau_min; t <= kTauMax * 1.0001; t *= kTauRatio) {
            taus_.push_back(t);
            gm_.push_back(std::sqrt(var) * rng_.normal());  // start in the stationary state
        }
        a_.resize(taus_.size());
        drive_.resize(taus_.size());
        var_ = var;
        set_step(1.0 / rate_);
    }
}

void NoiseGenerator::set_step(double dt) {
    step_ = dt;
    for (std::size_t i = 0; i < taus_.size(); ++i) {
        a_[i] = std::exp(-dt / taus_[i]);
        drive_[i] = std::sqrt(var_ * (1.0 - a_[i] * a_[i]));
    }
}

double NoiseGenerator::next(double signal) {
    return next_dt(1.0 / rate_, signal);
}

double NoiseGenerator::next_dt(double dt, double signal) {
    if (!(dt > 0)) dt = 1.0 / rate_;
    if (!taus_.empty() && dt != step_) set_step(dt);
    double v = signal + n_.bias;
    if (n_.white > 0) v += n_.white / std::sqrt(dt) * rng_.normal();
    for (std::size_t i = 0; i < gm_.size(); ++i) {
        gm_[i] = a_[i] * gm_[i] + drive_[i] * rng_.normal();
        v += gm_[i];
    }
    if (n_.rate_random_walk > 0) {
        rrw_ += n_.rate_random_walk * std::sqrt(dt) * rng_.normal();
        v += rrw_;
    }
    if (n_.quantization > 0) {
        // Round the integrated output to the step sqrt(12) Q and difference it.
        const double step = std::sqrt(12.0) * n_.quantization;
        integral_ += v * dt;
        const double q = std::round(integral_ / step) * step;
        v = (q - quant_integral_) / dt;
        quant_integral_ = q;
    }
    return v;
}

}  // namespace imuwb::sim
