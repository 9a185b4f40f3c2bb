// `imuwb report` on a folder: one report per session, a summary table, a bad file named and
// the others still reported. The sessions are analysed on two threads.
#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/matlab/mat_file.hpp"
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

// Every reader is safe on the batch's worker threads (issue: a batch of several ROS 1 bags lost
// one to rosbag_storage's plugin loader; matio's log handler and HDF5 are process-wide too). One
// file of every format, each twice, loaded two at a time, must give exactly the summary rows of a
// one-at-a-time run of the same files. Under ThreadSanitizer (label threads) too.
TEST(RenderBatch, EveryFormatTwiceConcurrentlyGivesTheSequentialRows) {
    namespace fs = std::filesystem;
    const char* const kFiles[] = {
        "raw-logs/calibration_circle.txt",      // raw VectorNav log
        "serial-captures/ascii-only.bin",       // serial capture
        "ros2-mcap/11sec_motion_0.csv",         // CSV
        "ros1-bag-raw-string/imu.bag",          // ROS 1 bag (rosbag_storage)
        "ros1-bag-custom-msg/nitin.bag",        // ROS 1 bag, custom message
        "ros2-mcap/11sec_motion_0.mcap",        // ROS 2 MCAP
        "ros2-sqlite/Adrian_stationary_0.db3",  // ROS 2 sqlite
        "matlab/stationary_imu_data.mat",       // MATLAB (matio)
    };
    // The batch takes the folder's files in name order, two at a time: "NNa-" and "NNb-" put the
    // two copies of each file side by side, so that each pair is the same reader twice at once.
    const fs::path in = test::scratch_dir("render_batch_formats_in");
    const fs::path work = test::scratch_dir("render_batch_formats_work");
    std::vector<std::string> names;
    auto add_twice = [&](const fs::path& src) {
        const std::string n = std::to_string(10 + names.size()) + "-" + src.filename().string();
        fs::copy_file(src, in / (n.substr(0, 2) + "a" + n.substr(2)));
        fs::copy_file(src, in / (n.substr(0, 2) + "b" + n.substr(2)));
        names.push_back(n);
    };
    for (const char* rel : kFiles) {
        IMUWB_REQUIRE_SHARED(src, rel);
        add_twice(src);
    }
    // Our own session and a v7.3 MAT-file (HDF5, matio), written here.
    ASSERT_EQ(
        test::imuwb_run({"simulate", "--duration", "120", "--out", (work / "sim.imuwb").string()})
            .code,
        0);
    add_twice(work / "sim.imuwb");
    const auto sim = io::open_session(work / "sim.imuwb");
    ASSERT_EQ(sim.status, Status::Ok) << sim.message;
    matlab::WriteOptions v73;
    v73.version = matlab::MatVersion::V73;
    matlab::write_mat(sim.session, work / "sim73.mat", v73);
    add_twice(work / "sim73.mat");
    const int copied = static_cast<int>(2 * names.size());

    const fs::path par = test::scratch_dir("render_batch_formats_par");
    const fs::path seq = test::scratch_dir("render_batch_formats_seq");
    const auto rp = test::imuwb_run(
        {"report", in.string(), "--out", par.string(), "--format", "html", "--jobs", "2"});
    const auto rs = test::imuwb_run(
        {"report", in.string(), "--out", seq.string(), "--format", "html", "--jobs", "1"});
    EXPECT_EQ(rp.code, 0) << rp.err;
    EXPECT_EQ(rs.code, 0) << rs.err;
    auto rows = [](const fs::path& dir) {
        std::string csv = test::read_file(dir / "summary.csv");
        for (std::size_t p; (p = csv.find(dir.string())) != std::string::npos;)
            csv.replace(p, dir.string().size(), "OUT");
        return csv;
    };
    const std::string a = rows(par), b = rows(seq);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a.find("FAILED"), std::string::npos) << a;
    EXPECT_EQ(static_cast<int>(std::count(a.begin(), a.end(), '\n')), copied + 1) << a;  // + header
    for (const std::string& n : names) {
        EXPECT_NE(a.find(n.substr(0, 2) + "a" + n.substr(2)), std::string::npos) << n;
        EXPECT_NE(a.find(n.substr(0, 2) + "b" + n.substr(2)), std::string::npos) << n;
    }
}

// A file that fails says why in the summary document too, and the exit status counts failures.
TEST(RenderBatch, FailuresAreExplainedInTheSummaryAndCountedInTheExitStatus) {
    const auto in = test::scratch_dir("render_batch_fail_in");
    const auto out = test::scratch_dir("render_batch_fail_out");
    test::VnLogSpec spec;
    spec.lines = 2000;
    test::write_vn_log(in / "good.txt", spec);
    std::ofstream(in / "broken.csv") << "a,b\n1,2\nx\n";
    std::ofstream(in / "empty.bag") << "";
    const auto r = test::imuwb_run({"report", in.string(), "--out", out.string()});
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.out.find("2 of 3 files failed"), std::string::npos) << r.out;
    const std::string pdf = test::pdf_text(out / "summary.pdf");
    const std::string csv = test::read_file(out / "summary.csv");
    for (const char* bad : {"broken.csv", "empty.bag"}) {
        SCOPED_TRACE(bad);
        // The reason as the CSV gives it, and the same words in the PDF.
        const auto p = csv.find(bad);
        ASSERT_NE(p, std::string::npos) << csv;
        const std::string line = csv.substr(p, csv.find('\n', p) - p);
        const auto f = line.find("FAILED: ");
        ASSERT_NE(f, std::string::npos) << line;
        const std::string why = line.substr(f + 8, 30);
        EXPECT_NE(pdf.find(bad), std::string::npos) << pdf;
        std::string flat = pdf;  // pdftotext wraps lines
        for (char& c : flat)
            if (c == '\n') c = ' ';
        std::string w = why;
        if (!w.empty() && w.back() == '"') w.pop_back();
        EXPECT_NE(flat.find(w.substr(0, 20)), std::string::npos) << why << "\n" << pdf;
    }
}
