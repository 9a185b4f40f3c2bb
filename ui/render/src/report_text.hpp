#pragma once
// Shared wording of the report: sensor groups, term names, customary units.
#include <string>
#include <vector>

#include <QString>

#include "imuwb/noise/noise_params.hpp"
#include "imuwb/noise/units.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/render/report.hpp"

namespace imuwb::render::detail {

// Text helpers of every report file: a std::string as QString, a number as the report prints it.
inline QString q(const std::string& s) {
    return QString::fromStdString(s);
}
inline QString n(double v, int digits = 6) {
    return format_number(v, digits);
}
// A unit as the reader reads it ("rad/s/√Hz", "m/s²": noise::unit_display, the one home).
inline QString u(const std::string& unit) {
    return QString::fromStdString(noise::unit_display(unit));
}

// "gyro", "accel", "mag" (the prefix of the channel name before '_'), or the whole name.
std::string sensor_of(const std::string& channel);
// Sensors in first-seen order, each with its channels.
struct SensorGroup {
    std::string sensor;
    std::vector<const pipeline::ChannelAnalysis*> channels;
};
std::vector<SensorGroup> sensor_groups(const pipeline::AnalysisReport& r);

// "angle random walk", "velocity random walk", "bias instability", "rate random walk", ...
QString term_name(noise::Term t, noise::SensorQuantity q);
// "0.1234 deg/sqrt(h)" or empty when there is no customary unit.
QString customary(double si_value, const std::string& si_unit, noise::SensorQuantity q,
                  noise::Term t);

}  // namespace imuwb::render::detail
