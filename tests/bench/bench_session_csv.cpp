// CSV import, streamed block by block (csv_rows.hpp):
//   BM_LoadCsv5h40Hz   a 5-hour 40 Hz CSV (720k rows, 10 columns, ~75 MB): rows/s, MB/s, and
//                      the peak RSS against the decoded samples (the file is never held whole).
//   BM_LoadText1e7     1e7 lines of one number in printf's %.9e (165 MB, the file allantools
//                      reads in docs/benchmarks.md's paired run), with the given rate: MB/s.
// Rates are of wall time (UseRealTime: the load uses two threads). Floor: `wc -l` of the same
// file reads it at page-cache speed (~5 GB/s here).
// Its own executable, so that the peak RSS is this load's and not another benchmark's.
// The file is generated in $TMPDIR (default /tmp) and removed afterwards.
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "imuwb/session/csv.hpp"

namespace {

std::filesystem::path bench_file(const char* name) {
    const char* t = std::getenv("TMPDIR");
    const auto dir =
        std::filesystem::path(t ? t : "/tmp") / ("imuwb_bench_csv_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::filesystem::path make_text(long rows) {
    const auto p = bench_file("white1e7.txt");
    std::ofstream out(p, std::ios::binary);
    std::uint64_t s = 88172645463325252ull;  // xorshift64: the same file every run
    char buf[64];
    for (long i = 0; i < rows; ++i) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        const double u = static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
        out.write(buf, std::snprintf(buf, sizeof buf, "%.9e\n", 3.4e-3 * u));
    }
    return p;
}

std::filesystem::path make_csv(long rows) {
    const auto p = bench_file("5h40Hz.csv");
    std::ofstream out(p, std::ios::binary);
    out << "time_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,mag_x,mag_y,mag_z\n";
    char buf[256];
    for (long i = 0; i < rows; ++i) {
        const double x = static_cast<double>(i);
        const int n =
            std::snprintf(buf, sizeof buf, "%.3f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f\n",
                          x * 0.025, 1e-3 * std::sin(x * 0.1), 1e-3 * std::cos(x * 0.1), 2e-4, 0.01,
                          -0.02, -9.80665, 2.1e-5, 0.4e-5, 4.3e-5);
        out.write(buf, n);
    }
    return p;
}

double peak_rss_bytes() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) * 1024.0;
}

void BM_LoadCsv5h40Hz(benchmark::State& state) {
    const long rows = 5L * 3600 * 40;
    const auto p = make_csv(rows);
    const double rss_before = peak_rss_bytes();
    std::size_t n = 0, bytes = 0;
    for (auto _ : state) {
        auto r = imuwb::session::load_csv(p);
        if (!r.ok()) {
            state.SkipWithError(r.message.c_str());
            break;
        }
        n = r.session.size();
        bytes = (r.session.channels.size() + 1) * n * sizeof(double);
        benchmark::DoNotOptimize(r.session.time_s.data());
    }
    state.counters["rows"] = static_cast<double>(n);
    state.counters["rows_per_s"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
    const double file_mb = static_cast<double>(std::filesystem::file_size(p)) / 1e6;
    state.counters["file_MB"] = file_mb;
    state.counters["MB_per_s"] =
        benchmark::Counter(file_mb, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["decoded_MB"] = static_cast<double>(bytes) / 1e6;
    state.counters["rss_growth_over_decoded"] =
        bytes ? (peak_rss_bytes() - rss_before) / static_cast<double>(bytes) : 0.0;
    std::filesystem::remove_all(p.parent_path());
}
BENCHMARK(BM_LoadCsv5h40Hz)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_LoadText1e7(benchmark::State& state) {
    const auto p = make_text(10'000'000);
    imuwb::session::CsvOptions opt;
    opt.rate_hz = 100;
    std::size_t n = 0;
    for (auto _ : state) {
        auto r = imuwb::session::load_csv(p, opt);
        if (!r.ok()) {
            state.SkipWithError(r.message.c_str());
            break;
        }
        n = r.session.size();
        benchmark::DoNotOptimize(r.session.channels.front().values.raw_data());
    }
    const double file_mb = static_cast<double>(std::filesystem::file_size(p)) / 1e6;
    state.counters["rows"] = static_cast<double>(n);
    state.counters["file_MB"] = file_mb;
    state.counters["MB_per_s"] =
        benchmark::Counter(file_mb, benchmark::Counter::kIsIterationInvariantRate);
    std::filesystem::remove_all(p.parent_path());
}
BENCHMARK(BM_LoadText1e7)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
