// imuwb calibrate apply CAL.json --port P [--save] [--on-top | --replace] [--rollback]
// Writes a calibration file's register values (calib/registers.hpp) to a VN-100 the safe way
// (link/types.hpp CompensationRequest): each register is read first and what it held is written
// into the calibration file ("applied"), so that --rollback can put it back.
#include <chrono>
#include <ctime>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "calibrate_cmds.hpp"
#include "cmd_link_util.hpp"
#include "imuwb/calib/registers.hpp"

namespace imuwb::cli {
namespace {

std::string utc_now() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::string fields_text(const protocol::Compensation& c) {
    return protocol::format_compensation(c).value_or("(not printable)");
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open the calibration file");
    try {
        return nlohmann::json::parse(f);
    } catch (const nlohmann::json::parse_error& e) {
        throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
    }
}

}  // namespace

int calibrate_apply(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"save", "on-top", "replace", "rollback"});
    args.allow_only({"port", "baud", "save", "on-top", "replace", "rollback", "timeout"});
    const auto& pos = args.positional();
    if (pos.size() != 2) throw std::invalid_argument("expects 'apply CAL.json --port P'");
    const std::string path = pos[1];
    const auto port = args.value("port");
    if (!port) throw std::invalid_argument("--port is required (see 'imuwb ports')");
    const bool rollback = args.flag("rollback");
    if (args.flag("on-top") && args.flag("replace"))
        throw std::invalid_argument("give --on-top or --replace, not both");
    if (rollback && (args.flag("on-top") || args.flag("replace")))
        throw std::invalid_argument(
            "--rollback writes back what the unit held: no --on-top/--replace");
    const auto baud = parse_baud_option(args, "baud");
    const double timeout_s = args.number("timeout").value_or(30.0);

    nlohmann::json file = read_json(path);
    std::vector<calib::RegisterValue> target;
    try {
        if (rollback) {
            if (!file.contains("applied") || !file["applied"].contains("before"))
                throw std::invalid_argument(
                    "/applied/before: nothing to roll back (the file was never applied)");
            target = calib::registers_from_json(file["applied"]["before"]);
        } else {
            if (!file.contains("registers"))
                throw std::invalid_argument(
                    "/registers: missing (not a calibration file of "
                    "imuwb calibrate, or a failed fit)");
            target = calib::registers_from_json(file["registers"]);
        }
    } catch (const std::invalid_argument& e) {
        io.err << "imuwb calibrate apply: " << path << ": " << e.what() << "\n";
        return kExitFailure;
    }

    ensure_core_app();
    link::Link lk;
    bool streaming = false;
    std::vector<link::LinkError> errors;
    std::optional<link::CompensationReport> report;
    QObject::connect(&lk, &link::Link::configured,
                     [&](const link::DeviceConfig&) { streaming = true; });
    QObject::connect(&lk, &link::Link::errorOccurred,
                     [&](const link::LinkError& e) { errors.push_back(e); });
    QObject::connect(&lk, &link::Link::compensationDone,
                     [&](const link::CompensationReport& r) { report = r; });
    lk.open(QString::fromStdString(*port), baud);
    const int timeout_ms = static_cast<int>(timeout_s * 1000);
    const auto fail = [&](const std::string& why) {
        lk.shutdown();
        for (const auto& e : errors)
            io.err << "imuwb calibrate apply: " << describe(e) << "\n";
        io.err << "imuwb calibrate apply: " << why << "\n";
        return kExitFailure;
    };
    if (!wait_until([&] { return streaming || !errors.empty(); }, timeout_ms) || !streaming)
        return fail("the unit did not come up on " + *port);

    const auto transact =
        [&](link::CompensationRequest req) -> std::optional<link::CompensationReport> {
        report.reset();
        lk.writeCompensation(req);
        if (!wait_until([&] { return report.has_value(); }, timeout_ms)) return std::nullopt;
        return report;
    };
    // Read every register first: nothing is written unless all of them can be.
    std::vector<protocol::Compensation> before, values;
    for (const auto& t : target) {
        const auto r = transact({t.reg, std::nullopt, false});
        if (!r) return fail("timeout reading " + protocol::compensation_name(t.reg));
        if (!r->ok || !r->before) return fail(r->message.toStdString());
        before.push_back(*r->before);
        protocol::Compensation v = t.value;
        if (!rollback && !r->before->is_identity()) {
            if (args.flag("on-top")) {
                v = calib::on_top_of(*r->before, t.value);
            } else if (!args.flag("replace")) {
                return fail(
                    protocol::compensation_name(t.reg) + " is not identity/zero on the unit (" +
                    fields_text(*r->before) +
                    "): give --on-top if the calibration was recorded through it (the "
                    "two are combined), or --replace if it was recorded with identity/zero");
            }
        }
        values.push_back(v);
    }
    const bool save = args.flag("save");
    std::vector<calib::RegisterValue> done_before, done_written;
    bool ok = true, saved = false;
    std::string why;
    for (std::size_t i = 0; i < target.size() && ok; ++i) {
        const bool last = i + 1 == target.size();
        const auto r = transact({target[i].reg, values[i], save && last});
        const std::string name = protocol::compensation_name(target[i].reg);
        if (!r) {
            ok = false;
            why = "timeout writing " + name;
            break;
        }
        io.out << name << ":\n  was:     " << fields_text(before[i])
               << "\n  written: " << fields_text(values[i]) << "\n";
        if (r->readback) io.out << "  read:    " << fields_text(*r->readback) << "\n";
        if (r->ok || !r->restored) {  // on the unit now: recorded for a rollback
            done_before.push_back({target[i].reg, before[i]});
            done_written.push_back({target[i].reg, values[i]});
        }
        if (!r->ok) {
            ok = false;
            why = r->message.toStdString();
        }
        saved = r->saved;
    }
    lk.shutdown();
    if (!done_written.empty()) {
        if (rollback) {
            file["applied"]["rolled_back"] = utc_now();
            file["applied"]["rollback_saved"] = saved;
        } else {
            file["applied"] = {{"time", utc_now()},
                               {"port", *port},
                               {"mode", args.flag("on-top") ? "on-top" : "replace"},
                               {"before", calib::registers_json(done_before)},
                               {"written", calib::registers_json(done_written)},
                               {"saved", saved}};
        }
        std::ofstream f(path);
        f << file.dump(2) << "\n";
        if (!f) {
            io.err << "imuwb calibrate apply: " << path
                   << ": cannot write back what the unit held (for --rollback):\n"
                   << calib::registers_json(done_before).dump(2) << "\n";
            ok = false;
        }
    }
    if (!ok) {
        io.err << "imuwb calibrate apply: " << why << "\n";
        return kExitFailure;
    }
    io.out << (rollback ? "rolled back" : "applied")
           << (saved ? ", saved to flash ($VNWNV)" : ", not saved (lost at reset; --save keeps it)")
           << "\n";
    return kExitOk;
}

}  // namespace imuwb::cli
