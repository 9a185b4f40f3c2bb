#pragma once
// A scroll wheel over a combo or spin box that the user has not clicked into scrolls the panel
// it sits in; it never changes the value (a device's output rate changed to 50 Hz while the user
// scrolled the Live side panel). Once the box has focus (click, Tab) the wheel works as usual.
#include <QObject>

class QWidget;

namespace imuwb::ui {

// Guards every QComboBox and QAbstractSpinBox under `root` (present now), and gives them
// Qt::StrongFocus so that the wheel alone never focuses them.
void guard_wheel(QWidget* root);

}  // namespace imuwb::ui
