#pragma once
// The subcommands of `imuwb calibrate` (cmd_calibrate.cpp dispatches on the first word).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "imuwb/common/progress.hpp"
#include "imuwb/render/document.hpp"

namespace imuwb::cli {

int calibrate_mag(const std::vector<std::string>& argv, Io& io);
int calibrate_apply(const std::vector<std::string>& argv, Io& io);
int calibrate_temp(const std::vector<std::string>& argv, Io& io);
int calibrate_imu(const std::vector<std::string>& argv, Io& io);

// The steps every `calibrate` fit ends with, in one place:
//  - write_calibration: --out gets the JSON (with "source"), in every case; false (the reason
//    printed, naming the file) when the fit failed;
//  - finish_calibration: --report (PDF or HTML, composed by `report`), then --json or `text`.
bool write_calibration(const Args& args, Io& io, const std::string& file, nlohmann::json& j,
                       Status status, const std::string& message);
int finish_calibration(const Args& args, Io& io, const std::string& file, const nlohmann::json& j,
                       const std::string& text, const std::function<render::Document()>& report);

}  // namespace imuwb::cli
