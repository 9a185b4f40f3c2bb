// Offline simulation into a session file (offline.hpp).
#include "imuwb/sim/offline.hpp"

#include <fstream>
#include <sstream>

#include "imuwb/session/format.hpp"

namespace imuwb::sim {

namespace fs = std::filesystem;

session::RecordingInfo recording_info(const VirtualVn100& dev) {
    session::RecordingInfo info;
    info.device.model = dev.model();
    info.device.hardware_revision = std::to_string(dev.hardware_revision());
    info.device.serial = dev.serial_number();
    info.device.firmware = dev.firmware_version();
    nlohmann::json bins = nlohmann::json::array();
    for (int n = 1; n <= 3; ++n) {
        const auto c = dev.binary_output(n);
        if (c.groups != 0)
            bins.push_back(
                {{"output", n}, {"register", protocol::format_binary_output(c).value_or("")}});
    }
    info.config = {{"async_type", dev.async_type()},
                   {"rate_hz", dev.async_rate_hz()},
                   {"baud", dev.baud()},
                   {"binary_outputs", bins}};
    info.host = "simulator";
    const auto& o = dev.options();
    info.notes = "Simulated VN-100 (imuwb simulate): stationary, noise model in extra.noise_model";
    info.extra = {{"simulated", true},
                  {"seed", o.seed},
                  {"profile", o.profile},
                  {"faults", to_string(o.faults)},
                  {"noise_model", to_json(dev.noise_model())}};
    return info;
}

namespace {

// Replaces the writer's wall-clock fields by fixed values so that the file depends only on the
// options, then renames `part` to `out`.
void finish_file(const fs::path& part, const fs::path& out) {
    std::string text;
    {
        std::ifstream in(part, std::ios::binary);
        if (!in) throw std::runtime_error(part.string() + ": cannot reopen the written session");
        std::ostringstream ss;
        ss << in.rdbuf();
        text = ss.str();
    }
    const auto l1 = text.find('\n');
    const auto l2 = l1 == std::string::npos ? l1 : text.find('\n', l1 + 1);
    if (l2 == std::string::npos ||
        text.compare(l1 + 1, session::format::kMetaPrefix.size(), session::format::kMetaPrefix))
        throw std::runtime_error(part.string() + ": unexpected session header");
    const std::size_t json_at = l1 + 1 + session::format::kMetaPrefix.size();
    auto meta = nlohmann::json::parse(text.substr(json_at, l2 - json_at));
    meta["start_utc"] = "1970-01-01T00:00:00.000Z";
    meta["start_unix_ns"] = 0;
    meta["start_monotonic_ns"] = 0;
    const std::string new_meta = meta.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
    {
        std::ofstream o(part, std::ios::binary | std::ios::trunc);
        o.write(text.data(), static_cast<std::streamsize>(json_at));
        o.write(new_meta.data(), static_cast<std::streamsize>(new_meta.size()));
        o.write(text.data() + l2, static_cast<std::streamsize>(text.size() - l2));
        o.close();
        if (!o) throw std::runtime_error(part.string() + ": cannot rewrite the session header");
    }
    fs::rename(part, out);
}

}  // namespace

OfflineResult write_simulated_session(const fs::path& out, const SimOptions& opts,
                                      double duration_s, const ProgressFn& progress) {
    OfflineResult r;
    const fs::path part = out.string() + ".part";
    try {
        if (!(duration_s > 0)) throw std::invalid_argument("the duration must be > 0 seconds");
        VirtualVn100 dev(opts);
        session::SessionWriter w;
        session::WriterOptions wo;
        wo.sync = false;
        wo.flush_interval = std::chrono::milliseconds(200);
        wo.replace_existing = true;  // our own .part of an earlier, interrupted run
        w.open(part, recording_info(dev), wo);
        const auto total = static_cast<std::int64_t>(duration_s * 1e9 + 0.5);
        const std::int64_t step = 100'000'000;  // 0.1 s of simulated time per round
        bool was_connected = true;
        for (std::int64_t t = 0; t < total;) {
            const std::int64_t dt = std::min(step, total - t);
            dev.advance(std::chrono::nanoseconds(dt));
            t += dt;
            for (auto& c : dev.read_chunks()) {
                // One record per frame, as a recorder writes them: garbage before a line or a
                // packet is a record of its own.
                const auto start = c.bytes.find_first_of("$\xFA");
                if (start != 0 && start != std::string::npos) {
                    w.write_received(c.time.count(), std::string_view(c.bytes).substr(0, start));
                    w.write_received(c.time.count(), std::string_view(c.bytes).substr(start));
                    r.records += 2;
                } else {
                    w.write_received(c.time.count(), c.bytes);
                    ++r.records;
                }
            }
            const bool c = dev.connected();
            if (c && !was_connected) w.write_marker(t, "GAP", {{"reason", "simulated disconnect"}});
            was_connected = c;
            if (!report_progress(progress, static_cast<double>(t) / static_cast<double>(total))) {
                w.close();
                fs::remove(part);
                r.status = Status::Cancelled;
                r.message = "cancelled";
                return r;
            }
        }
        r.counters = dev.counters();
        w.close();
        finish_file(part, out);
        r.duration_s = duration_s;
        r.bytes = fs::file_size(out);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(part, ec);
        r.status = Status::Error;
        r.message = out.string() + ": " + e.what();
    }
    return r;
}

}  // namespace imuwb::sim
