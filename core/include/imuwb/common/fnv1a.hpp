#pragma once
// FNV-1a, 64 bits: a cheap hash of bytes where no adversary chooses them (the column cache's key
// of a file's ends, and its name for a file's absolute path).
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace imuwb {

inline constexpr std::uint64_t kFnv1aBasis = 0xcbf29ce484222325ull;

// `h` continued over n bytes at p (start from kFnv1aBasis).
inline std::uint64_t fnv1a(std::uint64_t h, const void* p, std::size_t n) noexcept {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
        h ^= b[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

inline std::uint64_t fnv1a(std::string_view s) noexcept {
    return fnv1a(kFnv1aBasis, s.data(), s.size());
}

}  // namespace imuwb
