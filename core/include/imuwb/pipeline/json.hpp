#pragma once
// JSON forms of the analysis results: the stable output of `imuwb stats|allan|analyze --json`
// (documented in docs/cli-json.md). Non-finite numbers are written as null.
#include <cmath>

#include <nlohmann/json.hpp>

#include "imuwb/analysis/allan.hpp"
#include "imuwb/analysis/statistics.hpp"
#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/noise_params.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::pipeline {

nlohmann::json to_json(const analysis::ChannelStats& s);
nlohmann::json to_json(const analysis::Histogram& h);
nlohmann::json to_json(const analysis::StationarySummary& s);
nlohmann::json to_json(const analysis::AllanResult& r);
nlohmann::json to_json(const noise::NoiseParams& p);
nlohmann::json to_json(const noise::SpecComparison& c);
using session::to_json;  // the LoadReport (session/session.hpp)
// The session's description: source, samples, duration, rate, device, loader report.
nlohmann::json session_json(const session::Session& s);
// Everything; `with_histograms` false leaves the bin counts out.
nlohmann::json to_json(const AnalysisReport& r, bool with_histograms = true);

// A double as JSON: null when not finite.
inline nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

}  // namespace imuwb::pipeline
