// Fuzz target: the column cache's reader (session/column_cache.hpp) on arbitrary bytes. A cache
// that reads must hold columns as long as its time column, every sample readable.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "imuwb/session/column_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const int fd = ::memfd_create("fuzz_column_cache", 0);
    if (fd < 0) return 0;
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
    }
    const std::string path = "/proc/self/fd/" + std::to_string(fd);
    const imuwb::session::CacheRead r = imuwb::session::read_column_cache(path);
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
    ::close(fd);
    return 0;
}
