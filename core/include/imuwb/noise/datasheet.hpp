#pragma once
// Datasheet profiles (resources/datasheets/*.json, schema in resources/datasheets/README.md),
// loaded at run time from a list of folders, and the comparison of measured noise parameters
// against them.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/noise/noise_params.hpp"

namespace imuwb::noise {

// A file that cannot be used: the message names the file and the JSON path
// ("vn100.json: /sensors/gyro/specs/2/unit: ...").
class DatasheetError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

enum class SpecParameter {
    Quantization,     // compared with Q
    NoiseDensity,     // compared with N (ARW / VRW in any compatible unit, e.g. deg/sqrt(h))
    BiasInstability,  // compared with sigma_min (convention allan_minimum) or B (ieee_b)
    RateRandomWalk,   // compared with K
    RateRamp,         // compared with R
    Range,            // informational
    Resolution,       // informational
    Bandwidth,        // informational
};
const char* to_string(SpecParameter p) noexcept;

enum class SpecLimit { Max, Typical };

struct SpecEntry {
    SpecParameter parameter = SpecParameter::NoiseDensity;
    double value = 0.0;
    std::string unit;  // as written in the file, e.g. "deg/s/sqrt(Hz)"
    SpecLimit limit = SpecLimit::Typical;
    bool sigma_min_convention = true;  // bias_instability: the figure is the Allan minimum
    bool compare = true;               // false: shown, never compared (e.g. a suspect figure)
    bool verified = false;
    std::string source;
    std::string note;
    std::string json_path;  // where it sits in the file, for messages
};

struct SensorSpec {
    std::string name;  // "gyro", "accel", "mag"
    SensorQuantity quantity = SensorQuantity::AngularRate;
    std::vector<std::string> channels;  // session channel names it applies to
    std::vector<SpecEntry> specs;
};

struct Datasheet {
    std::string model;
    std::string vendor;
    std::string description;
    std::vector<std::string> notes;
    std::filesystem::path file;
    std::vector<SensorSpec> sensors;

    const SensorSpec* sensor(std::string_view name) const noexcept;
    const SensorSpec* sensor_for_channel(std::string_view channel) const noexcept;
};

// Throws DatasheetError. `origin` names the source in messages.
Datasheet parse_datasheet(const nlohmann::json& j, const std::string& origin);
Datasheet load_datasheet(const std::filesystem::path& file);

struct DatasheetLibrary {
    std::vector<Datasheet> sheets;    // one per model; a later folder overrides an earlier one
    std::vector<std::string> errors;  // files that could not be used (the others still load)
    std::vector<std::filesystem::path> searched;

    const Datasheet* find(std::string_view model) const noexcept;  // case-insensitive
};

// Every *.json of each folder (missing folders are skipped), in order.
DatasheetLibrary load_datasheets(const std::vector<std::filesystem::path>& dirs);

// The standard search list, lowest priority first:
//   data_dir(exe_dir)/datasheets (imuwb/common/data_dir.hpp: the installed package's
//   /usr/share/imu-workbench/datasheets, or the build tree's copy of resources/datasheets),
//   $XDG_CONFIG_HOME/imu-workbench/datasheets (else ~/.config/imu-workbench/datasheets),
//   then each folder of $IMUWB_DATASHEET_PATH (':'-separated).
std::vector<std::filesystem::path> default_datasheet_dirs(
    const std::filesystem::path& exe_dir = {});

// Within / Marginal / Outside: only against a "max" limit. Typical: a typical figure is no
// limit, so it gets the ratio only ("1.2x typical"). NotReached: the bias-instability floor is
// not in the record (the curve's minimum is its last point).
enum class Verdict { Within, Marginal, Outside, Typical, NotReached, NotCompared };
const char* to_string(Verdict v) noexcept;  // "within", ..., "typical", "not reached", ...

struct SpecComparison {
    SpecEntry spec;
    std::string measured_name;  // "N (fit)", "sigma_min", "B (slope)", ...
    bool available = false;     // false: nothing measured to compare (reason says why)
    std::string reason;
    double measured_si = 0.0, measured_sigma_si = 0.0;
    std::string si_unit;
    double measured_in_spec_unit = 0.0, measured_sigma_in_spec_unit = 0.0;
    double spec_si = 0.0;  // the datasheet figure in SI
    double ratio = 0.0;    // measured / spec
    Verdict verdict = Verdict::NotCompared;
    std::string text;  // one line, both values in the datasheet's unit and in SI
};

// For every comparable spec of the sensor: the measured value (the fit when resolved, else the
// slope method), ratio and verdict. Max limits: Within when measured + 2 sigma <= spec, Outside
// when measured - 2 sigma > spec, else Marginal. Typical figures: Verdict::Typical, the ratio
// only. A bias instability read as the Allan minimum when the minimum is the curve's last point:
// NotReached, with the record length it would need.
std::vector<SpecComparison> compare(const NoiseParams& measured, const SensorSpec& sensor);

// The short label of a comparison for tables (GUI, report): "within spec", "marginal",
// "outside spec", "1.2x typical", "not reached", or "" when not compared.
std::string verdict_label(const SpecComparison& c);

}  // namespace imuwb::noise
