#include "imuwb/session/raw.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "imuwb/protocol/framer.hpp"
#include "imuwb/session/builder.hpp"
#include "imuwb/session/decode.hpp"

namespace imuwb::session {

namespace {

constexpr std::size_t kMaxListed = 20;
constexpr std::size_t kBlock = std::size_t{1} << 20;

// Collects framed bytes into a session.
class RawAssembler {
  public:
    RawAssembler(std::string source, const RawOptions& opt)
        : source_(std::move(source)), opt_(opt) {
        report_.loader = "vectornav-raw";
        b_.store_samples_as(Column::Storage::F32);  // the unit's own digits (builder.hpp)
    }

    void reserve(std::size_t bytes) { b_.reserve(bytes / 110 + 16); }

    void on_frame(const protocol::Frame& f) {
        if (f.kind == protocol::FrameKind::Line && !f.good()) {
            if (f.first && f.status == protocol::FrameStatus::Truncated) {
                head_tail_ = f.size;
                return;  // the capture began mid-record
            }
            ++report_.lines_total;
            ++report_.lines_bad;
            warn("byte offset " + std::to_string(f.offset) + ": " + protocol::to_string(f.status) +
                 ": " + f.reason);
            return;
        }
        ++report_.lines_total;
        switch (decode_frame(f.text(), sample_, why_)) {
            case FrameKind::Sample:
                ++report_.lines_good;
                if (sample_.has(protocol::field::Count))
                    counts_.push_back(sample_.count);
                else
                    all_counted_ = false;
                b_.add(static_cast<double>(report_.lines_good - 1), sample_);
                break;
            case FrameKind::Other:
                ++other_;
                break;
            case FrameKind::Binary:
                ++binary_other_;
                break;
            case FrameKind::Bad:
                ++report_.lines_bad;
                warn("byte offset " + std::to_string(f.offset) + ": " + why_);
                break;
        }
    }

    LoadResult finish(const protocol::FramerCounters& c) {
        if (head_tail_)
            report_.warnings.insert(report_.warnings.begin(),
                                    source_ + ": the capture starts mid-record (" +
                                        std::to_string(head_tail_) +
                                        " byte(s) before the first complete frame skipped)");
        if (c.skipped_bytes)
            report_.warnings.push_back(
                source_ + ": " + std::to_string(c.skipped_bytes) +
                " byte(s) that are neither a line nor a binary packet skipped");
        if (listed_ > kMaxListed)
            report_.warnings.push_back(source_ + ": " + std::to_string(listed_ - kMaxListed) +
                                       " more problem(s) not listed");
        const double rate = opt_.rate_hz > 0 ? opt_.rate_hz : kDefaultVectorNavRateHz;
        Session s = b_.finish(LoadReport{});  // times are sample indices for now
        const bool by_count = all_counted_ && counts_.size() >= 2;
        if (by_count) {
            report_.clock = "sensor-count";
            for (std::size_t k = 0; k < s.time_s.size(); ++k)
                s.time_s[k] =
                    (static_cast<double>(counts_[k]) - static_cast<double>(counts_[0])) / rate;
        } else {
            report_.clock = opt_.rate_hz > 0 ? "given-rate" : "assumed-rate";
            for (auto& t : s.time_s)
                t /= rate;
            if (opt_.rate_hz <= 0 && s.size() > 0)
                report_.warnings.push_back(
                    source_ +
                    ": the file has no timestamps; assumed the VN-100 default rate of "
                    "40 Hz (give the rate to override)");
        }
        s.rate_hz = check_time_base(s.time_s, by_count ? 0.0 : rate, report_);
        s.report = std::move(report_);
        s.source_path = source_;
        s.metadata["skipped_bytes"] = c.skipped_bytes;
        s.metadata["binary_packets"] = c.binary_packets;
        s.metadata["other_frames"] = other_;
        s.metadata["binary_without_measurements"] = binary_other_;
        LoadResult r;
        r.session = std::move(s);
        return r;
    }

  private:
    void warn(std::string w) {
        if (listed_++ < kMaxListed) report_.warnings.push_back(source_ + ": " + std::move(w));
    }

    std::string source_;
    RawOptions opt_;
    LoadReport report_;
    SessionBuilder b_;
    protocol::Sample sample_;
    std::string why_;
    std::vector<std::uint64_t> counts_;
    bool all_counted_ = true;
    std::size_t listed_ = 0;
    std::uint64_t head_tail_ = 0, other_ = 0, binary_other_ = 0;
};

}  // namespace

bool looks_like_vectornav_raw(std::string_view head) noexcept {
    const auto p = head.find("$VN");
    return p != std::string_view::npos && p < 4096;  // garbage bursts happen at the start
}

LoadResult load_vectornav_raw_bytes(std::string_view bytes, const std::string& source,
                                    const RawOptions& options) {
    RawAssembler a(source, options);
    a.reserve(bytes.size());
    protocol::StreamFramer framer([&](const protocol::Frame& f) { a.on_frame(f); });
    for (std::size_t pos = 0; pos < bytes.size(); pos += kBlock) {
        framer.feed(bytes.substr(pos, kBlock));
        if (!report_progress(options.progress,
                             static_cast<double>(pos) / static_cast<double>(bytes.size())))
            return load_cancelled();
    }
    framer.finish();
    return a.finish(framer.counters());
}

LoadResult load_vectornav_raw(const std::filesystem::path& path, const RawOptions& options) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return load_error(path.string() + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    const double total =
        ::fstat(fd, &st) == 0 && st.st_size > 0 ? static_cast<double>(st.st_size) : 1.0;
    RawAssembler a(path.string(), options);
    a.reserve(static_cast<std::size_t>(total));
    protocol::StreamFramer framer([&](const protocol::Frame& f) { a.on_frame(f); });
    std::vector<char> buf(kBlock);
    std::uint64_t done = 0;
    for (;;) {
        const ssize_t n = ::read(fd, buf.data(), buf.size());
        if (n < 0) {
            if (errno == EINTR) continue;
            const std::string e = std::strerror(errno);
            ::close(fd);
            return load_error(path.string() + ": read error at byte offset " +
                              std::to_string(done) + ": " + e);
        }
        if (n == 0) break;
        framer.feed(std::string_view(buf.data(), static_cast<std::size_t>(n)));
        done += static_cast<std::uint64_t>(n);
        if (!report_progress(options.progress, static_cast<double>(done) / total)) {
            ::close(fd);
            return load_cancelled();
        }
    }
    ::close(fd);
    framer.finish();
    return a.finish(framer.counters());
}

}  // namespace imuwb::session
