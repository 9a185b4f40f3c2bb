// The workstation's pure parts: the display decimator keeps every extreme, the display units are
// the core's conversions, and the table writers write what the table holds.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/common/axis_ticks.hpp"
#include "imuwb/common/label_layout.hpp"

#include "decimator.hpp"
#include "display_units.hpp"
#include "live_buffer.hpp"
#include "table_export.hpp"

namespace {

using imuwb::ui::Decimator;

// Uniform doubles in [0, 1) from xorshift64 (portable, seeded).
struct XorShift {
    std::uint64_t s;
    double operator()() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        return static_cast<double>(s >> 11) * 0x1p-53;
    }
};

TEST(Decimator, KeepsASingleSpikeAmongAMillionSamples) {
    const std::size_t n = 1'000'000;
    std::vector<double> t(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = static_cast<double>(i) * 0.005;
        y[i] = std::sin(static_cast<double>(i) * 1e-3);
    }
    y[500'123] = 25.0;   // one-sample spike up
    y[777'777] = -30.0;  // and down
    Decimator d(t, y);
    const auto pts = d.points(t.front(), t.back(), 800);
    EXPECT_LE(pts.size(), 4 * 800 + 2);
    EXPECT_GT(pts.size(), 800);
    double hi = -1e9, lo = 1e9;
    for (const auto& p : pts) {
        hi = std::max(hi, p.y());
        lo = std::min(lo, p.y());
    }
    EXPECT_EQ(hi, 25.0);
    EXPECT_EQ(lo, -30.0);
    // Points are in time order, so the line is drawn left to right.
    for (qsizetype i = 1; i < pts.size(); ++i)
        ASSERT_LE(pts[i - 1].x(), pts[i].x());
    double a = 0, b = 0;
    ASSERT_TRUE(d.range(2000.0, 2600.0, a, b));
    EXPECT_EQ(b, 25.0);
    ASSERT_TRUE(d.range(3000.0, 4000.0, a, b));
    EXPECT_EQ(a, -30.0);
}

// The min/max pyramid (levels of 256, 2048, ... samples) against a plain scan: the range of any
// span is exact, and a zoomed-out view (columns snapped to block edges) still draws the span's
// extremes, in time order, with at most 2 points a column.
TEST(Decimator, PyramidAgreesWithAPlainScanOnRandomSpans) {
    const std::size_t n = 3'000'000;  // 11719 blocks: five levels
    std::vector<double> t(n);
    std::vector<float> y(n);
    XorShift next{0x9e3779b97f4a7c15ULL};
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = static_cast<double>(i) * 0.005;
        y[i] = static_cast<float>(next() - 0.5);
    }
    for (int k = 0; k < 40; ++k)  // spikes of either sign at random places
        y[static_cast<std::size_t>(next() * (n - 1))] =
            static_cast<float>((k % 2 ? 1 : -1) * (2 + k));
    y[1234567] = std::numeric_limits<float>::quiet_NaN();
    const Decimator d(t, imuwb::Samples(std::span<const float>(y)));
    for (int trial = 0; trial < 200; ++trial) {
        double a = next() * t.back(), b = next() * t.back();
        if (a > b) std::swap(a, b);
        if (trial % 4 == 0) b = std::min(t.back(), a + 3.0);  // short spans too
        const auto i0 = static_cast<std::size_t>(std::ceil(a / 0.005 - 1e-9));
        const auto i1 = std::min(n - 1, static_cast<std::size_t>(std::floor(b / 0.005 + 1e-9)));
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = i0; i <= i1; ++i)
            if (std::isfinite(y[i])) {
                lo = std::min(lo, static_cast<double>(y[i]));
                hi = std::max(hi, static_cast<double>(y[i]));
            }
        double rlo = 0, rhi = 0;
        ASSERT_TRUE(d.range(a, b, rlo, rhi)) << trial;
        ASSERT_EQ(rlo, lo) << trial << " [" << a << ", " << b << "]";
        ASSERT_EQ(rhi, hi) << trial << " [" << a << ", " << b << "]";
        const int pixels = 700;
        const auto pts = d.points(a, b, pixels, 1.0, true);
        ASSERT_LE(pts.size(), 4 * pixels + 2) << trial;  // every sample, when they are few
        // What is drawn also holds the one sample each side that makes the line reach the edges.
        for (const std::size_t e : {i0 > 0 ? i0 - 1 : i0, std::min(n - 1, i1 + 1)})
            if (std::isfinite(y[e])) {
                lo = std::min(lo, static_cast<double>(y[e]));
                hi = std::max(hi, static_cast<double>(y[e]));
            }
        double plo = INFINITY, phi = -INFINITY;
        for (qsizetype k = 0; k < pts.size(); ++k) {
            if (k) {
                ASSERT_LE(pts[k - 1].x(), pts[k].x()) << trial;
            }
            plo = std::min(plo, pts[k].y());
            phi = std::max(phi, pts[k].y());
        }
        ASSERT_EQ(plo, lo) << trial << " [" << a << ", " << b << "]";
        ASSERT_EQ(phi, hi) << trial << " [" << a << ", " << b << "]";
    }
}

// The live buffer's blocks (extremes, count, mean, M2 per 256 samples, kept as samples arrive
// and trimmed with them) against the samples themselves: the window's statistics are the plain
// ones, and a zoomed-out frame draws the window's extremes, through trims of the front.
TEST(LiveBuffer, BlockStatisticsAndPointsAgreeWithTheSamplesThroughTrims) {
    imuwb::ui::LiveBuffer buf(20000);  // trims at 25000 samples, to 20000 rounded to blocks
    XorShift next{0x2545F4914F6CDD1DULL};
    imuwb::link::LiveSample ls;
    ls.sample.fields = imuwb::protocol::field::Gyro | imuwb::protocol::field::Accel;
    for (int i = 0; i < 61234; ++i) {
        ls.host_ns = static_cast<std::int64_t>(i) * 1'250'000;  // 800 Hz
        ls.sample.gyro = {next() - 0.5, 1e-3 * next(), 0.0};
        ls.sample.accel = {9.80665 + 0.01 * (next() - 0.5), 0.0, 0.0};
        if (i % 997 == 0) ls.sample.gyro[0] = std::numeric_limits<double>::quiet_NaN();
        if (i == 50000) ls.sample.gyro[0] = 7.0;  // a spike in the window
        buf.append(ls);
        if (i % 9000 != 8999 && i != 61233) continue;
        ASSERT_LE(buf.size(), 25000u);
        for (const std::size_t c : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) {
            for (const double back : {3.0, 10.0, 1e9}) {  // the last 3 s, 10 s, all of it
                const double t0 = buf.latest() - back;
                const auto v = buf.since(c, t0);
                double n = 0, sum = 0, lo = INFINITY, hi = -INFINITY;
                for (double x : v)
                    if (std::isfinite(x)) {
                        ++n;
                        sum += x;
                        lo = std::min(lo, x);
                        hi = std::max(hi, x);
                    }
                const double mean = sum / n;
                double ss = 0;
                for (double x : v)
                    if (std::isfinite(x)) ss += (x - mean) * (x - mean);
                const auto st = buf.stats(c, t0);
                ASSERT_EQ(st.count, static_cast<std::size_t>(n)) << i << " " << c;
                EXPECT_NEAR(st.mean, mean, 1e-12 * std::max(1.0, std::abs(mean))) << i << " " << c;
                EXPECT_NEAR(st.stddev, std::sqrt(ss / (n - 1)), 1e-9 * std::sqrt(ss / (n - 1)))
                    << i << " " << c;
                EXPECT_EQ(st.min, lo);
                EXPECT_EQ(st.max, hi);
                const auto pts = buf.points(c, t0, buf.latest(), 40);
                double plo = INFINITY, phi = -INFINITY;
                for (const QPointF& p : pts) {
                    plo = std::min(plo, p.y());
                    phi = std::max(phi, p.y());
                }
                // the drawn extremes: the window's and the one sample before it that makes the
                // line reach the left edge
                const auto all = buf.channel(c);
                const std::size_t first = all.size() - v.size();
                double elo = lo, ehi = hi;
                if (first > 0 && std::isfinite(all[first - 1])) {
                    elo = std::min(elo, all[first - 1]);
                    ehi = std::max(ehi, all[first - 1]);
                }
                EXPECT_EQ(plo, elo) << i << " " << c;
                EXPECT_EQ(phi, ehi) << i << " " << c;
                EXPECT_LE(pts.size(), 2 * 40 + 2);
            }
        }
    }
}

TEST(Decimator, ZoomedInShowsEverySampleAndReachesTheEdges) {
    std::vector<double> t(10000), y(10000);
    for (std::size_t i = 0; i < t.size(); ++i) {
        t[i] = static_cast<double>(i);
        y[i] = static_cast<double>(i % 7);
    }
    Decimator d(t, y);
    const auto pts = d.points(100.0, 200.0, 1000, 2.0);
    ASSERT_EQ(pts.size(), 103);  // 101 inside plus one each side
    EXPECT_EQ(pts.front().x(), 99.0);
    EXPECT_EQ(pts.back().x(), 201.0);
    EXPECT_EQ(pts[1].y(), 2.0 * (100 % 7));
}

TEST(Decimator, MissingSamplesAreSkippedNotDrawnAsZero) {
    std::vector<double> t(5000), y(5000, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < t.size(); ++i)
        t[i] = static_cast<double>(i);
    y[1234] = 5.0;
    Decimator d(t, y);
    const auto pts = d.points(0, 4999, 100);
    ASSERT_EQ(pts.size(), 1);
    EXPECT_EQ(pts[0].y(), 5.0);
    const auto buf = imuwb::ui::decimate_buffer(t, y, 0, 4999, 100);
    ASSERT_EQ(buf.size(), 1);
}

TEST(DisplayUnits, FactorsComeFromTheCoreUnits) {
    using imuwb::ui::Group;
    EXPECT_DOUBLE_EQ(imuwb::ui::si_to(Group::Gyro, QStringLiteral("deg/s")), 180.0 / M_PI);
    EXPECT_DOUBLE_EQ(imuwb::ui::si_to(Group::Accel, QStringLiteral("g")), 1.0 / 9.80665);
    EXPECT_DOUBLE_EQ(imuwb::ui::si_to(Group::Mag, QStringLiteral("Gauss")), 1e4);
    EXPECT_DOUBLE_EQ(imuwb::ui::si_to(Group::Attitude, QStringLiteral("deg")), 180.0 / M_PI);
    for (auto g : imuwb::ui::kGroups)
        for (const auto& u : imuwb::ui::group_units(g))
            EXPECT_GT(imuwb::ui::si_to(g, u), 0.0) << u.toStdString();
}

TEST(TableExport, WritesEveryCellInEachFormat) {
    imuwb::ui::ParameterTableData t;
    t.source = "run_1.bag";
    t.datasheet = "VN-100";
    imuwb::ui::ParameterSection s;
    s.sensor = "gyro";
    imuwb::ui::ParameterRow r;
    r.key = "N";
    r.label = "N (random walk)";
    r.unit = "deg/sqrt(h)";
    r.channels = {"gyro_x", "gyro_y"};
    imuwb::ui::ParameterCell a;
    a.resolved = true;
    a.value = 0.2123456789;
    a.uncertainty = 0.01;
    a.method = "fit";
    a.verdict = "within";
    a.ratio = 0.5;
    imuwb::ui::ParameterCell b;
    b.reason = "too short";
    r.cells = {a, b};
    r.spec = "0.21 (typ)";
    s.rows.push_back(r);
    t.sections.push_back(s);
    using F = imuwb::ui::TableFormat;
    const auto csv = imuwb::ui::format_table(t, F::Csv);
    EXPECT_NE(
        csv.find("gyro,N,deg/sqrt(h),gyro_x,0.2123456789,0.01,fit,true,within,0.5,0.21 (typ)"),
        std::string::npos)
        << csv;
    EXPECT_NE(csv.find("gyro,N,deg/sqrt(h),gyro_y,,,,false,,,0.21 (typ)"), std::string::npos)
        << csv;
    const auto md = imuwb::ui::format_table(t, F::Markdown);
    EXPECT_NE(md.find("| N (random walk) | \u00b0/\u221ah | 0.2123 ± 0.01 [within] | unresolved |"),
              std::string::npos)
        << md;
    const auto tex = imuwb::ui::format_table(t, F::Latex);
    EXPECT_NE(tex.find("gyro\\_x & gyro\\_y"), std::string::npos) << tex;
    // Units and numbers as math, not \texttt{deg/sqrt(h)} and e-notation.
    EXPECT_NE(tex.find("N (random walk) & $\\mathrm{{}^{\\circ}/\\sqrt{h}}$ & $0.2123$ $\\pm$ "
                       "$0.01$ [within] & ---"),
              std::string::npos)
        << tex;
    EXPECT_EQ(tex.find("texttt"), std::string::npos) << tex;
    r.cells[0].value = 2.5e-5;
    t.sections[0].rows[0] = r;
    EXPECT_NE(imuwb::ui::format_table(t, F::Latex).find("$2.5\\times10^{-5}$"), std::string::npos);
    const auto js = imuwb::ui::format_table(t, F::Json);
    EXPECT_NE(js.find("\"too short\""), std::string::npos);
    F f;
    EXPECT_TRUE(imuwb::ui::table_format_from_extension("a/b.tex", f));
    EXPECT_EQ(f, F::Latex);
    EXPECT_FALSE(imuwb::ui::table_format_from_extension("a/b.docx", f));
}

}  // namespace

// The shared tick rules (imuwb/common/axis_ticks.hpp): the screen's 83.0 / 165.9 / 248.9 s and
// 0.0022 / 0.0010 / -0.0002 rad/s become round numbers; 0.000047 T reads 47 uT.
TEST(AxisTicks, RoundStepsJustTheDecimalsNeededAndNoMinusZero) {
    using namespace imuwb::ticks;
    const Linear t = linear(0.0, 331.9, 4);
    EXPECT_EQ(t.step, 100.0);
    ASSERT_EQ(t.values.size(), 4u);
    EXPECT_EQ(label(t.values[1], t), "100");
    const Linear small = linear(-0.00023, 0.0022, 5);
    EXPECT_DOUBLE_EQ(small.step, 0.0005);
    EXPECT_EQ(small.decimals, 4);
    for (double v : small.values) {
        const std::string s = label(v, small);
        EXPECT_NE(s, "-0.0000") << v;
        // At most 2 significant digits of step: 0.0005 -> every label a multiple of it.
        EXPECT_NEAR(std::remainder(v, small.step), 0.0, 1e-12) << s;
    }
    EXPECT_EQ(label(-1e-20, small), "0.0000");
    EXPECT_EQ(label_format(small), "%.4f");
    // 1-2-5 only.
    for (double span : {0.37, 3.7, 41.0, 999.0, 1234.5, 7e-6})
        for (int target : {3, 5, 8}) {
            const double s = linear(0.0, span, target).step;
            const double m = s / std::pow(10.0, std::floor(std::log10(s) + 1e-12));
            EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9)
                << span << " " << target << ": step " << s;
        }
}

TEST(AxisTicks, LogAxesLabelEveryDecadeAndMinorsWhenFewDecadesShow) {
    using namespace imuwb::ticks;
    const Log wide = logarithmic(2e-6, 3e-3);
    EXPECT_EQ(wide.major.size(), 3u);  // 1e-5, 1e-4, 1e-3
    EXPECT_FALSE(wide.label_minor);
    const Log narrow = logarithmic(1.2, 30.0);  // after a zoom: only "10" was labelled
    ASSERT_EQ(narrow.major.size(), 1u);
    EXPECT_TRUE(narrow.label_minor);
    EXPECT_GE(narrow.minor.size(), 3u);  // 2, 5, 20
    EXPECT_EQ(log_label(1e-4), "1e-04");
    EXPECT_EQ(log_label(20.0), "20");
}

TEST(AxisTicks, SiPrefixPutsTheValuesBetweenOneAndAThousand) {
    using namespace imuwb::ticks;
    EXPECT_EQ(prefix_for(4.7e-5).symbol, "u");  // 47 uT
    EXPECT_DOUBLE_EQ(prefix_for(4.7e-5).factor, 1e6);
    EXPECT_EQ(prefix_for(2.2e-3).symbol, "m");  // 2.2 mrad/s
    EXPECT_EQ(prefix_for(9.81).symbol, "");
    EXPECT_EQ(prefix_for(0.0).symbol, "");
    EXPECT_EQ(prefix_for(4500.0).symbol, "k");
}

// Labels next to points (imuwb/common/label_layout.hpp): nine anchors on top of one another (the
// N, B and K of three overlaid axes read off at the same tau) get nine boxes that do not overlap
// and stay inside the area; one at the right edge is pulled in.
TEST(LabelLayout, CrowdedAnchorsGetBoxesThatNeverOverlap) {
    namespace L = imuwb::labels;
    const L::Box area{0, 0, 400, 300};
    std::vector<L::Wanted> wanted;
    for (int i = 0; i < 9; ++i)
        wanted.push_back({200.0 + (i % 3), 150.0 + (i / 3), 40.0, 12.0});
    wanted.push_back({398.0, 5.0, 60.0, 12.0});
    const auto boxes = L::place(wanted, area);
    ASSERT_EQ(boxes.size(), wanted.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        EXPECT_TRUE(L::inside(boxes[i], area)) << i;
        for (std::size_t k = i + 1; k < boxes.size(); ++k)
            EXPECT_EQ(L::overlap_area(boxes[i], boxes[k]), 0.0) << i << " and " << k;
    }
    // Each stays near its anchor (within a few label heights).
    for (std::size_t i = 0; i + 1 < boxes.size(); ++i)
        EXPECT_LT(std::fabs(boxes[i].y + 6 - wanted[i].ay), 8 * 12.0) << i;
    // A lone label goes right and above its point.
    const auto one = L::place({{100, 100, 30, 10}}, area, 4);
    EXPECT_DOUBLE_EQ(one[0].x, 104);
    EXPECT_DOUBLE_EQ(one[0].y, 86);
}
