// imuwb calibrate mag FILE [--planar] [--field-gauss F | --field-ut F] [--range T0:T1] [--out J]
// imuwb calibrate apply CAL.json --port P [...] (cmd_calibrate_apply.cpp)
#include <fstream>
#include <ostream>
#include <stdexcept>

#include <Eigen/Core>

#include "calibrate_cmds.hpp"
#include "cmd_decls.hpp"
#include "imuwb/calib/magnetometer.hpp"
#include "imuwb/calib/session_inputs.hpp"
#include "imuwb/render/calibration_report.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

const char* const kCalibrateUsage =
    "Usage: imuwb calibrate mag FILE [--planar] [--field-gauss F | --field-ut F] [--range T0:T1]\n"
    "                           [--out cal.json] [--json] [input options]\n"
    "       imuwb calibrate apply cal.json --port P [--baud B] [--save] [--on-top | --replace]\n"
    "       imuwb calibrate apply cal.json --port P --rollback [--save]\n"
    "       imuwb calibrate imu FILE [--gravity G | --latitude DEG [--height M]] [--init-static "
    "S]\n"
    "                           [--use-means] [--accel-only] [--out cal.json] [--imu-tk PREFIX]\n"
    "       imuwb calibrate temp FILE [--binning temperature|time] [--bin-width C] [--window S]\n"
    "                           [--max-order N] [--range T0:T1] [--out cal.json] [--table F.csv]\n"
    "\n"
    "Magnetometer hard and soft iron, in the VN-100's convention M' = C (M - B) (register 23,\n"
    "Gauss), from a recording in which the unit turned:\n"
    "  3-D (default): Li & Griffiths' ellipsoid fit, for rotations in every direction;\n"
    "  --planar: Halir & Flusser's ellipse fit of x-y, for driving in circles; z is left alone.\n"
    "Prints the offset B, the matrix C, |B| before and after (mean, spread, percent), the axis\n"
    "ratio, the coverage of directions (and whether it is enough to trust the fit), for planar\n"
    "data the heading error removed, and the $VNWRG,23 command. --out writes the same as JSON.\n"
    "\n"
    "Options:\n"
    "  --planar          yaw-only data (driving in circles, a turntable)\n"
    "  --field-gauss F   scale the corrected field to F (the local field strength);\n"
    "  --field-ut F      the same in microtesla (default: the fitted radius)\n"
    "  --out FILE        the calibration as JSON (with the register 23 command)\n"
    "  --json            print the JSON instead of the text\n"
    "  --report F        also a report (F.pdf or F.html): the numbers, the register command and\n"
    "                    the before/after figure (temp too: the bins and the fitted bias)\n"
    "\n"
    "apply writes the file's registers to the unit the safe way: async output paused, each\n"
    "register read first (what it held goes into the file, under \"applied\"), written, read\n"
    "back and compared to the printed precision (a mismatch writes the old values back), then\n"
    "$VNWNV only with --save. A unit whose register is not identity/zero needs --on-top (the\n"
    "recording went through it: C = C_fit C_old, B = B_old + C_old^-1 B_fit) or --replace.\n"
    "--rollback writes back what the unit held before the last apply.\n"
    "\n"
    "imu fits accelerometer scale, misalignment and bias to local gravity (WGS-84 normal\n"
    "gravity from --latitude and --height, or --gravity) over the static poses of a record that\n"
    "starts still for --init-static S (30) and then rests in 12 or more orientations, and the\n"
    "gyro's from the rotations between them (the imu_tk method, Tedaldi et al. 2014):\n"
    "registers 25 and 84, which apply writes. --imu-tk writes imu_tk's own .calib files.\n"
    "\n"
    "temp fits each gyro and accelerometer axis' bias against temperature in a static warm-up\n"
    "record ($VNIMU or binary with Temp): bin means (0.25 degC, or --binning time windows of\n"
    "--window S) by weighted least squares, the order (0 to --max-order, 3) chosen by nested\n"
    "F-tests at 1 %, never more than the swing supports; compensation holds the edge value\n"
    "outside the calibrated range. --table writes the coefficients as CSV (the columns of\n"
    "PX4's X0..X3, TREF, TMIN, TMAX). The unit's registers have no temperature term: this\n"
    "model is applied on the host.\n"
    "\n" IMUWB_INPUT_HELP;

int cmd_calibrate(const std::vector<std::string>& argv, Io& io) {
    for (const auto& a : argv) {
        if (a.starts_with("-")) continue;
        if (a == "apply") return calibrate_apply(argv, io);
        if (a == "temp") return calibrate_temp(argv, io);
        if (a == "imu") return calibrate_imu(argv, io);
        break;
    }
    return calibrate_mag(argv, io);
}

int calibrate_mag(const std::vector<std::string>& argv, Io& io) {
    Args args(argv, {"planar", "json"});
    std::set<std::string> known = kInputOptions;
    known.insert({"planar", "field-gauss", "field-ut", "out", "json", "report"});
    args.allow_only(known);
    const auto& pos = args.positional();
    if (pos.size() != 2 || pos[0] != "mag")
        throw std::invalid_argument(
            "expects 'mag FILE' or 'apply CAL.json' (imuwb calibrate mag FILE ...)");
    calib::MagFitOptions o;
    o.planar = args.flag("planar");
    if (auto g = args.number("field-gauss")) o.field_gauss = *g;
    if (auto u = args.number("field-ut")) {
        if (o.field_gauss > 0) throw std::invalid_argument("give --field-gauss or --field-ut");
        o.field_gauss = *u / 100.0;  // 1 G = 100 uT
    }
    if (args.value("field-gauss") || args.value("field-ut")) {
        if (!(o.field_gauss > 0)) throw std::invalid_argument("the field strength must be > 0");
    }
    auto in = open_input("calibrate", pos[1], args, io);
    std::optional<double> t0, t1;
    if (parse_range(args, t0, t1))
        throw std::invalid_argument(
            "--range auto picks a stationary part; a calibration needs "
            "the unit to turn: give T0:T1");
    std::vector<Eigen::Vector3d> m;
    try {
        m = calib::mag_samples_gauss(in.session, t0, t1);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(pos[1] + ": " + e.what());
    }
    const auto cal = calib::fit_magnetometer(m, o);
    auto j = calib::to_json(cal);
    if (!write_calibration(args, io, pos[1], j, cal.status, cal.message)) return kExitFailure;
    return finish_calibration(args, io, pos[1], j, calib::describe(cal), [&] {
        return render::compose_mag_report(cal, m, QString::fromStdString(pos[1]));
    });
}

}  // namespace imuwb::cli
