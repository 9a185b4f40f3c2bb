#pragma once
// The Allan family of stability estimators (allan-variance.md).
//
// Rate input y[0..N-1] at period tau0 is integrated to N+1 phase points with a leading zero,
// after removing the mean of y. Phase input is used as given.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/common/progress.hpp"
#include "imuwb/common/samples.hpp"

namespace imuwb::analysis {

enum class Estimator { OADEV, ADEV, MDEV, TDEV, HDEV, OHDEV, TOTDEV };
enum class InputKind { Rate, Phase };

const char* to_string(Estimator e) noexcept;
// Accepts "oadev", "adev", "mdev", "tdev", "hdev", "ohdev", "totdev" (any case).
bool parse_estimator(std::string_view name, Estimator& out) noexcept;

struct TauGrid {
    enum class Kind { Octave, Decade, Dense, All, Explicit };
    Kind kind = Kind::Octave;
    int dense_count = 100;        // Dense: number of log-spaced m before duplicates are removed
    std::vector<std::int64_t> m;  // Explicit: averaging factors (tau = m * tau0)
    bool extend_to_n2 = false;    // false: Stable32 limits (OADEV m <= N/4, ...); true: n >= 2
};

struct AllanOptions {
    Estimator estimator = Estimator::OADEV;
    InputKind input = InputKind::Rate;
    double tau0 = 1.0;  // sample period in seconds (1 / rate)
    TauGrid grid;
    bool confidence = true;            // noise identification, edf and intervals per tau
    double ci_level = 0.682689492137;  // two-sided confidence level
    int threads = 0;                   // worker threads; 0 = min(2, hardware). Results do not
                                       // depend on it (each tau is summed by one thread).
};

struct AllanPoint {
    double tau = 0.0;    // s
    std::int64_t m = 0;  // averaging factor
    std::int64_t n = 0;  // number of terms in the sum
    double dev = 0.0;    // deviation, in the input's unit (rate input) or unit/s (phase input)
    int alpha = 0;       // identified power-law noise exponent (S_y ~ f^alpha); 0 if unknown
    bool alpha_known = false;  // false when nothing identified it (then alpha is a fallback)
    // How alpha was found: the lag-1 autocorrelation (>= 30 points at this m), the B1 ratio
    // with R(n) (fewer points, as Stable32), or taken from the previous tau (Assumed).
    enum class NoiseIdMethod { None, Lag1, B1, Assumed };
    NoiseIdMethod noise_id = NoiseIdMethod::None;
    double edf = 0.0;  // equivalent degrees of freedom
    double lo = 0.0;   // lower bound of the confidence interval
    double hi = 0.0;   // upper bound
};

struct AllanResult {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok
    Estimator estimator = Estimator::OADEV;
    double tau0 = 1.0;
    std::size_t samples = 0;  // input samples used
    double ci_level = 0.0;
    std::vector<AllanPoint> points;  // ascending tau; empty unless status == Ok
};

// The averaging factors a grid yields for `n_samples` inputs under the estimator's limits
// (max_factor below), ascending and unique:
//   Octave 1, 2, 4, ...; Decade 1, 2, 4, 10, 20, 40, 100, ...; All 1..max;
//   Dense: MATLAB's unique(ceil(logspace(0, log10(2^floor(log2(M/2))), dense_count))) with
//     M = n_phase - 1 (= N for rate input), reproduced literally (its top can be 2^p + 1 when
//     10^log10(2^p) rounds up), then cut at max;
//   Explicit: grid.m sorted and deduplicated, keeping every m where the estimator has at least
//     one term (no Stable32 cap: an explicit request is honoured; compute_allan reports an
//     Error for an m that has no term).
std::vector<std::int64_t> tau_factors(const TauGrid& grid, Estimator e, InputKind input,
                                      std::size_t n_samples);

// Computes the estimator at every averaging factor of the grid.
//  - Status::Error (with a message naming the problem and, for NaN/inf, the first index) when
//    tau0 <= 0 or is not finite, the data hold a non-finite value, there are too few samples
//    for one tau, or ci_level is not in (0, 1) while confidence is on.
//  - Status::Cancelled (empty points) when `progress` returns false; it is called from the
//    calling thread only, about every 1e6 terms.
// The second differences are taken on phase with the mean rate (rate input) or the endpoint line
// (phase input) removed, which changes no estimator here mathematically and keeps x small; the
// sums are accumulated in double over blocks of 4096 terms and in long double across blocks.
// Work is split over threads by tau (each tau summed by one thread: results do not depend on
// the thread count). Memory: the input plus one phase array (N + 1 doubles), then, for the
// noise identification, the input plus a pyramid of block means (< N doubles).
// Confidence (options.confidence): per tau, alpha by identify_noise_lag1 (uncertainty.hpp) on
// at most 16384 blocks of m (the central part of the record) and, for rate input at m >= 128,
// on block means of 2^j samples with m rounded to a multiple of 2^j = 2^floor(log2(m / 64))
// (exact for octave grids); where that has fewer than 30 points, by identify_noise_b1 on the
// whole record (B1 with R(n), as Stable32: one OAVAR and one MVAR pass per such tau; for rate
// input held at or below the last lag-1 alpha, as the dominant noise can only redden); where
// neither identifies anything, the alpha of the previous tau (or of the first identified one;
// white FM, 0, if none is) with alpha_known = false; edf by estimator_edf, interval by
// confidence_interval at ci_level. Stable32's own tables agree (tests/data/stable32).
AllanResult compute_allan(Samples data, const AllanOptions& options,
                          const ProgressFn& progress = {});

// ---- Building blocks (used by compute_allan and the streaming view; exposed for tools/tests).

// Number of phase points for n_samples inputs: n + 1 for rate input (leading zero), n for phase.
std::int64_t phase_count(InputKind input, std::size_t n_samples) noexcept;

// Number of terms n of estimator e at averaging factor m given n_phase phase points; 0 when the
// estimator is undefined there (m < 1 or too few points). TOTDEV: n_phase - 2 for 1 <= m <=
// n_phase - 1. TDEV: as MDEV.
std::int64_t term_count(Estimator e, std::int64_t m, std::int64_t n_phase) noexcept;

// Largest averaging factor for n_phase phase points. With M = n_phase - 1 frequency intervals:
// Stable32 limits OADEV, MDEV, TDEV, HDEV, OHDEV m <= M/4, ADEV m <= M/5, TOTDEV m <= M/2;
// extend_to_n2: the largest m with term_count >= 2. 0 when there is none.
std::int64_t max_factor(Estimator e, std::int64_t n_phase, bool extend_to_n2) noexcept;

// Phase points from the input: rate y -> x[0] = 0, x[k] = tau0 * sum_{i<k} (y[i] - mean(y))
// (n + 1 points, summed in long double); phase -> x minus the line through its end points.
// No validation (compute_allan checks for non-finite values first).
std::vector<double> to_phase(Samples data, InputKind input, double tau0);

}  // namespace imuwb::analysis
