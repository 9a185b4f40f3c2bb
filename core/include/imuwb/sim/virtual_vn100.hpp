#pragma once
// The virtual VN-100: the device as a pure state machine in simulated time, no I/O.
// Host bytes go in with write() (commands may be split anywhere), time moves on with advance()
// (async ASCII and binary output due in that interval, within the baud budget, faults applied),
// and read() drains what the device sent. Behaviour follows vectornav-protocol.md: register
// reads/writes (0-7, 30, 75-77 and the measurement registers of every async message), $VNASY,
// $VNWNV, $VNRST, $VNRFS, $VNBOM, $VNKMD/$VNKAD, $VNERR codes 02-09 and 0C, XOR-8 / CRC-16 / "XX"
// checksums, and a baud write that takes effect after its reply.
// Choices where the reference is UNVERIFIED or silent (documented so tests can rely on them):
//   - $VNERR codes are printed as two hex digits ("0C"), as both VectorNav libraries parse them;
//   - register 30 SerialChecksum 1 = XOR-8, 2 or 3 = CRC-16 (both accepted), 0 = "*XX";
//   - $VNWNV is echoed after a 500 ms flash write (commands meanwhile are answered after it);
//     $VNRST / $VNRFS echo, then the device is silent for 200 ms and drops input while booting;
//   - $VNTAR, $VNSGB, $VNFWU and unknown codes give $VNERR,04; lowercase "xx" is a bad checksum;
//   - a command without '*' is accepted unchecked; bytes before '$' are ignored; a line longer
//     than 256 characters gives $VNERR,02;
//   - a write that would make ADOR x ADOF plus the binary outputs exceed baud/10 bytes per second
//     is refused with $VNERR,0C (and nothing changes); at run time, output that would overflow the
//     2048-byte output buffer is dropped (counters().over_budget);
//   - firmware "2.1.0.0", hardware revision 4, model "VN-100T", a 24-hex-digit serial number
//     derived from the seed.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/sim/noise_model.hpp"

namespace imuwb::sim {

// Faults on demand. Probabilities are per emitted async line / packet.
struct Faults {
    double corrupt_checksum_prob = 0;            // one checksum digit changed
    double garbage_prob = 0;                     // a burst of random non-'$' bytes before the line
    double drop_prob = 0;                        // the line is not sent at all
    double stall_after_s = -1, stall_for_s = 0;  // silent (no async output) for a while
    // The device disappears at disconnect_after_s (simulated time) and returns
    // reconnect_after_s later (PtyDevice then unplugs / replugs the pseudo-terminal).
    double disconnect_after_s = -1, reconnect_after_s = -1;
};

// "corrupt=0.01,garbage=0.01,drop=0.001,stall=30:5,disconnect=60:3" (any subset, any order;
// "" or "none" = no faults). Throws std::invalid_argument naming the bad token and what was
// expected (probabilities in [0, 1], times >= 0).
Faults parse_faults(std::string_view spec);
std::string to_string(const Faults& f);

struct SimOptions {
    std::string profile = "vn100";
    double rate_hz = 40;  // ADOF at power-up (must be one of protocol::kAsyncRates)
    std::uint32_t baud = 115200;
    std::string async_type = "YMR";  // ADOR at power-up: "YMR", "IMU", ..., or "OFF"
    std::uint64_t seed = 1;
    std::optional<NoiseModel> model;  // empty: noise_model_for_profile(profile)
    Faults faults;
    // The register 30 SerialChecksum value this firmware takes as CRC-16: 2 (VNPL, UM004) or 3
    // (VNSDK); real firmware is unverified, so both exist here. The other value is taken as 8-bit.
    std::uint8_t crc16_serial_checksum = 2;
    // Binary outputs 1-3 (registers 75-77) at power-up, as the register's values
    // ("1,1,01,0521": serial port 1, 800 Hz, Common group with TimeStartup, AngularRate, Accel,
    // MagPres); "" = off.
    std::array<std::string, 3> binary_outputs{};
};

// The slowest standard baud, from `from` up (the VN-100's factory 115200 by default: host tools
// expect it), that carries the async and binary output of `o`; 0 when even 921600 does not.
std::uint32_t slowest_fitting_baud(SimOptions o, std::uint32_t from = 115200);

// What happened, for tests and the CLI summary.
struct SimCounters {
    std::uint64_t async_lines = 0;     // ASCII async lines sent (corrupted ones included)
    std::uint64_t binary_packets = 0;  // binary packets sent (async and polled)
    std::uint64_t replies = 0;         // command replies sent ($VNERR included)
    std::uint64_t errors = 0;          // $VNERR replies
    std::uint64_t corrupted = 0;       // lines sent with a wrong checksum
    std::uint64_t garbage_bursts = 0;
    std::uint64_t garbage_bytes = 0;
    std::uint64_t dropped = 0;          // lines not sent (drop fault)
    std::uint64_t over_budget = 0;      // lines not sent because the baud budget was exhausted
    std::uint64_t stalled_samples = 0;  // samples not sent during a stall
    std::uint64_t disconnects = 0;
    std::uint64_t resets = 0;
};

// Bytes the device sent, with the simulated time their last byte left it and the serial rate
// they were sent at (a baud switch applies to the bytes after the reply that announced it).
struct OutputChunk {
    std::chrono::nanoseconds time{0};
    std::uint32_t baud = 0;
    std::string bytes;
};

class VirtualVn100 {
  public:
    // Throws std::invalid_argument for bad options (unknown profile or async type, rate not in
    // kAsyncRates, baud not in kBaudRates).
    explicit VirtualVn100(SimOptions opts);
    ~VirtualVn100();
    VirtualVn100(VirtualVn100&&) noexcept;
    VirtualVn100& operator=(VirtualVn100&&) noexcept;
    VirtualVn100(const VirtualVn100&) = delete;
    VirtualVn100& operator=(const VirtualVn100&) = delete;

    void write(std::string_view host_bytes);
    void advance(std::chrono::nanoseconds dt);
    std::string read();
    std::vector<OutputChunk> read_chunks();  // the same, chunk by chunk with times
    bool has_output() const noexcept;

    std::uint32_t baud()
        const noexcept;  // current serial rate (a baud write applies after its reply)
    double async_rate_hz() const noexcept;  // ADOF
    std::string async_type() const;         // "YMR", "IMU", ..., "OFF"
    std::uint32_t async_ador() const noexcept;
    bool async_paused() const noexcept;  // $VNASY,0 received (cleared by $VNASY,1 and resets)
    protocol::ChecksumMode output_checksum() const noexcept;  // register 30 SerialChecksum
    protocol::CommProtocolControl protocol_control() const noexcept;
    // Register 23, 25 or 84 as the unit holds it now (identity for any other id).
    protocol::Compensation compensation(int reg) const noexcept;
    protocol::BinaryOutputConfig binary_output(int n) const;  // n = 1..3
    std::chrono::nanoseconds now() const noexcept;            // simulated time since power-up
    bool connected() const noexcept;  // false inside a disconnect fault window
    // Nothing is sent while silenced (PtyDevice::set_stalled); samples due are skipped.
    void set_silenced(bool on) noexcept;

    // Called for every complete async ASCII line sent, after faults (exactly the bytes sent,
    // without CR LF); not for command replies or binary packets.
    void set_line_observer(std::function<void(std::string_view line_without_crlf)> fn);
    // Every command line received, in order, without its line ending (bad ones included).
    const std::vector<std::string>& command_log() const noexcept;
    const SimCounters& counters() const noexcept;
    const NoiseModel& noise_model() const noexcept;
    const SimOptions& options() const noexcept;

    // Identity registers 1-4, as a real unit reports them.
    std::string model() const;                         // "VN-100T"
    std::uint32_t hardware_revision() const noexcept;  // 4
    std::string serial_number() const;                 // 24 hex digits derived from the seed
    std::string firmware_version() const;              // "2.1.0.0"
    std::string user_tag() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace imuwb::sim
