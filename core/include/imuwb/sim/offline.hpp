#pragma once
// Offline simulation: a session file (.imuwb) written directly in simulated time, as fast as the
// machine goes. Host timestamps are the simulated time each frame's last byte left the device
// (monotonic), and the file is byte-identical for the same options (the writer's wall-clock
// start fields are replaced by fixed values and "simulated": true is recorded).
#include <cstdint>
#include <filesystem>
#include <string>

#include "imuwb/common/progress.hpp"
#include "imuwb/session/writer.hpp"
#include "imuwb/sim/virtual_vn100.hpp"

namespace imuwb::sim {

struct OfflineResult {
    Status status = Status::Ok;
    std::string message;  // Error: names the file and the problem
    double duration_s = 0;
    std::uint64_t records = 0;  // line + bytes records written
    std::uint64_t bytes = 0;    // file size
    SimCounters counters;
    bool ok() const noexcept { return status == Status::Ok; }
};

// The #META information of a simulated recording: device identity, configuration and
// extra = {"simulated": true, "seed", "profile", "faults", "noise_model": to_json(model)}.
session::RecordingInfo recording_info(const VirtualVn100& dev);

// Simulates `duration_s` seconds and writes them to `out` (via `out` + ".part", renamed when
// complete; nothing is left behind on error or cancellation).
OfflineResult write_simulated_session(const std::filesystem::path& out, const SimOptions& opts,
                                      double duration_s, const ProgressFn& progress = {});

}  // namespace imuwb::sim
