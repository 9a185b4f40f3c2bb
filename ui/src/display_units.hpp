#pragma once
// The units a user can pick for display (plots, live view, statistics). Values in a Session are
// SI; a display unit is a label and the factor from SI. Conversions come from noise/units.hpp.
#include <string>
#include <vector>

#include <QString>
#include <QStringList>

#include "imuwb/session/session.hpp"

namespace imuwb::ui {

// The sensor groups shown side by side in the overview and the live view.
enum class Group { Gyro, Accel, Mag, Attitude };
inline constexpr Group kGroups[] = {Group::Gyro, Group::Accel, Group::Mag, Group::Attitude};

QString group_title(Group g);  // "Gyroscope", ...
// Channel names of the group's three axes ("gyro_x".. / "yaw", "pitch", "roll").
std::vector<std::string> group_channels(Group g);
// The units offered for a group, SI first: gyro rad/s, deg/s; accel m/s^2, g; mag T, Gauss, uT;
// attitude deg, rad (attitude: deg first, as the sensor prints it).
QStringList group_units(Group g);
// Factor from the group's SI unit to `unit` (via noise::conversion_factor); 1 for an unknown unit.
double si_to(Group g, const QString& unit);
QString si_unit(Group g);

// Axis label of a channel ("x", "y", "z", or "yaw" ...).
QString axis_label(const std::string& channel);
// A trace drawn about its mean: its legend name with the mean removed, in the display unit with
// an SI prefix ("x \u2212 36.77 \u00b5rad/s", "z + 9.849 m/s^2"); `shown` is the mean in the
// display unit. The name alone when shown is 0.
QString offset_name(const QString& name, double shown, const QString& unit);
// A unit as a reader reads it, an SI prefix put before it included ("m" + "°/s": "mdeg/s";
// "rad/s/sqrt(Hz)": "rad/s/√Hz"): noise::unit_display, the one home of unit text.
QString shown_unit(const QString& unit);

}  // namespace imuwb::ui
