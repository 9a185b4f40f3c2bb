#pragma once
// The user's view choices, remembered between runs: the display units of every page, the Allan
// page's sensor, unit, estimator, tau grid and confidence level, the live time window, and the
// sizes of every named splitter. One list (view_settings.cpp) of the widgets, by object name.
#include <QSettings>
#include <QWidget>

namespace imuwb::ui {

void save_view_settings(const QWidget* root, QSettings& s);
// Restores what was saved (a choice the widget no longer offers is left as it is).
void restore_view_settings(QWidget* root, const QSettings& s);

}  // namespace imuwb::ui
