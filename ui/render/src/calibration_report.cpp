// Calibration report sections (calibration_report.hpp).
#include "imuwb/render/calibration_report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "imuwb/render/report.hpp"
#include "report_text.hpp"

namespace imuwb::render {
namespace {

using detail::q;

constexpr std::size_t kMaxScatterPoints = 1500;  // per series: a readable cloud, a small file

// Parameters with 4 significant digits (the report's rule), matrices with 6.
QString cal_num(double v, int digits = 4) {
    return format_number(v, digits);
}

// Every k-th point, so that at most kMaxScatterPoints remain.
template <class F>
LineSeries scatter(std::span<const Eigen::Vector3d> pts, int ax, int ay, F&& map,
                   const QString& name, QColor color) {
    LineSeries s;
    s.name = name;
    s.color = color;
    s.line = false;
    s.markers = true;
    const std::size_t step = std::max<std::size_t>(1, pts.size() / kMaxScatterPoints);
    for (std::size_t i = 0; i < pts.size(); i += step) {
        const Eigen::Vector3d p = map(pts[i]);
        s.x.push_back(p[ax]);
        s.y.push_back(p[ay]);
    }
    return s;
}

// The fitted ellipsoid's central section (raw) or the sphere (corrected) in the plane (ax, ay).
LineSeries section(const calib::MagCalibration& c, int ax, int ay, bool raw, const QString& name,
                   QColor color) {
    LineSeries s;
    s.name = name;
    s.color = color;
    s.width_pt = 1.0;
    for (const auto& p : calib::central_section(c, ax, ay, raw)) {
        s.x.push_back(p[ax]);
        s.y.push_back(p[ay]);
    }
    return s;
}

// The same span on both axes (a circle looks round), centred on the data.
void square_axes(Plot& p) {
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto& l : p.lines) {
        for (double v : l.x)
            if (std::isfinite(v)) xlo = std::min(xlo, v), xhi = std::max(xhi, v);
        for (double v : l.y)
            if (std::isfinite(v)) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
    }
    if (!(xhi >= xlo) || !(yhi >= ylo)) return;
    const double half = 0.55 * std::max({xhi - xlo, yhi - ylo, 1e-9});
    const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    p.x.min = cx - half;
    p.x.max = cx + half;
    p.y.min = cy - half;
    p.y.max = cy + half;
}

}  // namespace

void append_mag_section(Document& doc, const calib::MagCalibration& c,
                        std::span<const Eigen::Vector3d> raw) {
    doc.heading("Magnetometer hard and soft iron");
    if (c.status != Status::Ok) {
        doc.paragraph("No calibration: " + q(c.message));
        return;
    }
    doc.paragraph(q(std::string(c.planar ? "Planar (x-y) ellipse fit" : "3-D ellipsoid fit") +
                    " (" + c.method + ") of " + std::to_string(c.samples) +
                    " samples, in the VN-100's convention M' = C (M - B), Gauss (register 23)."));
    Table t;
    t.header = {"", "x", "y", "z"};
    t.rows.push_back(
        {"hard iron B (G)", cal_num(c.offset.x()), cal_num(c.offset.y()), cal_num(c.offset.z())});
    for (int i = 0; i < 3; ++i)
        t.rows.push_back({QString("soft iron C, row %1").arg(i + 1), cal_num(c.matrix(i, 0), 6),
                          cal_num(c.matrix(i, 1), 6), cal_num(c.matrix(i, 2), 6)});
    doc.table(t, "The calibration");
    Table qt;
    qt.header = {"measure", "before", "after"};
    const char* mag = c.planar ? "|B_xy|" : "|B|";
    qt.rows.push_back(
        {QString("%1 mean (G)").arg(mag), cal_num(c.raw_mean), cal_num(c.corrected_mean)});
    qt.rows.push_back(
        {QString("%1 spread (G)").arg(mag), cal_num(c.raw_std), cal_num(c.corrected_std)});
    qt.rows.push_back(
        {QString("%1 spread (%)").arg(mag),
         cal_num(c.raw_mean > 0 ? 100 * c.raw_std / c.raw_mean : 0, 3),
         cal_num(c.corrected_mean > 0 ? 100 * c.corrected_std / c.corrected_mean : 0, 3)});
    if (c.planar)
        qt.rows.push_back({"heading error removed (deg, max / RMS)",
                           cal_num(c.heading_error_max_deg, 3),
                           cal_num(c.heading_error_rms_deg, 3)});
    qt.rows.push_back({"axis ratio (shortest / longest)", cal_num(c.axis_ratio, 3), ""});
    qt.rows.push_back({"coverage of directions", cal_num(100 * c.coverage, 3) + " %",
                       c.coverage_ok ? "enough" : "too little to trust"});
    doc.table(qt, "How good it is");
    doc.paragraph("Register command: " + q(calib::register23_command(c)));
    for (const auto& n : c.notes)
        doc.paragraph("Note: " + q(n));

    const auto corrected = [&](const Eigen::Vector3d& p) { return c.apply(p); };
    const auto same = [](const Eigen::Vector3d& p) { return p; };
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    const char* names = "xyz";
    std::vector<Plot> before, after;
    for (const auto& pr : pairs) {
        const QString xl = QString("mag %1 (G)").arg(names[pr[0]]);
        const QString yl = QString("mag %1 (G)").arg(names[pr[1]]);
        Plot b;
        b.title = QString("raw %1-%2").arg(names[pr[0]]).arg(names[pr[1]]);
        b.x.label = xl;
        b.y.label = yl;
        b.lines.push_back(scatter(raw, pr[0], pr[1], same, "raw", QColor(150, 150, 150)));
        b.lines.push_back(section(c, pr[0], pr[1], true, "fit", QColor(200, 40, 40)));
        b.legend = &pr == &pairs[0];
        square_axes(b);
        before.push_back(b);
        Plot a;
        a.title = QString("corrected %1-%2").arg(names[pr[0]]).arg(names[pr[1]]);
        a.x.label = xl;
        a.y.label = yl;
        a.lines.push_back(scatter(raw, pr[0], pr[1], corrected, "corrected", series_color(0)));
        a.lines.push_back(section(c, pr[0], pr[1], false, "|B| = F", QColor(200, 40, 40)));
        a.legend = &pr == &pairs[0];
        square_axes(a);
        after.push_back(a);
    }
    doc.plots(before, 60, "Before: the raw field and the fitted ellipsoid's central sections");
    doc.plots(after, 60, "After: the corrected field and the sphere of radius F");
    Plot mags;
    mags.title = QString("%1 per sample").arg(mag);
    mags.x.label = "sample";
    mags.y.label = QString("%1 (G)").arg(mag);
    LineSeries rb, ra;
    rb.name = "before";
    rb.color = QColor(150, 150, 150);
    ra.name = "after";
    ra.color = series_color(0);
    const std::size_t step = std::max<std::size_t>(1, raw.size() / 3000);
    for (std::size_t i = 0; i < raw.size(); i += step) {
        const Eigen::Vector3d a = c.apply(raw[i]);
        rb.x.push_back(static_cast<double>(i));
        ra.x.push_back(static_cast<double>(i));
        rb.y.push_back(c.planar ? std::hypot(raw[i].x(), raw[i].y()) : raw[i].norm());
        ra.y.push_back(c.planar ? std::hypot(a.x(), a.y()) : a.norm());
    }
    mags.lines = {rb, ra};
    doc.plots({mags}, 55, "The field's magnitude before and after: a constant is the goal");
}

Document compose_mag_report(const calib::MagCalibration& c, std::span<const Eigen::Vector3d> raw,
                            const QString& source) {
    Document doc;
    doc.title = "Magnetometer calibration: " + source;
    doc.subtitle = "IMU Workbench " IMUWB_VERSION;
    append_mag_section(doc, c, raw);
    return doc;
}

void append_temperature_section(Document& doc, const calib::TemperatureCalibration& c) {
    doc.heading("Bias against temperature");
    if (c.status != Status::Ok) {
        doc.paragraph("No calibration: " + q(c.message));
        return;
    }
    doc.paragraph(QString("%1 samples over %2 s, %3 to %4 degC; %5 bins; order chosen by nested "
                          "F-tests at %6 %%. bias(T) = sum c_k (T - %7)^k, T held within the "
                          "calibrated range; the unit's registers have no temperature term, so "
                          "this model is applied on the host.")
                      .arg(c.samples)
                      .arg(cal_num(c.duration_s, 4))
                      .arg(cal_num(c.t_min, 4))
                      .arg(cal_num(c.t_max, 4))
                      .arg(c.bins_used)
                      .arg(cal_num(100 * c.alpha, 2))
                      .arg(cal_num(c.t_ref, 4)));
    Table t;
    t.header = {"channel",   "order",         "slope at T_ref", "+-",
                "unit/degC", "spread before", "spread after"};
    t.left_columns = {0, 4};
    for (const auto& ch : c.channels)
        t.rows.push_back({q(ch.name), QString::number(ch.order), cal_num(ch.slope),
                          cal_num(ch.slope_sigma, 2), q(ch.unit) + "/degC",
                          cal_num(ch.rms_before, 3), cal_num(ch.rms_after, 3)});
    doc.table(t, "Each axis");
    for (const auto& n : c.notes)
        doc.paragraph("Note: " + q(n));
    std::vector<Plot> row;
    for (std::size_t k = 0; k < c.channels.size(); ++k) {
        const auto& ch = c.channels[k];
        Plot p;
        p.title = q(ch.name) + QString(" (order %1)").arg(ch.order);
        p.x.label = "temperature (degC)";
        p.y.label = q(ch.unit);
        p.legend = false;
        LineSeries b;
        b.color = series_color(k % 3);
        b.line = false;
        b.markers = true;
        for (const auto& bin : ch.bins) {
            b.x.push_back(bin.t_degc);
            b.y.push_back(bin.mean);
            b.lo.push_back(bin.mean - bin.std_error);
            b.hi.push_back(bin.mean + bin.std_error);
        }
        LineSeries f;
        f.color = QColor(200, 40, 40);
        f.width_pt = 1.0;
        for (int i = 0; i <= 60; ++i) {
            const double temp = ch.t_min + (ch.t_max - ch.t_min) * i / 60.0;
            f.x.push_back(temp);
            f.y.push_back(calib::evaluate(ch, temp));
        }
        p.lines = {b, f};
        row.push_back(p);
        if (row.size() == 3 || k + 1 == c.channels.size()) {
            doc.plots(row, 55,
                      row.size() == c.channels.size() || k < 3
                          ? "Bin means (+- their standard errors) and the fitted bias"
                          : QString());
            row.clear();
        }
    }
}

Document compose_temperature_report(const calib::TemperatureCalibration& c, const QString& source) {
    Document doc;
    doc.title = "Temperature calibration: " + source;
    doc.subtitle = "IMU Workbench " IMUWB_VERSION;
    append_temperature_section(doc, c);
    return doc;
}

void append_imu_section(Document& doc, const calib::ImuCalibration& c) {
    doc.heading("Accelerometer and gyro by static poses");
    if (c.status != Status::Ok) {
        doc.paragraph("No calibration: " + q(c.message));
        return;
    }
    doc.paragraph(QString("The imu_tk method (Tedaldi et al. 2014): %1 static poses found at "
                          "threshold multiplier k = %2; the accelerometer fitted to g = %3 m/s^2 "
                          "(%4), the gyro to the rotations between the poses. Calibrated = "
                          "C (raw - B), C = T K (registers 25 and 84).")
                      .arg(c.poses.size())
                      .arg(c.k)
                      .arg(cal_num(c.gravity, 7))
                      .arg(q(c.gravity_source)));
    const auto triad = [&](const calib::TriadCalibration& t, const QString& what,
                           const QString& unit) {
        Table tb;
        tb.header = {"", "x", "y", "z"};
        tb.rows.push_back(
            {"scale K", cal_num(t.K(0, 0), 6), cal_num(t.K(1, 1), 6), cal_num(t.K(2, 2), 6)});
        tb.rows.push_back({"bias B (" + unit + ")", cal_num(t.bias.x()), cal_num(t.bias.y()),
                           cal_num(t.bias.z())});
        for (int i = 0; i < 3; ++i)
            tb.rows.push_back({QString("C = T K, row %1").arg(i + 1), cal_num(t.C(i, 0), 6),
                               cal_num(t.C(i, 1), 6), cal_num(t.C(i, 2), 6)});
        doc.table(tb, what);
    };
    triad(c.accel, "Accelerometer (register 25)", "m/s^2");
    if (c.gyro_fitted) triad(c.gyro, "Gyro (register 84)", "rad/s");
    Table qt;
    qt.header = {"measure", "before", "after"};
    qt.rows.push_back({"|a| - g RMS over the poses (m/s^2)", cal_num(c.accel_rms_before),
                       cal_num(c.accel_rms_after)});
    qt.rows.push_back({"spread of |a| (%)", cal_num(100 * c.magnitude_rel_std_before, 3),
                       cal_num(100 * c.magnitude_rel_std_after, 3)});
    if (c.gyro_fitted)
        qt.rows.push_back({"gravity direction after each rotation, RMS error (deg)",
                           cal_num(c.gyro_rms_before_deg, 3), cal_num(c.gyro_rms_after_deg, 3)});
    doc.table(qt, "How good it is");
    const std::string r25 = calib::register25_command(c), r84 = calib::register84_command(c);
    doc.paragraph("Register commands: " + q(r25) + (r84.empty() ? QString() : "  " + q(r84)));
    for (const auto& n : c.notes)
        doc.paragraph("Note: " + q(n));
    Plot poses;
    poses.title = "each pose: g - |a| after calibration";
    poses.x.label = "pose";
    poses.y.label = "m/s^2";
    poses.legend = false;
    LineSeries pr;
    pr.color = series_color(0);
    pr.line = false;
    pr.markers = true;
    for (std::size_t i = 0; i < c.poses.size(); ++i) {
        pr.x.push_back(static_cast<double>(i + 1));
        pr.y.push_back(c.poses[i].mean_residual);
        pr.lo.push_back(c.poses[i].mean_residual - c.poses[i].rms_residual);
        pr.hi.push_back(c.poses[i].mean_residual + c.poses[i].rms_residual);
    }
    poses.lines = {pr};
    std::vector<Plot> row{poses};
    if (c.gyro_fitted && !c.gyro_pairs.empty()) {
        Plot g;
        g.title = "each rotation: gravity direction error";
        g.x.label = "rotation (from pose)";
        g.y.label = "deg";
        g.y.scale = AxisScale::Log;
        LineSeries b, a;
        b.name = "before";
        b.color = QColor(150, 150, 150);
        a.name = "after";
        a.color = series_color(0);
        for (auto* s : {&b, &a}) {
            s->line = false;
            s->markers = true;
        }
        for (const auto& p : c.gyro_pairs) {
            b.x.push_back(static_cast<double>(p.pose + 1));
            a.x.push_back(static_cast<double>(p.pose + 1));
            b.y.push_back(std::max(p.error_before_deg, 1e-4));
            a.y.push_back(std::max(p.error_after_deg, 1e-4));
        }
        g.lines = {b, a};
        row.push_back(g);
    }
    doc.plots(row, 60, "Before and after: the residual of every pose and every rotation");
}

Document compose_imu_report(const calib::ImuCalibration& c, const QString& source) {
    Document doc;
    doc.title = "Accelerometer and gyro calibration: " + source;
    doc.subtitle = "IMU Workbench " IMUWB_VERSION;
    append_imu_section(doc, c);
    return doc;
}

}  // namespace imuwb::render
