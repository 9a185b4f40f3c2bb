#pragma once
// What the analysis subcommands share: the options that say how to read the input file, and
// opening it through the one "open any session" entry point (io/open.hpp).
#include <set>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "imuwb/analysis/allan.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::cli {

// Options understood by every command that reads a session.
//   --rate HZ        sample rate of files without timestamps (raw logs, numeric text)
//   --topic T        bag topic;  --variable V  MATLAB variable
//   --column C       CSV/text: analyse this file column (name or 1-based index); repeatable as
//   C1,C2
//   --time-column C  CSV/text: the time column ("-" for none); --time-unit s|ms|us|ns
//   --range T0:T1    analyse only this time range (seconds from the first sample; either may be
//   empty)
extern const std::set<std::string> kInputOptions;

// The help text of those options, as a literal so that usage texts can be concatenated with it.
#define IMUWB_INPUT_HELP                                                                           \
    "Input options (every format imuwb reads: our sessions, raw VectorNav logs and serial\n"       \
    "captures, CSV and plain numeric text, ROS 1 bags, ROS 2 .db3 and .mcap bags, MATLAB .mat):\n" \
    "  --rate HZ          sample rate of files without timestamps (default 40 Hz, the VN-100's)\n" \
    "  --topic T          bag topic (default: the only IMU topic)\n"                               \
    "  --variable V       MATLAB variable (default: the first usable one)\n"                       \
    "  --mat-columns L    MATLAB matrix: its columns instead of the guess, as the guess warning\n" \
    "                     prints them, e.g. "                                                      \
    "time=1:us,ypr=2-4:deg,mag=5-7:Gauss,gyro=11-13:rad/s\n"                                       \
    "  --column C[,C..]   CSV/text: analyse these file columns (names or 1-based indices)\n"       \
    "  --time-column C    CSV/text: the time column, '-' for none (then --rate applies)\n"         \
    "  --time-unit U      CSV/text: s, ms, us or ns (default: detected)\n"                         \
    "  --quantity Q       what the --column columns (default: every unnamed one) measure: gyro,\n" \
    "                     accel or mag; their noise terms are then read\n"                         \
    "  --unit U           the unit of those columns (default SI: rad/s, m/s^2, T), e.g. deg/s\n"   \
    "  --range T0:T1      only the samples from T0 to T1 seconds after the first (T0: or :T1);\n"  \
    "                     auto: the longest stationary part (disturbed windows left out)\n"        \
    "A file of 128 MiB or more is decoded once: its columns are kept beside it in "                \
    "FILE.imuwbcache\n"                                                                            \
    "and read from there next time (IMUWB_COLUMN_CACHE=off: never; docs/session-format.md).\n"

struct OpenedSession {
    session::Session session;
    std::vector<std::string> columns;  // channels named by --column (empty: not given)
};

// Opens FILE (throws std::runtime_error with the loader's message on failure; loader warnings go
// to io.err as "imuwb CMD: warning: ...").
OpenedSession open_input(const std::string& command, const std::string& file, const Args& args,
                         Io& io);

// "--range T0:T1" -> optional bounds. Throws std::invalid_argument on a malformed range.
// --range T0:T1 (either side may be empty); true for --range auto (the longest stationary part,
// pipeline::AnalyzeOptions::auto_range).
bool parse_range(const Args& args, std::optional<double>& t0, std::optional<double>& t1);

// --variable and --mat-columns into `opt` (every command that opens a file takes them); throws
// std::invalid_argument for a layout that does not parse.
void apply_mat_options(const Args& args, io::OpenOptions& opt);

// "--channels gyro,accel_x" -> channel names (groups gyro/accel/mag expand to their three axes).
std::vector<std::string> parse_channels(const std::string& list);

// "--taus octave|decade|dense[:N]|all|m1,m2,..." (m are averaging factors).
analysis::TauGrid parse_taus(const std::string& spec);

// "--ci 0.683" or "--ci 68.3" (percent) -> a level in (0, 1).
double parse_ci(const std::string& text);

}  // namespace imuwb::cli
