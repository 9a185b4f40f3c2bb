#pragma once
// A simulated VN-100 raw log for the report tests: `$VNYMR` lines (XOR-8 checksums) with white
// noise on every axis, printed with the field widths of a real unit, no timestamps (40 Hz is
// assumed by the loader, as for the real logs in ../shared/data/raw-logs).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "imuwb/protocol/checksum.hpp"

namespace imuwb::test {

struct VnLogSpec {
    std::size_t lines = 8000;   // 200 s at 40 Hz
    double gyro_sigma = 4e-4;   // rad/s per sample
    double accel_sigma = 9e-3;  // m/s^2 per sample
    double mag_sigma = 1e-3;    // Gauss per sample
    unsigned seed = 7;
};

inline void write_vn_log(const std::filesystem::path& path, const VnLogSpec& spec = {}) {
    std::ofstream f(path, std::ios::binary);
    std::mt19937_64 rng(spec.seed);
    std::normal_distribution<double> g(0, spec.gyro_sigma), a(0, spec.accel_sigma),
        m(0, spec.mag_sigma);
    char body[256];
    for (std::size_t i = 0; i < spec.lines; ++i) {
        std::snprintf(body, sizeof body,
                      "VNYMR,%+08.3f,%+08.3f,%+08.3f,%+08.4f,%+08.4f,%+08.4f,%+07.3f,%+07.3f,"
                      "%+07.3f,%+010.6f,%+010.6f,%+010.6f",
                      100.949, -7.330, 0.715, 0.21 + m(rng), -0.05 + m(rng), 0.43 + m(rng),
                      0.12 + a(rng), -0.21 + a(rng), -9.79 + a(rng), 1e-4 + g(rng), -2e-4 + g(rng),
                      3e-4 + g(rng));
        f << protocol::frame_ascii(body, protocol::ChecksumMode::Xor8) << "\r\n";
    }
}

}  // namespace imuwb::test
