#pragma once
// A bare column of numbers (one rate channel, as allantools users keep it; a CSV whose header
// names nothing we know) gets a quantity and a unit from the user: `--quantity gyro|accel|mag
// [--unit U]` on the CLI, the same choice in the workstation's open dialog. The values are
// converted to SI (rad/s, m/s^2, T) so that every later step sees what a known channel gives.
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/session/session.hpp"

namespace imuwb::pipeline {

// "gyro" / "angular_rate", "accel" / "specific_force", "mag" / "magnetic_field"; false else.
bool parse_quantity(std::string_view text, session::Quantity& out);
// The SI unit of a sensor quantity ("rad/s", "m/s^2", "T").
const char* si_unit_of(session::Quantity q) noexcept;

// Gives `channels` (every channel of an unknown quantity when empty) the quantity `q`, their
// values read in `unit` (empty: SI) and converted to SI. Throws std::invalid_argument naming
// the channel, or the unit and what it should be compatible with, or listing the channels there
// are.
void assign_quantity(session::Session& s, const std::vector<std::string>& channels,
                     session::Quantity q, const std::string& unit);

// "gyro_x, accel_x, col3" for messages.
std::string channel_list(const session::Session& s);

}  // namespace imuwb::pipeline
