#pragma once
// The session-file reader's engine (reader.hpp): the header, then the records of any byte range
// of the body, so that a large file can be decoded by several threads, range by range, and the
// results put back together in file order with exactly the counters and warnings of one pass.
//
// A range starts at the first byte of a line. Line numbers inside a range are local (1 = its
// first line); RangeResult keeps them local and replay() turns them into file line numbers.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/session/format.hpp"
#include "imuwb/session/reader.hpp"

namespace imuwb::session::scan {

inline constexpr std::size_t kMaxListedWarnings = 20;

// An open file descriptor, closed on destruction.
class File {
  public:
    explicit File(const std::filesystem::path& path);
    ~File();
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    int fd() const noexcept { return fd_; }
    std::uint64_t size() const noexcept { return size_; }
    const std::string& error() const noexcept { return error_; }  // empty when open

  private:
    int fd_ = -1;
    std::uint64_t size_ = 0;
    std::string error_;
};

// Reads and checks the first two lines (magic, #META). On success `body_offset` is the offset of
// line 3; on failure `error` is the message load_session and read_session_records return.
bool read_header(const std::filesystem::path& path, const File& file, nlohmann::json& meta,
                 std::uint64_t& body_offset, std::string& error);

// Offsets where ranges of about `target` bytes start (each the first byte of a line), from
// `body_offset` to the end of the file; the first is body_offset.
std::vector<std::uint64_t> split_points(const File& file, std::uint64_t body_offset,
                                        std::uint64_t target);

// What one range saw, in a form that can be replayed in file order.
struct RangeResult {
    std::uint64_t lines = 0;  // lines in the range (records, '#' lines, bad and overlong ones)
    std::uint64_t records = 0;
    std::uint64_t lines_bad = 0;  // unparsable records
    struct Warning {
        std::uint64_t line = 0;    // local line (0: none)
        bool counted_bad = false;  // a bad record: listed only while the file's cap allows
        std::string text;          // without the "<file>:<line>: " prefix
    };
    std::vector<Warning> warnings;
    // Events that decide closed_cleanly and the "records after #END" warning.
    struct Event {
        enum class Kind { FirstRecord, End, Resume, Truncated } kind;
        std::uint64_t line = 0;
        nlohmann::json trailer;  // End
    };
    std::vector<Event> events;
    bool stopped = false;  // the record callback asked to stop
    std::string error;     // an I/O error (the range is then incomplete)
};

// Called for every parsed record with its local line number; return false to stop.
using LocalRecordFn = std::function<bool(const format::Record&, std::uint64_t local_line)>;

// Scans [begin, end) of the file. `last`: the range ends at end of file (an unterminated final
// line is then a truncated record). `keep_going` is polled once per block (cancel).
RangeResult scan_range(const std::filesystem::path& path, const File& file, std::uint64_t begin,
                       std::uint64_t end, bool last, const LocalRecordFn& fn,
                       const std::function<bool(std::uint64_t bytes_done)>& keep_going);

// File-order state that replay() carries from one range to the next.
struct ReplayState {
    std::uint64_t line_base = 2;  // file line number of the line before the next range
    std::size_t bad_listed = 0;
    bool after_end = false;
};

// Adds one range's counters and warnings (with file line numbers) to `info` and `report`, in
// file order. Call for every range, in order, then finish().
void replay(const std::filesystem::path& path, const RangeResult& r, ReplayState& st,
            SessionFileInfo& info, LoadReport& report);
void finish(const std::filesystem::path& path, const ReplayState& st, SessionFileInfo& info,
            LoadReport& report);

std::string where(const std::filesystem::path& p, std::uint64_t line);

}  // namespace imuwb::session::scan
