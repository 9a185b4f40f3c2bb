#pragma once
// IMU noise parameters from an Allan deviation curve (IEEE 952 Annex C; allan-variance.md
// section 6):
//
//   sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + (2 ln2 / pi) B^2 + K^2 tau / 3 + R^2 tau^2 / 2
//
// Two methods, both always reported:
//  - "slope": the IEEE 952 / MATLAB read-off made robust. A term is read only over a contiguous
//    span of taus where the local log-log slope of sigma stays within a window of its ideal value
//    (-1, -1/2, 0, +1/2, +1) and every point has enough edf; the asymptote is fitted over that
//    span (edf-weighted mean of log(sigma^2 / tau^p)), never taken from a single point.
//  - "fit": weighted non-negative least squares of all five terms on sigma^2(tau), weights
//    edf / (2 sigma_model^4), iteratively re-weighted, uncertainties from the fit covariance.
// A term that the record cannot resolve has resolved = false, a reason, and (when one can be
// derived) an upper bound; its value is NaN, never a made-up number.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/common/progress.hpp"

namespace imuwb::noise {

// What the rate channel measures; fixes the units of the parameters.
enum class SensorQuantity { AngularRate, SpecificForce, MagneticField };
const char* to_string(SensorQuantity q) noexcept;

enum class Term { Quantization = 0, RandomWalk, BiasInstability, RateRandomWalk, RateRamp };

// The unit people quote a term in beside SI (gyro deg/sqrt(h) and deg/h, accel m/s/sqrt(h) and
// mg, magnetometer uGauss), or nullptr when there is no customary one. noise::convert knows
// them all. Shared by `imuwb analyze`, the report and the workstation.
const char* customary_unit(SensorQuantity q, Term t) noexcept;
inline constexpr std::size_t kTermCount = 5;
const char* to_string(Term t) noexcept;  // "quantization", "random_walk", ...
// "Q", "N", "B", "K", "R".
const char* symbol(Term t) noexcept;
// Slope of sigma(tau) on log-log where the term dominates: -1, -0.5, 0, 0.5, 1.
double ideal_slope(Term t) noexcept;
// The SI unit of the parameter: Q rad | m/s | T*s, N rad/s/sqrt(Hz) | m/s^2/sqrt(Hz) | T/sqrt(Hz),
// B rad/s | m/s^2 | T, K rad/s^2/sqrt(Hz) | m/s^3/sqrt(Hz) | T/s/sqrt(Hz), R rad/s^2 | m/s^3 | T/s.
std::string si_unit(Term t, SensorQuantity q);

struct TermEstimate {
    Term term = Term::RandomWalk;
    bool resolved = false;
    std::string reason;        // why it is not resolved (empty when resolved)
    double value = 0.0;        // SI (si_unit); NaN when not resolved
    double uncertainty = 0.0;  // 1-sigma, SI; NaN when not resolved
    double upper_bound = 0.0;  // SI; NaN when none could be derived (set when not resolved)
    std::string unit;          // si_unit(term, quantity)
    double tau_lo = 0.0;       // tau range the value was read from (s); NaN when not resolved
    double tau_hi = 0.0;
    std::size_t points = 0;  // Allan points used
};

struct MethodResult {
    std::string method;  // "slope" or "fit"
    std::array<TermEstimate, kTermCount> terms;
    std::vector<std::string> notes;  // how the numbers were obtained (weights, scaling, ...)
    double chi2_per_dof = 0.0;       // fit only: weighted residual per degree of freedom

    const TermEstimate& operator[](Term t) const { return terms[static_cast<std::size_t>(t)]; }
    TermEstimate& operator[](Term t) { return terms[static_cast<std::size_t>(t)]; }
};

struct NoiseOptions {
    double slope_window = 0.15;       // |local slope - ideal| allowed in the slope method
    double min_edf = 10.0;            // points with less edf are not read by the slope method
    std::size_t min_terms = 8;        // nor points with fewer terms in the Allan sum
    std::size_t min_span_points = 2;  // a span needs this many points ...
    double min_span_ratio = 2.0;      // ... and tau_hi / tau_lo at least this
    double significance = 2.0;        // fit: a term is resolved when value > significance * sigma
    int reweight_iterations = 6;      // fit: iteratively re-weighted least squares passes
};

struct NoiseParams {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok
    SensorQuantity quantity = SensorQuantity::AngularRate;
    std::string channel;  // e.g. "gyro_x" (set by the caller)
    double tau0 = 0.0;
    std::size_t samples = 0;

    MethodResult slope;
    MethodResult fit;

    // The minimum of the curve. Many tools (and most datasheets) call sigma_min the "bias
    // instability"; the IEEE 952 B is sigma_min / 0.664 (= sigma_min / sqrt(2 ln2 / pi)).
    double sigma_min = 0.0;
    double tau_at_min = 0.0;
    double sigma_min_lo = 0.0, sigma_min_hi = 0.0;  // its confidence interval (if known)
    double b_from_sigma_min = 0.0;                  // sigma_min / 0.664, SI
    bool minimum_is_interior = false;  // false: the minimum is the last point (never flattens)
};

// sqrt(2 ln2 / pi) = 0.6643...: sigma on the flicker floor is this times B.
inline constexpr double kFlickerFloor = 0.66428;

// From an OADEV (or ADEV) result of a rate channel. Points without edf (confidence off) get the
// white-FM fallback edf of NIST SP 1065 Table 5.
NoiseParams estimate_noise(const analysis::AllanResult& allan, SensorQuantity quantity,
                           const NoiseOptions& options = {});

// The two methods on their own (estimate_noise calls both).
MethodResult slope_method(const analysis::AllanResult& allan, SensorQuantity quantity,
                          const NoiseOptions& options = {});
MethodResult fit_method(const analysis::AllanResult& allan, SensorQuantity quantity,
                        const NoiseOptions& options = {});

// Convenience: OADEV of `rate` (sample period tau0) on a dense grid with confidence intervals
// (analysis::compute_allan), then estimate_noise. Cancellation and errors come back in status.
NoiseParams estimate_noise_from_rate(std::span<const double> rate, double tau0,
                                     SensorQuantity quantity, const NoiseOptions& options = {},
                                     const ProgressFn& progress = {});

// sigma^2 of the five-term model at tau; coefficients are the parameters in SI (Q, N, B, K, R).
double model_avar(const std::array<double, kTermCount>& params, double tau) noexcept;
// The basis function of one term: sigma^2 contribution per unit of parameter^2.
double term_basis(Term t, double tau) noexcept;

}  // namespace imuwb::noise
