// bench-libs: imuwb_session
// A full `imuwb analyze` of a 5-hour 40 Hz VN-100 session (720k samples x 9 channels) after
// loading: statistics, histograms, OADEV on the dense grid with intervals, noise parameters.
// Target (issue "Analysis engine"): < 0.5 s on this 2-core machine.
#include <sys/resource.h>

#include <random>

#include <benchmark/benchmark.h>

#include "five_hour_session.hpp"
#include "imuwb/pipeline/analyze.hpp"

namespace {

// CPU seconds of the whole process (every thread): comparable even when the machine is busy.
double process_cpu_s() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void BM_AnalyzeFiveHourSession(benchmark::State& state) {
    static const auto session = imuwb::bench::make_five_hour_session();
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
