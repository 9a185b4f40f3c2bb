#pragma once
// The whole characterisation of a session: per-channel statistics and histogram, the Allan
// deviation with confidence intervals, the IEEE 952 noise parameters and the datasheet
// comparison, plus what a stationary record says about tilt, |g| and |B|. `imuwb analyze`,
// `imuwb stats`, the workstation and the report all take their numbers from here.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/stationarity.hpp"
#include "imuwb/analysis/statistics.hpp"
#include "imuwb/common/progress.hpp"
#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/noise_params.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::pipeline {

struct AnalyzeOptions {
    // Channels to analyse; empty: every gyro_*, accel_*, mag_* channel of the session.
    std::vector<std::string> channels;
    // Time range (seconds on the session's time base) the analysis uses; unset: all of it.
    std::optional<double> t_begin, t_end;
    // Instead: the longest stationary part of the session (stationarity_of; `--range auto`).
    bool auto_range = false;

    bool statistics = true;
    bool histogram = true;
    analysis::StatsOptions stats;
    analysis::HistogramOptions hist;

    bool allan = true;
    analysis::AllanOptions allan_options = default_allan_options();
    bool noise = true;  // noise parameters (rate channels with a known quantity only)
    noise::NoiseOptions noise_options;

    // Datasheet to compare against (model name, case-insensitive); empty: none.
    std::string datasheet;
    std::vector<std::filesystem::path> datasheet_dirs;  // empty: noise::default_datasheet_dirs()

    int threads = 0;  // channel-level parallelism; 0 = min(2, hardware)

    static analysis::AllanOptions default_allan_options() {
        analysis::AllanOptions o;
        o.grid.kind = analysis::TauGrid::Kind::Dense;
        o.grid.dense_count = 100;
        return o;
    }
};

struct ChannelAnalysis {
    std::string name;
    session::Quantity quantity = session::Quantity::Other;
    std::string unit;
    analysis::ChannelStats stats;
    analysis::Histogram histogram;
    analysis::AllanResult allan;
    std::optional<noise::NoiseParams> noise;        // rate channels of a known quantity
    std::vector<noise::SpecComparison> comparison;  // with the datasheet, when one was chosen
};

struct AnalysisReport {
    Status status = Status::Ok;
    std::string message;

    std::string source;
    std::size_t first_sample = 0;  // index range analysed, [first, first + samples)
    std::size_t samples = 0;
    double t_begin = 0.0, t_end = 0.0;  // s
    double rate_hz = 0.0;
    double tau0 = 0.0;

    std::optional<analysis::StationarySummary> stationary;  // when accel and/or mag are present
    // Where the whole session is not stationary (gyro and accelerometer channels; stationarity_of)
    // and the longest part that is. A note says so when the analysed range holds a disturbance.
    analysis::Stationarity stationarity;
    std::vector<ChannelAnalysis> channels;
    std::string datasheet_model;     // empty when none was compared
    std::vector<std::string> notes;  // e.g. "datasheet 'xyz' not found; searched ..."

    const ChannelAnalysis* find(std::string_view name) const noexcept {
        for (const auto& c : channels)
            if (c.name == name) return &c;
        return nullptr;
    }
};

// Disturbed windows of the whole session, from its gyro and accelerometer channels (else every
// rate channel of a known quantity): `imuwb analyze --range auto`, the workstation's
// "Stationary part" button and the report use it.
analysis::Stationarity stationarity_of(const session::Session& session);

// The noise quantity of a session channel, if it has one (gyro rad/s, accel m/s^2, mag T).
std::optional<noise::SensorQuantity> sensor_quantity(session::Quantity q) noexcept;

// Status::Error when a requested channel does not exist, the range selects fewer than 2 samples
// or the session has no rate; Status::Cancelled (no channels) when `progress` returns false.
AnalysisReport analyze(const session::Session& session, const AnalyzeOptions& options,
                       const ProgressFn& progress = {});

}  // namespace imuwb::pipeline
