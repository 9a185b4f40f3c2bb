// The link worker's data path: bytes -> framer -> session file (every byte, exactly once, in
// order), command replies, decoded samples into the ring; health and stall detection.
#include <algorithm>

#include "imuwb/protocol/ascii.hpp"
#include "imuwb/protocol/binary.hpp"
#include "imuwb/protocol/commands.hpp"
#include "worker.hpp"

namespace imuwb::link {

void Worker::onReadyRead() {
    if (transport_) ingest(transport_->readAll());
}

void Worker::ingest(const QByteArray& bytes) {
    if (bytes.isEmpty()) return;
    const std::int64_t now = session::SessionWriter::now_ns();
    const auto n = static_cast<quint64>(bytes.size());
    frame_now_ns_ = now;
    last_rx_ns_ = now;
    bytes_total_ += n;
    window_bytes_ += n;
    if (stalled_ && state_ == LinkState::Streaming) {
        stalled_ = false;
        emit warning(QString("data flowing again from %1").arg(port_));
    }
    if (writer_) raw_.append(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    framer_.feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                               static_cast<std::size_t>(bytes.size())));
    if (writer_) flushSkipped(now);
}

void Worker::recordSpan(std::int64_t now_ns, std::uint64_t from, std::uint64_t to) {
    from = std::max({from, recorded_to_, raw_base_});
    to = std::min<std::uint64_t>(to, raw_base_ + raw_.size());
    if (to <= from) return;
    const std::string_view slice(raw_.data() + (from - raw_base_), to - from);
    try {
        writer_->write_received(now_ns, slice);
    } catch (const std::exception& e) {
        // Not expected (the writer buffers); keep the link alive and tell the user.
        emit warning(QString("recording: %1").arg(e.what()));
    }
    ++records_;
    recorded_bytes_ += static_cast<qint64>(to - from);
    recorded_to_ = to;
}

void Worker::flushSkipped(std::int64_t now_ns) {
    // Everything before the bytes the framer still holds is decided: bytes not claimed by a
    // frame are garbage and go to the file now, as they are.
    const auto& c = framer_.counters();
    const std::uint64_t settled = framer_.offset() - c.pending_bytes;
    recordSpan(now_ns, recorded_to_, settled);
    if (recorded_to_ > raw_base_) {
        raw_.erase(0, static_cast<std::size_t>(recorded_to_ - raw_base_));
        raw_base_ = recorded_to_;
    }
}

void Worker::onFrame(const protocol::Frame& f) {
    const std::int64_t now = frame_now_ns_;
    if (writer_ && f.offset < raw_base_) {
        // A frame that began before the recording did: not part of the file.
        recorded_to_ = std::max(recorded_to_, f.offset + f.size);
    } else if (writer_) {
        recordSpan(now, recorded_to_, f.offset);       // garbage before the frame
        recordSpan(now, f.offset, f.offset + f.size);  // the frame itself
    }
    if (!f.good()) return;
    if (f.kind == protocol::FrameKind::Binary) {
        ++window_lines_;
        if (protocol::decode_binary_packet(f.bytes, scratch_)) {
            ring_->push(LiveSample{now, scratch_});
        }
        return;
    }
    const std::string_view text = f.text();
    if (!pending_cmd_.empty() && !pending_done_) {
        const protocol::ReplyMatch m = protocol::match_reply(pending_cmd_, text);
        if (m.kind != protocol::ReplyKind::Unrelated) {
            pending_done_ = true;
            pending_outcome_.line.assign(text);
            pending_outcome_.payload.assign(m.payload);
            if (m.kind == protocol::ReplyKind::Error) {
                pending_outcome_.kind = Outcome::Kind::DeviceError;
                pending_outcome_.error = m.error;
            } else {
                pending_outcome_.kind = Outcome::Kind::Ok;
            }
            return;
        }
    }
    const std::string_view code = f.check.code;
    if (code == "ERR") {
        protocol::DeviceErrorReply err;
        if (protocol::parse_error_reply(text, err))
            emit warning(QString("unsolicited %1").arg(QString::fromStdString(err.message())));
        return;
    }
    if (!protocol::is_async_data_code(code)) return;
    ++window_lines_;
    if (!protocol::parse_ascii_sample(text, scratch_)) return;
    if (scratch_.has(protocol::field::Count)) {
        if (last_count_ && scratch_.count > *last_count_ + 1)
            sequence_gaps_ += scratch_.count - *last_count_ - 1;
        last_count_ = scratch_.count;
    }
    ring_->push(LiveSample{now, scratch_});
}

Health Worker::health() const {
    const auto& c = framer_.counters();
    const auto& b = baseline_;
    Health h;
    h.lines_per_s = lines_per_s_;
    h.bytes_per_s = bytes_per_s_;
    h.configured_rate_hz = config_.rate_hz.value_or(0.0);
    h.lines_good = (c.good_lines - b.good_lines) + (c.binary_packets - b.binary_packets);
    h.checksum_failures = (c.checksum_failures - b.checksum_failures) +
                          (c.binary_crc_failures - b.binary_crc_failures);
    h.malformed = (c.malformed_lines - b.malformed_lines) +
                  (c.oversized_lines - b.oversized_lines) + (c.truncated_lines - b.truncated_lines);
    h.skipped_bytes = c.skipped_bytes - b.skipped_bytes;
    h.ring_overflows = ring_->overflows();
    h.sequence_gaps = sequence_gaps_;
    h.bytes_total = bytes_total_;
    h.recording = writer_ != nullptr;
    h.lines_recorded = records_;
    h.bytes_recorded = recorded_bytes_;
    return h;
}

void Worker::healthTick() {
    const std::int64_t now = session::SessionWriter::now_ns();
    const double dt = static_cast<double>(now - window_start_ns_) * 1e-9;
    if (dt > 0) {
        lines_per_s_ = static_cast<double>(window_lines_) / dt;
        bytes_per_s_ = static_cast<double>(window_bytes_) / dt;
    }
    window_lines_ = 0;
    window_bytes_ = 0;
    window_start_ns_ = now;
    emit healthUpdated(health());
}

void Worker::stallTick() {
    if (state_ != LinkState::Streaming || stalled_ || !expect_stream_ ||
        options_.stall_timeout_ms <= 0)
        return;
    const std::int64_t now = session::SessionWriter::now_ns();
    double limit_ms = options_.stall_timeout_ms;
    if (config_.rate_hz && *config_.rate_hz > 0)
        limit_ms = std::max(limit_ms, 3000.0 / *config_.rate_hz);
    if (static_cast<double>(now - last_rx_ns_) * 1e-6 < limit_ms) return;
    stalled_ = true;
    const double silent_s = static_cast<double>(now - last_rx_ns_) * 1e-9;
    writeMarker("GAP", {{"reason", "stalled"}, {"silent_s", silent_s}});
    emit errorOccurred(LinkError{
        LinkError::Kind::Stalled,
        QString("%1 is open but nothing has arrived for %2 s: the unit stopped sending (async "
                "output off, a stalled or reset device, or a cable problem). Waiting for data.")
            .arg(port_)
            .arg(silent_s, 0, 'f', 1)});
}

void Worker::writeMarker(const char* type, const nlohmann::json& json) {
    if (!writer_) return;
    try {
        writer_->write_marker(session::SessionWriter::now_ns(), type, json);
        ++records_;
    } catch (const std::exception& e) {
        emit warning(QString("recording: %1").arg(e.what()));
    }
}

}  // namespace imuwb::link
