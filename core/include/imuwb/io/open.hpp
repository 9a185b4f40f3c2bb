#pragma once
// ONE "open any session" entry point: sniffs the file and calls the right loader.
//
//   imuwb::io::OpenOptions opt;                 // all optional
//   auto r = imuwb::io::open_session("run.bag", opt);
//   if (r.ok()) use(r.session); else show(r.message);  // r.message names file + offset + reason
//
// Recognised (by content, not by extension):
//   our session format ("#IMUWB-SESSION"), ROS 1 bag ("#ROSBAG V2.0"), ROS 2 sqlite ("SQLite
//   format 3") and MCAP ("\x89MCAP0\r\n") bags (also a rosbag2 folder), MATLAB v5 ("MATLAB 5.0")
//   and v7.3 (HDF5, "\x89HDF" at 0 or 512), raw VectorNav bytes (a "$VN" line near the start),
//   CSV / numeric text (everything else that is text).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "imuwb/common/progress.hpp"
#include "imuwb/matlab/mat_file.hpp"
#include "imuwb/session/column_cache.hpp"
#include "imuwb/session/csv.hpp"
#include "imuwb/session/load.hpp"

namespace imuwb::io {

enum class FileFormat {
    Unknown,
    ImuwbSession,
    VectorNavRaw,
    Csv,
    Ros1Bag,
    Ros2Sqlite,
    Mcap,
    Matlab
};

const char* to_string(FileFormat f) noexcept;

// Sniffs the first bytes of a file (at least 1 KiB when available; the HDF5 check looks at 512).
FileFormat sniff_bytes(std::string_view head) noexcept;
// Sniffs a file (or a rosbag2 folder). Unknown with `error` set when it cannot be read.
FileFormat sniff_file(const std::filesystem::path& path, std::string* error = nullptr);

struct CacheWrite;  // below

struct OpenOptions {
    double rate_hz = 0.0;  // files without timestamps (raw logs, CSV without a time column, .mat)
    std::string topic;     // bags: the topic to load (empty: the only IMU topic)
    std::string variable;  // .mat: the variable (empty: the first usable one)
    // .mat plain matrices: the columns (matlab::parse_layout_spec) instead of the guess.
    std::optional<matlab::ColumnLayout> mat_layout;
    // CSV: column map (file column -> channel, "-" drops), time column ("-" none), time unit,
    // delimiter, header. rate_hz above is copied into it.
    session::CsvOptions csv;
    FileFormat force = FileFormat::Unknown;  // skip sniffing
    ProgressFn progress;
    // The column cache (session/column_cache.hpp): a file of this many MiB or more is decoded
    // once and its columns mapped from the cache on every later open. Off where false, or where
    // the environment says IMUWB_COLUMN_CACHE=off; IMUWB_COLUMN_CACHE_MIN_MB overrides the size.
    // .mat files read with a given column layout are not cached.
    bool column_cache = true;
    std::uint64_t column_cache_min_bytes = std::uint64_t{128} << 20;
    // Where set, a cache to be written is left here instead of written before open_session
    // returns (the workstation shows the session first and writes the cache beside its analysis).
    std::optional<CacheWrite>* deferred_cache_write = nullptr;
};

// A column cache write left for later (OpenOptions::deferred_cache_write).
struct CacheWrite {
    std::filesystem::path cache;
    session::CacheKey key;
    std::string stale;  // why the cache there was not used ("" when there was none)
    // Writes `s`, the session as open_session returned it (before any change), from any thread;
    // stops early, leaving nothing behind, once `cancel` is set. Returns the note for
    // LoadReport::column_cache ("written to <file>", "not written: <why>").
    std::string run(const session::Session& s, const std::atomic<bool>* cancel = nullptr) const;
};

// Where the column cache of `source` lives: beside it (`<file>.imuwbcache`) where its folder is
// writable, else in IMUWB_COLUMN_CACHE_DIR, $XDG_CACHE_HOME/imu-workbench/columns or
// ~/.cache/imu-workbench/columns, named after the source's absolute path. IMUWB_COLUMN_CACHE_DIR,
// when set, is used for every source.
std::filesystem::path column_cache_path(const std::filesystem::path& source);

// Loads any supported file. Never throws for bad input: status Error with a message naming the
// file and what was wrong. LoadReport::loader/clock say which loader and clock were used.
session::LoadResult open_session(const std::filesystem::path& path,
                                 const OpenOptions& options = {});

}  // namespace imuwb::io
