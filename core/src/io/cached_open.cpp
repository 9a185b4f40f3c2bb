// open_session's column cache (cached_open.hpp): where the cache lives, what its key holds, and
// the fall back to decoding.
#include "cached_open.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <system_error>

#include "imuwb/common/env.hpp"
#include "imuwb/common/fnv1a.hpp"
#include "imuwb/session/column_cache.hpp"
#include "imuwb/session/csv.hpp"
#include "imuwb_decoders_hash.hpp"  // generated: IMUWB_DECODERS_HASH (core/CMakeLists.txt)

namespace imuwb::io {

namespace fs = std::filesystem;
using session::LoadResult;

namespace {

bool disabled_by_env() {
    const char* v = env_value("IMUWB_COLUMN_CACHE");
    return v &&
           (std::strcmp(v, "off") == 0 || std::strcmp(v, "0") == 0 || std::strcmp(v, "no") == 0);
}

std::uint64_t min_bytes(const OpenOptions& o) {
    return env_mib("IMUWB_COLUMN_CACHE_MIN_MB").value_or(o.column_cache_min_bytes);
}

// What a load of format `f` depends on besides the file's bytes; nullopt: not cached.
std::optional<std::string> cache_options(FileFormat f, const OpenOptions& o) {
    std::string s = std::string("decoders=") + IMUWB_DECODERS_HASH + ";format=" + to_string(f);
    char rate[64];
    std::snprintf(rate, sizeof rate, ";rate=%a", o.rate_hz);
    switch (f) {
        case FileFormat::ImuwbSession:
            return s;
        case FileFormat::VectorNavRaw:
            return s + rate;
        case FileFormat::Ros1Bag:
        case FileFormat::Ros2Sqlite:
        case FileFormat::Mcap:
            return s + ";topic=" + o.topic;
        case FileFormat::Matlab:
            if (o.mat_layout) return std::nullopt;
            return s + ";variable=" + o.variable + rate;
        case FileFormat::Csv: {
            // Every option that changes what is loaded (the rate as open_session applies it;
            // threads and progress do not change it).
            const session::CsvOptions& c = o.csv;
            const double r = o.rate_hz > 0 ? o.rate_hz : c.rate_hz;
            char csv_rate[64];
            std::snprintf(csv_rate, sizeof csv_rate, "%a", r);
            const nlohmann::json j = {{"delimiter", static_cast<int>(c.delimiter)},
                                      {"header", c.has_header ? (*c.has_header ? 1 : 0) : -1},
                                      {"time_column", c.time_column},
                                      {"time_unit", session::to_string(c.time_unit)},
                                      {"column_map", c.column_map},
                                      {"raw", c.use_raw_column},
                                      {"rate", csv_rate}};
            return s + ";csv=" + j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
        }
        case FileFormat::Unknown:
            break;
    }
    return std::nullopt;
}

fs::path absolute_of(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::weakly_canonical(p, ec);
    if (ec) a = fs::absolute(p, ec);
    return ec ? p : a;
}

fs::path named_in(const fs::path& dir, const fs::path& source) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(fnv1a(absolute_of(source).string())));
    return dir / (std::string(hex) + "-" + source.filename().string() + ".imuwbcache");
}

// Warnings name the file as it was spelled when the cache was written; name it as now.
void respell(session::Session& s, const std::string& was, const std::string& now) {
    if (was == now) return;
    for (auto& w : s.report.warnings)
        if (w.size() > was.size() && w.compare(0, was.size(), was) == 0 && w[was.size()] == ':')
            w = now + w.substr(was.size());
    s.source_path = now;
}

}  // namespace

std::string CacheWrite::run(const session::Session& s, const std::atomic<bool>* cancel) const {
    std::error_code ec;
    fs::create_directories(cache.parent_path(), ec);
    if (const std::string err = session::write_column_cache(cache, s, key, cancel); !err.empty())
        return "not written: " + err;
    return "written to " + cache.string() +
           (stale.empty() ? std::string() : " (the old one: " + stale + ")");
}

fs::path column_cache_path(const fs::path& source) {
    if (const char* forced = env_value("IMUWB_COLUMN_CACHE_DIR")) return named_in(forced, source);
    const fs::path dir = source.has_parent_path() ? source.parent_path() : fs::path(".");
    if (::access(dir.c_str(), W_OK) == 0)
        return source.parent_path() / (source.filename().string() + ".imuwbcache");
    fs::path base;
    if (const char* xdg = env_value("XDG_CACHE_HOME"))
        base = xdg;
    else if (const char* home = env_value("HOME"))
        base = fs::path(home) / ".cache";
    else
        base = fs::temp_directory_path();
    return named_in(base / "imu-workbench" / "columns", source);
}

LoadResult open_cached(const fs::path& path, FileFormat format, const OpenOptions& opt,
                       const std::function<LoadResult()>& decode) {
    if (!opt.column_cache || disabled_by_env()) return decode();
    const std::optional<std::string> options = cache_options(format, opt);
    struct stat st {};
    if (!options || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
        static_cast<std::uint64_t>(st.st_size) < min_bytes(opt))
        return decode();
    const std::optional<session::CacheKey> key = session::cache_key_of(path, *options);
    if (!key) return decode();
    const fs::path cache = column_cache_path(path);
    std::string stale;
    std::error_code ec;
    if (fs::exists(cache, ec)) {
        session::CacheRead c = session::read_column_cache(cache, &*key);
        if (c.ok) {
            LoadResult r;
            r.session = std::move(c.session);
            respell(r.session, r.session.source_path, path.string());
            r.session.report.column_cache = "read from " + cache.string();
            report_progress(opt.progress, 1.0);
            return r;
        }
        stale = c.why;
    }
    LoadResult r = decode();
    if (!r.ok()) return r;
    auto& note = r.session.report.column_cache;
    // A file that changed while it was decoded (a recording still going) is not cached.
    const std::optional<session::CacheKey> after = session::cache_key_of(path, *options);
    if (!after || !(*after == *key)) {
        note = "not written: " + path.string() + " changed while it was read";
        return r;
    }
    CacheWrite job{cache, *key, stale};
    if (opt.deferred_cache_write) {
        note = "to be written to " + cache.string();
        *opt.deferred_cache_write = std::move(job);
        return r;
    }
    note = job.run(r.session);
    if (note.rfind("written to ", 0) != 0) return r;
    // The columns from the cache's mappings instead of memory: the analysis then holds only the
    // pages it is reading (Column::drop_resident), as for a session that was read from the cache.
    session::CacheRead c = session::read_column_cache(cache, &*key, false);
    if (c.ok && c.session.channels.size() == r.session.channels.size())
        for (std::size_t i = 0; i < c.session.channels.size(); ++i)
            r.session.channels[i].values = std::move(c.session.channels[i].values);
    return r;
}

}  // namespace imuwb::io
