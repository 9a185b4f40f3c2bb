#pragma once
// The subcommands of `imuwb calibrate` (cmd_calibrate.cpp dispatches on the first word).
#include <string>
#include <vector>

#include "commands.hpp"

namespace imuwb::cli {

int calibrate_mag(const std::vector<std::string>& argv, Io& io);
int calibrate_apply(const std::vector<std::string>& argv, Io& io);
int calibrate_temp(const std::vector<std::string>& argv, Io& io);
int calibrate_imu(const std::vector<std::string>& argv, Io& io);

}  // namespace imuwb::cli
