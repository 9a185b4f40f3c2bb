// bench-libs: imuwb_sim
// Soak of the serial link over a real pseudo-terminal against the virtual VN-100:
//   Soak/YMR200     200 Hz $VNYMR at 460800 baud, 10 minutes
//   Soak/Binary800  800 Hz binary packets (TimeStartup, gyro, accel) at 921600 baud, 2 minutes
// Each records a session file and counts what was lost: YMR lines emitted by the simulator
// (its line observer) but absent from the file; binary packets missing from the file's
// TimeStartup sequence (1.25 ms apart). The acquisition thread's CPU time comes from
// /proc/self/task/<tid>/stat of the thread named "imuwb-link".
// Counters: lost, recorded, ring_overflows, checksum_failures, link_cpu_s, link_cpu_pct.
// IMUWB_SOAK_SECONDS (YMR) and IMUWB_SOAK_BINARY_SECONDS shorten the runs (CTest only lists).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <unistd.h>
#include <QCoreApplication>
#include <QDir>
#include <QEventLoop>
#include <QTimer>

#include "../link/link_test_util.hpp"
#include "imuwb/link/link.hpp"
#include "imuwb/protocol/binary.hpp"
#include "imuwb/session/reader.hpp"
#include "imuwb/sim/pty_device.hpp"

namespace {

using namespace imuwb;

using imuwb::link::test::app;
using imuwb::link::test::waitUntil;

double envSeconds(const char* name, double fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    return std::atof(v);
}

// CPU seconds (user + system) of the thread named `comm` in this process; -1 if not found.
double threadCpuSeconds(const std::string& comm) {
    const QDir tasks("/proc/self/task");
    for (const QString& tid : tasks.entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
        std::ifstream c(("/proc/self/task/" + tid + "/comm").toStdString());
        std::string name;
        if (!std::getline(c, name) || name != comm) continue;
        std::ifstream s(("/proc/self/task/" + tid + "/stat").toStdString());
        std::string stat;
        if (!std::getline(s, stat)) return -1;
        const auto close = stat.rfind(')');
        if (close == std::string::npos) return -1;
        std::istringstream rest(stat.substr(close + 2));
        std::vector<std::string> f;
        std::string tok;
        while (rest >> tok)
            f.push_back(tok);
        if (f.size() < 13) return -1;
        const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
        return (std::stod(f[11]) + std::stod(f[12])) / ticks;  // utime, stime (fields 14, 15)
    }
    return -1;
}

struct SoakResult {
    double lost = 0, recorded = 0, overflows = 0, checksum = 0, cpu_s = 0, wall_s = 0;
    std::string error;
};

SoakResult runSoak(bool binary, double seconds) {
    app();
    SoakResult res;
    sim::SimOptions so;
    so.baud = binary ? 921600 : 460800;
    so.rate_hz = binary ? 40 : 200;
    auto lines = std::make_shared<std::vector<std::string>>();
    auto mu = std::make_shared<std::mutex>();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("imuwb-soak-" + std::to_string(::getpid()) + (binary ? "-bin" : "-ymr"));
    std::filesystem::create_directories(dir);
    sim::PtyDevice dev(so, dir / "vn100");
    dev.with_device([&](sim::VirtualVn100& d) {
        d.set_line_observer([lines, mu](std::string_view l) {
            std::lock_guard lock(*mu);
            lines->emplace_back(l);
        });
        return 0;
    });
    dev.start();
    link::Link lk;
    link::Health health{};
    bool streaming = false, stopped = false;
    int configured = 0;
    std::vector<link::LinkError> errors;
    QObject::connect(&lk, &link::Link::stateChanged,
                     [&](link::LinkState s) { streaming = s == link::LinkState::Streaming; });
    QObject::connect(&lk, &link::Link::healthUpdated, [&](const link::Health& h) { health = h; });
    QObject::connect(&lk, &link::Link::configured,
                     [&](const link::DeviceConfig&) { ++configured; });
    QObject::connect(&lk, &link::Link::errorOccurred,
                     [&](const link::LinkError& e) { errors.push_back(e); });
    QObject::connect(&lk, &link::Link::recordingStopped,
                     [&](const QString&, quint64) { stopped = true; });
    std::uint64_t drained = 0;
    QTimer drain;
    QObject::connect(&drain, &QTimer::timeout,
                     [&] { drained += lk.samples().drain([](link::LiveSample&&) {}); });
    drain.start(50);  // a consumer, as the GUI has
    lk.open(QString::fromStdString(dev.path()), so.baud);
    if (!waitUntil([&] { return configured >= 1 || !errors.empty(); }, 10000) || !errors.empty()) {
        res.error = errors.empty() ? "no connection" : errors.front().message.toStdString();
        return res;
    }
    if (binary) {
        link::DeviceConfig cfg;
        cfg.async_type = "OFF";
        protocol::BinaryOutputConfig bo;
        bo.async_mode = 1;
        bo.rate_divisor = 1;
        bo.groups = 0x01;
        bo.masks[0] = 0x0001 | 0x0020 | 0x0100;  // TimeStartup, AngularRate, Accel
        cfg.binary_outputs[0] = bo;
        lk.configure(cfg);
        if (!waitUntil([&] { return configured >= 2; }, 10000) || !errors.empty()) {
            res.error =
                errors.empty() ? "configure timed out" : errors.front().message.toStdString();
            return res;
        }
    }
    const auto file = dir / "soak.imuwb";
    const double cpu0 = threadCpuSeconds("imuwb-link");
    const auto t0 = std::chrono::steady_clock::now();
    lk.startRecording(QString::fromStdString(file.string()), "soak");
    waitUntil([] { return false; }, static_cast<int>(seconds * 1000));
    lk.stopRecording();
    waitUntil([&] { return stopped; }, 10000);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.cpu_s = threadCpuSeconds("imuwb-link") - cpu0;
    res.overflows = static_cast<double>(health.ring_overflows);
    res.checksum = static_cast<double>(health.checksum_failures);
    lk.shutdown();
    dev.stop();

    // What is in the file.
    std::vector<std::string> rec_lines;
    std::vector<std::uint64_t> stamps;
    session::SessionFileInfo info;
    session::LoadReport report;
    protocol::Sample s;
    session::read_session_records(
        file,
        [&](const session::format::Record& r, std::uint64_t) {
            if (r.kind == session::format::RecordKind::Line && r.data.rfind("$VNYMR", 0) == 0)
                rec_lines.push_back(r.data);
            if (r.kind == session::format::RecordKind::Bytes && !r.data.empty() &&
                static_cast<unsigned char>(r.data[0]) == 0xFA &&
                protocol::decode_binary_packet(
                    {reinterpret_cast<const std::uint8_t*>(r.data.data()), r.data.size()}, s))
                stamps.push_back(s.time_startup_ns);
            return true;
        },
        info, report);
    if (binary) {
        res.recorded = static_cast<double>(stamps.size());
        for (std::size_t i = 1; i < stamps.size(); ++i) {
            const double steps =
                std::round(static_cast<double>(stamps[i] - stamps[i - 1]) / 1.25e6);
            if (steps > 1) res.lost += steps - 1;
        }
    } else {
        res.recorded = static_cast<double>(rec_lines.size());
        std::lock_guard lock(*mu);
        if (!rec_lines.empty()) {
            auto first = std::find(lines->begin(), lines->end(), rec_lines.front());
            auto last = std::find(first, lines->end(), rec_lines.back());
            const double span = static_cast<double>(last - first) + 1;
            res.lost = span - static_cast<double>(rec_lines.size());
            // A line in the file out of order or altered counts as lost too.
            std::size_t j = 0;
            for (auto it = first; it != lines->end() && j < rec_lines.size(); ++it)
                if (*it == rec_lines[j]) ++j;
            res.lost += static_cast<double>(rec_lines.size() - j);
        }
    }
    std::filesystem::remove_all(dir);
    return res;
}

void report(benchmark::State& state, const SoakResult& r) {
    if (!r.error.empty()) {
        state.SkipWithError(r.error.c_str());
        return;
    }
    state.counters["lost"] = r.lost;
    state.counters["recorded"] = r.recorded;
    state.counters["ring_overflows"] = r.overflows;
    state.counters["checksum_failures"] = r.checksum;
    state.counters["link_cpu_s"] = r.cpu_s;
    state.counters["link_cpu_pct"] = r.wall_s > 0 ? 100.0 * r.cpu_s / r.wall_s : 0;
    state.counters["seconds"] = r.wall_s;
}

void Soak_YMR200(benchmark::State& state) {
    const double seconds = envSeconds("IMUWB_SOAK_SECONDS", 600);
    for (auto _ : state)
        report(state, runSoak(false, seconds));
}
void Soak_Binary800(benchmark::State& state) {
    const double seconds = envSeconds("IMUWB_SOAK_BINARY_SECONDS", 120);
    for (auto _ : state)
        report(state, runSoak(true, seconds));
}

}  // namespace

BENCHMARK(Soak_YMR200)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(Soak_Binary800)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
