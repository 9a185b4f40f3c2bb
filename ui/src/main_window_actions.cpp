// The main window's menus and actions: open, recent files, exports, clipboard, theme, About.
#include <algorithm>
#include <fstream>

#include <Eigen/Core>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QtConcurrent/QtConcurrentRun>

#include "allan_view.hpp"
#include "calibration_page.hpp"
#include "imuwb/calib/calib.hpp"
#include "imuwb/io/export.hpp"
#include "imuwb/render/report.hpp"
#include "live_page.hpp"
#include "main_window.hpp"
#include "overview_view.hpp"
#include "parameter_view.hpp"
#include "table_export.hpp"

namespace imuwb::ui {

namespace {
constexpr int kMaxRecent = 10;
const char* const kOpenFilter =
    "Sessions and recordings (*.imuwb *.txt *.log *.bin *.csv *.bag *.db3 *.mcap *.mat);;"
    "All files (*)";
}  // namespace

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open..."), this, &MainWindow::openDialog);
    open->setShortcut(QKeySequence::Open);
    open->setObjectName(QStringLiteral("actionOpen"));
    QAction* with =
        file->addAction(tr("Open with &Options..."), this, &MainWindow::openWithOptionsDialog);
    with->setObjectName(QStringLiteral("actionOpenWithOptions"));
    recent_ = file->addMenu(tr("Open &Recent"));
    recent_->setObjectName(QStringLiteral("menuRecent"));
    file->addAction(tr("Open the &Sample Session"), this, [this] { openSampleSession(); });
    file->addSeparator();
    QAction* ep = file->addAction(tr("Export &Plot..."), this, &MainWindow::exportPlotDialog);
    ep->setShortcut(QKeySequence(tr("Ctrl+E")));
    QAction* et =
        file->addAction(tr("Export Parameter &Table..."), this, &MainWindow::exportTableDialog);
    et->setShortcut(QKeySequence(tr("Ctrl+Shift+E")));
    file->addAction(tr("Export &Kalibr imu.yaml..."), this, &MainWindow::exportKalibrDialog);
    file->addAction(tr("Write the &Report (PDF, HTML)..."), this, &MainWindow::exportReportDialog)
        ->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R));
    file->addAction(tr("Export &Session As..."), this, &MainWindow::exportSessionDialog);
    QAction* copy = file->addAction(tr("&Copy to Clipboard"), this, &MainWindow::copyToClipboard);
    copy->setShortcut(QKeySequence::Copy);
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence(tr("Ctrl+Q")));

    QMenu* analysis = menuBar()->addMenu(tr("&Analysis"));
    QAction* run = analysis->addAction(tr("&Run"), this, &MainWindow::runAnalysisNow);
    run->setShortcut(QKeySequence(Qt::Key_F5));
    QAction* cancel = analysis->addAction(tr("&Cancel"), doc_, &SessionDocument::cancel);
    cancel->setShortcut(QKeySequence(Qt::Key_Escape));
    analysis->addAction(tr("Analyse the &Visible Range"), this,
                        [this] { overview_->selectVisibleRange(); });
    analysis->addAction(tr("Analyse the &Whole Record"), this, [this] { overview_->selectAll(); });

    QMenu* view = menuBar()->addMenu(tr("&View"));
    for (int i = 0; i < 4; ++i) {
        QAction* page = view->addAction(tabs_->tabText(i).remove(QLatin1Char('&')), this,
                                        [this, i] { tabs_->setCurrentIndex(i); });
        page->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + i)));
    }
    view->addSeparator();
    QAction* dark = view->addAction(tr("&Dark Theme"));
    dark->setObjectName(QStringLiteral("actionDarkTheme"));
    dark->setCheckable(true);
    dark->setShortcut(QKeySequence(tr("Ctrl+Shift+D")));
    connect(dark, &QAction::toggled, this, &MainWindow::setDark);
    connect(view, &QMenu::aboutToShow, dark, [this, dark] {
        QSignalBlocker b(dark);
        dark->setChecked(dark_);
    });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About IMU Workbench"), this, &MainWindow::showAbout);
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

void MainWindow::openWithOptionsDialog() {
    OpenOptionsDialog d(doc_->path(), this);
    if (d.exec() != QDialog::Accepted) return;
    if (const auto r = d.request()) openRequest(*r);
}

void MainWindow::openDialog() {
    const QString dir = QSettings().value(QStringLiteral("files/lastDir")).toString();
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open a session"), dir, tr(kOpenFilter));
    if (path.isEmpty()) return;
    QSettings().setValue(QStringLiteral("files/lastDir"), QFileInfo(path).absolutePath());
    openFile(path);
}

void MainWindow::addRecent(const QString& path) {
    QSettings s;
    QStringList list = s.value(QStringLiteral("files/recent")).toStringList();
    const QString abs = QFileInfo(path).absoluteFilePath();
    list.removeAll(abs);
    list.prepend(abs);
    while (list.size() > kMaxRecent)
        list.removeLast();
    s.setValue(QStringLiteral("files/recent"), list);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    recent_->clear();
    const QStringList list = QSettings().value(QStringLiteral("files/recent")).toStringList();
    for (const QString& p : list)
        recent_->addAction(QFileInfo(p).fileName(), this, [this, p] { openFile(p); })
            ->setToolTip(p);
    recent_->setEnabled(!list.isEmpty());
}

std::vector<PlotView*> MainWindow::currentPlots() const {
    QWidget* page = tabs_->currentWidget();
    if (page == overview_) return overview_->plots();
    if (page == allan_) return {allan_->plot()};
    if (page == live_) return live_->plots();
    if (page == calib_) return calib_->plots();
    return {};
}

QString MainWindow::exportPlot(PlotView* plot, const QString& path, QSize png_size) {
    if (!plot) return tr("no plot to export");
    const QString err = save_plot(*plot, path, png_size);
    status_->setText(err.isEmpty() ? tr("Saved %1").arg(path) : err);
    return err;
}

QString MainWindow::exportTable(const QString& path) {
    if (!params_->hasData()) return tr("%1: no analysis to export yet").arg(path);
    TableFormat f;
    if (!table_format_from_extension(path.toStdString(), f))
        return tr("%1: unknown table format (expected .csv, .json, .md or .tex)").arg(path);
    const QString err = QString::fromStdString(write_table(params_->data(), path.toStdString(), f));
    status_->setText(err.isEmpty() ? tr("Saved %1").arg(path) : err);
    return err;
}

QString MainWindow::exportKalibr(const QString& path, double inflation) {
    const auto r = doc_->report();
    if (!r) return tr("%1: no analysis to export yet").arg(path);
    calib::ModelOptions mo;
    mo.inflation = inflation;
    const auto s = doc_->session();
    std::string topic;
    if (s && s->metadata.contains("topic") && s->metadata["topic"].is_string())
        topic = s->metadata["topic"].get<std::string>();
    const auto m = calib::noise_model(*r, mo, topic);
    if (m.status != Status::Ok) return tr("%1: %2").arg(path, QString::fromStdString(m.message));
    std::ofstream out(path.toStdString(), std::ios::binary | std::ios::trunc);
    out << calib::kalibr_yaml(m.model);
    out.close();
    if (!out) return tr("%1: could not be written").arg(path);
    status_->setText(tr("Saved %1 (inflation x%2)").arg(path).arg(inflation));
    return {};
}

namespace {
QString write_report_file(const session::Session& s, const pipeline::AnalysisReport& r,
                          const QString& path) {
    const auto res = render::write_report(s, r, path.toStdString());
    return res.status == Status::Ok ? QString() : QString::fromStdString(res.message);
}
}  // namespace

QString MainWindow::exportReport(const QString& path) {
    const auto s = doc_->session();
    const auto r = doc_->report();
    if (!s || !r) return tr("%1: no analysis to report yet").arg(path);
    return write_report_file(*s, *r, path);
}

void MainWindow::exportReportDialog() {
    const auto s = doc_->session();
    const auto r = doc_->report();
    if (!s || !r) {
        status_->setText(tr("Open a session and let the analysis finish first"));
        return;
    }
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Write the report"), QStringLiteral("report.pdf"),
                                     tr("PDF (*.pdf);;HTML (*.html)"));
    if (path.isEmpty()) return;
    status_->setText(tr("Writing %1...").arg(path));
    // Off the GUI thread: the session and report are immutable shared snapshots.
    auto* watcher = new QFutureWatcher<QString>(this);
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, path] {
        const QString err = watcher->result();
        watcher->deleteLater();
        status_->setText(err.isEmpty() ? tr("Saved %1").arg(path) : err);
        if (!err.isEmpty()) QMessageBox::warning(this, tr("Report"), err);
    });
    watcher->setFuture(QtConcurrent::run([s, r, path] { return write_report_file(*s, *r, path); }));
}

QString MainWindow::exportSession(const QString& path) {
    const auto s = doc_->session();
    if (!s) return tr("%1: no session loaded").arg(path);
    io::ExportFormat f;
    if (!io::export_format_from_extension(path.toStdString(), f))
        return tr("%1: unknown format (expected .csv, .mat, .bag or .imuwb)").arg(path);
    const auto r = io::export_session(*s, path.toStdString(), f);
    return r.ok() ? QString() : QString::fromStdString(r.message);
}

void MainWindow::exportPlotDialog() {
    const auto plots = currentPlots();
    if (plots.empty()) {
        status_->setText(tr("This page has no plot."));
        return;
    }
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export plot"), QStringLiteral("plot.png"),
        tr("PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"));
    if (path.isEmpty()) return;
    QSize size;
    if (path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) {
        bool ok = false;
        const int w = QInputDialog::getInt(this, tr("PNG resolution"), tr("Width in pixels"),
                                           plots.front()->width() * 2, 200, 16000, 100, &ok);
        if (!ok) return;
        size = QSize(w, w * plots.front()->height() / std::max(1, plots.front()->width()));
    }
    const QString err = exportPlot(plots.front(), path, size);
    if (!err.isEmpty()) QMessageBox::warning(this, tr("Export plot"), err);
}

void MainWindow::exportTableDialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export the parameter table"), QStringLiteral("parameters.csv"),
        tr("CSV (*.csv);;JSON (*.json);;Markdown (*.md);;LaTeX (*.tex)"));
    if (path.isEmpty()) return;
    const QString err = exportTable(path);
    if (!err.isEmpty()) QMessageBox::warning(this, tr("Export table"), err);
}

void MainWindow::exportKalibrDialog() {
    bool ok = false;
    const double inflation = QInputDialog::getDouble(
        this, tr("Kalibr imu.yaml"),
        tr("Inflation factor applied to the noise densities and random walks\n(1 = the measured "
           "values; Kalibr users often inflate by 2 to 10). It is written, labelled, in the "
           "file."),
        1.0, 0.01, 1000.0, 2, &ok);
    if (!ok) return;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export Kalibr imu.yaml"), QStringLiteral("imu.yaml"), tr("YAML (*.yaml)"));
    if (path.isEmpty()) return;
    const QString err = exportKalibr(path, inflation);
    if (!err.isEmpty()) QMessageBox::warning(this, tr("Export Kalibr"), err);
}

void MainWindow::exportSessionDialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export the session"), QStringLiteral("session.csv"),
        tr("CSV (*.csv);;MATLAB (*.mat);;ROS 1 bag (*.bag);;IMU Workbench session (*.imuwb)"));
    if (path.isEmpty()) return;
    const QString err = exportSession(path);
    status_->setText(err.isEmpty() ? tr("Saved %1").arg(path) : err);
    if (!err.isEmpty()) QMessageBox::warning(this, tr("Export session"), err);
}

void MainWindow::copyToClipboard() {
    if (tabs_->currentWidget() == params_) {
        if (params_->hasData())
            QGuiApplication::clipboard()->setText(
                QString::fromStdString(format_table(params_->data(), TableFormat::Markdown)));
        return;
    }
    const auto plots = currentPlots();
    if (!plots.empty()) QGuiApplication::clipboard()->setPixmap(plots.front()->grab());
}

void MainWindow::showAbout() {
    QMessageBox::about(
        this, tr("About IMU Workbench"),
        tr("<b>IMU Workbench %1</b><p>Characterise an inertial sensor: live data from a VectorNav "
           "VN-100, recordings in many formats, statistics, the Allan family of deviations with "
           "confidence intervals, IEEE 952 noise parameters and the datasheet comparison.</p>"
           "<p>Qt %2 (built with %3), Eigen %4.%5.%6</p>")
            .arg(QStringLiteral(IMUWB_VERSION), QString::fromLatin1(qVersion()),
                 QStringLiteral(QT_VERSION_STR))
            .arg(EIGEN_WORLD_VERSION)
            .arg(EIGEN_MAJOR_VERSION)
            .arg(EIGEN_MINOR_VERSION));
}

}  // namespace imuwb::ui
