// compute_allan: validation, the tau grid, the per-tau sums over worker threads, then noise
// identification, edf and confidence intervals (uncertainty.hpp).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "allan_kernels.hpp"
#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/uncertainty.hpp"

namespace imuwb::analysis {
namespace {

using detail::SharedWork;
using detail::WorkMeter;

const char* input_name(InputKind k) {
    return k == InputKind::Rate ? "rate" : "phase";
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

int thread_count(const AllanOptions& o, std::size_t tasks, std::int64_t work) {
    int t = o.threads;
    if (t <= 0) t = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 2);
    if (work < (1 << 18)) t = 1;  // thread start-up would cost more than it saves
    return std::max(1, std::min<int>(t, static_cast<int>(std::min<std::size_t>(tasks, 64))));
}

// Runs task(i, meter) for i in [0, count) over `threads` threads taking tasks in turn from a
// shared counter. Each task runs on one thread only, so results do not depend on the thread
// count. The calling thread reports progress, also while it waits for the others. Returns false
// when cancelled; sets `failed` when a task or the progress callback threw (all threads are
// joined first, nothing escapes).
template <class Task>
bool parallel_for(int threads, std::size_t count, SharedWork& work, const ProgressFn& progress,
                  const Task& task, std::string& failed) {
    std::atomic<std::size_t> next{0};
    std::atomic<int> running{0};
    std::atomic<int> threw{0};  // 1 out of memory, 2 another exception
    auto guarded = [&](auto&& fn) {
        try {
            fn();
        } catch (const std::bad_alloc&) {
            threw.store(1);
            work.cancel.store(true);
        } catch (...) {
            threw.store(2);
            work.cancel.store(true);
        }
    };
    auto body = [&](WorkMeter& meter) {
        guarded([&] {
            for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
                if (work.cancel.load(std::memory_order_relaxed) || !task(i, meter)) break;
            }
            meter.flush();
        });
    };
    std::vector<std::thread> helpers;
    helpers.reserve(static_cast<std::size_t>(std::max(0, threads - 1)));
    for (int t = 1; t < threads; ++t) {
        try {
            running.fetch_add(1);
            helpers.emplace_back([&] {
                WorkMeter meter(work, nullptr);
                body(meter);
                running.fetch_sub(1);
            });
        } catch (...) {
            running.fetch_sub(1);  // no more threads: the others do the work
            break;
        }
    }
    WorkMeter meter(work, &progress);
    body(meter);
    while (running.load() > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        guarded([&] { meter.flush(); });
    }
    for (auto& h : helpers)
        h.join();
    if (threw.load() == 1) failed = "out of memory while computing the deviations";
    if (threw.load() == 2) failed = "the computation stopped on an exception (progress callback?)";
    return !work.cancel.load();
}

AllanResult fail(AllanResult r, Status s, std::string message) {
    r.status = s;
    r.message = std::move(message);
    r.points.clear();
    return r;
}

// The smallest input length that yields at least one averaging factor.
std::size_t min_samples(Estimator e, InputKind input, bool extend) {
    for (std::size_t n = 1; n < 1000; ++n)
        if (max_factor(e, phase_count(input, n), extend) >= 1) return n;
    return 1000;
}

// What identify_noise_b1 needs at one tau, from the phase points.
struct B1Stats {
    bool have = false;
    std::int64_t M = 0;  // frequency averages
    double b1 = 0.0;     // var(averages) / OAVAR
    double rn = NAN;     // MVAR / OAVAR
};

// True where the lag-1 method will have fewer than kLag1MinPoints points (noise_id.cpp's count).
bool few_for_lag1(InputKind input, std::size_t n, std::int64_t m) {
    const auto um = static_cast<std::size_t>(m);
    if (input == InputKind::Rate) return n / um < kLag1MinPoints;
    return n == 0 || (n - 1) / um + 1 < kLag1MinPoints;
}

// B1 and R(n) at m on phase points x (the tau's factor cancels in both ratios); R(n) only where
// identify_noise_b1 with `dmax` reads it (rn stays NaN elsewhere). false only when cancelled;
// out.have stays false where OAVAR is undefined or zero. `oadev_sum`: OADEV's sum of squares at m
// when the run has it already (the run's estimator is OADEV), else computed here.
bool b1_stats(std::span<const double> x, std::int64_t m, int dmax, WorkMeter& meter, B1Stats& out,
              const long double* oadev_sum = nullptr) {
    const auto np = static_cast<std::int64_t>(x.size());
    const std::int64_t M = (np - 1) / m;
    const std::int64_t n_avar = term_count(Estimator::OADEV, m, np);
    if (M < 2 || n_avar < 1) return true;
    long double sum = 0.0L;
    if (oadev_sum)
        sum = *oadev_sum;
    else if (!detail::sum_squares(Estimator::OADEV, x, m, meter, sum))
        return false;
    const double tau = static_cast<double>(m);
    const double avar = detail::variance_from_sum(Estimator::OADEV, sum, n_avar, m, tau);
    if (!(avar > 0) || !std::isfinite(avar)) return true;
    // Variance of the M frequency averages (x[(k+1)m] - x[km]) / tau, two passes.
    long double mean = 0.0L;
    for (std::int64_t k = 0; k < M; ++k)
        mean += x[static_cast<std::size_t>((k + 1) * m)] - x[static_cast<std::size_t>(k * m)];
    mean /= static_cast<long double>(M);
    long double ss = 0.0L;
    for (std::int64_t k = 0; k < M; ++k) {
        const long double d =
            x[static_cast<std::size_t>((k + 1) * m)] - x[static_cast<std::size_t>(k * m)] - mean;
        ss += d * d;
    }
    const double var = static_cast<double>(ss / static_cast<long double>(M - 1)) / (tau * tau);
    out.M = M;
    out.b1 = var / avar;
    out.have = true;
    const std::int64_t n_mvar = term_count(Estimator::MDEV, m, np);
    // R(n) only where B1 will read it (phase noise); elsewhere its MVAR pass is counted as done.
    if (n_mvar >= 1 && !b1_needs_rn(out.b1, M, m, dmax)) return meter.add(n_mvar + m);
    if (n_mvar >= 1) {
        long double msum = 0.0L;
        if (!detail::sum_squares(Estimator::MDEV, x, m, meter, msum)) return false;
        out.rn = detail::variance_from_sum(Estimator::MDEV, msum, n_mvar, m, tau) / avar;
    }
    return true;
}

}  // namespace

AllanResult compute_allan(Samples data, const AllanOptions& o, const ProgressFn& progress) {
    AllanResult r;
    r.estimator = o.estimator;
    r.tau0 = o.tau0;
    r.samples = data.size();
    r.ci_level = o.confidence ? o.ci_level : 0.0;
    const char* est = to_string(o.estimator);

    if (!(std::isfinite(o.tau0) && o.tau0 > 0.0))
        return fail(r, Status::Error,
                    "tau0 (the sample period) must be a positive finite number of seconds, got " +
                        fmt(o.tau0));
    if (o.confidence && !(o.ci_level > 0.0 && o.ci_level < 1.0))
        return fail(
            r, Status::Error,
            "ci_level must be a two-sided confidence level in (0, 1), got " + fmt(o.ci_level));
    const std::size_t bad = data.visit([](auto d) {
        for (std::size_t i = 0; i < d.size(); ++i)
            if (!std::isfinite(d[i])) return i;
        return d.size();
    });
    if (const std::size_t i = bad; i < data.size()) {
        return fail(r, Status::Error,
                    std::string(std::isnan(data[i]) ? "NaN" : "infinite value") + " in the " +
                        input_name(o.input) + " input at index " + std::to_string(i) + " (of " +
                        std::to_string(data.size()) +
                        " samples); the Allan estimators need finite samples");
    }
    const std::int64_t np = phase_count(o.input, data.size());
    if (o.grid.kind == TauGrid::Kind::Explicit) {
        for (const std::int64_t m : o.grid.m) {
            if (term_count(o.estimator, m, np) < 1)
                return fail(r, Status::Error,
                            "averaging factor m = " + std::to_string(m) + " is not valid for " +
                                est + " on " + std::to_string(data.size()) + " " +
                                input_name(o.input) +
                                " samples (it needs 1 <= m and at least one term; largest m: " +
                                std::to_string(max_factor(o.estimator, np, true)) + ")");
        }
    }
    std::vector<std::int64_t> factors;
    try {
        factors = tau_factors(o.grid, o.estimator, o.input, data.size());
    } catch (const std::bad_alloc&) {
        return fail(r, Status::Error, "out of memory building the tau grid");
    }
    if (factors.empty()) {
        if (o.grid.kind == TauGrid::Kind::Explicit)
            return fail(r, Status::Error, "the explicit tau grid holds no averaging factor");
        if (o.grid.kind == TauGrid::Kind::Dense && o.grid.dense_count < 1)
            return fail(r, Status::Error,
                        "dense_count must be >= 1, got " + std::to_string(o.grid.dense_count));
        return fail(
            r, Status::Error,
            "too few samples for " + std::string(est) + ": " + std::to_string(data.size()) + " " +
                input_name(o.input) + " samples give no averaging factor (needs at least " +
                std::to_string(min_samples(o.estimator, o.input, o.grid.extend_to_n2)) + ")");
    }

    std::vector<AllanPoint> points(factors.size());
    std::vector<B1Stats> b1(factors.size());
    SharedWork work;
    std::int64_t dev_work = 0;
    for (std::size_t i = 0; i < factors.size(); ++i) {
        points[i].m = factors[i];
        points[i].n = term_count(o.estimator, factors[i], np);
        points[i].tau = static_cast<double>(factors[i]) * o.tau0;
        dev_work += points[i].n;
        // B1's MDEV pass, and its OADEV pass unless the run's own sum is OADEV's
        if (o.confidence && few_for_lag1(o.input, data.size(), factors[i]))
            dev_work += (o.estimator == Estimator::OADEV ? 1 : 2) * np;
    }
    detail::NoiseIdentifier identifier(data, o.input, noise_id_dmax(o.estimator));
    std::int64_t id_work = 0;
    if (o.confidence)
        for (const std::int64_t m : factors)
            id_work += identifier.cost(m);
    work.total = std::max<std::int64_t>(1, dev_work + id_work);
    std::string failed;

    try {
        // 1. Deviations (the phase array lives only for this step: memory = input + phase).
        {
            detail::BigBuffer phase(static_cast<std::size_t>(np));
            detail::fill_phase(data, o.input, o.tau0, phase.span());
            const std::span<const double> x = std::as_const(phase).span();
            auto finish = [&](std::size_t i, long double sum, WorkMeter& meter) {
                AllanPoint& p = points[i];
                const double var = detail::variance_from_sum(o.estimator, sum, p.n, p.m, p.tau);
                p.dev = std::sqrt(std::max(0.0, var));
                if (o.estimator == Estimator::TDEV) p.dev *= p.tau / std::sqrt(3.0);
                if (o.confidence && few_for_lag1(o.input, data.size(), p.m))
                    return b1_stats(x, p.m, noise_id_dmax(o.estimator), meter, b1[i],
                                    o.estimator == Estimator::OADEV ? &sum : nullptr);
                return true;
            };
            const int threads = thread_count(o, factors.size(), dev_work);
            // OADEV's short factors in `threads` batches, each one pass over x for all of its
            // factors (dealt in turn, so the batches cost alike); its long ones in batches of
            // kLongBatch neighbours, which share the x[k] stream (two streams a factor from
            // memory instead of three); every other estimator's factor alone.
            constexpr std::size_t kLongBatch = 6;
            std::vector<std::vector<std::size_t>> batches;
            std::vector<std::size_t> single;
            std::vector<std::size_t> longs;
            for (std::size_t i = 0; i < factors.size(); ++i) {
                if (o.estimator != Estimator::OADEV) {
                    single.push_back(i);
                } else if (factors[i] <= detail::kBatchMaxM) {
                    if (batches.empty()) batches.resize(static_cast<std::size_t>(threads));
                    batches[i % batches.size()].push_back(i);
                } else {
                    longs.push_back(i);
                }
            }
            std::erase_if(batches, [](const auto& b) { return b.empty(); });
            for (std::size_t k = 0; k < longs.size(); k += kLongBatch)
                batches.emplace_back(longs.begin() + static_cast<std::ptrdiff_t>(k),
                                     longs.begin() + static_cast<std::ptrdiff_t>(
                                                         std::min(longs.size(), k + kLongBatch)));
            auto task = [&](std::size_t t, WorkMeter& meter) {
                if (t < batches.size()) {
                    const auto& batch = batches[t];
                    std::vector<std::int64_t> ms;
                    for (const std::size_t i : batch)
                        ms.push_back(points[i].m);
                    std::vector<long double> sums(batch.size());
                    if (!detail::sum_oadev_batch(x, ms, meter, sums)) return false;
                    for (std::size_t j = 0; j < batch.size(); ++j)
                        if (!finish(batch[j], sums[j], meter)) return false;
                    return true;
                }
                const std::size_t i = single[t - batches.size()];
                long double sum = 0.0L;
                if (!detail::sum_squares(o.estimator, x, points[i].m, meter, sum)) return false;
                return finish(i, sum, meter);
            };
            if (!parallel_for(threads, batches.size() + single.size(), work, progress, task,
                              failed))
                return failed.empty() ? fail(r, Status::Cancelled, "cancelled")
                                      : fail(r, Status::Error, failed);
        }
        if (o.confidence) {
            // 2. Noise identification per tau on the original series.
            // (after the phase array is freed: memory = input + the block-mean pyramid <= 2x)
            identifier.prepare(factors.back());
            std::vector<NoiseId> ids(factors.size());
            auto task = [&](std::size_t i, WorkMeter& meter) {
                ids[i] = identifier.identify(points[i].m);
                return meter.add(identifier.cost(points[i].m));
            };
            const int threads = thread_count(o, factors.size(), id_work);
            if (!parallel_for(threads, factors.size(), work, progress, task, failed))
                return failed.empty() ? fail(r, Status::Cancelled, "cancelled")
                                      : fail(r, Status::Error, failed);
            // 3. Unidentified taus (too few points) take the alpha of the previous tau; before
            // the first identified one, the first identified alpha; white FM (0) if none is.
            int fallback = 0;
            for (const NoiseId& id : ids) {
                if (id.known) {
                    fallback = id.alpha;
                    break;
                }
            }
            // Rate input (an IMU's rate): the dominant noise of a sum of power laws can only
            // redden as tau grows (each redder term's sigma^2 rises faster with tau), so a B1
            // call on a few averages is held at or below the alpha the lag-1 method found at
            // the longest tau it could. A phase noise called there by chance would otherwise
            // get an edf many times too large. Phase input follows Stable32 exactly.
            std::optional<int> last_lag1;
            for (std::size_t i = 0; i < points.size(); ++i) {
                AllanPoint& p = points[i];
                p.noise_id = AllanPoint::NoiseIdMethod::Lag1;
                if (ids[i].known) last_lag1 = ids[i].alpha;
                if (!ids[i].known && b1[i].have) {
                    ids[i] = identify_noise_b1(b1[i].b1, b1[i].M, b1[i].rn, p.m,
                                               noise_id_dmax(o.estimator));
                    p.noise_id = AllanPoint::NoiseIdMethod::B1;
                    if (ids[i].known && o.input == InputKind::Rate && last_lag1)
                        ids[i].alpha = std::min(ids[i].alpha, *last_lag1);
                }
                if (!ids[i].known) p.noise_id = AllanPoint::NoiseIdMethod::Assumed;
                if (ids[i].known) fallback = ids[i].alpha;
                p.alpha = ids[i].known ? ids[i].alpha : fallback;
                p.alpha_known = ids[i].known;
                p.edf = estimator_edf(o.estimator, p.alpha, p.m, np, o.tau0);
                const ConfidenceInterval ci = confidence_interval(p.dev, p.edf, o.ci_level);
                p.lo = ci.lo;
                p.hi = ci.hi;
            }
        }
    } catch (const std::bad_alloc&) {
        return fail(r, Status::Error,
                    "out of memory: " + std::to_string(data.size()) + " samples need " +
                        std::to_string(static_cast<double>(np) * 8.0 / 1e6) +
                        " MB of phase points");
    }
    r.points = std::move(points);
    r.status = Status::Ok;
    try {
        report_progress(progress, 1.0);  // the answer is complete: a false here changes nothing
    } catch (...) {
    }
    return r;
}

}  // namespace imuwb::analysis
