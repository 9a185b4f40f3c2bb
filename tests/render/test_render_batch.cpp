// `imuwb report` on a folder: one report per session, a summary table, a bad file named and
// the others still reported. The sessions are analysed on two threads.
#include <fstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "render_test_util.hpp"
#include "test_data.hpp"
#include "vn_log.hpp"

using namespace imuwb;

TEST(RenderBatch, FolderGivesOneReportEachAndASummary) {
    const auto in = test::scratch_dir("render_batch_in");
    const auto out = test::scratch_dir("render_batch_out") / "reports";
    for (unsigned k = 0; k < 3; ++k) {
        test::VnLogSpec spec;
        spec.lines = 4000;
        spec.seed = 100 + k;
        spec.gyro_sigma = 4e-4 * (1 + k);  // unit k is (1 + k) times noisier
        test::write_vn_log(in / ("unit" + std::to_string(k) + ".txt"), spec);
    }
    std::ofstream(in / "broken.csv") << "a,b\n1,2\nx\n";
    const auto r = test::imuwb_run({"report", in.string(), "--out", out.string()});
    EXPECT_EQ(r.code, 1) << "one file failed";
    EXPECT_NE(r.err.find("broken.csv"), std::string::npos) << r.err;
    for (unsigned k = 0; k < 3; ++k) {
        const auto pdf = out / ("unit" + std::to_string(k) + ".pdf");
        ASSERT_TRUE(std::filesystem::exists(pdf)) << pdf;
        EXPECT_NE(test::pdf_text(pdf).find("5. Noise parameters"), std::string::npos);
    }
    const std::string csv = test::read_file(out / "summary.csv");
    EXPECT_NE(csv.find("unit0.txt,4000,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("unit2.txt,4000,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("broken.csv"), std::string::npos) << csv;
    EXPECT_NE(csv.find("FAILED"), std::string::npos) << csv;
    // The gyro N column orders the units by their noise.
    auto gyro_n = [&](const std::string& unit) {
        const auto p = csv.find(unit + ",");
        std::string line = csv.substr(p, csv.find('\n', p) - p);
        for (int i = 0; i < 4; ++i)
            line = line.substr(line.find(',') + 1);
        return std::stod(line.substr(0, line.find(',')));
    };
    EXPECT_NEAR(gyro_n("unit2.txt") / gyro_n("unit0.txt"), 3.0, 0.3);
    EXPECT_NE(test::pdf_text(out / "summary.pdf").find("unit1.txt"), std::string::npos);
}
