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

#include "five_hour_session.hpp"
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
    static const auto s = imuwb::bench::make_five_hour_session();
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
