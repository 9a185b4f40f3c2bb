#pragma once
// The loaded session and its analysis, both computed off the GUI thread (QtConcurrent +
// QFutureWatcher). Progress is polled from an atomic by a timer; cancellation goes through the
// core's ProgressFn (returning false). A new analysis request cancels the running one and runs
// after it (the latest request wins). A file decoded for the first time has its column cache
// (io::CacheWrite) written after it is shown, beside its analysis; a new file or the window's
// close stops that write, leaving nothing behind. Nothing here blocks the GUI thread except
// cancelAndWait(), used when the window closes.
#include <atomic>
#include <memory>
#include <optional>

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QTimer>

#include "imuwb/io/open.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "imuwb/session/session.hpp"

namespace imuwb::ui {

class SessionDocument : public QObject {
    Q_OBJECT
  public:
    explicit SessionDocument(QObject* parent = nullptr);
    ~SessionDocument() override;

    // Starts loading; a load or analysis in progress is cancelled first. `quantity`: every
    // channel of an unknown quantity measures it, read in `unit` (empty: SI), as the CLI's
    // --quantity/--unit (a bare column of numbers).
    void open(const QString& path, io::OpenOptions options = {},
              std::optional<session::Quantity> quantity = std::nullopt, std::string unit = {});
    // Starts (or queues) an analysis of the loaded session.
    void analyze(const pipeline::AnalyzeOptions& options);
    // Cancels whatever runs (asynchronously: the finished signal follows).
    void cancel();
    // Cancels and waits for the worker to return (window close).
    void cancelAndWait();

    // True from the start of the work until its finished signal has been handled.
    bool loading() const { return load_active_; }
    bool analyzing() const { return analysis_active_; }
    bool busy() const { return loading() || analyzing(); }
    double progress() const { return progress_.load(); }

    std::shared_ptr<const session::Session> session() const { return session_; }
    std::shared_ptr<const pipeline::AnalysisReport> report() const { return report_; }
    const pipeline::AnalyzeOptions& lastOptions() const { return last_options_; }
    QString path() const { return path_; }
    // What the column cache did for this session (LoadReport::column_cache), kept up to date
    // while the cache is written in the background after the load.
    QString columnCacheNote() const { return cache_note_; }
    bool writingCache() const { return cache_watcher_.isRunning(); }

  signals:
    void loadStarted(const QString& path);
    void loaded();                            // session() is the new session
    void loadFailed(const QString& message);  // message names the file
    void analysisStarted();
    void analysisFinished();  // report() is the new report
    void analysisFailed(const QString& message);
    void progressChanged(double fraction);  // while loading or analysing
    void busyChanged(bool busy);
    void columnCacheWritten(const QString& note);  // the background cache write is done

  private:
    void onLoadFinished();
    void onAnalysisFinished();
    void startAnalysis();
    ProgressFn progressFn();

    struct Loaded {
        session::LoadResult result;
        std::optional<io::CacheWrite> cache;  // to be written beside the analysis
    };
    void startCacheWrite(io::CacheWrite job);
    void stopCacheWrite();

    QFutureWatcher<Loaded> load_watcher_;
    QFutureWatcher<QString> cache_watcher_;
    std::shared_ptr<std::atomic<bool>> cache_cancel_ = std::make_shared<std::atomic<bool>>(false);
    QString cache_note_;
    QFutureWatcher<pipeline::AnalysisReport> analysis_watcher_;
    QTimer poll_;
    std::shared_ptr<std::atomic<bool>> cancel_ = std::make_shared<std::atomic<bool>>(false);
    std::atomic<double> progress_{0.0};
    std::shared_ptr<const session::Session> session_;
    std::shared_ptr<const pipeline::AnalysisReport> report_;
    std::optional<pipeline::AnalyzeOptions> pending_;
    pipeline::AnalyzeOptions last_options_;
    QString path_, loading_path_;
    bool load_active_ = false, analysis_active_ = false;
};

}  // namespace imuwb::ui
