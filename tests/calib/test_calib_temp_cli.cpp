// `imuwb calibrate temp` on a warm-up the virtual VN-100 recorded ($VNIMU, which carries the
// temperature): the bias tempco it was given comes back per axis, the axes without one show none,
// and the table and JSON carry the model.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../render/cli_run.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

// The simulator's bias instability wanders over the warm-up as a temperature dependence would:
// a single warm-up cannot tell them apart (the fit's chi2/dof says so). 10 % of the tempco is
// what it leaves on this record (seed 1: 2.6 % on gyro_x).
constexpr double kSlopeRelTol = 0.10;

const nlohmann::json& channel(const nlohmann::json& j, const std::string& name) {
    for (const auto& c : j["channels"])
        if (c["name"] == name) return c;
    ADD_FAILURE() << "no channel " << name;
    static const nlohmann::json none;
    return none;
}

}  // namespace

TEST(CalibTempCli, AWarmUpsTempcoIsRecoveredPerAxis) {
    const auto dir = test::scratch_dir("calib_temp_cli");
    const auto rec = dir / "warm.imuwb";
    auto r = test::imuwb_run({"simulate", "--duration", "3600", "--rate", "20", "--type", "IMU",
                              "--noise", "warmup=20,warmup_tau=900,gyro_x.tc=2e-4,accel_z.tc=3e-3",
                              "--out", rec.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto table = dir / "tc.csv";
    const auto html = dir / "temp.html";
    r = test::imuwb_run({"calibrate", "temp", rec.string(), "--json", "--table", table.string(),
                         "--report", html.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["t_min_degc"].get<double>(), 25.0, 0.5);
    EXPECT_NEAR(j["t_max_degc"].get<double>(), 25.0 + 20.0 * (1 - std::exp(-4.0)), 0.5);
    const auto& gx = channel(j, "gyro_x");
    EXPECT_GE(gx["order"].get<int>(), 1);
    EXPECT_NEAR(gx["slope_per_degc"].get<double>(), 2e-4, kSlopeRelTol * 2e-4);
    const auto& az = channel(j, "accel_z");
    EXPECT_NEAR(az["slope_per_degc"].get<double>(), 3e-3, kSlopeRelTol * 3e-3);
    // No tempco on gyro_y and accel_x: what they show is the wandering bias, far below the others.
    EXPECT_LT(std::fabs(channel(j, "gyro_y")["slope_per_degc"].get<double>()), kSlopeRelTol * 2e-4);
    EXPECT_LT(std::fabs(channel(j, "accel_x")["slope_per_degc"].get<double>()),
              kSlopeRelTol * 3e-3);
    // The fit only ever lowers the spread.
    for (const auto& c : j["channels"])
        EXPECT_LE(c["rms_after"].get<double>(), c["rms_before"].get<double>()) << c["name"];
    std::ifstream h(html);
    std::stringstream page;
    page << h.rdbuf();
    EXPECT_NE(page.str().find("Bias against temperature"), std::string::npos);
    EXPECT_NE(page.str().find("gyro_x (order"), std::string::npos);
    std::ifstream f(table);
    std::string header, row;
    ASSERT_TRUE(std::getline(f, header));
    EXPECT_EQ(header.rfind("channel,unit,order,t_ref_degc", 0), 0u) << header;
    int rows = 0;
    while (std::getline(f, row))
        rows += !row.empty();
    EXPECT_EQ(rows, 6);
}

TEST(CalibTempCli, ARecordWithoutTemperatureOrSwingIsAClearError) {
    const auto dir = test::scratch_dir("calib_temp_cli_bad");
    const auto ymr = dir / "ymr.imuwb";
    ASSERT_EQ(test::imuwb_run({"simulate", "--duration", "60", "--out", ymr.string()}).code, 0);
    auto r = test::imuwb_run({"calibrate", "temp", ymr.string()});
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("no temperature channel"), std::string::npos) << r.err;
    const auto flat = dir / "flat.imuwb";
    ASSERT_EQ(
        test::imuwb_run({"simulate", "--duration", "120", "--type", "IMU", "--out", flat.string()})
            .code,
        0);
    r = test::imuwb_run({"calibrate", "temp", flat.string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no temperature dependence can be resolved"), std::string::npos) << r.err;
}

TEST(CalibReports, TheMagReportCarriesTheRegisterCommandAndTheFigures) {
    const auto dir = test::scratch_dir("calib_reports");
    const auto rec = dir / "tumble.imuwb";
    ASSERT_EQ(test::imuwb_run({"simulate", "--duration", "20", "--rate", "100", "--noise",
                               "tumble=90,hard_x_uT=12,soft_xy=0.05", "--out", rec.string()})
                  .code,
              0);
    const auto html = dir / "mag.html";
    auto r =
        test::imuwb_run({"calibrate", "mag", rec.string(), "--json", "--report", html.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    std::ifstream f(html);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    EXPECT_NE(text.find("Magnetometer hard and soft iron"), std::string::npos);
    EXPECT_NE(text.find(j["register23"].get<std::string>()), std::string::npos);
    std::size_t svgs = 0;
    for (auto p = text.find("<svg"); p != std::string::npos; p = text.find("<svg", p + 1))
        ++svgs;
    EXPECT_EQ(svgs, 7u);  // three projections before, three after, the magnitudes
    const auto pdf = dir / "mag.pdf";
    r = test::imuwb_run({"calibrate", "mag", rec.string(), "--report", pdf.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream p(pdf, std::ios::binary);
    std::string head(5, '\0');
    p.read(head.data(), 5);
    EXPECT_EQ(head, "%PDF-");
    r = test::imuwb_run({"calibrate", "mag", rec.string(), "--report", (dir / "x.txt").string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("must end in .pdf or .html"), std::string::npos) << r.err;
}
