#include "bag_test_util.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "test_data.hpp"

namespace imuwb::bag1::test {

namespace {

constexpr const char* kPython = "/usr/bin/python3";

std::string quote(const std::string& s) {
    return "'" + s + "'";
}

}  // namespace

std::string python_rosbag_missing() {
    static const std::string why = [] {
        if (!std::filesystem::exists(kPython))
            return std::string(kPython) + " not found: Debian's python3-rosbag is needed";
        const std::string cmd =
            std::string(kPython) + " -c 'import rosbag, sensor_msgs.msg, genpy' >/dev/null 2>&1";
        if (std::system(cmd.c_str()) != 0)
            return std::string(kPython) +
                   " cannot import rosbag / sensor_msgs.msg (install python3-rosbag "
                   "python3-sensor-msgs)";
        return std::string();
    }();
    return why;
}

std::string run_bag_tool(const std::string& args, int& status) {
    const auto tool = imuwb::test::source_dir() / "tests" / "bag1" / "bag_tool.py";
    const std::string cmd = std::string(kPython) + " " + quote(tool.string()) + " " + args;
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) {
        status = -1;
        return {};
    }
    std::string out;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0)
        out.append(buf.data(), n);
    const int rc = pclose(p);
    status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    return out;
}

std::filesystem::path python_bag(const std::filesystem::path& dir, const std::string& kind,
                                 const std::string& compression) {
    const auto out = dir / (kind + "-" + compression + ".bag");
    int status = 0;
    run_bag_tool("write " + kind + " " + quote(out.string()) + " " + compression, status);
    EXPECT_EQ(status, 0) << "bag_tool.py write " << kind << " failed";
    if (status != 0) return {};
    return out;
}

std::vector<double> column(const session::Session& s, std::string_view name) {
    if (const auto* c = s.find(name)) return c->values.to_vector();
    ADD_FAILURE() << "no channel " << name;
    static thread_local std::vector<double> missing;
    missing.assign(s.size(), std::numeric_limits<double>::quiet_NaN());
    return missing;
}

}  // namespace imuwb::bag1::test
