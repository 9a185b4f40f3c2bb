#pragma once
// Where a "stationary" record is not: someone picked the unit up, the table was bumped, the
// sensor was still settling. An Allan curve of a record with a disturbance in it is the
// disturbance's, not the sensor's (the shared MATLAB file is disturbed at 0-10 s and at
// 215-240 s; its first 230 s gave a curve with a bump).
//
// The record is cut into windows (default 5 s). A window is disturbed when, on any channel,
// its standard deviation is well above the record's typical one, or its mean steps away from
// the previous window's by far more than neighbouring windows do (robust statistics: medians
// and MADs over the record, so that a slow drift, temperature, is not a disturbance). Disturbed
// windows grow by one window on each side (the settling), and the proposed range is the
// longest undisturbed span.
#include <span>
#include <string>
#include <vector>

#include "imuwb/common/samples.hpp"

namespace imuwb::analysis {

struct StationarityOptions {
    double window_s = 5.0;
    std::size_t min_window_samples = 20;  // windows are at least this long
    double std_ratio = 2.0;               // disturbed: std > std_ratio * median std ...
    double std_mads = 8.0;   // ... and > median + std_mads robust sds of the window stds
    double step_mads = 8.0;  // or |mean - previous mean| > step_mads robust sds of steps
};

struct TimeSpan {
    double begin = 0.0, end = 0.0;  // s, on the record's time base
};

struct Stationarity {
    bool checked = false;    // false: too short to tell (fewer than 4 windows)
    bool stationary = true;  // no disturbed window
    double window_s = 0.0;
    std::vector<TimeSpan> disturbed;  // merged, with their settling margin
    TimeSpan proposed;                // the longest undisturbed span (the whole record if none)
    double proposed_fraction = 1.0;   // of the record's duration
    std::string text;  // one line: "disturbed at 0-15 s, 215-245 s; stationary 245-1144 s ..."
};

// `time` ascending, each of `channels` the same length (NaN samples are skipped).
Stationarity find_stationary_range(std::span<const double> time,
                                   const std::vector<Samples>& channels,
                                   const StationarityOptions& options = {});

}  // namespace imuwb::analysis
