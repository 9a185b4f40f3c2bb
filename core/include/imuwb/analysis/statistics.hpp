#pragma once
// Per-channel descriptive statistics, a normality test, histograms with a fitted normal curve,
// and what a stationary session says about tilt, gravity and the magnetic field.
//
// Conventions (all functions are fast, so they take no ProgressFn):
//  - Non-finite values are skipped and counted (NaN and +-inf separately); `count` is the number
//    of finite values used.
//  - No field is ever NaN. A quantity that is undefined for the data (too few values, or zero
//    spread) is 0 and its `*_defined` flag is false:
//      count 0       : everything 0
//      count 1       : mean = min = max = the value, stddev 0 (spread_defined false)
//      count >= 2    : stddev defined (it is 0 for constant data)
//      count >= 3 and stddev > 0 : skewness g1, G1 and kurtosis g2 defined (G2 needs count >= 4)
//      count >= 8 and stddev > 0 : Jarque-Bera and Anderson-Darling defined
//    Quantities that need sorting (median, quartiles, Anderson-Darling) need a copy of the data.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "imuwb/common/samples.hpp"

namespace imuwb::analysis {

struct ChannelStats {
    std::size_t count = 0;      // finite values used
    std::size_t nan_count = 0;  // NaN values skipped
    std::size_t inf_count = 0;  // +-inf values skipped

    double mean = 0.0;
    double stddev = 0.0;  // sample standard deviation (divisor n - 1)
    double min = 0.0;
    double max = 0.0;
    double range = 0.0;  // max - min (inf if that overflows)
    bool spread_defined = false;

    // Shape. g1 = m3 / m2^1.5 and g2 = m4 / m2^2 - 3 use the population central moments
    // m_k = sum (x - mean)^k / n (what Jarque-Bera uses). G1 = g1 sqrt(n (n-1)) / (n-2) and
    // G2 = (n-1) / ((n-2)(n-3)) ((n+1) g2 + 6) are the adjusted (bias-reduced) versions that
    // spreadsheets and SAS/SPSS report.
    double skewness = 0.0;                  // g1
    double excess_kurtosis = 0.0;           // g2
    double skewness_adjusted = 0.0;         // G1
    double excess_kurtosis_adjusted = 0.0;  // G2 (0 unless count >= 4)
    bool shape_defined = false;

    // Order statistics (sample quantiles by linear interpolation between order statistics,
    // Hyndman & Fan type 7, as numpy and R default), filled when computed with `sorted = true`.
    double median = 0.0;
    double q1 = 0.0;  // 25 %
    double q3 = 0.0;  // 75 %
    bool quantiles_defined = false;

    // Normality. Jarque-Bera JB = n/6 (g1^2 + g2^2 / 4), p = P(chi2(2) > JB) = exp(-JB / 2)
    // (asymptotic; over-optimistic for n below a few hundred). Anderson-Darling A^2 for a normal
    // with estimated mean and variance, the modified statistic A*^2 = A^2 (1 + 0.75/n + 2.25/n^2)
    // and its p-value (D'Agostino & Stephens 1986, Table 4.9); needs the sorted data.
    double jarque_bera = 0.0;
    double jarque_bera_p = 0.0;
    double anderson_darling = 0.0;  // A*^2 (modified)
    double anderson_darling_p = 0.0;
    bool normality_defined = false;
    bool anderson_darling_defined = false;
};

struct StatsOptions {
    bool sorted = true;  // also compute the quantiles and Anderson-Darling (O(n log n), a copy)
};

// Two passes over the data: min, max and a compensated mean; then the central moments from the
// deviations (scaled by the largest deviation so that nothing overflows), with the mean corrected
// by the mean deviation (the "corrected two-pass" algorithm).
ChannelStats compute_stats(Samples data, const StatsOptions& options = {});
// The same, with the finite values of `data` already sorted (sorted_finite(data)), so that a
// caller that also wants a histogram sorts once.
ChannelStats compute_stats(Samples data, Samples sorted, const StatsOptions& options = {});

// Sample quantile (type 7) of already sorted finite data; p in [0, 1]. 0 for empty data.
double quantile_sorted(Samples sorted, double p);

// The finite values of `data`, sorted ascending.
std::vector<double> sorted_finite(Samples data);
// The same for float32 samples, kept as floats (half the memory; each reads back exactly).
std::vector<float> sorted_finite_f32(std::span<const float> data);

struct AndersonDarling {
    double statistic = 0.0;  // modified A*^2 = A^2 (1 + 0.75/n + 2.25/n^2)
    double p = 0.0;          // D'Agostino & Stephens (1986) p-value approximation, in [0, 1]
};

// Anderson-Darling test of normality with the mean and standard deviation estimated from the
// same data. `sorted` ascending and finite, stddev > 0; {0, 1} when sorted.size() < 8.
AndersonDarling anderson_darling_normal(Samples sorted, double mean, double stddev);

// ---------------------------------------------------------------------------------------------
// Histogram

enum class BinRule {
    FreedmanDiaconis,  // h = 2 IQR n^(-1/3), the default
    Scott,             // h = 3.49 s n^(-1/3): the automatic fallback when the IQR is 0
    Sturges,           // k = ceil(log2 n) + 1 bins (by request)
    Fixed,             // the requested bin count
    Single,            // one bin: constant data or a single value
};
const char* to_string(BinRule r) noexcept;

struct HistogramOptions {
    int bins = 0;  // > 0: exactly this many equal bins over [min, max]; 0: automatic
    BinRule rule = BinRule::FreedmanDiaconis;  // the automatic rule: FreedmanDiaconis, Scott or
                                               // Sturges (others mean FreedmanDiaconis)
    int max_bins = 1000;                       // automatic rules are capped here (`capped` says so)
    // Automatic rules only: when every value sits on a grid of step q (text logs print a fixed
    // number of decimals, e.g. 0.001 m/s^2), round the width up to a whole number of steps and
    // centre the grid values in their bins, so that no bin is empty just for falling between
    // two printable values.
    bool snap_to_quantum = true;
};

struct Histogram {
    BinRule rule = BinRule::Single;  // the rule actually used
    std::string note;                // why a fallback or cap happened (empty otherwise)
    bool capped = false;
    std::size_t count = 0;  // finite values binned (non-finite ones are skipped)
    double lo = 0.0;        // left edge of bin 0
    double width = 0.0;     // bin width (> 0 unless count == 0)
    std::vector<std::uint64_t> counts;
    // Expected counts of a normal with the sample mean and standard deviation:
    // count * (Phi((right - mean) / s) - Phi((left - mean) / s)). If s is 0, all in the bin
    // holding the mean.
    std::vector<double> normal_expected;
    double mean = 0.0;
    double stddev = 0.0;
    double quantum = 0.0;  // the grid step q the bins were snapped to; 0 if none

    std::size_t bins() const noexcept { return counts.size(); }
    double edge(std::size_t i) const noexcept { return lo + width * static_cast<double>(i); }
    double centre(std::size_t i) const noexcept { return edge(i) + 0.5 * width; }
};

// Bins cover [min, max] (snapped: [min - q/2, min - q/2 + bins * width]); a value equal to the
// right edge goes in the last bin. For a single value or constant
// data c: one bin of width max(|c| * 1e-6, 1e-12) centred on c. Empty data: no bins.
Histogram make_histogram(std::span<const double> data, const HistogramOptions& options = {});
// The same from already sorted finite values (sorted_finite(data)).
Histogram make_histogram_sorted(Samples sorted, const HistogramOptions& options = {});
// A fixed number of bins (options.bins > 0) over data whose count, mean, stddev, min and max are
// known already (the live view keeps them per block): one pass, the bins only. Falls back to
// make_histogram when options.bins is not set or the known range is empty.
Histogram make_histogram(std::span<const double> data, const HistogramOptions& options,
                         const ChannelStats& known);

// The same binning in parts: values added in any number of calls (the live view spreads an
// hour's histogram over a few display ticks), finish() gives what make_histogram gives for all
// of them. valid() is false where the known range is empty (make_histogram falls back then).
class FixedBinner {
  public:
    FixedBinner(int bins, const ChannelStats& known);
    bool valid() const noexcept { return !h_.counts.empty(); }
    void add(std::span<const double> values);
    Histogram finish() const;

  private:
    Histogram h_;
    ChannelStats known_;
    double inv_w_ = 0.0;
};

// Freedman-Diaconis bin width 2 IQR / cbrt(n) (exposed for tests and UI hints).
double freedman_diaconis_width(double iqr, std::size_t n);

// ---------------------------------------------------------------------------------------------
// Stationary session: attitude and field magnitudes implied by the mean specific force and field.

struct Tilt {
    double roll = 0.0;   // rad, rotation about body x
    double pitch = 0.0;  // rad, rotation about body y (nose up positive)
};

// The VN-100 body frame is x forward, y right, z down; at rest the accelerometer reads the
// negative of gravity in the body frame, f = -R_nb^T g_n, i.e. a level unit reads (0, 0, -g).
// For 3-2-1 Euler angles that gives f = g (sin(pitch), -sin(roll) cos(pitch), -cos(roll)
// cos(pitch)), so roll = atan2(-f_y, -f_z) and pitch = atan2(f_x, sqrt(f_y^2 + f_z^2)).
// The zero vector gives {0, 0}.
Tilt tilt_from_specific_force(const Eigen::Vector3d& f);

struct StationarySummary {
    Eigen::Vector3d mean_specific_force = Eigen::Vector3d::Zero();  // m/s^2
    Eigen::Vector3d mean_field = Eigen::Vector3d::Zero();           // T
    Tilt tilt;                                                      // from the mean specific force
    double gravity = 0.0;                                           // |mean specific force|, m/s^2
    double field = 0.0;                                             // |mean magnetic field|, T
    std::size_t accel_samples = 0;  // samples with all three accelerometer axes finite
    std::size_t mag_samples = 0;    // samples with all three magnetometer axes finite
    bool accel_defined = false;     // accel_samples > 0
    bool mag_defined = false;       // mag_samples > 0
};

// Means over the samples whose three axes are all finite (the spans of one sensor must have the
// same length; a shorter span limits the count). Either sensor may be absent (empty spans).
StationarySummary stationary_summary(Samples ax, Samples ay, Samples az, Samples mx, Samples my,
                                     Samples mz);

}  // namespace imuwb::analysis
