#include "imuwb/protocol/framer.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "imuwb/protocol/checksum.hpp"

namespace imuwb::protocol {
namespace {

// Bytes that may continue a line body without special handling: printable ASCII except '$'.
constexpr std::array<bool, 256> make_plain_table() {
    std::array<bool, 256> t{};
    for (int c = 0x20; c <= 0x7E; ++c)
        t[static_cast<std::size_t>(c)] = true;
    t['$'] = false;
    return t;
}
constexpr auto kPlain = make_plain_table();

// Whether the eight bytes at p are all plain (kPlain), in one word (SWAR). Exact per byte: with
// the high bits cleared first, no sum below carries into the next byte.
bool plain8(const std::uint8_t* p) noexcept {
    constexpr std::uint64_t kOnes = ~std::uint64_t{0} / 255;  // 0x0101...
    constexpr std::uint64_t kLow7 = kOnes * 0x7F;
    constexpr std::uint64_t kHigh = kOnes * 0x80;
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    const std::uint64_t low = w & kLow7;
    // Plain: high bit clear, low seven bits at least 0x20, not 0x7F (DEL), not '$'. The high bit
    // of x + 0x7F is set exactly when the seven-bit x is not zero.
    const std::uint64_t control = ~(low + kOnes * (0x80 - 0x20)) & kHigh;  // below 0x20
    const std::uint64_t del = ~((low ^ kLow7) + kLow7) & kHigh;
    const std::uint64_t dollar = ~((low ^ (kOnes * '$')) + kLow7) & kHigh;
    return ((w & kHigh) | control | del | dollar) == 0;
}

// Bytes fed at a time into the internal buffer when a chunk ends inside a frame.
constexpr std::size_t kAppendQuantum = 4096;

constexpr std::uint8_t kDollar = '$';
constexpr std::uint8_t kCr = '\r';
constexpr std::uint8_t kLf = '\n';

bool is_eol(std::uint8_t b) noexcept {
    return b == kCr || b == kLf;
}

std::string_view as_text(std::span<const std::uint8_t> b) noexcept {
    return {reinterpret_cast<const char*>(b.data()), b.size()};
}

}  // namespace

const char* to_string(FrameKind k) noexcept {
    switch (k) {
        case FrameKind::Line:
            return "line";
        case FrameKind::Binary:
            return "binary";
    }
    return "?";
}

const char* to_string(FrameStatus s) noexcept {
    switch (s) {
        case FrameStatus::Ok:
            return "ok";
        case FrameStatus::BadChecksum:
            return "bad checksum";
        case FrameStatus::Malformed:
            return "malformed";
        case FrameStatus::Oversized:
            return "oversized";
        case FrameStatus::Truncated:
            return "truncated";
    }
    return "?";
}

StreamFramer::StreamFramer(Callback on_frame) : on_frame_(std::move(on_frame)) {
    buf_.reserve(max_binary_packet_size() + kAppendQuantum);
}

void StreamFramer::reset() {
    counters_ = FramerCounters{};
    codes_.clear();
    buf_.clear();
    head_ = true;
    any_frame_ = false;
    line_resume_ = 0;
    oversized_ = false;
    oversized_offset_ = 0;
    oversized_size_ = 0;
}

void StreamFramer::feed(std::span<const std::uint8_t> bytes) {
    const std::uint64_t start = counters_.total_bytes;  // stream offset of bytes[0]
    counters_.total_bytes += bytes.size();
    std::size_t i = 0;
    while (i < bytes.size()) {
        if (buf_.empty()) {
            // Frame in place; keep only the incomplete frame at the end (bounded).
            const auto rest = bytes.subspan(i);
            const std::size_t used = scan(rest, start + i, false);
            buf_.assign(rest.begin() + static_cast<std::ptrdiff_t>(used), rest.end());
            break;
        }
        const std::size_t k = std::min(bytes.size() - i, kAppendQuantum);
        const std::size_t held = buf_.size();
        buf_.insert(buf_.end(), bytes.begin() + static_cast<std::ptrdiff_t>(i),
                    bytes.begin() + static_cast<std::ptrdiff_t>(i + k));
        i += k;
        const std::uint64_t base = start + i - buf_.size();
        const std::size_t used = scan(buf_, base, false);
        if (used >= held) {
            // What is left lies inside the chunk: go back to framing it in place.
            i -= buf_.size() - used;
            buf_.clear();
        } else {
            buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(used));
        }
    }
    counters_.pending_bytes = buf_.size() + (oversized_ ? oversized_size_ : 0);
}

void StreamFramer::finish() {
    if (!buf_.empty()) {
        const std::uint64_t base = counters_.total_bytes - buf_.size();
        scan(buf_, base, true);  // with eof, everything is consumed
        buf_.clear();
    }
    if (oversized_) {
        oversized_ = false;
        emit_bad_line(FrameStatus::Oversized, "line longer than 320 bytes", oversized_prefix_,
                      oversized_offset_, oversized_size_, true);
    }
    counters_.pending_bytes = 0;
    head_ = true;
    any_frame_ = false;
}

std::size_t StreamFramer::scan(std::span<const std::uint8_t> data, std::uint64_t base, bool eof) {
    // Left by the scan that stopped inside the line data[0] starts (the bytes are held in buf_,
    // or framed in place again from the chunk when they lie inside it: the same bytes).
    const std::size_t resume = std::exchange(line_resume_, 0);
    std::size_t pos = 0;
    const std::size_t n = data.size();
    while (pos < n) {
        Step step = Step::Consumed;
        if (oversized_) {
            step = scan_oversized(data, pos, eof);
        } else if (head_) {
            step = scan_head(data, pos, base, eof);
        } else if (data[pos] == kDollar) {
            step = scan_line(data, pos, base, eof, pos == 0 ? resume : 0);
        } else if (data[pos] == kBinarySync) {
            step = scan_binary(data, pos, base, eof);
        } else {
            std::size_t j = pos + 1;
            while (j < n && data[j] != kDollar && data[j] != kBinarySync)
                ++j;
            counters_.skipped_bytes += j - pos;
            pos = j;
        }
        if (step == Step::NeedMore) break;
    }
    return pos;
}

// The first bytes of a stream: printable text ending in a line ending before any '$' or 0xFA is
// the tail of a line whose start was not recorded.
StreamFramer::Step StreamFramer::scan_head(std::span<const std::uint8_t> data, std::size_t& pos,
                                           std::uint64_t base, bool eof) {
    const std::size_t n = data.size();
    for (std::size_t j = pos; j < n; ++j) {
        const std::uint8_t b = data[j];
        if (b == kDollar || b == kBinarySync || (!is_eol(b) && !kPlain[b]) ||
            j - pos >= kMaxLineLength || (is_eol(b) && j == pos)) {
            // Not a line tail: whatever came before is garbage, frame normally from here.
            head_ = false;
            counters_.skipped_bytes += j - pos;
            pos = j;
            return Step::Consumed;
        }
        if (is_eol(b)) {
            std::size_t term = 1;
            if (b == kCr) {
                if (j + 1 == n && !eof) return Step::NeedMore;
                if (j + 1 < n && data[j + 1] == kLf) term = 2;
            }
            head_ = false;
            emit_bad_line(FrameStatus::Truncated,
                          "the stream starts inside a line (its beginning was not recorded)",
                          data.subspan(pos, j - pos), base + pos, j - pos + term, false);
            pos = j + term;
            return Step::Consumed;
        }
    }
    if (!eof) return Step::NeedMore;
    head_ = false;
    counters_.skipped_bytes += n - pos;
    pos = n;
    return Step::Consumed;
}

StreamFramer::Step StreamFramer::scan_line(std::span<const std::uint8_t> data, std::size_t& pos,
                                           std::uint64_t base, bool eof, std::size_t resume) {
    const std::size_t n = data.size();
    // Bytes pos + 1 .. pos + resume - 1 were found plain when this line was scanned before.
    std::size_t j = pos + std::max<std::size_t>(resume, 1);
    // Eight plain bytes at a time, up to the length limit (checked byte by byte below).
    const std::size_t fast_end = std::min(n, pos + kMaxLineLength);
    while (j + 8 <= fast_end && plain8(data.data() + j))
        j += 8;
    while (j < n) {
        const std::uint8_t b = data[j];
        if (kPlain[b]) {
            if (j - pos == kMaxLineLength) {
                // 321 bytes and no end: discard the rest of this line as it arrives.
                std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(pos),
                            oversized_prefix_.size(), oversized_prefix_.begin());
                oversized_ = true;
                oversized_offset_ = base + pos;
                oversized_size_ = oversized_prefix_.size();
                pos = j + 1;
                return Step::Consumed;
            }
            ++j;
            continue;
        }
        const auto content = data.subspan(pos, j - pos);
        if (is_eol(b)) {
            std::size_t term = 1;
            if (b == kCr) {
                if (j + 1 == n && !eof) {
                    line_resume_ = j - pos;
                    return Step::NeedMore;
                }
                if (j + 1 < n && data[j + 1] == kLf) term = 2;
            }
            emit_line(content, base + pos, j - pos + term, false);
            pos = j + term;
            return Step::Consumed;
        }
        const char* why =
            b == kDollar       ? "line interrupted by '$' (a new line began before it ended)"
            : b == kBinarySync ? "line interrupted by 0xFA (a binary packet began before it ended)"
                               : "line interrupted by a non-printable byte";
        emit_bad_line(FrameStatus::Malformed, why, content, base + pos, j - pos, false);
        pos = j;
        return Step::Consumed;
    }
    if (!eof) {
        line_resume_ = j - pos;
        return Step::NeedMore;
    }
    emit_line(data.subspan(pos), base + pos, n - pos, true);
    pos = n;
    return Step::Consumed;
}

StreamFramer::Step StreamFramer::scan_binary(std::span<const std::uint8_t> data, std::size_t& pos,
                                             std::uint64_t base, bool eof) {
    const auto rest = data.subspan(pos);
    BinaryHeader h;
    const HeaderParse r = parse_binary_header(rest, h);
    bool packet = false;
    if (r == HeaderParse::NeedMore || (r == HeaderParse::Ok && rest.size() < h.packet_size())) {
        if (!eof) return Step::NeedMore;
    } else if (r == HeaderParse::Ok) {
        if (crc16(rest.subspan(1, h.packet_size() - 1)) == 0)
            packet = true;
        else
            ++counters_.binary_crc_failures;
    }
    if (!packet) {
        // Not a packet: skip the 0xFA alone and rescan from the next byte.
        ++counters_.skipped_bytes;
        ++pos;
        return Step::Consumed;
    }
    Frame f;
    f.kind = FrameKind::Binary;
    f.status = FrameStatus::Ok;
    f.offset = base + pos;
    f.size = h.packet_size();
    f.bytes = rest.first(h.packet_size());
    f.header = h;
    ++counters_.binary_packets;
    counters_.binary_bytes += f.size;
    pos += h.packet_size();
    deliver(f);
    return Step::Consumed;
}

StreamFramer::Step StreamFramer::scan_oversized(std::span<const std::uint8_t> data,
                                                std::size_t& pos, bool eof) {
    const std::size_t n = data.size();
    std::size_t j = pos;
    while (j < n && !is_eol(data[j]) && data[j] != kDollar && data[j] != kBinarySync)
        ++j;
    oversized_size_ += j - pos;
    pos = j;
    if (j == n) {
        if (eof) {
            oversized_ = false;
            emit_bad_line(FrameStatus::Oversized, "line longer than 320 bytes", oversized_prefix_,
                          oversized_offset_, oversized_size_, true);
        }
        return Step::Consumed;
    }
    if (is_eol(data[j])) {
        std::size_t term = 1;
        if (data[j] == kCr) {
            if (j + 1 == n && !eof) return Step::NeedMore;
            if (j + 1 < n && data[j + 1] == kLf) term = 2;
        }
        oversized_size_ += term;
        pos = j + term;
    }
    oversized_ = false;
    emit_bad_line(FrameStatus::Oversized, "line longer than 320 bytes", oversized_prefix_,
                  oversized_offset_, oversized_size_, false);
    return Step::Consumed;
}

void StreamFramer::emit_line(std::span<const std::uint8_t> content, std::uint64_t offset,
                             std::uint64_t size, bool at_eof) {
    Frame f;
    f.kind = FrameKind::Line;
    f.offset = offset;
    f.size = size;
    f.bytes = content;
    f.check = check_line(as_text(content));
    f.last = at_eof;
    // A final line without its ending is good only if checksum digits prove it complete.
    if (at_eof && !(f.check.status == LineStatus::Ok && f.check.mode != ChecksumMode::None)) {
        f.status = FrameStatus::Truncated;
        f.reason = "the stream ends inside this line";
        ++counters_.truncated_lines;
        counters_.bad_line_bytes += size;
        deliver(f);
        return;
    }
    switch (f.check.status) {
        case LineStatus::Ok:
            f.status = FrameStatus::Ok;
            ++counters_.good_lines;
            counters_.good_line_bytes += size;
            count_code(f.check.code, true);
            break;
        case LineStatus::BadChecksum:
            f.status = FrameStatus::BadChecksum;
            f.reason = f.check.reason;
            ++counters_.checksum_failures;
            counters_.bad_line_bytes += size;
            count_code(f.check.code, false);
            break;
        case LineStatus::Malformed:
            f.status = FrameStatus::Malformed;
            f.reason = f.check.reason;
            ++counters_.malformed_lines;
            counters_.bad_line_bytes += size;
            break;
    }
    deliver(f);
}

void StreamFramer::emit_bad_line(FrameStatus status, const char* reason,
                                 std::span<const std::uint8_t> content, std::uint64_t offset,
                                 std::uint64_t size, bool at_eof) {
    Frame f;
    f.kind = FrameKind::Line;
    f.status = status;
    f.reason = reason;
    f.offset = offset;
    f.size = size;
    f.bytes = content;
    f.check = check_line(as_text(content));
    f.last = at_eof;
    switch (status) {
        case FrameStatus::Malformed:
            ++counters_.malformed_lines;
            break;
        case FrameStatus::Oversized:
            ++counters_.oversized_lines;
            break;
        case FrameStatus::Truncated:
            ++counters_.truncated_lines;
            break;
        case FrameStatus::BadChecksum:
            ++counters_.checksum_failures;
            break;
        case FrameStatus::Ok:
            break;  // not used for good lines
    }
    counters_.bad_line_bytes += size;
    deliver(f);
}

void StreamFramer::deliver(Frame& f) {
    f.first = !any_frame_;
    any_frame_ = true;
    if (on_frame_) on_frame_(f);
}

void StreamFramer::count_code(std::string_view code, bool good) {
    if (code.size() != 3) return;
    for (auto& c : codes_) {
        if (c.name() == code) {
            ++(good ? c.good : c.bad_checksum);
            return;
        }
    }
    CodeCount c;
    std::copy_n(code.begin(), 3, c.code.begin());
    ++(good ? c.good : c.bad_checksum);
    codes_.push_back(c);
}

std::vector<CodeCount> StreamFramer::code_counts() const {
    std::vector<CodeCount> out = codes_;
    std::sort(out.begin(), out.end(),
              [](const CodeCount& a, const CodeCount& b) { return a.name() < b.name(); });
    return out;
}

std::uint64_t StreamFramer::good_lines_of(std::string_view code) const noexcept {
    for (const auto& c : codes_)
        if (c.name() == code) return c.good;
    return 0;
}

}  // namespace imuwb::protocol
