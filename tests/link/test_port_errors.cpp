// Linux help: the message builder for a port that will not open, the diagnosis of a real busy
// port (a pseudo-terminal held open by another QSerialPort), and port discovery.
#include <cerrno>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>
#include <QSerialPort>

#include "imuwb/link/port_errors.hpp"
#include "imuwb/link/port_watcher.hpp"
#include "link_test_util.hpp"

using namespace imuwb::link;

namespace {

OpenFailure failure(int err) {
    OpenFailure f;
    f.port = "/dev/ttyUSB0";
    f.errno_value = err;
    f.user = "alice";
    return f;
}

}  // namespace

TEST(PortErrors, PermissionDeniedOutsideDialoutSaysWhichGroupAndCommand) {
    OpenFailure f = failure(EACCES);
    f.in_dialout = false;
    const LinkError e = describeOpenFailure(f);
    EXPECT_EQ(e.kind, LinkError::Kind::PermissionDenied);
    EXPECT_TRUE(e.message.contains("/dev/ttyUSB0"));
    EXPECT_TRUE(e.message.contains("sudo usermod -aG dialout alice")) << e.message.toStdString();
    EXPECT_TRUE(e.message.contains("log out"));
}

TEST(PortErrors, PermissionDeniedInsideDialoutSaysToLogInAgain) {
    OpenFailure f = failure(EACCES);
    f.in_dialout = true;
    f.group = "uucp";
    const LinkError e = describeOpenFailure(f);
    EXPECT_EQ(e.kind, LinkError::Kind::PermissionDenied);
    EXPECT_TRUE(e.message.contains("uucp"));
    EXPECT_FALSE(e.message.contains("usermod"));
}

TEST(PortErrors, BusyPortNamesFuserAndModemManagerWhenItRuns) {
    OpenFailure f = failure(EBUSY);
    LinkError e = describeOpenFailure(f);
    EXPECT_EQ(e.kind, LinkError::Kind::PortBusy);
    EXPECT_TRUE(e.message.contains("fuser -v /dev/ttyUSB0"));
    EXPECT_FALSE(e.message.contains("ModemManager"));
    f.modem_manager_running = true;
    e = describeOpenFailure(f);
    EXPECT_TRUE(e.message.contains("ModemManager"));
    EXPECT_TRUE(e.message.contains("ID_MM_DEVICE_IGNORE"));
}

TEST(PortErrors, MissingDeviceSaysToPlugItInAndListPorts) {
    OpenFailure f = failure(ENOENT);
    f.exists = false;
    const LinkError e = describeOpenFailure(f);
    EXPECT_EQ(e.kind, LinkError::Kind::NotFound);
    EXPECT_TRUE(e.message.contains("imuwb ports"));
}

TEST(PortErrors, OtherErrorsKeepTheSystemMessage) {
    OpenFailure f = failure(EIO);
    f.qt_error = "Input/output error";
    const LinkError e = describeOpenFailure(f);
    EXPECT_EQ(e.kind, LinkError::Kind::Other);
    EXPECT_TRUE(e.message.contains("Input/output error"));
}

TEST(PortErrors, DiagnosisOfANodeThatDoesNotExist) {
    const OpenFailure f = diagnoseOpenFailure("/dev/imuwb-no-such-port", "No such file");
    EXPECT_FALSE(f.exists);
    EXPECT_EQ(describeOpenFailure(f).kind, LinkError::Kind::NotFound);
}

TEST(PortErrors, LinkReportsABusyPseudoTerminalAsPortBusy) {
    test::app();
    int master = -1, slave = -1;
    char name[128] = {};
    ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
    ::close(slave);
    QSerialPort holder(QString::fromLocal8Bit(name));
    ASSERT_TRUE(holder.open(QIODevice::ReadWrite)) << holder.errorString().toStdString();

    Link link;
    test::Recorder rec(link);
    link.open(QString::fromLocal8Bit(name), 115200);
    ASSERT_TRUE(test::waitUntil([&] { return !rec.errors.empty(); }, 5000));
    EXPECT_EQ(rec.errors.front().kind, LinkError::Kind::PortBusy) << rec.errorText();
    EXPECT_TRUE(rec.errors.front().message.contains(name)) << rec.errorText();
    EXPECT_TRUE(test::waitUntil([&] { return link.state() == LinkState::Error; }, 1000));
    link.shutdown();
    holder.close();
    ::close(master);
}

TEST(PortWatcher, AlwaysListsTheSimulatedDeviceLastAndEmitsOnlyOnChange) {
    test::app();
    const QList<PortInfo> ports = listPorts();
    ASSERT_FALSE(ports.isEmpty());
    EXPECT_TRUE(ports.back().simulated);
    EXPECT_EQ(ports.back().systemLocation, QString(kSimulatedPort));
    EXPECT_FALSE(listPorts(false).contains(ports.back()));
    PortWatcher w(nullptr, 50);
    int changes = 0;
    QObject::connect(&w, &PortWatcher::portsChanged, [&](const QList<PortInfo>&) { ++changes; });
    test::spin(200);
    EXPECT_EQ(changes, 0);
    EXPECT_EQ(w.ports(), ports);
}
