#pragma once
// Light and dark Fusion palettes.
class QApplication;

namespace imuwb::ui {
void apply_theme(bool dark);
}  // namespace imuwb::ui
