// bench-libs: imuwb_ui
// The Live page's display tick against the in-process Simulated VN-100 at 200 Hz (921600 baud):
// drain the link's ring, decimate 12 series to the plot width, one replace() per series, and the
// histograms / table / ADEV spread over the ticks. Target (issue "Connect and watch live"):
// frame time < 33 ms. Prints the median and 99th percentile, wall clock and GUI-thread CPU.
#include <algorithm>
#include <cstdio>

#include <QApplication>
#include <QEventLoop>
#include <QTimer>

#include <benchmark/benchmark.h>

#include "../../ui/src/live_page.hpp"  // the workstation's own classes (not public)
#include "../../ui/src/recording_panel.hpp"

namespace {

QApplication& app() {
    if (qgetenv("QT_QPA_PLATFORM").isEmpty()) qputenv("QT_QPA_PLATFORM", "offscreen");
    static int argc = 1;
    static char name[] = "bench_ui_live_frame";
    static char* argv[] = {name, nullptr};
    static QApplication a(argc, argv);
    return a;
}

void run_for(int ms) {
    QEventLoop loop;
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void BM_LiveFrameSim200Hz(benchmark::State& state) {
    app();
    imuwb::ui::LivePage page(true);
    page.resize(1600, 1000);
    page.show();
    page.connectSimulated();
    for (int i = 0; i < 100 && page.linkObject()->state() != imuwb::link::LinkState::Streaming; ++i)
        run_for(100);
    imuwb::link::DeviceConfig cfg;
    cfg.baud = 921600;
    cfg.rate_hz = 200;
    page.linkObject()->configure(cfg);
    for (int i = 0; i < 100 && page.health().configured_rate_hz != 200; ++i)
        run_for(100);
    run_for(500);
    page.clearFrameTimes();
    for (auto _ : state)
        run_for(1000);  // one second of streaming, plotting and histograms per iteration
    const auto& wall = page.frameTimes();
    const auto& cpu = page.frameCpuTimes();
    state.counters["frames"] = static_cast<double>(wall.size());
    state.counters["p99_ms"] = quantile(wall, 0.99);
    state.counters["p99_cpu_ms"] = quantile(cpu, 0.99);
    std::printf(
        "live frame at %.0f Hz (%.0f lines/s), %zu frames: wall median %.2f ms, p99 %.2f ms, "
        "max %.2f ms; GUI-thread CPU median %.2f ms, p99 %.2f ms (target < 33 ms)\n",
        page.health().configured_rate_hz, page.health().lines_per_s, wall.size(),
        quantile(wall, 0.5), quantile(wall, 0.99), quantile(wall, 1.0), quantile(cpu, 0.5),
        quantile(cpu, 0.99));
    page.shutdown();
}
BENCHMARK(BM_LiveFrameSim200Hz)->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace
