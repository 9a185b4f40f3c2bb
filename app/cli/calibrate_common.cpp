// The steps every `calibrate` fit ends with (calibrate_cmds.hpp).
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "calibrate_cmds.hpp"
#include "gui_context.hpp"
#include "imuwb/render/calibration_report.hpp"

namespace imuwb::cli {

bool write_calibration(const Args& args, Io& io, const std::string& file, nlohmann::json& j,
                       Status status, const std::string& message) {
    j["source"] = file;
    if (auto out = args.value("out")) {
        std::ofstream f(*out);
        f << j.dump(2) << "\n";
        if (!f) throw std::runtime_error(*out + ": cannot write the calibration");
    }
    if (status == Status::Ok) return true;
    io.err << "imuwb calibrate: " << file << ": " << message << "\n";
    return false;
}

int finish_calibration(const Args& args, Io& io, const std::string& file, const nlohmann::json& j,
                       const std::string& text, const std::function<render::Document()>& report) {
    if (auto path = args.value("report")) {
        GuiContext gui;
        const auto r = render::write_document(report(), *path);
        if (r.status != Status::Ok) {
            io.err << "imuwb calibrate: " << r.message << "\n";
            return kExitFailure;
        }
    }
    if (args.flag("json"))
        io.out << j.dump(2) << "\n";
    else
        io.out << file << ": " << text;
    return kExitOk;
}

}  // namespace imuwb::cli
