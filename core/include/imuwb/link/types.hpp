#pragma once
// Value types of the serial link (imuwb_link): what the GUI and the CLI see of a port, a device,
// its configuration, the link's health and its errors. All are registered as Qt metatypes
// (Q_DECLARE_METATYPE below; registerLinkMetaTypes() does qRegisterMetaType) so that they travel
// through queued signal connections.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <QList>
#include <QMetaType>
#include <QString>

#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/protocol/sample.hpp"

namespace imuwb::link {

// The port name of the in-process simulated VN-100 (a VirtualVn100 driven by the link thread).
inline constexpr const char* kSimulatedPort = "sim:vn100";

struct PortInfo {
    QString name;            // "ttyUSB0", or "sim:vn100"
    QString systemLocation;  // "/dev/ttyUSB0" (what Link::open takes; "sim:vn100" for the sim)
    QString description;
    QString manufacturer;
    QString serialNumber;
    std::optional<quint16> vendorId, productId;
    bool ftdi = false;       // USB vendor 0x0403 (FTDI), the VN-100's usual USB adapter
    bool simulated = false;  // the in-process simulated VN-100
    bool operator==(const PortInfo&) const = default;
};

// What registers 1-4 said, and the baud the link talks at.
struct DeviceIdentity {
    std::string model;              // register 1, e.g. "VN-100T-CR"
    std::string hardware_revision;  // register 2
    std::string serial;             // register 3 (a string: it is hex-looking on real units)
    std::string firmware;           // register 4
    std::uint32_t baud = 0;         // the host rate the unit answered (or streamed) at
    // False for a device that streams valid VectorNav data but answers no command (a unit wired
    // TX-only, a replay or an emulator that only writes, a logger in between): the link records
    // what it sends; identity and configuration are unknown (kNoCommandsReason) and commands
    // that need a reply are refused at once, never blocking the recording.
    bool answers_commands = true;
};

// What identity and configuration say, and why a command is refused, for such a device.
inline constexpr const char* kNoCommandsReason = "unknown: the device does not answer commands";

// A configuration request (Link::configure) or what the unit reported back (Link::configured).
// Unset members are left as they are on the unit.
struct DeviceConfig {
    std::optional<std::string> async_type;  // ASCII async message code: "YMR", "IMU", ... or "OFF"
    std::optional<double> rate_hz;          // ADOF: 0,1,2,4,5,10,20,25,40,50,100,200
    std::optional<std::uint32_t> baud;      // one of protocol::kBaudRates
    // Registers 75, 76, 77 (binary outputs 1-3); unset entries are not written.
    std::array<std::optional<protocol::BinaryOutputConfig>, 3> binary_outputs{};
    bool save_to_flash = false;                      // $VNWNV after the writes
    std::optional<protocol::ChecksumMode> checksum;  // register 30 serial checksum: Xor8 or Crc16
    // Register 30 SerialCount: 0 off; otherwise the unit appends ",T<count>" to each async line,
    // and the link counts the missing counts as sequence gaps (Health::sequence_gaps).
    std::optional<std::uint8_t> serial_count;
};

// A calibration written to registers 23, 25 or 84 (Link::writeCompensation), the safe way
// (sensor-calibration.md 1.5): async output paused, the register read first (kept, so that it can
// be rolled back), the new values written and read back and compared to the printed precision;
// a unit that answers something else gets its old values back. $VNWNV only when asked and only
// after the read-back matched. `value` nullopt: read only.
struct CompensationRequest {
    int reg = protocol::reg::MagCompensation;
    std::optional<protocol::Compensation> value;
    bool save_to_flash = false;
};
struct CompensationReport {
    int reg = protocol::reg::MagCompensation;
    bool ok = false;
    std::optional<protocol::Compensation> before;    // what the unit held first
    std::optional<protocol::Compensation> written;   // what was sent
    std::optional<protocol::Compensation> readback;  // what it answered after the write
    bool saved = false;                              // $VNWNV done
    bool restored = false;  // the read-back differed: the old values were written back
    QString message;        // what went wrong (empty when ok)
};

// Live counters, emitted about twice a second.
// The framer counters here are the ones docs/session-format.md ("Counters") defines, since the
// port was opened; `imuwb info` gives the same ones for a recording's bytes.
struct Health {
    double lines_per_s = 0.0;         // good ASCII lines + binary packets per second (last window)
    double bytes_per_s = 0.0;         // every byte received per second (last window)
    double configured_rate_hz = 0.0;  // what the unit was told (or found) to send; 0 unknown
    quint64 lines_good = 0;           // good lines + binary packets since open
    quint64 checksum_failures = 0;    // lines with a bad XOR/CRC + binary CRC failures
    quint64 malformed = 0;            // malformed, oversized, truncated lines
    quint64 skipped_bytes = 0;        // bytes that were neither a line nor a packet
    quint64 ring_overflows = 0;       // samples dropped because the consumer was too slow
    quint64 sequence_gaps = 0;        // missing counts in the ",Tnnnn" field (when present)
    quint64 bytes_total = 0;          // every byte received since open
    bool recording = false;
    quint64 lines_recorded = 0;  // records written to the session file (lines + packets + bytes)
    qint64 bytes_recorded = 0;   // received bytes written to the session file
};

// One decoded sample, stamped with the host monotonic clock (steady_clock ns) of its arrival.
struct LiveSample {
    std::int64_t host_ns = 0;
    protocol::Sample sample;
};

enum class LinkState { Closed, Opening, Detecting, Streaming, Reconnecting, Error };
const char* to_string(LinkState s) noexcept;

struct LinkError {
    enum class Kind {
        PermissionDenied,  // EACCES on the device node (dialout group)
        PortBusy,          // another process holds the port (or ModemManager probes it)
        NotFound,          // no such device
        Timeout,           // a command got no reply / no baud rate answered
        DeviceError,       // $VNERR (message carries the code and its meaning)
        Disconnected,      // the port went away (unplug, I/O error)
        Stalled,           // the port is open but nothing arrives any more
        Recording,         // the session file could not be created, closed or resumed
        Other
    };
    Kind kind = Kind::Other;
    QString message;  // what happened and what to do, one or two sentences
};
const char* to_string(LinkError::Kind k) noexcept;

// qRegisterMetaType for every type above (idempotent, cheap). Link's constructor calls it.
void registerLinkMetaTypes();

}  // namespace imuwb::link

Q_DECLARE_METATYPE(imuwb::link::PortInfo)
Q_DECLARE_METATYPE(imuwb::link::DeviceIdentity)
Q_DECLARE_METATYPE(imuwb::link::DeviceConfig)
Q_DECLARE_METATYPE(imuwb::link::Health)
Q_DECLARE_METATYPE(imuwb::link::LinkState)
Q_DECLARE_METATYPE(imuwb::link::LinkError)
Q_DECLARE_METATYPE(imuwb::link::CompensationRequest)
Q_DECLARE_METATYPE(imuwb::link::CompensationReport)
