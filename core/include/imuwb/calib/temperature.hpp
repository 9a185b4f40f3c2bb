#pragma once
// Bias against temperature from a static warm-up record (sensor-calibration.md section 4): the
// host-side model the VN-100's user registers cannot hold (23/25/84 have no temperature term).
//
// Method
//  - Validate: finite times (non-decreasing), temperatures and values, equal lengths; a swing
//    T_max - T_min below min_swing_degc (default 1 degC) is Status::Error ("no temperature
//    dependence can be resolved"), never a flat or NaN fit dressed up as a calibration.
//  - Reduce to bins: temperature bins of bin_width_degc (default 0.25 degC), or consecutive time
//    windows of window_s. Each bin gives its mean temperature, the channel's mean and that mean's
//    standard error (sample SD / sqrt(n)); bins with fewer than min_samples_per_bin are dropped.
//    Fitting the bin means with their standard errors, not the raw samples, keeps white noise
//    from driving the order choice and weighs the plateau (many samples) as it deserves.
//  - Per channel: bias(T) = sum_k c_k (T - T_ref)^k, T_ref = mid of the range (or given), by
//    weighted least squares (weights 1 / stderr^2; solved on (T - T_ref) / half-range, by QR,
//    and rescaled).
//  - Order, from the data: nested F-tests of order k against k - 1, F = (chi2_{k-1} - chi2_k) /
//    (chi2_k / (n_bins - k - 1)) against F(1, n_bins - k - 1) at alpha (default 1 %). The order is
//    the highest k whose test is significant (backward: a pure cubic, whose quadratic step is
//    not significant, is still found), 0 when none is. Why the F-test and not BIC or a chi2 test:
//    the F ratio takes the noise level from the fit's own residuals, so it holds when the
//    standard errors are right only up to a common factor (bias instability, quantisation), and
//    its false-alarm rate is known: with a linear truth and max_order 3, two null steps at 1 %
//    each over-fit about 2 % of records. (BIC on ~100 bins penalises a term by ln(100) = 4.6 in
//    chi2, a 3 % false alarm per term, and trusts the standard errors absolutely.)
//  - Orders the swing cannot support are never tried: order k needs n_bins >= k + 3 (two degrees
//    of freedom left for the test), and the (unweighted, scaled) design's condition number must
//    stay below max_condition; otherwise the order is capped and a note says why.
//  - Uncertainties: the weighted LS covariance, scaled by chi2/dof when that is above 1 (the bin
//    means scatter more than their standard errors), and a note when it is well above.
//
// Compensation: compensated = value - bias(T), T clamped to [T_min, T_max]: outside the
// calibrated range the polynomial is NOT extrapolated, the edge value is held (as PX4's thermal
// compensation does, TemperatureCompensation::calc_thermal_offsets_*).
//
// Export: a plain CSV table (temperature_table), one row per channel; not PX4 TC_* parameters,
// which need the device ID and fixed gyro/accel x-y-z groups this channel-agnostic fit does not
// know (the columns map one to one: X0..X3 = c0..c3, TREF, TMIN, TMAX).
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"

namespace imuwb::calib {

// One channel of the record (a view: `values` must outlive the fit call).
struct TempChannelInput {
    std::string name;  // "gyro_x"
    std::string unit;  // "rad/s"
    std::span<const double> values;
};

enum class TempBinning { Temperature, Time };

struct TempFitOptions {
    TempBinning binning = TempBinning::Temperature;
    double bin_width_degc = 0.25;          // Temperature binning
    double window_s = 30.0;                // Time binning: consecutive windows from the first time
    std::size_t min_samples_per_bin = 20;  // fewer: the bin is dropped
    int max_order = 3;                     // 0..kTempMaxOrder
    double alpha = 0.01;                   // F-test level (false-alarm rate per step)
    double t_ref_degc = std::numeric_limits<double>::quiet_NaN();  // NaN: (T_min + T_max) / 2
    double min_swing_degc = 1.0;  // below: Status::Error (no dependence can be resolved)
    // Of the unweighted design on the scaled bin temperatures; above: a lower order and a note.
    // Bins spread over the swing give below 20 up to order 3 (below 100 at order 5); bins
    // clustered at a few temperatures (time windows over plateaus) about 1 / (2 delta) at the
    // order the clusters cannot carry, delta their spread relative to the half-range.
    double max_condition = 1e3;
};

inline constexpr int kTempMaxOrder = 5;

struct TempBin {
    double t_degc = 0.0;     // mean temperature of the bin's samples
    double mean = 0.0;       // the channel's mean, its unit
    double std_error = 0.0;  // of that mean: SD / sqrt(samples)
    std::size_t samples = 0;
};

// The test of order k against k - 1 (nested, weighted chi2).
struct TempOrderTest {
    int order = 0;
    double chi2 = 0.0;  // of order k
    int dof = 0;        // n_bins - k - 1
    double f = 0.0;
    double p_value = 1.0;
    bool significant = false;
};

struct TempChannelFit {
    std::string name, unit;
    int order = 0;
    int max_supported_order = 0;                   // what the bins and the conditioning allowed
    std::vector<double> coeffs;                    // c_0..c_order, unit / degC^k
    std::vector<double> sigmas;                    // their 1-sigma uncertainties
    Eigen::MatrixXd covariance;                    // of coeffs (scaled by chi2/dof when > 1)
    double t_ref = 0.0, t_min = 0.0, t_max = 0.0;  // degC
    double chi2 = 0.0;
    int dof = 0;
    double chi2_reduced = 0.0;
    // Spread of the bias over the record, its unit: RMS of the bin means about their weighted
    // mean (before) and about the fit (after), weighted by 1 / stderr^2 (about each bin's sample
    // count, so: over the record's samples). after <= before always (nested weighted LS).
    double rms_before = 0.0, rms_after = 0.0;
    double sample_std = 0.0;           // pooled within-bin SD of one sample (the white noise)
    double slope = 0.0;                // d bias / dT at T_ref = c_1 (0 for order 0), unit/degC
    double slope_sigma = 0.0;          // of the chosen model; for order 0 that of an order-1 fit
    std::vector<TempBin> bins;         // for a plot
    std::vector<TempOrderTest> tests;  // k = 1..max_supported_order
    std::vector<std::string> notes;
};

struct TemperatureCalibration {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok
    std::string method;   // "binned-wls-ftest"
    TempBinning binning = TempBinning::Temperature;
    double bin_width = 0.0;  // degC (Temperature) or s (Time)
    double alpha = 0.01;
    int max_order = 3;
    std::size_t samples = 0;
    std::size_t bins_used = 0, bins_dropped = 0;
    double duration_s = 0.0;
    double t_min = 0.0, t_max = 0.0, t_ref = 0.0;  // degC
    std::vector<TempChannelFit> channels;
    std::vector<std::string> notes;

    // The channel of that name, or nullptr.
    const TempChannelFit* find(std::string_view name) const;
};

// `time_s`, `temperature_degc` and every channel's values: one entry per sample, all finite.
// Status::Error with what was expected (NaN, mismatched lengths, time going back, one
// temperature, a swing below min_swing_degc, too few samples or bins, bad options);
// Status::Cancelled when `progress` returns false (no partial results).
TemperatureCalibration fit_temperature(std::span<const double> time_s,
                                       std::span<const double> temperature_degc,
                                       std::span<const TempChannelInput> channels,
                                       const TempFitOptions& options = {},
                                       const ProgressFn& progress = {});

// bias(T) = sum_k c_k (T - T_ref)^k with T clamped to [T_min, T_max] (no extrapolation).
// NaN for a NaN temperature; 0 for a fit without coefficients.
double evaluate(const TempChannelFit& fit, double t_degc);
// value - evaluate(fit, T): the bias-compensated value.
double compensate(const TempChannelFit& fit, double value, double t_degc);

// Upper tail of Fisher's F(d1, d2) at f: P(F > f) (the F-test's p-value).
double f_distribution_sf(double f, double d1, double d2);

// CSV, a header line then one row per channel:
// channel,unit,order,t_ref_degc,t_min_degc,t_max_degc,c0..cN,sigma_c0..sigma_cN (N = max_order;
// unused orders 0). bias(T) = sum c_k (T - t_ref)^k, T clamped to [t_min, t_max].
std::string temperature_table(const TemperatureCalibration& c);
// {status, method, binning, ..., channels [{name, unit, order, coefficients, sigmas, covariance,
//  t_ref/t_min/t_max, slope, rms_before/after, order_tests, bins {t_degc, mean, std_error,
//  samples}, notes}], notes, table}
nlohmann::json to_json(const TemperatureCalibration& c);
// Several lines for people (CLI, report).
std::string describe(const TemperatureCalibration& c);

}  // namespace imuwb::calib
