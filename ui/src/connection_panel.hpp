#pragma once
// The connection panel: ports (hot-plug, the Simulated VN-100 always listed), baud or
// auto-detect, connect / disconnect, what the unit identified as, and the device configuration
// (async type, rate, baud, binary outputs, save to flash) with clear errors.
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QWidget>

#include "imuwb/link/link.hpp"
#include "imuwb/link/port_watcher.hpp"

namespace imuwb::ui {

class ConnectionPanel : public QWidget {
    Q_OBJECT
  public:
    // `link` may be null (live acquisition disabled): the panel says so.
    ConnectionPanel(link::Link* link, QWidget* parent = nullptr);

    void connectTo(const QString& port, std::optional<std::uint32_t> baud = std::nullopt);
    void disconnectLink();
    // The configuration the form describes; false with `error` set when it is not valid.
    bool formConfig(link::DeviceConfig& out, QString& error) const;
    void applyConfig();
    QComboBox* portCombo() const { return port_; }
    QString errorText() const { return error_->text(); }
    QString identityText() const { return identity_->text(); }

  private:
    void onPorts(const QList<link::PortInfo>& ports);
    void onState(link::LinkState s);
    void showError(const QString& text);

    link::Link* link_ = nullptr;
    link::PortWatcher* watcher_ = nullptr;
    QComboBox* port_ = nullptr;
    QComboBox* baud_ = nullptr;
    QPushButton* connect_ = nullptr;
    QLabel* state_ = nullptr;
    QLabel* identity_ = nullptr;
    QLabel* error_ = nullptr;
    QComboBox* async_ = nullptr;
    QComboBox* rate_ = nullptr;
    QComboBox* dev_baud_ = nullptr;
    QLineEdit* binary_[3] = {nullptr, nullptr, nullptr};
    QCheckBox* flash_ = nullptr;
    QPushButton* apply_ = nullptr;
    bool answers_commands_ = true;  // false for a device that only streams (configuration off)
};

}  // namespace imuwb::ui
