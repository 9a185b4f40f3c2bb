// The link worker's life cycle: open (fixed baud or auto-detect), identify, stream, lose the
// port, reconnect, record, close.
#include <array>

#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/registers.hpp"
#include "worker.hpp"

#include <utility>

namespace imuwb::link {

namespace {

// Auto-detect order: the factory default first, then the fastest, then the rest.
constexpr std::array<std::uint32_t, 9> kDetectOrder = {115200, 921600, 9600,   19200, 38400,
                                                       57600,  128000, 230400, 460800};

std::string asyncTypeOf(std::uint32_t ador) {
    if (ador == 0) return "OFF";
    const protocol::AdorInfo* info = protocol::ador_info(ador);
    if (!info || std::string_view(info->header).size() < 5) return "ADOR " + std::to_string(ador);
    return std::string(info->header + 2);
}

}  // namespace

Worker::Worker(LinkOptions options, SpscRing<LiveSample>* ring, std::atomic<bool>* abort,
               Mailbox* mailbox)
    : options_(options),
      ring_(ring),
      abort_(abort),
      mailbox_(mailbox),
      health_timer_(this),
      stall_timer_(this),
      reconnect_timer_(this),
      framer_([this](const protocol::Frame& f) { onFrame(f); }) {
    health_timer_.setInterval(options_.health_interval_ms);
    connect(&health_timer_, &QTimer::timeout, this, &Worker::healthTick);
    stall_timer_.setInterval(100);
    connect(&stall_timer_, &QTimer::timeout, this, &Worker::stallTick);
    reconnect_timer_.setInterval(options_.reconnect_interval_ms);
    connect(&reconnect_timer_, &QTimer::timeout, this, &Worker::reconnectTick);
}

Worker::~Worker() {
    shutdown();
}

void Worker::drainMailbox() {
    std::vector<std::function<void(Worker&)>> calls;
    {
        std::lock_guard lock(mailbox_->mu);
        calls.swap(mailbox_->calls);
    }
    for (auto& c : calls)
        c(*this);
}

void Worker::setState(LinkState s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void Worker::fail(const LinkError& e) {
    emit errorOccurred(e);
    if (transport_) transport_->close();
    setState(LinkState::Error);
}

void Worker::open(const QString& port, std::optional<std::uint32_t> baud) {
    close();
    port_ = port;
    requested_baud_ = baud;
    auto_baud_ = !baud.has_value();
    identity_ = DeviceIdentity{};
    config_ = DeviceConfig{};
    tx_checksum_ = protocol::ChecksumMode::Xor8;
    lost_ = false;
    if (baud && !protocol::is_valid_baud(*baud)) {
        fail(LinkError{LinkError::Kind::Other,
                       QString("%1 is not a VN-100 baud rate (9600, 19200, 38400, 57600, 115200, "
                               "128000, 230400, 460800 or 921600)")
                           .arg(*baud)});
        return;
    }
    setState(LinkState::Opening);
    transport_ = port == kSimulatedPort ? detail::makeSimTransport(options_)
                                        : detail::makeSerialTransport(port);
    connect(transport_.get(), &detail::Transport::readyRead, this, &Worker::onReadyRead);
    connect(transport_.get(), &detail::Transport::failed, this, [this](const QString& why) {
        if (lost_) return;
        lost_ = true;
        lost_reason_ = why;
        QMetaObject::invokeMethod(
            this, [this] { handlePortLost(); }, Qt::QueuedConnection);
    });
    if (!openTransport(baud.value_or(kDetectOrder[0]), true)) return;
    Probe probe = Probe::Nothing;
    if (baud) {
        probe = tryBaud(*baud);
        if (probe == Probe::Nothing) {
            if (aborted()) return;
            fail(LinkError{LinkError::Kind::Timeout,
                           QString("no VN-100 answered on %1 at %2 baud (no valid line, no reply "
                                   "to a model read). Try --baud auto, and check power and cable.")
                               .arg(port_)
                               .arg(*baud)});
            return;
        }
    } else {
        setState(LinkState::Detecting);
        const auto found = detectBaud();
        if (found) probe = found->second;
        if (!found) {
            if (aborted()) return;
            fail(LinkError{LinkError::Kind::Timeout,
                           QString("no VN-100 answered on %1 at any of the nine baud rates "
                                   "(listened for valid lines, then sent a model read at each). "
                                   "Check that the unit is powered and the cable is connected.")
                               .arg(port_)});
            return;
        }
    }
    if (probe == Probe::StreamOnly) {
        startStreamOnly();
        return;
    }
    stream_only_ = false;
    if (!identify()) return;
    readConfiguration();
    startStreaming();
}

bool Worker::openTransport(std::uint32_t baud, bool report) {
    LinkError err;
    if (transport_->open(baud, err)) return true;
    if (report) fail(err);
    return false;
}

Worker::Probe Worker::tryBaud(std::uint32_t baud) {
    if (!transport_ || aborted()) return Probe::Nothing;
    if (transport_->baud() != baud) {
        QString err;
        if (!transport_->setBaud(baud, err)) {
            emit warning(err);
            return Probe::Nothing;
        }
    }
    transport_->discardInput();
    framer_.finish();  // a frame cut by the switch ends here
    const auto valid = [this] {
        const auto& c = framer_.counters();
        return c.good_lines + c.binary_packets;
    };
    const std::uint64_t before = valid();
    pump(options_.listen_ms);
    const bool heard = valid() > before;
    const bool was_stream_only = std::exchange(stream_only_, false);  // probe for real
    const Outcome o =
        heard ? readRegister(protocol::reg::Model)
              : readRegister(protocol::reg::Model, options_.probe_wait_ms, options_.probe_attempts);
    stream_only_ = was_stream_only;
    if (o.ok()) return Probe::Answered;
    if (o.kind == Outcome::Kind::Aborted || o.kind == Outcome::Kind::PortLost)
        return Probe::Nothing;
    // Valid lines or packets (checksums verified) at this rate, but no reply: a device that only
    // streams. A wrong rate gives no valid line, so this is the rate.
    return valid() > before ? Probe::StreamOnly : Probe::Nothing;
}

std::optional<std::pair<std::uint32_t, Worker::Probe>> Worker::detectBaud() {
    for (std::uint32_t b : kDetectOrder) {
        if (aborted() || lost_) return std::nullopt;
        if (const Probe p = tryBaud(b); p != Probe::Nothing) return std::make_pair(b, p);
    }
    return std::nullopt;
}

void Worker::startStreamOnly() {
    stream_only_ = true;
    identity_ = DeviceIdentity{};
    identity_.model = identity_.hardware_revision = identity_.serial = identity_.firmware =
        kNoCommandsReason;
    identity_.baud = transport_->baud();
    identity_.answers_commands = false;
    emit identified(identity_);
    config_ = DeviceConfig{};
    config_.baud = transport_->baud();
    emit configured(config_);
    emit warning(QString("%1 sends valid VectorNav data at %2 baud but answers no command: "
                         "recording what it sends; identity and configuration are %3")
                     .arg(port_)
                     .arg(identity_.baud)
                     .arg(QString::fromLatin1(kNoCommandsReason)));
    startStreaming();
}

bool Worker::identify() {
    struct Item {
        int reg;
        const char* name;
        std::string* dest;
    };
    const std::array<Item, 4> items = {
        {{protocol::reg::Model, "model", &identity_.model},
         {protocol::reg::HardwareRevision, "hardware revision", &identity_.hardware_revision},
         {protocol::reg::SerialNumber, "serial number", &identity_.serial},
         {protocol::reg::FirmwareVersion, "firmware version", &identity_.firmware}}};
    for (const Item& it : items) {
        const Outcome o = readRegister(it.reg);
        if (!o.ok()) {
            if (o.kind != Outcome::Kind::Aborted)
                fail(commandError(
                    "reading register " + std::to_string(it.reg) + " (" + it.name + ")", o));
            return false;
        }
        std::string value;
        if (!protocol::parse_string_register(o.payload, value)) value = o.payload;
        *it.dest = value;
    }
    identity_.baud = transport_->baud();
    emit identified(identity_);
    return true;
}

void Worker::readConfiguration() {
    config_ = DeviceConfig{};
    config_.baud = transport_->baud();
    protocol::AdorSetting ador;
    Outcome o = readRegister(protocol::reg::AsyncDataOutputType);
    if (o.ok() && protocol::parse_ador(o.payload, ador))
        config_.async_type = asyncTypeOf(ador.code);
    protocol::AdofSetting adof;
    o = readRegister(protocol::reg::AsyncDataOutputFrequency);
    if (o.ok() && protocol::parse_adof(o.payload, adof)) config_.rate_hz = adof.hz;
    for (int i = 0; i < 3; ++i) {
        protocol::BinaryOutputConfig bo;
        o = readRegister(protocol::reg::BinaryOutput1 + i);
        if (o.ok() && protocol::parse_binary_output(o.payload, bo))
            config_.binary_outputs[static_cast<std::size_t>(i)] = bo;
    }
    protocol::CommProtocolControl cpc;
    o = readRegister(protocol::reg::CommunicationProtocolControl);
    // The mode the unit uses is the one its reply is framed in (register 30's CRC-16 value
    // differs between VectorNav's own libraries).
    if (o.ok() && protocol::parse_comm_protocol_control(o.payload, cpc)) {
        config_.checksum = protocol::check_line(o.line).mode;
        config_.serial_count = cpc.serial_count;
    }
    bool binary_on = false;
    for (const auto& bo : config_.binary_outputs)
        if (bo && bo->async_mode != 0 && bo->rate_divisor != 0 && bo->groups != 0) binary_on = true;
    expect_stream_ = binary_on || (config_.async_type.value_or("OFF") != "OFF" &&
                                   config_.rate_hz.value_or(1.0) > 0);
    emit configured(config_);
}

void Worker::startStreaming() {
    baseline_ = framer_.counters();
    last_count_.reset();
    stalled_ = false;
    last_rx_ns_ = session::SessionWriter::now_ns();
    window_start_ns_ = last_rx_ns_;
    window_bytes_ = window_lines_ = 0;
    setState(LinkState::Streaming);
    health_timer_.start();
    stall_timer_.start();
}

void Worker::handlePortLost() {
    if (!transport_) return;
    const QString why = lost_reason_;
    stall_timer_.stop();
    if (state_ == LinkState::Reconnecting) {  // a failed reconnect attempt
        suspendRecording();
        transport_->close();
        return;
    }
    ingest(transport_->readAll());
    transport_->close();
    framer_.finish();
    const std::int64_t now = session::SessionWriter::now_ns();
    if (writer_) {
        flushSkipped(now);
        // With reconnect on, the file is closed cleanly now and resumed when the port is back;
        // without, closeRecording() below closes it for good.
        writeMarker("GAP", {{"reason", why.toStdString()}, {"reconnect", auto_reconnect_}});
        if (auto_reconnect_) suspendRecording();
    }
    const QString what = QString("lost %1 (%2).").arg(port_, why);
    if (auto_reconnect_) {
        emit errorOccurred(LinkError{
            LinkError::Kind::Disconnected,
            what + (writer_ ? " The recording so far is closed cleanly on disk; it resumes in "
                              "the same file, with the gap marked, when the device returns."
                            : " Reconnecting when the device returns.")});
        setState(LinkState::Reconnecting);
        reconnect_timer_.start();
    } else {
        // The user is told first, then the file is closed (recordingStopped), then the state.
        emit errorOccurred(LinkError{LinkError::Kind::Disconnected,
                                     what + " Automatic reconnection is off; the session file "
                                            "was closed. Open the port again when it is back."});
        closeRecording(true);
        setState(LinkState::Error);
    }
}

void Worker::reconnectTick() {
    if (!transport_ || aborted()) return;
    lost_ = false;
    const std::uint32_t b = identity_.baud ? identity_.baud : requested_baud_.value_or(115200);
    if (!transport_->isOpen()) {
        LinkError err;
        if (!transport_->open(b, err)) return;  // not back yet
    }
    reconnect_timer_.stop();
    // The port is back: every byte from here on is recorded again (the probe replies too).
    resumeRecording({{"reason", "port reopened"}, {"port", port_.toStdString()}, {"baud", b}});
    bool ok = tryBaud(b) != Probe::Nothing;
    if (!ok && auto_baud_ && !lost_ && !aborted()) ok = detectBaud().has_value();
    if (aborted()) return;
    if (!ok || lost_) {
        suspendRecording();
        transport_->close();
        lost_ = false;
        reconnect_timer_.start();
        return;
    }
    identity_.baud = transport_->baud();
    if (writer_)
        writeMarker("GAP",
                    {{"reason", "reconnected"}, {"resumed", true}, {"baud", identity_.baud}});
    emit warning(QString("reconnected to %1 at %2 baud%3")
                     .arg(port_)
                     .arg(identity_.baud)
                     .arg(writer_ ? "; the recording goes on in the same file" : ""));
    startStreaming();
}

void Worker::close() {
    reconnect_timer_.stop();
    health_timer_.stop();
    stall_timer_.stop();
    closeRecording(true);
    if (transport_) {
        transport_->close();
        transport_.reset();
    }
    pending_cmd_.clear();
    lost_ = false;
    stream_only_ = false;
    setState(LinkState::Closed);
}

void Worker::shutdown() {
    close();
}

}  // namespace imuwb::link
