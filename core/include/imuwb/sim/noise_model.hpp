#pragma once
// The physical signal and noise model of the simulated VN-100: a stationary unit with a chosen
// tilt, gravity and the Earth field rotated into the body frame, and per axis the IEEE 952 noise
// terms. Plain C++20 + Eigen, deterministic across platforms for a given seed.
//
// Units (SI, per axis):
//                  gyro                accel                 mag
//   white  (N)     rad/s/sqrt(Hz)      m/s^2/sqrt(Hz)        T/sqrt(Hz)
//   bias_inst (B)  rad/s               m/s^2                 T
//   rate_rw   (K)  rad/s^2/sqrt(Hz)    m/s^3/sqrt(Hz)        T/s/sqrt(Hz)
//   quant     (Q)  rad                 m/s                   T*s
//   bias           rad/s               m/s^2                 T      (a constant offset)
// Allan deviation of one axis: sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (0.664 B)^2 + K^2 tau/3.
//
// Realisation (NoiseGenerator):
//   white      Gaussian, per-sample standard deviation N * sqrt(rate);
//   bias inst. a sum of first-order Gauss-Markov processes with correlation times spread
//              geometrically (ratio sqrt(10)) from max(4/rate, 0.1 s) to 1e5 s, each with variance
//              B^2 ln(sqrt(10)) / pi: their spectra add up to the two-sided flicker spectrum
//              B^2 / (2 pi f), so the Allan deviation has a flat floor of 0.664 B (within a few
//              percent) between about 3x the shortest and 1/3 of the longest correlation time;
//   rate rw    a random walk of the rate, increments K * sqrt(1/rate);
//   quant.     the integrated output is rounded to a step of sqrt(12) Q and differenced (Allan
//              sigma = sqrt(3) Q / tau, the IEEE 952 quantization term). Q = 0 disables it.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace imuwb::noise {
struct Datasheet;
}

namespace imuwb::sim {

struct AxisNoise {
    double white = 0.0;             // N
    double bias_instability = 0.0;  // B (IEEE 952: Allan floor = 0.664 B)
    double rate_random_walk = 0.0;  // K
    double quantization = 0.0;      // Q
    double bias = 0.0;              // constant offset
    double tempco = 0.0;  // bias change per degC of the true temperature from temperature_C
};

struct NoiseModel {
    std::array<AxisNoise, 3> gyro{}, accel{}, mag{};
    // Attitude of the body relative to local NED (3-2-1), rad. Gravity and the Earth field are
    // rotated into the body frame with it.
    double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
    // The Earth field in NED, tesla (default: a mid-latitude European field, about 48 uT).
    Eigen::Vector3d earth_field_ned_T{2.0e-5, 1.0e-6, 4.4e-5};
    double gravity_m_s2 = 9.80665;
    double temperature_C = 25.0;
    double temperature_drift_C_per_h = 0.0;  // linear drift of the temperature reading
    // A warm-up: the temperature rises by `temperature_warmup_C` as 1 - exp(-t / tau) (a unit
    // switched on, or brought in from the cold). Each axis' bias follows it through `tempco`.
    double temperature_warmup_C = 0.0;
    double temperature_warmup_tau_s = 600.0;
    // Motion: 0 = stationary at roll/pitch/yaw. Otherwise the unit tumbles so that its field and
    // gravity directions sweep the sphere (a magnetometer or multi-position calibration run):
    // yaw turns at `tumble_deg_s`, roll turns at 1/1.9 of it and pitch swings +-75 deg with
    // 2.7 times the yaw period (incommensurate rates). The gyro measures the body rate.
    double tumble_deg_s = 0.0;
    // Or a multi-position calibration run (the imu_tk method): still for `poses_first_s`, then
    // `poses` orientations spread over the sphere (a spiral: pitch from +75 to -75 deg, roll by
    // the golden angle, yaw by 60 deg), each held `pose_hold_s` after a smooth turn of
    // `pose_move_s`. 0: no poses. The tumble wins when both are set.
    int poses = 0;
    double poses_first_s = 30.0, pose_hold_s = 3.0, pose_move_s = 2.0;
    // The accelerometer's and gyro's own scale and misalignment: raw = M true + bias (bias per
    // axis above). Registers 25 and 84 (C (raw - B)) undo them with C = M^-1, B = bias.
    Eigen::Matrix3d accel_matrix = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity();
    // The magnetometer's hard and soft iron (sensor-calibration.md 2.1): raw = S m + h, with m
    // the true body-frame field. Register 23 (M' = C (raw - B)) undoes it with C = S^-1, B = h.
    Eigen::Matrix3d mag_soft_iron = Eigen::Matrix3d::Identity();
    Eigen::Vector3d mag_hard_iron_T = Eigen::Vector3d::Zero();
};

// The true temperature (degC, without the reading's jitter) at t seconds.
double true_temperature(const NoiseModel& m, double t_s) noexcept;

// The model for a datasheet profile ("vn100", "VN-100", ...) found by noise::load_datasheets in
// noise::default_datasheet_dirs(): N and B (the Allan-minimum figure / 0.664 when the datasheet
// states the minimum) from its noise_density / bias_instability entries, K where given, and the
// simulator's VN-100 defaults for what the datasheet does not state (gyro K, mag B/K, Q = 0).
// Throws std::invalid_argument naming the profile and the folders searched when it is unknown.
NoiseModel noise_model_for_profile(std::string_view name);
NoiseModel noise_model_from_datasheet(const noise::Datasheet& sheet);
// The built-in VN-100 figures (the vn100.json values), used when no datasheet file is found.
NoiseModel default_vn100_model();

// JSON (for session metadata): {"gyro":[{"N":..,"B":..,"K":..,"Q":..,"bias":..} x3], "accel":..,
// "mag":.., "roll_rad":.., ..., "units": {...}}. from_json accepts the same and throws
// std::invalid_argument with the JSON path of a bad entry.
nlohmann::json to_json(const NoiseModel& m);
NoiseModel noise_model_from_json(const nlohmann::json& j);

// Applies command-line overrides "gyro.N=6e-5,accel.B=4e-4,mag.K=0,gyro_z.bias=1e-3,roll_deg=5,
// pitch_deg=-2,yaw_deg=30,temp=25,temp_drift=0.5,warmup=15,warmup_tau=900,gyro.tc=2e-5,
// tumble=20,hard_x_uT=12,soft_xy=0.05,poses=16,accel_m_xx=1.01,gyro_m_xy=0.003" (sensor "gyro"
// sets all three axes, "gyro_x" one; tc is the bias tempco per degC; hard_{x,y,z}_uT the hard
// iron in uT; soft_{ij} an element of S, with soft_xy also setting soft_yx, a symmetric soft
// iron; accel_m_{ij} / gyro_m_{ij} an element of M; poses, poses_first, pose_hold, pose_move the
// multi-position run). Throws std::invalid_argument naming the bad token.
void apply_overrides(NoiseModel& m, std::string_view spec);

// Deterministic random numbers: std::mt19937_64 (fully specified by the standard) + own
// uniform and Box-Muller normal (std::normal_distribution is implementation-defined).
class Rng {
  public:
    explicit Rng(std::uint64_t seed);
    double uniform();  // [0, 1), 53 bits
    double normal();   // N(0, 1)
    std::uint64_t next_u64();

  private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

// One axis of noise at a fixed sample rate. next() returns the next output sample: bias + white +
// bias instability + rate random walk, quantized when Q > 0, plus `signal` (the true value).
class NoiseGenerator {
  public:
    NoiseGenerator(const AxisNoise& noise, double sample_rate_hz, std::uint64_t seed);
    double next(double signal = 0.0);
    // The same with a step of `dt` seconds since the previous sample (white noise is then the
    // average over dt: standard deviation N / sqrt(dt); the processes propagate exactly).
    double next_dt(double dt, double signal = 0.0);
    double sample_rate_hz() const noexcept { return rate_; }
    // The correlation times of the bias-instability processes (s), for tests and documentation.
    const std::vector<double>& correlation_times() const noexcept { return taus_; }

  private:
    void set_step(double dt);
    AxisNoise n_;
    double rate_;
    Rng rng_;
    std::vector<double> taus_, a_, drive_, gm_;
    double var_ = 0.0;   // variance of each bias-instability process
    double step_ = 0.0;  // the dt a_ and drive_ are for
    double rrw_ = 0.0;
    double integral_ = 0.0;        // integrated value (for quantization)
    double quant_integral_ = 0.0;  // its last rounded value
};

}  // namespace imuwb::sim
