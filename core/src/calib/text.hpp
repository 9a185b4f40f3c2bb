#pragma once
// The calibration files' number text (describe(), notes, messages): %.*g, 4 digits by default.
#include <cstdio>
#include <string>

namespace imuwb::calib::detail {

inline std::string fmt(double v, int digits = 4) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

}  // namespace imuwb::calib::detail
