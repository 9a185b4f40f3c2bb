#include "connection_panel.hpp"

#include <QFormLayout>
#include <QGroupBox>
#include <QVBoxLayout>

#include "imuwb/protocol/registers.hpp"

namespace imuwb::ui {

namespace {
QString q(const std::string& s) {
    return QString::fromStdString(s);
}
}  // namespace

ConnectionPanel::ConnectionPanel(link::Link* lnk, QWidget* parent) : QWidget(parent), link_(lnk) {
    auto* conn = new QGroupBox(tr("Connection"));
    auto* cf = new QFormLayout(conn);
    port_ = new QComboBox;
    port_->setObjectName(QStringLiteral("portCombo"));
    baud_ = new QComboBox;
    baud_->setObjectName(QStringLiteral("baudCombo"));
    baud_->addItem(tr("auto-detect"), 0u);
    for (auto b : protocol::kBaudRates)
        baud_->addItem(QString::number(b), b);
    connect_ = new QPushButton(tr("Co&nnect"));
    connect_->setObjectName(QStringLiteral("connectButton"));
    state_ = new QLabel(tr("closed"));
    state_->setObjectName(QStringLiteral("linkState"));
    identity_ = new QLabel(tr("no device"));
    identity_->setObjectName(QStringLiteral("identity"));
    identity_->setWordWrap(true);
    error_ = new QLabel;
    error_->setObjectName(QStringLiteral("linkError"));
    error_->setWordWrap(true);
    error_->setStyleSheet(QStringLiteral("color: #c0392b"));
    cf->addRow(tr("Port"), port_);
    cf->addRow(tr("Baud"), baud_);
    cf->addRow(connect_);
    cf->addRow(tr("State"), state_);
    cf->addRow(tr("Device"), identity_);
    cf->addRow(error_);

    auto* cfg = new QGroupBox(tr("Device configuration"));
    auto* gf = new QFormLayout(cfg);
    async_ = new QComboBox;
    async_->setObjectName(QStringLiteral("asyncType"));
    async_->addItem(tr("(unchanged)"), QString());
    for (const auto& a : protocol::ador_table()) {
        if (!a.vn100) continue;
        const QString hdr = QString::fromLatin1(a.header);
        const QString code = hdr.isEmpty() ? QStringLiteral("OFF") : hdr.mid(2);
        async_->addItem(QStringLiteral("%1 - %2").arg(code, QString::fromLatin1(a.name)), code);
    }
    rate_ = new QComboBox;
    rate_->setObjectName(QStringLiteral("asyncRate"));
    rate_->addItem(tr("(unchanged)"), 0.0);
    for (auto r : protocol::kAsyncRates)
        if (r > 0) rate_->addItem(QStringLiteral("%1 Hz").arg(r), static_cast<double>(r));
    dev_baud_ = new QComboBox;
    dev_baud_->setObjectName(QStringLiteral("deviceBaud"));
    dev_baud_->addItem(tr("(unchanged)"), 0u);
    for (auto b : protocol::kBaudRates)
        dev_baud_->addItem(QString::number(b), b);
    gf->addRow(tr("Async output"), async_);
    gf->addRow(tr("Rate"), rate_);
    gf->addRow(tr("Baud"), dev_baud_);
    for (int i = 0; i < 3; ++i) {
        binary_[i] = new QLineEdit;
        binary_[i]->setObjectName(QStringLiteral("binaryOutput%1").arg(i + 1));
        binary_[i]->setPlaceholderText(tr("unchanged, or e.g. 1,16,01,0129"));
        binary_[i]->setToolTip(
            tr("Register %1: AsyncMode,RateDivisor,Groups(hex),masks(hex)").arg(75 + i));
        gf->addRow(tr("Binary output %1").arg(i + 1), binary_[i]);
    }
    flash_ = new QCheckBox(tr("Save to flash ($VNWNV)"));
    flash_->setObjectName(QStringLiteral("saveToFlash"));
    apply_ = new QPushButton(tr("&Apply configuration"));
    apply_->setObjectName(QStringLiteral("applyConfig"));
    apply_->setEnabled(false);
    gf->addRow(flash_);
    gf->addRow(apply_);

    auto* layout = new QVBoxLayout(this);
    layout->addWidget(conn);
    layout->addWidget(cfg);
    layout->addStretch();

    if (!link_) {
        connect_->setEnabled(false);
        showError(tr("Live acquisition is disabled in this window."));
        return;
    }
    watcher_ = new link::PortWatcher(this);
    connect(watcher_, &link::PortWatcher::portsChanged, this, &ConnectionPanel::onPorts);
    onPorts(watcher_->ports().isEmpty() ? link::listPorts(true) : watcher_->ports());
    connect(connect_, &QPushButton::clicked, this, [this] {
        if (link_->state() == link::LinkState::Closed || link_->state() == link::LinkState::Error) {
            const auto b = baud_->currentData().toUInt();
            connectTo(port_->currentData().toString(),
                      b ? std::optional<std::uint32_t>(b) : std::nullopt);
        } else {
            disconnectLink();
        }
    });
    connect(apply_, &QPushButton::clicked, this, &ConnectionPanel::applyConfig);
    connect(link_, &link::Link::stateChanged, this, &ConnectionPanel::onState);
    connect(link_, &link::Link::identified, this, [this](const link::DeviceIdentity& id) {
        answers_commands_ = id.answers_commands;
        apply_->setEnabled(answers_commands_ && link_->state() == link::LinkState::Streaming);
        apply_->setToolTip(answers_commands_ ? QString()
                                             : tr("Disabled: %1").arg(q(link::kNoCommandsReason)));
        if (!id.answers_commands) {
            identity_->setText(tr("Identity %1 (it streams valid data at %2 baud)")
                                   .arg(q(link::kNoCommandsReason))
                                   .arg(id.baud));
            return;
        }
        identity_->setText(
            tr("%1 (hardware %2), serial %3, firmware %4, at %5 baud")
                .arg(q(id.model), q(id.hardware_revision), q(id.serial), q(id.firmware))
                .arg(id.baud));
    });
    connect(link_, &link::Link::configured, this, [this](const link::DeviceConfig& c) {
        if (!answers_commands_) return;  // configuration unknown: the identity line says why
        QString t = identity_->text().section(QStringLiteral("\n"), 0, 0);
        t += tr("\nsending %1 at %2 Hz")
                 .arg(q(c.async_type.value_or("?")))
                 .arg(c.rate_hz.value_or(0.0));
        identity_->setText(t);
    });
    connect(link_, &link::Link::errorOccurred, this, [this](const link::LinkError& e) {
        if (e.kind != link::LinkError::Kind::Recording) showError(e.message);  // the
        // recording panel shows its own, and clears it when a recording starts
    });
    connect(link_, &link::Link::warning, this, [this](const QString& w) { showError(w); });
}

void ConnectionPanel::onPorts(const QList<link::PortInfo>& ports) {
    const QString keep = port_->currentData().toString();
    QSignalBlocker b(port_);
    port_->clear();
    for (const auto& p : ports) {
        QString label = p.simulated ? tr("Simulated VN-100") : p.name;
        if (!p.simulated && !p.description.isEmpty())
            label += QStringLiteral(" (%1)").arg(p.description);
        if (p.ftdi) label += tr(" [FTDI]");
        port_->addItem(label, p.systemLocation);
    }
    const int i = port_->findData(keep);
    port_->setCurrentIndex(i >= 0 ? i : 0);
}

void ConnectionPanel::connectTo(const QString& port, std::optional<std::uint32_t> baud) {
    if (!link_) return;
    error_->clear();
    identity_->setText(tr("identifying ..."));
    const int i = port_->findData(port);
    if (i >= 0) port_->setCurrentIndex(i);
    link_->open(port, baud);
}

void ConnectionPanel::disconnectLink() {
    if (link_) link_->close();
}

void ConnectionPanel::onState(link::LinkState s) {
    state_->setText(QString::fromLatin1(link::to_string(s)));
    const bool open = s != link::LinkState::Closed && s != link::LinkState::Error;
    if (!open) answers_commands_ = true;  // the next device says for itself
    connect_->setText(open ? tr("Disco&nnect") : tr("Co&nnect"));
    apply_->setEnabled(s == link::LinkState::Streaming && answers_commands_);
    port_->setEnabled(!open);
    baud_->setEnabled(!open);
    if (s == link::LinkState::Streaming) error_->clear();
}

void ConnectionPanel::showError(const QString& text) {
    error_->setText(text);
}

bool ConnectionPanel::formConfig(link::DeviceConfig& c, QString& error) const {
    c = {};
    if (const QString a = async_->currentData().toString(); !a.isEmpty())
        c.async_type = a.toStdString();
    if (const double r = rate_->currentData().toDouble(); r > 0) c.rate_hz = r;
    if (const auto b = dev_baud_->currentData().toUInt(); b) c.baud = b;
    for (int i = 0; i < 3; ++i) {
        const QString text = binary_[i]->text().trimmed();
        if (text.isEmpty()) continue;
        protocol::BinaryOutputConfig out;
        std::string why;
        if (!protocol::parse_binary_output(text.toStdString(), out, &why)) {
            error = tr("Binary output %1 (register %2): %3").arg(i + 1).arg(75 + i).arg(q(why));
            return false;
        }
        c.binary_outputs[static_cast<std::size_t>(i)] = out;
    }
    c.save_to_flash = flash_->isChecked();
    return true;
}

void ConnectionPanel::applyConfig() {
    link::DeviceConfig c;
    QString err;
    if (!formConfig(c, err)) {
        showError(err);
        return;
    }
    error_->clear();
    link_->configure(c);
}

}  // namespace imuwb::ui
