#include "record_scan.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace imuwb::session::scan {

namespace {

constexpr std::size_t kBlock = std::size_t{4} << 20;      // read size
constexpr std::size_t kMaxRecord = std::size_t{1} << 20;  // a longer "line" is garbage
constexpr std::size_t kMaxHeaderLine = std::size_t{16} << 20;
constexpr std::size_t kMaxOtherWarnings = kMaxListedWarnings;  // '#' lines, per range

// pread that retries EINTR; -1 on error (errno set).
ssize_t pread_full(int fd, char* buf, std::size_t n, std::uint64_t off) {
    for (;;) {
        const ssize_t got = ::pread(fd, buf, n, static_cast<off_t>(off));
        if (got >= 0 || errno != EINTR) return got;
    }
}

}  // namespace

std::string where(const std::filesystem::path& p, std::uint64_t line) {
    return p.string() + ":" + std::to_string(line) + ": ";
}

File::File(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
        error_ = path.string() + ": cannot open: " + std::strerror(errno);
        return;
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
        error_ = path.string() + ": cannot stat: " + std::strerror(errno);
        return;
    }
    size_ = st.st_size > 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
#ifdef POSIX_FADV_SEQUENTIAL
    ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
}

File::~File() {
    if (fd_ >= 0) ::close(fd_);
}

bool read_header(const std::filesystem::path& path, const File& file, nlohmann::json& meta,
                 std::uint64_t& body_offset, std::string& error) {
    std::string head;
    std::size_t nl1 = std::string::npos, nl2 = std::string::npos;
    char chunk[65536];
    while (nl2 == std::string::npos) {
        if (head.size() > kMaxHeaderLine) {
            error = where(path, nl1 == std::string::npos ? 1 : 2) +
                    "header line longer than 16 MiB (not a session file?)";
            return false;
        }
        const ssize_t n = pread_full(file.fd(), chunk, sizeof chunk, head.size());
        if (n < 0) {
            error = path.string() + ": read error at byte offset " + std::to_string(head.size()) +
                    ": " + std::strerror(errno);
            return false;
        }
        if (n == 0) break;
        const std::size_t from = head.size();
        head.append(chunk, static_cast<std::size_t>(n));
        if (nl1 == std::string::npos) nl1 = head.find('\n', from);
        if (nl1 != std::string::npos) nl2 = head.find('\n', std::max(from, nl1 + 1));
    }
    if (head.empty()) {
        error = path.string() + ": empty file (expected '" + std::string(format::kMagic) + "')";
        return false;
    }
    if (nl1 == std::string::npos) {
        // The first line is unfinished: say what it is if it already cannot be ours.
        if (!std::string_view(head).starts_with(
                std::string_view(format::kMagic)
                    .substr(0, std::min(head.size(), format::kMagic.size())))) {
            error = where(path, 1) + "not an IMU Workbench session (expected the first line '" +
                    std::string(format::kMagic) + "')";
        } else {
            error = where(path, 1) + "file ends inside the session header";
        }
        return false;
    }
    std::string_view line1(head.data(), nl1);
    if (!line1.empty() && line1.back() == '\r') line1.remove_suffix(1);
    if (!line1.starts_with("#IMUWB-SESSION ")) {
        error = where(path, 1) + "not an IMU Workbench session (expected the first line '" +
                std::string(format::kMagic) + "')";
        return false;
    }
    if (line1 != format::kMagic) {
        error = where(path, 1) + "unsupported session format version '" +
                std::string(line1.substr(15, 20)) + "' (this build reads version 1)";
        return false;
    }
    if (nl2 == std::string::npos) {
        error = head.size() == nl1 + 1
                    ? path.string() + ": file ends after the first line (expected '#META {json}')"
                    : where(path, 2) + "file ends inside the session header";
        return false;
    }
    const std::string_view line2(head.data() + nl1 + 1, nl2 - nl1 - 1);
    if (!line2.starts_with(format::kMetaPrefix)) {
        error = where(path, 2) + "expected the '#META {json}' metadata line";
        return false;
    }
    try {
        meta = nlohmann::json::parse(line2.substr(format::kMetaPrefix.size()));
    } catch (const std::exception& e) {
        error = where(path, 2) + "metadata is not valid JSON: " + e.what();
        return false;
    }
    if (!meta.is_object()) {
        error = where(path, 2) + "metadata must be a JSON object";
        return false;
    }
    body_offset = nl2 + 1;
    return true;
}

std::vector<std::uint64_t> split_points(const File& file, std::uint64_t body_offset,
                                        std::uint64_t target) {
    std::vector<std::uint64_t> points{body_offset};
    if (target == 0) return points;
    char window[65536];
    for (std::uint64_t p = body_offset + target; p < file.size(); p += target) {
        // The first line that starts at or after p: after the first '\n' at or after p - 1.
        std::uint64_t off = p - 1, start = 0;
        while (off < file.size() && off < p + kMaxRecord * 2) {
            const ssize_t n = pread_full(file.fd(), window, sizeof window, off);
            if (n <= 0) break;
            const void* nl = std::memchr(window, '\n', static_cast<std::size_t>(n));
            if (nl) {
                start = off + static_cast<std::uint64_t>(static_cast<const char*>(nl) - window) + 1;
                break;
            }
            off += static_cast<std::uint64_t>(n);
        }
        if (start > points.back() && start < file.size()) points.push_back(start);
    }
    return points;
}

RangeResult scan_range(const std::filesystem::path& path, const File& file, std::uint64_t begin,
                       std::uint64_t end, bool last, const LocalRecordFn& fn,
                       const std::function<bool(std::uint64_t bytes_done)>& keep_going) {
    RangeResult r;
    std::vector<char> buf(kBlock);
    std::size_t have = 0;            // bytes in buf
    std::uint64_t consumed = begin;  // file offset of buf[0]
    std::uint64_t next_read = begin;
    std::size_t bad_stored = 0, other_stored = 0;
    std::uint64_t other_unlisted = 0;
    bool want_first = true;
    format::Record rec;
    std::string err;

    auto other_warning = [&](std::uint64_t line, std::string text) {
        if (other_stored++ < kMaxOtherWarnings)
            r.warnings.push_back({line, false, std::move(text)});
        else
            ++other_unlisted;
    };
    auto bad_warning = [&](std::uint64_t line, std::string text) {
        if (bad_stored++ < kMaxListedWarnings) r.warnings.push_back({line, true, std::move(text)});
    };
    auto handle = [&](std::string_view line, std::uint64_t offset) -> bool {
        const std::uint64_t ln = ++r.lines;
        if (!line.empty() && line.front() == '#') {
            if (line.starts_with(format::kEndPrefix)) {
                try {
                    r.events.push_back(
                        {RangeResult::Event::Kind::End, ln,
                         nlohmann::json::parse(line.substr(format::kEndPrefix.size()))});
                    want_first = true;
                } catch (const std::exception& e) {
                    other_warning(
                        ln, std::string("summary trailer is not valid JSON (") + e.what() + ")");
                }
            } else if (line.starts_with(format::kResumePrefix)) {
                r.events.push_back({RangeResult::Event::Kind::Resume, ln, {}});
            } else {
                other_warning(ln, "unknown '#' line ignored");
            }
            return true;
        }
        if (want_first) {
            r.events.push_back({RangeResult::Event::Kind::FirstRecord, ln, {}});
            want_first = false;
        }
        if (!format::parse_record(line, rec, err)) {
            ++r.lines_bad;
            bad_warning(ln, "bad record at byte offset " + std::to_string(offset) + ": " + err);
            return true;
        }
        ++r.records;
        if (!fn(rec, ln)) {
            r.stopped = true;
            return false;
        }
        return true;
    };
    auto read_error = [&](std::uint64_t at) {
        r.error = path.string() + ": read error at byte offset " + std::to_string(at) + ": " +
                  std::strerror(errno);
    };

    for (;;) {
        if (next_read < end && have < buf.size()) {
            const std::size_t want = static_cast<std::size_t>(
                std::min<std::uint64_t>(buf.size() - have, end - next_read));
            const ssize_t n = pread_full(file.fd(), buf.data() + have, want, next_read);
            if (n < 0) {
                read_error(next_read);
                return r;
            }
            if (n == 0) end = next_read;  // the file is shorter than it was
            have += static_cast<std::size_t>(n);
            next_read += static_cast<std::uint64_t>(n);
        }
        const bool eof = next_read >= end;
        std::size_t pos = 0;
        while (pos < have) {
            const char* start = buf.data() + pos;
            const void* nl = std::memchr(start, '\n', have - pos);
            if (!nl) break;
            const std::size_t len = static_cast<std::size_t>(static_cast<const char*>(nl) - start);
            if (!handle(std::string_view(start, len), consumed + pos)) return r;
            pos += len + 1;
        }
        if (pos == 0 && have == buf.size()) {
            // A "line" longer than any record (kBlock >= kMaxRecord): skip to the next newline.
            ++r.lines_bad;
            bad_warning(r.lines + 1, "record longer than " + std::to_string(kMaxRecord) +
                                         " bytes at byte offset " + std::to_string(consumed) +
                                         " skipped");
            ++r.lines;
            have = 0;
            consumed = next_read;
            while (next_read < end) {
                const std::size_t want =
                    static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), end - next_read));
                const ssize_t n = pread_full(file.fd(), buf.data(), want, next_read);
                if (n < 0) {
                    read_error(next_read);
                    return r;
                }
                if (n == 0) {
                    end = next_read;
                    break;
                }
                const void* nl = std::memchr(buf.data(), '\n', static_cast<std::size_t>(n));
                next_read += static_cast<std::uint64_t>(n);
                if (nl) {
                    const std::size_t skip =
                        static_cast<std::size_t>(static_cast<const char*>(nl) - buf.data()) + 1;
                    have = static_cast<std::size_t>(n) - skip;
                    std::memmove(buf.data(), buf.data() + skip, have);
                    consumed = next_read - have;
                    break;
                }
                consumed = next_read;
            }
            continue;
        }
        if (pos > 0) {
            std::memmove(buf.data(), buf.data() + pos, have - pos);
            have -= pos;
            consumed += pos;
        }
        if (eof && have > 0) {
            if (last) {
                // The last record has no newline: a write cut short by a crash.
                const std::uint64_t ln = ++r.lines;
                r.events.push_back({RangeResult::Event::Kind::Truncated, ln, {}});
                other_warning(ln, "truncated last record (" + std::to_string(have) +
                                      " bytes at byte offset " + std::to_string(consumed) +
                                      ", no newline) dropped");
            } else if (!handle(std::string_view(buf.data(), have), consumed)) {
                return r;
            }
            have = 0;
        }
        if (keep_going && !keep_going(consumed - begin)) {
            r.stopped = true;
            return r;
        }
        if (eof && have == 0) break;
    }
    if (other_unlisted)
        r.warnings.push_back({0, false,
                              std::to_string(other_unlisted) +
                                  " more ignored '#' line warning(s) in this part of the file"});
    return r;
}

void replay(const std::filesystem::path& path, const RangeResult& r, ReplayState& st,
            SessionFileInfo& info, LoadReport& report) {
    const std::uint64_t base = st.line_base;
    for (const auto& w : r.warnings) {
        if (w.counted_bad && st.bad_listed++ >= kMaxListedWarnings) continue;
        report.warnings.push_back((w.line ? where(path, base + w.line) : path.string() + ": ") +
                                  w.text);
    }
    for (const auto& e : r.events) {
        switch (e.kind) {
            case RangeResult::Event::Kind::FirstRecord:
                if (st.after_end) {
                    report.warnings.push_back(
                        where(path, base + e.line) +
                        "records after the #END trailer (file appended to after close?)");
                    st.after_end = false;
                    info.closed_cleanly = false;
                }
                break;
            case RangeResult::Event::Kind::End:
                info.trailer = e.trailer;
                info.closed_cleanly = true;
                st.after_end = true;
                break;
            case RangeResult::Event::Kind::Resume:  // closed, then recording again: not "after"
                st.after_end = false;
                info.closed_cleanly = false;  // until the next #END
                ++info.resumes;
                break;
            case RangeResult::Event::Kind::Truncated:
                info.closed_cleanly = false;
                st.after_end = false;
                break;
        }
    }
    report.lines_bad += r.lines_bad;
    info.records += r.records;
    st.line_base = base + r.lines;
}

void finish(const std::filesystem::path& path, const ReplayState&, SessionFileInfo& info,
            LoadReport& report) {
    if (!info.closed_cleanly) {
        report.closed_cleanly = false;
        report.warnings.push_back(
            path.string() +
            ": the recording was not closed cleanly (no #END trailer: crash, kill or "
            "power loss); everything up to the last flush was loaded");
    }
}

}  // namespace imuwb::session::scan
