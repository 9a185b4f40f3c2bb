#include "imuwb/session/session.hpp"

namespace imuwb::session {

nlohmann::json to_json(const LoadReport& r) {
    return {{"loader", r.loader},
            {"clock", r.clock},
            {"lines_total", r.lines_total},
            {"lines_good", r.lines_good},
            {"lines_bad", r.lines_bad},
            {"gaps", r.gaps},
            {"missing_samples", r.missing_samples},
            {"duplicates", r.duplicates},
            {"non_monotonic", r.non_monotonic},
            {"closed_cleanly", r.closed_cleanly},
            {"warnings", r.warnings}};
}

const char* to_string(Quantity q) noexcept {
    switch (q) {
        case Quantity::AngularRate:
            return "angular_rate";
        case Quantity::SpecificForce:
            return "specific_force";
        case Quantity::MagneticField:
            return "magnetic_field";
        case Quantity::Angle:
            return "angle";
        case Quantity::LinearAccel:
            return "linear_acceleration";
        case Quantity::Temperature:
            return "temperature";
        case Quantity::Pressure:
            return "pressure";
        case Quantity::Other:
            return "other";
    }
    return "other";
}

const char* si_unit(Quantity q) noexcept {
    switch (q) {
        case Quantity::AngularRate:
            return "rad/s";
        case Quantity::SpecificForce:
            return "m/s^2";
        case Quantity::MagneticField:
            return "T";
        case Quantity::Angle:
            return "rad";
        case Quantity::LinearAccel:
            return "m/s^2";
        case Quantity::Temperature:
            return "degC";
        case Quantity::Pressure:
            return "Pa";
        case Quantity::Other:
            return "";
    }
    return "";
}

}  // namespace imuwb::session
