#include "imuwb/session/reader.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "imuwb/common/env.hpp"
#include "imuwb/protocol/registers.hpp"
#include "imuwb/session/builder.hpp"
#include "imuwb/session/decode.hpp"
#include "record_scan.hpp"

namespace imuwb::session {

namespace {

// The unit's configured output rate (#META config.rate_hz, the ADOF register) is the sample
// rate, exactly: host receive times only estimate it (USB adapters deliver lines in bursts).
// It is used when the samples agree with it: their count over the recording's span within 2 %.
void use_configured_rate(SessionBuilder& b, const nlohmann::json& meta, LoadReport& report) {
    const auto* cfg = meta.contains("config") ? &meta["config"] : nullptr;
    if (!cfg || !cfg->is_object() || !cfg->contains("rate_hz") || !(*cfg)["rate_hz"].is_number())
        return;
    double configured = (*cfg)["rate_hz"].get<double>();
    // ASCII output off and one binary output on: the samples are that output's (800 Hz over
    // its rate divisor), not ADOF's.
    if (cfg->value("async_type", std::string()) == "OFF" && cfg->contains("binary_outputs") &&
        (*cfg)["binary_outputs"].is_array()) {
        std::vector<double> rates;
        for (const auto& out : (*cfg)["binary_outputs"]) {
            protocol::BinaryOutputConfig c;
            if (out.is_object() && out.contains("register") && out["register"].is_string() &&
                protocol::parse_binary_output(out["register"].get<std::string>(), c) &&
                c.async_mode != 0 && c.groups != 0 && c.rate_divisor != 0)
                rates.push_back(c.rate_hz());
        }
        if (rates.size() != 1) return;  // none, or several streams in one session
        configured = rates[0];
    }
    if (!(configured > 0)) return;
    const double counted = b.counted_rate_hz();
    if (counted > 0 && std::fabs(counted / configured - 1.0) <= 0.02) {
        b.set_nominal_rate(configured);
    } else if (counted > 0) {
        report.warnings.push_back("the unit was configured for " + std::to_string(configured) +
                                  " Hz but " + std::to_string(counted) +
                                  " samples per second arrived: the rate is taken from the "
                                  "receive times");
    }
}

constexpr std::size_t kMaxListedWarnings = scan::kMaxListedWarnings;
using scan::where;

}  // namespace

bool looks_like_session(std::string_view head) noexcept {
    return head.starts_with("#IMUWB-SESSION ");
}

ReadResult read_session_records(const std::filesystem::path& path, const RecordFn& fn,
                                SessionFileInfo& info, LoadReport& report,
                                const ProgressFn& progress) {
    ReadResult res;
    info = SessionFileInfo{};
    const scan::File file(path);
    std::uint64_t body = 0;
    std::string error = file.error();
    if (error.empty()) scan::read_header(path, file, info.meta, body, error);
    if (!error.empty()) {
        res.status = Status::Error;
        res.message = std::move(error);
        return res;
    }
    const double total = file.size() > 0 ? static_cast<double>(file.size()) : 1.0;
    bool cancelled = false;
    const scan::RangeResult r = scan::scan_range(
        path, file, body, file.size(), true,
        [&](const format::Record& rec, std::uint64_t local) { return fn(rec, 2 + local); },
        [&](std::uint64_t done) {
            if (report_progress(progress, static_cast<double>(body + done) / total)) return true;
            cancelled = true;
            return false;
        });
    if (!r.error.empty()) {
        res.status = Status::Error;
        res.message = r.error;
        return res;
    }
    if (cancelled) {
        res.status = Status::Cancelled;
        res.message = "cancelled";
        return res;
    }
    scan::ReplayState st;
    scan::replay(path, r, st, info, report);
    if (!r.stopped) scan::finish(path, st, info, report);
    return res;
}

namespace {

// One range of the file decoded on its own (in any thread); merged in file order.
struct Chunk {
    scan::RangeResult scan;
    SessionBuilder builder;
    protocol::Sample sample;
    std::string why;
    std::uint64_t lines_total = 0, lines_good = 0, lines_bad = 0;
    std::uint64_t markers = 0, binary_undecoded = 0, other = 0;
    std::uint64_t garbage_records = 0, garbage_bytes = 0;
    std::vector<std::pair<std::uint64_t, std::string>> bad;  // local line, reason (first few)
    std::vector<nlohmann::json> marker_list;                 // "line" local until merged

    bool on_record(const format::Record& rec, std::uint64_t local) {
        if (rec.kind == format::RecordKind::Marker) {
            ++markers;
            if (marker_list.size() < 1000) {
                nlohmann::json m = {{"time_ns", rec.time_ns}, {"type", rec.data}, {"line", local}};
                if (!rec.marker_json.empty()) {
                    auto j = nlohmann::json::parse(rec.marker_json, nullptr, false);
                    if (!j.is_discarded()) m["data"] = std::move(j);
                }
                marker_list.push_back(std::move(m));
            }
            return true;
        }
        if (rec.kind == format::RecordKind::Bytes &&
            rec.data.find_first_of(std::string_view("$\xFA", 2)) == std::string::npos) {
            // Bytes that are neither a line nor a packet (the live framer's skipped bytes):
            // no line, so neither a good nor a bad one (docs/session-format.md, "Counters").
            ++garbage_records;
            garbage_bytes += rec.data.size();
            return true;
        }
        ++lines_total;
        switch (decode_frame(rec.data, sample, why)) {
            case FrameKind::Sample:
                ++lines_good;
                builder.add(static_cast<double>(rec.time_ns) * 1e-9, sample);
                break;
            case FrameKind::Other:
                ++other;
                break;
            case FrameKind::Binary:
                ++binary_undecoded;
                break;
            case FrameKind::Bad:
                ++lines_bad;
                if (bad.size() < kMaxListedWarnings) bad.emplace_back(local, why);
                break;
        }
        return true;
    }
};

// Parts of about 8 MiB (~60k lines): a 2 GB day of recording is ~300 parts shared by the cores,
// and at most a part or two per thread is held besides the merged columns, so memory stays near
// the decoded samples.
constexpr std::uint64_t kPartBytes = std::uint64_t{8} << 20;

// Columns beyond this many bytes are spilled to files and mapped (SessionBuilder::spill_above):
// 1 GiB, or IMUWB_SPILL_MB; in IMUWB_SPILL_DIR, else /var/tmp (on disk where /tmp may be RAM).
std::size_t spill_threshold() {
    return static_cast<std::size_t>(env_mib("IMUWB_SPILL_MB").value_or(std::uint64_t{1} << 30));
}

std::filesystem::path spill_dir() {
    if (const char* e = env_value("IMUWB_SPILL_DIR")) return e;
    std::error_code ec;
    if (std::filesystem::is_directory("/var/tmp", ec)) return "/var/tmp";
    return std::filesystem::temp_directory_path(ec);
}

}  // namespace

LoadResult load_session(const std::filesystem::path& path, const ProgressFn& progress) {
    LoadReport report;
    report.loader = "imuwb-session";
    report.clock = "host-monotonic";
    SessionFileInfo info;
    const scan::File file(path);
    std::uint64_t body = 0;
    std::string error = file.error();
    if (error.empty()) scan::read_header(path, file, info.meta, body, error);
    if (!error.empty()) return load_error(error);

    const std::vector<std::uint64_t> points = scan::split_points(file, body, kPartBytes);
    const std::size_t parts = points.size();
    auto part_end = [&](std::size_t i) { return i + 1 < parts ? points[i + 1] : file.size(); };
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t threads = std::min<std::size_t>({2, hw, parts});

    SessionBuilder merged;
    const std::size_t spill = spill_threshold();
    const auto expected = static_cast<std::size_t>(file.size() / 128 + 16);  // ~140 bytes a YMR
    // Where the columns may pass the threshold, room for the rows up to it (float columns of
    // about 40 bytes a row): after the first spill, the rows held reuse that memory.
    constexpr std::size_t kRowBytesGuess = 40;
    merged.reserve(spill == 0 ? expected : std::min(expected, spill / kRowBytesGuess + 1));
    if (spill > 0) merged.spill_above(spill, spill_dir());
    scan::ReplayState st;
    std::uint64_t lines_total = 0, lines_good = 0, lines_bad = 0, markers = 0;
    std::uint64_t binary_undecoded = 0, other = 0, garbage_records = 0, garbage_bytes = 0;
    std::size_t bad_listed = 0;
    nlohmann::json marker_list = nlohmann::json::array();
    std::string read_error;

    std::mutex mutex;  // guards everything below it and the merge state above
    std::vector<std::unique_ptr<Chunk>> done(parts);
    std::size_t next_merge = 0;
    std::atomic<std::size_t> next_part{0};
    std::atomic<std::uint64_t> bytes_done{0};
    std::atomic<bool> cancelled{false};
    const double total = file.size() > 0 ? static_cast<double>(file.size()) : 1.0;

    auto merge = [&](Chunk& c) {  // in file order, under the mutex
        const std::uint64_t base = st.line_base;
        scan::replay(path, c.scan, st, info, report);
        if (!c.scan.error.empty() && read_error.empty()) read_error = c.scan.error;
        lines_total += c.lines_total;
        lines_good += c.lines_good;
        lines_bad += c.lines_bad;
        markers += c.markers;
        binary_undecoded += c.binary_undecoded;
        other += c.other;
        garbage_records += c.garbage_records;
        garbage_bytes += c.garbage_bytes;
        for (auto& [line, why] : c.bad)
            if (bad_listed++ < kMaxListedWarnings)
                report.warnings.push_back(where(path, base + line) + why);
        bad_listed += static_cast<std::size_t>(c.lines_bad - c.bad.size());
        for (auto& m : c.marker_list) {
            if (marker_list.size() >= 1000) break;
            m["line"] = base + m["line"].get<std::uint64_t>();
            marker_list.push_back(std::move(m));
        }
        try {
            merged.append(std::move(c.builder));  // may spill (spill_above): may throw
        } catch (const std::exception& e) {
            if (read_error.empty()) read_error = path.string() + ": " + e.what();
            cancelled = true;  // the other workers stop at their next part
        }
    };
    // The calling thread is one of the workers and the only one that reports progress.
    auto work = [&](bool reports) {
        for (;;) {
            const std::size_t i = next_part.fetch_add(1);
            if (i >= parts || cancelled.load()) return;
            auto c = std::make_unique<Chunk>();
            c->builder.store_samples_as(Column::Storage::F32);  // the unit's own digits
            c->builder.reserve(static_cast<std::size_t>((part_end(i) - points[i]) / 128 + 16));
            std::uint64_t seen = 0;
            c->scan = scan::scan_range(
                path, file, points[i], part_end(i), i + 1 == parts,
                [&c](const format::Record& rec, std::uint64_t local) {
                    return c->on_record(rec, local);
                },
                [&](std::uint64_t part_done) {
                    const std::uint64_t all =
                        bytes_done.fetch_add(part_done - seen) + (part_done - seen);
                    seen = part_done;
                    if (reports &&
                        !report_progress(progress, static_cast<double>(body + all) / total))
                        cancelled = true;
                    return !cancelled.load();
                });
            bytes_done.fetch_add(part_end(i) - points[i] - seen);
            std::lock_guard lock(mutex);
            done[i] = std::move(c);
            while (next_merge < parts && done[next_merge]) {
                merge(*done[next_merge]);
                done[next_merge].reset();
                ++next_merge;
            }
        }
    };
    {
        std::vector<std::thread> helpers;
        try {
            for (std::size_t t = 1; t < threads; ++t)
                helpers.emplace_back(work, false);
        } catch (const std::system_error&) {
            // No thread to be had: the calling thread does it all.
        }
        work(true);
        for (auto& h : helpers)
            h.join();
    }
    if (!read_error.empty()) return load_error(read_error);
    if (cancelled) return load_cancelled();
    scan::finish(path, st, info, report);
    use_configured_rate(merged, info.meta, report);
    report.lines_total = lines_total;
    report.lines_good = lines_good;
    report.lines_bad += lines_bad;
    if (bad_listed > kMaxListedWarnings)
        report.warnings.push_back(std::to_string(bad_listed - kMaxListedWarnings) +
                                  " more bad line(s) not listed");
    if (garbage_records)
        report.warnings.push_back(
            std::to_string(garbage_bytes) + " byte(s) in " + std::to_string(garbage_records) +
            " record(s) that are neither a line nor a packet (line noise, a wrong baud rate): "
            "kept in the file, skipped");
    if (binary_undecoded)
        report.warnings.push_back(
            std::to_string(binary_undecoded) +
            " binary packet(s) kept in the file but not decoded by this build");
    if (info.closed_cleanly && info.trailer.is_object()) try {
            const auto lines = info.trailer.value("lines", std::uint64_t{0}) +
                               info.trailer.value("bytes_records", std::uint64_t{0});
            if (lines != report.lines_total + garbage_records)
                report.warnings.push_back(path.string() + ": the trailer counts " +
                                          std::to_string(lines) +
                                          " received frame(s) but the file holds " +
                                          std::to_string(report.lines_total + garbage_records));
        } catch (const nlohmann::json::exception&) {
            report.warnings.push_back(path.string() +
                                      ": the #END trailer has fields of the wrong type");
        }
    LoadResult out;
    try {
        out.session = merged.finish(std::move(report));  // maps what was spilled
    } catch (const std::exception& e) {
        return load_error(path.string() + ": " + e.what());
    }
    Session& s = out.session;
    s.source_path = path.string();
    s.metadata = info.meta;
    if (!info.trailer.is_null()) s.metadata["trailer"] = info.trailer;
    if (info.resumes) s.metadata["resumes"] = info.resumes;
    if (!marker_list.empty()) s.metadata["markers"] = std::move(marker_list);
    s.metadata["other_frames"] = other;
    if (auto it = info.meta.find("device"); it != info.meta.end() && it->is_object()) try {
            s.device.model = it->value("model", "");
            s.device.hardware_revision = it->value("hardware_revision", "");
            s.device.serial = it->value("serial", "");
            s.device.firmware = it->value("firmware", "");
        } catch (const nlohmann::json::exception&) {
            s.report.warnings.push_back(path.string() +
                                        ":2: metadata 'device' fields must be strings");
        }
    return out;
}

}  // namespace imuwb::session
