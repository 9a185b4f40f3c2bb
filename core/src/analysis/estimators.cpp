// The per-tau sums of the Allan family (NIST SP 1065 section 5; allan-variance.md section 2).
// All indices are 0-based on the phase points x[0..Np-1].
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "allan_kernels.hpp"

namespace imuwb::analysis::detail {

bool WorkMeter::flush() {
    const std::int64_t done = work_.done.fetch_add(pending_, std::memory_order_relaxed) + pending_;
    pending_ = 0;
    if (progress_ && !work_.cancel.load(std::memory_order_relaxed)) {
        const double f =
            std::min(1.0, static_cast<double>(done) /
                              static_cast<double>(std::max<std::int64_t>(1, work_.total)));
        if (!report_progress(*progress_, f)) work_.cancel.store(true, std::memory_order_relaxed);
    }
    return !work_.cancel.load(std::memory_order_relaxed);
}

namespace {

// Sum of term(k)^2 for k in [begin, end): four independent double lanes inside a block of
// kBlock terms (vectorisable, error bounded by the block length), long double across blocks.
template <class Term>
bool block_sum(std::int64_t begin, std::int64_t end, const Term& term, WorkMeter& meter,
               long double& out) {
    long double total = 0.0L;
    for (std::int64_t b = begin; b < end; b += kBlock) {
        const std::int64_t e = std::min(end, b + kBlock);
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        std::int64_t k = b;
        for (; k + 4 <= e; k += 4) {
            const double t0 = term(k), t1 = term(k + 1), t2 = term(k + 2), t3 = term(k + 3);
            s0 += t0 * t0;
            s1 += t1 * t1;
            s2 += t2 * t2;
            s3 += t3 * t3;
        }
        for (; k < e; ++k) {
            const double t = term(k);
            s0 += t * t;
        }
        total += static_cast<long double>((s0 + s1) + (s2 + s3));
        if (!meter.add(e - b)) return false;
    }
    out += total;
    return true;
}

// Overlapping second differences x[k+2m] - 2x[k+m] + x[k], k in [0, n).
bool sum_oadev(const double* x, std::int64_t n, std::int64_t m, WorkMeter& meter,
               long double& sum) {
    const double* a = x;
    const double* b = x + m;
    const double* c = x + 2 * m;
    return block_sum(
        0, n, [a, b, c](std::int64_t k) { return c[k] - 2.0 * b[k] + a[k]; }, meter, sum);
}

// Non-overlapping second differences at stride m.
bool sum_adev(const double* x, std::int64_t n, std::int64_t m, WorkMeter& meter, long double& sum) {
    return block_sum(
        0, n, [x, m](std::int64_t j) { return x[(j + 2) * m] - 2.0 * x[(j + 1) * m] + x[j * m]; },
        meter, sum);
}

// Overlapping third differences x[k+3m] - 3x[k+2m] + 3x[k+m] - x[k], k in [0, n).
bool sum_ohdev(const double* x, std::int64_t n, std::int64_t m, WorkMeter& meter,
               long double& sum) {
    const double* a = x;
    const double* b = x + m;
    const double* c = x + 2 * m;
    const double* d = x + 3 * m;
    return block_sum(
        0, n, [a, b, c, d](std::int64_t k) { return d[k] - 3.0 * c[k] + 3.0 * b[k] - a[k]; }, meter,
        sum);
}

// Non-overlapping third differences at stride m.
bool sum_hdev(const double* x, std::int64_t n, std::int64_t m, WorkMeter& meter, long double& sum) {
    return block_sum(
        0, n,
        [x, m](std::int64_t j) {
            return x[(j + 3) * m] - 3.0 * x[(j + 2) * m] + 3.0 * x[(j + 1) * m] - x[j * m];
        },
        meter, sum);
}

// MDEV: s_j = sum_{i=j}^{j+m-1} (x[i+2m] - 2x[i+m] + x[i]), j in [0, n), n = Np - 3m + 1, kept
// as a sliding sum (s_{j+1} = s_j + d_{j+m} - d_j) in long double.
bool sum_mdev(const double* x, std::int64_t n, std::int64_t m, WorkMeter& meter, long double& sum) {
    auto d = [x, m](std::int64_t i) { return x[i + 2 * m] - 2.0 * x[i + m] + x[i]; };
    long double s = 0.0L;
    for (std::int64_t i = 0; i < m; ++i) {
        s += d(i);
        if ((i & (kBlock - 1)) == kBlock - 1 && !meter.add(kBlock)) return false;
    }
    long double total = 0.0L;
    for (std::int64_t b = 0; b < n; b += kBlock) {
        const std::int64_t e = std::min(n, b + kBlock);
        double block = 0.0;
        for (std::int64_t j = b; j < e; ++j) {
            const double sj = static_cast<double>(s);
            block += sj * sj;
            if (j + 1 < n) s += static_cast<long double>(d(j + m)) - d(j);
        }
        total += block;
        if (!meter.add(e - b)) return false;
    }
    sum += total;
    return true;
}

// TOTDEV: OADEV terms centred on i = 1..Np-2 of the series reflected at both ends
// (SP 1065 5.2.11): x*[-j] = 2x[0] - x[j], x*[Np-1+j] = 2x[Np-1] - x[Np-1-j], j = 1..Np-2.
bool sum_totdev(const double* x, std::int64_t np, std::int64_t m, WorkMeter& meter,
                long double& sum) {
    const std::int64_t last = np - 1;
    auto xs = [x, last](std::int64_t j) {
        if (j < 0) return 2.0 * x[0] - x[-j];
        if (j > last) return 2.0 * x[last] - x[2 * last - j];
        return x[j];
    };
    auto edge = [&xs, x, m](std::int64_t i) { return xs(i - m) - 2.0 * x[i] + xs(i + m); };
    auto middle = [x, m](std::int64_t i) { return x[i + m] - 2.0 * x[i] + x[i - m]; };
    // Centres i in [1, last - 1]; the middle ones need no reflection: m <= i <= last - m.
    const std::int64_t lo = std::max<std::int64_t>(1, m);
    const std::int64_t hi = std::min<std::int64_t>(last - 1, last - m);  // inclusive
    if (lo > hi) return block_sum(1, last, edge, meter, sum);
    return block_sum(1, lo, edge, meter, sum) && block_sum(lo, hi + 1, middle, meter, sum) &&
           block_sum(hi + 1, last, edge, meter, sum);
}

}  // namespace

bool sum_squares(Estimator e, std::span<const double> x, std::int64_t m, WorkMeter& meter,
                 long double& sum) {
    const auto np = static_cast<std::int64_t>(x.size());
    const std::int64_t n = term_count(e, m, np);
    sum = 0.0L;
    if (n < 1) return true;
    switch (e) {
        case Estimator::OADEV:
            return sum_oadev(x.data(), n, m, meter, sum);
        case Estimator::ADEV:
            return sum_adev(x.data(), n, m, meter, sum);
        case Estimator::MDEV:
        case Estimator::TDEV:
            return sum_mdev(x.data(), n, m, meter, sum);
        case Estimator::HDEV:
            return sum_hdev(x.data(), n, m, meter, sum);
        case Estimator::OHDEV:
            return sum_ohdev(x.data(), n, m, meter, sum);
        case Estimator::TOTDEV:
            return sum_totdev(x.data(), np, m, meter, sum);
    }
    return true;
}

namespace {

// sum_oadev_batch's body, compiled twice: for the baseline x86-64 (SSE2: two lanes an
// instruction) and for AVX2 (four), chosen at run time. Each of the four sums adds its own terms
// in the same order either way, and neither build contracts to FMA, so both give the same bits.
[[gnu::always_inline]] inline bool oadev_batch_body(std::span<const double> x,
                                                    std::span<const std::int64_t> m,
                                                    WorkMeter& meter, std::span<long double> sums) {
    const auto np = static_cast<std::int64_t>(x.size());
    std::vector<std::int64_t> n(m.size());
    std::vector<long double> total(m.size(), 0.0L);
    std::int64_t longest = 0;
    for (std::size_t j = 0; j < m.size(); ++j) {
        n[j] = term_count(Estimator::OADEV, m[j], np);
        longest = std::max(longest, n[j]);
    }
    const double* a = x.data();
    for (std::int64_t b = 0; b < longest; b += kBlock) {
        for (std::size_t j = 0; j < m.size(); ++j) {
            if (b >= n[j]) continue;
            // block_sum's body for this factor's block, as sum_oadev runs it
            const double* mid = a + m[j];
            const double* far = a + 2 * m[j];
            const std::int64_t e = std::min(n[j], b + kBlock);
            double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
            std::int64_t k = b;
            for (; k + 4 <= e; k += 4) {
                const double t0 = far[k] - 2.0 * mid[k] + a[k];
                const double t1 = far[k + 1] - 2.0 * mid[k + 1] + a[k + 1];
                const double t2 = far[k + 2] - 2.0 * mid[k + 2] + a[k + 2];
                const double t3 = far[k + 3] - 2.0 * mid[k + 3] + a[k + 3];
                s0 += t0 * t0;
                s1 += t1 * t1;
                s2 += t2 * t2;
                s3 += t3 * t3;
            }
            for (; k < e; ++k) {
                const double t = far[k] - 2.0 * mid[k] + a[k];
                s0 += t * t;
            }
            total[j] += static_cast<long double>((s0 + s1) + (s2 + s3));
            if (!meter.add(e - b)) return false;
        }
    }
    for (std::size_t j = 0; j < m.size(); ++j) {
        sums[j] = 0.0L;
        if (n[j] >= 1) sums[j] += total[j];
    }
    return true;
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) bool oadev_batch_avx2(std::span<const double> x,
                                                      std::span<const std::int64_t> m,
                                                      WorkMeter& meter,
                                                      std::span<long double> sums) {
    return oadev_batch_body(x, m, meter, sums);
}
#endif

bool oadev_batch_base(std::span<const double> x, std::span<const std::int64_t> m, WorkMeter& meter,
                      std::span<long double> sums) {
    return oadev_batch_body(x, m, meter, sums);
}

}  // namespace

bool sum_oadev_batch(std::span<const double> x, std::span<const std::int64_t> m, WorkMeter& meter,
                     std::span<long double> sums) {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) return oadev_batch_avx2(x, m, meter, sums);
#endif
    return oadev_batch_base(x, m, meter, sums);
}

double variance_from_sum(Estimator e, long double sum, std::int64_t n, std::int64_t m, double tau) {
    const long double nn = static_cast<long double>(n);
    const long double t2 = static_cast<long double>(tau) * static_cast<long double>(tau);
    const long double mm = static_cast<long double>(m);
    switch (e) {
        case Estimator::OADEV:
        case Estimator::ADEV:
        case Estimator::TOTDEV:
            return static_cast<double>(sum / (2.0L * nn * t2));
        case Estimator::MDEV:
        case Estimator::TDEV:
            return static_cast<double>(sum / (2.0L * mm * mm * t2 * nn));
        case Estimator::HDEV:
        case Estimator::OHDEV:
            return static_cast<double>(sum / (6.0L * nn * t2));
    }
    return 0.0;
}

}  // namespace imuwb::analysis::detail
