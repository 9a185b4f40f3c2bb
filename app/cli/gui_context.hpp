#pragma once
// The QGuiApplication the renderer (imuwb_render) needs, for `imuwb report` and the calibration
// reports: created only when none exists; offscreen unless the user chose a platform.
#include <memory>

#include <QGuiApplication>

namespace imuwb::cli {

class GuiContext {
  public:
    GuiContext();

  private:
    static void ensure_runtime_dir();

    int argc_ = 1;
    char name_[8] = "imuwb";
    char* argv_[2] = {name_, nullptr};
    std::unique_ptr<QGuiApplication> app_;
};

}  // namespace imuwb::cli
