// imuwb calibrate imu FILE [--gravity G | --latitude DEG [--height M]] [--init-static S]
//                          [--window N] [--use-means] [--accel-only] [--out cal.json]
//                          [--imu-tk PREFIX] [--report F] [--json]
// Accelerometer and gyro scale, misalignment and bias from static poses (the imu_tk method,
// calib/imu_static.hpp): registers 25 and 84.
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "calibrate_cmds.hpp"
#include "imuwb/calib/imu_static.hpp"
#include "imuwb/calib/session_inputs.hpp"
#include "imuwb/render/calibration_report.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

int calibrate_imu(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"json", "use-means", "accel-only"});
    std::set<std::string> known = kInputOptions;
    known.insert({"gravity", "latitude", "height", "init-static", "window", "use-means",
                  "accel-only", "out", "imu-tk", "report", "json"});
    args.allow_only(known);
    const auto& pos = args.positional();
    if (pos.size() != 2) throw std::invalid_argument("expects 'imu FILE'");
    calib::ImuStaticOptions o;
    if (auto g = args.number("gravity")) {
        if (!(*g > 9.7 && *g < 9.9))
            throw std::invalid_argument("--gravity expects the local gravity in m/s^2 (9.78-9.84)");
        o.gravity = *g;
    }
    if (auto lat = args.number("latitude")) {
        if (o.gravity > 0) throw std::invalid_argument("give --gravity or --latitude, not both");
        if (!(*lat >= -90 && *lat <= 90))
            throw std::invalid_argument("--latitude expects degrees, -90 to 90");
        o.latitude_deg = *lat;
        o.height_m = args.number("height").value_or(0.0);
    }
    if (auto t = args.number("init-static")) {
        if (!(*t > 0)) throw std::invalid_argument("--init-static expects seconds > 0");
        o.init_static_s = *t;
    }
    if (auto w = args.number("window")) o.window = static_cast<int>(*w);
    o.use_means = args.flag("use-means");
    o.fit_gyro = !args.flag("accel-only");
    auto in = open_input("calibrate", pos[1], args, io);
    std::optional<double> t0, t1;
    if (parse_range(args, t0, t1))
        throw std::invalid_argument("--range auto picks one stationary part; give T0:T1");
    calib::ImuRecord rec;
    try {
        rec = calib::imu_record(in.session, t0, t1);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(pos[1] + ": " + e.what());
    }
    const auto cal = calib::calibrate_imu_static(rec.time_s, rec.accel, rec.gyro, o);
    auto j = calib::to_json(cal);
    if (!write_calibration(args, io, pos[1], j, cal.status, cal.message)) return kExitFailure;
    if (auto prefix = args.value("imu-tk")) {
        // imu_tk's own files (CalibratedTriad_::save): misalignment, scale, bias.
        std::ofstream a(*prefix + "_acc.calib");
        a << calib::imu_tk_calib_text(cal.accel);
        if (!a) throw std::runtime_error(*prefix + "_acc.calib: cannot write");
        if (cal.gyro_fitted) {
            std::ofstream g(*prefix + "_gyro.calib");
            g << calib::imu_tk_calib_text(cal.gyro);
            if (!g) throw std::runtime_error(*prefix + "_gyro.calib: cannot write");
        }
    }
    return finish_calibration(args, io, pos[1], j, calib::describe(cal), [&] {
        return render::compose_imu_report(cal, QString::fromStdString(pos[1]));
    });
}

}  // namespace imuwb::cli
