#pragma once
// Streaming reader of the session format (format.hpp, docs/session-format.md).
//
// The file is read in large blocks (no whole-file copy); records are handed out one at a time.
// A file without the #END trailer was not closed cleanly (crash, kill -9, power loss): it loads
// with everything up to the last flush, closed_cleanly = false and a warning. A truncated last
// record is dropped with a warning naming its line and byte offset.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"
#include "imuwb/session/format.hpp"
#include "imuwb/session/load.hpp"

namespace imuwb::session {

// True when `head` (the first bytes of a file) starts like a session file.
bool looks_like_session(std::string_view head) noexcept;

struct SessionFileInfo {
    nlohmann::json meta = nlohmann::json::object();  // the #META object
    nlohmann::json trailer;                          // the #END object (null if absent)
    bool closed_cleanly = false;
    std::uint64_t records = 0;
    std::uint64_t resumes = 0;  // #RESUME lines: closed cleanly, then recording again
};

// Called once per record with its 1-based line number; return false to stop early (the read
// then returns Status::Ok with what was seen).
using RecordFn = std::function<bool(const format::Record&, std::uint64_t line_no)>;

struct ReadResult {
    Status status = Status::Ok;
    std::string message;  // Error: "<file>:<line>: <reason>" or "<file>: <reason>"
};

// Reads the header, then every record. Bad records are skipped with a warning in `report`
// (counted in lines_bad); only an unreadable file or a bad header is an Error.
ReadResult read_session_records(const std::filesystem::path& path, const RecordFn& fn,
                                SessionFileInfo& info, LoadReport& report,
                                const ProgressFn& progress = {});

// Loads a session file into columns: loader "imuwb-session", clock "host-monotonic", every line
// decoded with parse_ascii_sample (binary packets with the binary decoder when available).
// session.metadata holds the #META object (and "trailer"); device comes from meta.device.
LoadResult load_session(const std::filesystem::path& path, const ProgressFn& progress = {});

}  // namespace imuwb::session
