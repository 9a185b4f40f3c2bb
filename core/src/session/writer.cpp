#include "imuwb/session/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "imuwb/session/format.hpp"

#ifndef IMUWB_VERSION
#define IMUWB_VERSION "0"
#endif

namespace imuwb::session {

namespace {

std::string iso_utc(std::chrono::system_clock::time_point tp) {
    const std::time_t t = std::chrono::system_clock::to_time_t(tp);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[96];
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(tp.time_since_epoch()).count() % 1000;
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<int>(ms));
    return buf;
}

// Writes all of `data`; returns errno or 0.
int write_all(int fd, std::string_view data) {
    while (!data.empty()) {
        const ssize_t n = ::write(fd, data.data(), data.size());
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        data.remove_prefix(static_cast<std::size_t>(n));
    }
    return 0;
}

}  // namespace

std::int64_t SessionWriter::now_ns() noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

SessionWriter::~SessionWriter() {
    try {
        close();
    } catch (...) {
        // A destructor cannot report; the data flushed so far stays in the file.
    }
}

bool SessionWriter::is_open() const {
    std::lock_guard lock(mu_);
    return fd_ >= 0;
}

void SessionWriter::open(const std::filesystem::path& path, const RecordingInfo& info,
                         WriterOptions options) {
    close();
    const int mode = options.replace_existing ? O_TRUNC : O_EXCL;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | mode | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST)
        throw std::runtime_error(path.string() +
                                 ": already exists; nothing was replaced (choose another name, "
                                 "or allow replacing it)");
    if (fd < 0)
        throw std::runtime_error(path.string() +
                                 ": cannot create session file: " + std::strerror(errno));
    if (options.flush_interval > std::chrono::milliseconds(200) ||
        options.flush_interval <= std::chrono::milliseconds(0))
        options.flush_interval = std::chrono::milliseconds(200);

    nlohmann::json meta = nlohmann::json::object();
    meta["format"] = "imuwb-session";
    meta["version"] = format::kVersion;
    const auto wall = options.epoch_start ? std::chrono::system_clock::time_point{}
                                          : std::chrono::system_clock::now();
    meta["start_utc"] = iso_utc(wall);
    meta["start_unix_ns"] =
        std::chrono::duration_cast<std::chrono::nanoseconds>(wall.time_since_epoch()).count();
    meta["start_monotonic_ns"] = options.epoch_start ? 0 : now_ns();
    meta["clock"] = "host-monotonic";
    meta["device"] = {{"model", info.device.model},
                      {"hardware_revision", info.device.hardware_revision},
                      {"serial", info.device.serial},
                      {"firmware", info.device.firmware}};
    meta["config"] = info.config.is_null() ? nlohmann::json::object() : info.config;
    std::string host = info.host;
    if (host.empty()) {
        char buf[256] = {};
        if (::gethostname(buf, sizeof buf - 1) == 0) host = buf;
    }
    meta["host"] = host;
    meta["software"] =
        info.software.empty() ? std::string("imu-workbench ") + IMUWB_VERSION : info.software;
    meta["notes"] = info.notes;
    meta["extra"] = info.extra.is_null() ? nlohmann::json::object() : info.extra;

    std::string header;
    header.append(format::kMagic).push_back('\n');
    header.append(format::kMetaPrefix);
    header.append(meta.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace));
    header.push_back('\n');
    if (const int e = write_all(fd, header)) {
        ::close(fd);
        throw std::runtime_error(path.string() +
                                 ": cannot write session header: " + std::strerror(e));
    }
    if (options.sync) ::fdatasync(fd);

    {
        std::lock_guard lock(mu_);
        fd_ = fd;
        path_ = path;
        options_ = options;
        counts_ = {};
        failed_ = false;
        error_.clear();
        buffer_.clear();
        buffer_.reserve(1 << 16);
    }
    flusher_ = std::jthread([this](std::stop_token st) { flusher_loop(st); });
}

void SessionWriter::write_received(std::int64_t time_ns, std::string_view bytes) {
    std::lock_guard lock(mu_);
    if (fd_ < 0) return;
    format::append_received(buffer_, time_ns, bytes);
    if (format::is_line_record(bytes))
        ++counts_.lines;
    else
        ++counts_.bytes;
    counts_.received_bytes += bytes.size();
    if (counts_.lines + counts_.bytes == 1) counts_.first_ns = time_ns;
    counts_.last_ns = time_ns;
}

void SessionWriter::write_line(std::int64_t time_ns, std::string_view line) {
    std::string b;
    b.reserve(line.size() + 2);
    b.append(line).append("\r\n");
    write_received(time_ns, b);
}

void SessionWriter::write_marker(std::int64_t time_ns, std::string_view type,
                                 const nlohmann::json& json) {
    const std::string text = json.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
    std::lock_guard lock(mu_);
    if (fd_ < 0) return;
    format::append_marker(buffer_, time_ns, type, text);
    ++counts_.markers;
}

void SessionWriter::flush_buffered() {
    std::lock_guard io(io_mu_);
    int fd = -1;
    bool sync = false;
    {
        std::lock_guard lock(mu_);
        if (fd_ < 0 || buffer_.empty()) return;
        std::swap(buffer_, spare_);
        fd = fd_;
        sync = options_.sync;
    }
    // Writing happens without mu_ so that the receiving thread never waits for the disk.
    int e = write_all(fd, spare_);
    if (!e && sync && ::fdatasync(fd) != 0 && errno != EINVAL) e = errno;
    spare_.clear();
    if (e) {
        std::lock_guard lock(mu_);
        if (!failed_) {
            failed_ = true;
            error_ = path_.string() + ": write failed: " + std::strerror(e);
        }
    }
}

void SessionWriter::flush() {
    flush_buffered();
}

void SessionWriter::flusher_loop(std::stop_token st) {
    while (!st.stop_requested()) {
        {
            std::unique_lock lock(mu_);
            cv_.wait_for(lock, st, options_.flush_interval, [] { return false; });
        }
        if (st.stop_requested()) break;
        flush_buffered();
    }
}

void SessionWriter::close() {
    if (flusher_.joinable()) {
        flusher_.request_stop();
        flusher_.join();
    }
    flush_buffered();
    // The trailer and the close under both locks (in order): nothing else writes meanwhile.
    std::lock_guard io(io_mu_);
    std::lock_guard lock(mu_);
    if (fd_ < 0) return;
    if (!buffer_.empty()) {  // written by another thread after the flush above
        if (const int e = write_all(fd_, buffer_); e && !failed_) {
            failed_ = true;
            error_ = path_.string() + ": write failed: " + std::strerror(e);
        }
        buffer_.clear();
    }
    nlohmann::json end = {
        {"lines", counts_.lines},
        {"bytes_records", counts_.bytes},
        {"markers", counts_.markers},
        {"received_bytes", counts_.received_bytes},
        {"first_ns", counts_.first_ns},
        {"last_ns", counts_.last_ns},
        {"duration_s", static_cast<double>(counts_.last_ns - counts_.first_ns) * 1e-9},
        {"closed", "clean"}};
    std::string trailer(format::kEndPrefix);
    trailer.append(end.dump()).push_back('\n');
    int e = write_all(fd_, trailer);
    if (!e && options_.sync && ::fdatasync(fd_) != 0 && errno != EINVAL) e = errno;
    if (::close(fd_) != 0 && !e) e = errno;
    fd_ = -1;
    if (e && !failed_) {
        failed_ = true;
        error_ = path_.string() + ": closing failed: " + std::strerror(e);
    }
    if (failed_) {
        failed_ = false;
        throw std::runtime_error(error_);
    }
}

void SessionWriter::resume(const nlohmann::json& why) {
    std::filesystem::path path;
    {
        std::lock_guard lock(mu_);
        if (fd_ >= 0) return;
        path = path_;
    }
    if (path.empty()) throw std::runtime_error("resume: no session file was opened");
    if (flusher_.joinable()) {
        flusher_.request_stop();
        flusher_.join();
    }
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0)
        throw std::runtime_error(
            path.string() + ": cannot reopen the session file to resume: " + std::strerror(errno));
    nlohmann::json j = why.is_object() ? why : nlohmann::json::object();
    j["resume_utc"] = iso_utc(std::chrono::system_clock::now());
    j["resume_monotonic_ns"] = now_ns();
    std::string line(format::kResumePrefix);
    line.append(j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace)).push_back('\n');
    const int e = write_all(fd, line);
    if (e) {
        ::close(fd);
        throw std::runtime_error(path.string() +
                                 ": cannot resume the session file: " + std::strerror(e));
    }
    {
        std::lock_guard lock(mu_);
        if (options_.sync) ::fdatasync(fd);
        fd_ = fd;
        failed_ = false;
        error_.clear();
        buffer_.clear();
    }
    flusher_ = std::jthread([this](std::stop_token st) { flusher_loop(st); });
}

WriterCounts SessionWriter::counts() const {
    std::lock_guard lock(mu_);
    return counts_;
}

}  // namespace imuwb::session
