// Noise terms read from real stationary VN-100 recordings by other people (../shared/data):
// none may be physically impossible (a term's line above the curve it was read from), and the
// disturbance of the shared MATLAB file (a bump near 8 s on the gyros) is a sinusoid, the same
// on the axes that show it, and no noise term.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "imuwb/analysis/uncertainty.hpp"
#include "imuwb/io/open.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "test_data.hpp"

using namespace imuwb;

namespace {

// The physical rule, computed here from the Allan points: one-sided 99.9 % upper bound,
// points with m >= 10.
constexpr double kBoundLevel = 0.999;
constexpr double kBoundMinFactor = 10.0;
// A rate record's point has no more edf than white rate noise gives it (NIST SP 1065 Table 5),
// as the noise estimate uses; the Allan result's own edf can be larger on a bump.
double white_fm_edf(double n_phase, double m) {
    return (3.0 * (n_phase - 1.0) / (2.0 * m) - 2.0 * (n_phase - 2.0) / n_phase) * 4.0 * m * m /
           (4.0 * m * m + 5.0);
}

int check_every_term(const pipeline::AnalysisReport& r, const std::string& file) {
    int checked = 0;
    for (const auto& c : r.channels) {
        if (!c.noise || c.noise->status != Status::Ok) continue;
        const auto& allan = c.allan;
        for (const noise::MethodResult* m : {&c.noise->slope, &c.noise->fit})
            for (const auto& e : m->terms) {
                if (!e.resolved) continue;
                ++checked;
                for (const auto& p : allan.points) {
                    if (static_cast<double>(p.m) < kBoundMinFactor || !(p.dev > 0)) continue;
                    const double wfm = white_fm_edf(static_cast<double>(allan.samples) + 1.0,
                                                    static_cast<double>(p.m));
                    const double edf = p.edf > 0 ? std::min(p.edf, wfm) : wfm;
                    const double q = analysis::chi2_quantile(1.0 - kBoundLevel, edf);
                    const double hi = std::max(p.hi, p.dev * std::sqrt(edf / q));
                    const double line = e.value * std::sqrt(noise::term_basis(e.term, p.tau));
                    EXPECT_LE(line, hi * (1.0 + 1e-9))
                        << file << " " << c.name << " " << m->method << " " << noise::symbol(e.term)
                        << " = " << e.value << " is " << line / hi
                        << " times the curve's 99.9 % bound at tau " << p.tau << " s";
                }
            }
    }
    return checked;
}

pipeline::AnalysisReport analyse(const std::filesystem::path& p, std::optional<double> t0 = {},
                                 std::optional<double> t1 = {}) {
    const auto loaded = io::open_session(p);
    EXPECT_TRUE(loaded.ok()) << loaded.message;
    pipeline::AnalyzeOptions o;
    o.t_begin = t0;
    o.t_end = t1;
    const auto r = pipeline::analyze(loaded.session, o);
    EXPECT_EQ(r.status, Status::Ok) << r.message;
    return r;
}

}  // namespace

TEST(RealNoise, NoReportedTermRisesAboveItsCurveOnSharedStationaryRecordings) {
    const char* files[] = {"matlab/stationary_imu_data.mat", "ros1-bag-custom-msg/nitin.bag",
                           "ros2-sqlite/Adrian_stationary_0.db3",
                           "csv-export/stationary_data_5min_0.csv",
                           "vnymr-course-sample/imu_data.txt"};
    int checked = 0;
    for (const char* f : files) {
        IMUWB_REQUIRE_SHARED(path, f);
        checked += check_every_term(analyse(path), f);
    }
    IMUWB_REQUIRE_SHARED(mat, "matlab/stationary_imu_data.mat");
    checked += check_every_term(analyse(mat, 230.0, 1140.0), "the MATLAB file, 230-1140 s");
    EXPECT_GT(checked, 40) << "too few resolved terms to have tested anything";
}

TEST(RealNoise, TheMatlabFilesBumpIsOneSinusoidOnBothLevelGyroAxes) {
    IMUWB_REQUIRE_SHARED(mat, "matlab/stationary_imu_data.mat");
    const auto r = analyse(mat, 230.0, 1140.0);  // the stationary part (issue 13)
    const auto* x = r.find("gyro_x");
    const auto* y = r.find("gyro_y");
    ASSERT_TRUE(x && y && x->noise && y->noise);
    const auto& px = x->noise->fit.periodic;
    const auto& py = y->noise->fit.periodic;
    ASSERT_TRUE(px.found) << px.reason;
    ASSERT_TRUE(py.found) << py.reason;
    // The bump tops between 6 and 12 s on the curve (read off the plot), a period of 16-32 s.
    EXPECT_GT(px.tau_peak, 6.0);
    EXPECT_LT(px.tau_peak, 12.0);
    // One disturbance: both axes see the same frequency (5 %), gyro_x more strongly.
    EXPECT_NEAR(py.frequency_hz, px.frequency_hz, 0.05 * px.frequency_hz);
    EXPECT_GT(px.amplitude, py.amplitude);
    // The spectrum of the rate has the same peak, where the Allan fit put it (within 30 %, the
    // bump's frequency being read off a broad hump) and as strong (within a factor 2).
    const auto& sx = px.spectrum;
    ASSERT_TRUE(sx.checked) << sx.note;
    EXPECT_TRUE(sx.found) << sx.note << ": ratio " << sx.ratio << ", needed " << sx.threshold;
    EXPECT_NEAR(sx.frequency_hz, px.frequency_hz, 0.3 * px.frequency_hz) << sx.note;
    EXPECT_GT(sx.amplitude, 0.5 * px.amplitude);
    EXPECT_LT(sx.amplitude, 2.0 * px.amplitude);
    // And it is no noise term: the slope method read neither K nor Q from its sides.
    EXPECT_FALSE(x->noise->slope[noise::Term::RateRandomWalk].resolved)
        << x->noise->slope[noise::Term::RateRandomWalk].value;
    EXPECT_FALSE(x->noise->slope[noise::Term::Quantization].resolved);
}

TEST(RealNoise, TheMatlabFilesDisturbedStartIsFoundAndRangeAutoSkipsIt) {
    IMUWB_REQUIRE_SHARED(mat, "matlab/stationary_imu_data.mat");
    const auto loaded = io::open_session(mat);
    ASSERT_TRUE(loaded.ok()) << loaded.message;
    const auto st = pipeline::stationarity_of(loaded.session);
    ASSERT_TRUE(st.checked);
    EXPECT_FALSE(st.stationary);
    // The unit is handled at the start and bumped at about 225 s (window stds 5 and 60 times
    // the record's); the rest, to the end at 1144 s, is stationary.
    ASSERT_GE(st.disturbed.size(), 2u) << st.text;
    EXPECT_LT(st.disturbed.front().begin, 1.0) << st.text;
    EXPECT_GT(st.proposed.begin, 225.0) << st.text;
    EXPECT_LT(st.proposed.begin, 250.0) << st.text;
    EXPECT_GT(st.proposed.end, 1140.0) << st.text;
    pipeline::AnalyzeOptions o;
    o.auto_range = true;
    o.channels = {"gyro_x"};
    const auto r = pipeline::analyze(loaded.session, o);
    ASSERT_EQ(r.status, Status::Ok) << r.message;
    EXPECT_NEAR(r.t_begin, st.proposed.begin, 0.05);
    bool said = false;
    for (const auto& n : r.notes)
        said = said || n.find("range auto") != std::string::npos;
    EXPECT_TRUE(said);
    // The whole record analysed: a note says it is not stationary.
    o.auto_range = false;
    const auto whole = pipeline::analyze(loaded.session, o);
    bool warned = false;
    for (const auto& n : whole.notes)
        warned = warned || n.find("not stationary") != std::string::npos;
    EXPECT_TRUE(warned);
}
