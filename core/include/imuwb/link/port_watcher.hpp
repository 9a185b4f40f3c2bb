#pragma once
// PortWatcher: serial port discovery with hot-plug updates. Polls QSerialPortInfo (about once a
// second, in the thread it lives in) and emits portsChanged only when the list changed. The
// simulated VN-100 ("sim:vn100") is always listed, last.
#include <QList>
#include <QObject>
#include <QTimer>

#include "imuwb/link/types.hpp"

namespace imuwb::link {

// The ports present now (the simulated one last). FTDI adapters (vendor 0x0403) are marked.
QList<PortInfo> listPorts(bool include_simulated = true);

class PortWatcher : public QObject {
    Q_OBJECT
  public:
    explicit PortWatcher(QObject* parent = nullptr, int interval_ms = 1000);

    QList<PortInfo> ports() const { return ports_; }
    // Polls now (also done by the timer); emits portsChanged if the list changed.
    void refresh();

  signals:
    void portsChanged(QList<imuwb::link::PortInfo> ports);

  private:
    QTimer timer_;
    QList<PortInfo> ports_;
};

}  // namespace imuwb::link
