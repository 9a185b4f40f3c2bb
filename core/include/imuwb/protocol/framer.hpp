#pragma once
// Splits a raw VN-100 serial byte stream into frames: ASCII lines ("$...*hh" + CR LF, LF or CR)
// and binary packets (0xFA ..., CRC-16 verified). Bytes arrive in arbitrary chunks, split
// anywhere, as a serial port or a file reader delivers them; the frames and counters do not
// depend on the split points.
//
// Rules (vectornav-protocol.md sections 1.1, 5 and 8):
//   - '$' starts a line, which ends at CR, LF or CR LF. A '$' inside a line restarts the line
//     (the abandoned part is reported as a Malformed line). A byte that cannot be in a line
//     (control byte, byte >= 0x7F) ends the line as Malformed; the byte itself is skipped,
//     except 0xFA which may start a binary packet.
//   - A line longer than kMaxLineLength (320) bytes is Oversized: it is discarded up to its end
//     (CR, LF, '$' or 0xFA) without buffering, so no input grows memory without bound.
//   - 0xFA starts a binary packet candidate; its length follows from the header
//     (binary_layout.hpp). A candidate with an invalid header or a bad CRC is not a packet: the
//     framer skips the 0xFA alone and rescans from the next byte, so a real packet or line that
//     starts inside the candidate is never lost.
//   - Every other byte (garbage, NUL, stray line endings, wrong-baud bursts) is skipped.
//   - The start of a stream may be the tail of a line (a capture started mid-record): printable
//     bytes followed by a line ending before any '$' or 0xFA are reported as a Truncated line
//     with first = true. finish() reports a line cut by the end of the stream as Truncated with
//     last = true (a final line whose checksum digits verify is Ok, just unterminated).
//
// Byte accounting: every byte fed is in exactly one of good-line bytes, bad-line bytes (checksum
// failures, malformed, oversized, truncated), good binary packet bytes or skipped bytes, or is
// still pending (held for an incomplete frame). FramerCounters::balanced() checks
//   good_line_bytes + bad_line_bytes + binary_bytes + skipped_bytes + pending == total_bytes.
//
// Performance: no allocation per byte or per frame (only when a new message code is first seen
// and when a chunk ends inside a frame, into a buffer of bounded size).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "imuwb/protocol/binary_layout.hpp"
#include "imuwb/protocol/line.hpp"

namespace imuwb::protocol {

enum class FrameKind : std::uint8_t { Line, Binary };

enum class FrameStatus : std::uint8_t {
    Ok,           // a good line (checksum verified or absent) or a good binary packet
    BadChecksum,  // a well-framed line whose checksum digits do not match
    Malformed,    // a line with bad framing (see reason)
    Oversized,    // a line longer than kMaxLineLength; `bytes` holds only its first 321 bytes
    Truncated,    // a line cut by the start (first) or the end (last) of the stream
};

const char* to_string(FrameKind k) noexcept;
const char* to_string(FrameStatus s) noexcept;

struct Frame {
    FrameKind kind = FrameKind::Line;
    FrameStatus status = FrameStatus::Ok;
    std::uint64_t offset = 0;  // stream offset of the first byte ('$', 0xFA, or 0 for a head tail)
    std::uint64_t size = 0;    // stream bytes the frame covers, line ending included
    // Lines: the line without its ending. Binary: the whole packet, 0xFA and CRC included.
    // Valid only during the callback (may point into the framer's buffer or the fed chunk).
    std::span<const std::uint8_t> bytes;
    LineCheck check;          // lines: check_line(text()) (views into `bytes`); binary: unused
    BinaryHeader header;      // binary packets: the parsed header
    const char* reason = "";  // why, for statuses other than Ok
    bool first = false;       // the first frame of the stream
    bool last = false;        // cut or ended by finish() (the end of the stream)

    std::string_view text() const noexcept {
        return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
    }
    bool good() const noexcept { return status == FrameStatus::Ok; }
};

struct FramerCounters {
    std::uint64_t total_bytes = 0;  // every byte fed
    std::uint64_t good_lines = 0;
    std::uint64_t checksum_failures = 0;
    std::uint64_t malformed_lines = 0;
    std::uint64_t oversized_lines = 0;
    std::uint64_t truncated_lines = 0;      // cut by the start or the end of the stream
    std::uint64_t binary_packets = 0;       // CRC verified
    std::uint64_t binary_crc_failures = 0;  // 0xFA with a valid header but a bad CRC
    // Byte categories (see the invariant above).
    std::uint64_t good_line_bytes = 0;
    std::uint64_t bad_line_bytes = 0;  // checksum failures + malformed + oversized + truncated
    std::uint64_t binary_bytes = 0;
    std::uint64_t skipped_bytes = 0;
    std::uint64_t pending_bytes = 0;  // held for an incomplete frame (0 after finish())

    std::uint64_t bad_lines() const noexcept {
        return checksum_failures + malformed_lines + oversized_lines + truncated_lines;
    }
    bool balanced() const noexcept {
        return good_line_bytes + bad_line_bytes + binary_bytes + skipped_bytes + pending_bytes ==
               total_bytes;
    }
    bool operator==(const FramerCounters&) const = default;
};

// Good lines and checksum failures per three-letter message code ("YMR", "RRG", "ERR", ...).
struct CodeCount {
    std::array<char, 3> code{};
    std::uint64_t good = 0;
    std::uint64_t bad_checksum = 0;
    std::string_view name() const noexcept { return {code.data(), code.size()}; }
    bool operator==(const CodeCount&) const = default;
};

class StreamFramer {
  public:
    using Callback = std::function<void(const Frame&)>;

    explicit StreamFramer(Callback on_frame = {});

    // Feeds the next bytes of the stream; calls the callback for each frame completed by them.
    void feed(std::span<const std::uint8_t> bytes);
    void feed(std::string_view bytes) {
        feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                           bytes.size()));
    }
    // The stream has ended: flushes a trailing partial line (Truncated, last) or oversized line,
    // and rescans bytes held for an incomplete binary packet. Feeding after finish() starts a
    // new stream segment with the same counters (offsets keep counting).
    void finish();
    // Forgets everything (counters, codes, offsets): a new stream.
    void reset();

    const FramerCounters& counters() const noexcept { return counters_; }
    // Sorted by code.
    std::vector<CodeCount> code_counts() const;
    // Good lines of one code ("YMR"); 0 when never seen.
    std::uint64_t good_lines_of(std::string_view code) const noexcept;
    // The stream offset of the next byte to be fed.
    std::uint64_t offset() const noexcept { return counters_.total_bytes; }
    // Capacity of the internal buffer (bounded by about max_binary_packet_size() + 4 KiB).
    std::size_t buffer_capacity() const noexcept { return buf_.capacity(); }

  private:
    enum class Step { Consumed, NeedMore };

    // Frames as much of `data` (stream offset `base`) as possible; returns the bytes consumed.
    std::size_t scan(std::span<const std::uint8_t> data, std::uint64_t base, bool eof);
    Step scan_head(std::span<const std::uint8_t> data, std::size_t& pos, std::uint64_t base,
                   bool eof);
    Step scan_line(std::span<const std::uint8_t> data, std::size_t& pos, std::uint64_t base,
                   bool eof, std::size_t resume);
    Step scan_binary(std::span<const std::uint8_t> data, std::size_t& pos, std::uint64_t base,
                     bool eof);
    Step scan_oversized(std::span<const std::uint8_t> data, std::size_t& pos, bool eof);
    void emit_line(std::span<const std::uint8_t> content, std::uint64_t offset, std::uint64_t size,
                   bool at_eof);
    void emit_bad_line(FrameStatus status, const char* reason,
                       std::span<const std::uint8_t> content, std::uint64_t offset,
                       std::uint64_t size, bool at_eof);
    void deliver(Frame& f);
    void count_code(std::string_view code, bool good);

    Callback on_frame_;
    FramerCounters counters_;
    std::vector<CodeCount> codes_;
    std::vector<std::uint8_t> buf_;  // bytes of an incomplete frame (bounded)
    bool head_ = true;               // nothing framed yet: the stream may start mid-line
    bool any_frame_ = false;
    // When a scan stopped inside a line for want of bytes: how far (from its '$') the line was
    // found plain, so that the next scan of it (after more bytes arrive) goes on from there.
    std::size_t line_resume_ = 0;
    // An oversized line being discarded.
    bool oversized_ = false;
    std::uint64_t oversized_offset_ = 0;
    std::uint64_t oversized_size_ = 0;
    std::array<std::uint8_t, kMaxLineLength + 1> oversized_prefix_{};
};

}  // namespace imuwb::protocol
