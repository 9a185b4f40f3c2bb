// imuwb record --port P [--baud B|auto] [--type T] [--rate HZ] --duration S --out FILE
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include <unistd.h>
#include <QElapsedTimer>
#include <QTimer>

#include "cmd_decls.hpp"
#include "cmd_link_util.hpp"
#include "imuwb/session/stream_summary.hpp"

namespace imuwb::cli {

const char* const kRecordUsage =
    "Usage: imuwb record --port P [--baud B|auto] [--type T] [--rate HZ] --duration S\n"
    "                    --out FILE [--replace] [--notes TEXT] [--no-reconnect] [--quiet]\n"
    "\n"
    "Records a VN-100 into a session file (.imuwb, docs/session-format.md): every byte the\n"
    "unit sends, with host time stamps, written from the acquisition thread and flushed at\n"
    "least every 200 ms, so that even a kill -9 leaves a loadable file. --type/--rate configure\n"
    "the unit first (in the safe order, see 'imuwb configure --help').\n"
    "On a terminal a one-line status shows lines/s against the configured rate, checksum\n"
    "failures, skipped bytes, sequence gaps and the lines recorded. Ctrl-C (or SIGTERM) ends\n"
    "the recording cleanly. If the port is lost (unplug), what was recorded is on disk, the\n"
    "link reconnects when the unit returns and the recording resumes in the same file with\n"
    "the gap marked (unless --no-reconnect, which closes the file and stops).\n"
    "\n"
    "Options:\n"
    "  --port P        the serial port (required), or sim:vn100\n"
    "  --baud B        auto (default) or 9600 ... 921600\n"
    "  --type T        async ASCII output to configure first: YMR, IMU, ... or OFF\n"
    "  --rate HZ       async output rate to configure first\n"
    "  --duration S    seconds to record (required; 0 = until Ctrl-C)\n"
    "  --out FILE      the session file to write (required); an existing FILE is an error\n"
    "  --replace       replace an existing FILE (what it holds is lost)\n"
    "  --notes TEXT    stored in the file's header\n"
    "  --no-reconnect  stop at the first unplug instead of waiting for the unit\n"
    "  --quiet         no status line\n";

namespace {

std::atomic<int> g_stop_signal{0};

void record_on_stop_signal(int sig) {
    g_stop_signal.store(sig);
}

enum class Phase { Opening, Configuring, Recording, Done };

}  // namespace

int cmd_record(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"no-reconnect", "quiet", "replace"});
    args.allow_only({"port", "baud", "type", "rate", "duration", "out", "replace", "notes",
                     "no-reconnect", "quiet"});
    const auto port = args.value("port");
    if (!port) throw std::invalid_argument("--port is required (see 'imuwb ports')");
    const auto out = args.value("out");
    if (!out) throw std::invalid_argument("--out FILE is required");
    const bool replace = args.flag("replace");
    if (!replace && std::filesystem::exists(*out))
        throw std::invalid_argument(*out +
                                    " already exists; nothing was replaced (choose "
                                    "another --out, or add --replace)");
    const auto duration = args.number("duration");
    if (!duration || *duration < 0)
        throw std::invalid_argument("--duration S is required (seconds, 0 = until Ctrl-C)");
    const auto baud = parse_baud_option(args, "baud");
    link::DeviceConfig cfg;
    if (auto t = args.value("type")) cfg.async_type = *t;
    if (auto r = args.number("rate")) cfg.rate_hz = *r;
    const bool configure_first = cfg.async_type || cfg.rate_hz;
    const QString notes = QString::fromStdString(args.value_or("notes", ""));
    const bool status_line = !args.flag("quiet") && ::isatty(STDERR_FILENO);
    ensure_core_app();

    g_stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = record_on_stop_signal;
    sigemptyset(&sa.sa_mask);
    struct sigaction old_int {
    }, old_term{};
    ::sigaction(SIGINT, &sa, &old_int);
    ::sigaction(SIGTERM, &sa, &old_term);

    link::Link lk;
    lk.setAutoReconnect(!args.flag("no-reconnect"));
    Phase phase = Phase::Opening;
    bool fatal = false, recording = false;
    quint64 lines = 0, samples = 0;
    link::Health last{};
    QElapsedTimer elapsed;
    const QString path = QString::fromStdString(*out);

    QObject::connect(&lk, &link::Link::configured, [&](const link::DeviceConfig&) {
        if (phase == Phase::Opening && configure_first) {
            phase = Phase::Configuring;
            lk.configure(cfg);
        } else if (phase == Phase::Opening || phase == Phase::Configuring) {
            phase = Phase::Recording;
            lk.startRecording(path, notes, replace);
        }
    });
    QObject::connect(&lk, &link::Link::recordingStarted, [&](const QString&) {
        recording = true;
        elapsed.start();
    });
    QObject::connect(&lk, &link::Link::recordingStopped, [&](const QString&, quint64 n) {
        lines = n;
        recording = false;
        phase = Phase::Done;
    });
    QObject::connect(&lk, &link::Link::errorOccurred, [&](const link::LinkError& e) {
        if (status_line) io.err << "\n";
        io.err << "imuwb record: " << describe(e) << "\n";
        if (!recording) fatal = true;  // before the recording began nothing can be salvaged
    });
    QObject::connect(&lk, &link::Link::warning, [&](const QString& w) {
        if (status_line) io.err << "\n";
        io.err << "warning: " << w.toStdString() << "\n";
    });
    QObject::connect(&lk, &link::Link::healthUpdated, [&](const link::Health& h) {
        last = h;
        if (!status_line || !recording) return;
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "\r%7.1f s  %6.1f lines/s (%g Hz)  %8llu recorded  %llu bad  %llu skipped "
                      " %llu gaps  %llu overflows ",
                      static_cast<double>(elapsed.elapsed()) / 1000.0, h.lines_per_s,
                      h.configured_rate_hz, static_cast<unsigned long long>(h.lines_recorded),
                      static_cast<unsigned long long>(h.checksum_failures + h.malformed),
                      static_cast<unsigned long long>(h.skipped_bytes),
                      static_cast<unsigned long long>(h.sequence_gaps),
                      static_cast<unsigned long long>(h.ring_overflows));
        io.err << buf << std::flush;
    });
    // Nobody looks at the live samples here: drain them so the ring does not overflow.
    QTimer drain;
    QObject::connect(&drain, &QTimer::timeout,
                     [&] { samples += lk.samples().drain([](link::LiveSample&&) {}); });
    drain.start(50);

    lk.open(QString::fromStdString(*port), baud);
    const auto duration_ms = static_cast<qint64>(*duration * 1000.0);
    wait_until(
        [&] {
            return fatal || phase == Phase::Done || g_stop_signal.load() != 0 ||
                   (recording && duration_ms > 0 && elapsed.elapsed() >= duration_ms);
        },
        -1);
    if (recording) {
        lk.stopRecording();
        wait_until([&] { return phase == Phase::Done; }, 10000);
    }
    lk.shutdown();
    samples += lk.samples().drain([](link::LiveSample&&) {});
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    if (status_line) io.err << "\n";
    if (phase != Phase::Done) {
        if (!fatal) io.err << "imuwb record: stopped before the recording began\n";
        return kExitFailure;
    }
    io.out << "recorded " << lines << " records (" << last.bytes_recorded << " bytes, " << samples
           << " samples decoded) to " << *out << "\n";
    // The counters of what was recorded, from the file itself: the numbers `imuwb info` gives
    // for it (docs/session-format.md, "Counters"), not the live ones since the port opened.
    const auto st = session::summarize_session_stream(*out);
    if (st.status == Status::Ok) {
        const auto& c = st.counters;
        if (c.bad_lines() || c.binary_crc_failures || c.skipped_bytes)
            io.out << "  " << c.checksum_failures << " checksum failures, "
                   << c.malformed_lines + c.oversized_lines << " malformed lines, "
                   << c.truncated_lines << " truncated lines, " << c.binary_crc_failures
                   << " binary CRC failures, " << c.skipped_bytes
                   << " skipped bytes (kept in the file)\n";
    }
    return kExitOk;
}

}  // namespace imuwb::cli
