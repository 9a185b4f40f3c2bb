// The received bytes of a session file through the live link's framer (stream_summary.hpp).
#include "imuwb/session/stream_summary.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "file_util.hpp"
#include "imuwb/session/format.hpp"

namespace imuwb::session {

namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

void feed_bytes(protocol::CaptureSummarizer& sum, std::string_view b) {
    sum.feed(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()));
}

}  // namespace

protocol::CaptureSummary summarize_session_stream(const std::filesystem::path& path,
                                                  const ProgressFn& progress) {
    detail::BlockFile f;
    std::string err;
    protocol::CaptureSummary fail;
    fail.source = path.string();
    if (!f.open(path, err)) {
        fail.status = Status::Error;
        fail.message = err;
        return fail;
    }
    protocol::CaptureSummarizer sum;
    format::Record rec;
    std::string why, carry;
    std::vector<char> block(kBlockBytes);
    std::uint64_t read = 0;
    auto on_line = [&](std::string_view line) {
        if (line.empty()) return;
        if (line.front() == '#') {
            if (line.starts_with(format::kResumePrefix)) sum.end_segment();
            return;  // the magic line, #META, #END
        }
        if (!format::parse_record(line, rec, why)) return;
        if (rec.kind == format::RecordKind::Line) {
            feed_bytes(sum, rec.data);
            feed_bytes(sum, "\r\n");
        } else if (rec.kind == format::RecordKind::Bytes) {
            feed_bytes(sum, rec.data);
        }
    };
    for (;;) {
        const long n = f.read(block.data(), block.size(), err);
        if (n < 0) {
            fail.status = Status::Error;
            fail.message = err;
            return fail;
        }
        if (n == 0) break;
        read += static_cast<std::uint64_t>(n);
        std::string_view chunk(block.data(), static_cast<std::size_t>(n));
        while (!chunk.empty()) {
            const auto nl = chunk.find('\n');
            if (nl == std::string_view::npos) {
                carry.append(chunk);
                break;
            }
            if (carry.empty()) {
                on_line(chunk.substr(0, nl));
            } else {
                carry.append(chunk.substr(0, nl));
                on_line(carry);
                carry.clear();
            }
            chunk.remove_prefix(nl + 1);
        }
        const double total = static_cast<double>(std::max<std::uint64_t>(f.size(), read));
        if (!report_progress(progress, static_cast<double>(read) / total)) {
            fail.status = Status::Cancelled;
            fail.message = "cancelled";
            return fail;
        }
    }
    // A last record without its "\n" was cut by a crash: the loader drops it, and so does this.
    sum.finish();
    protocol::CaptureSummary s = sum.summary();
    s.source = path.string();
    return s;
}

}  // namespace imuwb::session
