#pragma once
// The byte pipe under the link worker: a real serial port (QSerialPort) or the in-process
// simulated VN-100. Lives in the link thread. Private to imuwb_link.
#include <cstdint>
#include <memory>
#include <string_view>

#include <QByteArray>
#include <QObject>
#include <QString>

#include "imuwb/link/link.hpp"
#include "imuwb/link/types.hpp"

namespace imuwb::link::detail {

class Transport : public QObject {
    Q_OBJECT
  public:
    using QObject::QObject;
    ~Transport() override = default;

    // Opens at `baud`; on failure fills `error` (kind + what to do) and returns false.
    virtual bool open(std::uint32_t baud, LinkError& error) = 0;
    virtual void close() = 0;
    virtual bool isOpen() const = 0;
    // Changes the host rate of an open port.
    virtual bool setBaud(std::uint32_t baud, QString& error) = 0;
    virtual std::uint32_t baud() const = 0;
    virtual bool write(std::string_view bytes) = 0;
    virtual QByteArray readAll() = 0;
    // Blocks (this thread) up to `ms` for more bytes; true when bytes are available.
    virtual bool waitForData(int ms) = 0;
    // Drops bytes received but not read yet (after a baud switch).
    virtual void discardInput() = 0;
    virtual QString portName() const = 0;

  signals:
    void readyRead();
    // The port went away or failed (unplug, I/O error): emitted once per open.
    void failed(QString why);
};

std::unique_ptr<Transport> makeSerialTransport(const QString& port);
std::unique_ptr<Transport> makeSimTransport(const LinkOptions& options);

}  // namespace imuwb::link::detail
