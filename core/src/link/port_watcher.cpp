#include "imuwb/link/port_watcher.hpp"

#include <QSerialPortInfo>

namespace imuwb::link {

namespace {
constexpr quint16 kFtdiVendor = 0x0403;
}

QList<PortInfo> listPorts(bool include_simulated) {
    QList<PortInfo> out;
    for (const QSerialPortInfo& q : QSerialPortInfo::availablePorts()) {
        PortInfo p;
        p.name = q.portName();
        p.systemLocation = q.systemLocation();
        p.description = q.description();
        p.manufacturer = q.manufacturer();
        p.serialNumber = q.serialNumber();
        if (q.hasVendorIdentifier()) p.vendorId = q.vendorIdentifier();
        if (q.hasProductIdentifier()) p.productId = q.productIdentifier();
        p.ftdi = p.vendorId && *p.vendorId == kFtdiVendor;
        out.push_back(p);
    }
    std::sort(out.begin(), out.end(), [](const PortInfo& a, const PortInfo& b) {
        return a.systemLocation < b.systemLocation;
    });
    if (include_simulated) {
        PortInfo sim;
        sim.name = kSimulatedPort;
        sim.systemLocation = kSimulatedPort;
        sim.description = "Simulated VN-100 (in-process)";
        sim.manufacturer = "IMU Workbench";
        sim.simulated = true;
        out.push_back(sim);
    }
    return out;
}

PortWatcher::PortWatcher(QObject* parent, int interval_ms) : QObject(parent), timer_(this) {
    registerLinkMetaTypes();
    ports_ = listPorts();
    timer_.setInterval(interval_ms);
    connect(&timer_, &QTimer::timeout, this, &PortWatcher::refresh);
    timer_.start();
}

void PortWatcher::refresh() {
    QList<PortInfo> now = listPorts();
    if (now == ports_) return;
    ports_ = std::move(now);
    emit portsChanged(ports_);
}

}  // namespace imuwb::link
