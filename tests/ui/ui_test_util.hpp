#pragma once
// Shared by the workstation's tests: one offscreen QApplication, waiting for the window's worker
// threads through the event loop (QTest::qWaitFor), and settings kept out of the user's.
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>

#include "test_data.hpp"

namespace imuwb::test {

inline QApplication& ui_app() {
    if (qgetenv("QT_QPA_PLATFORM").isEmpty()) qputenv("QT_QPA_PLATFORM", "offscreen");
    static int argc = 1;
    static char name[] = "imuwb_ui_test";
    static char* argv[] = {name, nullptr};
    static QApplication* instance = [] {
        QStandardPaths::setTestModeEnabled(true);  // nothing under the user's own folders
        // Settings of this process only: CTest runs the GUI tests two at a time, and each
        // opened file goes into the recent list (a shared file made the recent-files test racy).
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope,
                           QString::fromStdString(
                               scratch_dir("ui_settings_" + std::to_string(::getpid())).string()));
        auto* a = new QApplication(argc, argv);
        QApplication::setOrganizationName(QStringLiteral("IMU Workbench Tests"));
        QApplication::setApplicationName(QStringLiteral("imu-workbench-test"));
        QSettings().clear();
        return a;
    }();
    return *instance;
}

// Runs the event loop until `done` or `timeout_ms`; returns done().
inline bool wait_for(const std::function<bool()>& done, int timeout_ms) {
    return QTest::qWaitFor(done, timeout_ms);
}

}  // namespace imuwb::test
