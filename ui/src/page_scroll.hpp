#pragma once
// A page whose rows can be wider or taller than a small window (1024x700): its content scrolls
// inside the page instead of holding the window wider than the screen or clipping its labels.
#include <QLayout>
#include <QWidget>

namespace imuwb::ui {

// Puts `content` in a frameless, resizable scroll area that fills `page` (which must have no
// layout yet). The content takes the page's whole size whenever the page is at least as large
// as the content's minimum; below that, scroll bars appear.
void set_scrolling_layout(QWidget* page, QLayout* content);

}  // namespace imuwb::ui
