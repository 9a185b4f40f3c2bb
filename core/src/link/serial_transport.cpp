// Transport over a real serial port (or a pseudo-terminal) with QSerialPort.
#include <poll.h>
#include <QFileInfo>
#include <QSerialPort>

#include "imuwb/link/port_errors.hpp"
#include "transport.hpp"

namespace imuwb::link::detail {

namespace {

class SerialTransport final : public Transport {
  public:
    explicit SerialTransport(const QString& port) : port_name_(port), port_(this) {
        connect(&port_, &QSerialPort::readyRead, this, &Transport::readyRead);
        connect(&port_, &QSerialPort::errorOccurred, this, &SerialTransport::onError);
    }

    bool open(std::uint32_t baud, LinkError& error) override {
        close();
        port_.setPortName(port_name_);
        port_.setBaudRate(static_cast<qint32>(baud));
        port_.setDataBits(QSerialPort::Data8);
        port_.setParity(QSerialPort::NoParity);
        port_.setStopBits(QSerialPort::OneStop);
        port_.setFlowControl(QSerialPort::NoFlowControl);
        opening_ = true;
        const bool ok = port_.open(QIODevice::ReadWrite);
        opening_ = false;
        if (!ok) {
            error = describeOpenFailure(diagnoseOpenFailure(port_name_, port_.errorString()));
            port_.clearError();
            return false;
        }
        baud_ = baud;
        failed_ = false;
        return true;
    }

    void close() override {
        if (port_.isOpen()) port_.close();
        port_.clearError();
    }
    bool isOpen() const override { return port_.isOpen(); }

    bool setBaud(std::uint32_t baud, QString& error) override {
        if (!port_.setBaudRate(static_cast<qint32>(baud))) {
            error = QString("cannot set %1 to %2 baud: %3")
                        .arg(port_name_)
                        .arg(baud)
                        .arg(port_.errorString());
            port_.clearError();
            return false;
        }
        baud_ = baud;
        return true;
    }
    std::uint32_t baud() const override { return baud_; }

    bool write(std::string_view bytes) override {
        if (!port_.isOpen()) return false;
        const qint64 n = port_.write(bytes.data(), static_cast<qint64>(bytes.size()));
        port_.flush();
        return n == static_cast<qint64>(bytes.size());
    }
    QByteArray readAll() override { return port_.isOpen() ? port_.readAll() : QByteArray(); }
    bool waitForData(int ms) override {
        if (!port_.isOpen()) return false;
        if (port_.bytesAvailable() > 0) return true;
        return port_.waitForReadyRead(ms);
    }
    void discardInput() override {
        if (!port_.isOpen()) return;
        port_.clear(QSerialPort::Input);
        port_.readAll();
    }
    QString portName() const override { return port_name_; }

  private:
    void onError(QSerialPort::SerialPortError e) {
        if (e == QSerialPort::NoError || opening_ || failed_) return;
        if (e == QSerialPort::TimeoutError) {  // waitForReadyRead timing out is not a failure
            port_.clearError();
            return;
        }
        const bool fatal = e == QSerialPort::ResourceError || e == QSerialPort::WriteError ||
                           e == QSerialPort::DeviceNotFoundError ||
                           e == QSerialPort::PermissionError ||
                           (e == QSerialPort::ReadError && hungUp());
        const QString why = port_.errorString();
        port_.clearError();
        if (!fatal) return;
        failed_ = true;
        emit failed(why);
    }

    // Qt 6.4 reports a read that returns no bytes as a ReadError, with whatever errno was left
    // ("Inappropriate ioctl for device"). A port in raw mode (VMIN = VTIME = 0) returns no bytes
    // whenever the read notifier fires after the bytes were already taken, as when a command
    // drained the port in the same event-loop pass: the port is fine. It is gone when the
    // terminal hung up (unplug, pseudo-terminal master closed), failed, or its node vanished.
    bool hungUp() {
        pollfd p{static_cast<int>(port_.handle()), POLLIN, 0};
        if (p.fd < 0) return true;
        if (::poll(&p, 1, 0) < 0) return true;
        const QString node =
            port_name_.startsWith('/') ? port_name_ : QStringLiteral("/dev/") + port_name_;
        return (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 || !QFileInfo::exists(node);
    }

    QString port_name_;
    QSerialPort port_;
    std::uint32_t baud_ = 0;
    bool opening_ = false;
    bool failed_ = false;
};

}  // namespace

std::unique_ptr<Transport> makeSerialTransport(const QString& port) {
    return std::make_unique<SerialTransport>(port);
}

}  // namespace imuwb::link::detail
