// bench-libs: imuwb_protocol
// Session format performance (printed figures are the acceptance criteria of the session issue):
//   BM_Load5h40Hz      loading a 5-hour 40 Hz session (720k lines)           target < 0.5 s
//   BM_Load24h200Hz    a 24-hour 200 Hz session (17.28M lines, ~2.4 GB)       target < 15 s,
//                      peak RSS < 1.5x the decoded samples. Opt-in: IMUWB_BENCH_24H=1
//   BM_Write800Hz      writing at 800 lines/s (real time, flushes included)   target < 2 % of a
//   core
// Files are generated in $TMPDIR (default /tmp) and removed afterwards.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <benchmark/benchmark.h>

#include "imuwb/protocol/checksum.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/session/writer.hpp"

namespace {

std::filesystem::path temp_dir() {
    const char* t = std::getenv("TMPDIR");
    auto d = std::filesystem::path(t ? t : "/tmp") /
             ("imuwb_bench_session_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

std::string ymr_line(long i) {
    char body[200];
    std::snprintf(body, sizeof body,
                  "VNYMR,%+08.3f,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09."
                  "701,%+010.6f,"
                  "+00.001122,-00.000551",
                  static_cast<double>(i % 360000) / 1000.0, static_cast<double>(i % 1000) * 1e-6);
    return imuwb::protocol::frame_ascii(body, imuwb::protocol::ChecksumMode::Xor8);
}

// Writes `lines` records at `rate_hz` host time (without waiting).
std::filesystem::path make_session(const std::string& name, long lines, double rate_hz) {
    const auto p = temp_dir() / name;
    if (std::filesystem::exists(p)) return p;
    imuwb::session::SessionWriter w;
    imuwb::session::WriterOptions o;
    o.sync = false;
    w.open(p, {}, o);
    const double step = 1e9 / rate_hz;
    // 1000 distinct lines, reused: the writer's cost does not depend on the text.
    std::vector<std::string> pool;
    for (long k = 0; k < 1000; ++k)
        pool.push_back(ymr_line(k));
    for (long i = 0; i < lines; ++i)
        w.write_line(static_cast<std::int64_t>(1e12 + static_cast<double>(i) * step),
                     pool[static_cast<std::size_t>(i % 1000)]);
    w.close();
    return p;
}

double peak_rss_bytes() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) * 1024.0;
}

double cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

void load(benchmark::State& state, const std::filesystem::path& p) {
    std::size_t n = 0, bytes = 0;
    for (auto _ : state) {
        auto r = imuwb::session::load_session(p);
        if (!r.ok()) {
            state.SkipWithError(r.message.c_str());
            return;
        }
        n = r.session.size();
        bytes = (r.session.channels.size() + 1) * n * sizeof(double);
        benchmark::DoNotOptimize(r.session.time_s.data());
    }
    state.counters["samples"] = static_cast<double>(n);
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(p)) / 1e6;
    state.counters["decoded_MB"] = static_cast<double>(bytes) / 1e6;
    state.counters["peak_rss_MB"] = peak_rss_bytes() / 1e6;
    state.counters["rss_over_decoded"] = peak_rss_bytes() / static_cast<double>(bytes);
}

void BM_Load5h40Hz(benchmark::State& state) {
    const auto p = make_session("5h40Hz.imuwb", 5L * 3600 * 40, 40.0);
    load(state, p);
}
BENCHMARK(BM_Load5h40Hz)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Load24h200Hz(benchmark::State& state) {
    if (!std::getenv("IMUWB_BENCH_24H")) {
        state.SkipWithError("opt-in: set IMUWB_BENCH_24H=1 (writes a ~2.4 GB file to $TMPDIR)");
        for (auto _ : state) {
        }
        return;
    }
    const auto p = make_session("24h200Hz.imuwb", 24L * 3600 * 200, 200.0);
    load(state, p);
    std::filesystem::remove(p);
}
BENCHMARK(BM_Load24h200Hz)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Write800Hz(benchmark::State& state) {
    const auto p = temp_dir() / "write800.imuwb";
    const std::string line = ymr_line(7);
    double cpu = 0, wall = 0;
    long lines = 0;
    for (auto _ : state) {
        imuwb::session::SessionWriter w;
        imuwb::session::WriterOptions o;  // fdatasync after each flush, as when recording
        o.replace_existing = true;        // the previous iteration's file
        w.open(p, {}, o);
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        auto next = t0;
        // 2 s at 800 lines/s, paced in bursts of 8 lines every 10 ms (USB-serial style).
        for (int burst = 0; burst < 200; ++burst) {
            for (int k = 0; k < 8; ++k, ++lines)
                w.write_line(imuwb::session::SessionWriter::now_ns(), line);
            next += std::chrono::milliseconds(10);
            std::this_thread::sleep_until(next);
        }
        w.close();
        cpu += cpu_seconds() - c0;
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.counters["cpu_us_per_line"] = cpu / static_cast<double>(lines) * 1e6;
    state.counters["core_percent_at_800Hz"] = cpu / static_cast<double>(lines) * 800.0 * 100.0;
    state.counters["wall_s"] = wall;
    std::filesystem::remove(p);
}
BENCHMARK(BM_Write800Hz)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

struct Cleanup {
    ~Cleanup() {
        std::error_code ec;
        std::filesystem::remove_all(temp_dir(), ec);
    }
} cleanup;

}  // namespace
