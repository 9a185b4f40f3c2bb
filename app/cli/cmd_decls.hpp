#pragma once
// Declarations of every subcommand's entry point and help text.
#include <string>
#include <vector>

#include "commands.hpp"

namespace imuwb::cli {

extern const char* const kInfoUsage;
int cmd_info(const std::vector<std::string>& args, Io& io);

extern const char* const kStatsUsage;
int cmd_stats(const std::vector<std::string>& args, Io& io);

extern const char* const kAllanUsage;
int cmd_allan(const std::vector<std::string>& args, Io& io);

extern const char* const kAnalyzeUsage;
int cmd_analyze(const std::vector<std::string>& args, Io& io);

extern const char* const kConvertUsage;
int cmd_convert(const std::vector<std::string>& args, Io& io);

extern const char* const kReportUsage;
int cmd_report(const std::vector<std::string>& args, Io& io);

extern const char* const kExportUsage;
int cmd_export(const std::vector<std::string>& args, Io& io);

extern const char* const kCalibrateUsage;
int cmd_calibrate(const std::vector<std::string>& args, Io& io);

extern const char* const kSimulateUsage;
int cmd_simulate(const std::vector<std::string>& args, Io& io);

// Serial link to a VN-100 (cmd_ports.cpp, cmd_identify.cpp, cmd_configure.cpp, cmd_record.cpp).
extern const char* const kPortsUsage;
int cmd_ports(const std::vector<std::string>& args, Io& io);
extern const char* const kIdentifyUsage;
int cmd_identify(const std::vector<std::string>& args, Io& io);
extern const char* const kConfigureUsage;
int cmd_configure(const std::vector<std::string>& args, Io& io);
extern const char* const kRecordUsage;
int cmd_record(const std::vector<std::string>& args, Io& io);

}  // namespace imuwb::cli
