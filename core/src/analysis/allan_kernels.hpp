#pragma once
// Private to imuwb_analysis: the per-tau sums of the Allan family and the shared work meter that
// carries progress and cancellation across the worker threads of compute_allan.
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/uncertainty.hpp"
#include "imuwb/common/huge_pages.hpp"
#include "imuwb/common/progress.hpp"

namespace imuwb::analysis::detail {

// Work shared by the threads of one run.
struct SharedWork {
    std::atomic<bool> cancel{false};
    std::atomic<std::int64_t> done{0};
    std::int64_t total = 1;  // expected number of terms of the whole run (for the fraction)
};

// One per thread. Only the calling thread's meter holds the ProgressFn, so the user callback is
// never called concurrently.
class WorkMeter {
  public:
    static constexpr std::int64_t kTick = 1 << 20;  // terms between two progress checks

    WorkMeter(SharedWork& work, const ProgressFn* progress) : work_(work), progress_(progress) {}

    // Records `terms` more terms done; false once the run is cancelled.
    bool add(std::int64_t terms) {
        pending_ += terms;
        if (pending_ < kTick) return !work_.cancel.load(std::memory_order_relaxed);
        return flush();
    }
    // Publishes the pending count and asks the callback (calling thread only).
    bool flush();

  private:
    SharedWork& work_;
    const ProgressFn* progress_;
    std::int64_t pending_ = 0;
};

// Sum over all terms of the squared difference that defines `e` at averaging factor m
// (MDEV/TDEV: the squared sum of m second differences), on phase points x. Accumulated in
// double over blocks of kBlock terms and in long double across blocks. false when cancelled.
// Preconditions: term_count(e, m, x.size()) >= 1.
inline constexpr std::int64_t kBlock = 4096;
bool sum_squares(Estimator e, std::span<const double> x, std::int64_t m, WorkMeter& meter,
                 long double& sum);

// OADEV's sums at several averaging factors in one pass over x: block by block (kBlock terms),
// every factor's terms of a block while that stretch of x (kBlock + 2m points) is in cache, with
// the lanes and order of sum_squares, so each sum is bitwise the one sum_squares gives. Meant for
// factors up to kBatchMaxM (the stretch fits a core's L2): a day at 200 Hz reads its 138 MB
// phase array once for them instead of once per factor. false when cancelled.
inline constexpr std::int64_t kBatchMaxM = 8192;
bool sum_oadev_batch(std::span<const double> x, std::span<const std::int64_t> m, WorkMeter& meter,
                     std::span<long double> sums);

// Variance from the sum of squares: divides by the estimator's normalisation.
double variance_from_sum(Estimator e, long double sum, std::int64_t n, std::int64_t m, double tau);

// A large array of doubles (uninitialised), on huge pages when large: on this project's VMs
// first-touch 4 KiB page faults cost more than a pass of OADEV (common/huge_pages.hpp).
using BigBuffer = HugeArray<double>;

// Sum of v: four double lanes per block of kBlock values, long double across blocks.
long double accurate_sum(std::span<const double> v);
long double accurate_sum(std::span<const float> v);

// The phase points of to_phase() written to out (out.size() == phase_count(input, n)).
void fill_phase(Samples data, InputKind input, double tau0, std::span<double> out);

// Noise identification for the taus of one run (allan_confidence.cpp). For speed it calls
// identify_noise_lag1 on at most kIdBlocks points (the central part of the record), and for
// rate input at m >= 128 on a pyramid of block means of 2^j samples, with m rounded to a
// multiple of 2^j = 2^floor(log2(m / 64)) (within 1/128 of m; exact for powers of two).
class NoiseIdentifier {
  public:
    static constexpr std::int64_t kIdBlocks = 1 << 14;

    NoiseIdentifier(Samples data, InputKind input, int dmax)
        : data_(data), input_(input), dmax_(dmax) {}
    // Builds the pyramid levels needed up to max_m (rate input). Throws std::bad_alloc.
    void prepare(std::int64_t max_m);
    // Thread-safe after prepare().
    NoiseId identify(std::int64_t m) const;
    // Number of values identify(m) reads (for progress).
    std::int64_t cost(std::int64_t m) const;

  private:
    Samples level_for(std::int64_t m, std::int64_t& m_eff) const;

    Samples data_;
    InputKind input_;
    int dmax_;
    std::vector<BigBuffer> levels_;  // levels_[j - 1]: means of blocks of 2^j samples
};

}  // namespace imuwb::analysis::detail
