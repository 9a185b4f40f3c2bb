// imuwb stats / allan / analyze, run in-process through imuwb::cli::run on real and written files.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/pipeline/json.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

struct Run {
    int code = -1;
    std::string out, err;
};

Run imuwb_run(std::vector<std::string> args) {
    std::ostringstream out, err;
    Run r;
    r.code = cli::run(args, out, err);
    r.out = out.str();
    r.err = err.str();
    return r;
}

// A plain numeric text file: one column of white noise, no header, no time column.
std::filesystem::path write_noise_column(const std::string& name, double sigma, std::size_t n) {
    const auto dir = imuwb::test::scratch_dir(name);
    const auto path = dir / "noise.txt";
    std::ofstream f(path);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> d(0.0, sigma);
    f.precision(17);
    for (std::size_t i = 0; i < n; ++i)
        f << d(rng) << "\n";
    return path;
}

}  // namespace

TEST(CliAnalysis, HelpListsTheAnalysisCommands) {
    const auto r = imuwb_run({"--help"});
    EXPECT_EQ(r.code, 0);
    for (const char* c : {"info", "stats", "allan", "analyze"})
        EXPECT_NE(r.out.find(c), std::string::npos) << c;
    EXPECT_EQ(imuwb_run({"allan", "--help"}).code, 0);
}

TEST(CliAnalysis, UnknownOptionIsAUsageError) {
    const auto r = imuwb_run({"stats", "x.txt", "--bogus", "1"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
}

TEST(CliAnalysis, MissingFileIsNamed) {
    const auto r = imuwb_run({"stats", "/nonexistent/dir/file.csv"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("/nonexistent/dir/file.csv"), std::string::npos) << r.err;
}

TEST(CliAnalysis, AllanOfAPlainColumnMatchesWhiteNoiseTheory) {
    constexpr double kSigma = 0.5;  // per sample
    constexpr double kRate = 10.0;
    const auto path = write_noise_column("cli_allan_column", kSigma, 20000);
    const auto r = imuwb_run({"allan", path.string(), "--column", "1", "--rate", "10", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["channels"].size(), 1u);
    const auto& pts = j["channels"][0]["allan"]["points"];
    ASSERT_GE(pts.size(), 8u);
    for (const auto& p : pts) {
        const double tau = p["tau"], dev = p["dev"], lo = p["lo"], hi = p["hi"];
        // White noise: OADEV(tau) = sigma sqrt(tau0 / tau). Each point must lie within a few
        // times its own 68 % interval half-width of the theory (the intervals come from the edf).
        const double theory = kSigma * std::sqrt(1.0 / kRate / tau);
        EXPECT_LE(lo, dev);
        EXPECT_GE(hi, dev);
        EXPECT_NEAR(dev, theory, 4.0 * (hi - lo) / 2.0) << "tau " << tau;
    }
}

TEST(CliAnalysis, AllanCsvHasOneRowPerTauPerChannel) {
    const auto path = write_noise_column("cli_allan_csv", 1.0, 4096);
    const auto r = imuwb_run(
        {"allan", path.string(), "--rate", "1", "--column", "1", "--csv", "--taus", "1,2,4,8"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream in(r.out);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "channel,tau,m,n,dev,alpha,edf,lo,hi");
    int rows = 0;
    while (std::getline(in, line))
        ++rows;
    EXPECT_EQ(rows, 4);
}

TEST(CliAnalysis, AnalyzeJsonNumbersAreThoseOfThePipeline) {
    IMUWB_REQUIRE_SHARED(path, "raw-logs/dead_reckoning_circle.txt");
    const auto r = imuwb_run({"analyze", path.string(), "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);

    auto loaded = io::open_session(path);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto direct = pipeline::analyze(loaded.session, {});
    ASSERT_EQ(direct.status, Status::Ok);
    const auto expected = pipeline::to_json(direct);
    ASSERT_EQ(j["channels"].size(), expected["channels"].size());
    for (std::size_t i = 0; i < expected["channels"].size(); ++i) {
        EXPECT_EQ(j["channels"][i]["noise"], expected["channels"][i]["noise"]) << i;
        EXPECT_EQ(j["channels"][i]["stats"], expected["channels"][i]["stats"]) << i;
    }
    // The data README: 10116 lines at an assumed 40 Hz, static and tilted.
    EXPECT_EQ(j["range"]["samples"], 10116);
    // |g| of an uncalibrated unit at rest: local gravity (9.78-9.83) within a few percent of
    // accelerometer scale and bias error.
    EXPECT_NEAR(j["stationary"]["gravity_m_s2"].get<double>(), 9.8, 0.3);
}

TEST(CliAnalysis, StatsOnARawLogReportsTheLoaderAndTilt) {
    IMUWB_REQUIRE_SHARED(path, "vnymr-course-sample/imu_data.txt");
    const auto r = imuwb_run({"stats", path.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("163 samples"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("gyro_x"), std::string::npos);
    EXPECT_NE(r.out.find("tilt"), std::string::npos);
}

// A bare column of numbers (one rate channel, as allantools users keep it) gets a quantity and a
// unit: the noise terms are read, in SI, and the same whichever unit the column was written in.
TEST(CliAnalysis, ABareColumnGetsAQuantityAndItsUnitIsConvertedToSi) {
    constexpr double kSigmaRad = 2e-3;  // rad/s per sample, white
    constexpr double kRate = 100.0;     // Hz
    constexpr double kSameRel = 1e-9;   // the same numbers, whatever the unit
    constexpr double kDeg = 180.0 / 3.141592653589793;
    const auto rad = write_noise_column("cli_quantity_rad", kSigmaRad, 100000);
    // The same samples in deg/s.
    const auto deg = imuwb::test::scratch_dir("cli_quantity_deg") / "noise_deg.txt";
    {
        std::ifstream in(rad);
        std::ofstream out(deg);
        out.precision(17);
        double v = 0;
        while (in >> v)
            out << v * kDeg << "\n";
    }
    // Without a quantity: the error names the column there is and says how to give one.
    auto r = imuwb_run({"analyze", rad.string(), "--rate", "100"});
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("it has: col1"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--quantity"), std::string::npos) << r.err;
    // --unit alone, and a unit of the wrong kind, are refused clearly.
    r = imuwb_run({"analyze", rad.string(), "--rate", "100", "--unit", "deg/s"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--unit needs --quantity"), std::string::npos) << r.err;
    r = imuwb_run(
        {"analyze", rad.string(), "--rate", "100", "--quantity", "gyro", "--unit", "m/s^2"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("not a unit of rad/s"), std::string::npos) << r.err;
    r = imuwb_run({"analyze", rad.string(), "--rate", "100", "--quantity", "speed"});
    EXPECT_NE(r.err.find("--quantity expects gyro, accel or mag"), std::string::npos) << r.err;

    auto noise_n = [](const std::string& out) {
        const auto j = nlohmann::json::parse(out);
        const auto& c = j["channels"][0];
        EXPECT_EQ(c["quantity"], "angular_rate");
        EXPECT_EQ(c["unit"], "rad/s");
        return c["noise"]["fit"]["terms"]["N"]["value"].get<double>();
    };
    r = imuwb_run({"analyze", rad.string(), "--rate", "100", "--quantity", "gyro", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const double n_rad = noise_n(r.out);
    r = imuwb_run({"analyze", deg.string(), "--rate", "100", "--quantity", "gyro", "--unit",
                   "deg/s", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const double n_deg = noise_n(r.out);
    EXPECT_NEAR(n_deg, n_rad, kSameRel * n_rad);
    // White noise of sd s at rate f: N = s / sqrt(f); 100000 samples read it to about 1 %.
    EXPECT_NEAR(n_rad, kSigmaRad / std::sqrt(kRate), 0.03 * kSigmaRad / std::sqrt(kRate));
}
