#pragma once
// Reading the IMUWB_* environment variables: one spelling of "unset or empty" and of a size in
// MiB (the spill threshold, the column cache's threshold).
#include <cstdint>
#include <cstdlib>
#include <optional>

namespace imuwb {

// The variable's value, or nullptr when it is unset or empty.
inline const char* env_value(const char* name) noexcept {
    const char* v = std::getenv(name);
    return v && *v ? v : nullptr;
}

// The variable as a whole number of MiB, in bytes; nullopt when unset, empty or not a number.
inline std::optional<std::uint64_t> env_mib(const char* name) noexcept {
    const char* v = env_value(name);
    if (!v) return std::nullopt;
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(v, &end, 10);
    if (!end || *end != '\0') return std::nullopt;
    return static_cast<std::uint64_t>(mb) << 20;
}

}  // namespace imuwb
