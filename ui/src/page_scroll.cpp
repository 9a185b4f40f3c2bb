#include "page_scroll.hpp"

#include <QFrame>
#include <QScrollArea>
#include <QVBoxLayout>

namespace imuwb::ui {

void set_scrolling_layout(QWidget* page, QLayout* content) {
    auto* body = new QWidget;
    body->setLayout(content);
    auto* scroll = new QScrollArea;
    scroll->setObjectName(QStringLiteral("pageScroll"));
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setWidgetResizable(true);
    scroll->setWidget(body);
    auto* outer = new QVBoxLayout(page);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(scroll);
}

}  // namespace imuwb::ui
