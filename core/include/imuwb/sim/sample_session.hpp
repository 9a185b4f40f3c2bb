#pragma once
// The bundled sample session (a deterministic one-hour stationary VN-100 session at 40 Hz, made
// at build time by `imuwb simulate` and installed with the app).
#include <filesystem>

namespace imuwb::sim {

inline constexpr const char* kSampleSessionName = "vn100-stationary-1h-40hz.imuwb";

// The first existing of: $IMUWB_SAMPLE_SESSION, data_dir(exe_dir)/samples/<name>
// (imuwb/common/data_dir.hpp; `exe_dir` empty: the running executable's). Empty when neither
// exists.
std::filesystem::path sample_session_path(const std::filesystem::path& exe_dir = {});

}  // namespace imuwb::sim
