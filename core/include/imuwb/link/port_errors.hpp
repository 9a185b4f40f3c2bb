#pragma once
// Linux help: why a serial port could not be opened, and what to do about it.
#include <QString>

#include "imuwb/link/types.hpp"

namespace imuwb::link {

// What the host knows when an open fails.
struct OpenFailure {
    QString port;            // as given, e.g. "/dev/ttyUSB0"
    int errno_value = 0;     // errno of the failed open(2) (EACCES, EBUSY, ENOENT, ...), 0 unknown
    QString qt_error;        // QSerialPort::errorString(), may be empty
    bool exists = true;      // the device node exists
    bool in_dialout = true;  // the user is in the group owning the node
    QString group = "dialout";  // the group owning the device node
    QString user;               // the user name
    bool modem_manager_running = false;
};

// The error kind and a message naming the port, the cause and the fix, e.g.
// "cannot open /dev/ttyUSB0: permission denied. Add yourself to the dialout group
//  (sudo usermod -aG dialout alice), then log out and in again."
LinkError describeOpenFailure(const OpenFailure& f);

// Fills errno_value/exists/in_dialout/group/user/modem_manager_running for `port` by looking at
// the system (stat, getgroups, /proc) and by trying open(2) itself (O_RDWR|O_NOCTTY|O_NONBLOCK,
// then TIOCEXCL semantics are not touched). Cheap; call it only after a failed open.
OpenFailure diagnoseOpenFailure(const QString& port, const QString& qt_error);

}  // namespace imuwb::link
