#include "wheel_guard.hpp"

#include <QAbstractScrollArea>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QEvent>
#include <QScrollBar>
#include <QWidget>

namespace imuwb::ui {

namespace {

class WheelGuard : public QObject {
  public:
    using QObject::QObject;

  protected:
    bool eventFilter(QObject* watched, QEvent* event) override {
        if (event->type() != QEvent::Wheel) return false;
        auto* w = qobject_cast<QWidget*>(watched);
        if (!w || w->hasFocus()) return false;
        // Not for this box: handed to the scroll area it sits in (Qt does not propagate a
        // wheel event the box accepts, nor any synthetic one).
        for (QWidget* p = w->parentWidget(); p; p = p->parentWidget())
            if (auto* area = qobject_cast<QAbstractScrollArea*>(p)) {
                QApplication::sendEvent(area->verticalScrollBar(), event);
                return true;
            }
        event->ignore();
        return true;
    }
};

}  // namespace

void guard_wheel(QWidget* root) {
    auto* guard = new WheelGuard(root);
    auto install = [guard](QWidget* w) {
        w->setFocusPolicy(Qt::StrongFocus);
        w->installEventFilter(guard);
    };
    for (auto* c : root->findChildren<QComboBox*>())
        install(c);
    for (auto* s : root->findChildren<QAbstractSpinBox*>())
        install(s);
}

}  // namespace imuwb::ui
