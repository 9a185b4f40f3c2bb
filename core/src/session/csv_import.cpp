// CSV / numeric text import (csv.hpp).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "csv_rows.hpp"
#include "csv_tokenize.hpp"
#include "file_util.hpp"
#include "imuwb/common/huge_pages.hpp"
#include "imuwb/protocol/number.hpp"
#include "imuwb/session/builder.hpp"
#include "imuwb/session/csv.hpp"
#include "imuwb/session/decode.hpp"
#include "imuwb/session/raw.hpp"

namespace imuwb::session {

using csvdetail::lower;

namespace {

// Time column preference: exact names first, then patterns.
int time_rank(const std::string& n) {
    static const char* exact[] = {"time_s",  "time",    "%time", "timestamp", "t",     "time_ns",
                                  "time_us", "time_ms", "stamp", "seconds",   "ros_t", "bag_t"};
    for (std::size_t i = 0; i < std::size(exact); ++i)
        if (n == exact[i]) return static_cast<int>(i);
    if (n.ends_with("header.stamp") || n.ends_with("header_stamp")) return 20;
    if (n.find("time") != std::string::npos || n.find("stamp") != std::string::npos) return 30;
    return -1;
}

TimeUnit unit_from_name(const std::string& n) {
    if (n == "%time" || n.ends_with("_ns") || n.ends_with("stamp") || n.ends_with("(ns)"))
        return TimeUnit::Nanoseconds;
    if (n.ends_with("_us") || n.ends_with("(us)")) return TimeUnit::Microseconds;
    if (n.ends_with("_ms") || n.ends_with("(ms)")) return TimeUnit::Milliseconds;
    return TimeUnit::Auto;
}

double unit_scale(TimeUnit u) {
    switch (u) {
        case TimeUnit::Milliseconds:
            return 1e-3;
        case TimeUnit::Microseconds:
            return 1e-6;
        case TimeUnit::Nanoseconds:
            return 1e-9;
        default:
            return 1.0;
    }
}

double median_abs(const std::vector<double>& v) {
    std::vector<double> a;
    a.reserve(v.size());
    for (double x : v)
        if (std::isfinite(x)) a.push_back(std::fabs(x));
    if (a.empty()) return 0.0;
    auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
    std::nth_element(a.begin(), mid, a.end());
    return *mid;
}

}  // namespace

const char* to_string(TimeUnit u) noexcept {
    switch (u) {
        case TimeUnit::Auto:
            return "auto";
        case TimeUnit::Seconds:
            return "s";
        case TimeUnit::Milliseconds:
            return "ms";
        case TimeUnit::Microseconds:
            return "us";
        case TimeUnit::Nanoseconds:
            return "ns";
    }
    return "auto";
}

bool parse_time_unit(std::string_view t, TimeUnit& out) noexcept {
    if (t == "auto")
        out = TimeUnit::Auto;
    else if (t == "s")
        out = TimeUnit::Seconds;
    else if (t == "ms")
        out = TimeUnit::Milliseconds;
    else if (t == "us")
        out = TimeUnit::Microseconds;
    else if (t == "ns")
        out = TimeUnit::Nanoseconds;
    else
        return false;
    return true;
}

std::string guess_channel(std::string_view column_name) {
    std::string n = lower(column_name);
    // Drop a unit suffix: "acc_x (m/s^2)", "gyro_x[rad/s]".
    if (auto p = n.find_first_of(" (["); p != std::string::npos && p > 0) n.resize(p);
    if (n.starts_with("field.")) n.erase(0, 6);
    for (auto& c : n)
        if (c == '.' || c == '-') c = '_';
    if (n == "yaw" || n == "heading") return "yaw";
    if (n == "pitch" || n == "roll") return n;
    if (n == "temperature" || n == "temp" || n.ends_with("temperature_temperature"))
        return "temperature";
    if (n == "pressure" || n == "pres" || n.ends_with("fluid_pressure")) return "pressure";
    if (n.size() < 2) return "";
    const char axis = n.back();
    if (axis != 'x' && axis != 'y' && axis != 'z' && axis != 'w') return "";
    std::string base = n.substr(0, n.size() - 1);
    while (!base.empty() && base.back() == '_')
        base.pop_back();
    // ROS message paths: keep the last meaningful component.
    for (const char* pre : {"imu_", "mag_field_", "magfield_"}) {
        if (base.starts_with(pre) && base.size() > std::strlen(pre))
            base.erase(0, std::strlen(pre));
    }
    std::string kind;
    if (base.ends_with("angular_velocity") || base == "gyro" || base == "gyr" ||
        base == "gyroscope" || base == "angular_rate" || base == "omega" || base == "w" ||
        base == "g" || base == "rate")
        kind = "gyro";
    else if (base.ends_with("linear_acceleration") || base == "accel" || base == "acc" ||
             base == "accelerometer" || base == "a" || base == "acceleration")
        kind = "accel";
    else if (base.ends_with("magnetic_field") || base == "mag" || base == "magnetometer" ||
             base == "m" || base == "b")
        kind = "mag";
    else if (base.ends_with("orientation") || base == "quat" || base == "q" || base == "quaternion")
        kind = "quat";
    if (kind.empty()) return "";
    if (axis == 'w' && kind != "quat") return "";
    return kind + "_" + axis;
}

namespace csvdetail {

LoadResult build_session(csvdetail::RowReader& rr, const std::string& source, const CsvOptions& opt,
                         LoadReport& report) {
    using csvdetail::Column;
    if (!rr.started()) return load_error(source + ": no data rows (empty file or only comments)");
    const std::uint64_t rows = rr.rows();
    if (rows == 0) return load_error(source + ": no readable data rows");
    std::vector<Column>& cols = rr.columns();
    const std::size_t ncol = cols.size();
    const bool header = rr.header();
    const char delim = rr.delimiter();
    const std::ptrdiff_t raw_col = rr.raw_column();
    std::vector<std::string>& raw_cells = rr.raw_cells();
    auto warn = [&](std::string w) { rr.warn(std::move(w)); };

    // Channel mapping: explicit map, then guesses.
    for (auto& c : cols) {
        auto it = opt.column_map.find(c.file_name);
        c.channel = it != opt.column_map.end() ? it->second : guess_channel(c.file_name);
    }
    for (const auto& entry : opt.column_map) {
        const std::string& from = entry.first;  // (clang 14 cannot capture structured bindings)
        if (std::none_of(cols.begin(), cols.end(),
                         [&](const Column& c) { return c.file_name == from; }))
            report.warnings.push_back(source + ": column map names '" + from +
                                      "', which the file does not have");
    }

    // Time column.
    std::ptrdiff_t tcol = -1;
    if (opt.time_column == "-") {
        tcol = -1;
    } else if (!opt.time_column.empty()) {
        for (std::size_t c = 0; c < ncol; ++c)
            if (cols[c].file_name == opt.time_column) tcol = static_cast<std::ptrdiff_t>(c);
        if (tcol < 0 || !cols[static_cast<std::size_t>(tcol)].numeric)
            return load_error(source + ": time column '" + opt.time_column +
                              "' not found or not numeric");
    } else {
        int best = 1000;
        for (std::size_t c = 0; c < ncol; ++c) {
            if (!cols[c].numeric || !cols[c].channel.empty()) continue;
            const int r = header ? time_rank(lower(cols[c].file_name)) : (c == 0 ? 50 : -1);
            if (r >= 0 && r < best) {
                best = r;
                tcol = static_cast<std::ptrdiff_t>(c);
            }
        }
        if (!header && tcol == 0) {
            // A headerless first column is time only when other columns exist and it increases
            // at (nearly) every step; a lone column of numbers is data (regression: a single
            // column of white noise was taken for time).
            const auto& v = cols[0].values;
            std::size_t backwards = 0;
            for (std::size_t i = 1; i < v.size(); ++i)
                backwards += v[i] < v[i - 1] ? 1 : 0;
            if (ncol < 2 || v.size() < 2 || !(v.back() > v.front()) || backwards * 100 > v.size())
                tcol = -1;
        }
    }

    std::vector<double> t;
    t.reserve(rows);
    advise_huge_pages(t.data(), t.capacity() * sizeof(double));
    t.resize(rows);
    double nominal_hz = 0.0;  // the rate of a time base made here (none measured)
    if (tcol >= 0) {
        Column& tc = cols[static_cast<std::size_t>(tcol)];
        const std::string lname = lower(tc.file_name);
        TimeUnit unit = opt.time_unit != TimeUnit::Auto ? opt.time_unit : unit_from_name(lname);
        const double t0 = tc.values.front();
        if (unit == TimeUnit::Auto) {
            if (std::fabs(t0) >= 1e8) {  // absolute (epoch) time: by magnitude
                const double a = std::fabs(t0);
                unit = a < 1e11   ? TimeUnit::Seconds
                       : a < 1e14 ? TimeUnit::Milliseconds
                       : a < 1e17 ? TimeUnit::Microseconds
                                  : TimeUnit::Nanoseconds;
            } else {  // relative time: by the median step
                std::vector<double> d;
                for (std::size_t i = 1; i < tc.values.size(); ++i)
                    d.push_back(tc.values[i] - tc.values[i - 1]);
                const double m = median_abs(d);
                unit = m <= 2     ? TimeUnit::Seconds
                       : m <= 2e3 ? TimeUnit::Milliseconds
                       : m <= 2e6 ? TimeUnit::Microseconds
                                  : TimeUnit::Nanoseconds;
            }
        }
        const double k = unit_scale(unit);
        for (std::size_t i = 0; i < rows; ++i)
            t[i] = (tc.values[i] - t0) * k;
        report.clock = "file-time-column";
        report.warnings.push_back(source + ": time from column '" + tc.file_name + "' in " +
                                  to_string(unit));
        tc.channel = "-";
    } else {
        const double rate = opt.rate_hz > 0 ? opt.rate_hz : kDefaultVectorNavRateHz;
        for (std::size_t i = 0; i < rows; ++i)
            t[i] = static_cast<double>(i) / rate;
        nominal_hz = rate;
        report.clock = opt.rate_hz > 0 ? "given-rate" : "assumed-rate";
        if (opt.rate_hz <= 0)
            report.warnings.push_back(source +
                                      ": no time column; assumed the VN-100 default rate of 40 Hz");
    }

    SessionBuilder b;
    if (nominal_hz > 0) b.set_made_time_base(nominal_hz);
    if (raw_col >= 0 && opt.use_raw_column) {
        std::vector<std::string> ignored;
        for (const auto& c : cols)
            if (c.numeric && c.channel != "-" && !c.channel.empty()) ignored.push_back(c.file_name);
        std::string list;
        for (const auto& n : ignored)
            list += (list.empty() ? "" : ", ") + n;
        report.warnings.push_back(
            source + ": column '" + cols[static_cast<std::size_t>(raw_col)].file_name +
            "' holds the sensor's own lines: used as the truth" +
            (list.empty() ? std::string() : "; derived columns ignored: " + list));
        b.reserve(rows);
        protocol::Sample s;
        std::string why;
        for (std::size_t i = 0; i < rows; ++i) {
            if (decode_frame(raw_cells[i], s, why) == FrameKind::Sample) {
                b.add(t[i], s);
                ++report.lines_good;
            } else {
                ++report.lines_bad;
                warn(source + ": data row " + std::to_string(i + 1) + ": raw line: " + why);
            }
        }
    } else {
        // Unit checks of mapped columns.
        std::vector<std::string> names(ncol);
        std::vector<double> scale(ncol, 1.0);
        bool have_ypr = false, have_quat = false;
        for (std::size_t c = 0; c < ncol; ++c) {
            Column& col = cols[c];
            if (!col.numeric || col.channel == "-") continue;
            names[c] = col.channel.empty() ? col.file_name : col.channel;
            if (col.channel.starts_with("mag_")) {
                const double m = median_abs(col.values);
                const double k = m > 1000 ? 1e-9 : m > 1 ? 1e-6 : m > 2e-3 ? 1e-4 : 1.0;
                if (k != 1.0) {
                    scale[c] = k;
                    report.warnings.push_back(source + ": column '" + col.file_name + "' read as " +
                                              (k == 1e-9   ? "nT"
                                               : k == 1e-6 ? "uT"
                                                           : "Gauss") +
                                              " by magnitude and converted to tesla");
                }
            }
            if (col.channel == "yaw" || col.channel == "pitch" || col.channel == "roll") {
                have_ypr = true;
                double mx = 0;
                for (double v : col.values)
                    if (std::isfinite(v)) mx = std::max(mx, std::fabs(v));
                if (mx > 2 * std::numbers::pi + 0.01) {
                    scale[c] = std::numbers::pi / 180.0;
                    report.warnings.push_back(
                        source + ": column '" + col.file_name +
                        "' exceeds 2 pi: read as degrees and converted to rad");
                }
            }
            if (col.channel.starts_with("quat_")) have_quat = true;
        }
        std::ptrdiff_t q[4] = {-1, -1, -1, -1};
        for (std::size_t c = 0; c < ncol; ++c) {
            const char* qn[4] = {"quat_w", "quat_x", "quat_y", "quat_z"};
            for (int k = 0; k < 4; ++k)
                if (cols[c].channel == qn[k] && cols[c].numeric)
                    q[k] = static_cast<std::ptrdiff_t>(c);
        }
        const bool quat_to_ypr =
            have_quat && !have_ypr && q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[3] >= 0;
        // Column by column: each file column is scaled in place and moved into the session,
        // so the numbers are held once (no row-by-row copy). Channels in file order, then the
        // angles derived from a quaternion.
        std::vector<double> yaw, pitch, roll;
        if (quat_to_ypr) {
            yaw.resize(rows);
            pitch.resize(rows);
            roll.resize(rows);
            auto qv = [&](int k, std::size_t i) {
                return cols[static_cast<std::size_t>(q[k])].values[i];
            };
            for (std::size_t i = 0; i < rows; ++i) {
                const Eigen::Quaterniond qq(qv(0, i), qv(1, i), qv(2, i), qv(3, i));
                const Eigen::Vector3d ypr = protocol::ypr_from_quat(qq.normalized());
                yaw[i] = ypr.x();
                pitch[i] = ypr.y();
                roll[i] = ypr.z();
            }
        }
        b.set_times(std::move(t));
        for (std::size_t c = 0; c < ncol; ++c) {
            if (names[c].empty()) continue;
            auto& v = cols[c].values;
            if (scale[c] != 1.0)
                for (double& x : v)
                    x *= scale[c];
            b.add_column(names[c], std::move(v));
        }
        if (quat_to_ypr) {
            b.add_column("yaw", std::move(yaw));
            b.add_column("pitch", std::move(pitch));
            b.add_column("roll", std::move(roll));
        }
        report.lines_good = rows;
        for (const auto& c : cols)
            if (!c.numeric && static_cast<std::ptrdiff_t>(&c - cols.data()) != raw_col)
                report.warnings.push_back(source + ": text column '" + c.file_name + "' ignored");
    }
    rr.finish_warnings();
    if (!report_progress(opt.progress, 0.95)) return load_cancelled();

    LoadResult r;
    r.session = b.finish(std::move(report));
    Session& s = r.session;
    // Columns that are empty in every row (e.g. absent channels of an export) are dropped.
    std::erase_if(s.channels, [](const Channel& c) {
        return std::none_of(c.values.begin(), c.values.end(),
                            [](double v) { return !std::isnan(v); });
    });
    if (tcol < 0 && opt.rate_hz > 0) s.rate_hz = opt.rate_hz;
    s.source_path = source;
    s.metadata["csv"] = {
        {"delimiter", std::string(1, delim)},
        {"header", header},
        {"time_column", tcol >= 0 ? cols[static_cast<std::size_t>(tcol)].file_name : ""},
        {"raw_column", raw_col >= 0 ? cols[static_cast<std::size_t>(raw_col)].file_name : ""},
        {"parts", rr.parts()}};
    return r;
}

}  // namespace csvdetail

LoadResult load_csv_text(std::string_view text, const std::string& source, const CsvOptions& opt) {
    LoadReport report;
    report.loader = "csv";
    csvdetail::RowReader rr(source, opt, report);
    std::size_t pos = 0;
    std::uint64_t no = 0, since = 0;
    while (pos < text.size()) {
        std::size_t e = text.find('\n', pos);
        if (e == std::string_view::npos) e = text.size();
        if (!rr.line(text.substr(pos, e - pos), ++no)) return load_error(rr.error());
        pos = e + 1;
        if (++since >= 8192) {
            since = 0;
            if (!report_progress(opt.progress,
                                 0.8 * static_cast<double>(pos) / static_cast<double>(text.size())))
                return load_cancelled();
        }
    }
    return csvdetail::build_session(rr, source, opt, report);
}

}  // namespace imuwb::session
