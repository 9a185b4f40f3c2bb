// gui_context.hpp
#include "gui_context.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace imuwb::cli {

GuiContext::GuiContext() {
    if (QCoreApplication::instance()) {
        if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance()))
            throw std::runtime_error("a non-GUI Qt application is running; cannot render");
        return;
    }
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    ensure_runtime_dir();
    app_ = std::make_unique<QGuiApplication>(argc_, argv_);
}

// A headless machine (CI, ssh, a container) has no login session, so no XDG_RUNTIME_DIR, and
// Qt warns on every run ("QStandardPaths: XDG_RUNTIME_DIR not set"). Give it a private one,
// as a login would: /tmp/imuwb-runtime-UID, mode 0700, owned by us.
void GuiContext::ensure_runtime_dir() {
    if (!qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) return;
    const std::string dir = "/tmp/imuwb-runtime-" + std::to_string(::getuid());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) return;
    struct stat st {};
    if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid())
        return;  // not ours: leave it to Qt (which then warns)
    if ((st.st_mode & 0777) != 0700) ::chmod(dir.c_str(), 0700);
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
}

}  // namespace imuwb::cli
