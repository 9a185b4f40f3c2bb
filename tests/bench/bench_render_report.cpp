// bench-libs: imuwb_pipeline
// The full lab report of a 5-hour 40 Hz VN-100 session (720k samples x 9 channels): the analysis
// as `imuwb analyze` does it, then composing and writing the vector PDF (or the HTML).
// Target (issue "Report"): < 10 s on this 2-core machine.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <QGuiApplication>

#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/render/report.hpp"

namespace {

void ensure_app() {
    if (QCoreApplication::instance()) return;
    if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 1);
    static int argc = 1;
    static char name[] = "bench_render_report";
    static char* argv[] = {name, nullptr};
    static auto app = std::make_unique<QGuiApplication>(argc, argv);
}

const imuwb::session::Session& five_hour_session() {
    static const auto s = [] {
        using imuwb::session::Quantity;
        constexpr double kRate = 40.0;
        constexpr std::size_t kN = 5 * 3600 * 40;
        imuwb::session::Session out;
        out.source_path = "five_hours.imuwb";
        out.rate_hz = kRate;
        out.report.loader = "imuwb-session";
        out.report.clock = "host-monotonic";
        out.time_s.resize(kN);
        for (std::size_t i = 0; i < kN; ++i)
            out.time_s[i] = static_cast<double>(i) / kRate;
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
            double walk = 0;
            for (auto& v : c.values) {
                walk += sp.sigma * 1e-3 * d(rng) / (std::abs(sp.mean) + sp.sigma);
                v = d(rng) + walk;
            }
            out.channels.push_back(std::move(c));
        }
        return out;
    }();
    return s;
}

void run(benchmark::State& state, const char* ext) {
    ensure_app();
    const auto& session = five_hour_session();
    const auto out = std::filesystem::temp_directory_path() / (std::string("bench_report") + ext);
    for (auto _ : state) {
        imuwb::pipeline::AnalyzeOptions opt;  // the defaults of imuwb analyze
        opt.datasheet = "vn100";
        const auto report = imuwb::pipeline::analyze(session, opt);
        if (report.status != imuwb::Status::Ok) state.SkipWithError(report.message.c_str());
        const auto r = imuwb::render::write_report(session, report, out);
        if (r.status != imuwb::Status::Ok) state.SkipWithError(r.message.c_str());
        state.counters["pages"] = r.pages;
    }
    state.counters["samples"] = static_cast<double>(session.size());
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(out));
    std::filesystem::remove(out);
}

void BM_ReportFiveHourSessionPdf(benchmark::State& state) {
    run(state, ".pdf");
}
void BM_ReportFiveHourSessionHtml(benchmark::State& state) {
    run(state, ".html");
}
BENCHMARK(BM_ReportFiveHourSessionPdf)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_ReportFiveHourSessionHtml)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

}  // namespace
