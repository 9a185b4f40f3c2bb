#pragma once
// The report section of each calibration (issue 16, item 5): what was fitted, the numbers, the
// register commands, the quality measures and the notes, and a before/after figure:
//  - magnetometer: the raw and corrected field in three projections (x-y, x-z, y-z) with the fitted
//    ellipsoid's central sections and the corrected sphere, and |m| before and after per sample;
//  - bias against temperature: each axis' bin means with their standard errors and the fitted
//    polynomial over the calibrated range;
//  - accelerometer and gyro by static poses: each pose's |a| - g before and after, and each
//    rotation's gravity-direction error before and after.
// Written as PDF or HTML by extension (write_document), as `imuwb report` is.
#include <filesystem>
#include <span>

#include <Eigen/Core>
#include <QString>

#include "imuwb/calib/imu_static.hpp"
#include "imuwb/calib/magnetometer.hpp"
#include "imuwb/calib/temperature.hpp"
#include "imuwb/render/document.hpp"
#include "imuwb/render/report.hpp"  // write_document

namespace imuwb::render {

// `raw_gauss`: the samples the fit was made on (Gauss).
Document compose_mag_report(const calib::MagCalibration& c,
                            std::span<const Eigen::Vector3d> raw_gauss, const QString& source);
void append_mag_section(Document& doc, const calib::MagCalibration& c,
                        std::span<const Eigen::Vector3d> raw_gauss);
Document compose_temperature_report(const calib::TemperatureCalibration& c, const QString& source);
void append_temperature_section(Document& doc, const calib::TemperatureCalibration& c);

Document compose_imu_report(const calib::ImuCalibration& c, const QString& source);
void append_imu_section(Document& doc, const calib::ImuCalibration& c);

}  // namespace imuwb::render
