// Registers 23, 25 and 84 written the safe way (types.hpp CompensationRequest;
// sensor-calibration.md 1.5): $VNASY,0 -> read the register (kept for a rollback) -> write ->
// read back and compare to the printed precision -> on a mismatch, write the old values back ->
// $VNWNV only when asked and only after a match -> $VNASY,1 in every case.
#include <nlohmann/json.hpp>

#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/compensation.hpp"
#include "worker.hpp"

namespace imuwb::link {
namespace {

nlohmann::json fields(const protocol::Compensation& c) {
    return {{"C", c.c}, {"B", c.b}};
}

}  // namespace

std::optional<protocol::Compensation> Worker::readCompensation(int reg, QString& why) {
    const Outcome o = readRegister(reg);
    if (!o.ok()) {
        why = commandError("reading " + protocol::compensation_name(reg), o).message;
        return std::nullopt;
    }
    protocol::Compensation c;
    std::string err;
    if (!protocol::parse_compensation(o.payload, c, &err)) {
        why = QString::fromStdString("reading " + protocol::compensation_name(reg) +
                                     ": the reply '" + o.line + "' is not 12 numbers: " + err);
        return std::nullopt;
    }
    return c;
}

bool Worker::transactCompensation(const CompensationRequest& req, CompensationReport& rep) {
    const std::string name = protocol::compensation_name(req.reg);
    rep.before = readCompensation(req.reg, rep.message);
    if (!rep.before) return false;
    if (!req.value) return true;
    std::string err;
    const auto text = protocol::format_compensation(*req.value, &err);
    if (!text) {
        rep.message = QString::fromStdString("writing " + name + ": " + err);
        return false;
    }
    rep.written = req.value;
    Outcome o = command(protocol::encode_write_register(req.reg, *text, tx_checksum_));
    if (!o.ok()) {
        rep.message = commandError("writing " + name, o).message;
        return false;
    }
    rep.readback = readCompensation(req.reg, rep.message);
    if (rep.readback && protocol::compensation_matches(*req.value, *rep.readback)) return true;
    if (rep.readback)
        rep.message = QString::fromStdString(
            name + ": the unit answered values that differ from those written by up to " +
            std::to_string(protocol::compensation_difference(*req.value, *rep.readback)) +
            " (more than the printed precision)");
    // Put back what was there: a half-written calibration is worse than the old one.
    const auto old_text = protocol::format_compensation(*rep.before, &err);
    if (old_text) {
        o = command(protocol::encode_write_register(req.reg, *old_text, tx_checksum_));
        QString ignored;
        const auto again = o.ok() ? readCompensation(req.reg, ignored) : std::nullopt;
        rep.restored = again && protocol::compensation_matches(*rep.before, *again);
    }
    rep.message += rep.restored ? "; the previous values were written back"
                                : "; the previous values could NOT be written back: check the "
                                  "register before saving";
    return false;
}

void Worker::writeCompensation(const CompensationRequest& req) {
    CompensationReport rep;
    rep.reg = req.reg;
    const auto done = [&] { emit compensationDone(rep); };
    if (!protocol::is_compensation_register(req.reg)) {
        rep.message =
            QString("register %1 is not a compensation register (23, 25 or 84)").arg(req.reg);
        return done();
    }
    if (!transport_ || !transport_->isOpen() || state_ != LinkState::Streaming) {
        rep.message = "the link is not streaming (open the port first)";
        return done();
    }
    if (stream_only_) {
        rep.message =
            QString("disabled for %1, %2").arg(port_, QString::fromLatin1(kNoCommandsReason));
        return done();
    }
    stall_timer_.stop();
    bool ok = false;
    const Outcome paused = command(protocol::encode_async_output(false, tx_checksum_));
    if (!paused.ok()) {
        rep.message = commandError("pausing async output ($VNASY,0)", paused).message;
    } else {
        ok = transactCompensation(req, rep);
        if (ok && req.value && req.save_to_flash) {
            // The flash write takes about 500 ms; VNSDK allows 1200.
            const Outcome o = command(protocol::encode_write_settings(tx_checksum_), 1500, 2);
            rep.saved = o.ok();
            if (!o.ok()) {
                ok = false;
                rep.message = commandError("saving to flash ($VNWNV)", o).message +
                              " (the new values are active but not saved)";
            }
        }
    }
    // Resume in every case: a failed write must not leave the unit silent.
    const Outcome resumed = command(protocol::encode_async_output(true, tx_checksum_));
    if (!resumed.ok()) {
        ok = false;
        if (!rep.message.isEmpty()) rep.message += "; ";
        rep.message += commandError("resuming async output ($VNASY,1)", resumed).message;
    }
    rep.ok = ok;
    if (req.value) {
        nlohmann::json marker = {{"register", req.reg}, {"ok", ok}, {"saved", rep.saved}};
        if (rep.before) marker["before"] = fields(*rep.before);
        if (rep.written) marker["written"] = fields(*rep.written);
        if (rep.restored) marker["restored"] = true;
        writeMarker("CONFIG", marker);
    }
    last_rx_ns_ = session::SessionWriter::now_ns();
    if (state_ == LinkState::Streaming) stall_timer_.start();
    done();
}

}  // namespace imuwb::link
