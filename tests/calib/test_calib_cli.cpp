// `imuwb export` in-process: the files carry the numbers of `imuwb analyze --json`, the session's
// rate, the topic, and the inflation factor, labelled.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../render/cli_run.hpp"
#include "../render/vn_log.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

double value_of(const std::string& text, const std::string& key) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const auto p = line.find(key + ":");
        if (p == std::string::npos || line.find('#') < p) continue;
        return std::stod(line.substr(p + key.size() + 1));
    }
    ADD_FAILURE() << "no " << key << " in\n" << text;
    return 0;
}

// Largest N of the axes of `prefix`, from `imuwb analyze --json` (fit, else slope).
double largest_n(const nlohmann::json& j, const std::string& prefix) {
    double best = 0;
    for (const auto& c : j["channels"]) {
        if (c["name"].get<std::string>().rfind(prefix, 0) != 0) continue;
        const auto& f = c["noise"]["fit"]["terms"]["N"];
        const auto& s = c["noise"]["slope"]["terms"]["N"];
        best = std::max(
            best, f["resolved"].get<bool>() ? f["value"].get<double>() : s["value"].get<double>());
    }
    return best;
}

}  // namespace

TEST(CalibCli, KalibrFileHasTheNumbersOfAnalyzeInflated) {
    const auto dir = test::scratch_dir("calib_cli");
    const auto log = dir / "vn100.txt";
    test::write_vn_log(log);
    const auto out = dir / "imu.yaml";
    auto r = test::imuwb_run({"export", "kalibr", log.string(), "--out", out.string(), "--inflate",
                              "2.5", "--rostopic", "/vectornav/imu"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string y = test::read_file(out);
    const auto a = test::imuwb_run({"analyze", log.string(), "--json"});
    ASSERT_EQ(a.code, 0);
    const auto j = nlohmann::json::parse(a.out);
    EXPECT_NEAR(value_of(y, "gyroscope_noise_density"), 2.5 * largest_n(j, "gyro_"),
                1e-7 * largest_n(j, "gyro_"));
    EXPECT_NEAR(value_of(y, "accelerometer_noise_density"), 2.5 * largest_n(j, "accel_"),
                1e-7 * largest_n(j, "accel_"));
    EXPECT_DOUBLE_EQ(value_of(y, "update_rate"), 40.0);
    EXPECT_DOUBLE_EQ(value_of(y, "inflation_factor"), 2.5);
    EXPECT_NE(y.find("rostopic: /vectornav/imu"), std::string::npos);
    // 200 s cannot resolve K: the upper bound is used, and both the file and stderr say so.
    EXPECT_NE(y.find("NOT resolved"), std::string::npos) << y;
    EXPECT_NE(r.err.find("upper bound"), std::string::npos) << r.err;
}

TEST(CalibCli, JsonAndOtherFormats) {
    const auto dir = test::scratch_dir("calib_cli_json");
    const auto log = dir / "vn100.txt";
    test::write_vn_log(log);
    auto r = test::imuwb_run({"export", "json", log.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["inflation_factor"], 1.0);
    EXPECT_EQ(j["update_rate_hz"], 40.0);
    EXPECT_EQ(j["estimator"]["accelerometer_random_walk"]["unit"], "m/s^3/sqrt(Hz)");
    EXPECT_EQ(j["channels"].size(), 9u);
    r = test::imuwb_run({"export", "openvins", log.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("%YAML:1.0", 0), 0u);
    EXPECT_NE(r.out.find("imu0:"), std::string::npos);
    r = test::imuwb_run({"export", "vins", log.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("gyr_n:"), std::string::npos);
    r = test::imuwb_run({"export", "matlab", log.string()});
    EXPECT_EQ(r.code, 2);
    r = test::imuwb_run({"export", "kalibr", log.string(), "--inflate", "-1"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--inflate"), std::string::npos);
}

// `imuwb calibrate mag` on the shared circle drive: the text, the JSON file with the register 23
// command, and clear errors.
TEST(CalibrateCli, MagPlanarOnTheCircleDriveWritesJsonWithTheRegisterCommand) {
    IMUWB_REQUIRE_SHARED(circle, "raw-logs/calibration_circle.txt");
    const auto dir = imuwb::test::scratch_dir("calibrate_cli");
    const auto out = dir / "cal.json";
    auto r = imuwb::test::imuwb_run(
        {"calibrate", "mag", circle.string(), "--planar", "--out", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("hard iron B (G): -0.1161, 0.0547, 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("z is left alone"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(imuwb::test::read_file(out));
    EXPECT_EQ(j["planar"], true);
    EXPECT_EQ(j["convention"], "M' = C (M - B), Gauss (VN-100 register 23)");
    const std::string cmd = j["register23"];
    EXPECT_EQ(cmd.rfind("$VNWRG,23,", 0), 0u) << cmd;
    EXPECT_LT(j["quality"]["corrected_magnitude_std_gauss"].get<double>(),
              j["quality"]["raw_magnitude_std_gauss"].get<double>());
    // The local field in microtesla scales the result (1 G = 100 uT).
    r = imuwb::test::imuwb_run(
        {"calibrate", "mag", circle.string(), "--planar", "--field-ut", "20", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NEAR(
        nlohmann::json::parse(r.out)["quality"]["corrected_magnitude_mean_gauss"].get<double>(),
        0.2, 0.01);
    // Errors name what is wrong.
    r = imuwb::test::imuwb_run({"calibrate", "gyro", circle.string()});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("mag FILE"), std::string::npos) << r.err;
    r = imuwb::test::imuwb_run({"calibrate", "mag", circle.string(), "--range", "auto"});
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("needs the unit to turn"), std::string::npos) << r.err;
}
