#pragma once
// The parameter table as plain data, built from an analysis report with the units and method the
// user picked: one section per sensor, one row per noise term (Q, N, B, sigma_min, K, R), one cell
// per axis. The widget shows it and the exporters (CSV, JSON, Markdown, LaTeX) write it, so that
// what is exported is exactly what is shown.
#include <map>
#include <string>
#include <vector>

#include "imuwb/noise/datasheet.hpp"
#include "imuwb/pipeline/analyze.hpp"

namespace imuwb::ui {

enum class MethodChoice { Best, Fit, Slope };  // Best: the fit when resolved, else the slope

struct ParameterCell {
    bool resolved = false;
    double value = 0.0;         // in the row's unit
    double uncertainty = 0.0;   // 1 sigma, row unit (0 when unknown)
    std::string method;         // "fit", "slope", "curve minimum"
    std::string reason;         // why unresolved
    std::string verdict;        // "within", "marginal", "outside", "typical", "not reached", ""
    std::string verdict_label;  // noise::verdict_label: "within spec", "1.2x typical", ...
    double ratio = 0.0;         // measured / spec when compared
};

struct ParameterRow {
    std::string key;    // "Q", "N", "B", "sigma_min", "K", "R"
    std::string label;  // "N (random walk)"
    std::string unit;
    std::vector<std::string> channels;  // axis channel names, as columns
    std::vector<ParameterCell> cells;
    std::string spec;  // datasheet figure in the row's unit, "" when none ("0.0035 (max)")
};

struct ParameterSection {
    std::string sensor;  // "gyro", "accel", "mag"
    noise::SensorQuantity quantity = noise::SensorQuantity::AngularRate;
    std::vector<ParameterRow> rows;
};

struct ParameterTableData {
    std::string source;
    std::string datasheet;  // model compared against, "" for none
    double t_begin = 0.0, t_end = 0.0;
    std::vector<ParameterSection> sections;
};

// Row keys in display order.
const std::vector<std::string>& parameter_keys();
// The units offered for a row (SI first, then what datasheets and people use).
std::vector<std::string> parameter_units(noise::SensorQuantity q, const std::string& key);

// Builds the table; `units` maps "<sensor>/<key>" to a unit (missing: SI).
ParameterTableData build_parameter_table(const pipeline::AnalysisReport& report,
                                         MethodChoice method,
                                         const std::map<std::string, std::string>& units);

}  // namespace imuwb::ui
