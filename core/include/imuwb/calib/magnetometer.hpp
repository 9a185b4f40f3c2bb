#pragma once
// Magnetometer hard- and soft-iron calibration (sensor-calibration.md section 2), in the
// VN-100's convention (register 23, Gauss): M' = C (M - B).
//  - 3-D: Li & Griffiths' ellipsoid-specific fit (k = 4) for rotations in every direction;
//    B = -M^-1 n, C = F / sqrt(n^T M^-1 n - d) * sqrtm(M) (the symmetric root: no added rotation).
//  - Planar (driving in circles, yawing only): Halir & Flusser's ellipse-specific fit of x-y; the
//    vertical axis is left alone (offset 0, scale 1) and the result says so, because yaw-only data
//    do not determine it (the shared circle and square drives put the z offset 0.18 G apart).
// F, the corrected field's magnitude: the local field strength when given, else the fitted
// radius (the corrected data keep their physical scale). Every fit says how good it is: |B|
// (or |B_xy|) mean and spread before and after, the axis ratio, a coverage measure with a
// verdict, and for planar data the heading error the calibration removes.
#include <array>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "imuwb/common/progress.hpp"

namespace imuwb::calib {

struct MagFitOptions {
    bool planar = false;
    double field_gauss = 0.0;   // F; 0: the fitted radius
    double min_coverage = 0.5;  // below: the fit is reported, with "do not trust"
};

struct MagCalibration {
    Status status = Status::Ok;
    std::string message;  // why, when status != Ok
    std::string method;   // "li-griffiths-3d" or "halir-flusser-planar"
    bool planar = false;
    std::size_t samples = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();      // B, Gauss
    Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // C
    double field_gauss = 0.0;                              // F, the corrected magnitude
    // Quality. Magnitudes are |m| (3-D) or |m_xy| (planar), Gauss.
    double raw_mean = 0.0, raw_std = 0.0;
    double corrected_mean = 0.0, corrected_std = 0.0;
    double axis_ratio = 0.0;  // shortest / longest semi-axis of the fitted ellipsoid (ellipse)
    double coverage = 0.0;    // fraction of direction cells holding samples (0..1)
    bool coverage_ok = false;
    double heading_error_max_deg = 0.0;  // planar: what the calibration removes (max, RMS)
    double heading_error_rms_deg = 0.0;
    std::vector<std::string> notes;

    // M' = C (M - B) for one sample (Gauss).
    Eigen::Vector3d apply(const Eigen::Vector3d& m) const { return matrix * (m - offset); }
};

// `m` in Gauss, one row per sample (NaN rows skipped). Status::Error with a reason when there are
// too few samples or the fit is not an ellipsoid (ellipse); Status::Cancelled from `progress`.
MagCalibration fit_magnetometer(std::span<const Eigen::Vector3d> m, const MagFitOptions& options,
                                const ProgressFn& progress = {});

// "$VNWRG,23,C11,C12,C13,C21,C22,C23,C31,C32,C33,B1,B2,B3*XX" (the unit's field order).
std::string register23_command(const MagCalibration& c);
// {method, planar, samples, offset_gauss, matrix, field_gauss, quality {...}, notes, register23}
nlohmann::json to_json(const MagCalibration& c);
// Several lines for people (CLI, report).
std::string describe(const MagCalibration& c);
// The circle |m'| = F in the plane of axes (ax, ay) of the corrected frame, `points` + 1 points
// (closed). raw: mapped back to raw coordinates (C^-1 m' + B): the fitted ellipsoid's section
// through its centre (for planar data, the fitted ellipse). For the GUI's and the report's plots.
std::vector<Eigen::Vector3d> central_section(const MagCalibration& c, int ax, int ay, bool raw,
                                             int points = 120);

}  // namespace imuwb::calib
