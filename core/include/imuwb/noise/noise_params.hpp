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
#include "imuwb/common/samples.hpp"

#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/spectrum.hpp"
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
    // fit: how much the data need the term, the likelihood-ratio statistic of keeping it
    // (deviance gain, deflated; fit_method); NaN for the slope method.
    double evidence = 0.0;
    std::string note;  // how the value was limited, when it was (empty otherwise)
};

// A sinusoidal disturbance of the rate (IEEE 952 Annex C, sinusoidal noise: an HVAC cycle, a
// table's sway): sigma^2(tau) = A^2 (sin^2(pi f tau) / (pi f tau))^2, a bump peaking at
// 0.371 / f with 0.7246 A, then falling as 1/tau. Found by the fit (frequency by search,
// amplitude with the other terms), kept when the data need it (the same likelihood-ratio test),
// and kept out of the Q, N, B, K, R read-off of both methods.
struct PeriodicTerm {
    bool found = false;
    std::string reason;                  // why none was kept (when not found)
    double frequency_hz = 0.0;           // NaN when not found
    double amplitude = 0.0;              // of the rate sinusoid, SI (unit); NaN when not found
    double amplitude_uncertainty = 0.0;  // 1-sigma
    double tau_peak = 0.0;               // 0.371 / f (s)
    double deviance_gain = 0.0;          // what it improves the fit by (deflated deviance)
    std::string unit;                    // rad/s, m/s^2, T
    // The same disturbance looked for in the rate's spectrum (filled by whoever has the rate:
    // pipeline::analyze; unchecked otherwise).
    analysis::SpectralPeak spectrum;
};
// One line for people (CLI, GUI, report): "sinusoid 0.0415 Hz (period 24.1 s), amplitude
// 0.000588 +- 6.8e-05 rad/s, bump top at tau 8.93 s", or why none was kept.
std::string describe(const PeriodicTerm& p);
// What the bound on every term means, once for every output.
std::string lower_asymptote_rule(double tau0);
// tau of the bump's top: x = pi f tau maximising sin^2(x) / x.
inline constexpr double kPeriodicPeakX = 1.16556;
// sigma of a sinusoid of amplitude 1 at frequency f (the basis is its square).
double periodic_dev(double frequency_hz, double tau) noexcept;

// How well the fitted model explains the curve it was fitted to (fit method). Each point's
// deviation is set against the model's: the ratio sigma / sigma_model and the interval a point
// falls in by chance (two-sided, kAdequacyConfidence, chi-square with the edf of the noise type
// the model has at that tau, its largest term). A run of at least
// kMisfitMinPoints neighbouring points outside their intervals on the same side is a misfit: the
// model lacks a feature of the curve there (a second bump, a step, a filter roll-off).
// Calibrated as the likelihood-ratio thresholds (docs/noise-model.md): on 300 records of white
// noise alone (1 h at 200 Hz, dense OADEV grid) one record in 300 had a run at this level; at
// 0.999 seven had one (neighbouring Allan points are strongly correlated).
inline constexpr double kAdequacyConfidence = 0.9999;
inline constexpr std::size_t kMisfitMinPoints = 2;

struct FitResidual {
    double tau = 0.0;
    double model = 0.0;         // sigma_model (the fitted model's deviation at tau)
    double ratio = 0.0;         // sigma / sigma_model
    double lo = 0.0, hi = 0.0;  // the ratio's kAdequacyConfidence interval for this point's edf
    double edf = 0.0;           // the edf the interval and z are taken with
    double z = 0.0;             // weighted residual (sigma^2 - model) / sd, sd^2 = 2 model^2 / edf
    bool outside() const { return ratio < lo || ratio > hi; }
};

struct ModelMisfit {
    double tau_lo = 0.0, tau_hi = 0.0;  // the run's first and last point
    std::size_t points = 0;
    double worst_ratio = 0.0;   // sigma / sigma_model furthest from 1 in the run
    bool below_filter = false;  // under the model and within m < 10: the sensor's low-pass filter
};

struct ModelAdequacy {
    bool evaluated = false;
    double chi2 = 0.0;                   // sum of squared weighted residuals
    double dof = 0.0;                    // points - active parameters
    double chi2_per_dof = 0.0;           // ~1 when the model explains the curve within its edf
    std::size_t outside = 0;             // points outside their intervals
    std::vector<FitResidual> residuals;  // one per fitted point, ascending tau
    std::vector<ModelMisfit> misfits;    // ascending tau
    // True when no misfit is left but the low-pass one (which the model does not claim to cover).
    bool explains() const;
};
// One line for people: "chi2/dof 1.08 over 96 points; the model explains the curve (2 points
// outside their 99.9 % intervals, none in a run)", or "... does not explain the curve between tau
// 2.1 s and 9.8 s (7 points, up to 1.6x the model)".
std::string describe(const ModelAdequacy& a);
// From the fitted points (ascending tau, sigma^2 data and model, edf, averaging factor) and the
// number of free parameters.
ModelAdequacy assess_model(const std::vector<double>& tau, const std::vector<double>& var,
                           const std::vector<double>& model, const std::vector<double>& edf,
                           const std::vector<double>& m, std::size_t parameters);

struct MethodResult {
    std::string method;  // "slope" or "fit"
    std::array<TermEstimate, kTermCount> terms;
    PeriodicTerm periodic;  // fit: the sinusoid it found (or why none); slope: the one it avoided
    std::vector<std::string> notes;  // how the numbers were obtained (weights, scaling, ...)
    double chi2_per_dof = 0.0;       // fit only: weighted residual per degree of freedom
    ModelAdequacy adequacy;          // fit only: residuals and where the model misses the curve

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
    bool find_periodic = true;        // fit: look for a sinusoidal disturbance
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
// `avoid`: a sinusoid found by the fit; the slope method reads no span where it is more than a
// tenth of the curve.
MethodResult slope_method(const analysis::AllanResult& allan, SensorQuantity quantity,
                          const NoiseOptions& options = {}, const PeriodicTerm* avoid = nullptr);
MethodResult fit_method(const analysis::AllanResult& allan, SensorQuantity quantity,
                        const NoiseOptions& options = {});

// Convenience: OADEV of `rate` (sample period tau0) on a dense grid with confidence intervals
// (analysis::compute_allan), then estimate_noise. Cancellation and errors come back in status.
NoiseParams estimate_noise_from_rate(std::span<const double> rate, double tau0,
                                     SensorQuantity quantity, const NoiseOptions& options = {},
                                     const ProgressFn& progress = {});

// Looks for the fit's sinusoid (when it found one) in the spectrum of the rate it was read from
// (analysis::check_sinusoid_in_spectrum) and records what it finds in fit.periodic.spectrum.
void check_periodic_in_spectrum(NoiseParams& params, Samples rate, double tau0);

// sigma^2 of the five-term model at tau; coefficients are the parameters in SI (Q, N, B, K, R).
double model_avar(const std::array<double, kTermCount>& params, double tau) noexcept;
// The basis function of one term: sigma^2 contribution per unit of parameter^2.
double term_basis(Term t, double tau) noexcept;

}  // namespace imuwb::noise
