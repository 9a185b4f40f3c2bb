// Calibration outputs against noise parameters known by construction: white noise of density N
// plus a bias random walk of density K, simulated here, recovered through pipeline::analyze and
// written as Kalibr / OpenVINS / VINS-Fusion YAML and JSON.
#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "imuwb/calib/calib.hpp"
#include "imuwb/pipeline/analyze.hpp"

using namespace imuwb;

namespace {

constexpr double kRate = 100.0;
constexpr std::size_t kSamples = 2 * 3600 * 100;  // two hours
constexpr double kGyroN = 4e-5, kGyroK = 2e-6;    // rad/s/sqrt(Hz), rad/s^2/sqrt(Hz)
constexpr double kAccelN = 9e-4, kAccelK = 4e-5;  // m/s^2/sqrt(Hz), m/s^3/sqrt(Hz)
// The writers print %.9g: half a unit of the ninth significant digit, relative.
constexpr double kPrinted9g = 5e-9 * (1 + 1e-6);

// Continuous-time densities -> samples: white sigma = N sqrt(fs); random-walk step K sqrt(dt).
session::Session simulated() {
    session::Session s;
    s.rate_hz = kRate;
    s.time_s.resize(kSamples);
    for (std::size_t i = 0; i < kSamples; ++i)
        s.time_s[i] = static_cast<double>(i) / kRate;
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> z(0, 1);
    struct Axis {
        const char* name;
        session::Quantity q;
        double mean, n, k;
    };
    const Axis axes[] = {{"gyro_x", session::Quantity::AngularRate, 1e-4, kGyroN, kGyroK},
                         {"gyro_y", session::Quantity::AngularRate, -3e-4, kGyroN, kGyroK},
                         {"gyro_z", session::Quantity::AngularRate, 2e-4, kGyroN, kGyroK},
                         {"accel_x", session::Quantity::SpecificForce, 0.1, kAccelN, kAccelK},
                         {"accel_y", session::Quantity::SpecificForce, -0.2, kAccelN, kAccelK},
                         {"accel_z", session::Quantity::SpecificForce, -9.8, kAccelN, kAccelK}};
    const double white = std::sqrt(kRate), step = std::sqrt(1.0 / kRate);
    for (const auto& a : axes) {
        session::Channel c{a.name, a.q, session::si_unit(a.q), {}};
        std::vector<double> vals(kSamples);
        double bias = 0;
        for (auto& v : vals) {
            v = a.mean + bias + a.n * white * z(rng);
            bias += a.k * step * z(rng);
        }
        c.values = std::move(vals);
        s.channels.push_back(std::move(c));
    }
    return s;
}

const pipeline::AnalysisReport& simulated_analysis() {
    static const auto report = [] {
        const auto s = simulated();
        return pipeline::analyze(s, {});
    }();
    return report;
}

double yaml_value(const std::string& yaml, const std::string& key) {
    std::istringstream in(yaml);
    std::string line;
    while (std::getline(in, line)) {
        const auto p = line.find(key + ":");
        if (p == std::string::npos || line.find('#') < p) continue;
        return std::stod(line.substr(p + key.size() + 1));
    }
    ADD_FAILURE() << "no '" << key << "' in\n" << yaml;
    return std::nan("");
}

// The largest of the axes' best estimates, computed here from the analysis.
double largest(const pipeline::AnalysisReport& r, const std::string& prefix, noise::Term t) {
    double best = 0;
    for (const auto& c : r.channels)
        if (c.name.rfind(prefix, 0) == 0 && c.noise) {
            const auto& f = c.noise->fit[t];
            const auto& s = c.noise->slope[t];
            const double v = f.resolved ? f.value : s.value;
            EXPECT_TRUE(f.resolved || s.resolved) << c.name << " " << noise::symbol(t);
            best = std::max(best, v);
        }
    return best;
}

}  // namespace

TEST(Calib, KalibrYamlRecoversTheSimulatedDensities) {
    const auto& r = simulated_analysis();
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    const auto m = calib::noise_model(r, {});
    ASSERT_EQ(m.status, Status::Ok) << m.message;
    const std::string y = calib::kalibr_yaml(m.model);
    EXPECT_NEAR(yaml_value(y, "gyroscope_noise_density"), kGyroN, 0.05 * kGyroN);
    EXPECT_NEAR(yaml_value(y, "accelerometer_noise_density"), kAccelN, 0.05 * kAccelN);
    EXPECT_NEAR(yaml_value(y, "gyroscope_random_walk"), kGyroK, 0.4 * kGyroK);
    EXPECT_NEAR(yaml_value(y, "accelerometer_random_walk"), kAccelK, 0.4 * kAccelK);
    EXPECT_DOUBLE_EQ(yaml_value(y, "update_rate"), kRate);
    EXPECT_NE(y.find("rostopic: /imu0"), std::string::npos) << y;
    EXPECT_DOUBLE_EQ(yaml_value(y, "inflation_factor"), 1.0);
    // The exact numbers: the largest axis of what the analysis measured (written %.9g).
    using noise::Term;
    const double n_max = largest(r, "gyro_", Term::RandomWalk);
    const double k_max = largest(r, "accel_", Term::RateRandomWalk);
    EXPECT_NEAR(yaml_value(y, "gyroscope_noise_density"), n_max, kPrinted9g * n_max);
    EXPECT_NEAR(yaml_value(y, "accelerometer_random_walk"), k_max, kPrinted9g * k_max);
    EXPECT_TRUE(m.model.notes.empty()) << m.model.notes.front();
}

TEST(Calib, InflationIsAppliedAndLabelled) {
    const auto& r = simulated_analysis();
    calib::ModelOptions o;
    o.inflation = 4;
    o.rostopic = "vn100/imu";
    const auto m = calib::noise_model(r, o);
    ASSERT_EQ(m.status, Status::Ok) << m.message;
    const auto plain = calib::noise_model(r, {});
    const double n4 = 4 * plain.model.gyro_noise_density.value;
    const double k4 = 4 * plain.model.accel_random_walk.value;
    for (const std::string& y : {calib::kalibr_yaml(m.model), calib::openvins_yaml(m.model)}) {
        EXPECT_NEAR(yaml_value(y, "gyroscope_noise_density"), n4, kPrinted9g * n4);
        EXPECT_NEAR(yaml_value(y, "accelerometer_random_walk"), k4, kPrinted9g * k4);
        EXPECT_DOUBLE_EQ(yaml_value(y, "inflation_factor"), 4.0);
        EXPECT_NE(y.find("# inflation factor: 4"), std::string::npos);
        EXPECT_NE(y.find("rostopic: /vn100/imu"), std::string::npos);
    }
    const std::string v = calib::vins_fusion_yaml(m.model);
    EXPECT_NEAR(yaml_value(v, "gyr_n"), n4, kPrinted9g * n4);
    EXPECT_NEAR(yaml_value(v, "acc_w"), k4, kPrinted9g * k4);
    EXPECT_NEAR(yaml_value(v, "g_norm"), std::sqrt(0.01 + 0.04 + 9.8 * 9.8), 0.01);
    const auto j = calib::parameters_json(r, m.model);
    EXPECT_EQ(j["inflation_factor"], 4.0);
    const auto& g = j["estimator"]["gyroscope_noise_density"];
    const double inflated = g["inflated"], measured = g["measured"];
    EXPECT_DOUBLE_EQ(inflated, 4 * measured);
    EXPECT_EQ(g["unit"], "rad/s/sqrt(Hz)");
    EXPECT_EQ(j["channels"].size(), 6u);
    EXPECT_TRUE(j["channels"][0]["fit"]["terms"].contains("B"));
}

TEST(Calib, MissingAccelerometerIsNamed) {
    auto s = simulated();
    s.channels.resize(3);  // gyro only
    pipeline::AnalyzeOptions opt;
    opt.allan_options.grid.kind = analysis::TauGrid::Kind::Octave;
    const auto r = pipeline::analyze(s, opt);
    ASSERT_EQ(r.status, Status::Ok);
    const auto m = calib::noise_model(r, {});
    EXPECT_EQ(m.status, Status::Error);
    EXPECT_NE(m.message.find("accel_"), std::string::npos) << m.message;
    calib::ModelOptions bad;
    bad.inflation = 0;
    EXPECT_EQ(calib::noise_model(simulated_analysis(), bad).status, Status::Error);
}
