#pragma once
// Text of the VN-100 ASCII data messages, as a real unit writes them: explicit sign, zero padded
// fixed widths (vectornav-protocol.md section 1.2: yaw/pitch/roll sign+3.3, mag sign+2.4 Gauss,
// accel sign+2.3 m/s^2, gyro sign+2.6 rad/s), locale independent.
#include <string>

#include "imuwb/protocol/sample.hpp"

namespace imuwb::sim::detail {

// Appends `v` with an explicit sign, at least `int_digits` integer digits and `decimals`
// decimals ("+100.949", "-00.000018").
void append_fixed(std::string& out, double v, int int_digits, int decimals);

// The comma-separated data fields of message `kind` (YPR ... DTV) for sample `s`, e.g.
// "+100.949,-007.330,...". Empty for kinds without a layout (Unknown, Binary).
std::string data_fields(protocol::MessageKind kind, const protocol::Sample& s);

}  // namespace imuwb::sim::detail
