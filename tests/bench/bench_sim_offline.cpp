// bench-libs: imuwb_session
// The simulator's speed: simulated seconds per wall second of the device alone (YMR at 40 Hz,
// binary at 100 Hz) and of the offline session writer. Target: the bundled one-hour 40 Hz sample
// session (144 000 YMR lines, about 19 MB) in well under a few seconds, i.e. at least 2000
// simulated seconds per second for BM_OfflineSession/3600.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "imuwb/sim/offline.hpp"
#include "imuwb/sim/virtual_vn100.hpp"

namespace {

using namespace std::chrono_literals;

void BM_DeviceYmr40Hz(benchmark::State& state) {
    std::size_t bytes = 0;
    for (auto _ : state) {
        imuwb::sim::VirtualVn100 dev(imuwb::sim::SimOptions{});
        for (int i = 0; i < 600; ++i) {
            dev.advance(1s);
            bytes += dev.read().size();
        }
    }
    state.counters["sim_s_per_s"] = benchmark::Counter(
        600.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_DeviceYmr40Hz)->Unit(benchmark::kMillisecond);

void BM_DeviceBinary100Hz(benchmark::State& state) {
    for (auto _ : state) {
        imuwb::sim::SimOptions o;
        o.async_type = "OFF";
        imuwb::sim::VirtualVn100 dev(o);
        // 74-byte packets at 800 / 8 = 100 Hz (7400 bytes/s fit 115200 baud).
        dev.write("$VNWRG,75,1,8,01,0329*XX\r\n");
        for (int i = 0; i < 600; ++i) {
            dev.advance(1s);
            benchmark::DoNotOptimize(dev.read());
        }
        if (dev.counters().binary_packets < 59000) state.SkipWithError("no binary output");
    }
    state.counters["sim_s_per_s"] = benchmark::Counter(
        600.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DeviceBinary100Hz)->Unit(benchmark::kMillisecond);

void BM_OfflineSession(benchmark::State& state) {
    const auto seconds = static_cast<double>(state.range(0));
    const auto path = std::filesystem::temp_directory_path() / "imuwb_bench_sim_offline.imuwb";
    for (auto _ : state) {
        const auto r = imuwb::sim::write_simulated_session(path, imuwb::sim::SimOptions{}, seconds);
        if (!r.ok()) state.SkipWithError(r.message.c_str());
    }
    std::filesystem::remove(path);
    state.counters["sim_s_per_s"] = benchmark::Counter(
        seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OfflineSession)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);

}  // namespace
