// Magnetometer hard/soft iron (magnetometer.hpp).
#include "imuwb/calib/magnetometer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "imuwb/calib/registers.hpp"
#include "imuwb/protocol/commands.hpp"
#include "text.hpp"

namespace imuwb::calib {
namespace {

constexpr std::size_t kMinSamples3d = 10;  // 9 quadric coefficients and a scale
constexpr std::size_t kMinSamples2d = 6;   // 5 conic coefficients and a scale
// Largest relative spread of the corrected magnitude that is still a calibration (a good one is
// under 1-3 %; the shared EECE5554 circle and square drives, planar, 13 % and 10 %: a car).
constexpr double kMaxCorrectedSpread = 0.25;
// Direction cells: 36 headings of 10 degrees (planar); 6 latitude bands x 12 longitudes (3-D).
constexpr int kHeadingCells = 36;
constexpr int kLatBands = 6, kLonCells = 12;

using detail::fmt;

// Symmetric square root of a symmetric positive-definite matrix; false when not positive.
// Dynamic sizes throughout this file: each Eigen decomposition is instantiated once (a fixed-size
// EigenSolver per dimension cost over a minute of compile time).
bool sqrtm_spd(const Eigen::MatrixXd& a, Eigen::MatrixXd& out, double& ratio) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a);
    if (es.info() != Eigen::Success) return false;
    const Eigen::VectorXd ev = es.eigenvalues();  // ascending (SelfAdjointEigenSolver)
    if (ev.size() == 0 || ev.data() == nullptr) return false;
    const double lo = ev.data()[0], hi = ev.data()[ev.size() - 1];
    if (!(lo > 0)) return false;
    out = es.eigenvectors() * ev.cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
    // Semi-axes go as 1/sqrt(eigenvalue).
    ratio = std::sqrt(lo / hi);
    return true;
}

void magnitudes(std::span<const Eigen::Vector3d> pts, bool planar, double& mean, double& sd) {
    double s = 0, s2 = 0;
    for (const auto& p : pts) {
        const double r = planar ? std::hypot(p.x(), p.y()) : p.norm();
        s += r;
        s2 += r * r;
    }
    const double n = static_cast<double>(pts.size());
    mean = s / n;
    sd = std::sqrt(std::max(0.0, s2 / n - mean * mean));
}

MagCalibration fail(MagCalibration c, std::string why) {
    c.status = Status::Error;
    c.message = std::move(why);
    return c;
}

// Li & Griffiths 2004, k = 4 (sensor-calibration.md 2.2): quadric M, n, d with
// x^T M x + 2 n^T x + d = 0. Coordinates centred and scaled first (undone after).
bool li_griffiths(const std::vector<Eigen::Vector3d>& pts, Eigen::Matrix3d& M, Eigen::Vector3d& n,
                  double& d, std::string& why) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : pts)
        c += p;
    c /= static_cast<double>(pts.size());
    double scale = 0;
    for (const auto& p : pts)
        scale = std::max(scale, (p - c).cwiseAbs().maxCoeff());
    if (!(scale > 0)) {
        why = "every sample is the same: the unit did not rotate";
        return false;
    }
    Eigen::MatrixXd D(static_cast<Eigen::Index>(pts.size()), 10);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector3d q = (pts[i] - c) / scale;
        const double x = q.x(), y = q.y(), z = q.z();
        D.row(static_cast<Eigen::Index>(i)) << x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y,
            2 * x, 2 * y, 2 * z, 1.0;
    }
    const Eigen::MatrixXd S = D.transpose() * D;
    const Eigen::MatrixXd S11 = S.topLeftCorner(6, 6), S12 = S.topRightCorner(6, 4),
                          S22 = S.bottomRightCorner(4, 4);
    // The constraint C = diag([[-1,1,1],[1,-1,1],[1,1,-1]], -4 I); its inverse in closed form.
    Eigen::MatrixXd Cinv = Eigen::MatrixXd::Zero(6, 6);
    Cinv.topLeftCorner(3, 3) << 0, 0.5, 0.5, 0.5, 0, 0.5, 0.5, 0.5, 0;
    Cinv.bottomRightCorner(3, 3) = -0.25 * Eigen::Matrix3d::Identity();
    const Eigen::FullPivLU<Eigen::MatrixXd> s22(S22);
    if (!s22.isInvertible()) {
        why =
            "the samples lie on a plane or a line: rotate the unit in every direction (or use "
            "--planar for yaw-only data)";
        return false;
    }
    const Eigen::MatrixXd E = Cinv * (S11 - S12 * s22.solve(S12.transpose()));
    Eigen::EigenSolver<Eigen::MatrixXd> es(E);
    if (es.info() != Eigen::Success) {
        why = "the eigenproblem of the fit did not converge";
        return false;
    }
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < 6; ++i)
        if (es.eigenvalues()(i).real() > es.eigenvalues()(best).real()) best = i;
    Eigen::VectorXd v1 = es.eigenvectors().col(best).real();
    if (v1(0) < 0) v1 = -v1;
    const Eigen::VectorXd v2 = -s22.solve(S12.transpose() * v1);
    Eigen::Matrix3d Ms;
    Ms << v1(0), v1(5), v1(4), v1(5), v1(1), v1(3), v1(4), v1(3), v1(2);
    const Eigen::Vector3d ns(v2(0), v2(1), v2(2));
    const double ds = v2(3);
    // Back from q = (x - c) / s: (x-c)^T Ms (x-c) / s^2 + 2 ns^T (x-c) / s + ds = 0.
    M = Ms / (scale * scale);
    n = ns / scale - M * c;
    d = c.dot(M * c) - 2.0 * ns.dot(c) / scale + ds;
    return true;
}

// Halir & Flusser 1998, ellipse-specific, on x-y (sensor-calibration.md 2.3): conic
// a x^2 + b xy + c y^2 + d x + e y + f = 0. Coordinates centred and scaled first.
bool halir_flusser(const std::vector<Eigen::Vector3d>& pts, Eigen::Matrix2d& Q,
                   Eigen::Vector2d& centre, double& rhs, std::string& why) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : pts)
        c += p.head<2>();
    c /= static_cast<double>(pts.size());
    double scale = 0;
    for (const auto& p : pts)
        scale = std::max(scale, (p.head<2>() - c).cwiseAbs().maxCoeff());
    if (!(scale > 0)) {
        why = "every sample is the same: the unit did not turn";
        return false;
    }
    const auto N = static_cast<Eigen::Index>(pts.size());
    Eigen::MatrixXd D1(N, 3), D2(N, 3);
    for (Eigen::Index i = 0; i < N; ++i) {
        const Eigen::Vector2d q = (pts[static_cast<std::size_t>(i)].head<2>() - c) / scale;
        D1.row(i) << q.x() * q.x(), q.x() * q.y(), q.y() * q.y();
        D2.row(i) << q.x(), q.y(), 1.0;
    }
    const Eigen::Matrix3d S1 = D1.transpose() * D1, S2 = D1.transpose() * D2,
                          S3 = D2.transpose() * D2;
    const Eigen::FullPivLU<Eigen::MatrixXd> s3(Eigen::MatrixXd{S3});
    if (!s3.isInvertible()) {
        why = "the samples lie on a line: turn the unit through full circles";
        return false;
    }
    const Eigen::Matrix3d T = -s3.solve(Eigen::MatrixXd{S2.transpose()});
    const Eigen::Matrix3d Mr = S1 + S2 * T;
    Eigen::Matrix3d M;  // C1^-1 Mr, C1 = [[0,0,2],[0,-1,0],[2,0,0]]
    M.row(0) = Mr.row(2) / 2.0;
    M.row(1) = -Mr.row(1);
    M.row(2) = Mr.row(0) / 2.0;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd{M});
    if (es.info() != Eigen::Success) {
        why = "the eigenproblem of the fit did not converge";
        return false;
    }
    int pick = -1;
    double best_cond = 0;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d v = es.eigenvectors().col(i).real();
        const double cond = 4.0 * v(0) * v(2) - v(1) * v(1);
        if (cond > best_cond) {
            best_cond = cond;
            pick = i;
        }
    }
    if (pick < 0) {
        why = "no ellipse fits these samples (the points do not go round)";
        return false;
    }
    const Eigen::Vector3d a1 = es.eigenvectors().col(pick).real();
    const Eigen::Vector3d a2 = T * a1;
    // In scaled coordinates: a q^T q-form; back to x = s q + c.
    Eigen::Matrix2d Qs;
    Qs << a1(0), a1(1) / 2.0, a1(1) / 2.0, a1(2);
    const Eigen::Vector2d ls(a2(0), a2(1));
    const double fs = a2(2);
    const Eigen::Matrix2d Qx = Qs / (scale * scale);
    const Eigen::Vector2d lx = ls / scale - 2.0 * Qx * c;
    const double fx = c.dot(Qx * c) - ls.dot(c) / scale + fs;
    // Centre: 2 Qx x0 + lx = 0; then (x - x0)^T Qx (x - x0) = x0^T Qx x0 - fx.
    centre = -0.5 * Qx.inverse() * lx;
    rhs = centre.dot(Qx * centre) - fx;
    Q = Qx;
    if (rhs < 0) {  // the conic's overall sign is free
        Q = -Q;
        rhs = -rhs;
    }
    return true;
}

double coverage_planar(const std::vector<Eigen::Vector3d>& corrected) {
    std::array<int, kHeadingCells> cells{};
    for (const auto& p : corrected) {
        const double h = std::atan2(p.y(), p.x());
        int k = static_cast<int>(
            std::floor((h + std::numbers::pi) / (2 * std::numbers::pi) * kHeadingCells));
        cells[static_cast<std::size_t>(std::clamp(k, 0, kHeadingCells - 1))]++;
    }
    int filled = 0;
    for (int v : cells)
        filled += v > 0;
    return static_cast<double>(filled) / kHeadingCells;
}

double coverage_3d(const std::vector<Eigen::Vector3d>& corrected) {
    std::array<int, kLatBands * kLonCells> cells{};
    for (const auto& p : corrected) {
        const double r = p.norm();
        if (!(r > 0)) continue;
        // Bands of equal area: in z / r.
        const int lat = std::clamp(
            static_cast<int>(std::floor((p.z() / r + 1.0) / 2.0 * kLatBands)), 0, kLatBands - 1);
        const double lon = std::atan2(p.y(), p.x());
        const int lo = std::clamp(static_cast<int>(std::floor((lon + std::numbers::pi) /
                                                              (2 * std::numbers::pi) * kLonCells)),
                                  0, kLonCells - 1);
        cells[static_cast<std::size_t>(lat * kLonCells + lo)]++;
    }
    int filled = 0;
    for (int v : cells)
        filled += v > 0;
    return static_cast<double>(filled) / (kLatBands * kLonCells);
}

}  // namespace

MagCalibration fit_magnetometer(std::span<const Eigen::Vector3d> m, const MagFitOptions& o,
                                const ProgressFn& progress) {
    MagCalibration r;
    r.planar = o.planar;
    r.method = o.planar ? "halir-flusser-planar" : "li-griffiths-3d";
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(m.size());
    for (const auto& p : m)
        if (p.allFinite()) pts.push_back(p);
    r.samples = pts.size();
    const std::size_t need = o.planar ? kMinSamples2d : kMinSamples3d;
    if (pts.size() < need)
        return fail(r, "too few magnetometer samples (" + std::to_string(pts.size()) + ", need " +
                           std::to_string(need) + ")");
    if (progress && !progress(0.1)) {
        r.status = Status::Cancelled;
        return r;
    }
    magnitudes(pts, o.planar, r.raw_mean, r.raw_std);
    std::string why;
    if (!o.planar) {
        Eigen::Matrix3d M;
        Eigen::Vector3d n;
        double d = 0;
        if (!li_griffiths(pts, M, n, d, why)) return fail(r, why);
        Eigen::MatrixXd root;
        double ratio = 0;
        if (!sqrtm_spd(M, root, ratio))
            return fail(r,
                        "the fit is not an ellipsoid (its quadratic part is not positive "
                        "definite): rotate the unit in more directions");
        const Eigen::Matrix3d Minv = M.inverse();
        const double k = n.dot(Minv * n) - d;
        if (!(k > 0)) return fail(r, "the fitted ellipsoid is degenerate (radius^2 <= 0)");
        r.offset = -Minv * n;
        r.axis_ratio = ratio;
        // Unit sphere first: C1 = sqrtm(M) / sqrt(k); its radius is then 1.
        const Eigen::Matrix3d C1 = root / std::sqrt(k);
        // The fitted radius: the geometric mean of the semi-axes.
        const double radius = std::cbrt(1.0 / std::abs(C1.determinant()));
        r.field_gauss = o.field_gauss > 0 ? o.field_gauss : radius;
        r.matrix = r.field_gauss * C1;
        if (o.field_gauss <= 0)
            r.notes.push_back("F = the fitted radius " + fmt(radius) +
                              " G (give the local field strength to scale to it)");
    } else {
        Eigen::Matrix2d Q;
        Eigen::Vector2d centre;
        double rhs = 0;
        if (!halir_flusser(pts, Q, centre, rhs, why)) return fail(r, why);
        Eigen::MatrixXd rootx;
        double ratio = 0;
        if (!(rhs > 0) || !sqrtm_spd(Eigen::MatrixXd{Q / rhs}, rootx, ratio))
            return fail(r, "the fit is not an ellipse: drive full circles");
        const Eigen::Matrix2d root = rootx;
        r.offset = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
        r.axis_ratio = ratio;
        const double radius = std::sqrt(1.0 / std::abs(root.determinant()));
        r.field_gauss = o.field_gauss > 0 ? o.field_gauss : radius;
        r.matrix = Eigen::Matrix3d::Identity();
        r.matrix.topLeftCorner<2, 2>() = r.field_gauss * root;
        r.notes.push_back(
            "planar: x-y only; z is left alone (offset 0, scale 1): yaw-only data do not "
            "determine it");
        if (o.field_gauss <= 0)
            r.notes.push_back("F = the fitted horizontal radius " + fmt(radius) + " G");
        // The heading error removed: raw heading against corrected heading, round the ellipse.
        double mx = 0, s2 = 0;
        for (const auto& p : pts) {
            const Eigen::Vector3d q = r.apply(p);
            const Eigen::Vector2d raw = p.head<2>() - centre;
            double dh = std::atan2(raw.y(), raw.x()) - std::atan2(q.y(), q.x());
            dh = std::remainder(dh, 2 * std::numbers::pi);
            mx = std::max(mx, std::abs(dh));
            s2 += dh * dh;
        }
        r.heading_error_max_deg = mx * 180.0 / std::numbers::pi;
        r.heading_error_rms_deg =
            std::sqrt(s2 / static_cast<double>(pts.size())) * 180.0 / std::numbers::pi;
    }
    std::vector<Eigen::Vector3d> corrected;
    corrected.reserve(pts.size());
    for (const auto& p : pts)
        corrected.push_back(r.apply(p));
    magnitudes(corrected, o.planar, r.corrected_mean, r.corrected_std);
    // A calibrated field is a sphere to a few percent (the noise, and what the model leaves). A
    // still unit gives a cloud of noise around one direction, which an ellipsoid fits as a tiny
    // sphere centred on the field: every direction "covered", and nonsense.
    if (!(r.corrected_mean > 0) || r.corrected_std > kMaxCorrectedSpread * r.corrected_mean)
        return fail(
            r, "the samples do not trace an " + std::string(o.planar ? "ellipse" : "ellipsoid") +
                   ": corrected, " + (o.planar ? "|B_xy|" : "|B|") + " still spreads " +
                   fmt(r.corrected_mean > 0 ? 100 * r.corrected_std / r.corrected_mean : 100, 3) +
                   " % about its mean: the unit did not turn enough; a still unit's samples are "
                   "its noise "
                   "around one direction");
    r.coverage = o.planar ? coverage_planar(corrected) : coverage_3d(corrected);
    r.coverage_ok = r.coverage >= o.min_coverage;
    if (!r.coverage_ok)
        r.notes.push_back("coverage " + fmt(100 * r.coverage, 3) + " % of directions (" +
                          (o.planar ? "10-degree headings" : "equal-area cells") +
                          "): too few to trust the fit; turn the unit through more directions");
    if (progress) progress(1.0);
    return r;
}

std::string register23_command(const MagCalibration& c) {
    std::string v;
    char buf[32];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            std::snprintf(buf, sizeof buf, "%s%.6f", v.empty() ? "" : ",", c.matrix(i, j));
            v += buf;
        }
    for (int i = 0; i < 3; ++i) {
        std::snprintf(buf, sizeof buf, ",%.6f", c.offset(i));
        v += buf;
    }
    std::string cmd = protocol::encode_write_register(23, v);
    while (!cmd.empty() && (cmd.back() == '\n' || cmd.back() == '\r'))
        cmd.pop_back();
    return cmd;
}

nlohmann::json to_json(const MagCalibration& c) {
    nlohmann::json j;
    j["status"] = to_string(c.status);
    if (c.status != Status::Ok) {
        j["message"] = c.message;
        return j;
    }
    j["method"] = c.method;
    j["planar"] = c.planar;
    j["samples"] = c.samples;
    j["convention"] = "M' = C (M - B), Gauss (VN-100 register 23)";
    j["offset_gauss"] = {c.offset.x(), c.offset.y(), c.offset.z()};
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 3; ++i)
        rows.push_back({c.matrix(i, 0), c.matrix(i, 1), c.matrix(i, 2)});
    j["matrix"] = rows;
    j["field_gauss"] = c.field_gauss;
    j["quality"] = {{"raw_magnitude_mean_gauss", c.raw_mean},
                    {"raw_magnitude_std_gauss", c.raw_std},
                    {"corrected_magnitude_mean_gauss", c.corrected_mean},
                    {"corrected_magnitude_std_gauss", c.corrected_std},
                    {"corrected_magnitude_std_percent",
                     c.corrected_mean > 0 ? 100.0 * c.corrected_std / c.corrected_mean : 0.0},
                    {"axis_ratio", c.axis_ratio},
                    {"coverage", c.coverage},
                    {"coverage_ok", c.coverage_ok}};
    if (c.planar) {
        j["quality"]["heading_error_removed_max_deg"] = c.heading_error_max_deg;
        j["quality"]["heading_error_removed_rms_deg"] = c.heading_error_rms_deg;
    }
    j["notes"] = c.notes;
    j["register23"] = register23_command(c);
    protocol::Compensation reg;
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k)
            reg.c[static_cast<std::size_t>(3 * i + k)] = c.matrix(i, k);
        reg.b[static_cast<std::size_t>(i)] = c.offset(i);
    }
    j["registers"] = registers_json({{protocol::reg::MagCompensation, reg}});
    return j;
}

std::vector<Eigen::Vector3d> central_section(const MagCalibration& c, int ax, int ay, bool raw,
                                             int points) {
    std::vector<Eigen::Vector3d> out;
    if (ax < 0 || ax > 2 || ay < 0 || ay > 2 || ax == ay || points < 3) return out;
    const Eigen::Matrix3d inv = c.matrix.inverse();
    for (int i = 0; i <= points; ++i) {
        const double a = 2 * std::numbers::pi * i / points;
        Eigen::Vector3d u = Eigen::Vector3d::Zero();
        u[ax] = c.field_gauss * std::cos(a);
        u[ay] = c.field_gauss * std::sin(a);
        out.push_back(raw ? Eigen::Vector3d(inv * u + c.offset) : u);
    }
    return out;
}

std::string describe(const MagCalibration& c) {
    if (c.status != Status::Ok) return std::string("no calibration: ") + c.message;
    const char* what = c.planar ? "|B_xy|" : "|B|";
    std::string s = std::string(c.planar ? "planar (x-y) ellipse fit" : "3-D ellipsoid fit") +
                    " of " + std::to_string(c.samples) + " samples (" + c.method + ")\n";
    s += "  hard iron B (G): " + fmt(c.offset.x()) + ", " + fmt(c.offset.y()) + ", " +
         fmt(c.offset.z()) + "\n";
    s += "  soft iron C:\n";
    for (int i = 0; i < 3; ++i)
        s += "    " + fmt(c.matrix(i, 0), 6) + "  " + fmt(c.matrix(i, 1), 6) + "  " +
             fmt(c.matrix(i, 2), 6) + "\n";
    s += std::string("  ") + what + " raw " + fmt(c.raw_mean) + " +- " + fmt(c.raw_std) + " G (" +
         fmt(100 * c.raw_std / c.raw_mean, 3) + " %), corrected " + fmt(c.corrected_mean) + " +- " +
         fmt(c.corrected_std) + " G (" + fmt(100 * c.corrected_std / c.corrected_mean, 3) + " %)\n";
    s += "  axis ratio " + fmt(c.axis_ratio, 3) + ", coverage " + fmt(100 * c.coverage, 3) +
         " % (" + (c.coverage_ok ? "enough" : "too little to trust") + ")\n";
    if (c.planar)
        s += "  heading error removed: max " + fmt(c.heading_error_max_deg, 3) + " deg, RMS " +
             fmt(c.heading_error_rms_deg, 3) + " deg\n";
    for (const auto& n : c.notes)
        s += "  note: " + n + "\n";
    s += "  " + register23_command(c) + "\n";
    return s;
}

}  // namespace imuwb::calib
