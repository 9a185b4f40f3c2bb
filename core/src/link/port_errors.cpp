#include "imuwb/link/port_errors.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>
#include <QDir>
#include <QFileInfo>

namespace imuwb::link {

namespace {

QString userOr(const OpenFailure& f) {
    return f.user.isEmpty() ? QString("$USER") : f.user;
}

QString modemManagerHint(const OpenFailure& f) {
    if (!f.modem_manager_running) return {};
    return QString(
        " ModemManager is running and may be probing the port: stop it (sudo systemctl stop "
        "ModemManager) or tell it to ignore the adapter with a udev rule "
        "(ENV{ID_MM_DEVICE_IGNORE}=\"1\").");
}

}  // namespace

LinkError describeOpenFailure(const OpenFailure& f) {
    LinkError e;
    const QString head = QString("cannot open %1: ").arg(f.port);
    if (!f.exists || f.errno_value == ENOENT || f.errno_value == ENODEV || f.errno_value == ENXIO) {
        e.kind = LinkError::Kind::NotFound;
        e.message = head +
                    "no such device. Check that the VN-100 is plugged in and powered, and run "
                    "'imuwb ports' to list the serial ports present.";
        return e;
    }
    if (f.errno_value == EACCES || f.errno_value == EPERM) {
        e.kind = LinkError::Kind::PermissionDenied;
        if (!f.in_dialout) {
            e.message =
                head + QString(
                           "permission denied. Add yourself to the %1 group (sudo usermod -aG "
                           "%1 %2), then log out and in again.")
                           .arg(f.group, userOr(f));
        } else {
            e.message = head + QString(
                                   "permission denied although you are in the %1 group. Log "
                                   "out and in again so that the group takes effect, or "
                                   "check the permissions of %2 (ls -l %2).")
                                   .arg(f.group, f.port);
        }
        return e;
    }
    if (f.errno_value == EBUSY) {
        e.kind = LinkError::Kind::PortBusy;
        e.message = head +
                    "the port is busy: another program has it open (find it with 'fuser -v " +
                    f.port + "' and close it)." + modemManagerHint(f);
        return e;
    }
    e.kind = LinkError::Kind::Other;
    QString why = f.qt_error;
    if (f.errno_value != 0) {
        if (!why.isEmpty()) why += "; ";
        why += QString::fromLocal8Bit(std::strerror(f.errno_value));
    }
    if (why.isEmpty()) why = "unknown error";
    e.message = head + why + "." + modemManagerHint(f);
    return e;
}

namespace {

bool modemManagerRunning() {
    QDir proc("/proc");
    const auto entries = proc.entryList(QDir::Dirs | QDir::NoDotAndDotDot);
    for (const QString& pid : entries) {
        bool ok = false;
        pid.toInt(&ok);
        if (!ok) continue;
        std::ifstream in(("/proc/" + pid + "/comm").toStdString());
        std::string comm;
        if (in && std::getline(in, comm) && comm == "ModemManager") return true;
    }
    return false;
}

}  // namespace

OpenFailure diagnoseOpenFailure(const QString& port, const QString& qt_error) {
    OpenFailure f;
    f.port = port;
    f.qt_error = qt_error;
    const std::string path = port.toStdString();
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        f.exists = false;
        f.errno_value = errno;
    } else {
        if (const group* g = ::getgrgid(st.st_gid)) f.group = QString::fromLocal8Bit(g->gr_name);
        f.in_dialout = ::getegid() == st.st_gid;
        const int n = ::getgroups(0, nullptr);
        if (n > 0) {
            std::vector<gid_t> groups(static_cast<std::size_t>(n));
            if (::getgroups(n, groups.data()) == n) {
                for (gid_t g : groups)
                    if (g == st.st_gid) f.in_dialout = true;
            }
        }
        if (::geteuid() == 0 || ::geteuid() == st.st_uid) f.in_dialout = true;
        const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
        if (fd < 0) {
            f.errno_value = errno;
        } else {
            ::close(fd);
            // The node opens: a busy port is held under an exclusive lock (TIOCEXCL gives EBUSY
            // to a second open, but not to root) or by a lock file; Qt says which.
            if (qt_error.contains("busy", Qt::CaseInsensitive) ||
                qt_error.contains("lock", Qt::CaseInsensitive) ||
                qt_error.contains("in use", Qt::CaseInsensitive))
                f.errno_value = EBUSY;
        }
    }
    if (const passwd* pw = ::getpwuid(::geteuid())) f.user = QString::fromLocal8Bit(pw->pw_name);
    f.modem_manager_running = modemManagerRunning();
    return f;
}

}  // namespace imuwb::link
