// An offscreen screenshot of each main view of the real window (Live against the Simulated
// VN-100, Overview, Allan and Parameters of a real recording, Calibration of a simulated tumble).
// Written to IMUWB_SCREENSHOT_DIR when set (docs/screenshots/ is made that way), else to the test's
// scratch folder; each image must have the window's size and not be blank, and at 1280x720 and
// 1600x1000, light and dark, every chart passes a reviewer's checks (no elided text, no "-0",
// round ticks) and the Overview's stacked plots line up.
#include <cstdlib>
#include <filesystem>

#include <QAction>
#include <QChartView>
#include <QImage>

#include <gtest/gtest.h>

#include "../render/cli_run.hpp"
#include "allan_plot.hpp"
#include "allan_view.hpp"
#include "calibration_page.hpp"
#include "live_page.hpp"
#include "main_window.hpp"
#include "overview_view.hpp"
#include "parameter_view.hpp"
#include "ui_test_util.hpp"

namespace {

int colours(const QImage& img) {
    QSet<QRgb> seen;
    for (int y = 0; y < img.height(); y += 5)
        for (int x = 0; x < img.width(); x += 5)
            seen.insert(img.pixel(x, y));
    return static_cast<int>(seen.size());
}

TEST(Screenshots, EachMainViewRendersOffscreen) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(file, "matlab/stationary_imu_data.mat");
    const char* env = std::getenv("IMUWB_SCREENSHOT_DIR");
    const std::filesystem::path dir =
        env ? std::filesystem::path(env) : imuwb::test::scratch_dir("ui_screenshots");
    std::filesystem::create_directories(dir);
    imuwb::ui::WindowOptions o;
    o.confirm_close = false;
    o.restore_settings = false;
    imuwb::ui::MainWindow w(nullptr, o);
    w.resize(1600, 1000);
    w.show();
    w.live()->connectSimulated();
    w.openFile(QString::fromStdString(file.string()));
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return !w.document()->busy() && w.document()->report(); }, 60000));
    w.overview()->setSelection(230.0, 1140.0);  // the bumps cut out
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto r = w.document()->report();
            return !w.document()->busy() && r && r->t_begin > 229.0;
        },
        60000));
    const struct {
        QWidget* page;
        const char* name;
    } views[] = {{w.live(), "live.png"},
                 {w.overview(), "overview.png"},
                 {w.allan(), "allan.png"},
                 {w.parameters(), "parameters.png"}};
    for (const auto& v : views) {
        w.tabs()->setCurrentWidget(v.page);
        QTest::qWait(v.page == w.live() ? 3000 : 300);  // the live view fills in
        const QImage img = w.grab().toImage();
        const auto path = dir / v.name;
        ASSERT_TRUE(img.save(QString::fromStdString(path.string())));
        const QImage back(QString::fromStdString(path.string()));
        EXPECT_EQ(back.size(), w.size()) << v.name;
        EXPECT_GT(colours(back), 20) << v.name << " looks blank";
    }
    // Every page also at 1280x720 and in the dark theme (the files are in the scratch folder):
    // the window takes the size (the stacked plots scroll rather than hold it taller than the
    // screen), nothing is blank, and the Allan plot's labels never overlap. At 1024x700 the
    // window takes the size too, and no label, button or box is narrower than its text: the
    // rows that need more scroll in their page.
    const auto more = imuwb::test::scratch_dir("ui_screenshots_variants");
    auto* dark = w.findChild<QAction*>(QStringLiteral("actionDarkTheme"));
    ASSERT_NE(dark, nullptr);
    for (const QSize size : {QSize(1024, 700), QSize(1280, 720), QSize(1600, 1000)}) {
        for (const bool night : {false, true}) {
            if (size.width() == 1024 && night) continue;  // the sizes once, in light
            dark->setChecked(night);
            w.resize(size);
            for (const auto& v : views) {
                w.tabs()->setCurrentWidget(v.page);
                QTest::qWait(150);
                const QImage img = w.grab().toImage();
                const std::string name = std::to_string(size.width()) + "x" +
                                         std::to_string(size.height()) +
                                         (night ? "-dark-" : "-light-") + v.name;
                ASSERT_TRUE(img.save(QString::fromStdString((more / name).string())));
                EXPECT_EQ(img.size(), size) << name;
                EXPECT_GT(colours(img), 20) << name << " looks blank";
                for (const auto& f : imuwb::test::clipped_widgets(*v.page))
                    ADD_FAILURE() << name << ": " << f;
                // Every chart of the page as a reviewer reads it: nothing elided, no "-0",
                // round ticks (the texts the charts' scenes hold, as drawn).
                for (const QChartView* chart : v.page->findChildren<QChartView*>()) {
                    if (!chart->isVisible()) continue;
                    // The charts follow the theme (they stayed white in the dark one).
                    const int back = chart->chart()->backgroundBrush().color().lightness();
                    const int fore = chart->chart()->titleBrush().color().lightness();
                    if (night)
                        EXPECT_TRUE(back < 80 && fore > 170) << name << ", " << back << "/" << fore;
                    else
                        EXPECT_TRUE(back > 200 && fore < 90) << name << ", " << back << "/" << fore;
                    for (const auto& f : imuwb::test::chart_label_faults(*chart))
                        ADD_FAILURE() << name << ", " << chart->objectName().toStdString() << " ("
                                      << chart->chart()->title().toStdString() << "): " << f;
                }
                if (v.page == w.overview()) {  // the stacked plots' x axes line up
                    std::vector<QRectF> areas;
                    for (const auto* p : w.overview()->plots())
                        if (const auto* ts = dynamic_cast<const imuwb::ui::TimeSeriesPlot*>(p))
                            areas.push_back(ts->chart()->plotArea());
                    ASSERT_GE(areas.size(), 2u) << name;
                    for (const QRectF& a : areas) {
                        EXPECT_NEAR(a.left(), areas.front().left(), 1.0) << name;
                        EXPECT_NEAR(a.right(), areas.front().right(), 1.0) << name;
                    }
                }
                if (v.page == w.allan()) {
                    const auto& rects = w.allan()->plot()->labelRects();
                    EXPECT_FALSE(rects.empty()) << name;
                    for (std::size_t i = 0; i < rects.size(); ++i)
                        for (std::size_t k = i + 1; k < rects.size(); ++k)
                            EXPECT_FALSE(rects[i].intersects(rects[k]))
                                << name << ": labels " << i << " and " << k << " overlap";
                }
            }
        }
    }
    dark->setChecked(false);
    w.resize(1600, 1000);
    // The Calibration page on a tumble of a unit with a known hard and soft iron (simulated).
    const auto tumble = imuwb::test::scratch_dir("ui_screenshots_tumble") / "tumble.imuwb";
    ASSERT_EQ(imuwb::test::imuwb_run({"simulate", "--duration", "30", "--rate", "100", "--noise",
                                      "tumble=90,hard_x_uT=12,hard_y_uT=-7,soft_xy=0.05", "--out",
                                      tumble.string()})
                  .code,
              0);
    w.openFile(QString::fromStdString(tumble.string()));
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return w.document()->session() && !w.document()->loading(); }, 60000));
    w.tabs()->setCurrentWidget(w.calibration());
    bool fitted = false;
    QObject::connect(w.calibration(), &imuwb::ui::CalibrationPage::fitted, &w,
                     [&] { fitted = true; });
    w.calibration()->fit();
    ASSERT_TRUE(imuwb::test::wait_for([&] { return fitted; }, 30000));
    QTest::qWait(300);
    const QImage img = w.grab().toImage();
    const auto path = dir / "calibration.png";
    ASSERT_TRUE(img.save(QString::fromStdString(path.string())));
    EXPECT_GT(colours(QImage(QString::fromStdString(path.string()))), 20) << "calibration.png";
    w.close();
}

}  // namespace
