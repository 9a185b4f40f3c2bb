// The stationary signal and its noise (sensor_bank.hpp).
#include "sensor_bank.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imuwb::sim::detail {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Pose k of a multi-position run (yaw, pitch, roll): a spiral over the sphere.
Eigen::Vector3d pose_ypr(const NoiseModel& m, int k) {
    if (k <= 0) return {m.yaw_rad, m.pitch_rad, m.roll_rad};
    const double n = std::max(1, m.poses);
    const double f = (k - 0.5) / n;  // (0, 1)
    return {m.yaw_rad + 60.0 * kDeg * k,
            std::asin(std::clamp(1.0 - 2.0 * f, -1.0, 1.0)) * 75.0 / 90.0,
            m.roll_rad + 137.50776 * kDeg * k};
}

Eigen::Vector3d poses_ypr(const NoiseModel& m, double t_s) {
    if (t_s <= m.poses_first_s) return pose_ypr(m, 0);
    const double cycle = m.pose_move_s + m.pose_hold_s;
    const double u = (t_s - m.poses_first_s) / cycle;
    const int k = static_cast<int>(std::floor(u));  // moving from pose k to pose k + 1
    if (k >= m.poses) return pose_ypr(m, m.poses);  // the last pose, held
    const double in = (u - k) * cycle;              // seconds into this cycle
    if (in >= m.pose_move_s) return pose_ypr(m, k + 1);
    // A smooth turn (zero rate at both ends), Euler angles interpolated.
    const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * in / m.pose_move_s);
    return pose_ypr(m, k) + s * (pose_ypr(m, k + 1) - pose_ypr(m, k));
}

Eigen::Vector3d ypr_at(const NoiseModel& m, double t_s) {
    if (m.tumble_deg_s == 0.0 && m.poses > 0) return poses_ypr(m, t_s);
    const double w = m.tumble_deg_s * kDeg;  // rad/s of the yaw turn
    return {m.yaw_rad + w * t_s, m.pitch_rad + 75.0 * kDeg * std::sin(w * t_s / 2.7),
            m.roll_rad + w * t_s / 1.9};
}

Truth truth_for(const NoiseModel& m, const Eigen::Vector3d& ypr) {
    Truth t;
    t.ypr_rad = {std::remainder(ypr[0], 2.0 * std::numbers::pi), ypr[1], ypr[2]};
    t.q_nb = protocol::quat_from_ypr(t.ypr_rad);
    const Eigen::Matrix3d r_bn = t.q_nb.toRotationMatrix().transpose();  // NED -> body
    // At rest the accelerometer measures the reaction to gravity: -g along NED down.
    t.specific_force = r_bn * Eigen::Vector3d(0.0, 0.0, -m.gravity_m_s2);
    t.mag_T = m.mag_soft_iron * (r_bn * m.earth_field_ned_T) + m.mag_hard_iron_T;
    return t;
}

}  // namespace

Truth truth_of(const NoiseModel& m) {
    return truth_for(m, ypr_at(m, 0.0));
}

Truth truth_at(const NoiseModel& m, double t_s) {
    if (m.tumble_deg_s == 0.0 && m.poses == 0) return truth_of(m);
    Truth t = truth_for(m, ypr_at(m, t_s));
    // The body rate from the attitude a millisecond either side (central difference of the
    // quaternion: error O(h^2), far below any gyro noise).
    constexpr double h = 1e-3;
    const Eigen::Quaterniond a = protocol::quat_from_ypr(ypr_at(m, t_s - h / 2));
    const Eigen::Quaterniond b = protocol::quat_from_ypr(ypr_at(m, t_s + h / 2));
    Eigen::Quaterniond d = a.conjugate() * b;  // body rotation over h, in the body frame
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    const Eigen::Vector3d v = d.vec();
    const double n = v.norm();
    t.rate_rad_s =
        n > 0 ? Eigen::Vector3d(v * (2.0 * std::atan2(n, d.w()) / n / h)) : Eigen::Vector3d::Zero();
    return t;
}

SensorBank::SensorBank(const NoiseModel& model, double rate_hz, std::uint64_t seed)
    : model_(model),
      truth_(truth_of(model)),
      moving_(model.tumble_deg_s != 0.0 || model.poses > 0),
      jitter_(mix_seed(seed, 100)) {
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
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    if (moving_) truth_ = truth_at(model_, t_s);
    const double temp = true_temperature(model_, t_s);
    const double dtemp = temp - model_.temperature_C;  // what the bias tempco acts on
    // The sensors' own scale and misalignment (identity: exactly the truth).
    const Eigen::Vector3d gyro_true = model_.gyro_matrix * truth_.rate_rad_s;
    const Eigen::Vector3d accel_true = model_.accel_matrix * truth_.specific_force;
    for (int i = 0; i < 3; ++i) {
        const auto u = static_cast<std::size_t>(i);
        s.gyro[i] = gen_[u]->next_dt(dt_s, gyro_true[i] + model_.gyro[u].tempco * dtemp);
        s.accel[i] = gen_[3 + u]->next_dt(dt_s, accel_true[i] + model_.accel[u].tempco * dtemp);
        s.mag_T[i] = gen_[6 + u]->next_dt(dt_s, truth_.mag_T[i] + model_.mag[u].tempco * dtemp);
    }
    // The attitude filter's output jitters a little around the truth (0.005 deg pitch/roll,
    // 0.02 deg heading).
    s.ypr_rad = truth_.ypr_rad + Eigen::Vector3d(0.02 * kDeg * jitter_.normal(),
                                                 0.005 * kDeg * jitter_.normal(),
                                                 0.005 * kDeg * jitter_.normal());
    s.quat = quat_from_ypr(s.ypr_rad);
    s.temperature_C = temp + 0.02 * jitter_.normal();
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
