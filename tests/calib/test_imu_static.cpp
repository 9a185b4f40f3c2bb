// Accelerometer and gyroscope calibration by static poses (calib/imu_static.hpp, the IMU-TK
// method): WGS-84 normal gravity against the check table of sensor-calibration.md 3.6, seeded
// synthetic records of known T, K and B (rotations integrated exactly, so the gyro readings agree
// with the poses), bad input, and imu_tk's own demo data (Kyle-ak/imu_tk bin/test_data, in
// tests/data/imu_tk) against the computed expectations of sensor-calibration.md 6.2.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>
#include <Eigen/Geometry>

#include "imuwb/calib/imu_static.hpp"
#include "imuwb/protocol/checksum.hpp"
#include "test_data.hpp"

using imuwb::Status;
using imuwb::calib::calibrate_imu_static;
using imuwb::calib::ImuCalibration;
using imuwb::calib::ImuStaticOptions;

namespace {

constexpr double kRate = 100.0;  // Hz
constexpr double kDt = 1.0 / kRate;
constexpr double kG = 9.80665;        // m/s^2, the synthetic gravity
constexpr double kAccelNoise = 0.01;  // m/s^2 per sample (white), about a VN-100's at 100 Hz
constexpr double kGyroNoise = 1e-3;   // rad/s per sample (white)
constexpr double kInitS = 10.0;       // the synthetic records' initial static period
constexpr double kPoseS = 3.0;        // each later pose held this long
constexpr double kMoveS = 2.0;        // each rotation between poses
constexpr std::size_t kFitted = 100;  // samples fitted per pose (the default)
// Tolerances from the noise: a parameter's standard error is about the noise over the root of
// the number of fitted samples per direction (N / 3), divided by g for the dimensionless ones,
// times a factor for random (unbalanced) pose directions; we allow kSigmas of it.
constexpr double kGeometry = 4.0;
constexpr double kSigmas = 5.0;

struct Truth {
    Eigen::Matrix3d accel_T, accel_K, gyro_T, gyro_K;
    Eigen::Vector3d accel_B, gyro_B;
};

Truth known_truth() {
    Truth t;
    // imu_tk's forms: accel T = [[1, -yz, zy], [0, 1, -zx], [0, 0, 1]], gyro general.
    const double a_yz = 0.012, a_zy = -0.018, a_zx = 0.009;
    t.accel_T << 1, -a_yz, a_zy, 0, 1, -a_zx, 0, 0, 1;
    t.accel_K = Eigen::Vector3d(1.021, 0.984, 1.012).asDiagonal();
    t.accel_B = Eigen::Vector3d(0.21, -0.15, 0.32);  // m/s^2
    const double yz = 0.008, zy = -0.011, zx = 0.015, xz = -0.006, xy = 0.013, yx = 0.004;
    t.gyro_T << 1, -yz, zy, xz, 1, -zx, -xy, yx, 1;
    t.gyro_K = Eigen::Vector3d(1.012, 0.991, 1.017).asDiagonal();
    t.gyro_B = Eigen::Vector3d(0.011, -0.023, 0.006);  // rad/s
    return t;
}

struct Record {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> accel, gyro;
    std::vector<std::pair<double, double>> still;  // the true static periods (s)
};

Eigen::Matrix3d expmap(const Eigen::Vector3d& axis, double angle) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Smooth 0 -> 1 with zero rate at both ends: s - sin(2 pi s) / (2 pi); and its derivative.
double profile(double s) {
    return s - std::sin(2 * M_PI * s) / (2 * M_PI);
}
double profile_rate(double s) {
    return 1.0 - std::cos(2 * M_PI * s);
}

// Random axes; about body x only; about body x or y only; to listed gravity directions (body
// frame) with a random turn about gravity.
enum class Motion { Random, AboutXOnly, AboutXAndYOnly, Listed };

// The initial static period, then `poses` further poses at random orientations. Between poses:
// R(t) = R_i Exp(a phi(t)) Exp(b psi(t)), whose body rate is Exp(b psi)^T a phi' + b psi'
// exactly (so the gyro readings agree with the poses without numerical integration); the
// specific force is R^T (0, 0, g). Raw = (T K)^-1 x + B + white noise.
Record make_record(const Truth& tr, std::size_t poses, std::uint64_t seed,
                   Motion motion = Motion::Random,
                   const std::vector<Eigen::Vector3d>& targets = {}) {
    if (motion == Motion::Listed) poses = targets.size();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const Eigen::Matrix3d accel_inv = (tr.accel_T * tr.accel_K).inverse();
    const Eigen::Matrix3d gyro_inv = (tr.gyro_T * tr.gyro_K).inverse();
    Record rec;
    Eigen::Matrix3d R = expmap(Eigen::Vector3d(0.3, -0.2, 1.0), 0.4);
    double t = 0.0;
    const auto emit = [&](const Eigen::Matrix3d& Rb, const Eigen::Vector3d& w) {
        const Eigen::Vector3d f = Rb.transpose() * Eigen::Vector3d(0, 0, kG);
        rec.t.push_back(t);
        rec.accel.push_back(accel_inv * f + tr.accel_B +
                            kAccelNoise * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
        rec.gyro.push_back(gyro_inv * w + tr.gyro_B +
                           kGyroNoise * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
        t += kDt;
    };
    const auto hold = [&](double seconds) {
        const double t0 = t;
        const auto n = static_cast<int>(std::lround(seconds * kRate));
        for (int i = 0; i < n; ++i)
            emit(R, Eigen::Vector3d::Zero());
        rec.still.emplace_back(t0, t - kDt);
    };
    hold(kInitS);
    for (std::size_t p = 0; p < poses; ++p) {
        Eigen::Vector3d a, b;
        double phi = 0, psi = 0;
        for (;;) {  // a rotation that turns gravity by at least 30 degrees
            if (motion == Motion::Listed) {
                // Exp(a phi)^T u = target, then a turn about the target (gravity stays).
                const Eigen::Vector3d u = R.transpose() * Eigen::Vector3d::UnitZ();
                const Eigen::Vector3d target = targets[p].normalized();
                const Eigen::Vector3d axis = u.cross(target);
                phi = std::atan2(axis.norm(), u.dot(target));
                a = -(axis.norm() > 1e-9 ? axis : u.unitOrthogonal()).normalized();
                b = target;
                psi = -1.0 + 2.0 * uni(rng);
            } else if (motion == Motion::AboutXAndYOnly) {
                // One body axis per rotation (x or y): the body rate has no z component.
                a = uni(rng) < 0.5 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
                b = a;
                phi = (uni(rng) < 0.5 ? -1 : 1) * (0.9 + 1.4 * uni(rng));
                psi = 0.0;
            } else if (motion == Motion::AboutXOnly) {
                a = Eigen::Vector3d::UnitX();
                b = Eigen::Vector3d::UnitX();
                phi = (uni(rng) < 0.5 ? -1 : 1) * (0.9 + 0.9 * uni(rng));
                psi = 0.0;
            } else {
                a = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
                b = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
                phi = 0.9 + 1.4 * uni(rng);
                psi = -1.0 + 2.0 * uni(rng);
            }
            const Eigen::Matrix3d Rn = R * expmap(a, phi) * expmap(b, psi);
            const Eigen::Vector3d u0 = R.transpose() * Eigen::Vector3d::UnitZ();
            const Eigen::Vector3d u1 = Rn.transpose() * Eigen::Vector3d::UnitZ();
            if (std::acos(std::clamp(u0.dot(u1), -1.0, 1.0)) > 30.0 * M_PI / 180.0) break;
        }
        const Eigen::Matrix3d R0 = R;
        const auto n = static_cast<int>(std::lround(kMoveS * kRate));
        for (int i = 0; i < n; ++i) {
            const double s = static_cast<double>(i) / n;
            const Eigen::Matrix3d B = expmap(b, psi * profile(s));
            const Eigen::Matrix3d Rt = R0 * expmap(a, phi * profile(s)) * B;
            const Eigen::Vector3d w = B.transpose() * a * (phi * profile_rate(s) / kMoveS) +
                                      b * (psi * profile_rate(s) / kMoveS);
            emit(Rt, w);
        }
        R = R0 * expmap(a, phi) * expmap(b, psi);
        hold(kPoseS);
    }
    return rec;
}

ImuStaticOptions synthetic_options() {
    ImuStaticOptions o;
    o.gravity = kG;
    o.init_static_s = kInitS;
    return o;
}

// T, K from the fit against the truth, entry by entry.
void expect_near_matrix(const Eigen::Matrix3d& got, const Eigen::Matrix3d& want, double tol,
                        const char* what) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(got(i, j), want(i, j), tol) << what << "(" << i << "," << j << ")";
}

bool mentions(const ImuCalibration& c, const std::string& s) {
    if (c.message.find(s) != std::string::npos) return true;
    for (const auto& n : c.notes)
        if (n.find(s) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(NormalGravity, MatchesTheCheckTableOfTheReferenceSheet) {
    // sensor-calibration.md 3.6, printed to 6 decimals.
    constexpr double kPrinted = 5e-7 + 1e-9;
    EXPECT_NEAR(imuwb::calib::normal_gravity(0.0, 0.0), 9.780325, kPrinted);
    EXPECT_NEAR(imuwb::calib::normal_gravity(45.0, 0.0), 9.806198, kPrinted);
    EXPECT_NEAR(imuwb::calib::normal_gravity(90.0, 0.0), 9.832185, kPrinted);
    EXPECT_NEAR(imuwb::calib::normal_gravity(42.3601, 0.0), 9.803812, kPrinted);
    EXPECT_NEAR(imuwb::calib::normal_gravity(42.3601, 10.0), 9.803781, kPrinted);
    // The constants themselves: the equator and the pole (9.7803253359, 9.8321849378).
    EXPECT_NEAR(imuwb::calib::normal_gravity(0.0, 0.0), 9.7803253359, 1e-10);
    EXPECT_NEAR(imuwb::calib::normal_gravity(-90.0, 0.0), 9.8321849378, 1e-9);
    // About -3.09e-6 m/s^2 per metre.
    const double per_m =
        (imuwb::calib::normal_gravity(45.0, 1000.0) - imuwb::calib::normal_gravity(45.0, 0.0)) /
        1000.0;
    EXPECT_NEAR(per_m, -3.086e-6, 0.01e-6);
    EXPECT_TRUE(std::isnan(imuwb::calib::normal_gravity(90.5, 0.0)));
    EXPECT_TRUE(std::isnan(imuwb::calib::normal_gravity(NAN, 0.0)));
}

TEST(ImuStatic, DetectsTheStaticPosesOfASyntheticRecord) {
    const Record rec = make_record(known_truth(), 20, 11);
    for (const double k : {2.0, 5.0, 10.0}) {
        const auto d =
            imuwb::calib::detect_static_intervals(rec.t, rec.accel, k, synthetic_options());
        ASSERT_EQ(d.status, Status::Ok) << d.message;
        ASSERT_EQ(d.intervals.size(), rec.still.size()) << "k = " << k;
        for (std::size_t i = 0; i < d.intervals.size(); ++i) {
            // Every detected sample lies in the true static period (a half window inside it).
            EXPECT_GE(rec.t[d.intervals[i].first], rec.still[i].first - 1e-9) << i;
            EXPECT_LE(rec.t[d.intervals[i].last], rec.still[i].second + 1e-9) << i;
            EXPECT_GE(d.intervals[i].size(), kFitted) << i;
        }
    }
}

TEST(ImuStatic, RecoversAKnownAccelerometerAndGyroscopeCalibration) {
    const Truth tr = known_truth();
    constexpr std::size_t kPoses = 24;  // plus the initial period
    const Record rec = make_record(tr, kPoses, 2024);
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    EXPECT_EQ(c.intervals.size(), kPoses + 1);
    EXPECT_EQ(c.accel_residuals, (kPoses + 1) * kFitted);
    EXPECT_GE(c.k, 2);
    EXPECT_LE(c.k, 10);

    const double n_per_axis = static_cast<double>(c.accel_residuals) / 3.0;
    const double accel_rel_tol = kSigmas * kGeometry * kAccelNoise / (kG * std::sqrt(n_per_axis));
    const double accel_bias_tol = kSigmas * kGeometry * kAccelNoise / std::sqrt(n_per_axis);
    expect_near_matrix(c.accel.T, tr.accel_T, accel_rel_tol, "accel T");
    expect_near_matrix(c.accel.K, tr.accel_K, accel_rel_tol, "accel K");
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(c.accel.bias(i), tr.accel_B(i), accel_bias_tol) << i;
    EXPECT_EQ(c.accel.T(1, 0), 0.0);
    EXPECT_EQ(c.accel.T(2, 0), 0.0);
    EXPECT_EQ(c.accel.T(2, 1), 0.0);
    // The cost is the noise: 0.5 N sigma^2 (the magnitude carries one of three noise components).
    const double noise_cost =
        0.5 * static_cast<double>(c.accel_residuals) * kAccelNoise * kAccelNoise;
    EXPECT_NEAR(c.accel_cost, noise_cost, 0.2 * noise_cost);
    EXPECT_LT(c.accel_rms_after, 1.5 * kAccelNoise);
    EXPECT_GT(c.accel_rms_before, 10 * c.accel_rms_after);

    // Gyro: per rotation, the angle error from the integrated noise over the segment (about
    // kMoveS plus a window), the pose directions and the bias; over rotations of about 1.5 rad.
    ASSERT_TRUE(c.gyro_fitted);
    ASSERT_EQ(c.gyro_pairs.size(), kPoses);
    const double seg_s = kMoveS + 1.0;
    const double per_rotation = std::sqrt(kGyroNoise * kGyroNoise * kDt * seg_s +
                                          std::pow(kAccelNoise / (kG * std::sqrt(kFitted)), 2));
    const double gyro_tol =
        kSigmas * kGeometry * per_rotation / (1.5 * std::sqrt(static_cast<double>(kPoses) / 3.0));
    expect_near_matrix(c.gyro.T, tr.gyro_T, gyro_tol, "gyro T");
    expect_near_matrix(c.gyro.K, tr.gyro_K, gyro_tol, "gyro K");
    const double init_n = kInitS * kRate;
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(c.gyro.bias(i), tr.gyro_B(i), kSigmas * kGyroNoise / std::sqrt(init_n)) << i;
    EXPECT_LT(c.gyro_rms_after_deg, 0.05);
    EXPECT_GT(c.gyro_rms_before_deg, 10 * c.gyro_rms_after_deg);
    for (const auto& p : c.gyro_pairs)
        EXPECT_GT(p.rotation_deg, 30.0) << p.pose;
    // The VN-100 form: C = T K.
    EXPECT_LT((c.accel.C - c.accel.T * c.accel.K).norm(), 1e-15);
    EXPECT_LT((c.gyro.C - c.gyro.T * c.gyro.K).norm(), 1e-15);
}

TEST(ImuStatic, MeansAndNonFiniteRowsStillRecoverTheCalibration) {
    const Truth tr = known_truth();
    Record rec = make_record(tr, 20, 77);
    // NaN rows: in the initial period, in a motion, a NaN time and a NaN gyro row.
    const std::size_t init_rows = static_cast<std::size_t>(kInitS * kRate);
    rec.accel[40] = Eigen::Vector3d(NAN, 0, 0);
    rec.accel[init_rows + 50].y() = INFINITY;
    rec.t[init_rows + 400] = NAN;
    rec.gyro[init_rows + 120].z() = NAN;
    ImuStaticOptions o = synthetic_options();
    o.use_means = true;
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, o);
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    EXPECT_EQ(c.skipped_rows, 4u);
    EXPECT_TRUE(mentions(c, "non-finite"));
    EXPECT_EQ(c.accel_residuals, c.intervals.size());  // one mean per pose
    // Means of whole intervals (300 samples): at least as good as 100 samples each.
    const double n_per_axis = static_cast<double>(c.intervals.size() * kFitted) / 3.0;
    const double rel_tol = kSigmas * kGeometry * kAccelNoise / (kG * std::sqrt(n_per_axis));
    expect_near_matrix(c.accel.T, tr.accel_T, rel_tol, "accel T");
    expect_near_matrix(c.accel.K, tr.accel_K, rel_tol, "accel K");
    EXPECT_LT((c.accel.bias - tr.accel_B).cwiseAbs().maxCoeff(),
              kSigmas * kGeometry * kAccelNoise / std::sqrt(n_per_axis));
    ASSERT_TRUE(c.gyro_fitted);
    EXPECT_LT((c.gyro.K - tr.gyro_K).cwiseAbs().maxCoeff(), 2e-3);
    EXPECT_LT((c.gyro.T - tr.gyro_T).cwiseAbs().maxCoeff(), 2e-3);
    // Row 40 lies in the first half window: the first pose starts after it.
    EXPECT_GT(c.intervals.front().first, 40u);
}

TEST(ImuStatic, TooFewPosesIsAnErrorThatSaysWhatIsNeeded) {
    const Record rec = make_record(known_truth(), 6, 5);  // 7 poses with the initial one
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options());
    EXPECT_EQ(c.status, Status::Error);
    EXPECT_NE(c.message.find("at least 9"), std::string::npos) << c.message;
    EXPECT_NE(c.message.find("found at most 7"), std::string::npos) << c.message;
    EXPECT_EQ(imuwb::calib::register25_command(c), "");
    EXPECT_EQ(imuwb::calib::to_json(c)["status"], "error");
    EXPECT_NE(imuwb::calib::describe(c).find("no calibration"), std::string::npos);
    // Nine well-spread poses pass, with a note that imu_tk would ask for twelve. (Nine random
    // ones may be refused: nine poses fit the nine unknowns exactly, and some sets leave them
    // ill-conditioned, which is why imu_tk asks for more.)
    const std::vector<Eigen::Vector3d> spread = {{1, 0, 0},  {0, 1, 0}, {-1, 0, 0},  {0, -1, 0},
                                                 {0, 0, -1}, {1, 1, 1}, {-1, 1, -1}, {1, -1, -1}};
    const Record nine = make_record(known_truth(), 0, 5, Motion::Listed, spread);
    const auto c9 = calibrate_imu_static(nine.t, nine.accel, nine.gyro, synthetic_options());
    ASSERT_EQ(c9.status, Status::Ok) << c9.message;
    EXPECT_EQ(c9.intervals.size(), 9u);
    constexpr double kNinePoseTol = 3e-3;  // no redundancy: looser than the formula above
    EXPECT_LT((c9.accel.K - known_truth().accel_K).cwiseAbs().maxCoeff(), kNinePoseTol);
    EXPECT_LT((c9.accel.T - known_truth().accel_T).cwiseAbs().maxCoeff(), kNinePoseTol);
    EXPECT_TRUE(c9.gyro_fitted);
    EXPECT_TRUE(mentions(c9, "fewer than imu_tk's 12"));
}

TEST(ImuStatic, PosesThatDoNotDetermineTheModelAreRefused) {
    // Turning about x only: gravity stays in the y-z plane, so x's bias and scale are not
    // separable.
    const Record rec = make_record(known_truth(), 20, 8, Motion::AboutXOnly);
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options());
    EXPECT_EQ(c.status, Status::Error);
    EXPECT_NE(c.message.find("do not determine"), std::string::npos) << c.message;
}

TEST(ImuStatic, AGyroThatNeverTurnedAboutZIsLeftOut) {
    // Turning about x and y only: gravity still points everywhere (the accelerometer is
    // determined) but the z rate never shows, so the gyro is not given.
    // No gyro misalignment, so that raw z is noise only (a misaligned z axis would see some of
    // the x and y rates and make its scale weakly observable).
    Truth tr = known_truth();
    tr.gyro_T.setIdentity();
    const Record rec = make_record(tr, 12, 31, Motion::AboutXAndYOnly);
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    EXPECT_FALSE(c.gyro_fitted);
    EXPECT_TRUE(mentions(c, "do not determine the gyro"));
    EXPECT_EQ(imuwb::calib::register84_command(c), "");
    EXPECT_LT((c.accel.K - tr.accel_K).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ImuStatic, BadInputIsRefusedWithAReasonAndNeverCrashes) {
    const ImuStaticOptions o = synthetic_options();
    const auto expect_error = [&](const ImuCalibration& c, const std::string& word) {
        EXPECT_EQ(c.status, Status::Error);
        EXPECT_NE(c.message.find(word), std::string::npos)
            << "want \"" << word << "\" in: " << c.message;
    };
    const std::vector<double> none;
    const std::vector<Eigen::Vector3d> none3;
    expect_error(calibrate_imu_static(none, none3, none3, o), "too few samples");
    const Record rec = make_record(known_truth(), 12, 3);
    // Mismatched lengths.
    expect_error(calibrate_imu_static(rec.t, std::span(rec.accel).first(10), rec.gyro, o),
                 "one row each");
    // Every row NaN.
    std::vector<Eigen::Vector3d> nan_rows(rec.t.size(), Eigen::Vector3d::Constant(NAN));
    expect_error(calibrate_imu_static(rec.t, nan_rows, rec.gyro, o), "too few samples");
    // Static throughout: one pose.
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n01(0.0, kAccelNoise);
    std::vector<double> t;
    std::vector<Eigen::Vector3d> still, still_g;
    for (int i = 0; i < 6000; ++i) {
        t.push_back(i * kDt);
        still.emplace_back(n01(rng), n01(rng), kG + n01(rng));
        still_g.emplace_back(n01(rng), n01(rng), n01(rng));
    }
    expect_error(calibrate_imu_static(t, still, still_g, o), "no motion detected");
    // Shorter than T_init.
    ImuStaticOptions long_init = o;
    long_init.init_static_s = 100.0;
    expect_error(calibrate_imu_static(t, still, still_g, long_init), "no longer than");
    // No noise at all in the initial period.
    const std::vector<Eigen::Vector3d> constant(t.size(), Eigen::Vector3d(0, 0, kG));
    expect_error(calibrate_imu_static(t, constant, still_g, o), "variance 0");
    // Times going backwards.
    std::vector<double> back = rec.t;
    back[2000] = back[1000];
    expect_error(calibrate_imu_static(back, rec.accel, rec.gyro, o), "backwards");
    // Options.
    ImuStaticOptions bad = o;
    bad.gravity = -1.0;
    expect_error(calibrate_imu_static(rec.t, rec.accel, rec.gyro, bad), "gravity");
    bad = o;
    bad.gravity = 0.0;
    bad.latitude_deg = 123.0;
    expect_error(calibrate_imu_static(rec.t, rec.accel, rec.gyro, bad), "latitude");
    bad = o;
    bad.k_min = 5;
    bad.k_max = 3;
    expect_error(calibrate_imu_static(rec.t, rec.accel, rec.gyro, bad), "k_min");
    bad = o;
    bad.accel_scale = Eigen::Vector3d::Zero();
    expect_error(calibrate_imu_static(rec.t, rec.accel, rec.gyro, bad), "non-zero scales");
    bad = o;
    bad.init_static_s = NAN;
    expect_error(calibrate_imu_static(rec.t, rec.accel, rec.gyro, bad), "T_init");
    // The accelerometer alone (no gyro) is a valid calibration.
    const auto acc_only = calibrate_imu_static(rec.t, rec.accel, {}, o);
    ASSERT_EQ(acc_only.status, Status::Ok) << acc_only.message;
    EXPECT_FALSE(acc_only.gyro_fitted);
    EXPECT_EQ(imuwb::calib::register84_command(acc_only), "");
    // Gravity from the latitude, and the standard gravity with a note.
    ImuStaticOptions lat = o;
    lat.gravity = 0.0;
    lat.latitude_deg = 45.0;
    const auto by_lat = calibrate_imu_static(rec.t, rec.accel, {}, lat);
    ASSERT_EQ(by_lat.status, Status::Ok) << by_lat.message;
    EXPECT_DOUBLE_EQ(by_lat.gravity, imuwb::calib::normal_gravity(45.0, 0.0));
    ImuStaticOptions std_g = o;
    std_g.gravity = 0.0;
    const auto by_std = calibrate_imu_static(rec.t, rec.accel, {}, std_g);
    ASSERT_EQ(by_std.status, Status::Ok) << by_std.message;
    EXPECT_EQ(by_std.gravity, imuwb::calib::kStandardGravity);
    EXPECT_TRUE(mentions(by_std, "standard"));
}

TEST(ImuStatic, RandomGarbageNeverCrashes) {
    // Random lengths and kinds of nonsense: any status, but an Ok result is finite. Kinds: 0 pure
    // noise, 1 times stepping back, 2 one repeated time, 3 values near overflow, 4 and 5 random
    // "poses" (noisy steps: 4 anywhere, with NaN/inf sprinkled in; 5 on the sphere, so that the
    // gyro, pure noise, is fitted).
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::normal_distribution<double> n01(0.0, 1.0);
    int ok = 0;
    for (int trial = 0; trial < 36; ++trial) {
        const int kind = trial % 6;
        const auto n = static_cast<std::size_t>(uni(rng) * 6000) + (kind == 5 ? 4000 : 0);
        std::vector<double> t(n);
        std::vector<Eigen::Vector3d> a(n), g(n);
        Eigen::Vector3d level = kind == 5 ? Eigen::Vector3d(0, 0, kG) : Eigen::Vector3d::Zero();
        double now = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            now += kind == 2 ? 0.0 : (kind == 1 && uni(rng) < 0.01 ? -0.5 : kDt);
            t[i] = now;
            if (kind == 4 && i > 800 && uni(rng) < 0.004)
                level = 10.0 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
            if (kind == 5 && i > 800 && uni(rng) < 0.002)  // on the sphere: the gyro is fitted
                level = kG * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
            const double scale = kind == 3 ? 1e300 : 1.0;
            a[i] = scale * (level + 0.01 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
            g[i] = Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
            if (kind == 4 && uni(rng) < 0.002) a[i].x() = NAN;
            if (kind == 4 && uni(rng) < 0.002) g[i].y() = INFINITY;
            if (kind == 4 && uni(rng) < 0.001) t[i] = NAN;
        }
        ImuStaticOptions o = synthetic_options();
        o.init_static_s = 1.0 + 7.0 * uni(rng);
        o.window = static_cast<int>(uni(rng) * 200) - 20;
        o.min_interval_samples = static_cast<std::size_t>(uni(rng) * (kind == 5 ? 60 : 150));
        o.use_means = uni(rng) < 0.5;
        const auto c = calibrate_imu_static(t, a, g, o);
        if (c.status == Status::Ok) {
            ++ok;
            EXPECT_TRUE(c.accel.C.allFinite() && c.accel.bias.allFinite()) << trial;
            EXPECT_TRUE(c.gyro.C.allFinite() && c.gyro.bias.allFinite()) << trial;
        } else {
            EXPECT_FALSE(c.message.empty()) << trial;
        }
        EXPECT_FALSE(imuwb::calib::to_json(c).dump().empty());
        EXPECT_FALSE(imuwb::calib::describe(c).empty());
    }
    RecordProperty("ok_results", ok);
}

TEST(ImuStatic, ProgressCanCancel) {
    const Record rec = make_record(known_truth(), 12, 4);
    int calls = 0;
    const auto stop_at_once =
        calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options(), [&](double) {
            ++calls;
            return false;
        });
    EXPECT_EQ(stop_at_once.status, Status::Cancelled);
    EXPECT_EQ(calls, 1);
    // During the gyro step.
    double last = 0.0;
    const auto stop_in_gyro =
        calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options(), [&](double f) {
            last = f;
            return f < 0.75;
        });
    EXPECT_EQ(stop_in_gyro.status, Status::Cancelled);
    EXPECT_GE(last, 0.75);
    std::vector<double> seen;
    const auto done =
        calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options(), [&](double f) {
            seen.push_back(f);
            return true;
        });
    ASSERT_EQ(done.status, Status::Ok) << done.message;
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back(), 1.0);
    for (std::size_t i = 1; i < seen.size(); ++i)
        EXPECT_GE(seen[i], seen[i - 1]);
}

TEST(ImuStatic, WritesRegistersJsonAndImuTkText) {
    const Record rec = make_record(known_truth(), 14, 21);
    const auto c = calibrate_imu_static(rec.t, rec.accel, rec.gyro, synthetic_options());
    ASSERT_EQ(c.status, Status::Ok) << c.message;
    for (const auto& [id, cmd] : {std::pair{25, imuwb::calib::register25_command(c)},
                                  std::pair{84, imuwb::calib::register84_command(c)}}) {
        const std::string head = "$VNWRG," + std::to_string(id) + ",";
        ASSERT_EQ(cmd.rfind(head, 0), 0u) << cmd;
        const auto star = cmd.find('*');
        ASSERT_NE(star, std::string::npos) << cmd;
        char cs[3];
        std::snprintf(cs, sizeof cs, "%02X",
                      imuwb::protocol::xor8(std::string_view(cmd).substr(1, star - 1)));
        EXPECT_EQ(cmd.substr(star + 1), cs) << cmd;
        // C row-major, then B.
        std::vector<double> v;
        std::stringstream ss(cmd.substr(head.size(), star - head.size()));
        for (std::string f; std::getline(ss, f, ',');)
            v.push_back(std::stod(f));
        ASSERT_EQ(v.size(), 12u) << cmd;
        const auto& t = id == 25 ? c.accel : c.gyro;
        for (int i = 0; i < 9; ++i)
            EXPECT_NEAR(v[static_cast<std::size_t>(i)], t.C(i / 3, i % 3), 5e-7) << id << " " << i;
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(v[static_cast<std::size_t>(9 + i)], t.bias(i), 5e-7) << id << " " << i;
    }
    // imu_tk's layout: 9 + 9 + 3 numbers, blank lines between, read back as imu_tk's load() does.
    const std::string text = imuwb::calib::imu_tk_calib_text(c.gyro);
    EXPECT_NE(text.find("\n\n"), std::string::npos);
    std::istringstream in(text);
    std::vector<double> v;
    for (double x; in >> x;)
        v.push_back(x);
    ASSERT_EQ(v.size(), 21u) << text;
    for (int i = 0; i < 9; ++i) {
        EXPECT_NEAR(v[static_cast<std::size_t>(i)], c.gyro.T(i / 3, i % 3), 1e-9);
        EXPECT_NEAR(v[static_cast<std::size_t>(9 + i)], c.gyro.K(i / 3, i % 3), 1e-9);
    }
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(v[static_cast<std::size_t>(18 + i)], c.gyro.bias(i), 1e-9);
    const auto j = imuwb::calib::to_json(c);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["detection"]["k"], c.k);
    EXPECT_EQ(j["poses"].size(), c.intervals.size());
    EXPECT_EQ(j["detection"]["trials"].size(), 9u);
    EXPECT_EQ(j["accel"]["register25"], imuwb::calib::register25_command(c));
    EXPECT_DOUBLE_EQ(j["gyro"]["misalignment"]["xy"].get<double>(), -c.gyro.T(2, 0));
    const std::string d = imuwb::calib::describe(c);
    EXPECT_NE(d.find("accelerometer"), std::string::npos) << d;
    EXPECT_NE(d.find("gyroscope"), std::string::npos) << d;
    EXPECT_NE(d.find("$VNWRG,84,"), std::string::npos) << d;
}

namespace {

struct Columns {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> xyz;
};

// imu_tk's ASCII "mat": t x y z per line (gzipped in tests/data: read through zlib).
Columns read_mat(const std::filesystem::path& p) {
    std::string text;
    if (gzFile gz = gzopen(p.c_str(), "rb")) {
        char buf[1 << 16];
        int n = 0;
        while ((n = gzread(gz, buf, sizeof buf)) > 0)
            text.append(buf, static_cast<std::size_t>(n));
        gzclose(gz);
    }
    std::istringstream in(text);
    Columns c;
    double t = 0, x = 0, y = 0, z = 0;
    while (in >> t >> x >> y >> z) {
        c.t.push_back(t);
        c.xyz.emplace_back(x, y, z);
    }
    return c;
}

}  // namespace

TEST(ImuStaticImuTkDemo, XsensDataGiveTheComputedExpectations) {
    const auto dir = imuwb::test::source_dir() / "tests/data/imu_tk";
    // Committed with the source (tests/data/imu_tk): missing is a broken checkout, a failure.
    ASSERT_TRUE(std::filesystem::exists(dir / "xsens_acc.mat.gz") &&
                std::filesystem::exists(dir / "xsens_gyro.mat.gz"))
        << "imu_tk demo data not found in " << dir;
    const Columns acc = read_mat(dir / "xsens_acc.mat.gz");
    const Columns gyr = read_mat(dir / "xsens_gyro.mat.gz");
    ASSERT_EQ(acc.t.size(), 51175u);
    ASSERT_EQ(gyr.t, acc.t) << "the two files share their timestamps";
    // imu_tk's apps/test_imu_calib.cpp: T_init 50 s, g 9.81744, raw counts with accel bias 32768
    // (scale 1) and gyro scale 1/6258; intervals' first 100 samples (not means).
    ImuStaticOptions o;
    o.init_static_s = 50.0;
    o.gravity = 9.81744;
    o.accel_bias = Eigen::Vector3d::Constant(32768.0);
    o.gyro_scale = Eigen::Vector3d::Constant(1.0 / 6258.0);
    // sensor-calibration.md 6.2 (COMPUTED, population variance; not imu_tk's own output).
    constexpr int kK = 6;
    constexpr std::size_t kIntervals = 38;
    constexpr double kCost = 0.120;  // (m/s^2)^2
    const Eigen::Vector3d scale(0.0024128, 0.0024271, 0.0024117);
    const Eigen::Vector3d bias(33124.2, 33275.2, 32364.4);
    const Eigen::Vector3d mis(0.0034, -0.0089, 0.0213);  // yz, zy, zx
    constexpr double kScaleRel = 1e-3;
    constexpr double kBiasCounts = 3.0;
    constexpr double kMisTol = 1e-4;  // the sheet prints 2 significant digits
    constexpr double kCostTol = 1e-3;
    // Population variance (as the sheet) and n-1 (imu_tk's and our default): same poses here.
    for (const bool sample_variance : {false, true}) {
        o.sample_variance = sample_variance;
        const auto c = calibrate_imu_static(acc.t, acc.xyz, gyr.xyz, o);
        ASSERT_EQ(c.status, Status::Ok) << c.message;
        SCOPED_TRACE(sample_variance ? "n-1" : "population");
        EXPECT_EQ(c.k, kK);
        EXPECT_EQ(c.intervals.size(), kIntervals);
        EXPECT_NEAR(c.accel_cost, kCost, kCostTol);
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(c.accel.scale()(i), scale(i), kScaleRel * scale(i)) << i;
            EXPECT_NEAR(c.accel.bias(i), bias(i), kBiasCounts) << i;
        }
        EXPECT_NEAR(-c.accel.T(0, 1), mis(0), kMisTol);
        EXPECT_NEAR(c.accel.T(0, 2), mis(1), kMisTol);
        EXPECT_NEAR(-c.accel.T(1, 2), mis(2), kMisTol);
        // "Stable across k = 2..10": every k has enough poses and a similar cost.
        ASSERT_EQ(c.trials.size(), 9u);
        for (const auto& t : c.trials) {
            EXPECT_GE(t.poses, imuwb::calib::kImuTkMinPoses) << "k = " << t.k;
            EXPECT_LT(t.cost, 1.25 * c.accel_cost) << "k = " << t.k;
        }
        // Physical: the calibrated static magnitudes are g to the noise, far tighter than raw.
        EXPECT_LT(c.magnitude_rel_std_after, 0.002);
        EXPECT_LT(c.magnitude_rel_std_after, c.magnitude_rel_std_before / 50.0);
        EXPECT_LT(c.accel_rms_after, 0.02);  // m/s^2
        for (const auto& p : c.poses)
            EXPECT_LT(std::abs(p.mean_residual), 0.05) << p.t_first;
        // Gyro: no published or computed answer; it must close the gravity directions between
        // poses (from tens of degrees with the initial guess to below a degree) and keep the
        // inverse scales near this implementation's own (a regression only, 0.2 %).
        const Eigen::Vector3d counts_per_rad_s(4778.0, 4764.2, 4773.7);
        ASSERT_TRUE(c.gyro_fitted);
        EXPECT_EQ(c.gyro_pairs.size(), kIntervals - 1);
        EXPECT_LT(c.gyro_rms_after_deg, 1.0);
        EXPECT_GT(c.gyro_rms_before_deg, 20 * c.gyro_rms_after_deg);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(1.0 / c.gyro.scale()(i), counts_per_rad_s(i), 2e-3 * counts_per_rad_s(i))
                << i;
    }
}
