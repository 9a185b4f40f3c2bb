#pragma once
// The physical signal of a stationary VN-100 and its noise, sampled into protocol::Sample.
#include <array>
#include <cstdint>
#include <memory>

#include "imuwb/protocol/sample.hpp"
#include "imuwb/sim/noise_model.hpp"

namespace imuwb::sim::detail {

// SplitMix64: derives independent seeds from one (the same on every platform).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) noexcept;

// The true (noise-free) body-frame signal of the model.
struct Truth {
    Eigen::Quaterniond q_nb;  // body to NED
    Eigen::Vector3d ypr_rad;
    Eigen::Vector3d specific_force;                        // body, m/s^2
    Eigen::Vector3d mag_T;                                 // body, as the sensor measures it (raw)
    Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  // body angular rate
};
// At rest (t = 0 of a tumble).
Truth truth_of(const NoiseModel& m);
// At t seconds: the tumble's attitude and body rate (sim/noise_model.hpp), else truth_of(m).
Truth truth_at(const NoiseModel& m, double t_s);

// Nine noise generators (gyro, accel, mag x y z) plus attitude, temperature and pressure jitter.
class SensorBank {
  public:
    SensorBank(const NoiseModel& model, double rate_hz, std::uint64_t seed);
    // The sample at simulated time t_ns, dt_s after the previous one of this bank.
    protocol::Sample sample(std::int64_t t_ns, double dt_s);

  private:
    NoiseModel model_;
    Truth truth_;
    bool moving_ = false;
    std::array<std::unique_ptr<NoiseGenerator>, 9> gen_;
    Rng jitter_;
};

}  // namespace imuwb::sim::detail
