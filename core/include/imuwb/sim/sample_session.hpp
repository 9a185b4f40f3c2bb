#pragma once
// The bundled sample session (a deterministic one-hour stationary VN-100 session at 40 Hz, made
// at build time by `imuwb simulate` and installed with the app).
#include <filesystem>

namespace imuwb::sim {

inline constexpr const char* kSampleSessionName = "vn100-stationary-1h-40hz.imuwb";

// The first existing of: $IMUWB_SAMPLE_SESSION, <exe_dir>/../share/imu-workbench/samples/<name>,
// /usr/local/share/..., /usr/share/..., the build tree's samples/<name> (compiled in). Empty when
// none exists. `exe_dir` may be empty (then only the others are tried).
std::filesystem::path sample_session_path(const std::filesystem::path& exe_dir = {});

}  // namespace imuwb::sim
