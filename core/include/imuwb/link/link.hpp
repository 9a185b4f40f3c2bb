#pragma once
// Link: the serial link to a VN-100, the facade used from the GUI thread or the CLI.
//
// A Link owns a QThread and a worker object living in it. The serial port (QSerialPort, or the
// in-process simulated VN-100 for the port name "sim:vn100") is created in that thread; every
// public method only queues a call to the worker and returns at once. Results come back as
// signals (queued to the thread the Link lives in).
//
// In the link thread: received bytes go through protocol::StreamFramer; good ASCII lines and
// binary packets are decoded to samples and pushed into samples() (an SpscRing that counts
// overflows: the consumer drains it on its own timer); when recording, every received byte is
// appended to the session file right there (session::SessionWriter), so a busy consumer can never
// cost a recorded line.
//
// open(port, baud): opens at `baud`, or with nullopt auto-detects: at each of the nine rates
// (115200 first, then 921600, then the rest) it listens for a valid line, then probes with a
// model read ($VNRRG,01). Then it identifies the unit (registers 1-4) -> identified(), reads
// registers 6 and 7 -> configured(), and streams (state Streaming).
//
// configure(cfg): the safe order: $VNASY,0, each write with its echo awaited (timeout + retries),
// for a baud change: write reg 5, wait for the echo, wait 50 ms, switch the host rate, verify with
// $VNRRG,01 (a faster baud before the other writes, a slower one after them, so that the rate
// always fits); then $VNWNV if save_to_flash; then $VNASY,1. A rate that does not fit the baud is a
// warning() before anything is written. $VNERR and timeouts become errorOccurred() with
// LinkError::Kind::DeviceError / Timeout; the link keeps streaming.
//
// Faults: nothing received for `stall_timeout_ms` while data was flowing -> errorOccurred(Stalled)
// (once; cleared when data returns). A port error or the device node vanishing ->
// errorOccurred(Disconnected); the session file is flushed (everything received is on disk) and
// a marker `~GAP {"reason":<why>,"reconnect":<bool>}` written; with auto-reconnect (on by default)
// the link reopens the same port every `reconnect_interval_ms` and, once the unit answers a
// model read, resumes the recording in the same file after `~GAP {"reason":"reconnected",
// "resumed":true,"baud":B}`. Without auto-reconnect the file is closed cleanly (#END) and
// recordingStopped() emitted. A stall writes `~GAP {"reason":"stalled","silent_s":S}`.
//
// Destruction / shutdown(): stops the worker (closing the file cleanly) and waits for the thread
// with a bounded wait (never terminate()).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include <QObject>
#include <QString>
#include <QThread>

#include "imuwb/link/ring.hpp"
#include "imuwb/link/types.hpp"

namespace imuwb::link {

struct LinkOptions {
    int command_timeout_ms = 500;     // per attempt
    int command_retries = 3;          // attempts per command
    int listen_ms = 150;              // auto-baud: listen this long at each rate before probing
    int probe_attempts = 3;           // auto-baud: $VNRRG,01 probes per rate
    int probe_wait_ms = 80;           // auto-baud: wait after each probe
    int stall_timeout_ms = 1500;      // silence that counts as a stall (0: never)
    int reconnect_interval_ms = 300;  // between reopen attempts
    int health_interval_ms = 500;     // healthUpdated period
    std::size_t ring_capacity = 16384;
    int sim_tick_ms = 5;  // "sim:vn100": how often the simulated device is advanced
};

class Worker;
struct Mailbox;  // calls queued from the Link to its worker (a std::mutex-guarded list)
struct Outbox;   // the worker's signals on their way back to the Link's thread (likewise)

class Link : public QObject {
    Q_OBJECT
  public:
    explicit Link(QObject* parent = nullptr, LinkOptions options = {});
    ~Link() override;
    Link(const Link&) = delete;
    Link& operator=(const Link&) = delete;

    // Every call below is queued to the link thread and returns immediately.
    void open(const QString& port, std::optional<std::uint32_t> baud = std::nullopt);
    void close();
    void configure(const imuwb::link::DeviceConfig& config);
    // Reads (and, with a value, writes) a compensation register the safe way (types.hpp,
    // CompensationRequest) -> compensationDone(). Needs a streaming link to a unit that answers.
    void writeCompensation(const imuwb::link::CompensationRequest& request);
    // Starts writing a session file (the device identity and configuration go into its header).
    // An existing file is never replaced unless `replace` (errorOccurred(Recording) instead).
    void startRecording(const QString& path, const QString& notes = {}, bool replace = false);
    void stopRecording();
    void setAutoReconnect(bool on);

    // Stops the worker (closes the port and the session file cleanly) and joins the thread,
    // waiting at most `timeout`. Called by the destructor. Safe to call twice.
    void shutdown(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

    // Decoded samples, for one consumer thread (drain it on a timer).
    SpscRing<LiveSample>& samples() noexcept { return *ring_; }

    // The last state reported (updated in this object's thread as stateChanged arrives).
    LinkState state() const noexcept { return state_; }
    const LinkOptions& options() const noexcept { return options_; }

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

  public:
    // Emits the worker's signals queued so far, in order, in this object's thread (invoked
    // queued, by name; not for direct use).
    Q_INVOKABLE void drainOutbox();

  private:
    // Queues `fn` for the worker and wakes it (QMetaObject::invokeMethod by name, queued).
    // Both directions go through a std::mutex rather than Qt's queued-call arguments, so that
    // ThreadSanitizer sees every hand-off (Qt itself is not built with TSan).
    void post(std::function<void(Worker&)> fn);
    // From the worker thread: queues `fn` for this object's thread and wakes it.
    void toLink(std::function<void(Link&)> fn);

    LinkOptions options_;
    std::unique_ptr<Mailbox> mailbox_;
    std::unique_ptr<Outbox> outbox_;
    std::unique_ptr<SpscRing<LiveSample>> ring_;
    std::unique_ptr<std::atomic<bool>> abort_;  // tells the worker to give up waits (shutdown)
    QThread thread_;
    Worker* worker_ = nullptr;  // lives in thread_, deleted there
    LinkState state_ = LinkState::Closed;
    bool shut_down_ = false;
};

}  // namespace imuwb::link
