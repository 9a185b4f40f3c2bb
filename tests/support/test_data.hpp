#pragma once
// Where tests find the shared third-party recordings, and a clear skip (a failure under CI) when
// they are absent.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace imuwb::test {

// ../shared/data (IMUWB_SHARED_DATA from CTest), or empty when it does not exist.
// Paths are compiled in by imuwb_add_test; environment variables of the same name override them.
#ifndef IMUWB_SHARED_DATA_DEFAULT
#define IMUWB_SHARED_DATA_DEFAULT ""
#endif
#ifndef IMUWB_SOURCE_DIR_DEFAULT
#define IMUWB_SOURCE_DIR_DEFAULT "."
#endif
#ifndef IMUWB_BINARY_DIR_DEFAULT
#define IMUWB_BINARY_DIR_DEFAULT ""
#endif

inline std::filesystem::path shared_data_dir() {
    const char* env = std::getenv("IMUWB_SHARED_DATA");
    std::filesystem::path p = env ? env : IMUWB_SHARED_DATA_DEFAULT;
    if (p.empty() || !std::filesystem::is_directory(p)) return {};
    return p;
}

// The source tree (IMUWB_SOURCE_DIR from CTest).
inline std::filesystem::path source_dir() {
    const char* env = std::getenv("IMUWB_SOURCE_DIR");
    return env ? env : IMUWB_SOURCE_DIR_DEFAULT;
}

// The build tree (IMUWB_BINARY_DIR).
inline std::filesystem::path binary_dir() {
    const char* env = std::getenv("IMUWB_BINARY_DIR");
    return env ? env : IMUWB_BINARY_DIR_DEFAULT;
}

// A scratch folder for this test under the build tree, created empty:
// <build>/test-scratch/<name>/<Suite.Test>, so that tests running in parallel
// never share one.
std::filesystem::path scratch_dir(const std::string& name);

// Reads a whole file as bytes; throws std::runtime_error naming the file.
std::string read_file(const std::filesystem::path& p);

}  // namespace imuwb::test

namespace imuwb::test {
// True under CI (CI=true, as .ci/run is started) or with IMUWB_REQUIRE_ALL=1: then a test whose
// file or tool is missing fails instead of skipping, so a missing install step or data folder
// cannot pass as "100% tests passed".
inline bool missing_is_failure() {
    const char* ci = std::getenv("CI");
    const char* all = std::getenv("IMUWB_REQUIRE_ALL");
    return (ci && std::string(ci) == "true") || (all && std::string(all) == "1");
}
}  // namespace imuwb::test

// Ends the current test for a missing prerequisite, `why` streamed into the message: a skip on a
// developer's machine, a failure under CI (missing_is_failure).
#define IMUWB_MISSING_PREREQUISITE(why)                                                    \
    do {                                                                                   \
        if (::imuwb::test::missing_is_failure())                                           \
            GTEST_FAIL() << why << " (required under CI: CI=true or IMUWB_REQUIRE_ALL=1)"; \
        else                                                                               \
            GTEST_SKIP() << why;                                                           \
    } while (false)

// Ends the current test, naming the missing shared data file (IMUWB_MISSING_PREREQUISITE).
#define IMUWB_REQUIRE_SHARED(var, relpath)                                          \
    const std::filesystem::path var = ::imuwb::test::shared_data_dir() / (relpath); \
    if (::imuwb::test::shared_data_dir().empty() || !std::filesystem::exists(var))  \
    IMUWB_MISSING_PREREQUISITE("shared data file "                                  \
                               << (relpath)                                         \
                               << " not found (set IMUWB_SHARED_DATA or place "     \
                                  "../shared/data beside the source tree)")
