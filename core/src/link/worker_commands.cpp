// The link worker's command engine: send, wait for the matching reply (while the stream keeps
// being framed, recorded and decoded), time out, retry.
#include <chrono>

#include "imuwb/protocol/commands.hpp"
#include "imuwb/protocol/registers.hpp"
#include "worker.hpp"

namespace imuwb::link {

namespace {
using Clock = std::chrono::steady_clock;
constexpr int kSliceMs = 20;  // the longest a wait blocks before checking abort / port loss
}  // namespace

Worker::Outcome Worker::command(const std::string& line, int timeout_ms, int attempts) {
    Outcome out;
    if (!transport_ || !transport_->isOpen() || lost_) {
        out.kind = Outcome::Kind::PortLost;
        return out;
    }
    if (stream_only_) {  // it would time out: refuse at once, the stream goes on
        out.kind = Outcome::Kind::NotAnswering;
        return out;
    }
    pending_cmd_ = line;
    for (int attempt = 0; attempt < std::max(1, attempts); ++attempt) {
        pending_done_ = false;
        pending_outcome_ = Outcome{};
        if (!transport_->write(line)) {
            out.kind = Outcome::Kind::PortLost;
            break;
        }
        const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
        while (!pending_done_) {
            if (aborted()) {
                pending_cmd_.clear();
                out.kind = Outcome::Kind::Aborted;
                return out;
            }
            if (lost_ || !transport_ || !transport_->isOpen()) {
                pending_cmd_.clear();
                out.kind = Outcome::Kind::PortLost;
                return out;
            }
            const auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now())
                    .count();
            if (left <= 0) break;
            transport_->waitForData(static_cast<int>(std::min<long long>(left, kSliceMs)));
            if (transport_) ingest(transport_->readAll());
        }
        if (pending_done_) {
            out = pending_outcome_;
            break;
        }
        out.kind = Outcome::Kind::Timeout;
    }
    pending_cmd_.clear();
    pending_done_ = false;
    return out;
}

Worker::Outcome Worker::readRegister(int id, int timeout_ms, int attempts) {
    Outcome o = command(protocol::encode_read_register(id, tx_checksum_), timeout_ms, attempts);
    if (o.ok()) {
        protocol::RegisterReply r;
        if (protocol::parse_register_reply(o.line, r)) o.payload.assign(r.values);
    }
    return o;
}

void Worker::pump(int ms) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(ms);
    while (transport_ && transport_->isOpen() && !lost_ && !aborted()) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) break;
        transport_->waitForData(static_cast<int>(std::min<long long>(left, kSliceMs)));
        if (transport_) ingest(transport_->readAll());
    }
}

LinkError Worker::commandError(const std::string& what, const Outcome& o) const {
    LinkError e;
    const QString w = QString::fromStdString(what);
    switch (o.kind) {
        case Outcome::Kind::Ok:
            e.kind = LinkError::Kind::Other;
            e.message = w + ": ok";
            break;
        case Outcome::Kind::DeviceError:
            e.kind = LinkError::Kind::DeviceError;
            e.message = QString("%1 on %2: the unit answered %3")
                            .arg(w, port_, QString::fromStdString(o.error.message()));
            break;
        case Outcome::Kind::Timeout:
            e.kind = LinkError::Kind::Timeout;
            e.message = QString(
                            "%1 on %2: no reply after %3 attempts of %4 ms. Check the baud "
                            "rate (try --baud auto) and the cable.")
                            .arg(w, port_)
                            .arg(options_.command_retries)
                            .arg(options_.command_timeout_ms);
            break;
        case Outcome::Kind::PortLost:
            e.kind = LinkError::Kind::Disconnected;
            e.message = QString("%1 on %2: the port was lost").arg(w, port_);
            break;
        case Outcome::Kind::Aborted:
            e.kind = LinkError::Kind::Other;
            e.message = QString("%1 on %2: cancelled (the link is shutting down)").arg(w, port_);
            break;
        case Outcome::Kind::NotAnswering:
            e.kind = LinkError::Kind::Other;
            e.message = QString("%1 on %2: not sent, %3 (it only streams; the recording goes on)")
                            .arg(w, port_, QString::fromLatin1(kNoCommandsReason));
            break;
    }
    return e;
}

}  // namespace imuwb::link
