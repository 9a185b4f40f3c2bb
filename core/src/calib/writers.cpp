// Kalibr, OpenVINS and VINS-Fusion YAML, and the plain JSON of every parameter.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "imuwb/calib/calib.hpp"
#include "imuwb/pipeline/json.hpp"

namespace imuwb::calib {
namespace {

// Round-trip exact decimal text of a double (%.17g is exact; %.9g reads better and is plenty
// for a noise density, so it is what the files carry).
std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string origin(const SensorValue& v) {
    return v.channel + ", " + v.method + (v.is_upper_bound ? " (NOT resolved)" : "");
}

void header(std::ostringstream& o, const NoiseModel& m, const char* what) {
    o << "# " << what << " from IMU Workbench (imuwb export), source: " << m.source << "\n"
      << "# Continuous-time noise densities (IEEE 952 N and K from the Allan deviation); each the\n"
      << "# largest of the three axes.\n"
      << "# inflation factor: " << num(m.inflation)
      << (m.inflation == 1.0 ? " (none: the values are as measured)\n"
                             : " (the values below are the measured ones times this factor)\n")
      << "# measured: gyro N " << num(m.gyro_noise_density.value) << " rad/s/sqrt(Hz) ["
      << origin(m.gyro_noise_density) << "], gyro K " << num(m.gyro_random_walk.value)
      << " rad/s^2/sqrt(Hz) [" << origin(m.gyro_random_walk) << "]\n"
      << "# measured: accel N " << num(m.accel_noise_density.value) << " m/s^2/sqrt(Hz) ["
      << origin(m.accel_noise_density) << "], accel K " << num(m.accel_random_walk.value)
      << " m/s^3/sqrt(Hz) [" << origin(m.accel_random_walk) << "]\n";
    for (const auto& n : m.notes)
        o << "# note: " << n << "\n";
}

}  // namespace

std::string kalibr_yaml(const NoiseModel& m) {
    std::ostringstream o;
    header(o, m, "Kalibr imu.yaml");
    const double f = m.inflation;
    o << "rostopic: " << m.rostopic << "\n"
      << "update_rate: " << num(m.update_rate_hz) << "  # Hz\n"
      << "accelerometer_noise_density: " << num(m.accel_noise_density.value * f)
      << "  # m/s^2/sqrt(Hz)\n"
      << "accelerometer_random_walk: " << num(m.accel_random_walk.value * f)
      << "  # m/s^3/sqrt(Hz)\n"
      << "gyroscope_noise_density: " << num(m.gyro_noise_density.value * f)
      << "  # rad/s/sqrt(Hz)\n"
      << "gyroscope_random_walk: " << num(m.gyro_random_walk.value * f) << "  # rad/s^2/sqrt(Hz)\n"
      << "inflation_factor: " << num(f) << "  # applied to the four values above\n";
    return o.str();
}

std::string openvins_yaml(const NoiseModel& m) {
    std::ostringstream o;
    o << "%YAML:1.0\n";
    header(o, m, "OpenVINS kalibr_imu_chain.yaml");
    const double f = m.inflation;
    o << "imu0:\n"
      << "  T_i_b:\n"
      << "    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n"
      << "    - [0.0, 0.0, 1.0, 0.0]\n    - [0.0, 0.0, 0.0, 1.0]\n"
      << "  accelerometer_noise_density: " << num(m.accel_noise_density.value * f) << "\n"
      << "  accelerometer_random_walk: " << num(m.accel_random_walk.value * f) << "\n"
      << "  gyroscope_noise_density: " << num(m.gyro_noise_density.value * f) << "\n"
      << "  gyroscope_random_walk: " << num(m.gyro_random_walk.value * f) << "\n"
      << "  rostopic: " << m.rostopic << "\n"
      << "  time_offset: 0.0\n"
      << "  update_rate: " << num(m.update_rate_hz) << "\n"
      << "  model: \"kalibr\"\n"
      << "  inflation_factor: " << num(f) << "\n";
    return o.str();
}

std::string vins_fusion_yaml(const NoiseModel& m) {
    std::ostringstream o;
    o << "%YAML:1.0\n";
    header(o, m, "VINS-Fusion IMU parameters");
    const double f = m.inflation;
    o << "imu: 1\n"
      << "imu_topic: \"" << m.rostopic << "\"\n"
      << "acc_n: " << num(m.accel_noise_density.value * f) << "  # m/s^2/sqrt(Hz)\n"
      << "gyr_n: " << num(m.gyro_noise_density.value * f) << "  # rad/s/sqrt(Hz)\n"
      << "acc_w: " << num(m.accel_random_walk.value * f) << "  # m/s^3/sqrt(Hz)\n"
      << "gyr_w: " << num(m.gyro_random_walk.value * f) << "  # rad/s^2/sqrt(Hz)\n"
      << "g_norm: " << num(m.gravity) << "  # m/s^2, measured |mean specific force|\n"
      << "imu_rate: " << num(m.update_rate_hz) << "  # Hz\n"
      << "inflation_factor: " << num(f) << "\n";
    return o.str();
}

nlohmann::json parameters_json(const pipeline::AnalysisReport& report, const NoiseModel& m) {
    using nlohmann::json;
    auto sensor = [&](const SensorValue& v) {
        return json{{"measured", pipeline::number(v.value)},
                    {"inflated", pipeline::number(v.value * m.inflation)},
                    {"unit", v.unit},
                    {"channel", v.channel},
                    {"method", v.method},
                    {"upper_bound", v.is_upper_bound}};
    };
    json j = {{"format", "imuwb-noise-parameters"},
              {"version", 1},
              {"source", m.source},
              {"rostopic", m.rostopic},
              {"update_rate_hz", pipeline::number(m.update_rate_hz)},
              {"inflation_factor", m.inflation},
              {"gravity_m_s2", pipeline::number(m.gravity)},
              {"combination",
               "largest of the three axes; per axis the fit when resolved, else "
               "the slope method"},
              {"estimator",
               {{"gyroscope_noise_density", sensor(m.gyro_noise_density)},
                {"gyroscope_random_walk", sensor(m.gyro_random_walk)},
                {"accelerometer_noise_density", sensor(m.accel_noise_density)},
                {"accelerometer_random_walk", sensor(m.accel_random_walk)}}},
              {"notes", m.notes}};
    json channels = json::array();
    for (const auto& c : report.channels) {
        if (!c.noise) continue;
        json cj = pipeline::to_json(*c.noise);
        cj["name"] = c.name;
        channels.push_back(std::move(cj));
    }
    j["channels"] = std::move(channels);
    return j;
}

}  // namespace imuwb::calib
