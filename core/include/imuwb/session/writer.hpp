#pragma once
// SessionWriter: the crash-safe, append-only recorder of the session format (format.hpp,
// docs/session-format.md).
//
// Every received frame is appended to an in-memory buffer; a background thread hands the buffer
// to the kernel (write(2)) at least every 200 ms and then fdatasync()s it, so that after kill -9
// everything up to the last flush is in the file, and after power loss everything up to the last
// sync. close() (or the destructor) flushes, writes the #END summary trailer and syncs.
// All members are thread-safe.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

#include "imuwb/session/session.hpp"

namespace imuwb::session {

// What the header of a recording says (the #META line).
struct RecordingInfo {
    DeviceInfo device;                                 // model, hardware revision, serial, fw
    nlohmann::json config = nlohmann::json::object();  // e.g. {"async_type":"YMR",
                                                       // "rate_hz":40,"baud":115200,
                                                       // "binary_outputs":[...]}
    std::string host;                                  // host name; empty: taken from gethostname()
    std::string software;                              // empty: "imu-workbench <IMUWB_VERSION>"
    std::string notes;                                 // user notes
    nlohmann::json extra = nlohmann::json::object();   // anything else, kept under "extra"
};

struct WriterOptions {
    std::chrono::milliseconds flush_interval{100};  // <= 200 ms, the format's promise
    bool sync = true;                               // fdatasync after each flush
    // false: open() refuses a path that exists (nothing recorded is ever replaced unasked);
    // true: an existing file is truncated (the user said so: a dialog, `record --replace`).
    bool replace_existing = false;
    // true: the header's start_utc, start_unix_ns and start_monotonic_ns are the epoch (0), so
    // that the file depends only on what is written (the offline simulator's byte-identical
    // sessions).
    bool epoch_start = false;
};

struct WriterCounts {
    std::uint64_t lines = 0;    // Line records
    std::uint64_t bytes = 0;    // Bytes records
    std::uint64_t markers = 0;  // Marker records
    std::uint64_t received_bytes = 0;
    std::int64_t first_ns = 0, last_ns = 0;
};

class SessionWriter {
  public:
    SessionWriter() = default;
    ~SessionWriter();
    SessionWriter(const SessionWriter&) = delete;
    SessionWriter& operator=(const SessionWriter&) = delete;

    // Creates `path` (truncates it only with options.replace_existing) and writes the header.
    // Throws std::runtime_error naming the file and the system error ("already exists" when
    // the file is there and replacing was not asked for).
    void open(const std::filesystem::path& path, const RecordingInfo& info,
              WriterOptions options = {});
    bool is_open() const;

    // The exact bytes of one received frame (an ASCII line with its ending, a binary packet, or
    // bytes that are neither), received at host monotonic time `time_ns`.
    void write_received(std::int64_t time_ns, std::string_view bytes);
    // Convenience: an ASCII line received as `line` + "\r\n".
    void write_line(std::int64_t time_ns, std::string_view line);
    // A marker record: "GAP" (reconnect; json e.g. {"reason":"port closed"}), "NOTE", ...
    void write_marker(std::int64_t time_ns, std::string_view type,
                      const nlohmann::json& json = nlohmann::json::object());

    // Hands everything buffered to the kernel now (and syncs if options.sync).
    void flush();
    // Flushes, writes the #END trailer, syncs and closes. Safe to call twice. Throws
    // std::runtime_error on an I/O error (the data written before it stays in the file).
    void close();
    // Reopens the file of the last open(), after close(), for appending: writes a
    // "#RESUME {json}" line (`why` plus the wall-clock and monotonic time) and goes on recording
    // into the same session; counts() go on from where they were, so the next #END counts the
    // whole file. No-op while open. Throws std::runtime_error naming the file.
    void resume(const nlohmann::json& why = nlohmann::json::object());

    WriterCounts counts() const;
    const std::filesystem::path& path() const noexcept { return path_; }

    // steady_clock now, in ns (the clock of time_ns).
    static std::int64_t now_ns() noexcept;

  private:
    // Called with neither mutex held. Lock order everywhere: io_mu_, then mu_ (never the other
    // way round), and mu_ is never held across a write(2).
    void flush_buffered();
    void flusher_loop(std::stop_token st);

    mutable std::mutex mu_;  // buffer_, fd_, counts_, failed_, error_, options_
    std::mutex io_mu_;       // one writer of the file at a time; owns spare_
    std::condition_variable_any cv_;
    std::string buffer_;
    std::string spare_;
    int fd_ = -1;
    bool failed_ = false;
    std::string error_;
    WriterOptions options_;
    WriterCounts counts_;
    std::filesystem::path path_;
    std::jthread flusher_;
};

}  // namespace imuwb::session
