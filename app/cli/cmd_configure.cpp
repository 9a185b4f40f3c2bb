// imuwb configure --port P [--baud B|auto] [--type T] [--rate HZ] [--new-baud B] [--binary N:V]
//                 [--checksum xor8|crc16] [--save]
#include <ostream>

#include "cmd_decls.hpp"
#include "cmd_link_util.hpp"
#include "imuwb/protocol/registers.hpp"

namespace imuwb::cli {

const char* const kConfigureUsage =
    "Usage: imuwb configure --port P [--baud B|auto] [--type T] [--rate HZ] [--new-baud B]\n"
    "                       [--binary N:VALUES] [--checksum xor8|crc16]\n"
    "                       [--serial-count N] [--save]\n"
    "\n"
    "Configures a VN-100 in the safe order: pause async output ($VNASY,0), write each register\n"
    "and wait for its echo (timeout and retries), for a new baud rate write register 5, wait\n"
    "for the echo, switch the host rate and verify with a model read, save to flash if asked\n"
    "($VNWNV), resume async output ($VNASY,1). Prints the resulting configuration.\n"
    "A rate that does not fit the baud rate is warned about before anything is written.\n"
    "$VNERR replies and timeouts are reported by name; exit status 1 when any step failed.\n"
    "\n"
    "Options:\n"
    "  --port P            the serial port (required), or sim:vn100\n"
    "  --baud B            the rate to connect at: auto (default) or 9600 ... 921600\n"
    "  --type T            async ASCII output: YMR, YPR, QTN, IMU, MAR, ... or OFF\n"
    "  --rate HZ           async output rate: 0 1 2 4 5 10 20 25 40 50 100 200\n"
    "  --new-baud B        switch the unit (and the host) to this baud rate\n"
    "  --binary N:VALUES   binary output N (1-3) as register 75-77 values:\n"
    "                      async mode, rate divisor, groups (hex), masks (hex), e.g.\n"
    "                      1:1,1,01,0029 (port 1, 800 Hz, Common: TimeStartup+Gyro+Accel);\n"
    "                      N:0,0,00 turns it off. May be given once per output.\n"
    "  --checksum M        xor8 or crc16 for the unit's output\n"
    "  --serial-count N    register 30 SerialCount: 0 off, else a ',T' count on every async\n"
    "                      line, from which the link counts sequence gaps\n"
    "  --save              write the settings to flash ($VNWNV; keep the unit still)\n"
    "  --timeout S         give up after S seconds (default 30)\n";

int cmd_configure(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"save"});
    args.allow_only({"port", "baud", "type", "rate", "new-baud", "binary", "checksum",
                     "serial-count", "save", "timeout"});
    const auto port = args.value("port");
    if (!port) throw std::invalid_argument("--port is required (see 'imuwb ports')");
    const auto baud = parse_baud_option(args, "baud");
    link::DeviceConfig cfg;
    if (auto t = args.value("type")) cfg.async_type = *t;
    if (auto r = args.number("rate")) cfg.rate_hz = *r;
    if (args.value("new-baud")) {
        const auto nb = parse_baud_option(args, "new-baud");
        if (!nb) throw std::invalid_argument("--new-baud needs a rate, not auto");
        cfg.baud = nb;
    }
    if (auto b = args.value("binary")) {
        const auto colon = b->find(':');
        const int n = colon == 1 ? (*b)[0] - '0' : 0;
        if (n < 1 || n > 3)
            throw std::invalid_argument("--binary expects N:VALUES with N = 1, 2 or 3, got '" + *b +
                                        "'");
        protocol::BinaryOutputConfig bo;
        std::string why;
        if (!protocol::parse_binary_output(b->substr(2), bo, &why))
            throw std::invalid_argument("--binary " + *b + ": " + why);
        cfg.binary_outputs[static_cast<std::size_t>(n - 1)] = bo;
    }
    if (auto c = args.value("checksum")) {
        if (*c == "xor8")
            cfg.checksum = protocol::ChecksumMode::Xor8;
        else if (*c == "crc16")
            cfg.checksum = protocol::ChecksumMode::Crc16;
        else
            throw std::invalid_argument("--checksum expects xor8 or crc16, got '" + *c + "'");
    }
    if (auto n = args.number("serial-count")) {
        if (*n < 0 || *n > 255 || *n != static_cast<double>(static_cast<int>(*n)))
            throw std::invalid_argument("--serial-count expects an integer 0-255");
        cfg.serial_count = static_cast<std::uint8_t>(*n);
    }
    cfg.save_to_flash = args.flag("save");
    const double timeout_s = args.number("timeout").value_or(30.0);
    ensure_core_app();

    link::Link lk;
    int configured = 0;
    bool sent = false;
    std::optional<link::DeviceConfig> result;
    std::vector<link::LinkError> errors;
    QObject::connect(&lk, &link::Link::configured, [&](const link::DeviceConfig& c) {
        ++configured;
        if (configured == 1) {
            sent = true;
            lk.configure(cfg);
        } else {
            result = c;
        }
    });
    QObject::connect(&lk, &link::Link::errorOccurred,
                     [&](const link::LinkError& e) { errors.push_back(e); });
    QObject::connect(&lk, &link::Link::warning,
                     [&](const QString& w) { io.err << "warning: " << w.toStdString() << "\n"; });
    lk.open(QString::fromStdString(*port), baud);
    const bool done = wait_until([&] { return result.has_value() || (!sent && !errors.empty()); },
                                 static_cast<int>(timeout_s * 1000));
    lk.shutdown();
    for (const auto& e : errors)
        io.err << "imuwb configure: " << describe(e) << "\n";
    if (!done) io.err << "imuwb configure: timeout: the unit did not finish in time\n";
    if (result) io.out << describe(*result);
    return done && errors.empty() ? kExitOk : kExitFailure;
}

}  // namespace imuwb::cli
