#pragma once
// The state of a VirtualVn100 (virtual_vn100.hpp), shared by its translation units:
// virtual_vn100.cpp (time, output, faults) and device_commands.cpp (command handling).
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "imuwb/protocol/binary.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/sim/virtual_vn100.hpp"
#include "sensor_bank.hpp"

namespace imuwb::sim {

// What the configuration registers hold (the volatile copy, the flash copy, the factory copy).
struct DeviceSettings {
    std::string user_tag;
    std::uint32_t baud = 115200;
    std::uint32_t ador = 14;  // YMR
    std::uint32_t adof = 40;
    protocol::CommProtocolControl comm;  // factory: 0,0,0,0,1,0,1
    std::array<protocol::BinaryOutputConfig, 3> binary{};
    // Registers 23, 25, 84 (kMagComp, kAccelComp, kGyroComp), held in single precision as the
    // unit's floats are; factory: identity and zero.
    std::array<protocol::Compensation, 3> comp{};
};
inline constexpr std::size_t kMagComp = 0, kAccelComp = 1, kGyroComp = 2;
// The comp[] slot of a compensation register (23, 25, 84).
std::size_t compensation_slot(int reg) noexcept;

struct OutChunk {
    std::int64_t t_ns = 0;   // simulated time the last byte left the device
    std::uint32_t baud = 0;  // the serial rate it was sent at
    std::string bytes;
};

inline constexpr std::int64_t kSecond = 1'000'000'000;
inline constexpr std::int64_t kBootNs = 200'000'000;   // silent after a reset
inline constexpr std::int64_t kFlashNs = 500'000'000;  // $VNWNV
inline constexpr std::size_t kInputBuffer = 256;       // UM004: 256 characters
inline constexpr std::size_t kOutputBuffer = 2048;     // UM004: 2048 characters
inline constexpr double kImuRateHz = 800.0;

struct VirtualVn100::Impl {
    SimOptions opts;
    NoiseModel model;
    DeviceSettings factory, saved, cur;
    std::string serial;
    bool paused = false;
    bool silenced = false;
    bool kmd = false, kad = false;

    std::int64_t now = 0;
    // Output queue and the UART model (when the transmitter is free again).
    std::deque<OutChunk> out;
    std::int64_t tx_free = 0;
    // Input: the current partial command line.
    std::string rx;
    bool rx_overflow = false;

    // A baud switch waiting for the reply that announced it to leave the device.
    std::optional<std::uint32_t> pending_baud;
    std::int64_t pending_baud_at = 0;
    // A reset ($VNRST / $VNRFS) waiting for its echo to leave the device.
    std::optional<bool> pending_reset;  // value: factory
    std::int64_t pending_reset_at = 0;
    std::int64_t boot_until = -1;
    // $VNWNV: busy writing flash; commands are answered afterwards.
    std::int64_t busy_until = -1;
    std::deque<std::string> deferred;

    std::int64_t next_async = 0;
    std::array<std::int64_t, 3> next_binary{};
    std::int64_t last_async = 0, last_poll = 0;
    std::array<std::int64_t, 3> last_binary{};
    std::unique_ptr<detail::SensorBank> async_bank, poll_bank;
    std::array<std::unique_ptr<detail::SensorBank>, 3> binary_bank;
    Rng fault_rng;
    std::uint64_t output_count = 0;
    bool was_connected = true;

    std::function<void(std::string_view)> observer;
    std::vector<std::string> log;
    SimCounters counters;

    explicit Impl(SimOptions o);

    // --- output (virtual_vn100.cpp) ---
    protocol::ChecksumMode checksum_mode() const noexcept;
    protocol::ChecksumMode mode_of(const protocol::CommProtocolControl& c) const noexcept;
    // Queues a command reply (never dropped by the budget). Returns when its last byte is sent.
    std::int64_t send_reply(std::string_view body);
    void send_error(int code);
    // Queues bytes of async output; false when the output buffer is full (budget exhausted).
    bool send_async(std::string bytes);
    // The faults of one async frame (ASCII line or binary packet), drawn in a fixed order (drop,
    // corrupt, garbage) so that a seed always gives the same stream; nullopt: dropped (counted).
    struct FrameFaults {
        bool corrupt = false;
        bool garbage = false;
    };
    std::optional<FrameFaults> draw_frame_faults(bool can_corrupt);
    // Sends `frame` (after a garbage burst when that fault fired) and counts it in `sent`, or as
    // over budget; false when it did not fit.
    bool send_frame(std::string_view frame, const FrameFaults& faults, std::uint64_t& sent);
    std::int64_t queue(std::string bytes);
    void tick_async();
    void tick_binary(std::size_t i);
    void process_until(std::int64_t target);
    bool connected_at(std::int64_t t) const noexcept;
    bool stalled_at(std::int64_t t) const noexcept;
    void realign_schedules();
    void do_reset(bool factory_settings);

    // --- commands (device_commands.cpp) ---
    void receive(std::string_view bytes);
    void handle_line(std::string_view line);
    void execute(std::string_view body);
    void read_register(const std::vector<std::string_view>& tok);
    void write_register(std::string_view body, const std::vector<std::string_view>& tok);
    bool fits_baud(const DeviceSettings& s) const;
    std::size_t async_line_bytes(std::uint32_t ador,
                                 const protocol::CommProtocolControl& comm) const;
    protocol::Sample poll_sample();
    // Registers 23/25/84 applied to a sample (output = C (measured - B), the mag in Gauss): to
    // every output, since VNSDK documents that even UncompMag carries register 23.
    void compensate(protocol::Sample& s) const;
};

// The binary selection of a register 75-77 configuration.
protocol::BinarySelection selection_of(const protocol::BinaryOutputConfig& c);

}  // namespace imuwb::sim
