// bench-libs: imuwb_ui
// The Live page's display tick against the in-process Simulated VN-100 at 200 Hz (921600 baud):
// drain the link's ring, decimate 12 series to the plot width, one replace() per series, and the
// histograms / table / ADEV spread over the ticks. Target (issue "Connect and watch live"):
// frame time < 33 ms. Prints the median and 99th percentile, wall clock and GUI-thread CPU.
// And the display tick of an hour's window at 800 Hz (issue 15, item 4: p99 under 16 ms): the
// dashboard over a buffer holding the hour (2.88 million samples a channel), each tick adding
// the 27 samples of 33 ms, drawing and painting, and every fourth one a histogram or the table,
// as LivePage does.
#include <algorithm>
#include <cstdio>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>

#include "../../ui/src/live_buffer.hpp"
#include "../../ui/src/live_dashboard.hpp"
#include "../../ui/src/live_page.hpp"  // the workstation's own classes (not public)
#include "../../ui/src/recording_panel.hpp"

namespace {

QApplication& app() {
    if (qgetenv("QT_QPA_PLATFORM").isEmpty()) qputenv("QT_QPA_PLATFORM", "offscreen");
    static int argc = 1;
    static char name[] = "bench_ui_live_frame";
    static char* argv[] = {name, nullptr};
    // Never destroyed: a QApplication among the statics destroyed at exit crashed there
    // (QPointingDevice outliving its application), as the GUI tests' does not.
    static QApplication* a = new QApplication(argc, argv);
    return *a;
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

double thread_cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

void BM_LiveFrame800HzHourWindow(benchmark::State& state) {
    app();
    constexpr double kRate = 800.0;
    constexpr std::int64_t kPeriodNs = 1'250'000;
    imuwb::ui::LiveDashboard dash;
    dash.resize(1600, 1000);
    dash.show();
    dash.setWindowSeconds(3600);
    imuwb::ui::LiveBuffer buffer(static_cast<std::size_t>(3600 * kRate * 1.05) + 1024);
    imuwb::link::LiveSample s;
    namespace f = imuwb::protocol::field;
    s.sample.fields = f::Gyro | f::Accel | f::Mag | f::Ypr;
    std::uint64_t x = 88172645463325252ULL;
    auto noise = [&x] {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        return static_cast<double>(x >> 11) * 0x1p-53 - 0.5;
    };
    std::int64_t i = 0;
    auto add = [&] {
        s.host_ns = i++ * kPeriodNs;
        s.sample.gyro = {1e-3 * noise(), 1e-3 * noise(), 1e-3 * noise()};
        s.sample.accel = {0.01 * noise(), 0.01 * noise(), -9.8 + 0.01 * noise()};
        s.sample.mag_T = {2e-5 + 1e-7 * noise(), 1e-7 * noise(), 4e-5 + 1e-7 * noise()};
        s.sample.ypr_rad = {1.0 + 1e-4 * noise(), 1e-4 * noise(), 1e-4 * noise()};
        buffer.append(s);
    };
    while (i < static_cast<std::int64_t>(3600 * kRate))
        add();
    std::vector<double> wall, cpu;
    std::vector<double> by_part[imuwb::ui::LiveDashboard::kStatisticsParts + 1];  // last: none
    int tick = 0;
    for (auto _ : state) {
        QElapsedTimer t;
        t.start();
        const double c0 = thread_cpu_ms();
        for (int k = 0; k < 27; ++k)  // 33 ms of samples
            add();
        dash.render(buffer);
        int part = imuwb::ui::LiveDashboard::kStatisticsParts;
        if (++tick % 4 == 0) {
            part = (tick / 4) % imuwb::ui::LiveDashboard::kStatisticsParts;
            dash.updateStatistics(buffer, part);
        }
        // The charts lay out and the window repaints (the update requests the tick posted),
        // once, as in the application.
        QCoreApplication::processEvents();
        wall.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
        cpu.push_back(thread_cpu_ms() - c0);
        by_part[part].push_back(wall.back());
    }
    std::printf(
        "  median by frame kind: plain %.2f ms; histogram 1, 2, 3: %.2f, %.2f, %.2f ms; "
        "table %.2f ms\n",
        quantile(by_part[4], 0.5), quantile(by_part[0], 0.5), quantile(by_part[1], 0.5),
        quantile(by_part[2], 0.5), quantile(by_part[3], 0.5));
    state.counters["p99_ms"] = quantile(wall, 0.99);
    state.counters["p99_cpu_ms"] = quantile(cpu, 0.99);
    std::printf(
        "live frame, 1 h window at 800 Hz (%zu samples a channel), %zu frames: wall median "
        "%.2f ms, p99 %.2f ms, max %.2f ms; GUI-thread CPU median %.2f ms, p99 %.2f ms "
        "(target < 16 ms)\n",
        buffer.size(), wall.size(), quantile(wall, 0.5), quantile(wall, 0.99), quantile(wall, 1.0),
        quantile(cpu, 0.5), quantile(cpu, 0.99));
}
BENCHMARK(BM_LiveFrame800HzHourWindow)->Iterations(200)->Unit(benchmark::kMillisecond);

}  // namespace
