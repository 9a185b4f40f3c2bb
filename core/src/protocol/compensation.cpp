// Registers 23, 25 and 84 (compensation.hpp).
#include "imuwb/protocol/compensation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "imuwb/protocol/number.hpp"

namespace imuwb::protocol {
namespace {

constexpr double kMaxMagnitude = 1e5;
constexpr double kAbsTol = 1e-6;
constexpr double kRelTol = 1e-6;

const char* field_name(std::size_t i) {
    static constexpr const char* kNames[12] = {"C11", "C12", "C13", "C21", "C22", "C23",
                                               "C31", "C32", "C33", "B1",  "B2",  "B3"};
    return i < 12 ? kNames[i] : "?";
}

double field(const Compensation& c, std::size_t i) {
    return i < 9 ? c.c[i] : c.b[i - 9];
}

}  // namespace

bool is_compensation_register(int id) noexcept {
    return id == reg::MagCompensation || id == reg::AccelCompensation ||
           id == reg::GyroCompensation;
}

std::string compensation_name(int id) {
    switch (id) {
        case reg::MagCompensation:
            return "magnetometer compensation (register 23)";
        case reg::AccelCompensation:
            return "accelerometer compensation (register 25)";
        case reg::GyroCompensation:
            return "gyro compensation (register 84)";
        default:
            return "register " + std::to_string(id);
    }
}

const char* compensation_bias_unit(int id) noexcept {
    switch (id) {
        case reg::MagCompensation:
            return "G";
        case reg::AccelCompensation:
            return "m/s^2";
        case reg::GyroCompensation:
            return "rad/s";
        default:
            return "";
    }
}

bool parse_compensation(std::string_view values, Compensation& out, std::string* error) {
    std::vector<std::string_view> f;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = values.find(',', start);
        f.push_back(values.substr(start, comma == std::string_view::npos ? comma : comma - start));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (f.size() != 12) {
        if (error)
            *error = "compensation register: expected 12 fields (C11..C33, B1..B3), got " +
                     std::to_string(values.empty() ? 0 : f.size());
        return false;
    }
    Compensation c;
    for (std::size_t i = 0; i < 12; ++i) {
        double v = 0;
        const NumberStatus st = parse_double(f[i], v);
        if (st != NumberStatus::Ok) {
            if (error)
                *error = "compensation register: field " + std::to_string(i + 1) + " (" +
                         field_name(i) + "): '" + std::string(f[i]) + "' is not a number (" +
                         to_string(st) + ")";
            return false;
        }
        (i < 9 ? c.c[i] : c.b[i - 9]) = v;
    }
    out = c;
    return true;
}

std::optional<std::string> format_compensation(const Compensation& c, std::string* error) {
    std::string s;
    for (std::size_t i = 0; i < 12; ++i) {
        const double v = field(c, i);
        if (!std::isfinite(v) || std::fabs(v) >= kMaxMagnitude) {
            if (error) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "%g", v);
                *error = std::string("compensation ") + field_name(i) + " = " + buf +
                         (std::isfinite(v) ? " is too large to write (|value| < 1e5)"
                                           : " is not finite");
            }
            return std::nullopt;
        }
        char buf[32];
        // "-0.000000" would read back as 0: print the rounded value's own sign.
        const double r = std::round(v * 1e6) / 1e6;
        std::snprintf(buf, sizeof buf, "%s%.6f", i == 0 ? "" : ",", r == 0.0 ? 0.0 : r);
        s += buf;
    }
    return s;
}

double compensation_difference(const Compensation& a, const Compensation& b) noexcept {
    double d = 0;
    for (std::size_t i = 0; i < 12; ++i)
        d = std::max(d, std::fabs(field(a, i) - field(b, i)));
    return d;
}

bool compensation_matches(const Compensation& written, const Compensation& read) noexcept {
    for (std::size_t i = 0; i < 12; ++i) {
        const double w = field(written, i), r = field(read, i);
        if (!(std::fabs(w - r) <= kAbsTol + kRelTol * std::fabs(w))) return false;
    }
    return true;
}

}  // namespace imuwb::protocol
