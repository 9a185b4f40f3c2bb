// Datasheet profiles: the shipped files, load errors, search folders, comparison.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/units.hpp"
#include "test_data.hpp"

using namespace imuwb::noise;

namespace {

std::filesystem::path shipped() {
    return imuwb::test::source_dir() / "resources" / "datasheets";
}

void write(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

const char* kMinimal = R"json({"schema": "imuwb-datasheet/1", "model": "TEST-1",
  "sensors": {"gyro": {"quantity": "angular_rate", "specs": [
    {"parameter": "noise_density", "value": 0.0035, "unit": "deg/s/sqrt(Hz)", "source": "test"}]}}})json";

std::string error_of(const std::filesystem::path& p) {
    try {
        (void)load_datasheet(p);
    } catch (const DatasheetError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(Datasheet, ShippedProfilesLoadWithSources) {
    const auto lib = load_datasheets({shipped()});
    EXPECT_TRUE(lib.errors.empty()) << lib.errors.front();
    for (const char* model : {"VN-100", "VN-200", "VN-300"}) {
        const Datasheet* d = lib.find(model);
        ASSERT_NE(d, nullptr) << model;
        for (const auto& s : d->sensors)
            for (const auto& e : s.specs) {
                EXPECT_FALSE(e.source.empty()) << model << " " << e.json_path;
                // vectornav-protocol.md s.6: every performance row is UNVERIFIED.
                EXPECT_FALSE(e.verified) << model << " " << e.json_path;
            }
    }
    const Datasheet* vn100 = lib.find("vn-100");  // case-insensitive
    ASSERT_NE(vn100, nullptr);
    const SensorSpec* gyro = vn100->sensor_for_channel("gyro_y");
    ASSERT_NE(gyro, nullptr);
    EXPECT_EQ(gyro->quantity, SensorQuantity::AngularRate);
    ASSERT_FALSE(gyro->specs.empty());
    EXPECT_EQ(gyro->specs[0].parameter, SpecParameter::NoiseDensity);
    EXPECT_DOUBLE_EQ(gyro->specs[0].value, 0.0035);
    // The reference's 6.11e-5 rad/s/sqrt(Hz) for 0.0035 deg/s/sqrt(Hz) (3 digits).
    EXPECT_NEAR(convert(gyro->specs[0].value, gyro->specs[0].unit, "rad/s/sqrt(Hz)"), 6.11e-5,
                0.005e-5);
    const SensorSpec* accel = vn100->sensor("accel");
    ASSERT_NE(accel, nullptr);
    EXPECT_EQ(accel->specs[0].unit, "mg/sqrt(Hz)");
    EXPECT_DOUBLE_EQ(accel->specs[0].value, 0.14);
}

TEST(Datasheet, LoadErrorsNameTheFileAndTheJsonPath) {
    const auto dir = imuwb::test::scratch_dir("noise_datasheet_errors");
    std::string bad_value = kMinimal;
    bad_value.replace(bad_value.find("0.0035"), 6, "\"x\"");
    write(dir / "bad_value.json", bad_value);
    std::string m = error_of(dir / "bad_value.json");
    EXPECT_NE(m.find("bad_value.json"), std::string::npos) << m;
    EXPECT_NE(m.find("/sensors/gyro/specs/0/value"), std::string::npos) << m;
    EXPECT_NE(m.find("expected a number"), std::string::npos) << m;

    std::string bad_unit = kMinimal;
    bad_unit.replace(bad_unit.find("deg/s/sqrt(Hz)"), 14, "deg/h");
    write(dir / "bad_unit.json", bad_unit);
    m = error_of(dir / "bad_unit.json");
    EXPECT_NE(m.find("/sensors/gyro/specs/0/unit"), std::string::npos) << m;
    EXPECT_NE(m.find("rad/s/sqrt(Hz)"), std::string::npos) << m;

    std::string no_source = kMinimal;
    no_source.replace(no_source.find(", \"source\": \"test\""), 18, "");
    write(dir / "no_source.json", no_source);
    m = error_of(dir / "no_source.json");
    EXPECT_NE(m.find("/sensors/gyro/specs/0/source: missing"), std::string::npos) << m;

    write(dir / "broken.json", "{\"schema\": ");
    m = error_of(dir / "broken.json");
    EXPECT_NE(m.find("broken.json"), std::string::npos) << m;
    EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;

    std::string bad_quantity = kMinimal;
    bad_quantity.replace(bad_quantity.find("angular_rate"), 12, "spin");
    write(dir / "bad_quantity.json", bad_quantity);
    m = error_of(dir / "bad_quantity.json");
    EXPECT_NE(m.find("/sensors/gyro/quantity"), std::string::npos) << m;
}

TEST(Datasheet, LaterFoldersOverrideAndBadFilesDoNotStopTheOthers) {
    const auto a = imuwb::test::scratch_dir("noise_datasheet_a");
    const auto b = imuwb::test::scratch_dir("noise_datasheet_b");
    write(a / "test1.json", kMinimal);
    std::string user = kMinimal;
    user.replace(user.find("0.0035"), 6, "0.0050");
    write(b / "mine.json", user);
    write(b / "zz_broken.json", "[");
    const auto lib = load_datasheets({a, b, a / "does-not-exist"});
    ASSERT_EQ(lib.errors.size(), 1u);
    EXPECT_NE(lib.errors[0].find("zz_broken.json"), std::string::npos);
    const Datasheet* d = lib.find("TEST-1");
    ASSERT_NE(d, nullptr);
    EXPECT_DOUBLE_EQ(d->sensors.at(0).specs.at(0).value, 0.005);
    EXPECT_EQ(lib.searched.size(), 2u);
}

TEST(Datasheet, DefaultFoldersIncludeSourceTreeUserFolderAndEnvironment) {
    const auto cfg = imuwb::test::scratch_dir("noise_datasheet_xdg");
    ::setenv("XDG_CONFIG_HOME", cfg.c_str(), 1);
    ::setenv("IMUWB_DATASHEET_PATH", "/tmp/imuwb-a:/tmp/imuwb-b", 1);
    const auto dirs = default_datasheet_dirs("/opt/imuwb/bin");
    ::unsetenv("IMUWB_DATASHEET_PATH");
    ::unsetenv("XDG_CONFIG_HOME");
    auto has = [&dirs](const std::filesystem::path& p) {
        for (const auto& d : dirs)
            if (d == p) return true;
        return false;
    };
    EXPECT_TRUE(has(cfg / "imu-workbench" / "datasheets"));
    EXPECT_TRUE(has("/tmp/imuwb-a"));
    // The program's own profiles: $IMUWB_DATA_DIR (CTest sets it) first, lowest priority.
    ASSERT_NE(std::getenv("IMUWB_DATA_DIR"), nullptr);
    EXPECT_EQ(dirs.front(), std::filesystem::path(std::getenv("IMUWB_DATA_DIR")) / "datasheets");
    EXPECT_EQ(dirs.back(), std::filesystem::path("/tmp/imuwb-b"));  // highest priority last
}

// No build-machine path is compiled in: without $IMUWB_DATA_DIR the profiles are found beside the
// executable as the package lays them out (<prefix>/bin -> <prefix>/share/imu-workbench), else
// in /usr/share/imu-workbench.
TEST(Datasheet, ProgramProfilesAreFoundBesideTheExecutableOrInUsrShare) {
    namespace fs = std::filesystem;
    const std::string saved = std::getenv("IMUWB_DATA_DIR") ? std::getenv("IMUWB_DATA_DIR") : "";
    ::unsetenv("IMUWB_DATA_DIR");
    const fs::path prefix = imuwb::test::scratch_dir("noise_datasheet_prefix");
    fs::create_directories(prefix / "bin");
    fs::create_directories(prefix / "share/imu-workbench/datasheets");
    const auto beside = default_datasheet_dirs(prefix / "bin");
    const auto bare = default_datasheet_dirs(prefix / "nothing-here" / "bin");
    if (!saved.empty()) ::setenv("IMUWB_DATA_DIR", saved.c_str(), 1);
    EXPECT_EQ(beside.front(), prefix / "share/imu-workbench/datasheets");
    EXPECT_EQ(bare.front(), fs::path("/usr/share/imu-workbench/datasheets"));
    for (const auto& d : bare)
        EXPECT_EQ(d.string().find(imuwb::test::source_dir().string() + "/resources"),
                  std::string::npos)
            << d;
}

// The build tree's share/imu-workbench/datasheets is the source's resources/datasheets.
TEST(Datasheet, BuildTreeCarriesTheShippedProfiles) {
    namespace fs = std::filesystem;
    ASSERT_NE(std::getenv("IMUWB_DATA_DIR"), nullptr);
    const fs::path built = fs::path(std::getenv("IMUWB_DATA_DIR")) / "datasheets";
    int n = 0;
    for (const auto& e : fs::directory_iterator(shipped())) {
        if (e.path().extension() != ".json") continue;
        SCOPED_TRACE(e.path().filename().string());
        EXPECT_EQ(imuwb::test::read_file(built / e.path().filename()),
                  imuwb::test::read_file(e.path()));
        ++n;
    }
    EXPECT_GE(n, 3);
}

TEST(Datasheet, CompareGivesRatioVerdictAndBothUnits) {
    const auto lib = load_datasheets({shipped()});
    const Datasheet* vn100 = lib.find("VN-100");
    ASSERT_NE(vn100, nullptr);
    NoiseParams m;
    m.quantity = SensorQuantity::AngularRate;
    const double spec_n = 0.0035 * std::numbers::pi / 180.0;  // rad/s/sqrt(Hz), by hand
    m.fit[Term::RandomWalk] = {
        Term::RandomWalk, true, "", 0.5 * spec_n, 0.01 * spec_n, std::nan(""),
        "rad/s/sqrt(Hz)", 0.01, 10, 20,           std::nan(""),  ""};
    m.fit[Term::RateRandomWalk].resolved = false;
    m.fit[Term::RateRandomWalk].reason = "not detectable";
    m.slope[Term::RateRandomWalk].resolved = false;
    // sigma_min twice the 10 deg/h limit, with a tight interval.
    const double ten_dph = 10.0 * std::numbers::pi / 180.0 / 3600.0;
    m.sigma_min = 2.0 * ten_dph;
    m.sigma_min_lo = 1.9 * ten_dph;
    m.sigma_min_hi = 2.1 * ten_dph;
    m.minimum_is_interior = true;
    const auto rows = compare(m, *vn100->sensor("gyro"));
    ASSERT_GE(rows.size(), 3u);  // two noise densities, one bias stability (no K in the file)
    const auto& n = rows[0];
    ASSERT_TRUE(n.available);
    EXPECT_NEAR(n.ratio, 0.5, 1e-3);  // spec_si uses the unit layer, the truth is by hand
    // The VN-100's noise density is a typical figure: a ratio, never within or outside.
    EXPECT_EQ(n.verdict, Verdict::Typical);
    EXPECT_EQ(verdict_label(n), "0.50x typical");
    EXPECT_EQ(n.text.find("within"), std::string::npos) << n.text;
    EXPECT_NEAR(n.measured_in_spec_unit, 0.00175, 1e-8);
    EXPECT_NE(n.text.find("deg/s/sqrt(Hz)"), std::string::npos) << n.text;
    EXPECT_NE(n.text.find("rad/s/sqrt(Hz)"), std::string::npos) << n.text;
    EXPECT_NE(n.text.find("UNVERIFIED"), std::string::npos) << n.text;
    bool saw_bias = false;
    for (const auto& c : rows) {
        if (c.spec.parameter != SpecParameter::BiasInstability) continue;
        saw_bias = true;
        EXPECT_EQ(c.measured_name, "sigma_min");
        EXPECT_NEAR(c.ratio, 2.0, 1e-9);
        EXPECT_EQ(c.verdict, Verdict::Outside);
        EXPECT_NEAR(c.measured_in_spec_unit, 20.0, 1e-9);
    }
    EXPECT_TRUE(saw_bias);
    // Marginal: the 2-sigma band straddles the limit.
    m.sigma_min = 1.0 * ten_dph;
    m.sigma_min_lo = 0.8 * ten_dph;
    m.sigma_min_hi = 1.2 * ten_dph;
    for (const auto& c : compare(m, *vn100->sensor("gyro")))
        if (c.spec.parameter == SpecParameter::BiasInstability) {
            EXPECT_EQ(c.verdict, Verdict::Marginal);
        }
    // A minimum at the last point: the floor is not in the record, whatever the ratio says.
    m.minimum_is_interior = false;
    m.tau0 = 0.025;
    m.samples = 36400;
    m.tau_at_min = 227.4;
    for (const auto& c : compare(m, *vn100->sensor("gyro")))
        if (c.spec.parameter == SpecParameter::BiasInstability) {
            EXPECT_EQ(c.verdict, Verdict::NotReached);
            EXPECT_EQ(verdict_label(c), "not reached");
            EXPECT_NE(c.reason.find("too short to see bias instability (needs > 1.82e+03 s)"),
                      std::string::npos)
                << c.reason;
            EXPECT_NE(c.reason.find("(910 s)"), std::string::npos) << c.reason;
        }
    // A measured value a hair under a typical figure is not "marginal": the ratio only.
    m.fit[Term::RandomWalk].value = 0.001372 / 0.001373 * spec_n;
    m.fit[Term::RandomWalk].uncertainty = 0.05 * spec_n;
    {
        const auto again = compare(m, *vn100->sensor("gyro"));
        ASSERT_EQ(again[0].spec.unit, "deg/s/sqrt(Hz)");
        EXPECT_EQ(again[0].verdict, Verdict::Typical);
        EXPECT_EQ(verdict_label(again[0]), "1.00x typical");
    }
    // Accel K (Kalibr random walk) not resolved: no made-up ratio.
    NoiseParams a;
    a.quantity = SensorQuantity::SpecificForce;
    a.fit[Term::RateRandomWalk].reason = "the fit leaves this term at zero";
    for (const auto& c : compare(a, *vn100->sensor("accel"))) {
        if (c.spec.parameter != SpecParameter::RateRandomWalk) continue;
        EXPECT_FALSE(c.available);
        EXPECT_EQ(c.verdict, Verdict::NotCompared);
        EXPECT_NE(c.reason.find("not resolved"), std::string::npos) << c.reason;
    }
}

// Regression: `--datasheet vn100` found nothing because the model is spelled "VN-100".
TEST(DatasheetLibrary, FindIgnoresCaseAndPunctuationAndAcceptsTheFileStem) {
    const auto lib = imuwb::noise::load_datasheets({shipped()});
    ASSERT_NE(lib.find("VN-100"), nullptr);
    EXPECT_EQ(lib.find("vn100"), lib.find("VN-100"));
    EXPECT_EQ(lib.find("Vn_100"), lib.find("VN-100"));
    EXPECT_EQ(lib.find("vn-1000"), nullptr);
}
