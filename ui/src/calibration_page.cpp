// The Calibration page (calibration_page.hpp).
#include "calibration_page.hpp"

#include <fstream>

#include <QAbstractSeries>
#include <QChart>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScatterSeries>
#include <QSplitter>
#include <QStackedWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <QtConcurrent>

#include "imuwb/calib/session_inputs.hpp"
#include "imuwb/link/link.hpp"
#include "imuwb/render/calibration_report.hpp"
#include "plot_view.hpp"
#include "session_document.hpp"
#include "time_series_plot.hpp"

namespace imuwb::ui {
namespace {

constexpr std::size_t kMaxScatter = 2000;  // points per scatter series on screen

using Kind = CalibrationOutcome::Kind;

CalibrationOutcome run_fit(std::shared_ptr<const session::Session> s, Kind kind,
                           std::shared_ptr<std::atomic<bool>> cancel) {
    CalibrationOutcome out;
    out.kind = kind;
    const ProgressFn progress = [cancel](double) { return !cancel->load(); };
    try {
        if (kind == Kind::Imu) {
            const auto rec = calib::imu_record(*s);
            out.imu = calib::calibrate_imu_static(rec.time_s, rec.accel, rec.gyro, {}, progress);
        } else if (kind == Kind::Temperature) {
            const auto rec = calib::temperature_record(*s);
            const auto inputs = rec.channels();
            out.temp =
                calib::fit_temperature(rec.time_s, rec.temperature_degc, inputs, {}, progress);
        } else {
            out.raw_gauss = calib::mag_samples_gauss(*s);
            calib::MagFitOptions o;
            o.planar = kind == Kind::MagPlanar;
            out.mag = calib::fit_magnetometer(out.raw_gauss, o, progress);
        }
    } catch (const std::exception& e) {
        out.error = QString::fromStdString(e.what());
    }
    return out;
}

QScatterSeries* scatter(const std::vector<Eigen::Vector3d>& pts, int ax, int ay,
                        const calib::MagCalibration* apply, const QString& name, QColor color) {
    auto* s = new QScatterSeries;
    s->setName(name);
    s->setColor(color);
    s->setBorderColor(color);
    s->setMarkerSize(3.0);
    QList<QPointF> list;
    const std::size_t step = std::max<std::size_t>(1, pts.size() / kMaxScatter);
    for (std::size_t i = 0; i < pts.size(); i += step) {
        const Eigen::Vector3d p = apply ? apply->apply(pts[i]) : pts[i];
        list.append(QPointF(p[ax], p[ay]));
    }
    s->replace(list);
    return s;
}

QLineSeries* curve(const std::vector<Eigen::Vector3d>& pts, int ax, int ay, const QString& name,
                   QColor color) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->setColor(color);
    QList<QPointF> list;
    for (const auto& p : pts)
        list.append(QPointF(p[ax], p[ay]));
    s->replace(list);
    return s;
}

// Axes of a projection, ranged by fit_aspect.
void add_axes(QChart* chart, const QString& xl, const QString& yl) {
    auto* ax = new QValueAxis;
    auto* ay = new QValueAxis;
    ax->setTitleText(xl);
    ay->setTitleText(yl);
    chart->addAxis(ax, Qt::AlignBottom);
    chart->addAxis(ay, Qt::AlignLeft);
    for (auto* a : chart->series()) {
        a->attachAxis(ax);
        a->attachAxis(ay);
    }
}

// One data unit is as long on x as on y (a circle looks round), the data centred, round ticks.
void fit_aspect(PlotView* view) {
    QChart* chart = view->chart();
    const auto xs = chart->axes(Qt::Horizontal), ys = chart->axes(Qt::Vertical);
    if (xs.isEmpty() || ys.isEmpty()) return;
    auto* ax = qobject_cast<QValueAxis*>(xs.front());
    auto* ay = qobject_cast<QValueAxis*>(ys.front());
    if (!ax || !ay) return;
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (auto* a : chart->series())
        for (const QPointF& p : static_cast<QXYSeries*>(a)->points()) {
            xlo = std::min(xlo, p.x());
            xhi = std::max(xhi, p.x());
            ylo = std::min(ylo, p.y());
            yhi = std::max(yhi, p.y());
        }
    if (!(xhi >= xlo) || !(yhi >= ylo)) return;
    const QRectF area = chart->plotArea();
    const double aspect =
        area.height() > 10 && area.width() > 10 ? area.width() / area.height() : 1;
    double hx = 0.55 * std::max({xhi - xlo, 1e-6}), hy = 0.55 * std::max({yhi - ylo, 1e-6});
    if (hx / hy < aspect)
        hx = hy * aspect;
    else
        hy = hx / aspect;
    const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    apply_ticks(ax, cx - hx, cx + hx, 5);
    apply_ticks(ay, cy - hy, cy + hy, 5);
    ax->setRange(cx - hx, cx + hx);
    ay->setRange(cy - hy, cy + hy);
}

}  // namespace

CalibrationPage::CalibrationPage(SessionDocument* doc, std::function<link::Link*()> link_of,
                                 QWidget* parent)
    : QWidget(parent),
      doc_(doc),
      link_of_(std::move(link_of)),
      cancel_(std::make_shared<std::atomic<bool>>(false)) {
    setObjectName(QStringLiteral("calibration"));
    kind_ = new QComboBox;
    kind_->setObjectName(QStringLiteral("calibrationKind"));
    kind_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    kind_->setMinimumContentsLength(18);
    kind_->addItem(tr("Magnetometer, 3-D (rotations in every direction)"));
    kind_->addItem(tr("Magnetometer, planar (driving in circles)"));
    kind_->addItem(tr("Bias against temperature (static warm-up)"));
    kind_->addItem(tr("Accelerometer and gyro (static poses, imu_tk)"));
    fit_ = new QPushButton(tr("&Fit"));
    fit_->setObjectName(QStringLiteral("calibrationFit"));
    save_ = new QPushButton(tr("Save..."));
    report_ = new QPushButton(tr("Report..."));
    apply_ = new QPushButton(tr("Apply to unit"));
    apply_->setObjectName(QStringLiteral("calibrationApply"));
    apply_->setToolTip(tr("Reads the register first (kept for a roll-back), writes, reads back"));
    rollback_ = new QPushButton(tr("Roll back"));
    flash_ = new QCheckBox(tr("save to flash"));
    for (auto* b : {save_, report_, apply_, rollback_})
        b->setEnabled(false);
    status_ = new QLabel;
    status_->setWordWrap(true);
    auto* top = new QHBoxLayout;
    top->addWidget(kind_, 1);
    top->addWidget(fit_);
    top->addWidget(save_);
    top->addWidget(report_);
    top->addWidget(apply_);
    top->addWidget(flash_);
    top->addWidget(rollback_);

    text_ = new QPlainTextEdit;
    text_->setReadOnly(true);
    text_->setObjectName(QStringLiteral("calibrationText"));
    text_->setMinimumHeight(60);  // the window stays usable at 1280x720
    text_->setPlaceholderText(
        tr("Open a recording in which the unit turned (or warmed up), choose what to fit and press "
           "Fit."));
    stack_ = new QStackedWidget;
    auto* mag_page = new QWidget;
    auto* mag_grid = new QHBoxLayout(mag_page);
    for (int i = 0; i < 3; ++i) {
        auto* v = new PlotView;
        v->setHorizontalOnly(false);
        v->setMinimumSize(160, 140);
        mag_plots_.push_back(v);
        mag_grid->addWidget(v);
    }
    auto* temp_page = new QWidget;
    auto* temp_box = new QVBoxLayout(temp_page);
    channel_ = new QComboBox;
    temp_plot_ = new PlotView;
    temp_plot_->setHorizontalOnly(false);
    temp_box->addWidget(channel_);
    temp_box->addWidget(temp_plot_, 1);
    stack_->addWidget(mag_page);
    stack_->addWidget(temp_page);
    auto* split = new QSplitter(Qt::Vertical);
    split->addWidget(stack_);
    split->addWidget(text_);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);

    auto* box = new QVBoxLayout(this);
    box->addLayout(top);
    box->addWidget(status_);
    box->addWidget(split, 1);

    connect(fit_, &QPushButton::clicked, this, &CalibrationPage::fit);
    connect(&watcher_, &QFutureWatcherBase::finished, this, &CalibrationPage::onFitFinished);
    connect(channel_, &QComboBox::currentIndexChanged, this, [this] {
        if (outcome_ && outcome_->kind == Kind::Temperature) showTemperature();
    });
    connect(save_, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Save the calibration"),
                                         QStringLiteral("calibration.json"), tr("JSON (*.json)"));
        if (path.isEmpty()) return;
        const QString err = saveCalibration(path);
        setStatus(err.isEmpty() ? tr("Saved %1").arg(path) : err);
    });
    connect(report_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Write the report"),
                                                          QStringLiteral("calibration.pdf"),
                                                          tr("PDF (*.pdf);;HTML (*.html)"));
        if (path.isEmpty() || !outcome_) return;
        auto* w = new QFutureWatcher<QString>(this);
        connect(w, &QFutureWatcherBase::finished, this, [this, w, path] {
            const QString err = w->result();
            w->deleteLater();
            setStatus(err.isEmpty() ? tr("Saved %1").arg(path) : err);
        });
        // Off the GUI thread, on a copy of the outcome.
        const CalibrationOutcome o = *outcome_;
        const QString source = doc_->path();
        w->setFuture(QtConcurrent::run([o, path, source] {
            const auto pages = o.kind == Kind::Imu ? render::compose_imu_report(o.imu, source)
                               : o.kind == Kind::Temperature
                                   ? render::compose_temperature_report(o.temp, source)
                                   : render::compose_mag_report(o.mag, o.raw_gauss, source);
            const auto r = render::write_document(pages, path.toStdString());
            return r.status == Status::Ok ? QString() : QString::fromStdString(r.message);
        }));
    });
    connect(apply_, &QPushButton::clicked, this, &CalibrationPage::applyToUnit);
    connect(rollback_, &QPushButton::clicked, this, &CalibrationPage::rollBack);
    connect(doc_, &SessionDocument::loaded, this, [this] {
        outcome_.reset();
        json_ = nlohmann::json();
        text_->clear();
        for (auto* b : {save_, report_, apply_})
            b->setEnabled(false);
        setStatus(tr("New session: press Fit."));
    });
}

CalibrationPage::~CalibrationPage() {
    cancelAndWait();
}

bool CalibrationPage::busy() const {
    return watcher_.isRunning();
}

void CalibrationPage::cancelAndWait() {
    cancel_->store(true);
    watcher_.waitForFinished();
}

void CalibrationPage::setKind(Kind k) {
    kind_->setCurrentIndex(static_cast<int>(k));
}

void CalibrationPage::setStatus(const QString& s) {
    status_->setText(s);
}

QString CalibrationPage::statusText() const {
    return status_->text();
}

QString CalibrationPage::summary() const {
    return text_->toPlainText();
}

std::vector<PlotView*> CalibrationPage::plots() const {
    if (stack_->currentIndex() == 1) return {temp_plot_};
    return mag_plots_;
}

void CalibrationPage::fit() {
    const auto s = doc_->session();
    if (!s) {
        setStatus(tr("Open a session first."));
        return;
    }
    if (busy()) return;
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    fit_->setEnabled(false);
    setStatus(tr("Fitting..."));
    watcher_.setFuture(
        QtConcurrent::run(run_fit, s, static_cast<Kind>(kind_->currentIndex()), cancel_));
}

void CalibrationPage::onFitFinished() {
    fit_->setEnabled(true);
    outcome_ = watcher_.result();
    showOutcome();
    emit fitted();
}

void CalibrationPage::showOutcome() {
    const auto& o = *outcome_;
    const bool temp = o.kind == Kind::Temperature, imu = o.kind == Kind::Imu;
    const Status st = imu ? o.imu.status : temp ? o.temp.status : o.mag.status;
    const std::string msg = imu ? o.imu.message : temp ? o.temp.message : o.mag.message;
    json_ = nlohmann::json();
    if (!o.error.isEmpty() || st != Status::Ok) {
        const QString why = !o.error.isEmpty() ? o.error : QString::fromStdString(msg);
        setStatus(tr("No calibration: %1").arg(why));
        text_->setPlainText(why);
        for (auto* b : {save_, report_, apply_})
            b->setEnabled(false);
        return;
    }
    json_ = imu ? calib::to_json(o.imu) : temp ? calib::to_json(o.temp) : calib::to_json(o.mag);
    json_["source"] = doc_->path().toStdString();
    text_->setPlainText(QString::fromStdString(imu    ? calib::describe(o.imu)
                                               : temp ? calib::describe(o.temp)
                                                      : calib::describe(o.mag)));
    save_->setEnabled(true);
    report_->setEnabled(true);
    // The registers hold no temperature term: only magnetometer, accelerometer and gyro go to
    // the unit.
    apply_->setEnabled(json_.contains("registers"));
    setStatus(tr("Done."));
    if (imu)
        showImu();
    else if (temp)
        showTemperature();
    else
        showMag();
}

void CalibrationPage::showImu() {
    stack_->setCurrentIndex(1);
    channel_->setVisible(false);
    const auto& c = outcome_->imu;
    auto* chart = new QChart;
    chart->setTitle(tr("each pose: g - |a| after calibration (%1 poses)").arg(c.poses.size()));
    auto* pts = new QScatterSeries;
    pts->setName(tr("pose residual"));
    pts->setMarkerSize(6);
    QList<QPointF> list;
    for (std::size_t i = 0; i < c.poses.size(); ++i)
        list.append(QPointF(static_cast<double>(i + 1), c.poses[i].mean_residual));
    pts->replace(list);
    chart->addSeries(pts);
    chart->createDefaultAxes();
    const auto axes_x = chart->axes(Qt::Horizontal), axes_y = chart->axes(Qt::Vertical);
    if (!axes_x.isEmpty()) axes_x.front()->setTitleText(tr("pose"));
    if (!axes_y.isEmpty()) axes_y.front()->setTitleText(tr("m/s^2"));
    temp_plot_->adoptChart(chart);
}

void CalibrationPage::showMag() {
    stack_->setCurrentIndex(0);
    const auto& o = *outcome_;
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    const char* names = "xyz";
    for (int i = 0; i < 3; ++i) {
        const int ax = pairs[i][0], ay = pairs[i][1];
        auto* chart = new QChart;
        chart->setTitle(tr("%1-%2").arg(names[ax]).arg(names[ay]));
        chart->addSeries(scatter(o.raw_gauss, ax, ay, nullptr, tr("raw"), QColor(160, 160, 160)));
        chart->addSeries(curve(calib::central_section(o.mag, ax, ay, true), ax, ay, tr("fit"),
                               QColor(200, 40, 40)));
        chart->addSeries(
            scatter(o.raw_gauss, ax, ay, &o.mag, tr("corrected"), QColor(40, 90, 180)));
        chart->addSeries(curve(calib::central_section(o.mag, ax, ay, false), ax, ay, tr("|B| = F"),
                               QColor(230, 140, 20)));
        add_axes(chart, tr("%1 (G)").arg(names[ax]), tr("%1 (G)").arg(names[ay]));
        chart->legend()->setVisible(i == 0);
        mag_plots_[static_cast<std::size_t>(i)]->adoptChart(chart);
        fit_aspect(mag_plots_[static_cast<std::size_t>(i)]);
    }
}

void CalibrationPage::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    // The plot areas have their new size once the layout has run: re-range then.
    QTimer::singleShot(0, this, [this] {
        if (outcome_ && stack_->currentIndex() == 0)
            for (auto* v : mag_plots_)
                fit_aspect(v);
    });
}

void CalibrationPage::showTemperature() {
    stack_->setCurrentIndex(1);
    channel_->setVisible(true);
    const auto& t = outcome_->temp;
    if (channel_->count() != static_cast<int>(t.channels.size())) {
        const QSignalBlocker block(channel_);
        channel_->clear();
        for (const auto& c : t.channels)
            channel_->addItem(QString::fromStdString(c.name));
    }
    const int k = std::max(0, channel_->currentIndex());
    if (k >= static_cast<int>(t.channels.size())) return;
    const auto& c = t.channels[static_cast<std::size_t>(k)];
    auto* chart = new QChart;
    chart->setTitle(tr("%1: order %2").arg(QString::fromStdString(c.name)).arg(c.order));
    auto* bins = new QScatterSeries;
    bins->setName(tr("bin means"));
    bins->setMarkerSize(5);
    QList<QPointF> pts;
    for (const auto& b : c.bins)
        pts.append(QPointF(b.t_degc, b.mean));
    bins->replace(pts);
    auto* fit = new QLineSeries;
    fit->setName(tr("fitted bias"));
    fit->setColor(QColor(200, 40, 40));
    QList<QPointF> f;
    for (int i = 0; i <= 60; ++i) {
        const double temp = c.t_min + (c.t_max - c.t_min) * i / 60.0;
        f.append(QPointF(temp, calib::evaluate(c, temp)));
    }
    fit->replace(f);
    chart->addSeries(bins);
    chart->addSeries(fit);
    chart->createDefaultAxes();
    const auto axes_x = chart->axes(Qt::Horizontal), axes_y = chart->axes(Qt::Vertical);
    if (!axes_x.isEmpty()) axes_x.front()->setTitleText(tr("temperature (degC)"));
    if (!axes_y.isEmpty()) axes_y.front()->setTitleText(QString::fromStdString(c.unit));
    temp_plot_->adoptChart(chart);
}

QString CalibrationPage::saveCalibration(const QString& path) const {
    if (json_.is_null()) return tr("%1: nothing fitted yet").arg(path);
    std::ofstream f(path.toStdString());
    f << json_.dump(2) << "\n";
    return f ? QString() : tr("%1: cannot write the calibration").arg(path);
}

QString CalibrationPage::writeReport(const QString& path) const {
    if (!outcome_) return tr("%1: nothing fitted yet").arg(path);
    const auto& o = *outcome_;
    const auto doc = o.kind == Kind::Imu ? render::compose_imu_report(o.imu, doc_->path())
                     : o.kind == Kind::Temperature
                         ? render::compose_temperature_report(o.temp, doc_->path())
                         : render::compose_mag_report(o.mag, o.raw_gauss, doc_->path());
    const auto r = render::write_document(doc, path.toStdString());
    return r.status == Status::Ok ? QString() : QString::fromStdString(r.message);
}

void CalibrationPage::applyToUnit() {
    if (step_ != Step::Idle) return;
    auto* lk = link_of_ ? link_of_() : nullptr;
    if (!lk || lk->state() != link::LinkState::Streaming) {
        setStatus(tr("Connect to the unit on the Live page first."));
        emit applyFinished(false);
        return;
    }
    if (!json_.contains("registers")) return;
    if (lk != connected_) {
        connect(lk, &link::Link::compensationDone, this, &CalibrationPage::onCompensation);
        connected_ = lk;
    }
    queue_ = calib::registers_from_json(json_["registers"]);
    before_.clear();
    written_.clear();
    rolling_back_ = false;
    nextTransaction();
}

void CalibrationPage::rollBack() {
    if (step_ != Step::Idle || before_.empty()) return;
    auto* lk = link_of_ ? link_of_() : nullptr;
    if (!lk || lk != connected_ || lk->state() != link::LinkState::Streaming) {
        setStatus(tr("Connect to the same unit first."));
        return;
    }
    queue_ = before_;
    rolling_back_ = true;
    nextTransaction();
}

void CalibrationPage::nextTransaction() {
    if (queue_.empty()) {
        step_ = Step::Idle;
        if (!rolling_back_) {
            json_["applied"] = {{"before", calib::registers_json(before_)},
                                {"written", calib::registers_json(written_)},
                                {"saved", flash_->isChecked()}};
        } else {
            json_["applied"]["rolled_back"] = true;
        }
        setStatus(rolling_back_ ? tr("Rolled back: the unit holds its previous values.")
                                : tr("Applied and read back%1. Save the calibration to keep what "
                                     "the unit held (for a roll-back later).")
                                      .arg(flash_->isChecked() ? tr(", saved to flash") : ""));
        rollback_->setEnabled(!rolling_back_);
        emit applyFinished(true);
        return;
    }
    step_ = rolling_back_ ? Step::Write : Step::Read;
    const auto& v = queue_.front();
    link::CompensationRequest req{v.reg, std::nullopt, false};
    if (rolling_back_) req = {v.reg, v.value, flash_->isChecked()};
    connected_->writeCompensation(req);
    setStatus(tr("%1: %2...")
                  .arg(QString::fromStdString(protocol::compensation_name(v.reg)))
                  .arg(rolling_back_ ? tr("writing back") : tr("reading")));
}

void CalibrationPage::onCompensation(const link::CompensationReport& r) {
    if (step_ == Step::Idle || queue_.empty() || r.reg != queue_.front().reg) return;
    const QString name = QString::fromStdString(protocol::compensation_name(r.reg));
    if (!r.ok) {
        step_ = Step::Idle;
        queue_.clear();
        setStatus(tr("%1: %2").arg(name, r.message));
        emit applyFinished(false);
        return;
    }
    if (step_ == Step::Read) {
        calib::RegisterValue v = queue_.front();
        before_.push_back({r.reg, *r.before});
        if (!r.before->is_identity()) {
            QMessageBox box(QMessageBox::Question, tr("Apply calibration"),
                            tr("The unit already holds a %1. Was this recording made through it "
                               "(combine the two), or with identity and zero (replace it)?")
                                .arg(name),
                            QMessageBox::Cancel, this);
            auto* on_top = box.addButton(tr("Combine"), QMessageBox::AcceptRole);
            box.addButton(tr("Replace"), QMessageBox::DestructiveRole);
            if (box.exec() == QMessageBox::Cancel) {
                step_ = Step::Idle;
                queue_.clear();
                setStatus(tr("Cancelled: nothing was written."));
                emit applyFinished(false);
                return;
            }
            if (box.clickedButton() == on_top) v.value = calib::on_top_of(*r.before, v.value);
        }
        step_ = Step::Write;
        written_.push_back(v);
        connected_->writeCompensation({v.reg, v.value, flash_->isChecked() && queue_.size() == 1});
        setStatus(tr("%1: writing and reading back...").arg(name));
        return;
    }
    queue_.erase(queue_.begin());
    nextTransaction();
}

}  // namespace imuwb::ui
