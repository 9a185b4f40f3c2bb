#pragma once
// Where the program's own data lives (datasheet profiles, the bundled sample session): one rule for
// the installed package and the build tree, with no build-machine path compiled in.
//   1. $IMUWB_DATA_DIR, when set (CTest sets it to the build tree's share/imu-workbench);
//   2. <folder of the running executable>/../share/imu-workbench: /usr/share/imu-workbench for
//      /usr/bin/imuwb, and build/<preset>/share/imu-workbench for build/<preset>/app/imuwb (the
//      build lays that folder out as the package does);
//   3. /usr/share/imu-workbench.
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace imuwb {

// The folder of the running executable (from /proc/self/exe); empty when it cannot be read.
inline std::filesystem::path executable_dir() {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path() : exe.parent_path();
}

// The data folder for an executable in `exe_dir` (empty: the running one), by the rule above.
inline std::filesystem::path data_dir(std::filesystem::path exe_dir = {}) {
    namespace fs = std::filesystem;
    if (const char* env = std::getenv("IMUWB_DATA_DIR"); env && *env) return env;
    if (exe_dir.empty()) exe_dir = executable_dir();
    std::error_code ec;
    if (!exe_dir.empty()) {
        const fs::path p = (exe_dir / ".." / "share" / "imu-workbench").lexically_normal();
        if (fs::is_directory(p, ec)) return p;
    }
    return "/usr/share/imu-workbench";
}

}  // namespace imuwb
