#pragma once
// Shared by the workstation's tests: one offscreen QApplication, waiting for the window's worker
// threads through the event loop (QTest::qWaitFor), and settings kept out of the user's.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <QAbstractButton>
#include <QApplication>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QGraphicsView>
#include <QLabel>
#include <QRegularExpression>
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

// Every text a chart shows (axis labels, titles, legend entries are QGraphicsTextItems of its
// scene), with the item it belongs to (an axis groups its labels) and where it is drawn.
struct ChartText {
    QString text;
    const QGraphicsItem* owner = nullptr;
    QRectF rect;
};
inline std::vector<ChartText> chart_texts(const QGraphicsView& view) {
    std::vector<ChartText> out;
    if (!view.scene()) return out;
    for (const QGraphicsItem* item : view.scene()->items()) {
        const auto* t = dynamic_cast<const QGraphicsTextItem*>(item);
        if (!t || !t->isVisible()) continue;
        const QString text = t->toPlainText().trimmed();
        if (!text.isEmpty()) out.push_back({text, t->parentItem(), t->sceneBoundingRect()});
    }
    return out;
}

// Labels, buttons and check boxes of `page` shown narrower than their text needs (a 1024 px
// window clipped "Acceleromete"): each as "objectName 'text': W of N px". A word-wrapped label
// reflows instead, and widgets in a scroll area are laid out at their full size.
inline std::vector<std::string> clipped_widgets(const QWidget& page) {
    std::vector<std::string> out;
    const auto check = [&](const QWidget* w, const QString& text, int need) {
        if (!w->isVisible() || text.isEmpty() || w->width() >= need) return;
        out.push_back(w->objectName().toStdString() + " '" + text.toStdString() +
                      "': " + std::to_string(w->width()) + " of " + std::to_string(need) + " px");
    };
    for (const QLabel* l : page.findChildren<QLabel*>())
        if (!l->wordWrap()) check(l, l->text(), l->minimumSizeHint().width());
    for (const QAbstractButton* b : page.findChildren<QAbstractButton*>())
        check(b, b->text(), b->minimumSizeHint().width());
    return out;
}

// What a reviewer checks on a chart as drawn: no text cut short ("Acceleromete...", a tick that
// reads "..."), no "-0" tick, no unit in ASCII ("m/s^2", "sqrt(Hz)", "uT"), and every axis'
// numeric labels round: equal steps of 1, 2 or 5 x
// 10^k (at most 2 significant digits of step), or the decades of a log axis. Returns the faults.
inline std::vector<std::string> chart_label_faults(const QGraphicsView& view) {
    std::vector<std::string> faults;
    std::map<const QGraphicsItem*, std::vector<double>> axes;
    static const QRegularExpression minus_zero(QStringLiteral("^-0(\\.0*)?(e[-+]?0+)?$"));
    for (const ChartText& t : chart_texts(view)) {
        const std::string s = t.text.toStdString();
        if (t.text.contains(QStringLiteral("...")) || t.text.contains(QChar(0x2026)))
            faults.push_back("elided: '" + s + "'");
        QString n = t.text;
        n.replace(QChar(0x2212), QLatin1Char('-'));
        if (minus_zero.match(n).hasMatch()) faults.push_back("minus zero: '" + s + "'");
        // Units as a reader reads them (m/s², √Hz, µT), not as a parser takes them.
        static const QRegularExpression ascii_unit(
            QStringLiteral("(\\^[23]\\b|sqrt\\(|\\buT\\b|\\bug\\b)"));
        if (ascii_unit.match(t.text).hasMatch()) faults.push_back("ASCII unit: '" + s + "'");
        bool ok = false;
        const double v = n.toDouble(&ok);
        if (ok && t.owner) axes[t.owner].push_back(v);
    }
    for (auto& axis : axes) {  // (no structured binding: clang 14 cannot capture one)
        std::vector<double>& values = axis.second;
        std::sort(values.begin(), values.end());
        values.erase(std::unique(values.begin(), values.end()), values.end());
        if (values.size() < 3) continue;
        std::string all;
        for (double v : values)
            all += (all.empty() ? "" : " ") + std::to_string(v);
        const bool decades = values.front() > 0 && [&] {
            for (std::size_t i = 1; i < values.size(); ++i)
                if (std::abs(values[i] / values[i - 1] - 10.0) > 1e-6) return false;
            return true;
        }();
        if (decades) continue;
        const double step = values[1] - values[0];
        bool even = step > 0;
        for (std::size_t i = 2; i < values.size() && even; ++i)
            even = std::abs((values[i] - values[i - 1]) - step) <= 1e-6 * step;
        const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
        const bool round = std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                           std::abs(mantissa - 5) < 1e-6;
        if (!even || !round) faults.push_back("ticks not round: " + all);
    }
    return faults;
}

}  // namespace imuwb::test
