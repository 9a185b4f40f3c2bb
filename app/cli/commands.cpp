#include "commands.hpp"

#include "cmd_decls.hpp"

namespace imuwb::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        // One line per subcommand, in the order `imuwb --help` lists them.
        {"info", "message counts, errors, duration and rate of a recording", kInfoUsage, cmd_info},
        {"stats", "per-channel statistics, tilt, |g| and |B|", kStatsUsage, cmd_stats},
        {"allan", "Allan family deviations with confidence intervals", kAllanUsage, cmd_allan},
        {"analyze", "statistics + Allan + noise parameters + datasheet comparison", kAnalyzeUsage,
         cmd_analyze},
        {"convert", "convert a recording to CSV, .mat, ROS 1 bag or a session file", kConvertUsage,
         cmd_convert},
        {"ports", "list serial ports (USB ids, FTDI marked) and the simulated VN-100", kPortsUsage,
         cmd_ports},
        {"identify", "connect (auto-baud) and print a VN-100's model, serial and firmware",
         kIdentifyUsage, cmd_identify},
        {"configure", "set async output, rate, baud, binary outputs in the safe order",
         kConfigureUsage, cmd_configure},
        {"record", "record a VN-100 into a crash-safe session file", kRecordUsage, cmd_record},
        {"report", "the lab report (PDF or HTML) of a session, or of a batch with a summary",
         kReportUsage, cmd_report},
        {"export", "calibration outputs: Kalibr, OpenVINS, VINS-Fusion YAML, plain JSON",
         kExportUsage, cmd_export},
        {"calibrate", "magnetometer hard and soft iron (register 23) from a recording that turns",
         kCalibrateUsage, cmd_calibrate},
        {"simulate", "a virtual VN-100 on a pseudo-terminal, or offline into a session file",
         kSimulateUsage, cmd_simulate},
    };
    return table;
}

}  // namespace imuwb::cli
