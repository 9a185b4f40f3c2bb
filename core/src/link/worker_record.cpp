// The link worker's recording: a session file written from the link thread.
#include "worker.hpp"

namespace imuwb::link {

namespace {

nlohmann::json configJson(const DeviceConfig& c) {
    nlohmann::json j = nlohmann::json::object();
    if (c.async_type) j["async_type"] = *c.async_type;
    if (c.rate_hz) j["rate_hz"] = *c.rate_hz;
    if (c.baud) j["baud"] = *c.baud;
    nlohmann::json bos = nlohmann::json::array();
    for (std::size_t i = 0; i < c.binary_outputs.size(); ++i) {
        const auto& bo = c.binary_outputs[i];
        if (!bo) continue;
        std::string text;
        if (auto t = protocol::format_binary_output(*bo)) text = *t;
        bos.push_back(
            {{"output", i + 1}, {"register", 75 + i}, {"value", text}, {"rate_hz", bo->rate_hz()}});
    }
    if (!bos.empty()) j["binary_outputs"] = bos;
    if (c.checksum)
        j["checksum"] = *c.checksum == protocol::ChecksumMode::Crc16  ? "crc16"
                        : *c.checksum == protocol::ChecksumMode::Xor8 ? "xor8"
                                                                      : "none";
    if (c.serial_count) j["serial_count"] = *c.serial_count;
    return j;
}

}  // namespace

void Worker::startRecording(const QString& path, const QString& notes, bool replace) {
    if (writer_) closeRecording(true);
    session::RecordingInfo info;
    if (identity_.answers_commands)
        info.device = {identity_.model, identity_.hardware_revision, identity_.serial,
                       identity_.firmware};  // a device that answers nothing: left unknown
    info.config = configJson(config_);
    info.notes = notes.toStdString();
    info.extra = {{"port", port_.toStdString()},
                  {"host_baud", transport_ ? transport_->baud() : 0},
                  {"answers_commands", identity_.answers_commands}};
    auto w = std::make_unique<session::SessionWriter>();
    try {
        session::WriterOptions options;
        options.replace_existing = replace;
        w->open(path.toStdString(), info, options);
    } catch (const std::exception& e) {
        emit errorOccurred(LinkError{LinkError::Kind::Recording,
                                     QString("cannot record: %1. Choose a new name, in a folder "
                                             "you can write to, with free space.")
                                         .arg(e.what())});
        return;
    }
    writer_ = std::move(w);
    record_path_ = path;
    record_notes_ = notes;
    raw_.clear();
    raw_base_ = framer_.offset();
    recorded_to_ = raw_base_;
    records_ = 0;
    recorded_bytes_ = 0;
    emit recordingStarted(path);
}

void Worker::suspendRecording() {
    if (!writer_ || !writer_->is_open()) return;
    recordSpan(session::SessionWriter::now_ns(), recorded_to_, framer_.offset());
    try {
        writer_->close();  // the #END trailer: the file is whole while the device is away
    } catch (const std::exception& e) {
        emit errorOccurred(LinkError{LinkError::Kind::Recording,
                                     QString("closing the recording: %1").arg(e.what())});
    }
    raw_.clear();
}

void Worker::resumeRecording(const nlohmann::json& why) {
    if (!writer_ || writer_->is_open()) return;
    try {
        writer_->resume(why);
    } catch (const std::exception& e) {
        emit errorOccurred(LinkError{
            LinkError::Kind::Recording,
            QString("cannot resume the recording: %1. What was recorded is closed on disk; start "
                    "a new recording.")
                .arg(e.what())});
        writer_.reset();
        emit recordingStopped(record_path_, records_);
        return;
    }
    raw_.clear();
    raw_base_ = framer_.offset();
    recorded_to_ = raw_base_;
}

void Worker::stopRecording() {
    closeRecording(true);
}

void Worker::closeRecording(bool emit_stopped) {
    if (!writer_) return;
    // Bytes the framer still holds (a line not finished yet) were received: they go in too.
    const std::int64_t now = session::SessionWriter::now_ns();
    recordSpan(now, recorded_to_, framer_.offset());
    quint64 lines = 0;
    try {
        const session::WriterCounts wc = writer_->counts();
        lines = wc.lines + wc.bytes;
        writer_->close();
    } catch (const std::exception& e) {
        emit errorOccurred(LinkError{LinkError::Kind::Recording,
                                     QString("closing the recording: %1").arg(e.what())});
    }
    writer_.reset();
    raw_.clear();
    if (emit_stopped) emit recordingStopped(record_path_, lines);
}

}  // namespace imuwb::link
