#pragma once
// What each calibration takes from a session, in one place for the CLI and the GUI:
//  - the magnetometer samples in Gauss (the unit of register 23), in a time range;
//  - the temperature and the gyro/accelerometer axes of the samples that carry all of them.
// Errors name what the session lacks and what it has (std::runtime_error).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "imuwb/calib/temperature.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::calib {

// mag_x, mag_y, mag_z (tesla in the session) as Gauss, within [t0, t1] (unset: open).
std::vector<Eigen::Vector3d> mag_samples_gauss(const session::Session& s,
                                               std::optional<double> t0 = std::nullopt,
                                               std::optional<double> t1 = std::nullopt);

// The temperature record: every sample with a finite temperature and finite values on every
// gyro_*/accel_* axis the session has, within [t0, t1]. `channels()` views into this object.
struct TemperatureRecord {
    std::vector<double> time_s, temperature_degc;
    std::vector<std::string> names, units;
    std::vector<std::vector<double>> values;
    std::size_t skipped = 0;  // samples left out (no temperature, or an axis missing)
    std::vector<TempChannelInput> channels() const;
};
TemperatureRecord temperature_record(const session::Session& s,
                                     std::optional<double> t0 = std::nullopt,
                                     std::optional<double> t1 = std::nullopt);

// The accelerometer (m/s^2) and gyro (rad/s) of every sample within [t0, t1], with its time; gyro
// empty when the session has none. Rows with a NaN are the fit's to skip (it counts them).
struct ImuRecord {
    std::vector<double> time_s;
    std::vector<Eigen::Vector3d> accel, gyro;
};
ImuRecord imu_record(const session::Session& s, std::optional<double> t0 = std::nullopt,
                     std::optional<double> t1 = std::nullopt);

}  // namespace imuwb::calib
