// Framer throughput on realistic $VNYMR traffic, against a plain memchr newline split of the same
// buffer (the floor: what splitting alone costs, without checks or accounting).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "ymr_traffic.hpp"

#include "imuwb/protocol/checksum.hpp"
#include "imuwb/protocol/framer.hpp"

namespace {

// About 4 MiB of checksummed $VNYMR lines, CR LF, with varying values (like a 40 Hz log).
const std::string& ymr_buffer() {
    static const std::string buf = imuwb::bench::make_ymr_traffic(7);
    return buf;
}

std::uint64_t count_lines(const std::string& s) {
    std::uint64_t n = 0;
    for (const char* p = s.data();
         (p = static_cast<const char*>(std::memchr(p, '\n', s.size() - (p - s.data())))); ++p)
        ++n;
    return n;
}

void report(benchmark::State& state, const std::string& buf, std::uint64_t lines) {
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * buf.size()));
    state.counters["lines/s"] = benchmark::Counter(static_cast<double>(state.iterations() * lines),
                                                   benchmark::Counter::kIsRate);
}

// The framer fed in serial-port-sized chunks (state.range(0) bytes).
void BM_FramerYmr(benchmark::State& state) {
    const std::string& buf = ymr_buffer();
    const auto chunk = static_cast<std::size_t>(state.range(0));
    std::uint64_t good = 0;
    for (auto _ : state) {
        imuwb::protocol::StreamFramer f(
            [&](const imuwb::protocol::Frame& fr) { good += fr.good(); });
        for (std::size_t i = 0; i < buf.size(); i += chunk)
            f.feed(std::string_view(buf).substr(i, chunk));
        f.finish();
        benchmark::DoNotOptimize(f.counters().good_lines);
    }
    if (good != state.iterations() * count_lines(buf)) state.SkipWithError("lines lost");
    report(state, buf, count_lines(buf));
}
BENCHMARK(BM_FramerYmr)->Arg(64)->Arg(4096)->Arg(1 << 20)->Unit(benchmark::kMillisecond);

// Plain memchr split: finds each '\n' and hands a view on, nothing else.
void BM_MemchrSplit(benchmark::State& state) {
    const std::string& buf = ymr_buffer();
    for (auto _ : state) {
        std::size_t total = 0;
        const char* p = buf.data();
        const char* end = buf.data() + buf.size();
        while (p < end) {
            const char* nl = static_cast<const char*>(std::memchr(p, '\n', end - p));
            if (!nl) break;
            std::string_view line(p, nl - p);
            total += line.size();
            p = nl + 1;
        }
        benchmark::DoNotOptimize(total);
    }
    report(state, buf, count_lines(buf));
}
BENCHMARK(BM_MemchrSplit)->Unit(benchmark::kMillisecond);

}  // namespace
