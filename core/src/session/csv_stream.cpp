// The streaming CSV loader (load_csv): the file in blocks, split into lines, through the row
// reader (csv_rows.hpp). A large file is read in two parts at once, one per core: the first
// block settles the delimiter, header and column kinds, then the rest is cut at a line boundary
// near its middle; the second part's reader numbers its lines on from a count of the first
// part's, and is appended to the first in file order, so that the result, warnings included,
// is the one a single reader gives.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <functional>
#include <thread>

#include "csv_rows.hpp"
#include "file_util.hpp"
#include "imuwb/session/csv.hpp"

namespace imuwb::session {

namespace {

// Read size, and the longest line accepted (a binary file has none).
constexpr std::size_t kBlockBytes = std::size_t{4} << 20;
constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;
// Below this, one reader.
constexpr std::uint64_t kParallelBytes = std::uint64_t{8} << 20;

enum class Outcome { Ok, Error, Cancelled };

// The lines of [begin, end) of the file (begin at a line start) through `rr`, numbered on from
// `no`; a line cut by a block boundary is carried over. `read(offset, buf, n)` reads like
// BlockFile::read_at. `tick(offset)` after each block: false cancels.
Outcome stream_lines(const std::function<long(std::uint64_t, char*, std::size_t)>& read,
                     std::uint64_t begin, std::uint64_t end, csvdetail::RowReader& rr,
                     std::uint64_t& no, std::string& err,
                     const std::function<bool(std::uint64_t)>& tick) {
    std::string carry;
    std::vector<char> block(kBlockBytes);
    std::uint64_t offset = begin, carry_start = 0;
    auto too_long = [&] {
        err = rr.at(no + 1) + "a line longer than " + std::to_string(kMaxLineBytes >> 20) +
              " MiB (from byte offset " + std::to_string(carry_start) + "): not a text table";
        return Outcome::Error;
    };
    while (offset < end) {
        const std::size_t want =
            static_cast<std::size_t>(std::min<std::uint64_t>(block.size(), end - offset));
        const long n = read(offset, block.data(), want);
        if (n < 0) return Outcome::Error;  // `read` said why in err
        if (n == 0) break;
        const std::string_view chunk(block.data(), static_cast<std::size_t>(n));
        std::size_t pos = 0;
        if (!carry.empty()) {
            const std::size_t e = chunk.find('\n');
            if (e == std::string_view::npos) {
                carry.append(chunk);
                if (carry.size() > kMaxLineBytes) return too_long();
                offset += static_cast<std::uint64_t>(n);
                if (!tick(offset)) return Outcome::Cancelled;
                continue;
            }
            carry.append(chunk.substr(0, e));
            if (!rr.line(carry, ++no)) {
                err = rr.error();
                return Outcome::Error;
            }
            carry.clear();
            pos = e + 1;
        }
        bool ok = true;
        pos += rr.lines(chunk.substr(pos), no, ok);
        if (!ok) {
            err = rr.error();
            return Outcome::Error;
        }
        if (pos < chunk.size()) {
            carry_start = offset + pos;
            carry.assign(chunk.substr(pos));
            if (carry.size() > kMaxLineBytes) return too_long();
        }
        offset += static_cast<std::uint64_t>(n);
        if (!tick(offset)) return Outcome::Cancelled;
    }
    if (!carry.empty() && !rr.line(carry, ++no)) {
        err = rr.error();
        return Outcome::Error;
    }
    return Outcome::Ok;
}

// The '\n' bytes of buf, eight at a time: a byte of x ^ "\n\n..." is zero exactly where its
// top bit comes out set below (no carries between bytes).
std::uint64_t count_newlines(const char* buf, std::size_t n) {
    constexpr std::uint64_t kNl = 0x0A0A0A0A0A0A0A0Au, kLow7 = 0x7F7F7F7F7F7F7F7Fu;
    std::uint64_t count = 0;
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, buf + i, 8);
        const std::uint64_t t = w ^ kNl;
        const std::uint64_t zero = ~(((t & kLow7) + kLow7) | t | kLow7);
        count += ((zero >> 7) * 0x0101010101010101u) >> 56;  // the eight flags summed
    }
    for (; i < n; ++i)
        count += buf[i] == '\n' ? 1 : 0;
    return count;
}

// The '\n' count of [begin, end).
bool count_lines(const std::function<long(std::uint64_t, char*, std::size_t)>& read,
                 std::uint64_t begin, std::uint64_t end, std::uint64_t& lines) {
    std::vector<char> block(kBlockBytes);
    lines = 0;
    for (std::uint64_t off = begin; off < end;) {
        const long n =
            read(off, block.data(),
                 static_cast<std::size_t>(std::min<std::uint64_t>(block.size(), end - off)));
        if (n <= 0) return false;
        lines += count_newlines(block.data(), static_cast<std::size_t>(n));
        off += static_cast<std::uint64_t>(n);
    }
    return true;
}

// The offset just after the first '\n' at or after `from` (0 when there is none nearby).
std::uint64_t next_line_start(const std::function<long(std::uint64_t, char*, std::size_t)>& read,
                              std::uint64_t from, std::uint64_t end) {
    std::vector<char> buf(std::size_t{64} << 10);
    for (std::uint64_t off = from; off < end && off - from < kMaxLineBytes;) {
        const long n =
            read(off, buf.data(),
                 static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), end - off)));
        if (n <= 0) return 0;
        const char* nl =
            static_cast<const char*>(std::memchr(buf.data(), '\n', static_cast<std::size_t>(n)));
        if (nl) return off + static_cast<std::uint64_t>(nl - buf.data()) + 1;
        off += static_cast<std::uint64_t>(n);
    }
    return 0;
}

}  // namespace

LoadResult load_csv(const std::filesystem::path& path, const CsvOptions& opt) {
    const std::string source = path.string();
    detail::BlockFile f;
    std::string err;
    if (!f.open(path, err)) return load_error(err);
    LoadReport report;
    report.loader = "csv";
    csvdetail::RowReader rr(source, opt, report);
    std::uint64_t no = 0;

    // Sequential reads (pipes and FIFOs, whose size is unknown, included); `read` is only ever
    // asked for the next bytes here.
    auto sequential = [&](std::uint64_t, char* buf, std::size_t n) { return f.read(buf, n, err); };
    const std::uint64_t size = f.size();
    const double total = static_cast<double>(std::max<std::uint64_t>(size, 1));
    bool reserved = false;
    auto tick = [&](std::uint64_t offset) {
        if (!reserved && rr.rows() > 0 && size > offset) {
            // Rows per byte so far, times the file size (+5 %), so the columns do not double.
            reserved = true;
            const double per_byte = static_cast<double>(rr.rows()) / static_cast<double>(offset);
            rr.reserve(static_cast<std::size_t>(1.05 * per_byte * static_cast<double>(size)));
        }
        return report_progress(opt.progress,
                               0.8 * std::min(1.0, static_cast<double>(offset) / total));
    };

    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const bool parallel =
        f.seekable() && size >= kParallelBytes && (opt.threads == 0 ? hw >= 2 : opt.threads >= 2);
    if (!parallel) {
        const Outcome o = stream_lines(sequential, 0, UINT64_MAX, rr, no, err, tick);
        if (o == Outcome::Cancelled) return load_cancelled();
        if (o == Outcome::Error) return load_error(err);
        return csvdetail::build_session(rr, source, opt, report);
    }

    auto at = [&f](std::string& e) {
        return [&f, &e](std::uint64_t off, char* buf, std::size_t n) {
            return f.read_at(off, buf, n, e);
        };
    };
    // The head: the first block's complete lines settle the columns (and reserve them).
    std::string head_err;
    std::uint64_t head_end =
        next_line_start(at(head_err), std::min<std::uint64_t>(kBlockBytes, size), size);
    if (head_end == 0) head_end = size;
    {
        const Outcome o = stream_lines(at(err), 0, head_end, rr, no, err, tick);
        if (o == Outcome::Cancelled) return load_cancelled();
        if (o == Outcome::Error) return load_error(err);
    }
    std::uint64_t mid =
        head_end < size ? next_line_start(at(head_err), head_end + (size - head_end) / 2, size) : 0;
    if (!rr.started() || rr.rows() == 0 || mid == 0 || mid >= size) {
        // Nothing settled yet, or no line boundary to cut at: the rest in one part.
        const Outcome o = stream_lines(at(err), head_end, size, rr, no, err, tick);
        if (o == Outcome::Cancelled) return load_cancelled();
        if (o == Outcome::Error) return load_error(err);
        return csvdetail::build_session(rr, source, opt, report);
    }

    // The second part, in a thread of its own. It reads nothing of the first part's reader,
    // which this thread goes on changing: what it needs of the head is copied here.
    const std::uint64_t head_lines = no;
    const double head_rows_per_byte =
        static_cast<double>(rr.rows()) / static_cast<double>(head_end);
    LoadReport part_report;
    csvdetail::RowReader part(rr, part_report);
    std::atomic<bool> stop{false};
    std::string part_err;
    Outcome part_outcome = Outcome::Ok;
    std::exception_ptr part_exception;
    auto second = [&] {
        try {
            std::uint64_t part_no = 0;
            if (!count_lines(at(part_err), head_end, mid, part_no)) {
                if (part_err.empty()) part_err = source + ": the file changed while it was read";
                part_outcome = Outcome::Error;
                return;
            }
            part_no += head_lines;
            part.reserve(static_cast<std::size_t>(1.05 * head_rows_per_byte *
                                                  static_cast<double>(size - mid)));
            part_outcome = stream_lines(at(part_err), mid, size, part, part_no, part_err,
                                        [&](std::uint64_t) { return !stop.load(); });
        } catch (...) {
            part_exception = std::current_exception();
            part_outcome = Outcome::Error;
        }
    };
    std::thread helper;
    try {
        helper = std::thread(second);
    } catch (const std::system_error&) {
        second();  // no thread to be had: this one reads both parts, in order
    }
    // This thread reads the first part; its progress stands for both.
    const double scale = static_cast<double>(size - head_end) / static_cast<double>(mid - head_end);
    Outcome o = Outcome::Error;
    try {
        o = stream_lines(at(err), head_end, mid, rr, no, err, [&](std::uint64_t off) {
            return tick(head_end +
                        static_cast<std::uint64_t>(static_cast<double>(off - head_end) * scale));
        });
    } catch (...) {
        stop = true;
        if (helper.joinable()) helper.join();
        throw;
    }
    if (o != Outcome::Ok) stop = true;
    if (helper.joinable()) helper.join();
    if (part_exception) std::rethrow_exception(part_exception);
    if (o == Outcome::Cancelled || part_outcome == Outcome::Cancelled) return load_cancelled();
    if (o == Outcome::Error) return load_error(err);
    if (part_outcome == Outcome::Error) return load_error(part_err);
    rr.absorb(std::move(part), part_report);
    return csvdetail::build_session(rr, source, opt, report);
}

}  // namespace imuwb::session
