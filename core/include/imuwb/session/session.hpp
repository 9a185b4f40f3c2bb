#pragma once
// A decoded session in memory: columns of SI-unit samples on one time base, plus where they came
// from. Every loader (our session format, raw VectorNav logs, CSV, ROS bags, MATLAB) produces one;
// statistics, Allan and reports consume it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/session/column.hpp"

namespace imuwb::session {

enum class Quantity {
    AngularRate,    // rad/s
    SpecificForce,  // m/s^2
    MagneticField,  // T
    Angle,          // rad
    LinearAccel,    // m/s^2
    Temperature,    // degC
    Pressure,       // Pa
    Other,          // unit as given
};

const char* to_string(Quantity q) noexcept;
const char* si_unit(Quantity q) noexcept;

// Standard channel names. Loaders use these so that analysis finds the sensors by name:
//   gyro_x gyro_y gyro_z, accel_x accel_y accel_z, mag_x mag_y mag_z, yaw pitch roll,
//   temperature, pressure. Other columns keep a name of their own (Quantity::Other).
struct Channel {
    std::string name;
    Quantity quantity = Quantity::Other;
    std::string unit;  // SI unit of `values` (si_unit(quantity) unless Other)
    Column values;     // one per sample; NaN where a sample lacks this channel (column.hpp)
};

struct DeviceInfo {
    std::string model;
    std::string hardware_revision;
    std::string serial;
    std::string firmware;
};

// What a loader did and found. Shown by `imuwb info` and the GUI.
struct LoadReport {
    std::string loader;  // "imuwb-session", "vectornav-raw", "csv", "ros1-bag", ...
    std::string clock;   // "host-monotonic", "header-stamp", "bag-time", "sensor-count",
                         // "assumed-rate", "file-time-column"
    std::vector<std::string> warnings;  // human-readable, each naming what and where
    std::uint64_t lines_total = 0;      // lines or messages seen
    std::uint64_t lines_good = 0;       // decoded into samples
    std::uint64_t lines_bad = 0;        // checksum failures, malformed, truncated
    // From the sensor's own counter when every sample has one, else from the arrival floor
    // (check_time_base in builder.hpp): receive bursts are neither gaps nor duplicates.
    std::uint64_t gaps = 0;             // places where samples are missing
    std::uint64_t missing_samples = 0;  // samples missing in all
    std::uint64_t duplicates = 0;       // samples repeated
    std::uint64_t non_monotonic = 0;    // dt < 0 (times), steps back (counter)
    bool closed_cleanly = true;         // false: a recording that was not closed (crash, kill)
    // What the column cache did (io::open_session): "read from <file>", "written to <file>",
    // "not written: <why>"; empty where no cache applies. Not part of the session's data (a
    // cached and a decoded load of one file differ only here).
    std::string column_cache;
};

// The load report as JSON, one spelling of its fields for every writer of it (the CLI's "load"
// object, the column cache's header, the .mat export's report_json); column_cache is left out.
nlohmann::json to_json(const LoadReport& r);

struct Session {
    std::string source_path;
    std::vector<double> time_s;  // seconds since the first sample, one per sample
    double rate_hz = 0.0;        // nominal sample rate (measured or given)
    std::vector<Channel> channels;
    DeviceInfo device;
    nlohmann::json metadata = nlohmann::json::object();  // everything else the source said
    LoadReport report;

    std::size_t size() const noexcept { return time_s.size(); }
    double duration_s() const noexcept {
        return time_s.empty() ? 0.0 : time_s.back() - time_s.front();
    }

    const Channel* find(std::string_view name) const noexcept {
        for (const auto& c : channels)
            if (c.name == name) return &c;
        return nullptr;
    }
    Channel* find(std::string_view name) noexcept {
        for (auto& c : channels)
            if (c.name == name) return &c;
        return nullptr;
    }
};

}  // namespace imuwb::session
