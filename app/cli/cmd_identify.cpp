// imuwb identify --port P [--baud B|auto] [--json]: find the rate, read the identity registers.
#include <ostream>

#include <nlohmann/json.hpp>

#include "cmd_decls.hpp"
#include "cmd_link_util.hpp"

namespace imuwb::cli {

const char* const kIdentifyUsage =
    "Usage: imuwb identify --port P [--baud B|auto] [--timeout S] [--json]\n"
    "\n"
    "Connects to a VN-100 and prints its model, hardware revision, serial number, firmware,\n"
    "the baud rate it answered at and its async output configuration.\n"
    "With --baud auto (the default) every one of the nine rates is tried, 115200 first: at\n"
    "each the link listens for valid lines, then sends a model read ($VNRRG,01).\n"
    "P is a device such as /dev/ttyUSB0, or sim:vn100 for the simulated VN-100.\n"
    "Exit status 1 when the port cannot be opened (the message says why and what to do) or\n"
    "no unit answers.\n"
    "\n"
    "Options:\n"
    "  --port P      the serial port (required)\n"
    "  --baud B      auto (default) or 9600 ... 921600\n"
    "  --timeout S   give up after S seconds (default 20)\n"
    "  --json        {port, model, hardware_revision, serial, firmware, baud, async_type,\n"
    "                rate_hz}\n";

int cmd_identify(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"json"});
    args.allow_only({"port", "baud", "timeout", "json"});
    const auto port = args.value("port");
    if (!port) throw std::invalid_argument("--port is required (see 'imuwb ports')");
    const auto baud = parse_baud_option(args, "baud");
    const double timeout_s = args.number("timeout").value_or(20.0);
    ensure_core_app();

    link::Link lk;
    std::optional<link::DeviceIdentity> id;
    std::optional<link::DeviceConfig> cfg;
    std::optional<link::LinkError> err;
    QObject::connect(&lk, &link::Link::identified, [&](const link::DeviceIdentity& d) { id = d; });
    QObject::connect(&lk, &link::Link::configured, [&](const link::DeviceConfig& c) { cfg = c; });
    QObject::connect(&lk, &link::Link::errorOccurred, [&](const link::LinkError& e) {
        if (!err) err = e;
    });
    QObject::connect(&lk, &link::Link::warning,
                     [&](const QString& w) { io.err << "warning: " << w.toStdString() << "\n"; });
    lk.open(QString::fromStdString(*port), baud);
    wait_until([&] { return cfg.has_value() || err.has_value(); },
               static_cast<int>(timeout_s * 1000));
    lk.shutdown();
    if (err || !id) {
        io.err << "imuwb identify: "
               << (err ? describe(*err) : std::string("timeout: no answer within the time limit"))
               << "\n";
        return kExitFailure;
    }
    if (args.flag("json")) {
        nlohmann::json j = {{"port", *port},
                            {"model", id->model},
                            {"hardware_revision", id->hardware_revision},
                            {"serial", id->serial},
                            {"firmware", id->firmware},
                            {"baud", id->baud},
                            {"answers_commands", id->answers_commands}};
        j["async_type"] = cfg && cfg->async_type ? nlohmann::json(*cfg->async_type) : nullptr;
        j["rate_hz"] = cfg && cfg->rate_hz ? nlohmann::json(*cfg->rate_hz) : nullptr;
        io.out << j.dump(2) << "\n";
        return kExitOk;
    }
    io.out << "port: " << *port << "\n" << describe(*id);
    if (!id->answers_commands)
        io.out << "configuration: " << link::kNoCommandsReason << "\n";
    else if (cfg)
        io.out << describe(*cfg);
    return kExitOk;
}

}  // namespace imuwb::cli
