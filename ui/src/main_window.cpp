#include "main_window.hpp"

#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFileInfo>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QSettings>
#include <QStatusBar>

#include "allan_view.hpp"
#include "calibration_page.hpp"
#include "imuwb/session/warnings.hpp"
#include "imuwb/sim/sample_session.hpp"
#include "live_page.hpp"
#include "overview_view.hpp"
#include "parameter_view.hpp"
#include "theme.hpp"
#include "view_settings.hpp"

namespace imuwb::ui {

MainWindow::MainWindow(QWidget* parent, WindowOptions options)
    : QMainWindow(parent), options_(options) {
    setObjectName(QStringLiteral("mainWindow"));
    setWindowTitle(tr("IMU Workbench"));
    setAcceptDrops(true);
    resize(1400, 900);
    doc_ = new SessionDocument(this);
    tabs_ = new QTabWidget;
    tabs_->setObjectName(QStringLiteral("pages"));
    live_ = new LivePage(options_.live);
    live_->setObjectName(QStringLiteral("livePage"));
    overview_ = new OverviewView;
    overview_->setObjectName(QStringLiteral("overviewPage"));
    allan_ = new AllanView;
    allan_->setObjectName(QStringLiteral("allanPage"));
    params_ = new ParameterView;
    params_->setObjectName(QStringLiteral("parametersPage"));
    tabs_->addTab(live_, tr("&Live"));
    tabs_->addTab(overview_, tr("&Overview"));
    tabs_->addTab(allan_, tr("&Allan"));
    tabs_->addTab(params_, tr("&Parameters"));
    calib_ = new CalibrationPage(doc_, [this] { return live_->linkObject(); });
    tabs_->addTab(calib_, tr("&Calibration"));
    setCentralWidget(tabs_);

    info_ = new QPlainTextEdit;
    info_->setObjectName(QStringLiteral("sessionInfo"));
    info_->setReadOnly(true);
    info_->setMaximumHeight(110);
    info_->setPlaceholderText(
        tr("Open a session (File > Open, drag and drop, or the command "
           "line) to see what the loader found."));
    auto* dock = new QDockWidget(tr("Session"), this);
    dock->setObjectName(QStringLiteral("sessionDock"));
    dock->setWidget(info_);
    addDockWidget(Qt::BottomDockWidgetArea, dock);

    buildMenus();
    buildStatusBar();

    debounce_.setSingleShot(true);
    debounce_.setInterval(300);
    connect(&debounce_, &QTimer::timeout, this, &MainWindow::runAnalysisNow);
    connect(doc_, &SessionDocument::loadStarted, this,
            [this](const QString& p) { status_->setText(tr("Loading %1 ...").arg(p)); });
    connect(doc_, &SessionDocument::loaded, this, &MainWindow::onLoaded);
    connect(doc_, &SessionDocument::columnCacheWritten, this, &MainWindow::showSessionInfo);
    connect(doc_, &SessionDocument::loadFailed, this, [this](const QString& m) {
        status_->setText(m);
        info_->setPlainText(m);
    });
    connect(doc_, &SessionDocument::analysisStarted, this, [this] {
        status_->setText(tr("Analysing %1 ...").arg(QFileInfo(doc_->path()).fileName()));
        allan_->setMessage(tr("Computing statistics, Allan deviation and noise parameters ..."));
    });
    connect(doc_, &SessionDocument::analysisFinished, this, &MainWindow::onAnalysisFinished);
    connect(doc_, &SessionDocument::analysisFailed, this, [this](const QString& m) {
        status_->setText(m);
        allan_->setMessage(m);
        allan_->setOutcome(m.contains(QLatin1String("cancel")) ? tr("cancelled") : tr("failed"),
                           false);
    });
    connect(doc_, &SessionDocument::analysisFinished, this,
            [this] { allan_->setOutcome(tr("done"), true); });
    connect(doc_, &SessionDocument::progressChanged, this, [this](double f) {
        progress_->setValue(static_cast<int>(f * 1000));
        allan_->setProgress(f);
    });
    connect(doc_, &SessionDocument::busyChanged, this, &MainWindow::setBusyUi);
    connect(overview_, &OverviewView::selectionChanged, this, &MainWindow::scheduleAnalysis);
    connect(allan_, &AllanView::settingsChanged, this, &MainWindow::scheduleAnalysis);
    connect(allan_, &AllanView::runRequested, this, &MainWindow::runAnalysisNow);
    connect(allan_, &AllanView::cancelRequested, doc_, &SessionDocument::cancel);
    connect(params_, &ParameterView::datasheetChanged, this, &MainWindow::scheduleAnalysis);
    connect(live_, &LivePage::statusChanged, this,
            [this](const QString& s) { live_status_->setText(s); });
    connect(live_, &LivePage::recordingFinished, this, [this](const QString& path) {
        addRecent(path);
        status_->setText(tr("Recorded %1").arg(path));
        open_recording_->setProperty("path", path);
        open_recording_->show();  // Stop offers to open the recording, without a modal question
    });

    if (options_.restore_settings) restoreSettings();
    if (options_.connect_sim) live_->connectSimulated();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildStatusBar() {
    status_ = new QLabel(tr("Ready"));
    status_->setObjectName(QStringLiteral("statusText"));
    live_status_ = new QLabel;
    live_status_->setObjectName(QStringLiteral("liveStatus"));
    progress_ = new QProgressBar;
    progress_->setObjectName(QStringLiteral("progress"));
    progress_->setRange(0, 1000);
    progress_->setMaximumWidth(200);
    progress_->hide();
    cancel_ = new QPushButton(tr("Cancel"));
    cancel_->setObjectName(QStringLiteral("cancelWork"));
    cancel_->hide();
    connect(cancel_, &QPushButton::clicked, doc_, &SessionDocument::cancel);
    open_recording_ = new QPushButton(tr("Open the recording"));
    open_recording_->setObjectName(QStringLiteral("openRecording"));
    open_recording_->hide();
    connect(open_recording_, &QPushButton::clicked, this, [this] {
        open_recording_->hide();
        openFile(open_recording_->property("path").toString());
    });
    statusBar()->addWidget(status_, 1);
    statusBar()->addWidget(open_recording_);
    statusBar()->addPermanentWidget(live_status_);
    statusBar()->addPermanentWidget(progress_);
    statusBar()->addPermanentWidget(cancel_);
}

QString MainWindow::statusText() const {
    return status_->text();
}

void MainWindow::setBusyUi(bool busy) {
    progress_->setVisible(busy);
    cancel_->setVisible(busy);
    allan_->setBusy(busy);
    if (!busy) progress_->setValue(0);
}

void MainWindow::openFile(const QString& path) {
    if (!QFileInfo::exists(path)) {
        status_->setText(tr("%1: no such file").arg(path));
        info_->setPlainText(status_->text());
        return;
    }
    doc_->open(path);
}

void MainWindow::openRequest(const LoadRequest& r) {
    if (!QFileInfo::exists(r.path)) {
        status_->setText(tr("%1: no such file").arg(r.path));
        info_->setPlainText(status_->text());
        return;
    }
    doc_->open(r.path, r.options, r.quantity, r.unit);
}

bool MainWindow::openSampleSession() {
    const auto p = sim::sample_session_path();
    if (p.empty()) {
        status_->setText(tr("The bundled sample session (%1) is not installed.")
                             .arg(QString::fromLatin1(sim::kSampleSessionName)));
        return false;
    }
    openFile(QString::fromStdString(p.string()));
    return true;
}

void MainWindow::onLoaded() {
    const auto s = doc_->session();
    // One line on stderr per opened file (the package check reads it; a user's terminal shows it).
    qInfo("imu-workbench: opened %s", qUtf8Printable(doc_->path()));
    addRecent(doc_->path());
    setWindowTitle(tr("%1 - IMU Workbench").arg(QFileInfo(doc_->path()).fileName()));
    overview_->setSession(s);
    allan_->setReport(nullptr);
    params_->setReport(nullptr);
    showSessionInfo();
    if (tabs_->currentWidget() == live_) tabs_->setCurrentWidget(overview_);
    runAnalysisNow();
}

void MainWindow::showSessionInfo() {
    const auto s = doc_->session();
    if (!s) return;
    const auto& r = s->report;
    QStringList lines;
    lines << tr("%1: %2 samples, %3 s at %4 Hz")
                 .arg(doc_->path())
                 .arg(s->size())
                 .arg(s->duration_s(), 0, 'f', 3)
                 .arg(s->rate_hz, 0, 'g', 6);
    lines << tr("loader %1, clock %2; %3 of %4 lines/messages decoded, %5 bad; %6 gaps, %7 "
                "duplicates, %8 non-monotonic%9")
                 .arg(QString::fromStdString(r.loader), QString::fromStdString(r.clock))
                 .arg(r.lines_good)
                 .arg(r.lines_total)
                 .arg(r.lines_bad)
                 .arg(r.gaps)
                 .arg(r.duplicates)
                 .arg(r.non_monotonic)
                 .arg(r.closed_cleanly ? QString() : tr("; the recording was not closed cleanly"));
    if (!s->device.model.empty())
        lines << tr("device %1, serial %2, firmware %3")
                     .arg(QString::fromStdString(s->device.model),
                          QString::fromStdString(s->device.serial),
                          QString::fromStdString(s->device.firmware));
    QStringList chans;
    for (const auto& c : s->channels)
        chans << QString::fromStdString(c.name);
    lines << tr("channels: %1").arg(chans.join(QStringLiteral(", ")));
    if (!doc_->columnCacheNote().isEmpty())
        lines << tr("column cache: %1").arg(doc_->columnCacheNote());
    bool names_an_option = false;
    for (const auto& w : session::collapse_warnings(r.warnings)) {
        lines << tr("warning: %1").arg(QString::fromStdString(w));
        // The settings the loaders' warnings name (--rate, --mat-columns, --time-column, ...).
        for (const char* o : {"--rate", "give the rate", "--mat-columns", "--time-column",
                              "--time-unit", "--quantity", "--topic", "--variable"})
            names_an_option = names_an_option || w.find(o) != std::string::npos;
    }
    if (names_an_option) lines << tr("These settings are in File > Open with Options.");
    info_->setPlainText(lines.join(QLatin1Char('\n')));
    status_->setText(lines.front());
}

void MainWindow::scheduleAnalysis() {
    if (doc_->session()) debounce_.start();
}

void MainWindow::runAnalysisNow() {
    debounce_.stop();
    if (!doc_->session()) return;
    pipeline::AnalyzeOptions opt;
    opt.t_begin = overview_->selectionBegin();
    opt.t_end = overview_->selectionEnd();
    allan_->applyTo(opt.allan_options);
    opt.datasheet = params_->datasheet();
    doc_->analyze(opt);
}

void MainWindow::onAnalysisFinished() {
    const auto r = doc_->report();
    overview_->setReport(r);
    allan_->setReport(r);
    params_->setReport(r);
    QString msg = tr("Analysed %1 samples (%2 to %3 s) at %4 Hz")
                      .arg(r->samples)
                      .arg(r->t_begin, 0, 'f', 3)
                      .arg(r->t_end, 0, 'f', 3)
                      .arg(r->rate_hz, 0, 'g', 6);
    if (!r->datasheet_model.empty())
        msg += tr("; compared with %1").arg(QString::fromStdString(r->datasheet_model));
    for (const auto& n : r->notes)
        msg += QStringLiteral("; ") + QString::fromStdString(n);
    // Why there are no noise terms (an estimator that cannot give them, MDEV say), once.
    QStringList why;
    for (const auto& c : r->channels)
        if (c.noise && c.noise->status != Status::Ok) {
            const QString m = QString::fromStdString(c.noise->message);
            if (!why.contains(m)) why << m;
        }
    if (!why.isEmpty()) msg += tr("; no noise terms: %1").arg(why.join(QStringLiteral("; ")));
    allan_->setMessage(msg);
    status_->setText(msg);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    const bool working = doc_->busy() || live_->isRecording();
    if (working && options_.confirm_close) {
        const auto answer = QMessageBox::question(
            this, tr("Close IMU Workbench"),
            tr("%1 Close anyway? The computation is cancelled and the recording is stopped and "
               "its file closed (nothing recorded is lost).")
                .arg(live_->isRecording() ? tr("A recording is running.")
                                          : tr("A computation is running.")));
        if (answer != QMessageBox::Yes) {
            event->ignore();
            return;
        }
    }
    saveSettings();
    doc_->cancelAndWait();
    live_->shutdown();
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
    const auto urls = event->mimeData()->urls();
    if (!urls.isEmpty() && urls.front().isLocalFile()) {
        openFile(urls.front().toLocalFile());
        event->acceptProposedAction();
    }
}

void MainWindow::saveSettings() const {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("window/page"), tabs_->currentIndex());
    s.setValue(QStringLiteral("view/dark"), dark_);
    s.setValue(QStringLiteral("analysis/datasheet"), QString::fromStdString(params_->datasheet()));
    save_view_settings(this, s);
}

void MainWindow::restoreSettings() {
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    tabs_->setCurrentIndex(s.value(QStringLiteral("window/page"), 0).toInt());
    setDark(s.value(QStringLiteral("view/dark"), false).toBool());
    const QString ds = s.value(QStringLiteral("analysis/datasheet")).toString();
    if (!ds.isEmpty()) params_->setDatasheet(ds);
    restore_view_settings(this, s);
    updateRecentMenu();
}

void MainWindow::setDark(bool dark) {
    dark_ = dark;
    apply_theme(dark);
}

}  // namespace imuwb::ui
