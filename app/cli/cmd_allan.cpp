// imuwb allan: the Allan family of deviations, one row per tau per channel.
#include <ostream>

#include "cmd_decls.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/json.hpp"
#include "session_input.hpp"
#include "table.hpp"

namespace imuwb::cli {

const char* const kAllanUsage =
    "Usage: imuwb allan FILE [--channels LIST] [--estimator NAME] [--taus GRID] [--ci LEVEL]\n"
    "                        [--input rate|phase] [--no-ci] [--csv|--json] [input options]\n\n"
    "One row per tau per channel: tau (s), m (averaging factor), n (terms in the sum), the\n"
    "deviation (in the channel's unit: rad/s, m/s^2, T, ...), the noise type alpha identified by\n"
    "the lag-1 autocorrelation (S_y ~ f^alpha; '?' when too few points), the Greenhall-Riley edf\n"
    "and the chi-square confidence interval [lo, hi].\n\n"
    "  --channels LIST    comma-separated channels or groups (gyro, accel, mag); default: gyro,\n"
    "                     accel and mag channels, or the --column ones\n"
    "  --estimator NAME   oadev (default), adev, mdev, tdev, hdev, ohdev, totdev\n"
    "  --taus GRID        octave (default), decade, dense[:N] (N log-spaced, default 100, as\n"
    "                     MATLAB), all, or a list of averaging factors m1,m2,...\n"
    "  --max-n2           go up to the largest tau with n >= 2 terms (default: Stable32 limits)\n"
    "  --ci LEVEL         confidence level, 0.683 (default, 1 sigma) or a percentage\n"
    "  --no-ci            skip noise identification and intervals\n"
    "  --input KIND       rate (default: gyro, accel, ... samples) or phase (angle, time error)\n"
    "  --csv              CSV: channel,tau,m,n,dev,alpha,edf,lo,hi\n"
    "  --json             JSON: {session, channels: [{name, unit, allan: {estimator, tau0,\n"
    "                     ci_level, points: [{tau, m, n, dev, alpha, alpha_known, edf, lo, "
    "hi}]}}]}\n\n" IMUWB_INPUT_HELP;

int cmd_allan(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {"json", "csv", "no-ci", "max-n2"});
    std::set<std::string> known = kInputOptions;
    known.insert(
        {"json", "csv", "no-ci", "max-n2", "channels", "estimator", "taus", "ci", "input"});
    args.allow_only(known);
    if (args.positional().size() != 1) throw std::invalid_argument("expects exactly one FILE");
    if (args.flag("json") && args.flag("csv"))
        throw std::invalid_argument("--csv and --json exclude each other");

    pipeline::AnalyzeOptions opt;
    opt.statistics = false;
    opt.histogram = false;
    opt.noise = false;
    auto& ao = opt.allan_options;
    ao.grid = parse_taus(args.value_or("taus", "octave"));
    ao.grid.extend_to_n2 = args.flag("max-n2");
    if (auto e = args.value("estimator")) {
        if (!analysis::parse_estimator(*e, ao.estimator))
            throw std::invalid_argument(
                "--estimator expects oadev, adev, mdev, tdev, hdev, ohdev or "
                "totdev, got '" +
                *e + "'");
    }
    if (auto ci = args.value("ci")) ao.ci_level = parse_ci(*ci);
    ao.confidence = !args.flag("no-ci");
    const std::string input = args.value_or("input", "rate");
    if (input == "phase") {
        ao.input = analysis::InputKind::Phase;
    } else if (input != "rate") {
        throw std::invalid_argument("--input expects rate or phase, got '" + input + "'");
    }
    opt.auto_range = parse_range(args, opt.t_begin, opt.t_end);

    auto in = open_input("allan", args.positional()[0], args, io);
    if (auto c = args.value("channels")) {
        opt.channels = parse_channels(*c);
    } else if (!in.columns.empty()) {
        opt.channels = in.columns;
    }
    const auto report = pipeline::analyze(in.session, opt);
    if (report.status != Status::Ok) {
        io.err << "imuwb allan: " << args.positional()[0] << ": " << report.message << "\n";
        return kExitFailure;
    }
    int status = kExitOk;
    for (const auto& c : report.channels) {
        if (c.allan.status != Status::Ok) {
            io.err << "imuwb allan: " << c.name << ": " << c.allan.message << "\n";
            status = kExitFailure;
        }
    }
    if (args.flag("json")) {
        nlohmann::json chans = nlohmann::json::array();
        for (const auto& c : report.channels)
            chans.push_back(
                {{"name", c.name}, {"unit", c.unit}, {"allan", pipeline::to_json(c.allan)}});
        nlohmann::json j = {{"session", pipeline::session_json(in.session)},
                            {"range", pipeline::to_json(report, false)["range"]},
                            {"channels", std::move(chans)}};
        io.out << j.dump(2) << "\n";
        return status;
    }
    const bool csv = args.flag("csv");
    if (csv) io.out << "channel,tau,m,n,dev,alpha,edf,lo,hi\n";
    for (const auto& c : report.channels) {
        if (!csv)
            io.out << c.name << " (" << analysis::to_string(c.allan.estimator) << ", " << c.unit
                   << ", " << c.allan.samples << " samples, tau0 " << num(c.allan.tau0) << " s)\n";
        Table t({"tau_s", "m", "n", "dev", "alpha", "edf", "lo", "hi"});
        for (const auto& p : c.allan.points) {
            const std::string alpha = p.alpha_known ? std::to_string(p.alpha) : "?";
            if (csv) {
                io.out << c.name << "," << num(p.tau, 10) << "," << p.m << "," << p.n << ","
                       << num(p.dev, 10) << "," << (p.alpha_known ? alpha : "") << ","
                       << num(p.edf, 8) << "," << num(p.lo, 10) << "," << num(p.hi, 10) << "\n";
            } else {
                t.add({num(p.tau), std::to_string(p.m), std::to_string(p.n), num(p.dev), alpha,
                       num(p.edf, 5), num(p.lo), num(p.hi)});
            }
        }
        if (!csv) {
            t.print(io.out);
            io.out << "\n";
        }
    }
    return status;
}

}  // namespace imuwb::cli
