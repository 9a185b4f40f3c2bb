#pragma once
// A decoded measurement from a VN-100, whatever message (ASCII or binary) carried it.
// Everything is in SI units in the body frame; attitude is body relative to local NED.
//
//   angular rate         rad/s
//   specific force       m/s^2 (gravity included, a level unit at rest reads about -9.8 on z)
//   linear acceleration  m/s^2 (gravity removed; YBA body frame, YIA NED frame)
//   magnetic field       tesla (the device sends Gauss; 1 G = 1e-4 T; mag_gauss() gives it back)
//   Euler angles         rad, 3-2-1 yaw, pitch, roll (the device sends degrees)
//   quaternion           unit, body to NED (the device sends x, y, z, w: vector part first)
//   temperature          degC, pressure Pa (the device sends kPa)
//   delta theta          rad, delta velocity m/s, dt s (DTV; the device sends degrees)
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imuwb::protocol {

// The asynchronous message that produced a sample.
enum class MessageKind : std::uint8_t {
    Unknown = 0,
    YPR,
    QTN,
    QMR,
    MAG,
    ACC,
    GYR,
    MAR,
    YMR,
    YBA,
    YIA,
    IMU,
    DTV,
    Binary,
};

const char* to_string(MessageKind kind) noexcept;

// Bit flags: which members of Sample hold data.
namespace field {
inline constexpr std::uint32_t Ypr = 1u << 0;
inline constexpr std::uint32_t Quaternion = 1u << 1;
inline constexpr std::uint32_t Mag = 1u << 2;
inline constexpr std::uint32_t Accel = 1u << 3;
inline constexpr std::uint32_t Gyro = 1u << 4;
inline constexpr std::uint32_t LinearAccelBody = 1u << 5;
inline constexpr std::uint32_t LinearAccelNed = 1u << 6;
inline constexpr std::uint32_t Temperature = 1u << 7;
inline constexpr std::uint32_t Pressure = 1u << 8;
inline constexpr std::uint32_t DeltaTheta = 1u << 9;
inline constexpr std::uint32_t DeltaVelocity = 1u << 10;
inline constexpr std::uint32_t Status = 1u << 11;         // the optional ",Sxxxx" field
inline constexpr std::uint32_t Count = 1u << 12;          // the optional ",Tnnnn" field
inline constexpr std::uint32_t TimeStartup = 1u << 13;    // binary: ns since power-up
inline constexpr std::uint32_t Uncompensated = 1u << 14;  // IMU message: values not compensated
// The quaternion was computed from yaw/pitch/roll (an ASCII YPR/YMR/... message), not sent.
inline constexpr std::uint32_t QuaternionDerived = 1u << 15;
}  // namespace field

struct Sample {
    MessageKind kind = MessageKind::Unknown;
    std::uint32_t fields = 0;

    Eigen::Vector3d ypr_rad = Eigen::Vector3d::Zero();  // yaw, pitch, roll
    Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
    Eigen::Vector3d mag_T = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
    Eigen::Vector3d lin_accel = Eigen::Vector3d::Zero();  // body (YBA) or NED (YIA), see fields
    Eigen::Vector3d delta_theta = Eigen::Vector3d::Zero();
    Eigen::Vector3d delta_vel = Eigen::Vector3d::Zero();
    double dt = 0.0;
    double temperature_C = 0.0;
    double pressure_Pa = 0.0;
    std::uint16_t status = 0;
    std::uint64_t count = 0;
    std::uint64_t time_startup_ns = 0;

    // The line exactly as received (ASCII messages), without the line ending.
    std::string raw;

    bool has(std::uint32_t f) const noexcept { return (fields & f) == f; }
    Eigen::Vector3d mag_gauss() const { return mag_T * 1e4; }
    Eigen::Vector3d ypr_deg() const;
};

// 3-2-1 Euler angles (rad) <-> body-to-NED unit quaternion.
Eigen::Quaterniond quat_from_ypr(const Eigen::Vector3d& ypr_rad);
Eigen::Vector3d ypr_from_quat(const Eigen::Quaterniond& q);

}  // namespace imuwb::protocol
