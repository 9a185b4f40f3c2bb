// Outputs of the static-pose calibration (imu_static.hpp): VN-100 registers 25 and 84, imu_tk's
// text layout, JSON and a description for people.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <Eigen/Core>

#include "imuwb/calib/imu_static.hpp"
#include "imuwb/calib/registers.hpp"
#include "imuwb/protocol/commands.hpp"
#include "text.hpp"

namespace imuwb::calib {
namespace {

using detail::fmt;

// "$VNWRG,<id>,C00,...,C22,B0,B1,B2*XX", every value "%.6f" as VectorNav's libraries write them.
std::string compensation_command(int id, const TriadCalibration& t) {
    std::string v;
    char buf[48];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            std::snprintf(buf, sizeof buf, "%s%.6f", v.empty() ? "" : ",", t.C(i, j));
            v += buf;
        }
    for (int i = 0; i < 3; ++i) {
        std::snprintf(buf, sizeof buf, ",%.6f", t.bias(i));
        v += buf;
    }
    std::string cmd = protocol::encode_write_register(id, v);
    while (!cmd.empty() && (cmd.back() == '\n' || cmd.back() == '\r'))
        cmd.pop_back();
    return cmd;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
    return {v.x(), v.y(), v.z()};
}

nlohmann::json mat(const Eigen::Matrix3d& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 3; ++i)
        rows.push_back({m(i, 0), m(i, 1), m(i, 2)});
    return rows;
}

// imu_tk's parameter names, from T = [[1, -yz, zy], [xz, 1, -zx], [-xy, yx, 1]].
nlohmann::json misalignment(const Eigen::Matrix3d& T, bool general) {
    nlohmann::json j = {{"yz", -T(0, 1)}, {"zy", T(0, 2)}, {"zx", -T(1, 2)}};
    if (general) {
        j["xz"] = T(1, 0);
        j["xy"] = -T(2, 0);
        j["yx"] = T(2, 1);
    }
    return j;
}

nlohmann::json triad_json(const TriadCalibration& t, bool general) {
    return {{"T", mat(t.T)},       {"K", mat(t.K)},
            {"C", mat(t.C)},       {"scale", vec(t.scale())},
            {"bias", vec(t.bias)}, {"misalignment", misalignment(t.T, general)}};
}

std::string triad_line(const TriadCalibration& t, bool general) {
    std::string s = "scale " + fmt(t.K(0, 0), 6) + ", " + fmt(t.K(1, 1), 6) + ", " +
                    fmt(t.K(2, 2), 6) + "; bias " + fmt(t.bias.x(), 6) + ", " + fmt(t.bias.y(), 6) +
                    ", " + fmt(t.bias.z(), 6) + "; misalignment yz " + fmt(-t.T(0, 1), 3) +
                    ", zy " + fmt(t.T(0, 2), 3) + ", zx " + fmt(-t.T(1, 2), 3);
    if (general)
        s += ", xz " + fmt(t.T(1, 0), 3) + ", xy " + fmt(-t.T(2, 0), 3) + ", yx " +
             fmt(t.T(2, 1), 3);
    return s;
}

}  // namespace

std::string register25_command(const ImuCalibration& c) {
    if (c.status != Status::Ok) return {};
    return compensation_command(25, c.accel);
}

std::string register84_command(const ImuCalibration& c) {
    if (c.status != Status::Ok || !c.gyro_fitted) return {};
    return compensation_command(84, c.gyro);
}

std::string imu_tk_calib_text(const TriadCalibration& t, int precision) {
    std::ostringstream ss;
    ss << std::setprecision(precision) << t.T << "\n\n" << t.K << "\n\n" << t.bias << "\n\n";
    return ss.str();
}

nlohmann::json to_json(const ImuCalibration& c) {
    nlohmann::json j;
    j["status"] = to_string(c.status);
    if (c.status != Status::Ok) {
        j["message"] = c.message;
        return j;
    }
    j["method"] = "imu-tk-static-poses";
    j["convention"] =
        "X' = C (X - B), C = T K; accel T upper triangular (body frame = accel frame), gyro T "
        "general (imu_tk's CalibratedTriad_); VN-100 registers 25 (B m/s^2) and 84 (B rad/s)";
    j["samples"] = c.samples;
    j["skipped_rows"] = c.skipped_rows;
    j["gravity"] = c.gravity;
    j["gravity_source"] = c.gravity_source;
    j["detection"] = {{"window", c.window},
                      {"init_variance_norm", c.init_variance_norm},
                      {"k", c.k},
                      {"threshold", c.threshold}};
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& t : c.trials) {
        nlohmann::json tj = {{"k", t.k}, {"poses", t.poses}, {"iterations", t.iterations}};
        tj["cost"] = std::isfinite(t.cost) ? nlohmann::json(t.cost) : nlohmann::json(nullptr);
        trials.push_back(tj);
    }
    j["detection"]["trials"] = trials;
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& p : c.poses)
        poses.push_back({{"first", p.interval.first},
                         {"last", p.interval.last},
                         {"t_first", p.t_first},
                         {"t_last", p.t_last},
                         {"mean_calibrated", vec(p.mean_calibrated)},
                         {"mean_residual", p.mean_residual},
                         {"rms_residual", p.rms_residual}});
    j["poses"] = poses;
    j["accel"] = triad_json(c.accel, false);
    j["accel"]["cost"] = c.accel_cost;
    j["accel"]["iterations"] = c.accel_iterations;
    j["accel"]["residuals"] = c.accel_residuals;
    j["accel"]["quality"] = {{"magnitude_error_rms_before", c.accel_rms_before},
                             {"magnitude_error_rms_after", c.accel_rms_after},
                             {"magnitude_rel_std_before", c.magnitude_rel_std_before},
                             {"magnitude_rel_std_after", c.magnitude_rel_std_after}};
    j["accel"]["sigma"] = c.accel_sigma;
    j["accel"]["register25"] = register25_command(c);
    j["accel"]["imu_tk"] = imu_tk_calib_text(c.accel);
    j["gyro_fitted"] = c.gyro_fitted;
    if (c.gyro_fitted) {
        j["gyro"] = triad_json(c.gyro, true);
        j["gyro"]["cost"] = c.gyro_cost;
        j["gyro"]["iterations"] = c.gyro_iterations;
        j["gyro"]["quality"] = {{"error_rms_before_deg", c.gyro_rms_before_deg},
                                {"error_rms_after_deg", c.gyro_rms_after_deg}};
        nlohmann::json pairs = nlohmann::json::array();
        for (const auto& p : c.gyro_pairs)
            pairs.push_back({{"pose", p.pose},
                             {"rotation_deg", p.rotation_deg},
                             {"error_before_deg", p.error_before_deg},
                             {"error_after_deg", p.error_after_deg}});
        j["gyro"]["pairs"] = pairs;
        j["gyro"]["sigma"] = c.gyro_sigma;
        j["gyro"]["register84"] = register84_command(c);
        j["gyro"]["imu_tk"] = imu_tk_calib_text(c.gyro);
    }
    j["notes"] = c.notes;
    // What `imuwb calibrate apply` writes: register 25, and 84 when the gyro was fitted.
    const auto comp = [](const TriadCalibration& t) {
        protocol::Compensation v;
        for (int i = 0; i < 3; ++i) {
            for (int k = 0; k < 3; ++k)
                v.c[static_cast<std::size_t>(3 * i + k)] = t.C(i, k);
            v.b[static_cast<std::size_t>(i)] = t.bias(i);
        }
        return v;
    };
    std::vector<RegisterValue> regs{{protocol::reg::AccelCompensation, comp(c.accel)}};
    if (c.gyro_fitted) regs.push_back({protocol::reg::GyroCompensation, comp(c.gyro)});
    j["registers"] = registers_json(regs);
    return j;
}

std::string describe(const ImuCalibration& c) {
    if (c.status != Status::Ok) return std::string("no calibration: ") + c.message;
    std::string s =
        "static-pose IMU calibration (imu_tk method): " + std::to_string(c.poses.size()) +
        " poses at threshold multiplier k = " + std::to_string(c.k) + ", g = " + fmt(c.gravity, 7) +
        " m/s^2 (" + c.gravity_source + ")\n";
    s += "  accelerometer: " + triad_line(c.accel, false) + "\n";
    s += "    cost " + fmt(c.accel_cost) + " (m/s^2)^2 over " + std::to_string(c.accel_residuals) +
         " static samples; |a| - g RMS " + fmt(c.accel_rms_before) + " -> " +
         fmt(c.accel_rms_after) + " m/s^2, |a| spread " + fmt(100 * c.magnitude_rel_std_before, 3) +
         " % -> " + fmt(100 * c.magnitude_rel_std_after, 3) + " %\n";
    if (c.gyro_fitted) {
        s += "  gyroscope: " + triad_line(c.gyro, true) + "\n";
        s += "    " + std::to_string(c.gyro_pairs.size()) +
             " rotations between poses; gravity direction error RMS " +
             fmt(c.gyro_rms_before_deg, 3) + " -> " + fmt(c.gyro_rms_after_deg, 3) + " deg\n";
    }
    for (const auto& n : c.notes)
        s += "  note: " + n + "\n";
    s += "  " + register25_command(c) + "\n";
    if (c.gyro_fitted) s += "  " + register84_command(c) + "\n";
    return s;
}

}  // namespace imuwb::calib
