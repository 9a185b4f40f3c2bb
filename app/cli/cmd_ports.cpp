// imuwb ports [--json] [--no-sim]: the serial ports present (USB vendor/product, FTDI marked).
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "cmd_decls.hpp"
#include "cmd_link_util.hpp"
#include "imuwb/link/port_watcher.hpp"
#include "table.hpp"

namespace imuwb::cli {

const char* const kPortsUsage =
    "Usage: imuwb ports [--json] [--no-sim]\n"
    "\n"
    "Lists the serial ports present: device, description, manufacturer, USB vendor:product\n"
    "and serial number. FTDI adapters (vendor 0403, the VN-100's usual USB cable) are marked.\n"
    "The in-process simulated VN-100, \"sim:vn100\", is listed last (it works with identify,\n"
    "configure and record like a real port).\n"
    "\n"
    "Options:\n"
    "  --json    one JSON array of {name, location, description, manufacturer, serial,\n"
    "            vendor_id, product_id, ftdi, simulated} (ids as 4 hex digits or null)\n"
    "  --no-sim  leave the simulated VN-100 out\n";

namespace {

std::string hex4(const std::optional<quint16>& v) {
    if (!v) return "";
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(*v));
    return buf;
}

}  // namespace

int cmd_ports(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"json", "no-sim"});
    args.allow_only({"json", "no-sim"});
    if (!args.positional().empty())
        throw std::invalid_argument("unexpected argument '" + args.positional()[0] + "'");
    ensure_core_app();
    const QList<link::PortInfo> ports = link::listPorts(!args.flag("no-sim"));
    if (args.flag("json")) {
        nlohmann::json arr = nlohmann::json::array();
        for (const auto& p : ports) {
            const auto id = [](const std::optional<quint16>& v) {
                return v ? nlohmann::json(hex4(v)) : nlohmann::json(nullptr);
            };
            arr.push_back({{"name", p.name.toStdString()},
                           {"location", p.systemLocation.toStdString()},
                           {"description", p.description.toStdString()},
                           {"manufacturer", p.manufacturer.toStdString()},
                           {"serial", p.serialNumber.toStdString()},
                           {"vendor_id", id(p.vendorId)},
                           {"product_id", id(p.productId)},
                           {"ftdi", p.ftdi},
                           {"simulated", p.simulated}});
        }
        io.out << arr.dump(2) << "\n";
        return kExitOk;
    }
    Table t({"port", "description", "manufacturer", "usb", "serial", ""});
    for (const auto& p : ports) {
        std::string usb = p.vendorId ? hex4(p.vendorId) + ":" + hex4(p.productId) : "";
        t.add({p.systemLocation.toStdString(), p.description.toStdString(),
               p.manufacturer.toStdString(), usb, p.serialNumber.toStdString(),
               p.ftdi ? "FTDI" : (p.simulated ? "simulated" : "")});
    }
    t.print(io.out);
    if (ports.size() == (args.flag("no-sim") ? 0 : 1))
        io.out << "(no serial port found; a VN-100 on USB appears as /dev/ttyUSB0 or similar)\n";
    return kExitOk;
}

}  // namespace imuwb::cli
