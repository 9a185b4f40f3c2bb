#pragma once
// The column cache (issue 15, item 2): a decoded session kept beside its source as one binary
// file, so that opening it again maps the columns instead of decoding the source again.
//
// Layout (all integers little-endian), docs/session-format.md "Column cache":
//   0   "IMUWBCC\n"            magic
//   8   u32 format version     kColumnCacheVersion
//   12  u32 header bytes       H (at most kMaxHeaderBytes)
//   16  u64 file bytes         the whole file's size as written (a cut file is refused)
//   24  CBOR header            the key, the session's fields, and where each array lies
//   ... arrays, each at a multiple of 4096 bytes: the time column (f64), then each channel
//       (f32 or f64, as held in memory)
//
// The key says what the cache was made from: the source's size, modification time, inode and a
// hash of its first and last 64 KiB, plus `options` (what the caller's loader depends on: the
// decoders' version, the format, a given rate, a topic). A cache whose key differs is stale. The
// samples themselves are not checksummed (that would read every page): the file is written under
// a temporary name and renamed into place, so it is whole or absent.
//
// The cache is derived data and never the only copy of anything: it may be deleted at any time.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "imuwb/session/session.hpp"

namespace imuwb::session {

inline constexpr std::uint32_t kColumnCacheVersion = 1;
inline constexpr std::uint32_t kMaxHeaderBytes = 64u << 20;

struct CacheKey {
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;
    std::uint64_t inode = 0;
    std::uint64_t ends_hash = 0;  // FNV-1a of the first and last 64 KiB
    std::string options;

    friend bool operator==(const CacheKey&, const CacheKey&) = default;
};

// The key of `source` as it is now; nullopt with the reason in `why` when it cannot be read.
std::optional<CacheKey> cache_key_of(const std::filesystem::path& source, std::string options,
                                     std::string* why = nullptr);

struct CacheRead {
    bool ok = false;
    std::string why;  // not ok: what was wrong, naming the file (and byte offset where one applies)
    CacheKey key;     // ok: the key the cache was made with
    Session session;  // ok: channels mapped from the cache file, the time column in memory
};

// Reads a cache file. With `expect`, a cache made from anything else is refused as stale (before
// any array is read). Without `read_time` the session's time column is left empty (a caller that
// holds it already). Never throws for a bad file.
CacheRead read_column_cache(const std::filesystem::path& cache, const CacheKey* expect = nullptr,
                            bool read_time = true);

// Writes `s` as the cache of `key` at `cache` (a temporary file in the same folder, renamed over
// it). Returns "" on success, else the reason naming the file; nothing is left behind on failure
// or when `cancel` is set while it writes ("cancelled").
std::string write_column_cache(const std::filesystem::path& cache, const Session& s,
                               const CacheKey& key, const std::atomic<bool>* cancel = nullptr);

}  // namespace imuwb::session
