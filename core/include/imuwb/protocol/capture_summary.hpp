#pragma once
// What a raw VN-100 capture (the bytes of a serial log: ASCII lines and/or 0xFA binary packets)
// contains: message counts per code, the framer's error counters, truncated first/last lines,
// decoded samples and, when binary TimeStartup stamps exist, duration and rate.
// Used by `imuwb info` and by the session loaders for raw logs.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"
#include "imuwb/protocol/framer.hpp"
#include "imuwb/protocol/sample.hpp"

namespace imuwb::protocol {

// A frame of the capture, by position.
struct FrameRef {
    std::uint64_t offset = 0;  // byte offset in the capture
    std::uint64_t size = 0;    // bytes, line ending included
    FrameStatus status = FrameStatus::Ok;
    std::string reason;  // why it is bad ("" when good)
};

struct CaptureSummary {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok (names the file when there is one)
    std::string source;   // file path, or "" for bytes in memory

    FramerCounters counters;
    std::vector<CodeCount> codes;  // good lines and checksum failures per message code, sorted

    std::uint64_t samples = 0;         // ascii_samples + binary_samples
    std::uint64_t ascii_samples = 0;   // good lines of async data messages that parsed
    std::uint64_t binary_samples = 0;  // good binary packets that decoded
    std::uint64_t sample_errors = 0;   // good frames whose fields did not parse
    std::string first_sample_error;    // "byte N: why" for the first of them

    std::optional<FrameRef> truncated_first;  // the capture starts inside a line
    std::optional<FrameRef> truncated_last;   // the capture ends inside a line
    std::optional<FrameRef> first_bad_line;   // the first bad line of any kind

    // From binary TimeStartup stamps (first to last sample); empty when there are none.
    std::optional<double> duration_s;
    std::optional<double> rate_hz;

    // At least one good line or good binary packet.
    bool is_vectornav() const noexcept { return counters.good_lines + counters.binary_packets > 0; }
};

// Summarises a capture fed in pieces (any split). finish() completes the summary.
class CaptureSummarizer {
  public:
    CaptureSummarizer();
    CaptureSummarizer(const CaptureSummarizer&) = delete;
    CaptureSummarizer& operator=(const CaptureSummarizer&) = delete;

    void feed(std::span<const std::uint8_t> bytes) { framer_.feed(bytes); }
    // The stream broke here (a port lost and reopened): a line cut by the break is truncated,
    // and the next bytes may start inside a line, as after StreamFramer::finish().
    void end_segment() { framer_.finish(); }
    void finish();
    // Valid after finish().
    const CaptureSummary& summary() const noexcept { return summary_; }

  private:
    void on_frame(const Frame& f);
    void note_sample_error(std::uint64_t offset);

    CaptureSummary summary_;
    StreamFramer framer_;
    std::uint64_t stamps_ = 0;
    std::uint64_t t_first_ns_ = 0;
    std::uint64_t t_last_ns_ = 0;
    Sample sample_;      // reused: no allocation per frame
    std::string error_;  // reused
};

// The whole capture in memory. Calls progress now and then; Cancelled when it returns false.
CaptureSummary summarize_capture(std::span<const std::uint8_t> bytes,
                                 const ProgressFn& progress = {});

// Reads the file in pieces. A file that cannot be read gives status Error and a message naming it.
// A readable file that holds no VectorNav data is still status Ok: check is_vectornav().
CaptureSummary summarize_capture_file(const std::filesystem::path& path,
                                      const ProgressFn& progress = {});

// "FILE holds no VectorNav data: expected ..." (for a summary where is_vectornav() is false).
std::string not_vectornav_message(const CaptureSummary& s);

// The stable JSON form used by `imuwb info --json` (keys documented in app/cli/cmd_info.cpp):
// { "file", "bytes", "good_lines", "messages": {code: {"good", "bad_checksum"}}, "binary_packets",
//   "errors": {"checksum_failures", "malformed_lines", "oversized_lines", "truncated_lines",
//              "binary_crc_failures", "skipped_bytes", "sample_errors"},
//   "bytes_by_kind": {"good_lines", "bad_lines", "binary", "skipped"},
//   "samples", "ascii_samples", "binary_samples", "duration_s", "rate_hz",
//   "truncated_first", "truncated_last" (null or {"offset", "size", "reason"}) }
nlohmann::json to_json(const CaptureSummary& s);

}  // namespace imuwb::protocol
