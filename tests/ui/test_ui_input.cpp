// The workstation driven as a user drives it: mouse clicks on the tabs, the wheel and drags on
// the plots, keys, and file after file opened while the previous one is shown (the second open
// crashed: a plot's range change reached another plot still holding the freed session). The
// ASan build runs these too, where any read of a freed session fails the test.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QScrollArea>
#include <QScrollBar>
#include <QTabBar>
#include <QTabWidget>
#include <QValueAxis>
#include <QWheelEvent>

#include <gtest/gtest.h>

#include "connection_panel.hpp"
#include "imuwb/render/plot.hpp"
#include "imuwb/sim/sample_session.hpp"
#include "live_page.hpp"
#include "main_window.hpp"
#include "overview_view.hpp"
#include "session_document.hpp"
#include "ui_test_util.hpp"

namespace {

using imuwb::ui::Group;
using imuwb::ui::MainWindow;
using imuwb::ui::TimeSeriesPlot;

constexpr int kLoadTimeoutMs = 60000;
// Linked axes: every plot shows the same time span, to the axis' own rounding.
constexpr double kSameRangeRel = 1e-9;

imuwb::ui::WindowOptions analysis_only() {
    imuwb::ui::WindowOptions o;
    o.live = false;
    o.confirm_close = false;
    o.restore_settings = false;
    return o;
}

bool wait_analysed(MainWindow& w, const std::filesystem::path& p) {
    return imuwb::test::wait_for(
        [&] {
            const auto s = w.document()->session();
            return s && s->source_path == p.string() && !w.document()->busy() &&
                   w.document()->report();
        },
        kLoadTimeoutMs);
}

// The window at 1280x720 on screen with `p` opened and analysed.
::testing::AssertionResult show_analysed(MainWindow& w, const std::filesystem::path& p) {
    w.resize(1280, 720);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) return ::testing::AssertionFailure() << "not exposed";
    w.openFile(QString::fromStdString(p.string()));
    if (!wait_analysed(w, p))
        return ::testing::AssertionFailure() << p << ": " << w.statusText().toStdString();
    return ::testing::AssertionSuccess();
}

void wheel(QWidget* target, QPoint at, int clicks) {
    QWheelEvent e(QPointF(at), QPointF(target->mapToGlobal(at)), QPoint(), QPoint(0, 120 * clicks),
                  Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(target, &e);
}

// The time plots the Overview shows: a group's plot, or its axes' plots when a plot per axis is
// chosen.
std::vector<TimeSeriesPlot*> shown_plots(MainWindow& w) {
    std::vector<TimeSeriesPlot*> out;
    for (imuwb::ui::PlotView* v : w.overview()->plots())
        if (auto* p = qobject_cast<TimeSeriesPlot*>(v); p && p->traceCount() > 0) out.push_back(p);
    return out;
}

// The span of a plot's y axis in SI units (its SI prefix undone).
double y_span_si(const TimeSeriesPlot* p) {
    const QString x = p->shownPrefix();
    const double f = x == QStringLiteral("n")           ? 1e-9
                     : x == QString::fromUtf8("\u00b5") ? 1e-6
                     : x == QStringLiteral("m")         ? 1e-3
                                                        : 1.0;
    return (p->yAxis()->max() - p->yAxis()->min()) * f;
}

::testing::AssertionResult same_span(const std::vector<TimeSeriesPlot*>& plots) {
    for (auto* p : plots) {
        const double a = plots.front()->visibleBegin(), b = plots.front()->visibleEnd();
        const double tol = kSameRangeRel * std::max(1.0, std::abs(b - a));
        if (std::abs(p->visibleBegin() - a) > tol || std::abs(p->visibleEnd() - b) > tol)
            return ::testing::AssertionFailure()
                   << p->objectName().toStdString() << " shows " << p->visibleBegin() << ".."
                   << p->visibleEnd() << " s, the first plot " << a << ".." << b << " s";
    }
    return ::testing::AssertionSuccess();
}

void click_every_tab(MainWindow& w) {
    auto* tabs = w.findChild<QTabWidget*>(QStringLiteral("pages"));
    ASSERT_NE(tabs, nullptr);
    QTabBar* bar = tabs->tabBar();
    for (int i = 0; i < tabs->count(); ++i) {
        if (!tabs->isTabEnabled(i) || !tabs->isTabVisible(i)) continue;
        QTest::mouseClick(bar, Qt::LeftButton, Qt::NoModifier, bar->tabRect(i).center());
        EXPECT_EQ(tabs->currentIndex(), i) << "a click on tab " << i << " did not show it";
        QTest::qWait(20);  // a paint of the page
    }
    tabs->setCurrentWidget(w.overview());
}

// Zooms with the wheel, pans with a middle-button drag and the arrow keys, draws a zoom band with
// the left button, and resets with a double click and Home: the linked plots follow every time.
void use_the_plots(MainWindow& w, const std::string& file) {
    const auto plots = shown_plots(w);
    ASSERT_FALSE(plots.empty()) << file << ": nothing plotted";
    TimeSeriesPlot* p = plots.front();
    QWidget* vp = p->viewport();
    const QPoint mid = vp->rect().center();
    const double full = p->visibleEnd() - p->visibleBegin();
    wheel(vp, mid, 2);
    EXPECT_LT(p->visibleEnd() - p->visibleBegin(), full * 0.9)
        << file << ": the wheel did not zoom";
    EXPECT_TRUE(same_span(plots)) << file << " after the wheel";
    const double before = p->visibleBegin();
    QTest::mousePress(vp, Qt::MiddleButton, Qt::NoModifier, mid);
    QTest::mouseMove(vp, mid + QPoint(-60, 0));
    QTest::mouseRelease(vp, Qt::MiddleButton, Qt::NoModifier, mid + QPoint(-60, 0));
    EXPECT_NE(p->visibleBegin(), before) << file << ": the drag did not pan";
    EXPECT_TRUE(same_span(plots)) << file << " after the drag";
    p->setFocus();
    QTest::keyClick(vp, Qt::Key_Left);
    QTest::keyClick(p, Qt::Key_Plus);
    EXPECT_TRUE(same_span(plots)) << file << " after the keys";
    QTest::mouseDClick(vp, Qt::LeftButton, Qt::NoModifier, mid);
    QTest::keyClick(p, Qt::Key_Home);
    EXPECT_NEAR(p->visibleEnd() - p->visibleBegin(), p->fullEnd() - p->fullBegin(),
                1e-6 * std::max(1.0, full))
        << file << ": Home did not show the whole record";
    EXPECT_TRUE(same_span(plots)) << file << " after Home";
}

}  // namespace

TEST(UserInput, OpeningFileAfterFileWhilePlotsAreZoomedNeverReadsTheOldSession) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(txt, "vnymr-course-sample/imu_data.txt");
    IMUWB_REQUIRE_SHARED(bag, "ros1-bag-custom-msg/nitin.bag");
    IMUWB_REQUIRE_SHARED(csv, "csv-export/stationary_data_5min_0.csv");
    IMUWB_REQUIRE_SHARED(mat, "matlab/stationary_imu_data.mat");
    const auto sample = imuwb::sim::sample_session_path();
    ASSERT_FALSE(sample.empty()) << "the bundled sample session is not in the build tree";
    // Different durations, so every open changes the time axes (the path that crashed), and the
    // first file again at the end.
    const std::vector<std::filesystem::path> files = {txt, sample, bag, csv, mat, txt};
    MainWindow w(nullptr, analysis_only());
    w.resize(1280, 720);
    w.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    for (std::size_t i = 0; i < files.size(); ++i) {
        const std::string name = files[i].filename().string();
        if (i > 0) {
            // Zoomed into the previous file, as a user is when they open the next one.
            const auto plots = shown_plots(w);
            ASSERT_FALSE(plots.empty());
            wheel(plots.front()->viewport(), plots.front()->viewport()->rect().center(), 1);
        }
        w.openFile(QString::fromStdString(files[i].string()));
        ASSERT_TRUE(wait_analysed(w, files[i])) << name << ": " << w.statusText().toStdString();
        const auto s = w.document()->session();
        const auto plots = shown_plots(w);
        ASSERT_FALSE(plots.empty()) << name;
        for (auto* p : plots) {
            // Every plot shows the new record, not a leftover range of the previous one.
            EXPECT_NEAR(p->fullEnd(), s->time_s.back(), 1e-9 * std::max(1.0, s->time_s.back()))
                << name << " " << p->objectName().toStdString();
            EXPECT_GT(p->drawnPoints(0).size(), 1) << name;
            // Round ticks (1, 2, 5 x 10^k) on both axes, by the shared rules.
            for (QValueAxis* a : {p->xAxis(), p->yAxis()}) {
                EXPECT_EQ(a->tickType(), QValueAxis::TicksDynamic) << name;
                const double step = a->tickInterval();
                const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
                EXPECT_TRUE(std::abs(m - 1) < 1e-6 || std::abs(m - 2) < 1e-6 ||
                            std::abs(m - 5) < 1e-6)
                    << name << " " << p->objectName().toStdString() << ": tick step " << step;
            }
        }
        // A VN-100's field (about 50 uT) reads in microtesla, not 0.000047 T; with each axis
        // drawn about its mean (the default), its noise reads in nanotesla and the legend names
        // the mean.
        if (auto* mag = w.overview()->plot(Group::Mag); mag->traceCount() > 0) {
            auto* offsets = w.findChild<QCheckBox*>(QStringLiteral("overviewRemoveOffsets"));
            ASSERT_TRUE(offsets && offsets->isChecked()) << name;
            EXPECT_TRUE(mag->offsetsRemoved()) << name;
            const QString legend = mag->series(0)->name();  // "mag_x - 47.12 uT" (SI prefix)
            EXPECT_TRUE(legend.contains(QStringLiteral(" \u2212 ")) ||
                        legend.contains(QStringLiteral(" + ")))
                << name << ": " << legend.toStdString();
            // The largest |value| the y axis spans, in the plot's unit (its SI prefix undone).
            const auto extent = [mag] {
                const QString p = mag->shownPrefix();
                const double f = p == QStringLiteral("n")           ? 1e-9
                                 : p == QString::fromUtf8("\u00b5") ? 1e-6
                                 : p == QStringLiteral("m")         ? 1e-3
                                                                    : 1.0;
                return std::max(std::abs(mag->yAxis()->min()), std::abs(mag->yAxis()->max())) * f;
            };
            const double about_mean = extent();
            QTest::mouseClick(offsets, Qt::LeftButton);  // off: the field itself
            EXPECT_FALSE(mag->offsetsRemoved()) << name;
            EXPECT_EQ(mag->shownPrefix(), QString::fromUtf8("\u00b5")) << name;
            EXPECT_LT(about_mean, extent()) << name;     // the noise about the mean is smaller
            QTest::mouseClick(offsets, Qt::LeftButton);  // on again for the rest
            EXPECT_TRUE(mag->offsetsRemoved()) << name;
        }
        EXPECT_TRUE(same_span(plots)) << name << " after opening";
        click_every_tab(w);
        use_the_plots(w, name);
    }
}

TEST(UserInput, TheWheelOverAnUnfocusedDeviceSettingScrollsThePanelInstead) {
    imuwb::test::ui_app();
    imuwb::ui::WindowOptions o;
    o.confirm_close = false;
    o.restore_settings = false;
    MainWindow w(nullptr, o);
    w.resize(1024, 560);  // the side panel needs its scroll bar
    w.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    auto* panel = w.live()->findChild<QScrollArea*>(QStringLiteral("liveSidePanel"));
    ASSERT_NE(panel, nullptr);
    auto* rate = w.live()->findChild<QComboBox*>(QStringLiteral("asyncRate"));
    ASSERT_NE(rate, nullptr);
    ASSERT_GT(rate->count(), 2);
    QScrollBar* bar = panel->verticalScrollBar();
    ASSERT_GT(bar->maximum(), 0) << "the panel fits: the test would not show a scroll";
    rate->setCurrentIndex(1);
    bar->setValue(bar->maximum() / 2);
    const int scrolled_from = bar->value();
    wheel(rate, rate->rect().center(), -1);
    EXPECT_EQ(rate->currentIndex(), 1) << "the wheel changed the output rate of an unfocused box";
    EXPECT_NE(bar->value(), scrolled_from) << "the wheel over the box did not scroll the panel";
    // Every combo and spin box of the panel is guarded the same way.
    for (auto* c : panel->widget()->findChildren<QComboBox*>())
        EXPECT_EQ(c->focusPolicy(), Qt::StrongFocus) << c->objectName().toStdString();
    for (auto* s : panel->widget()->findChildren<QAbstractSpinBox*>())
        EXPECT_EQ(s->focusPolicy(), Qt::StrongFocus) << s->objectName().toStdString();
    // Clicked into, the box takes the wheel as usual.
    QApplication::setActiveWindow(&w);
    ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
    rate->setFocus(Qt::MouseFocusReason);
    ASSERT_TRUE(imuwb::test::wait_for([&] { return rate->hasFocus(); }, 2000));
    wheel(rate, rate->rect().center(), -1);
    EXPECT_NE(rate->currentIndex(), 1) << "a focused box ignored the wheel";
}

// The analysis range set by dragging on a time plot (issue 11, item 3): Shift + drag from 300 s to
// 900 s of the shared MATLAB recording, with real mouse events, and the analysis reruns on it.
TEST(UserInput, ShiftDragOnATimePlotSetsTheAnalysisRange) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(mat, "matlab/stationary_imu_data.mat");
    MainWindow w(nullptr, analysis_only());
    ASSERT_TRUE(show_analysed(w, mat));
    w.tabs()->setCurrentWidget(w.overview());
    const auto plots = shown_plots(w);
    ASSERT_FALSE(plots.empty());
    TimeSeriesPlot* p = plots.front();
    p->resetZoom();
    QApplication::processEvents();
    const auto at = [&](double t) {
        const QPointF scene = p->chart()->mapToScene(p->chart()->mapToPosition(
            QPointF(t, p->yAxis()->min() + 0.5 * (p->yAxis()->max() - p->yAxis()->min())),
            p->series(0)));
        return p->mapFromScene(scene);
    };
    const QPoint a = at(300.0), b = at(900.0);
    ASSERT_LT(a.x(), b.x());
    // One pixel of the axis, in seconds: how close a drag can land.
    const double px_s = (p->visibleEnd() - p->visibleBegin()) / p->chart()->plotArea().width();
    QTest::mousePress(p->viewport(), Qt::LeftButton, Qt::ShiftModifier, a);
    QTest::mouseMove(p->viewport(), QPoint((a.x() + b.x()) / 2, a.y()));
    QTest::mouseMove(p->viewport(), b);
    QTest::mouseRelease(p->viewport(), Qt::LeftButton, Qt::ShiftModifier, b);
    ASSERT_TRUE(w.overview()->selectionBegin().has_value());
    EXPECT_NEAR(*w.overview()->selectionBegin(), 300.0, 2 * px_s);
    EXPECT_NEAR(*w.overview()->selectionEnd(), 900.0, 2 * px_s);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto r = w.document()->report();
            return !w.document()->busy() && r && std::abs(r->t_begin - 300.0) < 2 * px_s;
        },
        kLoadTimeoutMs))
        << w.statusText().toStdString();
    EXPECT_NEAR(w.document()->report()->t_end, 900.0, 2 * px_s);
    // Without Shift the same drag zooms, and leaves the range alone.
    QTest::mousePress(p->viewport(), Qt::LeftButton, Qt::NoModifier, at(400.0));
    QTest::mouseMove(p->viewport(), at(600.0));
    QTest::mouseRelease(p->viewport(), Qt::LeftButton, Qt::NoModifier, at(600.0));
    EXPECT_NEAR(*w.overview()->selectionBegin(), 300.0, 2 * px_s);
}

TEST(UserInput, APlotPerAxisGivesEveryAxisItsOwnScaleInItsColourOnTheLinkedSpan) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(txt, "vnymr-course-sample/imu_data.txt");
    MainWindow w(nullptr, analysis_only());
    ASSERT_TRUE(show_analysed(w, txt));
    auto* per_axis = w.findChild<QCheckBox*>(QStringLiteral("overviewPlotPerAxis"));
    auto* offsets = w.findChild<QCheckBox*>(QStringLiteral("overviewRemoveOffsets"));
    ASSERT_TRUE(per_axis && offsets);
    ASSERT_FALSE(per_axis->isChecked());  // the default: the axes of a quantity together
    TimeSeriesPlot* accel = w.overview()->plot(Group::Accel);
    ASSERT_EQ(accel->traceCount(), 3);
    // The axes' colours are the shared palette's x, y, z (the Allan plot's and the report's).
    QColor colour[3];
    for (int k = 0; k < 3; ++k) {
        colour[k] = accel->series(k)->color();
        EXPECT_EQ(colour[k], imuwb::render::series_color(static_cast<std::size_t>(k))) << k;
    }
    QTest::mouseClick(offsets, Qt::LeftButton);  // off: the three on one scale hold 0 and g
    ASSERT_FALSE(accel->offsetsRemoved());
    const double together = y_span_si(accel);
    EXPECT_GT(together, 5.0) << "accel_z's 9.8 m/s^2 beside x and y near 0";
    // Zoomed in first: the span shown is kept through the change.
    wheel(accel->viewport(), accel->viewport()->rect().center(), 2);
    const double t0 = accel->visibleBegin(), t1 = accel->visibleEnd();
    ASSERT_LT(t1 - t0, 0.9 * (accel->fullEnd() - accel->fullBegin()));

    QTest::mouseClick(per_axis, Qt::LeftButton);
    ASSERT_TRUE(w.overview()->plotPerAxis());
    EXPECT_FALSE(accel->isVisible());
    EXPECT_EQ(accel->traceCount(), 0) << "the group's plot keeps no trace it does not show";
    const auto& axes = w.overview()->axisPlots(Group::Accel);
    ASSERT_EQ(axes.size(), 3u);
    for (std::size_t k = 0; k < axes.size(); ++k) {
        TimeSeriesPlot* p = axes[k];
        const std::string what = "accel axis " + std::to_string(k);
        EXPECT_TRUE(p->isVisible()) << what;
        ASSERT_EQ(p->traceCount(), 1) << what;
        EXPECT_EQ(p->series(0)->color(), colour[k]) << what << ": its colour in the group";
        EXPECT_GT(p->drawnPoints(0).size(), 1) << what;
        EXPECT_TRUE(p->chart()->title().contains(QStringLiteral("xyz").mid(int(k), 1)))
            << what << ": " << p->chart()->title().toStdString();
        // Its own scale: a fraction of the span that held all three.
        EXPECT_LT(y_span_si(p), 0.2 * together) << what;
        EXPECT_NEAR(p->visibleBegin(), t0, kSameRangeRel * (t1 - t0)) << what;
        EXPECT_NEAR(p->visibleEnd(), t1, kSameRangeRel * (t1 - t0)) << what;
    }
    const auto plots = shown_plots(w);
    EXPECT_GE(plots.size(), 9u) << "gyro, accel and mag: three plots each";
    EXPECT_TRUE(same_span(plots)) << "after the change";
    use_the_plots(w, txt.filename().string());  // the axes' plots stay linked
    // A Shift-drag on an axis' plot marks the analysis range on every plot.
    QWidget* vp = axes[1]->viewport();
    const QPoint a = vp->rect().center() - QPoint(80, 0), b = vp->rect().center() + QPoint(80, 0);
    QTest::mousePress(vp, Qt::LeftButton, Qt::ShiftModifier, a);
    QTest::mouseMove(vp, b);
    QTest::mouseRelease(vp, Qt::LeftButton, Qt::ShiftModifier, b);
    ASSERT_TRUE(w.overview()->selectionBegin().has_value());
    EXPECT_LT(*w.overview()->selectionBegin(), *w.overview()->selectionEnd());

    QTest::mouseClick(per_axis, Qt::LeftButton);  // back: the axes together again
    EXPECT_TRUE(accel->isVisible());
    EXPECT_EQ(accel->traceCount(), 3);
    for (TimeSeriesPlot* p : axes) {
        EXPECT_FALSE(p->isVisible());
        EXPECT_EQ(p->traceCount(), 0);
    }
    EXPECT_TRUE(same_span(shown_plots(w))) << "after the change back";
}
