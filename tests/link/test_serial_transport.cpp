// The serial transport over a bare raw pseudo-terminal (no simulator): what counts as losing the
// port. Qt 6.4 turns a read that returns no bytes into a ReadError with a stale errno; a raw port
// returns no bytes whenever its read notifier fires after a command already drained the bytes.
// Found by LinkProtocolControl.Crc16OnAFirmwareThatTakesThreeIsFoundByItsReplies failing under
// TSan with "lost ... (Inappropriate ioctl for device)" in the middle of a configure().
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "link_test_util.hpp"
#include "transport.hpp"

using namespace imuwb::link;
using namespace imuwb::link::test;

namespace {

struct RawPty {
    int master = -1, slave = -1;
    std::string path;
    RawPty() {
        char name[128] = {};
        if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) return;
        termios t{};
        ::tcgetattr(master, &t);
        ::cfmakeraw(&t);
        ::tcsetattr(master, TCSANOW, &t);
        path = name;
    }
    ~RawPty() {
        if (master >= 0) ::close(master);
        if (slave >= 0) ::close(slave);
    }
    bool send(std::string_view s) const {
        return ::write(master, s.data(), s.size()) == static_cast<ssize_t>(s.size());
    }
};

constexpr int kRounds = 20;

// A serial transport open on a fresh raw pseudo-terminal, and every failure it reported.
struct OpenPort {
    RawPty pty;
    std::unique_ptr<detail::Transport> t;
    QStringList failures;
    QString open_error;

    OpenPort() {
        app();
        if (pty.path.empty()) {
            open_error = QStringLiteral("openpty failed");
            return;
        }
        t = detail::makeSerialTransport(QString::fromStdString(pty.path));
        LinkError err;
        if (!t->open(115200, err)) {
            open_error = err.message;
            t.reset();
            return;
        }
        QObject::connect(t.get(), &detail::Transport::failed,
                         [this](const QString& why) { failures << why; });
    }
};

// Every test gets a port of its own; the names are the fixture's.
class SerialTransport : public ::testing::Test {
  protected:
    OpenPort port;
    std::unique_ptr<detail::Transport>& t = port.t;
    RawPty& pty = port.pty;
    QStringList& failures = port.failures;
};

}  // namespace

TEST_F(SerialTransport, ADrainedPortWhoseNotifierFiresLateIsNotLost) {
    ASSERT_TRUE(t) << port.open_error.toStdString();
    int drained = 0;
    for (int i = 0; i < kRounds && failures.isEmpty(); ++i) {
        ASSERT_TRUE(pty.send("$VNYMR,+000.000*00\r\n"));
        ::usleep(2000);  // the bytes are in the slave's queue: the next poll reports them
        // A command queued in the same pass as the notifier takes the bytes first.
        QMetaObject::invokeMethod(
            t.get(),
            [&] {
                if (t->waitForData(50)) ++drained;
                t->readAll();
                t->discardInput();
            },
            Qt::QueuedConnection);
        QCoreApplication::processEvents();
        QCoreApplication::processEvents();
    }
    EXPECT_TRUE(failures.isEmpty()) << failures.join("; ").toStdString();
    EXPECT_GT(drained, 0) << "the queued command never found bytes: the race was not set up";
    EXPECT_TRUE(t->isOpen());
}

TEST_F(SerialTransport, AHangUpIsStillLost) {
    ASSERT_TRUE(t) << port.open_error.toStdString();
    ASSERT_TRUE(pty.send("$VNYMR\r\n"));
    QByteArray got;
    ASSERT_TRUE(waitUntil(
        [&] {
            got += t->readAll();
            return !got.isEmpty();
        },
        2000));
    ::close(pty.master);  // the cable pulled
    pty.master = -1;
    ASSERT_TRUE(waitUntil([&] { return !failures.isEmpty(); }, 3000))
        << "a hung-up port was not reported";
    EXPECT_EQ(failures.size(), 1);
}
