// Parse + verify throughput of $VNYMR lines (framing, XOR-8 check, 12 numbers, SI conversion,
// quaternion from the angles, raw copy), one reused Sample; against a plain memchr newline split
// of the same buffer so the ratio is visible. Also the binary decoder on the reference layout.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>

#include "ymr_traffic.hpp"

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/binary.hpp"
#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/line.hpp"

namespace p = imuwb::protocol;

namespace {

// About 4 MiB of checksummed $VNYMR lines in the current firmware's widths, CR LF.
const std::string& ymr_buffer() {
    static const std::string buf = imuwb::bench::make_ymr_traffic(11);
    return buf;
}

template <class PerLine>
std::size_t for_each_line(const std::string& buf, PerLine&& f) {
    std::size_t lines = 0;
    const char* pos = buf.data();
    const char* const end = buf.data() + buf.size();
    while (pos < end) {
        const void* hit = std::memchr(pos, '\n', static_cast<std::size_t>(end - pos));
        const char* nl = hit ? static_cast<const char*>(hit) : end;
        f(std::string_view(pos, static_cast<std::size_t>(nl - pos)));
        ++lines;
        pos = nl + 1;
    }
    return lines;
}

void set_counters(benchmark::State& state, std::size_t lines, std::size_t bytes) {
    state.counters["lines_per_s"] =
        benchmark::Counter(static_cast<double>(lines), benchmark::Counter::kIsRate);
    state.counters["MB_per_s"] =
        benchmark::Counter(static_cast<double>(bytes) / 1e6, benchmark::Counter::kIsRate);
    state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

void BM_YmrParseVerify(benchmark::State& state) {
    const std::string& buf = ymr_buffer();
    p::Sample s;
    s.raw.reserve(p::kMaxLineLength);
    std::size_t lines = 0, bad = 0;
    for (auto _ : state) {
        lines += for_each_line(buf, [&](std::string_view line) {
            if (!p::parse_ascii_sample(line, s)) ++bad;
            benchmark::DoNotOptimize(s.gyro);
        });
    }
    if (bad) state.SkipWithError("some generated lines did not parse");
    set_counters(state, lines, buf.size() * static_cast<std::size_t>(state.iterations()));
}
BENCHMARK(BM_YmrParseVerify)->Unit(benchmark::kMillisecond);

void BM_MemchrSplitOnly(benchmark::State& state) {
    const std::string& buf = ymr_buffer();
    std::size_t lines = 0, total = 0;
    for (auto _ : state) {
        lines += for_each_line(buf, [&](std::string_view line) { total += line.size(); });
        benchmark::DoNotOptimize(total);
    }
    set_counters(state, lines, buf.size() * static_cast<std::size_t>(state.iterations()));
}
BENCHMARK(BM_MemchrSplitOnly)->Unit(benchmark::kMillisecond);

void BM_BinaryDecodeReference(benchmark::State& state) {
    // The reference's 42-byte layout (Common: YPR, AngularRate, Accel).
    p::Sample in;
    in.ypr_rad = Eigen::Vector3d(0.1, -0.05, 0.02);
    in.gyro = Eigen::Vector3d(0.001, -0.002, 0.003);
    in.accel = Eigen::Vector3d(0.1, -0.2, -9.81);
    p::BinarySelection sel;
    sel.add(p::kGroupCommon,
            p::common_field::YawPitchRoll | p::common_field::AngularRate | p::common_field::Accel);
    const std::vector<std::uint8_t> pkt = p::encode_binary_packet(sel, in);
    p::Sample s;
    std::size_t n = 0;
    for (auto _ : state) {
        if (!p::decode_binary_packet(pkt, s)) state.SkipWithError("decode failed");
        benchmark::DoNotOptimize(s.accel);
        ++n;
    }
    state.counters["packets_per_s"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
    state.SetBytesProcessed(static_cast<std::int64_t>(n * pkt.size()));
}
BENCHMARK(BM_BinaryDecodeReference);

}  // namespace
