#pragma once
// Helpers of the link tests: a QCoreApplication, waiting on the event loop, and a recorder of
// everything a Link signals.
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>

#include "imuwb/link/link.hpp"

namespace imuwb::link::test {

inline QCoreApplication& app() {
    if (auto* a = QCoreApplication::instance()) return *a;
    static int argc = 1;
    static char name[] = "test_link";
    static char* argv[] = {name, nullptr};
    static QCoreApplication instance(argc, argv);
    return instance;
}

// Runs the event loop until done() or timeout; returns done().
inline bool waitUntil(const std::function<bool()>& done, int timeout_ms) {
    app();
    if (done()) return true;
    QEventLoop loop;
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (done()) loop.quit();
    });
    QTimer::singleShot(timeout_ms, &loop, &QEventLoop::quit);
    poll.start(5);
    loop.exec();
    return done();
}

inline void spin(int ms) {
    waitUntil([] { return false; }, ms);
}

// Everything a Link emitted, in the test's thread.
struct Recorder {
    std::vector<LinkState> states;
    std::vector<LinkError> errors;
    std::vector<QString> warnings;
    std::optional<DeviceIdentity> identity;
    std::vector<DeviceConfig> configs;
    std::vector<Health> health;
    std::vector<QString> started;
    std::vector<std::pair<QString, quint64>> stopped;

    explicit Recorder(Link& l) {
        QObject::connect(&l, &Link::stateChanged, [this](LinkState s) { states.push_back(s); });
        QObject::connect(&l, &Link::errorOccurred,
                         [this](const LinkError& e) { errors.push_back(e); });
        QObject::connect(&l, &Link::warning, [this](const QString& w) { warnings.push_back(w); });
        QObject::connect(&l, &Link::identified, [this](const DeviceIdentity& d) { identity = d; });
        QObject::connect(&l, &Link::configured,
                         [this](const DeviceConfig& c) { configs.push_back(c); });
        QObject::connect(&l, &Link::healthUpdated,
                         [this](const Health& h) { health.push_back(h); });
        QObject::connect(&l, &Link::recordingStarted,
                         [this](const QString& p) { started.push_back(p); });
        QObject::connect(&l, &Link::recordingStopped,
                         [this](const QString& p, quint64 n) { stopped.emplace_back(p, n); });
    }
    bool streaming() const { return !states.empty() && states.back() == LinkState::Streaming; }
    bool hasError(LinkError::Kind k) const {
        for (const auto& e : errors)
            if (e.kind == k) return true;
        return false;
    }
    std::string errorText() const {
        std::string s;
        for (const auto& e : errors)
            s += std::string(to_string(e.kind)) + ": " + e.message.toStdString() + "\n";
        return s;
    }
};

}  // namespace imuwb::link::test
