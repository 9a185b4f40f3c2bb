// The workstation's main window starts offscreen and offers its pages, menus and About box.
#include <QAction>
#include <QMenuBar>
#include <QTabWidget>

#include <gtest/gtest.h>

#include "main_window.hpp"
#include "ui_test_util.hpp"

namespace {

TEST(MainWindow, StartsOffscreenWithPagesAndMenus) {
    imuwb::test::ui_app();
    imuwb::ui::WindowOptions o;
    o.live = false;
    o.restore_settings = false;
    imuwb::ui::MainWindow w(nullptr, o);
    w.show();
    EXPECT_TRUE(w.isVisible());
    EXPECT_EQ(w.windowTitle(), QStringLiteral("IMU Workbench"));
    QStringList menus;
    for (QAction* a : w.menuBar()->actions())
        menus << a->text();
    for (const char* m : {"&File", "&Analysis", "&View", "&Help"})
        EXPECT_TRUE(menus.contains(QLatin1String(m))) << m;
    ASSERT_EQ(w.tabs()->count(), 5);
    EXPECT_EQ(w.tabs()->tabText(0), QStringLiteral("&Live"));
    EXPECT_EQ(w.tabs()->tabText(3), QStringLiteral("&Parameters"));
    EXPECT_EQ(w.tabs()->tabText(4), QStringLiteral("&Calibration"));
    // The common actions have shortcuts.
    QStringList shortcuts;
    for (QAction* a : w.findChildren<QAction*>())
        if (!a->shortcut().isEmpty()) shortcuts << a->shortcut().toString();
    for (const char* s : {"Ctrl+O", "Ctrl+E", "F5", "Ctrl+Q"})
        EXPECT_TRUE(shortcuts.contains(QLatin1String(s)))
            << s << " in " << shortcuts.join(QLatin1Char(' ')).toStdString();
}

TEST(MainWindow, OpeningAMissingFileSaysSoAndLoadsNothing) {
    imuwb::test::ui_app();
    imuwb::ui::WindowOptions o;
    o.live = false;
    o.restore_settings = false;
    imuwb::ui::MainWindow w(nullptr, o);
    w.openFile(QStringLiteral("/nonexistent/run.bag"));
    EXPECT_FALSE(w.document()->busy());
    EXPECT_FALSE(w.document()->session());
    EXPECT_TRUE(w.statusText().contains(QStringLiteral("/nonexistent/run.bag")));
}

}  // namespace
