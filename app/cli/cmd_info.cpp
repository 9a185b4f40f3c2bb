// imuwb info FILE [--json]: what a recording holds. Raw VectorNav captures get the byte-level
// summary of protocol/capture_summary.hpp; every other format is opened through io/open.hpp.
#include <cstdio>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "args.hpp"
#include "cmd_decls.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/pipeline/json.hpp"
#include "imuwb/protocol/capture_summary.hpp"
#include "imuwb/session/stream_summary.hpp"
#include "imuwb/session/warnings.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

const char* const kInfoUsage =
    "Usage: imuwb info FILE [--json] [--rate HZ] [--topic T] [--variable V] [--mat-columns L]\n"
    "\n"
    "Summarises a raw VectorNav capture (serial log of $VN... ASCII lines and/or 0xFA binary\n"
    "packets): message counts per type, error counters, number of samples, duration and rate\n"
    "when binary TimeStartup stamps exist, and a line cut by the start or end of the file.\n"
    "Every other format imuwb reads (our sessions, CSV, ROS 1 and ROS 2 bags, MATLAB) is opened\n"
    "and described: samples, duration, rate, channels, device, and the loader and clock used\n"
    "with the gaps, duplicates and non-monotonic times found (--json: the `session` object of\n"
    "docs/cli-json.md). Raw captures also report `loader` and `clock` (the rate is assumed, 40 "
    "Hz,\n"
    "unless --rate gives it). Our session files also get their received bytes framed as the\n"
    "live link framed them (`stream`: the counters `imuwb record` and the live panel give,\n"
    "defined in docs/session-format.md, \"Counters\").\n"
    "Exit status 1 when FILE cannot be read or holds no valid VectorNav line or packet.\n"
    "\n"
    "Options:\n"
    "  --json   print one JSON object instead of text. Keys (stable):\n"
    "             file            the path given\n"
    "             bytes           size of the capture in bytes\n"
    "             good_lines      ASCII lines whose framing and checksum are good\n"
    "             messages        {CODE: {good, bad_checksum}} per three-letter code (YMR, RRG..)\n"
    "             binary_packets  0xFA packets whose CRC verified\n"
    "             errors          {checksum_failures, malformed_lines, oversized_lines,\n"
    "                              truncated_lines, binary_crc_failures, skipped_bytes,\n"
    "                              sample_errors}\n"
    "             bytes_by_kind   {good_lines, bad_lines, binary, skipped}; they sum to bytes\n"
    "             samples         ascii_samples + binary_samples (decoded measurements)\n"
    "             ascii_samples, binary_samples\n"
    "             duration_s, rate_hz   from binary TimeStartup stamps, else null\n"
    "             truncated_first, truncated_last   null or {offset, size, reason}\n";

namespace {

std::string fixed(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

void print_ref(std::ostream& out, const char* what, const protocol::FrameRef& r) {
    out << "  " << what << ": byte " << r.offset << ", " << r.size << " bytes (" << r.reason
        << ")\n";
}

// The framer's error counters, one per line, named as docs/session-format.md ("Counters")
// defines them; the same lines for a raw capture and for a session file's received bytes.
void print_errors(std::ostream& out, const protocol::FramerCounters& c) {
    out << "  checksum failures: " << c.checksum_failures << "\n"
        << "  malformed lines: " << c.malformed_lines << "\n"
        << "  oversized lines: " << c.oversized_lines << "\n"
        << "  truncated lines: " << c.truncated_lines << "\n"
        << "  binary CRC failures: " << c.binary_crc_failures << "\n"
        << "  skipped bytes: " << c.skipped_bytes << "\n";
}

void print_text(std::ostream& out, const protocol::CaptureSummary& s) {
    const auto& c = s.counters;
    out << "file: " << s.source << "\n"
        << "bytes: " << c.total_bytes << "\n"
        << "messages:\n";
    for (const auto& cc : s.codes) {
        out << "  VN" << cc.name() << ": " << cc.good;
        if (cc.bad_checksum) out << " (+" << cc.bad_checksum << " with bad checksum)";
        out << "\n";
    }
    if (c.binary_packets) out << "  binary: " << c.binary_packets << "\n";
    out << "errors:\n";
    print_errors(out, c);
    if (s.sample_errors)
        out << "  undecodable samples: " << s.sample_errors << " (first: " << s.first_sample_error
            << ")\n";
    out << "samples: " << s.samples << " (ascii " << s.ascii_samples << ", binary "
        << s.binary_samples << ")\n";
    if (s.duration_s && s.rate_hz)
        out << "duration: " << fixed(*s.duration_s, 3) << " s\n"
            << "rate: " << fixed(*s.rate_hz, 3) << " Hz\n";
    else
        out << "duration: unknown (no timestamps in the capture)\n";
    if (s.truncated_first || s.truncated_last) {
        out << "truncated:\n";
        if (s.truncated_first) print_ref(out, "first line", *s.truncated_first);
        if (s.truncated_last) print_ref(out, "last line", *s.truncated_last);
    }
}

// Opens a non-raw file and describes the session. `quiet`: on failure say nothing (the caller
// tries another reading of the file).
int describe_session(const std::string& path, double rate, const Args& args, Io& io,
                     bool quiet = false) {
    io::OpenOptions opt;
    opt.rate_hz = rate;
    opt.topic = args.value_or("topic", "");
    apply_mat_options(args, opt);
    auto r = io::open_session(path, opt);
    auto& sess = r.session;
    bool imu = false;
    for (const auto& c : sess.channels)
        imu = imu || c.quantity != session::Quantity::Other;
    // A table of numbers whose columns have no IMU names (a bare column of gyro samples, as
    // allantools reads) is still described, with what to tell the analysis commands.
    const bool bare_table = r.ok() && !imu && !sess.channels.empty() &&
                            sess.report.loader == "csv" && sess.report.lines_good > 0;
    if (bare_table)
        sess.report.warnings.push_back(
            "no column is named as an IMU channel: tell the analysis commands what they hold, "
            "e.g. --column col1 --quantity gyro --unit deg/s");
    if (!r.ok() || (!imu && !bare_table)) {
        if (quiet) return kExitFailure;
        io.err << "imuwb info: " << (r.ok() ? path + ": no IMU channel found" : r.message) << "\n";
        return kExitFailure;
    }
    // A recording of ours: its received bytes framed as the live link framed them, so that
    // these counts are the ones `imuwb record` and the live panel gave for the same bytes.
    std::optional<protocol::CaptureSummary> stream;
    if (sess.report.loader == "imuwb-session") {
        stream = session::summarize_session_stream(path);
        if (stream->status != Status::Ok) stream.reset();
    }
    if (args.flag("json")) {
        auto j = pipeline::session_json(sess);
        if (stream) j["stream"] = protocol::to_json(*stream);
        io.out << j.dump(2) << "\n";
        return kExitOk;
    }
    const auto& rep = sess.report;
    io.out << "file: " << path << "\n"
           << "loader: " << rep.loader << ", clock: " << rep.clock << "\n"
           << "samples: " << sess.size() << "\n"
           << "duration: " << fixed(sess.duration_s(), 3) << " s\n"
           << "rate: " << fixed(sess.rate_hz, 3) << " Hz\n"
           << "channels:";
    for (const auto& c : sess.channels)
        io.out << " " << c.name;
    io.out << "\n";
    if (!sess.device.model.empty())
        io.out << "device: " << sess.device.model << " (hw " << sess.device.hardware_revision
               << ", serial " << sess.device.serial << ", firmware " << sess.device.firmware
               << ")\n";
    io.out << "lines/messages: " << rep.lines_total << " (" << rep.lines_good << " good, "
           << rep.lines_bad << " bad)\n"
           << "time base: " << rep.gaps << " gaps (" << rep.missing_samples << " samples missing), "
           << rep.duplicates << " duplicates, " << rep.non_monotonic << " non-monotonic\n";
    if (stream) {
        const auto& c = stream->counters;
        io.out << "stream: " << c.total_bytes << " bytes received, " << c.good_lines
               << " good lines, " << c.binary_packets << " binary packets\n";
        print_errors(io.out, c);
    }
    if (!rep.closed_cleanly) io.out << "recording: NOT closed cleanly (crash or kill)\n";
    if (!rep.column_cache.empty()) io.out << "column cache: " << rep.column_cache << "\n";
    for (const auto& w : session::collapse_warnings(rep.warnings))
        io.out << "warning: " << w << "\n";
    return kExitOk;
}

}  // namespace

int cmd_info(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {"json"});
    args.allow_only({"json", "rate", "topic", "variable", "mat-columns"});
    if (args.positional().size() != 1)
        throw std::invalid_argument("expected exactly one FILE, got " +
                                    std::to_string(args.positional().size()));
    const std::string& path = args.positional()[0];
    std::string sniff_error;
    const auto format = io::sniff_file(path, &sniff_error);
    if (format == io::FileFormat::Unknown && !sniff_error.empty()) {
        io.err << "imuwb info: " << sniff_error << "\n";
        return kExitFailure;
    }
    const auto rate = args.number("rate");
    if (rate && !(*rate > 0)) throw std::invalid_argument("--rate must be positive");
    if (format != io::FileFormat::VectorNavRaw && format != io::FileFormat::Unknown &&
        format != io::FileFormat::Csv)
        return describe_session(path, rate.value_or(0.0), args, io);
    if (format == io::FileFormat::Csv) {
        // A text file: CSV of an IMU, or not IMU data at all.
        const int code = describe_session(path, rate.value_or(0.0), args, io, /*quiet=*/true);
        if (code == kExitOk) return code;
    }
    const auto s = protocol::summarize_capture_file(path);
    if (s.status != Status::Ok) {
        io.err << "imuwb info: " << s.message << "\n";
        return kExitFailure;
    }
    if (!s.is_vectornav()) {
        io.err << "imuwb info: " << protocol::not_vectornav_message(s) << "\n";
        return kExitFailure;
    }
    const std::string clock = rate ? "given-rate" : "assumed-rate";
    if (args.flag("json")) {
        auto j = protocol::to_json(s);
        j["loader"] = "vectornav-raw";
        j["clock"] = clock;
        io.out << j.dump(2) << "\n";
        return kExitOk;
    }
    print_text(io.out, s);
    io.out << "loader: vectornav-raw, clock: " << clock << " (" << fixed(rate.value_or(40.0), 1)
           << " Hz; the capture has no timestamps)\n";
    return kExitOk;
}

}  // namespace imuwb::cli
