// Offline simulation into a session file (offline.hpp).
#include "imuwb/sim/offline.hpp"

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
        wo.epoch_start = true;       // the file depends only on the options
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
        fs::rename(part, out);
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
