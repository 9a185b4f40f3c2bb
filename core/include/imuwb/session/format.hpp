#pragma once
// The IMU Workbench session file format, version 1 (docs/session-format.md).
//
//   #IMUWB-SESSION 1                      magic line (always first)
//   #META {json}                          metadata object, one line
//   <time_ns>\t<printable line>           a line received as "<line>\r\n" (the common case)
//   <time_ns>\t!<hex>                     bytes received exactly as hex (binary packets, garbage,
//                                         lines with another ending or non-printable bytes)
//   <time_ns>\t~<TYPE> {json}             a marker: GAP (reconnect), NOTE, CONFIG, ...
//   #END {json}                           summary trailer, written by a clean close only
//
// time_ns is the host monotonic clock (steady_clock) in nanoseconds when the bytes arrived.
// Records end with "\n". Nothing else may appear between the header and the trailer.
#include <cstdint>
#include <string>
#include <string_view>

namespace imuwb::session::format {

inline constexpr std::string_view kMagic = "#IMUWB-SESSION 1";
inline constexpr std::string_view kMetaPrefix = "#META ";
inline constexpr std::string_view kEndPrefix = "#END ";
// A cleanly closed recording that goes on (after a reconnect): records follow again.
inline constexpr std::string_view kResumePrefix = "#RESUME ";
inline constexpr int kVersion = 1;

enum class RecordKind { Line, Bytes, Marker };

struct Record {
    RecordKind kind = RecordKind::Line;
    std::int64_t time_ns = 0;
    // Line: the line without its "\r\n"; Bytes: the decoded bytes exactly as received;
    // Marker: the type ("GAP", "NOTE", ...).
    std::string data;
    std::string_view marker_json;  // Marker only: the JSON text after the type (may be empty)
};

// True when `bytes` can be stored as a Line record: it ends with "\r\n", everything before is
// printable ASCII (0x20..0x7E), and it does not start with '!' or '~'.
bool is_line_record(std::string_view bytes) noexcept;

// Appends the record for `bytes` received at `time_ns` (Line if possible, else Bytes), with "\n".
void append_received(std::string& out, std::int64_t time_ns, std::string_view bytes);
// Appends a marker record; `type` is [A-Z0-9_]+, `json` one line of JSON (or empty).
void append_marker(std::string& out, std::int64_t time_ns, std::string_view type,
                   std::string_view json);

// Parses one record line (without its "\n"). On failure returns false and says why in `error`
// (without file or line; the caller adds them). `rec.data` is reused to avoid allocations.
bool parse_record(std::string_view line, Record& rec, std::string& error);

// The bytes a record stands for, as received (Line: data + "\r\n"; Bytes: data; Marker: "").
std::string received_bytes(const Record& rec);

}  // namespace imuwb::session::format
