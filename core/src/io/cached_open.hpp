#pragma once
// Private to io: open_session's use of the column cache (session/column_cache.hpp).
#include <filesystem>
#include <functional>

#include "imuwb/io/open.hpp"

namespace imuwb::io {

// The session of `path` from its column cache when the cache is current, else from `decode()`
// (then written to the cache for the next open). The cache never changes what is loaded: any
// failure to read or write it falls back to decoding, noted in report.column_cache.
session::LoadResult open_cached(const std::filesystem::path& path, FileFormat format,
                                const OpenOptions& options,
                                const std::function<session::LoadResult()>& decode);

}  // namespace imuwb::io
