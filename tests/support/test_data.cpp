#include "test_data.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace imuwb::test {

std::filesystem::path scratch_dir(const std::string& name) {
    const std::filesystem::path bin = binary_dir();
    std::filesystem::path base =
        !bin.empty() ? bin / "test-scratch" : std::filesystem::temp_directory_path() / "imuwb-test";
    // CTest runs each test of a fixture as its own process, in parallel: a
    // folder named only by the fixture was wiped by one test while another
    // was writing into it. Each test gets its own folder under the name.
    std::string leaf;
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
        leaf = std::string(info->test_suite_name()) + "." + info->name();
    } else {
        leaf = "pid" + std::to_string(::getpid());
    }
    for (char& c : leaf) {
        if (c == '/' || c == '\\' || c == ' ') c = '_';
    }
    auto p = base / name / leaf;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + p.string());
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace imuwb::test
