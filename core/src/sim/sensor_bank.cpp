// The stationary signal and its noise (sensor_bank.hpp).
#include "sensor_bank.hpp"

#include <numbers>

namespace imuwb::sim::detail {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

Truth truth_of(const NoiseModel& m) {
    Truth t;
    t.ypr_rad = {m.yaw_rad, m.pitch_rad, m.roll_rad};
    t.q_nb = protocol::quat_from_ypr(t.ypr_rad);
    const Eigen::Matrix3d r_bn = t.q_nb.toRotationMatrix().transpose();  // NED -> body
    // At rest the accelerometer measures the reaction to gravity: -g along NED down.
    t.specific_force = r_bn * Eigen::Vector3d(0.0, 0.0, -m.gravity_m_s2);
    t.mag_T = r_bn * m.earth_field_ned_T;
    return t;
}

SensorBank::SensorBank(const NoiseModel& model, double rate_hz, std::uint64_t seed)
    : model_(model), truth_(truth_of(model)), jitter_(mix_seed(seed, 100)) {
    for (std::size_t i = 0; i < 3; ++i) {
        gen_[i] = std::make_unique<NoiseGenerator>(model.gyro[i], rate_hz, mix_seed(seed, i));
        gen_[3 + i] =
            std::make_unique<NoiseGenerator>(model.accel[i], rate_hz, mix_seed(seed, 3 + i));
        gen_[6 + i] =
            std::make_unique<NoiseGenerator>(model.mag[i], rate_hz, mix_seed(seed, 6 + i));
    }
}

protocol::Sample SensorBank::sample(std::int64_t t_ns, double dt_s) {
    using namespace protocol;
    Sample s;
    for (int i = 0; i < 3; ++i) {
        const auto u = static_cast<std::size_t>(i);
        s.gyro[i] = gen_[u]->next_dt(dt_s, 0.0);
        s.accel[i] = gen_[3 + u]->next_dt(dt_s, truth_.specific_force[i]);
        s.mag_T[i] = gen_[6 + u]->next_dt(dt_s, truth_.mag_T[i]);
    }
    // The attitude filter's output jitters a little around the truth (0.005 deg pitch/roll,
    // 0.02 deg heading).
    constexpr double kDeg = std::numbers::pi / 180.0;
    s.ypr_rad = truth_.ypr_rad + Eigen::Vector3d(0.02 * kDeg * jitter_.normal(),
                                                 0.005 * kDeg * jitter_.normal(),
                                                 0.005 * kDeg * jitter_.normal());
    s.quat = quat_from_ypr(s.ypr_rad);
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    s.temperature_C = model_.temperature_C + model_.temperature_drift_C_per_h * t_s / 3600.0 +
                      0.02 * jitter_.normal();
    s.pressure_Pa = 101325.0 + 3.0 * jitter_.normal();
    s.lin_accel = s.accel - truth_.specific_force;
    s.dt = dt_s;
    s.delta_theta = s.gyro * dt_s;
    s.delta_vel = s.accel * dt_s;
    s.time_startup_ns = static_cast<std::uint64_t>(t_ns);
    s.fields = field::Ypr | field::Quaternion | field::Mag | field::Accel | field::Gyro |
               field::LinearAccelBody | field::Temperature | field::Pressure | field::DeltaTheta |
               field::DeltaVelocity | field::TimeStartup;
    return s;
}

}  // namespace imuwb::sim::detail
