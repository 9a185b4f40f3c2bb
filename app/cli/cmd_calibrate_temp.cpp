// imuwb calibrate temp FILE [--binning temperature|time] [--bin-width C] [--window S]
//                           [--max-order N] [--range T0:T1] [--out cal.json] [--table F.csv]
// Bias against temperature (calib/temperature.hpp) of every gyro and accelerometer axis of a
// static warm-up record that carries temperature ($VNIMU, binary IMU/Temp, a CSV column).
#include <cmath>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "calibrate_cmds.hpp"
#include "imuwb/calib/session_inputs.hpp"
#include "imuwb/calib/temperature.hpp"
#include "imuwb/render/calibration_report.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

int calibrate_temp(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"json"});
    std::set<std::string> known = kInputOptions;
    known.insert({"binning", "bin-width", "window", "max-order", "out", "table", "json", "report"});
    args.allow_only(known);
    const auto& pos = args.positional();
    if (pos.size() != 2) throw std::invalid_argument("expects 'temp FILE'");
    calib::TempFitOptions o;
    if (auto b = args.value("binning")) {
        if (*b == "temperature")
            o.binning = calib::TempBinning::Temperature;
        else if (*b == "time")
            o.binning = calib::TempBinning::Time;
        else
            throw std::invalid_argument("--binning expects temperature or time, got '" + *b + "'");
    }
    if (auto w = args.number("bin-width")) o.bin_width_degc = *w;
    if (auto w = args.number("window")) o.window_s = *w;
    if (auto n = args.number("max-order")) {
        if (*n < 0 || *n > calib::kTempMaxOrder || *n != std::floor(*n))
            throw std::invalid_argument("--max-order expects an integer 0-" +
                                        std::to_string(calib::kTempMaxOrder));
        o.max_order = static_cast<int>(*n);
    }
    auto in = open_input("calibrate", pos[1], args, io);
    std::optional<double> t0, t1;
    parse_range(args, t0, t1);
    calib::TemperatureRecord rec;
    try {
        rec = calib::temperature_record(in.session, t0, t1);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(pos[1] + ": " + e.what());
    }
    if (rec.skipped > 0)
        io.err << "imuwb calibrate: " << pos[1] << ": " << rec.skipped
               << " sample(s) without a temperature or an axis left out\n";
    const auto inputs = rec.channels();
    const auto cal = calib::fit_temperature(rec.time_s, rec.temperature_degc, inputs, o);
    auto j = calib::to_json(cal);
    if (!write_calibration(args, io, pos[1], j, cal.status, cal.message)) return kExitFailure;
    if (auto table = args.value("table")) {
        std::ofstream f(*table);
        f << calib::temperature_table(cal);
        if (!f) throw std::runtime_error(*table + ": cannot write the table");
    }
    return finish_calibration(args, io, pos[1], j, calib::describe(cal), [&] {
        return render::compose_temperature_report(cal, QString::fromStdString(pos[1]));
    });
}

}  // namespace imuwb::cli
