#pragma once
// The link worker: lives in the Link's thread and does everything there (port, framing,
// decoding, commands, recording, health, stall and reconnect). Private to imuwb_link.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QTimer>

#include "imuwb/link/link.hpp"
#include "imuwb/protocol/errors.hpp"
#include "imuwb/protocol/framer.hpp"
#include "imuwb/session/writer.hpp"
#include "transport.hpp"

namespace imuwb::link {

// What Link::post hands over: the data travels through a std::mutex (visible to TSan), and the
// worker is only woken by a queued invokeMethod by name.
struct Mailbox {
    std::mutex mu;
    std::vector<std::function<void(Worker&)>> calls;
};

struct Outbox {
    std::mutex mu;
    std::vector<std::function<void(Link&)>> calls;
};

class Worker : public QObject {
    Q_OBJECT
  public:
    Worker(LinkOptions options, SpscRing<LiveSample>* ring, std::atomic<bool>* abort,
           Mailbox* mailbox);
    ~Worker() override;

    // Runs every call posted so far, in order (invoked queued, by name, from Link::post).
    Q_INVOKABLE void drainMailbox();

    // All called in the worker's thread (queued by Link).
    void open(const QString& port, std::optional<std::uint32_t> baud);
    void close();
    void configure(const DeviceConfig& config);
    void writeCompensation(const CompensationRequest& request);
    void startRecording(const QString& path, const QString& notes, bool replace);
    void stopRecording();
    void setAutoReconnect(bool on) { auto_reconnect_ = on; }
    void shutdown();  // close everything (the file cleanly)

  signals:
    void stateChanged(imuwb::link::LinkState state);
    void identified(imuwb::link::DeviceIdentity identity);
    void configured(imuwb::link::DeviceConfig config);
    void compensationDone(imuwb::link::CompensationReport report);
    void errorOccurred(imuwb::link::LinkError error);
    void warning(QString message);
    void healthUpdated(imuwb::link::Health health);
    void recordingStarted(QString path);
    void recordingStopped(QString path, quint64 lines);

  private:
    // --- commands (worker_commands.cpp) ---
    struct Outcome {
        // NotAnswering: refused at once, the device answers no command (stream_only_).
        enum class Kind {
            Ok,
            DeviceError,
            Timeout,
            PortLost,
            Aborted,
            NotAnswering
        } kind = Kind::Timeout;
        std::string line;  // the reply line (without ending)
        protocol::DeviceErrorReply error;
        std::string payload;  // the reply's value fields
        bool ok() const noexcept { return kind == Kind::Ok; }
    };
    // Sends `line` and waits for its reply, `attempts` times `timeout_ms` at most.
    Outcome command(const std::string& line, int timeout_ms, int attempts);
    Outcome command(const std::string& line) {
        return command(line, options_.command_timeout_ms, options_.command_retries);
    }
    Outcome readRegister(int id, int timeout_ms, int attempts);
    Outcome readRegister(int id) {
        return readRegister(id, options_.command_timeout_ms, options_.command_retries);
    }
    // A LinkError for a failed command, naming it.
    LinkError commandError(const std::string& what, const Outcome& o) const;
    // Reads `ms` of traffic (framing, recording, samples) without a pending command.
    void pump(int ms);
    bool aborted() const noexcept { return abort_->load(std::memory_order_relaxed); }

    // --- opening (worker_open.cpp) ---
    bool openTransport(std::uint32_t baud, bool report);
    // Listens, then probes with a model read, at `baud`: the unit answered, or it only streamed
    // valid lines or packets (and answered nothing), or nothing valid came.
    enum class Probe { Nothing, StreamOnly, Answered };
    Probe tryBaud(std::uint32_t baud);
    // The first rate (kDetectOrder) at which something valid came, and what.
    std::optional<std::pair<std::uint32_t, Probe>> detectBaud();
    // Identity and configuration of a device that answers no command: unknown; then streaming.
    void startStreamOnly();
    bool identify();
    void readConfiguration();
    void startStreaming();
    void reconnectTick();
    void handlePortLost();
    void setState(LinkState s);
    void fail(const LinkError& e);

    // --- compensation registers (worker_compensation.cpp) ---
    std::optional<protocol::Compensation> readCompensation(int reg, QString& why);
    bool transactCompensation(const CompensationRequest& req, CompensationReport& rep);

    // --- configuration (worker_configure.cpp) ---
    bool applyConfig(const DeviceConfig& config, DeviceConfig& applied);
    bool writeAndConfirm(const std::string& what, const std::string& line);
    bool switchBaud(std::uint32_t baud);
    // Register 30's SerialChecksum, verified by the checksum width of the unit's next reply.
    bool switchChecksum(protocol::ChecksumMode mode);
    bool writeSerialCount(std::uint8_t count);
    // Reads register 30 into `cpc`; false (error emitted, naming `purpose`) when it cannot.
    bool readCommControl(const char* purpose, protocol::CommProtocolControl& cpc);
    // While the device is away (unplug, port error) the session file is closed cleanly
    // (suspendRecording) and reopened for appending when it is back (resumeRecording): one
    // session, "#END" then "#RESUME" in the file, and GAP markers on either side.
    void suspendRecording();
    void resumeRecording(const nlohmann::json& why);

    // --- data path (worker_ingest.cpp) ---
    void onReadyRead();
    void ingest(const QByteArray& bytes);
    void onFrame(const protocol::Frame& f);
    void recordSpan(std::int64_t now_ns, std::uint64_t from, std::uint64_t to);
    void flushSkipped(std::int64_t now_ns);
    void resetStream();
    void healthTick();
    void stallTick();
    Health health() const;
    void writeMarker(const char* type, const nlohmann::json& json);
    void closeRecording(bool emit_stopped);

    LinkOptions options_;
    SpscRing<LiveSample>* ring_;
    std::atomic<bool>* abort_;
    Mailbox* mailbox_;

    QString port_;
    bool auto_baud_ = true;
    std::optional<std::uint32_t> requested_baud_;
    std::unique_ptr<detail::Transport> transport_;
    bool auto_reconnect_ = true;
    bool lost_ = false;
    QString lost_reason_;
    LinkState state_ = LinkState::Closed;
    DeviceIdentity identity_;
    DeviceConfig config_;  // what the unit is known to be set to
    protocol::ChecksumMode tx_checksum_ = protocol::ChecksumMode::Xor8;

    QTimer health_timer_;
    QTimer stall_timer_;
    QTimer reconnect_timer_;

    // Framing and the pending command.
    protocol::StreamFramer framer_;
    std::int64_t frame_now_ns_ = 0;  // arrival time of the chunk being framed
    std::string pending_cmd_;
    bool pending_done_ = false;
    bool stream_only_ = false;  // the device streams but answers no command
    Outcome pending_outcome_;

    // Health.
    protocol::FramerCounters baseline_;  // framer counters when streaming began
    bool expect_stream_ = true;          // async output is configured on (for stall detection)
    quint64 bytes_total_ = 0;
    quint64 lines_good_ = 0;
    quint64 sequence_gaps_ = 0;
    std::optional<std::uint64_t> last_count_;
    quint64 window_bytes_ = 0, window_lines_ = 0;
    std::int64_t window_start_ns_ = 0;
    double lines_per_s_ = 0.0, bytes_per_s_ = 0.0;
    std::int64_t last_rx_ns_ = 0;
    bool stalled_ = false;
    bool data_seen_ = false;
    protocol::Sample scratch_;

    // Recording.
    std::unique_ptr<session::SessionWriter> writer_;
    QString record_path_;
    QString record_notes_;
    std::string raw_;                // stream bytes from raw_base_ not yet recorded
    std::uint64_t raw_base_ = 0;     // stream offset of raw_[0]
    std::uint64_t recorded_to_ = 0;  // stream offset up to which everything is in the file
    quint64 records_ = 0;
    qint64 recorded_bytes_ = 0;
};

}  // namespace imuwb::link
