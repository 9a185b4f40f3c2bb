// imuwb calibrate temp FILE [--binning temperature|time] [--bin-width C] [--window S]
//                           [--max-order N] [--range T0:T1] [--out cal.json] [--table F.csv]
// Bias against temperature (calib/temperature.hpp) of every gyro and accelerometer axis of a
// static warm-up record that carries temperature ($VNIMU, binary IMU/Temp, a CSV column).
#include <cmath>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "calibrate_cmds.hpp"
#include "gui_context.hpp"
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
    const auto& s = in.session;
    const auto* temp = s.find("temperature");
    if (!temp) {
        std::string have;
        for (const auto& c : s.channels)
            have += (have.empty() ? "" : ", ") + c.name;
        throw std::runtime_error(pos[1] +
                                 ": no temperature channel (record $VNIMU or a binary output with "
                                 "Temp; it has: " +
                                 have + ")");
    }
    std::vector<const session::Channel*> chans;
    for (const char* name : {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"})
        if (const auto* c = s.find(name)) chans.push_back(c);
    if (chans.empty()) throw std::runtime_error(pos[1] + ": no gyro or accelerometer channels");
    // The samples that carry a temperature and every channel, within the range.
    std::vector<double> t, deg;
    std::vector<std::vector<double>> vals(chans.size());
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (t0 && s.time_s[i] < *t0) continue;
        if (t1 && s.time_s[i] > *t1) break;
        bool ok = std::isfinite(temp->values[i]);
        for (const auto* c : chans)
            ok = ok && std::isfinite(c->values[i]);
        if (!ok) {
            ++skipped;
            continue;
        }
        t.push_back(s.time_s[i]);
        deg.push_back(temp->values[i]);
        for (std::size_t k = 0; k < chans.size(); ++k)
            vals[k].push_back(chans[k]->values[i]);
    }
    if (skipped > 0)
        io.err << "imuwb calibrate: " << pos[1] << ": " << skipped
               << " sample(s) without a temperature or an axis left out\n";
    std::vector<calib::TempChannelInput> inputs;
    for (std::size_t k = 0; k < chans.size(); ++k)
        inputs.push_back({chans[k]->name, chans[k]->unit, vals[k]});
    const auto cal = calib::fit_temperature(t, deg, inputs, o);
    auto j = calib::to_json(cal);
    j["source"] = pos[1];
    if (auto out = args.value("out")) {
        std::ofstream f(*out);
        f << j.dump(2) << "\n";
        if (!f) throw std::runtime_error(*out + ": cannot write the calibration");
    }
    if (cal.status != Status::Ok) {
        io.err << "imuwb calibrate: " << pos[1] << ": " << cal.message << "\n";
        return kExitFailure;
    }
    if (auto table = args.value("table")) {
        std::ofstream f(*table);
        f << calib::temperature_table(cal);
        if (!f) throw std::runtime_error(*table + ": cannot write the table");
    }
    if (auto report = args.value("report")) {
        GuiContext gui;
        const auto doc = render::compose_temperature_report(cal, QString::fromStdString(pos[1]));
        const auto r = render::write_document(doc, *report);
        if (r.status != Status::Ok) {
            io.err << "imuwb calibrate: " << r.message << "\n";
            return kExitFailure;
        }
    }
    if (args.flag("json"))
        io.out << j.dump(2) << "\n";
    else
        io.out << pos[1] << ": " << calib::describe(cal);
    return kExitOk;
}

}  // namespace imuwb::cli
