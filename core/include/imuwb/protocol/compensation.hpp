#pragma once
// Registers 23 (magnetometer), 25 (accelerometer) and 84 (gyro) compensation: one model for all
// three, output = C (measured - B), with C a 3x3 matrix sent row-major (C00, C01, ..., C22) and
// then B0..B2 (sensor-calibration.md 1.1-1.2). B is in Gauss (23), m/s^2 (25) or rad/s (84).
// Defaults: identity and zero. Values are written with C's "%f" (6 decimals), as VectorNav's SDK
// and its programming library do; whether the firmware takes exponents is unverified, so a value
// that "%f" would print as more than 12 characters is refused rather than sent.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace imuwb::protocol {

namespace reg {
inline constexpr int MagCompensation = 23;
inline constexpr int AccelCompensation = 25;
inline constexpr int GyroCompensation = 84;
}  // namespace reg

struct Compensation {
    std::array<double, 9> c{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
    std::array<double, 3> b{0, 0, 0};
    bool operator==(const Compensation&) const = default;
    bool is_identity() const noexcept { return *this == Compensation{}; }
};

// True for 23, 25 and 84.
bool is_compensation_register(int id) noexcept;
// "magnetometer compensation (register 23)", ... ; "register N" for any other id.
std::string compensation_name(int id);
// The unit of B: "G", "m/s^2", "rad/s" (empty for any other id).
const char* compensation_bias_unit(int id) noexcept;

// 12 decimal fields. False with a message naming the field (C11 ... C33, B1 ... B3) otherwise.
bool parse_compensation(std::string_view values, Compensation& out, std::string* error = nullptr);
// "1.000000,0.000000,...": nullopt (with a message naming the field) for a value that is not
// finite or too large for "%f" in a command line (|v| >= 1e5).
std::optional<std::string> format_compensation(const Compensation& c, std::string* error = nullptr);
// Whether `read` (what the unit answered) is `written` to the precision it was printed with:
// every field within 1e-6 (the last "%f" digit) plus 1e-6 relative (a unit that answers in
// fewer digits or in single precision).
bool compensation_matches(const Compensation& written, const Compensation& read) noexcept;
// The largest field difference (for messages).
double compensation_difference(const Compensation& a, const Compensation& b) noexcept;

}  // namespace imuwb::protocol
