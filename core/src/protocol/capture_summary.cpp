#include "imuwb/protocol/capture_summary.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/binary.hpp"

namespace imuwb::protocol {
namespace {

constexpr std::size_t kPiece = 1 << 20;  // bytes per feed() and per progress report

FrameRef ref_of(const Frame& f) {
    return FrameRef{f.offset, f.size, f.status, f.reason ? f.reason : ""};
}

nlohmann::json ref_json(const std::optional<FrameRef>& r) {
    if (!r) return nullptr;
    return {{"offset", r->offset}, {"size", r->size}, {"reason", r->reason}};
}

template <typename T>
nlohmann::json opt_json(const std::optional<T>& v) {
    if (!v) return nullptr;
    return *v;
}

}  // namespace

CaptureSummarizer::CaptureSummarizer() : framer_([this](const Frame& f) { on_frame(f); }) {}

void CaptureSummarizer::on_frame(const Frame& f) {
    if (f.kind == FrameKind::Binary) {
        // Each verified packet is one sample; its TimeStartup stamp, when present, times it.
        if (!decode_binary_packet(f.bytes, sample_, &error_)) {
            note_sample_error(f.offset);
            return;
        }
        ++summary_.binary_samples;
        if (sample_.has(field::TimeStartup)) {
            if (stamps_ == 0) t_first_ns_ = sample_.time_startup_ns;
            t_last_ns_ = sample_.time_startup_ns;
            ++stamps_;
        }
        return;
    }
    if (f.status != FrameStatus::Ok) {
        if (!summary_.first_bad_line) summary_.first_bad_line = ref_of(f);
        if (f.status == FrameStatus::Truncated) {
            // The framer cuts a line at the start only for the first frame, at the end only in
            // finish() (last).
            if (f.last)
                summary_.truncated_last = ref_of(f);
            else
                summary_.truncated_first = ref_of(f);
        }
        return;
    }
    if (!is_async_data_code(f.check.code)) return;  // replies, errors: counted per code only
    // Counted, not kept: the verdict without the values (f.check is check_line(f.text())).
    if (ascii_sample_ok(f.text(), f.check, sample_, &error_))
        ++summary_.ascii_samples;
    else
        note_sample_error(f.offset);
}

void CaptureSummarizer::note_sample_error(std::uint64_t offset) {
    if (summary_.sample_errors == 0)
        summary_.first_sample_error = "byte " + std::to_string(offset) + ": " + error_;
    ++summary_.sample_errors;
}

void CaptureSummarizer::finish() {
    framer_.finish();
    summary_.counters = framer_.counters();
    summary_.codes = framer_.code_counts();
    summary_.samples = summary_.ascii_samples + summary_.binary_samples;
    if (stamps_ >= 2 && t_last_ns_ > t_first_ns_) {
        const double d = static_cast<double>(t_last_ns_ - t_first_ns_) * 1e-9;
        summary_.duration_s = d;
        summary_.rate_hz = static_cast<double>(stamps_ - 1) / d;
    }
}

CaptureSummary summarize_capture(std::span<const std::uint8_t> bytes, const ProgressFn& progress) {
    CaptureSummarizer sum;
    for (std::size_t i = 0; i < bytes.size(); i += kPiece) {
        if (!report_progress(progress,
                             static_cast<double>(i) / static_cast<double>(bytes.size()))) {
            CaptureSummary c;
            c.status = Status::Cancelled;
            c.message = "cancelled";
            return c;
        }
        sum.feed(bytes.subspan(i, std::min(kPiece, bytes.size() - i)));
    }
    sum.finish();
    report_progress(progress, 1.0);
    return sum.summary();
}

CaptureSummary summarize_capture_file(const std::filesystem::path& path,
                                      const ProgressFn& progress) {
    CaptureSummary fail;
    fail.status = Status::Error;
    fail.source = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        fail.message = path.string() + ": no such file";
        return fail;
    }
    if (std::filesystem::is_directory(path, ec)) {
        fail.message = path.string() + ": is a directory, expected a raw VectorNav capture file";
        return fail;
    }
    const auto total = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        fail.message = path.string() + ": cannot open (" + std::strerror(errno) + ")";
        return fail;
    }
    CaptureSummarizer sum;
    std::vector<char> piece(kPiece);
    std::uint64_t done = 0;
    while (in) {
        const double frac =
            (ec || total == 0) ? 0.0 : static_cast<double>(done) / static_cast<double>(total);
        if (!report_progress(progress, std::min(frac, 1.0))) {
            fail.status = Status::Cancelled;
            fail.message = path.string() + ": cancelled";
            return fail;
        }
        in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (got == 0) break;
        sum.feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(piece.data()),
                                               got));
        done += got;
    }
    if (in.bad()) {
        fail.message = path.string() + ": read error after " + std::to_string(done) + " bytes";
        return fail;
    }
    sum.finish();
    report_progress(progress, 1.0);
    CaptureSummary out = sum.summary();
    out.source = path.string();
    return out;
}

std::string not_vectornav_message(const CaptureSummary& s) {
    const auto& c = s.counters;
    std::string what = s.source.empty() ? std::string("the input") : s.source;
    std::string msg = what + " holds no VectorNav data: expected '$VN...*hh' ASCII lines or 0xFA " +
                      "binary packets with a valid checksum, found none in " +
                      std::to_string(c.total_bytes) + " bytes";
    if (c.bad_lines() > 0)
        msg += " (" + std::to_string(c.bad_lines()) + " bad lines, the first at byte " +
               std::to_string(s.first_bad_line ? s.first_bad_line->offset : 0) + ": " +
               (s.first_bad_line ? s.first_bad_line->reason : std::string()) + ")";
    return msg;
}

nlohmann::json to_json(const CaptureSummary& s) {
    const auto& c = s.counters;
    nlohmann::json messages = nlohmann::json::object();
    for (const auto& cc : s.codes)
        messages[std::string(cc.name())] = {{"good", cc.good}, {"bad_checksum", cc.bad_checksum}};
    return {
        {"file", s.source},
        {"bytes", c.total_bytes},
        {"good_lines", c.good_lines},
        {"messages", messages},
        {"binary_packets", c.binary_packets},
        {"errors",
         {{"checksum_failures", c.checksum_failures},
          {"malformed_lines", c.malformed_lines},
          {"oversized_lines", c.oversized_lines},
          {"truncated_lines", c.truncated_lines},
          {"binary_crc_failures", c.binary_crc_failures},
          {"skipped_bytes", c.skipped_bytes},
          {"sample_errors", s.sample_errors}}},
        {"bytes_by_kind",
         {{"good_lines", c.good_line_bytes},
          {"bad_lines", c.bad_line_bytes},
          {"binary", c.binary_bytes},
          {"skipped", c.skipped_bytes}}},
        {"samples", s.samples},
        {"ascii_samples", s.ascii_samples},
        {"binary_samples", s.binary_samples},
        {"duration_s", opt_json(s.duration_s)},
        {"rate_hz", opt_json(s.rate_hz)},
        {"truncated_first", ref_json(s.truncated_first)},
        {"truncated_last", ref_json(s.truncated_last)},
    };
}

}  // namespace imuwb::protocol
