// ASCII message fields (ascii_format.hpp).
#include "ascii_format.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

namespace imuwb::sim::detail {

void append_fixed(std::string& out, double v, int int_digits, int decimals) {
    if (!std::isfinite(v)) v = 0.0;
    const double scale = std::pow(10.0, decimals);
    double r = std::round(std::fabs(v) * scale) / scale;
    const bool negative = v < 0 && r != 0.0;
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, r, std::chars_format::fixed, decimals);
    if (res.ec != std::errc()) {  // cannot happen for the magnitudes involved; stay well-formed
        r = 0.0;
        res = std::to_chars(buf, buf + sizeof buf, r, std::chars_format::fixed, decimals);
    }
    const std::string_view digits(buf, static_cast<std::size_t>(res.ptr - buf));
    const auto dot = digits.find('.');
    const int have = static_cast<int>(dot == std::string_view::npos ? digits.size() : dot);
    out.push_back(negative ? '-' : '+');
    for (int i = have; i < int_digits; ++i)
        out.push_back('0');
    out.append(digits);
}

namespace {

void vec(std::string& out, const Eigen::Vector3d& v, int int_digits, int decimals) {
    for (int i = 0; i < 3; ++i) {
        out.push_back(',');
        append_fixed(out, v[i], int_digits, decimals);
    }
}

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

std::string data_fields(protocol::MessageKind kind, const protocol::Sample& s) {
    using protocol::MessageKind;
    std::string out;
    out.reserve(128);
    const Eigen::Vector3d ypr_deg = s.ypr_rad * kRadToDeg;
    const Eigen::Vector3d mag_g = s.mag_T * 1e4;
    auto quat = [&] {
        const double q[4] = {s.quat.x(), s.quat.y(), s.quat.z(), s.quat.w()};
        for (double c : q) {
            out.push_back(',');
            append_fixed(out, c, 1, 6);
        }
    };
    switch (kind) {
        case MessageKind::YPR:
            vec(out, ypr_deg, 3, 3);
            break;
        case MessageKind::QTN:
            quat();
            break;
        case MessageKind::QMR:
            quat();
            vec(out, mag_g, 2, 4);
            vec(out, s.accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::MAG:
            vec(out, mag_g, 2, 4);
            break;
        case MessageKind::ACC:
            vec(out, s.accel, 2, 3);
            break;
        case MessageKind::GYR:
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::MAR:
            vec(out, mag_g, 2, 4);
            vec(out, s.accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::YMR:
            vec(out, ypr_deg, 3, 3);
            vec(out, mag_g, 2, 4);
            vec(out, s.accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::YBA:
            vec(out, ypr_deg, 3, 3);
            vec(out, s.lin_accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::YIA:
            vec(out, ypr_deg, 3, 3);
            vec(out, s.quat.toRotationMatrix() * s.lin_accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            break;
        case MessageKind::IMU:
            vec(out, mag_g, 2, 4);
            vec(out, s.accel, 2, 3);
            vec(out, s.gyro, 2, 6);
            out.push_back(',');
            append_fixed(out, s.temperature_C, 3, 1);
            out.push_back(',');
            append_fixed(out, s.pressure_Pa * 1e-3, 3, 3);
            break;
        case MessageKind::DTV:
            out.push_back(',');
            append_fixed(out, s.dt, 1, 6);
            vec(out, s.delta_theta * kRadToDeg, 3, 5);
            vec(out, s.delta_vel, 3, 5);
            break;
        default:
            return {};
    }
    return out.substr(1);  // without the leading ','
}

}  // namespace imuwb::sim::detail
