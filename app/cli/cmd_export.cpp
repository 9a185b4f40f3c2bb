// imuwb export: calibration outputs (Kalibr, OpenVINS, VINS-Fusion, plain JSON) of a session.
#include <fstream>
#include <ostream>

#include "analysis_options.hpp"
#include "cmd_decls.hpp"
#include "imuwb/calib/calib.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

const char* const kExportUsage =
    "Usage: imuwb export kalibr|openvins|vins|json FILE [--out PATH] [--inflate X]\n"
    "                    [--rostopic T] [analysis options] [input options]\n\n"
    "The IMU noise model of a session for visual-inertial estimators, from the numbers of\n"
    "`imuwb analyze` (same options, same defaults):\n"
    "  kalibr    Kalibr imu.yaml: gyroscope_noise_density = gyro N (rad/s/sqrt(Hz)),\n"
    "            gyroscope_random_walk = gyro K (rad/s^2/sqrt(Hz)), accelerometer_noise_density =\n"
    "            accel N (m/s^2/sqrt(Hz)), accelerometer_random_walk = accel K (m/s^3/sqrt(Hz)),\n"
    "            rostopic, update_rate (Hz)\n"
    "  openvins  the same in an OpenVINS kalibr_imu_chain.yaml (imu0 block)\n"
    "  vins      VINS-Fusion keys acc_n, gyr_n, acc_w, gyr_w, g_norm (measured)\n"
    "  json      every parameter of every channel, both methods, units and uncertainties\n"
    "N and K are continuous-time densities (the IEEE 952 terms). Each sensor figure is the "
    "largest\n"
    "of its three axes (the fit when it resolves the term, else the slope method); a random walk\n"
    "that no axis resolves takes its upper bound and the file says so in a comment.\n\n"
    "  --out PATH     the output file (default: standard output)\n"
    "  --inflate X    multiply the four estimator numbers by X (many users take 2..10 for\n"
    "                 tuning); written in the file as inflation_factor beside the measured "
    "values.\n"
    "                 Default 1: the measured values.\n"
    "  --rostopic T   the IMU topic (default: the bag topic the session came from, else /imu0)\n"
    "  update_rate is the session's rate.\n\n" IMUWB_ANALYSIS_HELP IMUWB_INPUT_HELP;

namespace {

std::string session_topic(const session::Session& s) {
    const auto& m = s.metadata;
    if (m.contains("topic") && m["topic"].is_string()) return m["topic"].get<std::string>();
    if (m.contains("bag2") && m["bag2"].is_object() && m["bag2"].contains("topic") &&
        m["bag2"]["topic"].is_string())
        return m["bag2"]["topic"].get<std::string>();
    return {};
}

}  // namespace

int cmd_export(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {"max-n2"});
    std::set<std::string> known = kInputOptions;
    known.insert(kAnalysisOptions.begin(), kAnalysisOptions.end());
    known.insert({"out", "inflate", "rostopic"});
    args.allow_only(known);
    const auto& pos = args.positional();
    if (pos.size() != 2)
        throw std::invalid_argument("expects FORMAT (kalibr, openvins, vins, json) and FILE");
    const std::string& format = pos[0];
    if (format != "kalibr" && format != "openvins" && format != "vins" && format != "json")
        throw std::invalid_argument("FORMAT must be kalibr, openvins, vins or json, got '" +
                                    format + "'");
    calib::ModelOptions mo;
    if (auto x = args.number("inflate")) {
        if (!(*x > 0)) throw std::invalid_argument("--inflate must be a positive number");
        mo.inflation = *x;
    }
    mo.rostopic = args.value_or("rostopic", "");
    auto opt = analysis_options(args);

    auto in = open_input("export", pos[1], args, io);
    opt.channels = channels_for(args, in.columns);
    const auto report = pipeline::analyze(in.session, opt);
    if (report.status != Status::Ok) {
        io.err << "imuwb export: " << pos[1] << ": " << report.message << "\n";
        return kExitFailure;
    }
    const auto model = calib::noise_model(report, mo, session_topic(in.session));
    if (model.status != Status::Ok) {
        io.err << "imuwb export: " << pos[1] << ": " << model.message << "\n";
        return kExitFailure;
    }
    std::string text;
    if (format == "kalibr") text = calib::kalibr_yaml(model.model);
    if (format == "openvins") text = calib::openvins_yaml(model.model);
    if (format == "vins") text = calib::vins_fusion_yaml(model.model);
    if (format == "json") text = calib::parameters_json(report, model.model).dump(2) + "\n";
    for (const auto& n : model.model.notes)
        io.err << "imuwb export: note: " << n << "\n";
    const auto out = args.value("out");
    if (!out || *out == "-") {
        io.out << text;
        return kExitOk;
    }
    std::ofstream f(*out, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw std::runtime_error(*out + ": cannot be written");
    io.out << *out << ": " << format << " noise model of " << pos[1]
           << (mo.inflation != 1.0 ? " (inflated x" + std::to_string(mo.inflation) + ")" : "")
           << "\n";
    return kExitOk;
}

}  // namespace imuwb::cli
