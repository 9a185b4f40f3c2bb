// bench-libs: imuwb_ui
// The overview of a loaded 200 Hz session (gyro, accel and mag, 9 channels), 5 hours in double
// columns and a whole day in float32 columns (17.28 million samples per channel, as a VectorNav
// ASCII day loads): each zoom or pan step re-decimates every plot for its width (min/max
// pyramid) and repaints the page. Targets: every redraw < 50 ms (issue "Analyse a session");
// zoom and pan p99 under 16 ms on the day (issue 15, item 4).
// Prints the median, 99th percentile and maximum of the redraw time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

#include <QApplication>
#include <QElapsedTimer>

#include <benchmark/benchmark.h>

#include "../../ui/src/overview_view.hpp"  // the workstation's own classes (not public)

namespace {

double thread_cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

QApplication& app() {
    if (qgetenv("QT_QPA_PLATFORM").isEmpty()) qputenv("QT_QPA_PLATFORM", "offscreen");
    static int argc = 1;
    static char name[] = "bench_ui_zoom";
    static char* argv[] = {name, nullptr};
    // Never destroyed: a QApplication among the statics destroyed at exit crashed there
    // (QPointingDevice outliving its application), as the GUI tests' does not.
    static QApplication* a = new QApplication(argc, argv);
    return *a;
}

std::shared_ptr<const imuwb::session::Session> session_200hz(std::size_t hours, bool f32) {
    using imuwb::session::Quantity;
    constexpr double kRate = 200.0;
    const std::size_t kN = hours * 3600 * 200;
    auto s = std::make_shared<imuwb::session::Session>();
    s->rate_hz = kRate;
    s->time_s.resize(kN);
    for (std::size_t i = 0; i < kN; ++i)
        s->time_s[i] = static_cast<double>(i) / kRate;
    std::mt19937_64 rng(7);
    const struct {
        const char* name;
        Quantity q;
        double mean, sigma;
    } specs[] = {{"gyro_x", Quantity::AngularRate, 1e-4, 4e-4},
                 {"gyro_y", Quantity::AngularRate, -2e-4, 4e-4},
                 {"gyro_z", Quantity::AngularRate, 3e-4, 4e-4},
                 {"accel_x", Quantity::SpecificForce, 0.1, 0.01},
                 {"accel_y", Quantity::SpecificForce, -0.2, 0.01},
                 {"accel_z", Quantity::SpecificForce, -9.8, 0.01},
                 {"mag_x", Quantity::MagneticField, 2e-5, 1e-7},
                 {"mag_y", Quantity::MagneticField, 1e-6, 1e-7},
                 {"mag_z", Quantity::MagneticField, 4e-5, 1e-7}};
    for (const auto& sp : specs) {
        imuwb::session::Channel c;
        c.name = sp.name;
        c.quantity = sp.q;
        c.unit = imuwb::session::si_unit(sp.q);
        std::normal_distribution<double> d(sp.mean, sp.sigma);
        std::vector<double> vals(kN);
        for (auto& v : vals)
            v = d(rng);
        c.values = std::move(vals);
        if (f32) c.values.set_storage(imuwb::session::Column::Storage::F32);
        s->channels.push_back(std::move(c));
    }
    return s;
}

void zoom_pan(benchmark::State& state,
              const std::shared_ptr<const imuwb::session::Session>& session, const char* what,
              double target_ms) {
    app();
    imuwb::ui::OverviewView view;
    view.resize(1600, 1000);
    view.show();
    view.setSession(session);
    auto* plot = view.plot(imuwb::ui::Group::Gyro);
    const double full = session->duration_s();
    std::vector<double> ms, cpu, update_ms;
    int step = 0;
    for (auto _ : state) {
        // Alternate: the whole record, zoomed in by factors of 4 around the middle, panned.
        const double width = full / std::pow(4.0, step % 6);
        const double centre = full * (0.2 + 0.6 * ((step * 37) % 100) / 100.0);
        const double t0 = std::max(0.0, centre - width / 2);
        QElapsedTimer t;
        t.start();
        const double c0 = thread_cpu_ms();
        plot->setVisibleRange(t0, t0 + width);  // every linked plot follows and re-decimates
        update_ms.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
        const QPixmap frame = view.grab();  // and the whole page is painted
        benchmark::DoNotOptimize(frame);
        ms.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
        cpu.push_back(thread_cpu_ms() - c0);
        ++step;
    }
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    std::sort(update_ms.begin(), update_ms.end());
    const auto q99 = [](const std::vector<double>& v) {
        return v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
    };
    const double p99 = q99(ms);
    state.counters["p99_cpu_ms"] = q99(cpu);
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["update_median_ms"] = update_ms[update_ms.size() / 2];
    state.counters["p99_ms"] = p99;
    state.counters["max_ms"] = ms.back();
    std::printf(
        "overview zoom/pan redraw, %s (%zu samples x 9 channels), %zu redraws: "
        "wall median %.1f ms, p99 %.1f ms, max %.1f ms; GUI-thread CPU median %.1f ms, "
        "p99 %.1f ms (target < %.0f ms); of the median, %.1f ms re-decimating and updating the "
        "series, the rest painting\n",
        what, session->size(), ms.size(), ms[ms.size() / 2], p99, ms.back(), cpu[cpu.size() / 2],
        q99(cpu), target_ms, update_ms[update_ms.size() / 2]);
}

void BM_OverviewZoomPan5h200Hz(benchmark::State& state) {
    static const auto session = session_200hz(5, false);
    zoom_pan(state, session, "5 h at 200 Hz, double columns", 50.0);
}
BENCHMARK(BM_OverviewZoomPan5h200Hz)->Iterations(60)->Unit(benchmark::kMillisecond);

void BM_OverviewZoomPanDay200Hz(benchmark::State& state) {
    static const auto session = session_200hz(24, true);
    zoom_pan(state, session, "24 h at 200 Hz, float32 columns", 16.0);
}
BENCHMARK(BM_OverviewZoomPanDay200Hz)->Iterations(120)->Unit(benchmark::kMillisecond);

}  // namespace
