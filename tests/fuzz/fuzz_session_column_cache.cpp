// Fuzz target: the column cache's reader (session/column_cache.hpp) on arbitrary bytes. A cache
// that reads must hold columns as long as its time column, every sample readable.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_memfd.hpp"
#include "imuwb/session/column_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const imuwb::fuzz::MemFile f(data, size, "fuzz_column_cache");
    if (!f.ok()) return 0;
    const imuwb::session::CacheRead r = imuwb::session::read_column_cache(f.path());
    if (r.ok) {
        double sum = 0;
        for (const auto& c : r.session.channels) {
            if (c.values.size() != r.session.time_s.size()) __builtin_trap();
            for (std::size_t i = 0; i < c.values.size(); ++i)
                sum += c.values[i];
        }
        volatile double sink = sum;
        (void)sink;
    }
    return 0;
}
