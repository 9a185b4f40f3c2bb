#pragma once
// Accelerometer and gyroscope calibration from static poses: the IMU-TK method (Tedaldi, Pretto,
// Menegatti, ICRA 2014; sensor-calibration.md section 3), in the VN-100's convention (registers
// 25 and 84): X' = C (X - B), C = T K.
//  - Static intervals (3.3): the record starts with a static period T_init; the norm of the
//    per-axis accel variance over it is s_init. A sample is static while the variance norm of
//    the window centred on it stays below k s_init; k = 2..10 are tried, each with the intervals
//    of at least `min_interval_samples` samples (the first that many samples of each, or its
//    mean), and the k of lowest cost is kept (imu_tk's rule).
//  - Accelerometer (3.1, 3.2): 9 unknowns (3 misalignments, 3 scales, 3 biases), residual
//    g - |T K (a - B)| per static sample, Levenberg-Marquardt (our own, dense, analytic Jacobian).
//  - Gyroscope (3.4): 9 unknowns (6 misalignments, 3 scales); the bias is the mean over the
//    initial static period. For each pair of consecutive poses, the calibrated gyro is integrated
//    (RK4 on the quaternion, the sample timestamps as steps) from the last sample of pose i to the
//    first of pose i+1, giving R; the residual is R^T u_i - u_{i+1} with u the unit mean
//    calibrated acceleration of each pose.
// Conventions, as imu_tk's CalibratedTriad_ (its parameter names):
//   general T = [[1, -yz, zy], [xz, 1, -zx], [-xy, yx, 1]] (the gyroscope);
//   body frame = accelerometer frame: T = [[1, -yz, zy], [0, 1, -zx], [0, 0, 1]], UPPER
//   triangular (Kalibr's is lower); K = diag(sx, sy, sz) multiplies the bias-free input, so for
//   raw counts it is in (m/s^2)/count or (rad/s)/count.
// The register commands assume the input was the VN-100's own SI output taken with registers 25
// and 84 at identity/zero (sensor-calibration.md 1.5 for composing with an active calibration).
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"

namespace imuwb::calib {

// WGS-84 normal gravity (m/s^2): Somigliana on the ellipsoid with the height term of
// sensor-calibration.md 3.6 (h above the ellipsoid, m). NaN for a latitude outside [-90, 90] or a
// non-finite argument.
double normal_gravity(double latitude_deg, double height_m);

// Standard gravity (m/s^2), used when neither the gravity nor the latitude is given.
inline constexpr double kStandardGravity = 9.80665;

// At least this many static poses: the accelerometer model has 9 unknowns and each pose fixes one
// magnitude (its samples are nearly one point), so 9 is the least that determines them. imu_tk
// demands 12 for redundancy; fewer than 12 gives a note, not an error.
inline constexpr std::size_t kMinPoses = 9;
inline constexpr std::size_t kImuTkMinPoses = 12;

struct SampleInterval {
    std::size_t first = 0;  // index of the first sample
    std::size_t last = 0;   // index of the last sample, inclusive (as imu_tk's DataInterval)
    std::size_t size() const { return last >= first ? last - first + 1 : 0; }
};

struct ImuStaticOptions {
    // Local gravity (m/s^2). 0: normal_gravity(latitude_deg, height_m) when the latitude is given,
    // else kStandardGravity (with a note).
    double gravity = 0.0;
    double latitude_deg = std::numeric_limits<double>::quiet_NaN();
    double height_m = 0.0;
    double init_static_s = 30.0;             // T_init: the record starts static this long
    int window = 101;                        // samples; made odd and at least 11 (imu_tk)
    int k_min = 2, k_max = 10;               // threshold multipliers tried
    std::size_t min_interval_samples = 100;  // shorter intervals are not poses
    bool use_means = false;                  // fit each pose's mean, not its first samples
    bool sample_variance = true;             // variances normalised by n-1 (imu_tk); false: by n
    std::size_t min_poses = kMinPoses;       // raised to kMinPoses when lower
    // The initial guess (T = I). For SI data (the VN-100): scale 1, bias 0. For raw counts, e.g.
    // imu_tk's demo: accel bias 32768 (scale 1), gyro scale 1/6258.
    Eigen::Vector3d accel_scale = Eigen::Vector3d::Ones();
    Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_scale = Eigen::Vector3d::Ones();
    bool fit_gyro = true;      // false (or an empty gyro span): the accelerometer only
    int max_iterations = 100;  // per Levenberg-Marquardt solve (good data: 4 to 8)
};

// What the detector sees, once for every k: the usable rows, the initial static period and the
// windowed variance norm of each row.
struct StaticDetector {
    Status status = Status::Ok;
    std::string message;
    std::vector<std::size_t> rows;    // input indices of the rows used (every value finite)
    std::size_t init_last = 0;        // position in `rows` of the initial period's last sample
    int window = 0;                   // as used: odd, >= 11
    double init_variance_norm = 0.0;  // s_init
    std::vector<double> window_norm;  // per row; NaN where the window does not fit
    std::vector<std::string> notes;

    // imu_tk's staticIntervalsDetector at threshold k * s_init, keeping the intervals of at least
    // `min_samples` samples; positions in `rows`.
    std::vector<SampleInterval> intervals(double k, std::size_t min_samples) const;
};

// Rows with a non-finite time, accel or gyro value are skipped (gyro may be empty). Status::Error
// when the spans differ in length, times go backwards, the record is shorter than T_init plus a
// window, or the initial period has no noise at all (no threshold can be set).
StaticDetector prepare_static_detector(std::span<const double> times,
                                       std::span<const Eigen::Vector3d> accel,
                                       std::span<const Eigen::Vector3d> gyro,
                                       const ImuStaticOptions& options);

struct StaticIntervals {
    Status status = Status::Ok;
    std::string message;
    double threshold = 0.0;                 // k * s_init
    std::vector<SampleInterval> intervals;  // input indices (skipped rows may lie inside)
};
// The static intervals of at least options.min_interval_samples samples for one multiplier k.
StaticIntervals detect_static_intervals(std::span<const double> times,
                                        std::span<const Eigen::Vector3d> accel, double k,
                                        const ImuStaticOptions& options);

// X' = C (X - B), C = T K.
struct TriadCalibration {
    Eigen::Matrix3d T = Eigen::Matrix3d::Identity();  // misalignment
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // scale (diagonal)
    Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // T K
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();   // in the input's units

    Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return C * (x - bias); }
    Eigen::Vector3d scale() const { return K.diagonal(); }
};

struct PoseResidual {
    SampleInterval interval;  // input indices
    double t_first = 0.0, t_last = 0.0;
    Eigen::Vector3d mean_calibrated = Eigen::Vector3d::Zero();  // over the whole interval
    double mean_residual = 0.0;  // g - |a'| over the fitted samples, m/s^2
    double rms_residual = 0.0;
};

struct GyroPairResidual {
    std::size_t pose = 0;           // from pose `pose` to pose + 1
    double rotation_deg = 0.0;      // angle of R (calibrated)
    double error_before_deg = 0.0;  // angle between R^T u_i and u_{i+1}, the initial guess
    double error_after_deg = 0.0;   // the same, calibrated
};

struct ThresholdTrial {
    int k = 0;
    std::size_t poses = 0;  // intervals of at least min_interval_samples
    double cost = std::numeric_limits<double>::quiet_NaN();  // NaN: not fitted (too few poses)
    int iterations = 0;
};

struct ImuCalibration {
    Status status = Status::Ok;
    std::string message;           // why, when status != Ok
    std::size_t samples = 0;       // rows used
    std::size_t skipped_rows = 0;  // rows with a non-finite value
    double gravity = 0.0;          // m/s^2, the magnitude fitted to
    std::string gravity_source;    // "given", "WGS-84 normal gravity at ..." or "standard"
    int window = 0;
    double init_variance_norm = 0.0;        // s_init, input units^2
    int k = 0;                              // the chosen threshold multiplier
    double threshold = 0.0;                 // k * s_init
    std::vector<SampleInterval> intervals;  // the poses, input indices
    std::vector<ThresholdTrial> trials;     // every k tried
    TriadCalibration accel, gyro;
    bool gyro_fitted = false;
    double accel_cost = 0.0;  // 0.5 sum r^2, (m/s^2)^2
    double gyro_cost = 0.0;   // 0.5 sum |R^T u_i - u_{i+1}|^2 (unit vectors)
    int accel_iterations = 0, gyro_iterations = 0;
    std::size_t accel_residuals = 0;  // static samples (or means) fitted
    // |a| - g over the fitted samples: RMS with the initial guess and calibrated (m/s^2), and the
    // spread std(|a|) / mean(|a|), unit-free.
    double accel_rms_before = 0.0, accel_rms_after = 0.0;
    double magnitude_rel_std_before = 0.0, magnitude_rel_std_after = 0.0;
    double gyro_rms_before_deg = 0.0, gyro_rms_after_deg = 0.0;  // over the pose pairs
    // 1-sigma standard errors of the fitted parameters (from the residual scatter; optimistic when
    // pose-level errors dominate), in imu_tk's order: accel yz, zy, zx, sx, sy, sz, bx, by, bz;
    // gyro yz, zy, zx, xz, xy, yx, sx, sy, sz. Empty without redundancy (as many residuals as
    // unknowns). A fit is refused (accel) or left out (gyro) when one exceeds 5 % (scales,
    // relative), 0.05 rad (misalignments) or 0.05 g (accel biases).
    std::vector<double> accel_sigma, gyro_sigma;
    std::vector<PoseResidual> poses;
    std::vector<GyroPairResidual> gyro_pairs;
    std::vector<std::string> notes;
};

// `times` in seconds; `accel` in m/s^2 or raw counts; `gyro` in rad/s or raw counts, or empty for
// the accelerometer only. Never throws for bad data: Status::Error with what was expected, or
// Status::Cancelled from `progress`.
ImuCalibration calibrate_imu_static(std::span<const double> times,
                                    std::span<const Eigen::Vector3d> accel,
                                    std::span<const Eigen::Vector3d> gyro,
                                    const ImuStaticOptions& options,
                                    const ProgressFn& progress = {});

// "$VNWRG,25,C00,C01,...,C22,B0,B1,B2*XX" (accel, B in m/s^2) and "$VNWRG,84,..." (gyro, B in
// rad/s); empty when the status is not Ok (or the gyro was not fitted, for 84).
std::string register25_command(const ImuCalibration& c);
std::string register84_command(const ImuCalibration& c);
// imu_tk's CalibratedTriad_::save layout: misalignment 3x3, blank line, scale 3x3, blank line,
// bias 3x1 (and a blank line), whitespace-separated.
std::string imu_tk_calib_text(const TriadCalibration& t, int precision = 10);
nlohmann::json to_json(const ImuCalibration& c);
// Several lines for people (CLI, report).
std::string describe(const ImuCalibration& c);

}  // namespace imuwb::calib
