#pragma once
// CSV and plain numeric text: import with automatic header, delimiter, column and time-unit
// detection (all overridable), and export in one documented SI column set.
//
// Export columns (docs/session-format.md, "CSV export"):
//   time_s, gyro_x, gyro_y, gyro_z (rad/s), accel_x, accel_y, accel_z (m/s^2),
//   mag_x, mag_y, mag_z (T), yaw, pitch, roll (rad), temperature (degC), pressure (Pa),
//   then every other channel under its own name. Empty cell = no value (NaN). Numbers are
//   written with 17 significant digits, so an export loads back bit-identical.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/common/progress.hpp"
#include "imuwb/session/load.hpp"

namespace imuwb::session {

enum class TimeUnit { Auto, Seconds, Milliseconds, Microseconds, Nanoseconds };
const char* to_string(TimeUnit u) noexcept;
// "s", "ms", "us", "ns", "auto"; false if unknown.
bool parse_time_unit(std::string_view text, TimeUnit& out) noexcept;

struct CsvOptions {
    char delimiter = 0;  // 0: detect (',', '\t', ';', else whitespace); ' ' = whitespace
    std::optional<bool> has_header;       // unset: detect (a first row that is not all numbers)
    std::string time_column;              // "": guess; "-": none (use rate_hz or 40 Hz)
    TimeUnit time_unit = TimeUnit::Auto;  // Auto: by magnitude (epoch) or by the median step
    // File column name -> channel name ("gyro_x", ..., or any name); "-" drops the column.
    // Applied before (and instead of) the automatic guesses for those columns.
    std::map<std::string, std::string> column_map;
    bool use_raw_column = true;  // a column of "$VN...*hh" lines is the truth when present
    double rate_hz = 0.0;        // for files without a time column (0: 40 Hz)
    ProgressFn progress;
    // Threads that read parts of a large file (over 8 MiB) at once: 0 = up to two, as the
    // hardware allows; 1 = one. The result is the same either way.
    unsigned threads = 0;
};

// The channel a file column name is guessed to be ("" when unknown). Understands
// `rostopic echo -p` names (field.angular_velocity.x), gyro_x / gyroX / wx / acc_x / mag_x, ...
std::string guess_channel(std::string_view column_name);

LoadResult load_csv(const std::filesystem::path& path, const CsvOptions& options = {});
LoadResult load_csv_text(std::string_view text, const std::string& source,
                         const CsvOptions& options = {});

// Writes `s` as CSV (columns above). Returns false and sets `error` on an I/O error.
bool write_csv(const Session& s, std::ostream& out, std::string* error = nullptr);
bool write_csv(const Session& s, const std::filesystem::path& path, std::string* error = nullptr);

// The standard export column names, in order, after time_s.
const std::vector<std::string>& csv_standard_columns();

}  // namespace imuwb::session
