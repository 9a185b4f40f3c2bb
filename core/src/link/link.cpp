#include "imuwb/link/link.hpp"

#include <QMetaObject>

#include "worker.hpp"

namespace imuwb::link {

Link::Link(QObject* parent, LinkOptions options)
    : QObject(parent),
      options_(options),
      mailbox_(std::make_unique<Mailbox>()),
      outbox_(std::make_unique<Outbox>()),
      ring_(std::make_unique<SpscRing<LiveSample>>(options.ring_capacity)) {
    registerLinkMetaTypes();
    abort_ = std::make_unique<std::atomic<bool>>(false);
    thread_.setObjectName("imuwb-link");
    worker_ = new Worker(options_, ring_.get(), abort_.get(), mailbox_.get());
    worker_->moveToThread(&thread_);
    // The worker's signals are relayed from its thread (direct connections) through the outbox.
    const auto direct = Qt::DirectConnection;
    connect(
        worker_, &Worker::stateChanged, worker_,
        [this](LinkState st) {
            toLink([st](Link& l) {
                l.state_ = st;
                emit l.stateChanged(st);
            });
        },
        direct);
    connect(
        worker_, &Worker::identified, worker_,
        [this](const DeviceIdentity& d) { toLink([d](Link& l) { emit l.identified(d); }); },
        direct);
    connect(
        worker_, &Worker::configured, worker_,
        [this](const DeviceConfig& c) { toLink([c](Link& l) { emit l.configured(c); }); }, direct);
    connect(
        worker_, &Worker::compensationDone, worker_,
        [this](const CompensationReport& r) {
            toLink([r](Link& l) { emit l.compensationDone(r); });
        },
        direct);
    connect(
        worker_, &Worker::errorOccurred, worker_,
        [this](const LinkError& e) { toLink([e](Link& l) { emit l.errorOccurred(e); }); }, direct);
    connect(
        worker_, &Worker::warning, worker_,
        [this](const QString& w) { toLink([w](Link& l) { emit l.warning(w); }); }, direct);
    connect(
        worker_, &Worker::healthUpdated, worker_,
        [this](const Health& h) { toLink([h](Link& l) { emit l.healthUpdated(h); }); }, direct);
    connect(
        worker_, &Worker::recordingStarted, worker_,
        [this](const QString& p) { toLink([p](Link& l) { emit l.recordingStarted(p); }); }, direct);
    connect(
        worker_, &Worker::recordingStopped, worker_,
        [this](const QString& p, quint64 n) {
            toLink([p, n](Link& l) { emit l.recordingStopped(p, n); });
        },
        direct);
    thread_.start();
}

Link::~Link() {
    shutdown();
}

void Link::post(std::function<void(Worker&)> fn) {
    // The wake-up is posted under the lock: the worker can only reach a shutdown call (and be
    // deleted) after taking the lock, so it is alive while invokeMethod looks at it.
    std::lock_guard lock(mailbox_->mu);
    mailbox_->calls.push_back(std::move(fn));
    QMetaObject::invokeMethod(worker_, "drainMailbox", Qt::QueuedConnection);
}

void Link::toLink(std::function<void(Link&)> fn) {
    // Under the lock, like post(): shutdown() takes this lock after the join.
    std::lock_guard lock(outbox_->mu);
    outbox_->calls.push_back(std::move(fn));
    QMetaObject::invokeMethod(this, "drainOutbox", Qt::QueuedConnection);
}

void Link::drainOutbox() {
    std::vector<std::function<void(Link&)>> calls;
    {
        std::lock_guard lock(outbox_->mu);
        calls.swap(outbox_->calls);
    }
    for (auto& c : calls)
        c(*this);
}

void Link::open(const QString& port, std::optional<std::uint32_t> baud) {
    if (!shut_down_) post([port, baud](Worker& w) { w.open(port, baud); });
}

void Link::close() {
    if (!shut_down_) post([](Worker& w) { w.close(); });
}

void Link::configure(const DeviceConfig& config) {
    if (!shut_down_) post([config](Worker& w) { w.configure(config); });
}

void Link::writeCompensation(const CompensationRequest& request) {
    if (!shut_down_) post([request](Worker& w) { w.writeCompensation(request); });
}

void Link::startRecording(const QString& path, const QString& notes, bool replace) {
    if (!shut_down_)
        post([path, notes, replace](Worker& w) { w.startRecording(path, notes, replace); });
}

void Link::stopRecording() {
    if (!shut_down_) post([](Worker& w) { w.stopRecording(); });
}

void Link::setAutoReconnect(bool on) {
    if (!shut_down_) post([on](Worker& w) { w.setAutoReconnect(on); });
}

void Link::shutdown(std::chrono::milliseconds timeout) {
    if (shut_down_) return;
    shut_down_ = true;
    // Commands and detection in progress give up within one wait slice (20 ms).
    abort_->store(true);
    post([](Worker& w) {
        w.shutdown();
        w.deleteLater();
        QThread::currentThread()->quit();
    });
    if (!thread_.wait(QDeadlineTimer(timeout.count()))) {
        // Every wait in the worker is bounded and checks the abort flag, so this only happens
        // when the system is very slow; wait on rather than terminate the thread.
        qWarning("imuwb::link::Link: the link thread did not stop within %lld ms; waiting",
                 static_cast<long long>(timeout.count()));
        thread_.wait();
    }
    worker_ = nullptr;
    // The worker's last touches of the mailbox and outbox were under their mutexes; taking them
    // once here makes the thread join visible to ThreadSanitizer (QThread::wait is not).
    { std::lock_guard lock(mailbox_->mu); }
    { std::lock_guard lock(outbox_->mu); }
}

}  // namespace imuwb::link
