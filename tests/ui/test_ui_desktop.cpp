// What a desktop user does besides analysing: drop a file on the window, reopen it from File >
// Open Recent in a later run, and switch to the dark theme and find it again next time.
#include <fstream>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMenu>
#include <QMimeData>
#include <QPalette>
#include <QSettings>
#include <QSplitter>
#include <QUrl>

#include <gtest/gtest.h>

#include "main_window.hpp"
#include "overview_view.hpp"
#include "session_document.hpp"
#include "ui_test_util.hpp"

namespace {

using imuwb::ui::MainWindow;
using imuwb::ui::WindowOptions;

WindowOptions quiet(bool restore) {
    WindowOptions o;
    o.live = false;
    o.confirm_close = false;
    o.restore_settings = restore;
    return o;
}

// A small CSV session: 400 rows at 40 Hz.
std::filesystem::path write_csv(const std::string& name) {
    const auto p = imuwb::test::scratch_dir("ui_desktop_" + name) / (name + ".csv");
    std::ofstream out(p);
    out << "time_s,gyro_x,gyro_y,gyro_z\n";
    for (int i = 0; i < 400; ++i)
        out << i * 0.025 << "," << 1e-4 * (i % 7) << "," << -1e-4 * (i % 5) << ",0.001\n";
    return p;
}

bool wait_loaded(MainWindow& w, const std::filesystem::path& p) {
    return imuwb::test::wait_for(
        [&] {
            const auto s = w.document()->session();
            return s && s->source_path == p.string() && !w.document()->loading();
        },
        20000);
}

QMenu* recent_menu(MainWindow& w) {
    return w.findChild<QMenu*>(QStringLiteral("menuRecent"));
}

int lightness_of_window_colour() {
    return QApplication::palette().color(QPalette::Window).lightness();
}

}  // namespace

TEST(Desktop, DroppingAFileOnTheWindowOpensIt) {
    imuwb::test::ui_app();
    const auto p = write_csv("dropped");
    MainWindow w(nullptr, quiet(false));
    w.show();
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(QString::fromStdString(p.string()))});
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &enter);
    EXPECT_TRUE(enter.isAccepted()) << "the window refused a file being dragged in";
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop);
    EXPECT_TRUE(drop.isAccepted());
    ASSERT_TRUE(wait_loaded(w, p)) << w.statusText().toStdString();
    EXPECT_EQ(w.document()->session()->size(), 400u);
    EXPECT_TRUE(w.windowTitle().contains(QStringLiteral("dropped.csv")));
    imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000);

    // Something that is not a file (a web address) is ignored, and the session stays.
    QMimeData web;
    web.setUrls({QUrl(QStringLiteral("https://example.org/run.csv"))});
    QDropEvent drop2(QPointF(10, 10), Qt::CopyAction, &web, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop2);
    EXPECT_EQ(w.document()->session()->source_path, p.string());
}

TEST(Desktop, RecentFilesAreRememberedNewestFirstAndReopen) {
    imuwb::test::ui_app();
    const auto a = write_csv("recent_a");
    const auto b = write_csv("recent_b");
    QSettings().remove(QStringLiteral("files/recent"));  // files other tests of this run opened
    {
        MainWindow w(nullptr, quiet(false));
        w.openFile(QString::fromStdString(a.string()));
        ASSERT_TRUE(wait_loaded(w, a));
        imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000);
        w.openFile(QString::fromStdString(b.string()));
        ASSERT_TRUE(wait_loaded(w, b));
        imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000);
        w.openFile(QString::fromStdString(a.string()));  // again: moves to the top, not twice
        ASSERT_TRUE(imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000));
        w.close();
    }
    // A later run of the program.
    MainWindow w(nullptr, quiet(true));
    QMenu* menu = recent_menu(w);
    ASSERT_NE(menu, nullptr);
    EXPECT_TRUE(menu->isEnabled());
    const auto actions = menu->actions();
    ASSERT_EQ(actions.size(), 2);
    EXPECT_EQ(actions[0]->text(), QStringLiteral("recent_a.csv"));
    EXPECT_EQ(actions[1]->text(), QStringLiteral("recent_b.csv"));
    EXPECT_EQ(actions[1]->toolTip(), QString::fromStdString(b.string()));  // the full path
    actions[1]->trigger();
    ASSERT_TRUE(wait_loaded(w, b)) << w.statusText().toStdString();
    imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000);
}

TEST(Desktop, TheDarkThemeIsAppliedAndRememberedAcrossRuns) {
    imuwb::test::ui_app();
    {
        MainWindow w(nullptr, quiet(false));
        auto* dark = w.findChild<QAction*>(QStringLiteral("actionDarkTheme"));
        ASSERT_NE(dark, nullptr);
        dark->setChecked(false);
        const int light = lightness_of_window_colour();
        dark->setChecked(true);
        EXPECT_LT(lightness_of_window_colour(), 100);
        EXPECT_GT(light, lightness_of_window_colour() + 50);
        w.close();  // settings are saved on close
    }
    {
        MainWindow w(nullptr, quiet(false));  // not restored: the palette stays as it is
        auto* dark = w.findChild<QAction*>(QStringLiteral("actionDarkTheme"));
        dark->setChecked(true);
        dark->setChecked(false);  // back to light
        EXPECT_GT(lightness_of_window_colour(), 150);
    }
    MainWindow w(nullptr, quiet(true));  // restored: dark, as saved by the first window
    EXPECT_LT(lightness_of_window_colour(), 100);
    w.findChild<QAction*>(QStringLiteral("actionDarkTheme"))->setChecked(false);
}

// The view choices a user makes (units, estimator, tau grid, confidence, splitter sizes) come
// back in the next run; a window that does not restore settings starts from the defaults.
TEST(Desktop, ViewChoicesAreRememberedAcrossRuns) {
    imuwb::test::ui_app();
    QString unit_choice;
    QByteArray split_state;
    {
        MainWindow w(nullptr, quiet(false));
        w.resize(1400, 900);
        auto* est = w.findChild<QComboBox*>(QStringLiteral("allanEstimator"));
        auto* grid = w.findChild<QComboBox*>(QStringLiteral("allanGrid"));
        auto* ci = w.findChild<QDoubleSpinBox*>(QStringLiteral("allanConfidence"));
        auto* unit = w.findChild<QComboBox*>(QStringLiteral("overviewUnit0"));
        auto* split = w.findChild<QSplitter*>(QStringLiteral("overviewSplitter"));
        ASSERT_TRUE(est && grid && ci && unit && split);
        est->setCurrentText(QStringLiteral("mdev"));
        grid->setCurrentText(QStringLiteral("octave"));
        ci->setValue(0.95);
        ASSERT_GT(unit->count(), 1);
        unit->setCurrentIndex(unit->count() - 1);
        unit_choice = unit->currentText();
        QList<int> sizes = split->sizes();
        ASSERT_EQ(sizes.size(), 2);
        sizes = {sizes[0] + sizes[1] - 200, 200};
        split->setSizes(sizes);
        split_state = split->saveState();
        auto* per_axis = w.findChild<QCheckBox*>(QStringLiteral("overviewPlotPerAxis"));
        auto* offsets = w.findChild<QCheckBox*>(QStringLiteral("liveRemoveOffsets"));
        ASSERT_TRUE(per_axis && offsets);
        ASSERT_FALSE(per_axis->isChecked());  // the defaults
        ASSERT_TRUE(offsets->isChecked());
        per_axis->setChecked(true);
        offsets->setChecked(false);
        w.close();  // settings are saved on close
    }
    {
        MainWindow w(nullptr, quiet(false));  // defaults
        EXPECT_EQ(w.findChild<QComboBox*>(QStringLiteral("allanEstimator"))->currentText(),
                  QStringLiteral("oadev"));
    }
    MainWindow w(nullptr, quiet(true));
    EXPECT_EQ(w.findChild<QComboBox*>(QStringLiteral("allanEstimator"))->currentText(),
              QStringLiteral("mdev"));
    EXPECT_EQ(w.findChild<QComboBox*>(QStringLiteral("allanGrid"))->currentText(),
              QStringLiteral("octave"));
    EXPECT_DOUBLE_EQ(w.findChild<QDoubleSpinBox*>(QStringLiteral("allanConfidence"))->value(),
                     0.95);
    EXPECT_EQ(w.findChild<QComboBox*>(QStringLiteral("overviewUnit0"))->currentText(), unit_choice);
    EXPECT_EQ(w.findChild<QSplitter*>(QStringLiteral("overviewSplitter"))->saveState(),
              split_state);
    EXPECT_TRUE(w.findChild<QCheckBox*>(QStringLiteral("overviewPlotPerAxis"))->isChecked());
    EXPECT_TRUE(w.overview()->plotPerAxis());
    EXPECT_FALSE(w.findChild<QCheckBox*>(QStringLiteral("liveRemoveOffsets"))->isChecked());
    QSettings().remove(QStringLiteral("view"));  // the other tests of this run start afresh
}
