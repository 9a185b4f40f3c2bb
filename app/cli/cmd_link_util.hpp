#pragma once
// Shared by the serial-link subcommands (ports, identify, configure, record): a QCoreApplication
// when none exists, --baud parsing, and waiting on a Link's signals without a busy loop.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <QCoreApplication>

#include "args.hpp"
#include "imuwb/link/link.hpp"

namespace imuwb::cli {

// The running QCoreApplication, or one created for this process (the CLI has none by default).
QCoreApplication& ensure_core_app();

// "auto" (or absent) -> nullopt; a VN-100 rate -> the rate. Throws std::invalid_argument naming
// the option and the nine rates.
std::optional<std::uint32_t> parse_baud_option(const Args& args, const std::string& name);

// Runs the event loop until `done()` is true or `timeout_ms` passes; false on timeout.
bool wait_until(const std::function<bool()>& done, int timeout_ms);

// "permission denied: cannot open ..." for the CLI's error stream.
std::string describe(const link::LinkError& e);

// The identity as text lines ("model: VN-100T ...").
std::string describe(const link::DeviceIdentity& id);
std::string describe(const link::DeviceConfig& c);

}  // namespace imuwb::cli
