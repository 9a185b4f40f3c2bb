// Accelerometer and gyroscope calibration from static poses (imu_static.hpp; the IMU-TK method,
// sensor-calibration.md 3.1-3.4). Detection is in static_intervals.cpp, the outputs in
// imu_static_report.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <Eigen/Dense>

#include "imuwb/calib/imu_static.hpp"
#include "least_squares.hpp"
#include "text.hpp"

namespace imuwb::calib {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
// Column-scaled Jacobian condition numbers above this: the poses do not determine the unknowns
// (some combination of them is known 1000 times worse than the best). Well-spread poses give
// 2..60 (synthetic, 9 to 25 poses; imu_tk's demo data 3.6); turning about one axis only, 3e4.
constexpr double kMaxCondition = 1e3;
// A parameter whose standard error exceeds this (relative for scales, radians for misalignments,
// a fraction of g for accel biases) is not determined: an axis the rotations never excited fits
// the noise with a well-conditioned but meaningless value (turning about x and y only: the gyro's
// worst is 0.7 to 30; good data 6e-5 to 2.5e-3, imu_tk's demo data 3e-4 accel, 1.4e-3 gyro).
constexpr double kMaxSigma = 0.05;

using detail::fmt;

ImuCalibration fail(ImuCalibration c, std::string why) {
    c.status = Status::Error;
    c.message = std::move(why);
    return c;
}

ImuCalibration cancelled(ImuCalibration c) {
    c.status = Status::Cancelled;
    c.message = "cancelled";
    return c;
}

using detail::levenberg_marquardt;
using detail::LmResult;
using detail::ResidualFn;
using detail::scaled_condition;
using detail::standard_errors;

// The worst standard error against kMaxSigma: misalignments (radians) at [0, n_mis), scales
// (relative) at [n_mis, n_mis + 3), accel biases (times the scale, over g) after them.
double worst_sigma(const std::vector<double>& se, const Eigen::VectorXd& x, std::size_t n_mis,
                   double g) {
    double worst = 0.0;
    for (std::size_t j = 0; j < se.size(); ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        double v = se[j];
        if (j >= n_mis && j < n_mis + 3) v /= std::abs(x(jj));
        if (j >= n_mis + 3) v *= std::abs(x(jj - 3)) / g;
        worst = std::max(worst, std::isnan(v) ? std::numeric_limits<double>::infinity() : v);
    }
    return worst;
}

// ---- Accelerometer: x = (yz, zy, zx, sx, sy, sz, bx, by, bz), body-frame T ----

TriadCalibration accel_triad(const Eigen::VectorXd& x) {
    TriadCalibration t;
    t.T << 1, -x(0), x(1), 0, 1, -x(2), 0, 0, 1;
    t.K = Eigen::Vector3d(x(3), x(4), x(5)).asDiagonal();
    t.C = t.T * t.K;
    t.bias = Eigen::Vector3d(x(6), x(7), x(8));
    return t;
}

bool accel_residuals(const std::vector<Eigen::Vector3d>& pts, double g, const Eigen::VectorXd& x,
                     Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    const TriadCalibration t = accel_triad(x);
    const Eigen::Vector3d s(x(3), x(4), x(5));
    const auto n = static_cast<Eigen::Index>(pts.size());
    r.resize(n);
    if (J) J->resize(n, 9);
    for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Vector3d u = pts[static_cast<std::size_t>(i)] - t.bias;
        const Eigen::Vector3d w = s.cwiseProduct(u);
        const Eigen::Vector3d v = t.T * w;
        const double nv = v.norm();
        r(i) = g - nv;
        if (!J) continue;
        // dr/dx = -(v / |v|)^T dv/dx.
        const Eigen::Vector3d q = nv > 0 ? Eigen::Vector3d(v / nv) : Eigen::Vector3d::Zero();
        (*J)(i, 0) = q(0) * w(1);   // dv/dyz = (-w1, 0, 0)
        (*J)(i, 1) = -q(0) * w(2);  // dv/dzy = (w2, 0, 0)
        (*J)(i, 2) = q(1) * w(2);   // dv/dzx = (0, -w2, 0)
        for (int k = 0; k < 3; ++k)
            (*J)(i, 3 + k) = -q.dot(t.T.col(k)) * u(k);  // dv/ds_k = T e_k u_k
        J->block<1, 3>(i, 6) = (q.transpose() * t.C);    // dv/dB = -T K
    }
    return true;
}

// ---- Gyroscope: x = (yz, zy, zx, xz, xy, yx, sx, sy, sz), general T, fixed bias ----

TriadCalibration gyro_triad(const Eigen::VectorXd& x, const Eigen::Vector3d& bias) {
    TriadCalibration t;
    t.T << 1, -x(0), x(1), x(3), 1, -x(2), -x(4), x(5), 1;
    t.K = Eigen::Vector3d(x(6), x(7), x(8)).asDiagonal();
    t.C = t.T * t.K;
    t.bias = bias;
    return t;
}

// The motion from the last sample of pose i to the first of pose i+1: bias-free raw rates and
// the steps between them.
struct Segment {
    std::vector<Eigen::Vector3d> w;
    std::vector<double> dt;
    Eigen::Vector3d u0, u1;  // unit gravity directions of the two poses (calibrated accel)
};

// 0.5 Omega(w) q for q = (w, x, y, z): q' of q (x) (0, w), body rates (imu_tk's
// computeOmegaSkew).
Eigen::Vector4d qdot(const Eigen::Vector3d& w, const Eigen::Vector4d& q) {
    return 0.5 * Eigen::Vector4d(-w(0) * q(1) - w(1) * q(2) - w(2) * q(3),
                                 w(0) * q(0) + w(2) * q(2) - w(1) * q(3),
                                 w(1) * q(0) - w(2) * q(1) + w(0) * q(3),
                                 w(2) * q(0) + w(1) * q(1) - w(0) * q(2));
}

// imu_tk's quatIntegrationStepRK4: the rate linear over the step.
void rk4_step(Eigen::Vector4d& q, const Eigen::Vector3d& w0, const Eigen::Vector3d& w1, double dt) {
    const Eigen::Vector3d wm = 0.5 * (w0 + w1);
    const Eigen::Vector4d k1 = qdot(w0, q);
    const Eigen::Vector4d k2 = qdot(wm, q + 0.5 * dt * k1);
    const Eigen::Vector4d k3 = qdot(wm, q + 0.5 * dt * k2);
    const Eigen::Vector4d k4 = qdot(w1, q + dt * k3);
    q += dt * (k1 / 6.0 + k2 / 3.0 + k3 / 3.0 + k4 / 6.0);
    q.normalize();
}

// R (rotates vectors of the pose i+1 frame into the pose i frame).
Eigen::Matrix3d integrate(const Segment& s, const Eigen::Matrix3d& C) {
    Eigen::Vector4d q(1, 0, 0, 0);
    if (s.w.empty()) return Eigen::Matrix3d::Identity();
    Eigen::Vector3d w0 = C * s.w[0];
    for (std::size_t j = 0; j + 1 < s.w.size(); ++j) {
        const Eigen::Vector3d w1 = C * s.w[j + 1];
        rk4_step(q, w0, w1, s.dt[j]);
        w0 = w1;
    }
    return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
}

bool gyro_residuals(const std::vector<Segment>& segs, const Eigen::VectorXd& x,
                    Eigen::VectorXd& r) {
    const TriadCalibration t = gyro_triad(x, Eigen::Vector3d::Zero());
    r.resize(static_cast<Eigen::Index>(3 * segs.size()));
    for (std::size_t i = 0; i < segs.size(); ++i) {
        const Eigen::Matrix3d R = integrate(segs[i], t.C);
        r.segment<3>(static_cast<Eigen::Index>(3 * i)) = R.transpose() * segs[i].u0 - segs[i].u1;
    }
    return true;
}

// Central differences: steps relative to each parameter's size (angles: absolute).
bool gyro_with_jacobian(const std::vector<Segment>& segs, const Eigen::VectorXd& x,
                        Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    if (!gyro_residuals(segs, x, r)) return false;
    if (!J) return true;
    J->resize(r.size(), x.size());
    Eigen::VectorXd rp, rm;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
        const double h = 1e-6 * (j < 6 ? 1.0 : std::max(std::abs(x(j)), 1e-300));
        Eigen::VectorXd xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        if (!gyro_residuals(segs, xp, rp) || !gyro_residuals(segs, xm, rm)) return false;
        J->col(j) = (rp - rm) / (2.0 * h);
    }
    return true;
}

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * kDeg;
}

struct Magnitudes {
    double rms = 0.0, rel_std = 0.0;
};
Magnitudes magnitudes(const std::vector<Eigen::Vector3d>& pts, const TriadCalibration& t,
                      double g) {
    double s = 0, s2 = 0, e2 = 0;
    for (const auto& p : pts) {
        const double m = t.apply(p).norm();
        s += m;
        s2 += m * m;
        e2 += (m - g) * (m - g);
    }
    const double n = static_cast<double>(pts.size());
    const double mean = s / n;
    Magnitudes out;
    out.rms = std::sqrt(e2 / n);
    out.rel_std = mean > 0 ? std::sqrt(std::max(0.0, s2 / n - mean * mean)) / mean : 0.0;
    return out;
}

}  // namespace

ImuCalibration calibrate_imu_static(std::span<const double> times,
                                    std::span<const Eigen::Vector3d> accel,
                                    std::span<const Eigen::Vector3d> gyro,
                                    const ImuStaticOptions& o, const ProgressFn& progress) {
    ImuCalibration c;
    const bool use_gyro = o.fit_gyro && !gyro.empty();
    // Gravity.
    if (o.gravity != 0.0) {
        if (!std::isfinite(o.gravity) || !(o.gravity > 0))
            return fail(c,
                        "the gravity must be a positive magnitude in m/s^2 (or 0 to use the "
                        "latitude)");
        c.gravity = o.gravity;
        c.gravity_source = "given";
    } else if (!std::isnan(o.latitude_deg)) {
        c.gravity = normal_gravity(o.latitude_deg, o.height_m);
        if (!std::isfinite(c.gravity))
            return fail(c, "the latitude must lie in [-90, 90] degrees and the height be finite");
        c.gravity_source = "WGS-84 normal gravity at " + fmt(o.latitude_deg, 8) + " deg, " +
                           fmt(o.height_m, 6) + " m";
    } else {
        c.gravity = kStandardGravity;
        c.gravity_source = "standard";
        c.notes.push_back(
            "g = 9.80665 m/s^2 (standard): give the latitude and height, or the "
            "local gravity, for the scale to be exact (up to 0.3 % off)");
    }
    // Options.
    if (o.k_min < 1 || o.k_max < o.k_min || o.k_max > 1000)
        return fail(c, "the threshold multipliers must satisfy 1 <= k_min <= k_max <= 1000");
    if (o.min_interval_samples < 1) return fail(c, "min_interval_samples must be at least 1");
    if (o.max_iterations < 1) return fail(c, "max_iterations must be at least 1");
    if (!o.accel_scale.allFinite() || !o.accel_bias.allFinite() || !o.gyro_scale.allFinite() ||
        (o.accel_scale.array() == 0).any() || (o.gyro_scale.array() == 0).any())
        return fail(c, "the initial guess must be finite, with non-zero scales");
    if (!report_progress(progress, 0.0)) return cancelled(c);

    const StaticDetector d = prepare_static_detector(
        times, accel, use_gyro ? gyro : std::span<const Eigen::Vector3d>{}, o);
    c.notes.insert(c.notes.end(), d.notes.begin(), d.notes.end());
    c.window = d.window;
    if (d.status != Status::Ok) return fail(c, d.message);
    c.samples = d.rows.size();
    c.skipped_rows = times.size() - d.rows.size();
    c.init_variance_norm = d.init_variance_norm;
    const auto at = [&](std::size_t pos) -> const Eigen::Vector3d& { return accel[d.rows[pos]]; };
    const auto tm = [&](std::size_t pos) { return times[d.rows[pos]]; };
    const double dt_mean = (tm(d.rows.size() - 1) - tm(0)) / static_cast<double>(d.rows.size() - 1);
    if (!report_progress(progress, 0.1)) return cancelled(c);

    // Accelerometer: every k, from the same initial guess; the lowest cost wins (imu_tk).
    const std::size_t min_poses = std::max(o.min_poses, kMinPoses);
    const std::size_t m = o.min_interval_samples;
    Eigen::VectorXd x0(9);
    x0 << 0, 0, 0, o.accel_scale, o.accel_bias;
    double best_cost = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x;
    std::vector<SampleInterval> best_iv;
    std::vector<Eigen::Vector3d> best_pts;
    std::size_t most_poses = 0;
    bool any_fit_failed = false, best_converged = false;
    for (int k = o.k_min; k <= o.k_max; ++k) {
        const double frac = 0.1 + 0.6 * static_cast<double>(k - o.k_min) /
                                      static_cast<double>(o.k_max - o.k_min + 1);
        ThresholdTrial trial;
        trial.k = k;
        const std::vector<SampleInterval> iv = d.intervals(k, m);
        trial.poses = iv.size();
        most_poses = std::max(most_poses, iv.size());
        if (iv.size() >= min_poses) {
            std::vector<Eigen::Vector3d> pts;
            for (const auto& v : iv) {
                if (o.use_means) {
                    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
                    for (std::size_t p = v.first; p <= v.last; ++p)
                        mean += at(p);
                    pts.push_back(mean / static_cast<double>(v.size()));
                } else {
                    for (std::size_t p = v.first; p < v.first + m; ++p)
                        pts.push_back(at(p));
                }
            }
            Eigen::VectorXd x = x0;
            const LmResult lm = levenberg_marquardt(
                x,
                [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
                    return accel_residuals(pts, c.gravity, xx, r, J);
                },
                o.max_iterations, [&] { return report_progress(progress, frac); });
            if (lm.cancelled) return cancelled(c);
            if (lm.ok) {
                trial.cost = lm.cost;
                trial.iterations = lm.iterations;
                if (lm.cost < best_cost) {
                    best_cost = lm.cost;
                    best_x = x;
                    best_iv = iv;
                    best_pts = std::move(pts);
                    c.k = k;
                    c.accel_iterations = lm.iterations;
                    best_converged = lm.converged;
                }
            } else {
                any_fit_failed = true;
            }
        }
        c.trials.push_back(trial);
    }
    if (best_iv.empty()) {
        if (any_fit_failed)
            return fail(c,
                        "the accelerometer fit gave non-finite values: check the initial guess "
                        "(for raw counts give the scale and bias, e.g. bias 32768 for "
                        "16-bit unsigned data)");
        const double hold_s = static_cast<double>(m) * dt_mean;
        const std::string why = most_poses <= 1 ? "no motion detected after the initial period, "
                                                  "or no still period after it: "
                                                : "";
        const std::string need = std::to_string(min_poses);
        return fail(c, why + "found at most " + std::to_string(most_poses) +
                           " static poses of at least " + std::to_string(m) + " samples (" +
                           fmt(hold_s, 3) + " s) over threshold multipliers k = " +
                           std::to_string(o.k_min) + ".." + std::to_string(o.k_max) +
                           "; at least " + need + " are needed (imu_tk asks 12): after the " +
                           "initial " + fmt(o.init_static_s, 4) + " s static, hold the unit " +
                           "still in " + need + " or more orientations with gravity pointing in " +
                           "many directions, each for " + fmt(hold_s, 3) + " s or longer, " +
                           "moving between them");
    }
    if (!best_converged)
        c.notes.push_back("the accelerometer fit stopped after " +
                          std::to_string(c.accel_iterations) + " iterations without converging");
    c.threshold = c.k * d.init_variance_norm;
    c.accel_cost = best_cost;
    c.accel = accel_triad(best_x);
    c.accel_residuals = best_pts.size();
    {
        Eigen::VectorXd r;
        Eigen::MatrixXd J;
        accel_residuals(best_pts, c.gravity, best_x, r, &J);
        const std::string turn =
            ": turn the unit so that gravity points along +x, -x, +y, -y, +z, -z and between them";
        const double cond = scaled_condition(J);
        if (!(cond < kMaxCondition))
            return fail(c,
                        "the static poses do not determine the accelerometer calibration "
                        "(condition number " +
                            fmt(cond, 3) + ")" + turn);
        c.accel_sigma = standard_errors(J, r);
        const double worst = worst_sigma(c.accel_sigma, best_x, 3, c.gravity);
        if (!(worst <= kMaxSigma))
            return fail(c,
                        "the static poses determine the accelerometer calibration too poorly "
                        "(a parameter's relative standard error is " +
                            fmt(worst, 3) + ")" + turn);
    }
    if (best_iv.size() < kImuTkMinPoses)
        c.notes.push_back(std::to_string(best_iv.size()) +
                          " poses: enough for the 9 unknowns but fewer than imu_tk's 12, so little "
                          "redundancy; more poses give a better-checked fit");
    if ((c.accel.scale().array() - 1.0).abs().maxCoeff() > 0.2)
        c.notes.push_back(
            "accelerometer scales far from 1: the input looks like raw counts, not "
            "the VN-100's m/s^2; register 25 takes an SI compensation, so do not "
            "write this one");
    TriadCalibration init_accel;
    init_accel.K = o.accel_scale.asDiagonal();
    init_accel.C = init_accel.K;
    init_accel.bias = o.accel_bias;
    const Magnitudes before = magnitudes(best_pts, init_accel, c.gravity);
    const Magnitudes after = magnitudes(best_pts, c.accel, c.gravity);
    c.accel_rms_before = before.rms;
    c.accel_rms_after = after.rms;
    c.magnitude_rel_std_before = before.rel_std;
    c.magnitude_rel_std_after = after.rel_std;
    std::vector<Eigen::Vector3d> unit(best_iv.size());
    for (std::size_t i = 0; i < best_iv.size(); ++i) {
        const auto& v = best_iv[i];
        PoseResidual pr;
        pr.interval = {d.rows[v.first], d.rows[v.last]};
        pr.t_first = tm(v.first);
        pr.t_last = tm(v.last);
        for (std::size_t p = v.first; p <= v.last; ++p)
            pr.mean_calibrated += c.accel.apply(at(p));
        pr.mean_calibrated /= static_cast<double>(v.size());
        unit[i] = pr.mean_calibrated.normalized();
        const std::size_t n_fit = o.use_means ? 1 : m;
        double s = 0, s2 = 0;
        for (std::size_t j = 0; j < n_fit; ++j) {
            const double e = c.gravity - c.accel.apply(best_pts[i * n_fit + j]).norm();
            s += e;
            s2 += e * e;
        }
        pr.mean_residual = s / static_cast<double>(n_fit);
        pr.rms_residual = std::sqrt(s2 / static_cast<double>(n_fit));
        c.intervals.push_back(pr.interval);
        c.poses.push_back(pr);
    }
    if (!report_progress(progress, 0.7)) return cancelled(c);
    if (!use_gyro) {
        c.notes.push_back("accelerometer only: no gyro data given");
        if (!report_progress(progress, 1.0)) return cancelled(c);
        return c;
    }

    // Gyroscope: the bias from the initial static period, then T and K from the rotations.
    const auto gy = [&](std::size_t pos) -> const Eigen::Vector3d& { return gyro[d.rows[pos]]; };
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    for (std::size_t p = 0; p <= d.init_last; ++p)
        bias += gy(p);
    bias /= static_cast<double>(d.init_last + 1);
    // From the last sample of pose i to the first of pose i+1 inclusive (imu_tk stops one sample
    // short, at the last sample before pose i+1; the unit is still there, so it hardly matters).
    std::vector<Segment> segs;
    for (std::size_t i = 0; i + 1 < best_iv.size(); ++i) {
        Segment s;
        s.u0 = unit[i];
        s.u1 = unit[i + 1];
        for (std::size_t p = best_iv[i].last; p <= best_iv[i + 1].first; ++p) {
            s.w.push_back(gy(p) - bias);
            if (p < best_iv[i + 1].first) s.dt.push_back(tm(p + 1) - tm(p));
        }
        segs.push_back(std::move(s));
    }
    Eigen::VectorXd g0(9);
    g0 << 0, 0, 0, 0, 0, 0, o.gyro_scale;
    Eigen::VectorXd r_before;
    gyro_residuals(segs, g0, r_before);
    Eigen::VectorXd gx = g0;
    const ResidualFn gf = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
        return gyro_with_jacobian(segs, xx, r, J);
    };
    const LmResult glm = levenberg_marquardt(gx, gf, o.max_iterations,
                                             [&] { return report_progress(progress, 0.8); });
    if (glm.cancelled) return cancelled(c);
    if (!glm.ok)
        return fail(c,
                    "the gyroscope fit gave non-finite values: check the initial gyro scale "
                    "(for raw counts, e.g. 1/6258 (rad/s)/count) and the timestamps");
    if (!glm.converged)
        c.notes.push_back("the gyroscope fit stopped after " + std::to_string(glm.iterations) +
                          " iterations without converging");
    {
        Eigen::VectorXd r;
        Eigen::MatrixXd J;
        const bool have_j = gyro_with_jacobian(segs, gx, r, &J);
        const double cond = have_j ? scaled_condition(J) : std::numeric_limits<double>::infinity();
        const std::vector<double> se = have_j ? standard_errors(J, r) : std::vector<double>{};
        const double worst = worst_sigma(se, gx, 6, c.gravity);
        std::string why;
        if (!(cond < kMaxCondition))
            why = "condition number " + fmt(cond, 3);
        else if (!(worst <= kMaxSigma))
            why = "a parameter's standard error is " + fmt(worst, 3) + ", relative";
        if (!why.empty()) {
            c.notes.push_back(
                "the rotations between poses do not determine the gyro "
                "calibration (" +
                why +
                "): it is left out (no register 84); "
                "rotate about all three axes between poses");
            if (!report_progress(progress, 1.0)) return cancelled(c);
            return c;
        }
        c.gyro_sigma = se;
    }
    c.gyro = gyro_triad(gx, bias);
    c.gyro_fitted = true;
    c.gyro_cost = glm.cost;
    c.gyro_iterations = glm.iterations;
    if ((c.gyro.scale().array() - 1.0).abs().maxCoeff() > 0.2)
        c.notes.push_back(
            "gyro scales far from 1: the input looks like raw counts, not the "
            "VN-100's rad/s; register 84 takes an SI compensation, so do not write "
            "this one");
    double sb = 0, sa = 0;
    for (std::size_t i = 0; i < segs.size(); ++i) {
        GyroPairResidual gp;
        gp.pose = i;
        const Eigen::Matrix3d R = integrate(segs[i], c.gyro.C);
        gp.rotation_deg = Eigen::AngleAxisd(R).angle() * kDeg;
        const auto ei = static_cast<Eigen::Index>(3 * i);
        gp.error_before_deg = angle_between_deg(r_before.segment<3>(ei) + segs[i].u1, segs[i].u1);
        gp.error_after_deg = angle_between_deg(R.transpose() * segs[i].u0, segs[i].u1);
        sb += gp.error_before_deg * gp.error_before_deg;
        sa += gp.error_after_deg * gp.error_after_deg;
        c.gyro_pairs.push_back(gp);
    }
    if (!segs.empty()) {
        c.gyro_rms_before_deg = std::sqrt(sb / static_cast<double>(segs.size()));
        c.gyro_rms_after_deg = std::sqrt(sa / static_cast<double>(segs.size()));
    }
    if (!report_progress(progress, 1.0)) return cancelled(c);
    return c;
}

}  // namespace imuwb::calib
