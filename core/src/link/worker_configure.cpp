// The link worker's configuration in the safe order (vectornav-protocol.md 4.2 and 8.4):
// $VNASY,0 -> register writes, each echo awaited -> baud: write, echo, 50 ms, switch the host,
// verify with a model read -> $VNWNV if asked -> $VNASY,1. A faster baud is switched before the
// other writes (so that a higher rate fits), a slower one after them.
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/registers.hpp"
#include "worker.hpp"

namespace imuwb::link {

namespace {

// About how long one line of an async ASCII message is (YMR: 122 bytes as the device sends it).
std::size_t estimatedLineBytes(protocol::MessageKind kind) {
    if (kind == protocol::MessageKind::YMR) return 122;
    return 7 + protocol::data_field_count(kind) * 10 + 5;
}

std::optional<std::uint32_t> adorCode(const std::string& type) {
    if (type == "OFF" || type == "off") return 0u;
    const protocol::MessageKind kind = protocol::kind_from_code(type);
    if (kind == protocol::MessageKind::Unknown) return std::nullopt;
    return protocol::ador_of(kind);
}

}  // namespace

bool Worker::writeAndConfirm(const std::string& what, const std::string& line) {
    const Outcome o = command(line);
    if (o.ok()) return true;
    if (o.kind != Outcome::Kind::Aborted) emit errorOccurred(commandError(what, o));
    return false;
}

bool Worker::readCommControl(const char* purpose, protocol::CommProtocolControl& cpc) {
    const Outcome o = readRegister(protocol::reg::CommunicationProtocolControl);
    if (o.ok() && protocol::parse_comm_protocol_control(o.payload, cpc)) return true;
    emit errorOccurred(commandError(std::string("reading register 30 (") + purpose + ")", o));
    return false;
}

bool Worker::writeSerialCount(std::uint8_t count) {
    protocol::CommProtocolControl cpc;
    if (!readCommControl("serial count", cpc)) return false;
    cpc.serial_count = count;
    std::string err;
    const auto v = protocol::format_comm_protocol_control(cpc, &err);
    if (!v) {
        emit errorOccurred(LinkError{LinkError::Kind::Other, QString::fromStdString(err)});
        return false;
    }
    if (!writeAndConfirm("setting the serial count (register 30)",
                         encode_write_register(30, *v, tx_checksum_)))
        return false;
    last_count_.reset();  // counting starts again with the next counted line
    return true;
}

bool Worker::switchChecksum(protocol::ChecksumMode mode) {
    using protocol::ChecksumMode;
    const char* what = "setting the checksum (register 30)";
    protocol::CommProtocolControl cpc;
    if (!readCommControl("checksum mode", cpc)) return false;
    Outcome o;
    // SerialChecksum: 1 = 8-bit. CRC-16 is 2 per VNPL/UM004 and 3 per VNSDK, and which one a
    // given firmware takes is unverified: try 2, then 3, and believe only the unit's replies.
    std::vector<std::uint8_t> candidates{1};
    if (mode == ChecksumMode::Crc16) candidates = {2, 3};
    std::string tried;
    std::optional<Outcome> rejected;
    for (const std::uint8_t value : candidates) {
        cpc.serial_checksum = value;
        std::string err;
        const auto v = protocol::format_comm_protocol_control(cpc, &err);
        if (!v) {
            emit errorOccurred(LinkError{LinkError::Kind::Other, QString::fromStdString(err)});
            return false;
        }
        tried += (tried.empty() ? "" : " and ") + std::to_string(value);
        o = command(encode_write_register(30, *v, tx_checksum_));
        if (o.kind == Outcome::Kind::DeviceError) {  // e.g. invalid parameter: the next value
            rejected = o;
            continue;
        }
        if (!o.ok()) {
            if (o.kind != Outcome::Kind::Aborted) emit errorOccurred(commandError(what, o));
            return false;
        }
        // The reply to a read of register 30 is framed in the mode the unit now uses.
        o = readRegister(protocol::reg::CommunicationProtocolControl);
        if (!o.ok()) {
            emit errorOccurred(commandError("verifying the checksum mode (register 30)", o));
            return false;
        }
        const ChecksumMode now = protocol::check_line(o.line).mode;
        if (now == mode) {
            tx_checksum_ = mode == ChecksumMode::Crc16 ? ChecksumMode::Crc16 : ChecksumMode::Xor8;
            if (mode == ChecksumMode::Crc16)
                emit warning(QString("CRC-16 on: this unit takes SerialChecksum = %1").arg(value));
            return true;
        }
    }
    const QString why =
        QString("the unit does not answer in %1 mode after SerialChecksum = %2")
            .arg(mode == ChecksumMode::Crc16 ? "CRC-16" : "8-bit", QString::fromStdString(tried));
    LinkError e = rejected ? commandError(what, *rejected)
                           : LinkError{LinkError::Kind::DeviceError, QString(what) + ": " + why};
    if (rejected) e.message += " (" + why + ")";
    emit errorOccurred(e);
    return false;
}

bool Worker::switchBaud(std::uint32_t baud) {
    const std::uint32_t old = transport_->baud();
    std::string err;
    const auto values = protocol::format_baud({baud, 0}, &err);
    if (!values) {
        emit errorOccurred(LinkError{LinkError::Kind::Other, QString::fromStdString(err)});
        return false;
    }
    // The unit answers at the old rate, then switches.
    if (!writeAndConfirm(
            "setting the baud rate to " + std::to_string(baud),
            protocol::encode_write_register(protocol::reg::BaudRate, *values, tx_checksum_)))
        return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    QString qerr;
    if (!transport_->setBaud(baud, qerr)) {
        emit errorOccurred(LinkError{LinkError::Kind::Other, qerr});
        return false;
    }
    transport_->discardInput();
    framer_.finish();
    const Outcome o = readRegister(protocol::reg::Model);
    if (!o.ok()) {
        LinkError e = commandError("verifying the unit at " + std::to_string(baud) + " baud", o);
        if (o.kind == Outcome::Kind::Timeout) {
            // Go back to where the unit last answered, so that the link stays usable.
            transport_->setBaud(old, qerr);
            transport_->discardInput();
            e.message += QString(" The host is back at %1 baud.").arg(old);
        }
        emit errorOccurred(e);
        return false;
    }
    identity_.baud = baud;
    return true;
}

bool Worker::applyConfig(const DeviceConfig& req, DeviceConfig& applied) {
    using protocol::encode_write_register;
    if (!writeAndConfirm("pausing async output ($VNASY,0)",
                         protocol::encode_async_output(false, tx_checksum_)))
        return false;
    bool ok = true;
    std::string err;
    // A faster baud goes first, so that the new rate fits when it is written; a slower one goes
    // last, after the rate has come down (the unit refuses what does not fit: $VNERR,0C).
    const bool baud_change = req.baud && *req.baud != transport_->baud();
    const bool baud_first = baud_change && *req.baud > transport_->baud();
    if (baud_first) {
        ok = switchBaud(*req.baud);
        if (ok) applied.baud = *req.baud;
    }
    if (ok && req.serial_count) {
        ok = writeSerialCount(*req.serial_count);
        if (ok) applied.serial_count = req.serial_count;
    }
    if (ok && req.checksum) {
        ok = switchChecksum(*req.checksum);
        if (ok) applied.checksum = req.checksum;
    }
    if (ok && req.async_type) {
        const auto code = adorCode(*req.async_type);
        const auto v = code ? protocol::format_ador({*code, 0}, &err) : std::nullopt;
        ok = v && writeAndConfirm(
                      "setting the async output type to " + *req.async_type,
                      encode_write_register(protocol::reg::AsyncDataOutputType, *v, tx_checksum_));
        if (ok) applied.async_type = *req.async_type == "off" ? "OFF" : *req.async_type;
    }
    if (ok && req.rate_hz) {
        const auto hz = static_cast<std::uint32_t>(*req.rate_hz);
        const auto v = protocol::format_adof({hz, 0}, &err);
        ok = v && writeAndConfirm("setting the async output rate to " + std::to_string(hz) + " Hz",
                                  encode_write_register(protocol::reg::AsyncDataOutputFrequency, *v,
                                                        tx_checksum_));
        if (ok) applied.rate_hz = hz;
    }
    for (std::size_t i = 0; ok && i < req.binary_outputs.size(); ++i) {
        if (!req.binary_outputs[i]) continue;
        const auto v = protocol::format_binary_output(*req.binary_outputs[i], &err);
        const int reg = protocol::reg::BinaryOutput1 + static_cast<int>(i);
        ok = v && writeAndConfirm("setting binary output " + std::to_string(i + 1),
                                  encode_write_register(reg, *v, tx_checksum_));
        if (ok) applied.binary_outputs[i] = req.binary_outputs[i];
    }
    if (ok && baud_change && !baud_first) {
        ok = switchBaud(*req.baud);
        if (ok) applied.baud = *req.baud;
    }
    if (ok && req.save_to_flash) {
        // The flash write takes about 500 ms; VNSDK allows 1200.
        const Outcome o = command(protocol::encode_write_settings(tx_checksum_), 1500, 2);
        ok = o.ok();
        if (!ok && o.kind != Outcome::Kind::Aborted)
            emit errorOccurred(commandError("saving to flash ($VNWNV)", o));
    }
    if (!err.empty() && !ok)
        emit errorOccurred(LinkError{LinkError::Kind::Other, QString::fromStdString(err)});
    // Resume in every case: a half-applied configuration must not leave the unit silent.
    const bool resumed = writeAndConfirm("resuming async output ($VNASY,1)",
                                         protocol::encode_async_output(true, tx_checksum_));
    return ok && resumed;
}

void Worker::configure(const DeviceConfig& req) {
    if (!transport_ || !transport_->isOpen() || state_ != LinkState::Streaming) {
        emit errorOccurred(LinkError{LinkError::Kind::Other,
                                     "configure: the link is not streaming (open the port first)"});
        return;
    }
    if (stream_only_) {
        emit errorOccurred(LinkError{LinkError::Kind::Other,
                                     QString("configure: disabled for %1, %2")
                                         .arg(port_, QString::fromLatin1(kNoCommandsReason))});
        return;
    }
    // Check everything before the first byte goes out.
    if (req.async_type && !adorCode(*req.async_type)) {
        emit errorOccurred(LinkError{
            LinkError::Kind::Other,
            QString("configure: unknown async output type '%1' (YMR, YPR, QTN, IMU, ... or OFF)")
                .arg(QString::fromStdString(*req.async_type))});
        return;
    }
    if (req.rate_hz &&
        (*req.rate_hz < 0 ||
         *req.rate_hz != static_cast<double>(static_cast<std::uint32_t>(*req.rate_hz)) ||
         !protocol::is_valid_async_rate(static_cast<std::uint32_t>(*req.rate_hz)))) {
        emit errorOccurred(LinkError{
            LinkError::Kind::Other,
            QString("configure: %1 Hz is not an async output rate of the VN-100 (0, 1, 2, 4, 5, "
                    "10, 20, 25, 40, 50, 100 or 200)")
                .arg(*req.rate_hz)});
        return;
    }
    if (req.baud && !protocol::is_valid_baud(*req.baud)) {
        emit errorOccurred(LinkError{
            LinkError::Kind::Other,
            QString("configure: %1 is not a VN-100 baud rate (9600 ... 921600)").arg(*req.baud)});
        return;
    }
    const std::string type = req.async_type.value_or(config_.async_type.value_or("YMR"));
    const double rate = req.rate_hz.value_or(config_.rate_hz.value_or(0.0));
    const std::uint32_t baud = req.baud.value_or(transport_->baud());
    const protocol::MessageKind kind = protocol::kind_from_code(type);
    if (kind != protocol::MessageKind::Unknown && rate > 0 &&
        !protocol::rate_fits_baud(rate, baud, estimatedLineBytes(kind))) {
        emit warning(
            QString("%1 Hz of VN%2 (about %3 bytes a line) does not fit %4 baud (at most "
                    "%5 lines/s): the unit will drop lines or answer $VNERR,0C. Choose "
                    "a higher baud rate.")
                .arg(rate)
                .arg(QString::fromStdString(type))
                .arg(estimatedLineBytes(kind))
                .arg(baud)
                .arg(protocol::max_lines_per_second(baud, estimatedLineBytes(kind)), 0, 'f', 1));
    }
    stall_timer_.stop();
    DeviceConfig applied = config_;
    const bool ok = applyConfig(req, applied);
    config_ = applied;
    config_.baud = transport_ ? transport_->baud() : config_.baud;
    bool binary_on = false;
    for (const auto& bo : config_.binary_outputs)
        if (bo && bo->async_mode != 0 && bo->rate_divisor != 0 && bo->groups != 0) binary_on = true;
    expect_stream_ = binary_on || (config_.async_type.value_or("OFF") != "OFF" &&
                                   config_.rate_hz.value_or(1.0) > 0);
    nlohmann::json marker = {{"ok", ok}};
    if (config_.async_type) marker["async_type"] = *config_.async_type;
    if (config_.rate_hz) marker["rate_hz"] = *config_.rate_hz;
    if (config_.baud) marker["baud"] = *config_.baud;
    writeMarker("CONFIG", marker);
    last_rx_ns_ = session::SessionWriter::now_ns();
    last_count_.reset();
    if (state_ == LinkState::Streaming) stall_timer_.start();
    emit configured(config_);
}

}  // namespace imuwb::link
