// bench-libs: imuwb_session
// A full `imuwb analyze` of a 5-hour 40 Hz VN-100 session (720k samples x 9 channels) after
// loading: statistics, histograms, OADEV on the dense grid with intervals, noise parameters.
// Target (issue "Analysis engine"): < 0.5 s on this 2-core machine.
#include <sys/resource.h>

#include <random>

#include <benchmark/benchmark.h>

#include "imuwb/pipeline/analyze.hpp"

namespace {

imuwb::session::Session five_hour_session() {
    using imuwb::session::Quantity;
    constexpr double kRate = 40.0;
    constexpr std::size_t kN = 5 * 3600 * 40;
    imuwb::session::Session s;
    s.rate_hz = kRate;
    s.time_s.resize(kN);
    for (std::size_t i = 0; i < kN; ++i)
        s.time_s[i] = static_cast<double>(i) / kRate;
    std::mt19937_64 rng(42);
    struct Spec {
        const char* name;
        Quantity q;
        double mean, sigma;
    };
    const Spec specs[] = {{"gyro_x", Quantity::AngularRate, 1e-4, 4e-4},
                          {"gyro_y", Quantity::AngularRate, -2e-4, 4e-4},
                          {"gyro_z", Quantity::AngularRate, 3e-4, 4e-4},
                          {"accel_x", Quantity::SpecificForce, 0.1, 9e-3},
                          {"accel_y", Quantity::SpecificForce, -0.2, 9e-3},
                          {"accel_z", Quantity::SpecificForce, -9.8, 9e-3},
                          {"mag_x", Quantity::MagneticField, 2e-5, 1e-7},
                          {"mag_y", Quantity::MagneticField, -5e-6, 1e-7},
                          {"mag_z", Quantity::MagneticField, 4e-5, 1e-7}};
    for (const auto& sp : specs) {
        imuwb::session::Channel c{sp.name, sp.q, imuwb::session::si_unit(sp.q), {}};
        c.values.resize(kN);
        std::normal_distribution<double> d(sp.mean, sp.sigma);
        double walk = 0;  // a little rate random walk so that every term has something to fit
        for (auto& v : c.values) {
            walk += sp.sigma * 1e-3 * d(rng) / (std::abs(sp.mean) + sp.sigma);
            v = d(rng) + walk;
        }
        s.channels.push_back(std::move(c));
    }
    return s;
}

// CPU seconds of the whole process (every thread): comparable even when the machine is busy.
double process_cpu_s() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void BM_AnalyzeFiveHourSession(benchmark::State& state) {
    static const auto session = five_hour_session();
    imuwb::pipeline::AnalyzeOptions opt;
    opt.threads = static_cast<int>(state.range(0));
    const double cpu0 = process_cpu_s();
    for (auto _ : state) {
        auto r = imuwb::pipeline::analyze(session, opt);
        if (r.status != imuwb::Status::Ok) state.SkipWithError(r.message.c_str());
        benchmark::DoNotOptimize(r);
    }
    state.counters["samples"] = static_cast<double>(session.size());
    state.counters["channels"] = 9;
    state.counters["cpu_s_all_threads"] =
        (process_cpu_s() - cpu0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_AnalyzeFiveHourSession)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
