#pragma once
// Calibration outputs: the IMU noise model that visual-inertial estimators take, from an
// analysis (pipeline::analyze, the numbers of `imuwb analyze`), written for
//  - Kalibr (imu.yaml): accelerometer_noise_density (m/s^2/sqrt(Hz)) = accel N,
//    accelerometer_random_walk (m/s^3/sqrt(Hz)) = accel K, gyroscope_noise_density
//    (rad/s/sqrt(Hz)) = gyro N, gyroscope_random_walk (rad/s^2/sqrt(Hz)) = gyro K, rostopic,
//    update_rate (Hz). Continuous-time densities, as the IEEE 952 N and K are (allan-variance.md
//    section 8); bias instability is not a Kalibr parameter.
//  - OpenVINS (kalibr_imu_chain.yaml style, imu0 block) and VINS-Fusion (acc_n, gyr_n, acc_w,
//    gyr_w, g_norm): the same four numbers under their names.
//  - plain JSON: every parameter of every channel with its unit, method and uncertainty.
// One number per sensor: the largest of its three axes (conservative), each axis taking the fit
// when it resolved the term, else the slope method. A random walk that no axis resolves takes
// the largest upper bound, and the output says so. The inflation factor multiplies the four
// estimator numbers; it is written, labelled, beside the measured values, never applied silently.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"
#include "imuwb/noise/noise_params.hpp"
#include "imuwb/pipeline/analyze.hpp"

namespace imuwb::calib {

// The estimate of one term of one channel: the fit when resolved, else the slope method.
struct TermValue {
    bool resolved = false;
    double value = 0.0;        // SI; NaN when unresolved
    double uncertainty = 0.0;  // SI, 1-sigma; NaN when unresolved
    double upper_bound = 0.0;  // SI; NaN when none
    std::string method;        // "fit", "slope" or "" (unresolved)
    std::string unit;          // SI unit
    std::string reason;        // why unresolved
};
TermValue best_estimate(const noise::NoiseParams& p, noise::Term t);

// One sensor number (largest over the axes).
struct SensorValue {
    double value = 0.0;  // SI, measured (not inflated)
    std::string unit;
    std::string channel;  // the axis that gave it
    std::string method;   // "fit", "slope" or "upper bound"
    bool is_upper_bound = false;
};

struct NoiseModel {
    SensorValue gyro_noise_density;   // rad/s/sqrt(Hz)
    SensorValue gyro_random_walk;     // rad/s^2/sqrt(Hz)
    SensorValue accel_noise_density;  // m/s^2/sqrt(Hz)
    SensorValue accel_random_walk;    // m/s^3/sqrt(Hz)
    double inflation = 1.0;
    double update_rate_hz = 0.0;
    std::string rostopic;
    double gravity = 9.81;  // |mean specific force| of a stationary record, else 9.81
    std::string source;
    std::vector<std::string> notes;
};

struct ModelOptions {
    double inflation = 1.0;  // >= 1 usually; must be > 0
    std::string rostopic;    // empty: the session's topic when it came from a bag, else "/imu0"
};

struct ModelResult {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok (names the channel and term)
    NoiseModel model;
};

// `session_topic`: the bag topic the session was read from (empty when none).
ModelResult noise_model(const pipeline::AnalysisReport& report, const ModelOptions& options,
                        const std::string& session_topic = {});

std::string kalibr_yaml(const NoiseModel& m);
std::string openvins_yaml(const NoiseModel& m);
std::string vins_fusion_yaml(const NoiseModel& m);
// Every parameter: the four estimator numbers (measured and inflated), then per channel every
// term of both methods with unit, uncertainty and tau range, sigma_min and B.
nlohmann::json parameters_json(const pipeline::AnalysisReport& report, const NoiseModel& m);

}  // namespace imuwb::calib
