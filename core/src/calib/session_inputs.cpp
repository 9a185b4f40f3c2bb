// What each calibration takes from a session (session_inputs.hpp).
#include "imuwb/calib/session_inputs.hpp"

#include <cmath>
#include <stdexcept>

namespace imuwb::calib {
namespace {

std::string channel_list(const session::Session& s) {
    std::string have;
    for (const auto& c : s.channels)
        have += (have.empty() ? "" : ", ") + c.name;
    return have.empty() ? "none" : have;
}

bool outside(double t, std::optional<double> t0, std::optional<double> t1) {
    return (t0 && t < *t0) || (t1 && t > *t1);
}

}  // namespace

std::vector<Eigen::Vector3d> mag_samples_gauss(const session::Session& s, std::optional<double> t0,
                                               std::optional<double> t1) {
    const auto* mx = s.find("mag_x");
    const auto* my = s.find("mag_y");
    const auto* mz = s.find("mag_z");
    if (!mx || !my || !mz)
        throw std::runtime_error(
            "no magnetometer channels mag_x, mag_y, mag_z (it has: " + channel_list(s) + ")");
    constexpr double kGaussPerTesla = 1e4;
    std::vector<Eigen::Vector3d> m;
    m.reserve(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (outside(s.time_s[i], t0, t1)) continue;
        m.emplace_back(mx->values[i] * kGaussPerTesla, my->values[i] * kGaussPerTesla,
                       mz->values[i] * kGaussPerTesla);
    }
    return m;
}

std::vector<TempChannelInput> TemperatureRecord::channels() const {
    std::vector<TempChannelInput> out;
    for (std::size_t k = 0; k < names.size(); ++k)
        out.push_back({names[k], units[k], values[k]});
    return out;
}

TemperatureRecord temperature_record(const session::Session& s, std::optional<double> t0,
                                     std::optional<double> t1) {
    const auto* temp = s.find("temperature");
    if (!temp)
        throw std::runtime_error(
            "no temperature channel (record $VNIMU or a binary output with Temp; it has: " +
            channel_list(s) + ")");
    std::vector<const session::Channel*> chans;
    for (const char* name : {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"})
        if (const auto* c = s.find(name)) chans.push_back(c);
    if (chans.empty()) throw std::runtime_error("no gyro or accelerometer channels");
    TemperatureRecord r;
    r.values.resize(chans.size());
    for (const auto* c : chans) {
        r.names.push_back(c->name);
        r.units.push_back(c->unit);
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (outside(s.time_s[i], t0, t1)) continue;
        bool ok = std::isfinite(temp->values[i]);
        for (const auto* c : chans)
            ok = ok && std::isfinite(c->values[i]);
        if (!ok) {
            ++r.skipped;
            continue;
        }
        r.time_s.push_back(s.time_s[i]);
        r.temperature_degc.push_back(temp->values[i]);
        for (std::size_t k = 0; k < chans.size(); ++k)
            r.values[k].push_back(chans[k]->values[i]);
    }
    return r;
}

ImuRecord imu_record(const session::Session& s, std::optional<double> t0,
                     std::optional<double> t1) {
    const auto* ax = s.find("accel_x");
    const auto* ay = s.find("accel_y");
    const auto* az = s.find("accel_z");
    if (!ax || !ay || !az)
        throw std::runtime_error("no accelerometer channels accel_x, accel_y, accel_z (it has: " +
                                 channel_list(s) + ")");
    const auto* gx = s.find("gyro_x");
    const auto* gy = s.find("gyro_y");
    const auto* gz = s.find("gyro_z");
    const bool gyro = gx && gy && gz;
    ImuRecord r;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (outside(s.time_s[i], t0, t1)) continue;
        r.time_s.push_back(s.time_s[i]);
        r.accel.emplace_back(ax->values[i], ay->values[i], az->values[i]);
        if (gyro) r.gyro.emplace_back(gx->values[i], gy->values[i], gz->values[i]);
    }
    return r;
}

}  // namespace imuwb::calib
