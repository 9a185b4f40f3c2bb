// Fuzz target for the virtual VN-100: arbitrary host bytes, interleaved with valid commands and
// time steps (both chosen by the input), go to VirtualVn100::write / advance / read. On any input:
// no crash, every byte the device sends frames cleanly (no checksum failure, nothing malformed,
// the framer's accounting balances), and the device state stays within what the protocol allows.
// Any violation calls abort().
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "imuwb/protocol/framer.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/sim/virtual_vn100.hpp"

namespace {

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_sim_commands: violated: %s\n", what);
        std::abort();
    }
}

// Valid commands, so that the fuzzer reaches every state quickly.
constexpr const char* kCommands[] = {
    "$VNRRG,01*72\r\n",
    "$VNRRG,05*76\r\n",
    "$VNWRG,05,9600*XX\r\n",
    "$VNWRG,05,921600*53\r\n",
    "$VNWRG,06,14*59\r\n",
    "$VNWRG,06,0*6C\r\n",
    "$VNWRG,06,19*XX\r\n",
    "$VNWRG,06,30*XX\r\n",
    "$VNWRG,07,200*6F\r\n",
    "$VNWRG,07,40*59\r\n",
    "$VNASY,0*4F\r\n",
    "$VNASY,1*4E\r\n",
    "$VNWNV*57\r\n",
    "$VNRST*4D\r\n",
    "$VNRFS*5F\r\n",
    "$VNWRG,30,1,1,0,0,3,0,2*XX\r\n",
    "$VNWRG,30,0,0,0,0,1,0,1*XX\r\n",
    "$VNWRG,75,1,4,15,0321,000C,0014*XX\r\n",
    "$VNWRG,76,1,800,01,0001*XX\r\n",
    "$VNBOM,1*XX\r\n",
    "$VNRRG,27*XX\r\n",
    "$VNRRG,75*XX\r\n",
    "$VNWRG,00,fuzz*XX\r\n",
    "$VNKMD,1*47\r\n",
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    imuwb::sim::SimOptions opts;
    static const char* const kTypes[] = {"YMR", "IMU", "DTV", "QMR", "OFF", "YIA"};
    opts.async_type = kTypes[data[0] % 6];
    opts.seed = data[0];
    imuwb::sim::VirtualVn100 dev(opts);
    imuwb::protocol::StreamFramer framer;
    std::size_t pos = 1;
    std::int64_t simulated_ms = 0;
    auto next = [&]() -> std::uint8_t { return pos < size ? data[pos++] : 0; };
    while (pos < size) {
        const std::uint8_t op = next();
        switch (op % 4) {
            case 0: {                                        // raw bytes
                const std::size_t want = 1 + next() % 128u;  // read before size - pos
                const std::size_t n = std::min<std::size_t>(want, size - pos);
                dev.write(std::string_view(reinterpret_cast<const char*>(data + pos), n));
                pos += n;
                break;
            }
            case 1: {  // time, at most 60 s simulated per input
                const std::int64_t ms = next() * 4;
                if (simulated_ms + ms <= 60'000) {
                    dev.advance(std::chrono::milliseconds(ms));
                    simulated_ms += ms;
                }
                break;
            }
            case 2:
                framer.feed(dev.read());
                break;
            default:
                dev.write(kCommands[next() % (sizeof kCommands / sizeof kCommands[0])]);
                break;
        }
        check(imuwb::protocol::is_valid_baud(dev.baud()), "baud is a VN-100 rate");
        check(imuwb::protocol::is_valid_async_rate(static_cast<std::uint32_t>(dev.async_rate_hz())),
              "ADOF is a VN-100 rate");
    }
    dev.advance(std::chrono::milliseconds(600));  // finish a pending flash write or reset
    framer.feed(dev.read());
    framer.finish();
    const auto& c = framer.counters();
    check(c.balanced(), "framer accounting balances");
    check(c.checksum_failures == 0, "no checksum failure without faults");
    check(c.malformed_lines == 0 && c.oversized_lines == 0, "no malformed line");
    check(c.binary_crc_failures == 0, "no binary CRC failure");
    check(c.truncated_lines == 0, "no truncated line");
    check(c.skipped_bytes == 0, "no stray bytes");
    check(dev.command_log().size() <= size, "at most one logged command per input byte");
    return 0;
}
