#pragma once
// Helpers for the bag tests: running tests/bag1/bag_tool.py with Debian's python3-rosbag.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "imuwb/session/session.hpp"

#include <gtest/gtest.h>

#include "test_data.hpp"

namespace imuwb::bag1::test {

// Empty when /usr/bin/python3 with `import rosbag, sensor_msgs.msg` works, else why not.
std::string python_rosbag_missing();

// Runs bag_tool.py with `args`; returns its stdout, sets `status` to the exit status.
std::string run_bag_tool(const std::string& args, int& status);

// Writes a bag of `kind` (see bag_tool.py) into `dir`; empty path on failure (test failed).
std::filesystem::path python_bag(const std::filesystem::path& dir, const std::string& kind,
                                 const std::string& compression = "none");

// The values of channel `name`; a test failure and NaNs (one per sample) when it is missing.
std::vector<double> column(const session::Session& s, std::string_view name);

}  // namespace imuwb::bag1::test

#define IMUWB_REQUIRE_PYTHON_ROSBAG()                                                       \
    if (const std::string why = ::imuwb::bag1::test::python_rosbag_missing(); !why.empty()) \
    IMUWB_MISSING_PREREQUISITE(why)
