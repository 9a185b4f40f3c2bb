// imuwb stats: per-channel statistics of a session, and what a stationary record says about
// tilt, |g| and |B|.
#include <numbers>
#include <ostream>

#include "cmd_decls.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/json.hpp"
#include "session_input.hpp"
#include "table.hpp"

namespace imuwb::cli {

const char* const kStatsUsage =
    "Usage: imuwb stats FILE [--channels LIST] [--json] [input options]\n\n"
    "Per channel: count, mean, standard deviation (n-1), min, max, range, skewness g1 and excess\n"
    "kurtosis g2 (population moments; the adjusted G1, G2 in --json), the Jarque-Bera normality\n"
    "test with its p-value (and Anderson-Darling in --json), in SI units (rad/s, m/s^2, T, rad).\n"
    "For a stationary record also the tilt (roll, pitch) implied by the mean specific force,\n"
    "the measured |g| and |B|.\n\n"
    "  --channels LIST    comma-separated channels or groups (gyro, accel, mag); default: all\n"
    "  --json             a JSON object: {session, range, stationary, channels: [{name, quantity,\n"
    "                     unit, stats, histogram}]} (docs/cli-json.md)\n\n" IMUWB_INPUT_HELP;

int cmd_stats(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {"json"});
    std::set<std::string> known = kInputOptions;
    known.insert({"json", "channels"});
    args.allow_only(known);
    if (args.positional().size() != 1) throw std::invalid_argument("expects exactly one FILE");
    auto in = open_input("stats", args.positional()[0], args, io);

    pipeline::AnalyzeOptions opt;
    opt.allan = false;
    opt.noise = false;
    opt.auto_range = parse_range(args, opt.t_begin, opt.t_end);
    if (auto c = args.value("channels")) {
        opt.channels = parse_channels(*c);
    } else if (!in.columns.empty()) {
        opt.channels = in.columns;
    } else {
        for (const auto& ch : in.session.channels)
            opt.channels.push_back(ch.name);
    }
    const auto report = pipeline::analyze(in.session, opt);
    if (report.status != Status::Ok) {
        io.err << "imuwb stats: " << args.positional()[0] << ": " << report.message << "\n";
        return kExitFailure;
    }
    if (args.flag("json")) {
        auto j = pipeline::to_json(report, true);
        j["session"] = pipeline::session_json(in.session);
        io.out << j.dump(2) << "\n";
        return kExitOk;
    }
    io.out << args.positional()[0] << ": " << report.samples << " samples, "
           << num(report.t_end - report.t_begin) << " s at " << num(report.rate_hz) << " Hz ("
           << in.session.report.loader << ", clock " << in.session.report.clock << ")\n\n";
    Table t({"channel", "unit", "count", "mean", "std", "min", "max", "range", "skew", "ex.kurt",
             "JB p"});
    for (const auto& c : report.channels) {
        const auto& s = c.stats;
        t.add({c.name, c.unit, std::to_string(s.count), num(s.mean), num(s.stddev), num(s.min),
               num(s.max), num(s.range), s.shape_defined ? num(s.skewness, 3) : "-",
               s.shape_defined ? num(s.excess_kurtosis, 3) : "-",
               s.normality_defined ? num(s.jarque_bera_p, 3) : "-"});
    }
    t.print(io.out);
    if (report.stationary) {
        const auto& st = *report.stationary;
        constexpr double kDeg = 180.0 / std::numbers::pi;
        io.out << "\nStationary:\n";
        if (st.accel_defined)
            io.out << "  tilt roll " << num(st.tilt.roll * kDeg, 5) << " deg, pitch "
                   << num(st.tilt.pitch * kDeg, 5) << " deg;  |g| " << num(st.gravity, 7)
                   << " m/s^2\n";
        if (st.mag_defined) io.out << "  |B| " << num(st.field, 5) << " T\n";
    }
    return kExitOk;
}

}  // namespace imuwb::cli
