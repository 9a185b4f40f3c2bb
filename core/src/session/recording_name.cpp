#include "imuwb/session/recording_name.hpp"

#include <ctime>
#include <system_error>

namespace imuwb::session {

std::string recording_stamp(std::chrono::system_clock::time_point when) {
    const std::time_t t = std::chrono::system_clock::to_time_t(when);
    std::tm local{};
    ::localtime_r(&t, &local);
    char buf[32];
    const std::size_t n = std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &local);
    return std::string(buf, n);
}

std::filesystem::path unique_recording_path(const std::filesystem::path& folder,
                                            std::string_view prefix,
                                            std::chrono::system_clock::time_point when) {
    const std::string stem = std::string(prefix) + "-" + recording_stamp(when);
    std::filesystem::path p = folder / (stem + ".imuwb");
    std::error_code ec;
    for (int n = 2; std::filesystem::exists(p, ec) || std::filesystem::is_symlink(p, ec); ++n)
        p = folder / (stem + "-" + std::to_string(n) + ".imuwb");
    return p;
}

}  // namespace imuwb::session
