// Where the bundled sample session is (sample_session.hpp).
#include "imuwb/sim/sample_session.hpp"

#include <cstdlib>
#include <system_error>

#include "imuwb/common/data_dir.hpp"

namespace imuwb::sim {

std::filesystem::path sample_session_path(const std::filesystem::path& exe_dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    auto exists = [&ec](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec); };
    if (const char* env = std::getenv("IMUWB_SAMPLE_SESSION"); env && exists(env)) return env;
    const fs::path p = data_dir(exe_dir) / "samples" / kSampleSessionName;
    return exists(p) ? p : fs::path();
}

}  // namespace imuwb::sim
