#include "recording_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineSeries>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QVBoxLayout>

#include "imuwb/session/recording_name.hpp"

namespace imuwb::ui {

RecordingPanel::RecordingPanel(link::Link* lnk, QWidget* parent) : QWidget(parent), link_(lnk) {
    path_ = new QLineEdit;
    path_->setObjectName(QStringLiteral("recordPath"));
    connect(path_, &QLineEdit::textEdited, this, [this] { auto_name_ = false; });
    newName();
    auto* browse = new QPushButton(tr("..."));
    browse->setObjectName(QStringLiteral("recordBrowse"));
    connect(browse, &QPushButton::clicked, this, [this] {
        // The dialog asks about an existing file itself.
        const QString p = QFileDialog::getSaveFileName(this, tr("Record to"), path_->text(),
                                                       tr("IMU Workbench session (*.imuwb)"));
        if (p.isEmpty()) return;
        setFolder(QFileInfo(p).absolutePath());
        path_->setText(p);
        auto_name_ = false;
        confirmed_replace_ = QFileInfo::exists(p) ? p : QString();
    });
    auto* path_row = new QHBoxLayout;
    path_row->addWidget(path_, 1);
    path_row->addWidget(browse);
    notes_ = new QLineEdit;
    notes_->setObjectName(QStringLiteral("recordNotes"));
    notes_->setPlaceholderText(tr("e.g. unit on the granite table, lab at 21 C"));
    error_ = new QLabel;
    error_->setObjectName(QStringLiteral("recordError"));
    error_->setWordWrap(true);
    error_->setStyleSheet(QStringLiteral("color: #c0392b"));
    error_->hide();
    start_ = new QPushButton(tr("&Record"));
    start_->setObjectName(QStringLiteral("recordStart"));
    stop_ = new QPushButton(tr("&Stop"));
    stop_->setObjectName(QStringLiteral("recordStop"));
    stop_->setEnabled(false);
    connect(start_, &QPushButton::clicked, this, [this] { start(path_->text(), notes_->text()); });
    connect(stop_, &QPushButton::clicked, this, &RecordingPanel::stop);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(start_);
    buttons->addWidget(stop_);
    elapsed_ = new QLabel(QStringLiteral("-"));
    elapsed_->setObjectName(QStringLiteral("recordElapsed"));
    size_ = new QLabel(QStringLiteral("-"));
    size_->setObjectName(QStringLiteral("recordSize"));
    lines_ = new QLabel(QStringLiteral("-"));
    lines_->setObjectName(QStringLiteral("recordLines"));
    auto* form = new QFormLayout;
    form->addRow(tr("File"), path_row);
    form->addRow(tr("Notes"), notes_);
    form->addRow(buttons);
    form->addRow(error_);
    form->addRow(tr("Elapsed"), elapsed_);
    form->addRow(tr("Size"), size_);
    form->addRow(tr("Lines"), lines_);

    adev_group_ = new QComboBox;
    adev_group_->setObjectName(QStringLiteral("liveAdevGroup"));
    adev_group_->addItem(tr("Gyroscope (rad/s)"));
    adev_group_->addItem(tr("Accelerometer (m/s^2)"));
    connect(adev_group_, &QComboBox::currentIndexChanged, this, &RecordingPanel::refreshAdev);
    form->addRow(tr("Live ADEV"), adev_group_);

    plot_ = new PlotView;
    plot_->setObjectName(QStringLiteral("liveAdevPlot"));
    plot_->setHorizontalOnly(false);
    auto* c = new QChart;
    c->setTitle(tr("Overlapping ADEV of the recording"));
    c->setMargins(QMargins(2, 2, 2, 2));
    x_ = new QLogValueAxis;
    x_->setTitleText(tr("tau (s)"));
    x_->setLabelFormat(QStringLiteral("%g"));
    y_ = new QLogValueAxis;
    y_->setLabelFormat(QStringLiteral("%.0e"));
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);
    const char* axes[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
        series_[i] = new QLineSeries;
        series_[i]->setName(QString::fromLatin1(axes[i]));
        series_[i]->setPointsVisible(true);
        c->addSeries(series_[i]);
        series_[i]->attachAxis(x_);
        series_[i]->attachAxis(y_);
    }
    plot_->adoptChart(c);
    plot_->setMinimumHeight(220);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(plot_, 1);

    if (!link_) {
        start_->setEnabled(false);
        return;
    }
    connect(link_, &link::Link::errorOccurred, this, [this](const link::LinkError& e) {
        if (e.kind == link::LinkError::Kind::Recording) showError(e.message);
    });
    connect(link_, &link::Link::recordingStarted, this, [this](const QString& p) {
        showError({});
        QSettings().setValue(QStringLiteral("record/folder"), QFileInfo(p).absolutePath());
        recording_ = true;
        clock_.start();
        path_->setText(p);
        start_->setEnabled(false);
        stop_->setEnabled(true);
        emit recordingChanged(true);
    });
    connect(link_, &link::Link::recordingStopped, this, [this](const QString& p, quint64 lines) {
        recording_ = false;
        recorded_lines_ = lines;
        start_->setEnabled(true);
        stop_->setEnabled(false);
        lines_->setText(tr("%1 (closed)").arg(lines));
        refreshAdev();
        emit recordingChanged(false);
        newName();  // the next Record never reuses this file's name
        emit finished(p, lines);
    });
}

void RecordingPanel::setPath(const QString& p) {
    path_->setText(p);
    auto_name_ = false;
}

QString RecordingPanel::errorText() const {
    return error_->text();
}

QString RecordingPanel::folder() const {
    QString dir = QSettings().value(QStringLiteral("record/folder")).toString();
    if (dir.isEmpty()) dir = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    return dir.isEmpty() ? QDir::homePath() : dir;
}

void RecordingPanel::setFolder(const QString& dir) {
    QSettings().setValue(QStringLiteral("record/folder"), dir);
    if (auto_name_) newName();
}

void RecordingPanel::newName() {
    const auto p = session::unique_recording_path(folder().toStdString(), "vn100",
                                                  std::chrono::system_clock::now());
    path_->setText(QString::fromStdString(p.string()));
    auto_name_ = true;
}

void RecordingPanel::showError(const QString& text) {
    error_->setText(text);
    error_->setVisible(!text.isEmpty());
}

void RecordingPanel::start(const QString& requested, const QString& notes) {
    if (!link_ || recording_) return;
    QString path = requested.trimmed();
    if (path.isEmpty()) {
        newName();
        path = path_->text();
    }
    if (auto_name_ && path == path_->text() && QFileInfo::exists(path)) {
        newName();  // our own name was taken since (a second window, a copied file)
        path = path_->text();
    }
    const QString dir = QFileInfo(path).absolutePath();
    if (!QDir().mkpath(dir)) {
        showError(tr("Not recording: cannot create the folder %1. Choose a folder you can "
                     "write to.")
                      .arg(dir));
        return;
    }
    bool replace = false;
    if (QFileInfo::exists(path)) {
        const bool yes =
            path == confirmed_replace_ ? true
            : confirm_replace_
                ? confirm_replace_(path)
                : QMessageBox::question(
                      this, tr("Replace recording?"),
                      tr("%1 already exists (%2). Replace it? What it holds is lost.")
                          .arg(path, QLocale().formattedDataSize(QFileInfo(path).size())),
                      QMessageBox::Yes | QMessageBox::No, QMessageBox::No) == QMessageBox::Yes;
        if (!yes) {
            showError(tr("Not recording: %1 already exists and was kept. Choose another name.")
                          .arg(path));
            return;
        }
        replace = true;
    }
    confirmed_replace_.clear();
    const double tau0 = rate_hz_ > 0 ? 1.0 / rate_hz_ : 1.0 / 40.0;
    for (auto& a : adev_)
        a = std::make_unique<analysis::StreamingAdev>(tau0, std::int64_t{1} << 18);
    link_->startRecording(path, notes, replace);
}

void RecordingPanel::stop() {
    if (link_) link_->stopRecording();
}

void RecordingPanel::addSample(const protocol::Sample& s) {
    if (!recording_ || !adev_[0]) return;
    if (s.fields & protocol::field::Gyro)
        for (int i = 0; i < 3; ++i)
            adev_[static_cast<std::size_t>(i)]->push(s.gyro[i]);
    if (s.fields & protocol::field::Accel)
        for (int i = 0; i < 3; ++i)
            adev_[static_cast<std::size_t>(3 + i)]->push(s.accel[i]);
}

std::size_t RecordingPanel::adevSamples(int axis) const {
    const auto& a = adev_[static_cast<std::size_t>(axis)];
    return a ? a->samples() : 0;
}

void RecordingPanel::onHealth(const link::Health& h) {
    if (h.configured_rate_hz > 0)
        rate_hz_ = h.configured_rate_hz;
    else if (h.lines_per_s > 0 && rate_hz_ == 0)
        rate_hz_ = h.lines_per_s;
    if (h.recording) {
        bytes_ = h.bytes_recorded;
        recorded_lines_ = h.lines_recorded;
    }
    updateLabels();
}

void RecordingPanel::updateLabels() {
    if (!recording_) return;
    const qint64 s = clock_.elapsed() / 1000;
    elapsed_->setText(QStringLiteral("%1:%2:%3")
                          .arg(s / 3600, 2, 10, QLatin1Char('0'))
                          .arg((s / 60) % 60, 2, 10, QLatin1Char('0'))
                          .arg(s % 60, 2, 10, QLatin1Char('0')));
    size_->setText(QLocale().formattedDataSize(bytes_));
    lines_->setText(QString::number(recorded_lines_));
}

void RecordingPanel::refreshAdev() {
    const std::size_t base = adev_group_->currentIndex() == 1 ? 3 : 0;
    double tlo = INFINITY, thi = -INFINITY, dlo = INFINITY, dhi = -INFINITY;
    for (std::size_t i = 0; i < 3; ++i) {
        QList<QPointF> pts;
        if (const auto& a = adev_[base + i]) {
            for (const auto& p : a->result())
                if (p.dev > 0 && p.tau > 0) {
                    pts.append(QPointF(p.tau, p.dev));
                    tlo = std::min(tlo, p.tau);
                    thi = std::max(thi, p.tau);
                    dlo = std::min(dlo, p.dev);
                    dhi = std::max(dhi, p.dev);
                }
        }
        series_[i]->replace(pts);
    }
    if (tlo <= thi) {
        x_->setRange(tlo / 1.5, thi * 1.5);
        y_->setRange(dlo / 2, dhi * 2);
    }
    updateLabels();
}

}  // namespace imuwb::ui
