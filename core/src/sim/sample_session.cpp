// Where the bundled sample session is (sample_session.hpp).
#include "imuwb/sim/sample_session.hpp"

#include <cstdlib>
#include <system_error>

namespace imuwb::sim {

std::filesystem::path sample_session_path(const std::filesystem::path& exe_dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    auto exists = [&ec](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec); };
    if (const char* env = std::getenv("IMUWB_SAMPLE_SESSION"); env && exists(env)) return env;
    const fs::path rel = fs::path("share") / "imu-workbench" / "samples" / kSampleSessionName;
    if (!exe_dir.empty() && exists(exe_dir / ".." / rel))
        return (exe_dir / ".." / rel).lexically_normal();
    for (const char* prefix : {"/usr/local", "/usr"})
        if (exists(fs::path(prefix) / rel)) return fs::path(prefix) / rel;
#ifdef IMUWB_SAMPLE_SESSION_BUILD_PATH
    if (exists(IMUWB_SAMPLE_SESSION_BUILD_PATH)) return IMUWB_SAMPLE_SESSION_BUILD_PATH;
#endif
    return {};
}

}  // namespace imuwb::sim
