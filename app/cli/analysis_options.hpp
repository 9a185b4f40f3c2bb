#pragma once
// The analysis options of `imuwb analyze`, shared by `imuwb report` and `imuwb export` so that
// their numbers are exactly those of `imuwb analyze` (same options, same defaults).
#include <set>
#include <string>

#include "args.hpp"
#include "imuwb/pipeline/analyze.hpp"

namespace imuwb::cli {

// --datasheet --channels --estimator --taus --ci --max-n2 --range (value options; max-n2 a flag).
extern const std::set<std::string> kAnalysisOptions;
#define IMUWB_ANALYSIS_HELP                                                              \
    "Analysis options (as for imuwb analyze, with its defaults):\n"                      \
    "  --datasheet NAME   compare with a datasheet profile (e.g. vn100)\n"               \
    "  --channels LIST    channels to analyse (gyro, accel, mag expand to three axes)\n" \
    "  --estimator NAME   oadev (default), adev, mdev, tdev, hdev, ohdev, totdev\n"      \
    "  --taus GRID        octave|decade|dense[:N]|all|m1,m2,... (default dense:100)\n"   \
    "  --ci LEVEL         confidence level of the intervals (default 0.683)\n"           \
    "  --max-n2           extend the tau grid to two terms (default: Stable32 limits)\n"

// Fills the AnalyzeOptions from the command line, as `imuwb analyze` does (without channels,
// which need the opened session: see channels_for).
pipeline::AnalyzeOptions analysis_options(const Args& args);
// --channels, else the --column names, else empty (every channel).
std::vector<std::string> channels_for(const Args& args, const std::vector<std::string>& columns);

}  // namespace imuwb::cli
