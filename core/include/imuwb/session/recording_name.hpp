#pragma once
// Names for new recordings that never replace an existing file: the GUI's Record button and
// `imuwb record` without --out. One home for the rule:
//   <folder>/<prefix>-YYYYMMDD-HHMMSS.imuwb, then -2, -3, ... while that name is taken.
#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

namespace imuwb::session {

// The local-time stamp part, e.g. "20261217-071503".
std::string recording_stamp(std::chrono::system_clock::time_point when);

// The first name of the rule above that does not exist in `folder` (the folder itself need not
// exist yet). Checked, not reserved: the writer still opens it with "create new" and fails
// rather than replace a file that appeared in between.
std::filesystem::path unique_recording_path(const std::filesystem::path& folder,
                                            std::string_view prefix,
                                            std::chrono::system_clock::time_point when);

}  // namespace imuwb::session
