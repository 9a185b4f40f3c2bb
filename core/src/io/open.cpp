#include "imuwb/io/open.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>

#include "cached_open.hpp"
#include "imuwb/bag1/reader.hpp"
#include "imuwb/bag2/bag2.hpp"
#include "imuwb/matlab/mat_file.hpp"
#include "imuwb/session/raw.hpp"
#include "imuwb/session/reader.hpp"

namespace imuwb::io {

using session::load_error;
using session::LoadResult;

const char* to_string(FileFormat f) noexcept {
    switch (f) {
        case FileFormat::Unknown:
            return "unknown";
        case FileFormat::ImuwbSession:
            return "imuwb-session";
        case FileFormat::VectorNavRaw:
            return "vectornav-raw";
        case FileFormat::Csv:
            return "csv";
        case FileFormat::Ros1Bag:
            return "ros1-bag";
        case FileFormat::Ros2Sqlite:
            return "ros2-sqlite";
        case FileFormat::Mcap:
            return "mcap";
        case FileFormat::Matlab:
            return "matlab";
    }
    return "unknown";
}

FileFormat sniff_bytes(std::string_view h) noexcept {
    using namespace std::string_view_literals;
    if (h.starts_with("#IMUWB-SESSION ")) return FileFormat::ImuwbSession;
    if (h.starts_with("#ROSBAG V")) return FileFormat::Ros1Bag;
    if (h.starts_with("SQLite format 3\0"sv)) return FileFormat::Ros2Sqlite;
    if (h.starts_with("\x89MCAP"sv)) return FileFormat::Mcap;
    if (h.starts_with("MATLAB 5.0") || h.starts_with("MATLAB 7.3")) return FileFormat::Matlab;
    // A v5 file whose descriptive text was replaced: the version and endian indicator at bytes
    // 124-127 (0x0100, "IM" as written little-endian, "MI" big-endian) still say what it is.
    if (h.size() >= 128 &&
        ((h.substr(124, 4) == "\x00\x01IM"sv) || (h.substr(124, 4) == "\x01\x00MI"sv)))
        return FileFormat::Matlab;
    if (h.starts_with("\x89HDF\r\n\x1a\n"sv) ||
        (h.size() >= 520 && h.substr(512, 8) == "\x89HDF\r\n\x1a\n"sv))
        return FileFormat::Matlab;
    if (session::looks_like_vectornav_raw(h)) {
        // A CSV with a raw column also holds "$VN": it has delimiters before the first '$'
        // on the same line.
        const auto p = h.find("$VN");
        const auto line_start = h.rfind('\n', p);
        const auto before =
            h.substr(line_start == std::string_view::npos ? 0 : line_start + 1,
                     p - (line_start == std::string_view::npos ? 0 : line_start + 1));
        const bool quoted_cell = before.find(',') != std::string_view::npos ||
                                 before.find('\t') != std::string_view::npos ||
                                 before.find(';') != std::string_view::npos;
        const auto first_nl = h.find('\n');
        const bool header_first = first_nl != std::string_view::npos && first_nl < p &&
                                  h.substr(0, first_nl).find(',') != std::string_view::npos &&
                                  h.substr(0, first_nl).find('$') == std::string_view::npos;
        if (!(quoted_cell && header_first)) return FileFormat::VectorNavRaw;
    }
    // Text: no NUL and mostly printable in the head.
    std::size_t printable = 0, checked = 0;
    for (unsigned char c : h.substr(0, 4096)) {
        ++checked;
        if (c == 0) return FileFormat::Unknown;
        if ((c >= 0x20 && c < 0x7F) || c == '\n' || c == '\r' || c == '\t' || c >= 0x80)
            ++printable;
    }
    if (checked > 0 && printable * 100 >= checked * 98) return FileFormat::Csv;
    return FileFormat::Unknown;
}

FileFormat sniff_file(const std::filesystem::path& path, std::string* error) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        const auto f = bag2::resolve_bag_file(path);
        if (f.empty()) {
            if (error) *error = path.string() + ": a folder without a .db3 or .mcap bag file";
            return FileFormat::Unknown;
        }
        return sniff_file(f, error);
    }
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (error) *error = path.string() + ": cannot open: " + std::strerror(errno);
        return FileFormat::Unknown;
    }
    char buf[4096];
    std::size_t have = 0;
    while (have < sizeof buf) {
        const ssize_t n = ::read(fd, buf + have, sizeof buf - have);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        have += static_cast<std::size_t>(n);
    }
    ::close(fd);
    if (have == 0) {
        if (error) *error = path.string() + ": empty file";
        return FileFormat::Unknown;
    }
    const FileFormat f = sniff_bytes(std::string_view(buf, have));
    if (f == FileFormat::Unknown && error)
        *error = path.string() +
                 ": unrecognised file format (binary data that is not a session, bag, .mat "
                 "or VectorNav capture)";
    return f;
}

namespace {

LoadResult wrap(session::Session s) {
    LoadResult r;
    r.session = std::move(s);
    return r;
}

LoadResult status_result(Status st, std::string msg, session::Session s) {
    if (st == Status::Ok) return wrap(std::move(s));
    LoadResult r;
    r.status = st;
    r.message = std::move(msg);
    return r;
}

LoadResult decode_file(const std::filesystem::path& path, FileFormat f, const OpenOptions& opt,
                       const std::string& err) {
    try {
        switch (f) {
            case FileFormat::Unknown:
                return load_error(err);
            case FileFormat::ImuwbSession:
                return session::load_session(path, opt.progress);
            case FileFormat::VectorNavRaw: {
                session::RawOptions ro;
                ro.rate_hz = opt.rate_hz;
                ro.progress = opt.progress;
                return session::load_vectornav_raw(path, ro);
            }
            case FileFormat::Csv: {
                session::CsvOptions co = opt.csv;
                if (opt.rate_hz > 0) co.rate_hz = opt.rate_hz;
                if (!co.progress) co.progress = opt.progress;
                return session::load_csv(path, co);
            }
            case FileFormat::Ros1Bag: {
                bag1::ReadOptions bo;
                bo.topic = opt.topic;
                auto r = bag1::read_bag(path, bo, opt.progress);
                return status_result(r.status, r.error, std::move(r.session));
            }
            case FileFormat::Ros2Sqlite:
            case FileFormat::Mcap: {
                bag2::LoadOptions bo;
                bo.topic = opt.topic;
                auto r = bag2::load_bag2(path, bo, opt.progress);
                return status_result(r.status, r.error, std::move(r.session));
            }
            case FileFormat::Matlab: {
                matlab::ReadOptions mo;
                mo.variable = opt.variable;
                mo.layout = opt.mat_layout;
                mo.rate_hz = opt.rate_hz;
                mo.progress = opt.progress;
                auto r = matlab::read_mat(path, mo);
                return wrap(std::move(r.session));
            }
        }
        return load_error(path.string() + ": unsupported format");
    } catch (const std::exception& e) {
        // Loaders of other areas report some failures by exception (e.g. matlab::MatError).
        std::string m = e.what();
        if (m.find(path.string()) == std::string::npos) m = path.string() + ": " + m;
        return load_error(m);
    }
}

}  // namespace

LoadResult open_session(const std::filesystem::path& path, const OpenOptions& opt) {
    std::string err;
    FileFormat f = FileFormat::Unknown;
    try {
        f = opt.force != FileFormat::Unknown ? opt.force : sniff_file(path, &err);
    } catch (const std::exception& e) {
        return load_error(path.string() + ": " + e.what());
    }
    if (f == FileFormat::Unknown) return load_error(err);
    return open_cached(path, f, opt, [&] { return decode_file(path, f, opt, err); });
}

}  // namespace imuwb::io
