#include "session_document.hpp"

#include "imuwb/pipeline/quantity.hpp"

#include <QtConcurrent>

namespace imuwb::ui {

SessionDocument::SessionDocument(QObject* parent) : QObject(parent) {
    connect(&load_watcher_, &QFutureWatcherBase::finished, this, &SessionDocument::onLoadFinished);
    connect(&analysis_watcher_, &QFutureWatcherBase::finished, this,
            &SessionDocument::onAnalysisFinished);
    connect(&cache_watcher_, &QFutureWatcherBase::finished, this, [this] {
        if (cache_watcher_.future().resultCount() == 0) return;
        cache_note_ = cache_watcher_.future().takeResult();
        emit columnCacheWritten(cache_note_);
    });
    poll_.setInterval(100);
    connect(&poll_, &QTimer::timeout, this, [this] { emit progressChanged(progress_.load()); });
}

SessionDocument::~SessionDocument() {
    cancelAndWait();
}

ProgressFn SessionDocument::progressFn() {
    auto flag = cancel_;
    return [this, flag](double f) {
        progress_.store(f);
        return !flag->load();
    };
}

void SessionDocument::open(const QString& path, io::OpenOptions options,
                           std::optional<session::Quantity> quantity, std::string unit) {
    pending_.reset();
    cancelAndWait();
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    progress_.store(0.0);
    loading_path_ = path;
    options.progress = progressFn();
    const std::string p = path.toStdString();
    load_active_ = true;
    analysis_active_ = false;
    load_watcher_.setFuture(QtConcurrent::run([p, options, quantity, unit] {
        Loaded out;
        // The cache is written after the session is shown, beside its analysis, unless the
        // session is changed here first (the cache holds the session as decoded).
        io::OpenOptions o = options;
        if (!quantity) o.deferred_cache_write = &out.cache;
        out.result = io::open_session(p, o);
        if (out.result.ok() && quantity) {
            try {
                pipeline::assign_quantity(out.result.session, {}, *quantity, unit);
            } catch (const std::invalid_argument& e) {
                out.result = session::load_error(p + ": " + e.what());
            }
        }
        return out;
    }));
    poll_.start();
    emit loadStarted(path);
    emit busyChanged(true);
}

void SessionDocument::analyze(const pipeline::AnalyzeOptions& options) {
    if (!session_) return;
    pending_ = options;
    if (loading()) return;  // runs when the session has loaded
    if (analyzing()) {
        cancel_->store(true);  // onAnalysisFinished starts the pending one
        return;
    }
    startAnalysis();
}

void SessionDocument::startAnalysis() {
    if (!pending_ || !session_) return;
    last_options_ = *pending_;
    pending_.reset();
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    progress_.store(0.0);
    auto s = session_;
    auto opt = last_options_;
    auto progress = progressFn();
    analysis_active_ = true;
    analysis_watcher_.setFuture(
        QtConcurrent::run([s, opt, progress] { return pipeline::analyze(*s, opt, progress); }));
    poll_.start();
    emit analysisStarted();
    emit busyChanged(true);
}

void SessionDocument::cancel() {
    pending_.reset();
    cancel_->store(true);
}

void SessionDocument::startCacheWrite(io::CacheWrite job) {
    stopCacheWrite();
    cache_cancel_ = std::make_shared<std::atomic<bool>>(false);
    auto s = session_;
    auto flag = cache_cancel_;
    cache_watcher_.setFuture(QtConcurrent::run([s, job = std::move(job), flag] {
        return QString::fromStdString(job.run(*s, flag.get()));
    }));
}

void SessionDocument::stopCacheWrite() {
    cache_cancel_->store(true);  // the writer stops at its next column, leaving nothing behind
    if (cache_watcher_.isRunning()) cache_watcher_.waitForFinished();
}

void SessionDocument::cancelAndWait() {
    stopCacheWrite();
    pending_.reset();
    cancel_->store(true);
    // (A watcher whose result was taken holds an invalid future: only wait for running work.)
    if (load_watcher_.isRunning()) load_watcher_.waitForFinished();
    if (analysis_watcher_.isRunning()) analysis_watcher_.waitForFinished();
}

void SessionDocument::onLoadFinished() {
    poll_.stop();
    load_active_ = false;
    if (load_watcher_.future().resultCount() == 0) return;
    Loaded loaded_result = load_watcher_.future().takeResult();
    session::LoadResult& r = loaded_result.result;
    const bool cancelled = cancel_->load();
    emit busyChanged(busy());
    if (!r.ok()) {
        emit loadFailed(cancelled ? tr("Loading %1 was cancelled.").arg(loading_path_)
                                  : QString::fromStdString(r.message));
        return;
    }
    session_ = std::make_shared<const session::Session>(std::move(r.session));
    report_.reset();
    path_ = loading_path_;
    cache_note_ = QString::fromStdString(session_->report.column_cache);
    emit loaded();
    startAnalysis();
    if (loaded_result.cache) startCacheWrite(std::move(*loaded_result.cache));
}

void SessionDocument::onAnalysisFinished() {
    poll_.stop();
    analysis_active_ = false;
    if (analysis_watcher_.future().resultCount() == 0) return;
    if (loading()) return;  // cancelled by open(): the new session's analysis follows the load
    pipeline::AnalysisReport r = analysis_watcher_.future().takeResult();
    if (pending_) {  // superseded: run the latest request
        startAnalysis();
        return;
    }
    emit busyChanged(busy());
    if (cancel_->load()) {  // the user cancelled: a result that raced past it is discarded too
        emit analysisFailed(tr("Analysis cancelled."));
    } else if (r.status == Status::Ok) {
        report_ = std::make_shared<const pipeline::AnalysisReport>(std::move(r));
        emit analysisFinished();
    } else if (r.status == Status::Cancelled) {
        emit analysisFailed(tr("Analysis cancelled."));
    } else {
        emit analysisFailed(QString::fromStdString(r.message));
    }
}

}  // namespace imuwb::ui
