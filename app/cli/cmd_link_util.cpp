#include "cmd_link_util.hpp"

#include <sstream>
#include <stdexcept>

#include <QEventLoop>
#include <QTimer>

#include "imuwb/protocol/registers.hpp"

namespace imuwb::cli {

QCoreApplication& ensure_core_app() {
    if (auto* app = QCoreApplication::instance()) return *app;
    static int argc = 1;
    static char name[] = "imuwb";
    static char* argv[] = {name, nullptr};
    static QCoreApplication app(argc, argv);
    return app;
}

std::optional<std::uint32_t> parse_baud_option(const Args& args, const std::string& name) {
    const auto v = args.value(name);
    if (!v || *v == "auto") return std::nullopt;
    std::uint32_t b = 0;
    try {
        std::size_t used = 0;
        const unsigned long n = std::stoul(*v, &used);
        if (used != v->size()) throw std::invalid_argument("trailing");
        b = static_cast<std::uint32_t>(n);
    } catch (const std::exception&) {
        b = 0;
    }
    if (!protocol::is_valid_baud(b))
        throw std::invalid_argument("--" + name + " expects auto or one of 9600, 19200, 38400, " +
                                    "57600, 115200, 128000, 230400, 460800, 921600, got '" + *v +
                                    "'");
    return b;
}

bool wait_until(const std::function<bool()>& done, int timeout_ms) {
    ensure_core_app();
    if (done()) return true;
    QEventLoop loop;
    QTimer poll;
    poll.setInterval(10);
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (done()) loop.quit();
    });
    QTimer deadline;
    deadline.setSingleShot(true);
    QObject::connect(&deadline, &QTimer::timeout, &loop, &QEventLoop::quit);
    poll.start();
    if (timeout_ms >= 0) deadline.start(timeout_ms);
    loop.exec();
    return done();
}

std::string describe(const link::LinkError& e) {
    return std::string(link::to_string(e.kind)) + ": " + e.message.toStdString();
}

std::string describe(const link::DeviceIdentity& id) {
    std::ostringstream s;
    if (!id.answers_commands) {
        s << "identity: " << link::kNoCommandsReason << " (it streams valid VectorNav data)\n"
          << "baud: " << id.baud << "\n";
        return s.str();
    }
    s << "model: " << id.model << "\n"
      << "hardware revision: " << id.hardware_revision << "\n"
      << "serial number: " << id.serial << "\n"
      << "firmware: " << id.firmware << "\n"
      << "baud: " << id.baud << "\n";
    return s.str();
}

std::string describe(const link::DeviceConfig& c) {
    std::ostringstream s;
    s << "async output: " << c.async_type.value_or("?");
    if (c.rate_hz) s << " at " << *c.rate_hz << " Hz";
    s << "\n";
    if (c.baud) s << "baud: " << *c.baud << "\n";
    for (std::size_t i = 0; i < c.binary_outputs.size(); ++i) {
        const auto& bo = c.binary_outputs[i];
        if (!bo) continue;
        s << "binary output " << i + 1 << ": ";
        if (bo->async_mode == 0 || bo->groups == 0)
            s << "off\n";
        else
            s << protocol::format_binary_output(*bo).value_or("?") << " (" << bo->rate_hz()
              << " Hz)\n";
    }
    if (c.checksum)
        s << "checksum: "
          << (*c.checksum == protocol::ChecksumMode::Crc16  ? "CRC-16"
              : *c.checksum == protocol::ChecksumMode::Xor8 ? "8-bit XOR"
                                                            : "none")
          << "\n";
    if (c.serial_count)
        s << "serial count: "
          << (*c.serial_count ? "on (" + std::to_string(*c.serial_count) + ")" : std::string("off"))
          << "\n";
    return s.str();
}

}  // namespace imuwb::cli
