// The plot engine: ticks, min/max decimation, and the same plot on SVG, PNG and PDF devices.
#include <cmath>

#include <gtest/gtest.h>
#include <QImage>

#include "imuwb/render/plot.hpp"
#include "render_test_util.hpp"
#include "test_data.hpp"

using namespace imuwb;

TEST(RenderPlot, LinearTicksAreNiceSteps) {
    const auto t = render::linear_ticks(-0.013, 0.048, 6);
    ASSERT_GE(t.size(), 4u);
    const double step = t[1] - t[0];
    EXPECT_NEAR(step, 0.01, 1e-12);
    EXPECT_GE(t.front(), -0.013);
    EXPECT_LE(t.back(), 0.048);
    EXPECT_DOUBLE_EQ(t[1], 0.0) << "zero is exactly zero";
}

TEST(RenderPlot, DecadeTicksCoverTheRange) {
    const auto t = render::decade_ticks(0.025, 3000);
    ASSERT_EQ(t.size(), 5u);
    EXPECT_DOUBLE_EQ(t.front(), 0.1);
    EXPECT_DOUBLE_EQ(t.back(), 1000);
    EXPECT_TRUE(render::decade_ticks(-1, 10).empty());
}

TEST(RenderPlot, MinMaxDecimationKeepsTheExtremes) {
    std::vector<double> x(100000), y(100000);
    for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = static_cast<double>(i);
        y[i] = std::sin(static_cast<double>(i) * 1e-3);
    }
    y[54321] = 7.0;  // a spike must survive
    y[12345] = -9.0;
    y[777] = std::nan("");
    const auto s = render::decimate_minmax(x, y, 500);
    EXPECT_LE(s.x.size(), 1000u);
    EXPECT_GE(s.x.size(), 900u);
    EXPECT_DOUBLE_EQ(*std::max_element(s.y.begin(), s.y.end()), 7.0);
    EXPECT_DOUBLE_EQ(*std::min_element(s.y.begin(), s.y.end()), -9.0);
    EXPECT_TRUE(std::is_sorted(s.x.begin(), s.x.end())) << "original order kept";
    for (double v : s.y)
        EXPECT_TRUE(std::isfinite(v));
    // Short series come back as they are (minus non-finite values).
    const std::vector<double> sx = {1, 2, 3}, sy = {4, std::nan(""), 6};
    EXPECT_EQ(render::decimate_minmax(sx, sy, 500).y, (std::vector<double>{4, 6}));
}

namespace {

render::Plot allan_like_plot() {
    render::Plot p;
    p.title = "allan";
    p.x.scale = p.y.scale = render::AxisScale::Log;
    render::LineSeries s;
    s.name = "gyro_x";
    for (int i = 0; i < 30; ++i) {
        const double tau = 0.025 * std::pow(2.0, i * 0.5);
        s.x.push_back(tau);
        s.y.push_back(1e-4 / std::sqrt(tau));
        s.lo.push_back(0.9e-4 / std::sqrt(tau));
        s.hi.push_back(1.1e-4 / std::sqrt(tau));
    }
    s.markers = true;
    s.color = render::series_color(0);  // blue
    p.lines.push_back(s);
    p.asymptotes.push_back({"N x", 1e-4, -0.5, 0.05, 100, Qt::red});
    return p;
}

}  // namespace

TEST(RenderPlot, SvgIsVectorPaths) {
    test::ensure_gui_app();
    const QByteArray svg = render::plot_svg(allan_like_plot(), QSizeF(400, 300));
    const std::string s = svg.toStdString();
    EXPECT_NE(s.find("<svg"), std::string::npos);
    EXPECT_NE(s.find("<path"), std::string::npos);
    EXPECT_EQ(s.find("<image"), std::string::npos) << "no raster inside";
    EXPECT_NE(s.find("gyro_x"), std::string::npos) << "legend text is text";
}

TEST(RenderPlot, PngHasTheCurveDrawn) {
    test::ensure_gui_app();
    const QImage img = render::plot_image(allan_like_plot(), QSizeF(400, 300), 100);
    ASSERT_FALSE(img.isNull());
    img.save(QString::fromStdString((test::scratch_dir("render_plot_png") / "plot.png").string()));
    EXPECT_EQ(img.width(), 556);
    // The series colour (blue) appears: the curve was drawn, not only the frame.
    int blue = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QColor c = img.pixelColor(x, y);
            if (c.blue() > 120 && c.red() < 100) ++blue;
        }
    EXPECT_GT(blue, 200);
}

TEST(RenderPlot, OnePagePdfIsVector) {
    test::ensure_gui_app();
    const auto out = test::scratch_dir("render_plot_pdf") / "plot.pdf";
    QString err;
    ASSERT_TRUE(render::write_plot_pdf(allan_like_plot(), QString::fromStdString(out.string()),
                                       QSizeF(400, 300), &err))
        << err.toStdString();
    EXPECT_TRUE(test::pdf_images(out).empty());
    EXPECT_NE(test::pdf_text(out).find("gyro_x"), std::string::npos);
    EXPECT_FALSE(
        render::write_plot_svg(allan_like_plot(), "/nonexistent-dir/p.svg", QSizeF(10, 10), &err));
    EXPECT_TRUE(err.contains("/nonexistent-dir/p.svg"));
}
