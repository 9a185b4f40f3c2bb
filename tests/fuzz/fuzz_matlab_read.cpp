// Fuzz target: arbitrary bytes as a .mat file through imuwb::matlab::read_mat. matio needs a
// file, so each input is written to a per-process temporary file (bounded to 2 MiB).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "imuwb/matlab/mat_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    constexpr std::size_t kMax = 2u << 20;
    if (size > kMax) size = kMax;
#ifdef IMUWB_LIBFUZZER
    // v7.3 files (version 0x0200 at bytes 124-125) are parsed by Debian's HDF5 1.10.8, in which
    // libFuzzer finds a heap-buffer-overflow within a second (H5O__attr decoding a damaged
    // attribute message, reached through matio's H5Aopen_by_name; reproducer kept in
    // tests/fuzz/known-crashes/). That is HDF5's parser, not ours, and it is not fixed by
    // anything we can do before calling it, so mutation fuzzing covers the v5 path (our header
    // scan and matio's v5 parser). The replay test in CTest still feeds the v7.3 seeds and their
    // truncations through the whole reader.
    if (size >= 128 && data[124] == 0x00 && data[125] == 0x02) return 0;
#endif
    static const std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        ("imuwb_fuzz_matlab_" + std::to_string(::getpid()) + ".mat");
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        imuwb::matlab::ReadOptions o;
        o.rate_hz = 40.0;  // so that files without time still reach the end of the reader
        const auto r = imuwb::matlab::read_mat(path, o);
        volatile std::size_t n = r.session.size();
        (void)n;
    } catch (const imuwb::matlab::MatError&) {
        // The expected outcome for most inputs; any other exception is a bug.
    }
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return 0;
}
