#pragma once
// About 4 MiB of checksummed $VNYMR lines in the current firmware's field widths, CR LF, with
// varying values (like a long 40 Hz log). Shared by the framer and parser benchmarks.
#include <cstdio>
#include <random>
#include <string>

#include "imuwb/protocol/checksum.hpp"

namespace imuwb::bench {

inline std::string make_ymr_traffic(unsigned seed, std::size_t bytes = std::size_t{4} << 20) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::string s;
    char body[256];
    while (s.size() < bytes) {
        std::snprintf(body, sizeof body,
                      "VNYMR,%+08.3f,%+08.3f,%+08.3f,%+08.4f,%+08.4f,%+08.4f,%+07.3f,%+07.3f,"
                      "%+07.3f,%+010.6f,%+010.6f,%+010.6f",
                      180 * u(rng), 90 * u(rng), 180 * u(rng), 0.5 * u(rng), 0.5 * u(rng),
                      0.5 * u(rng), u(rng), u(rng), -9.8 + u(rng), 0.01 * u(rng), 0.01 * u(rng),
                      0.01 * u(rng));
        s += protocol::frame_ascii(body, protocol::ChecksumMode::Xor8);
        s += "\r\n";
    }
    return s;
}

}  // namespace imuwb::bench
