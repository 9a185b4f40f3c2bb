#include "allan_view.hpp"

#include <QHBoxLayout>
#include <QVBoxLayout>

#include "page_scroll.hpp"

namespace imuwb::ui {

AllanView::AllanView(QWidget* parent) : QWidget(parent) {
    auto* bar = new QHBoxLayout;
    sensor_ = new QComboBox;
    sensor_->setObjectName(QStringLiteral("allanSensor"));
    for (Group g : {Group::Gyro, Group::Accel, Group::Mag})
        sensor_->addItem(group_title(g), static_cast<int>(g));
    unit_ = new QComboBox;
    unit_->setObjectName(QStringLiteral("allanUnit"));
    auto fill_units = [this] {
        QSignalBlocker b(unit_);
        unit_->clear();
        unit_->addItems(group_units(sensor()));
    };
    fill_units();
    connect(sensor_, &QComboBox::currentIndexChanged, this, [this, fill_units] {
        fill_units();
        redraw();
    });
    connect(unit_, &QComboBox::currentIndexChanged, this, &AllanView::redraw);
    bar->addWidget(new QLabel(tr("Sensor")));
    bar->addWidget(sensor_);
    bar->addWidget(unit_);
    const char* names[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        axes_[i] = new QCheckBox(QString::fromLatin1(names[i]));
        axes_[i]->setObjectName(QStringLiteral("allanAxis_%1").arg(QLatin1String(names[i])));
        axes_[i]->setChecked(true);
        connect(axes_[i], &QCheckBox::toggled, this, &AllanView::redraw);
        bar->addWidget(axes_[i]);
    }
    estimator_ = new QComboBox;
    estimator_->setObjectName(QStringLiteral("allanEstimator"));
    for (const char* e : {"oadev", "adev", "mdev", "tdev", "hdev", "ohdev", "totdev"})
        estimator_->addItem(QString::fromLatin1(e));
    grid_ = new QComboBox;
    grid_->setObjectName(QStringLiteral("allanGrid"));
    grid_->addItem(tr("dense (100)"), 100);
    grid_->addItem(tr("dense (50)"), 50);
    grid_->addItem(tr("dense (200)"), 200);
    grid_->addItem(tr("octave"), -1);
    grid_->addItem(tr("decade"), -2);
    ci_ = new QDoubleSpinBox;
    ci_->setObjectName(QStringLiteral("allanConfidence"));
    ci_->setRange(0.5, 0.999);
    ci_->setDecimals(3);
    ci_->setSingleStep(0.05);
    ci_->setValue(0.683);
    ci_->setKeyboardTracking(false);
    bar->addWidget(new QLabel(tr("Estimator")));
    bar->addWidget(estimator_);
    bar->addWidget(new QLabel(tr("Tau grid")));
    bar->addWidget(grid_);
    bar->addWidget(new QLabel(tr("Confidence")));
    bar->addWidget(ci_);
    for (QWidget* w : {static_cast<QWidget*>(estimator_), static_cast<QWidget*>(grid_)})
        connect(qobject_cast<QComboBox*>(w), &QComboBox::currentIndexChanged, this,
                &AllanView::settingsChanged);
    connect(ci_, &QDoubleSpinBox::valueChanged, this, &AllanView::settingsChanged);
    run_ = new QPushButton(tr("&Run"));
    run_->setObjectName(QStringLiteral("allanRun"));
    cancel_ = new QPushButton(tr("Cancel"));
    cancel_->setObjectName(QStringLiteral("allanCancel"));
    cancel_->setEnabled(false);
    connect(run_, &QPushButton::clicked, this, &AllanView::runRequested);
    connect(cancel_, &QPushButton::clicked, this, &AllanView::cancelRequested);
    progress_ = new QProgressBar;
    progress_->setObjectName(QStringLiteral("allanProgress"));
    progress_->setRange(0, 1000);
    progress_->setMaximumWidth(160);
    bar->addStretch();
    bar->addWidget(run_);
    bar->addWidget(cancel_);
    bar->addWidget(progress_);

    message_ = new QLabel;
    message_->setObjectName(QStringLiteral("allanMessage"));
    message_->setWordWrap(true);
    plot_ = new AllanPlot;
    plot_->setObjectName(QStringLiteral("allanPlot"));
    auto* layout = new QVBoxLayout;
    layout->addLayout(bar);
    layout->addWidget(message_);
    layout->addWidget(plot_, 1);
    set_scrolling_layout(this, layout);  // 1024 px wide: the row scrolls, never clips
}

Group AllanView::sensor() const {
    return static_cast<Group>(sensor_->currentData().toInt());
}

void AllanView::applyTo(analysis::AllanOptions& o) const {
    analysis::parse_estimator(estimator_->currentText().toStdString(), o.estimator);
    const int g = grid_->currentData().toInt();
    using K = analysis::TauGrid::Kind;
    if (g > 0) {
        o.grid.kind = K::Dense;
        o.grid.dense_count = g;
    } else {
        o.grid.kind = g == -1 ? K::Octave : K::Decade;
    }
    o.ci_level = ci_->value();
}

void AllanView::setReport(std::shared_ptr<const pipeline::AnalysisReport> r) {
    report_ = std::move(r);
    redraw();
}

void AllanView::setBusy(bool busy) {
    run_->setEnabled(!busy);
    cancel_->setEnabled(busy);
    if (busy) {  // a finished run keeps saying how it ended (setOutcome) until the next
        progress_->setFormat(QStringLiteral("%p %"));
        progress_->setValue(0);
    }
}

void AllanView::setOutcome(const QString& text, bool completed) {
    if (completed) progress_->setValue(progress_->maximum());
    progress_->setFormat(text);
}

QString AllanView::progressText() const {
    return progress_->text();
}

void AllanView::setProgress(double fraction) {
    progress_->setValue(static_cast<int>(fraction * 1000));
}

void AllanView::setMessage(const QString& text) {
    message_->setText(text);
}

void AllanView::redraw() {
    std::vector<const pipeline::ChannelAnalysis*> chans;
    const auto names = group_channels(sensor());
    if (report_)
        for (int i = 0; i < 3; ++i)
            if (axes_[i]->isChecked())
                if (const auto* c = report_->find(names[static_cast<std::size_t>(i)]))
                    chans.push_back(c);
    const QString unit = unit_->currentText();
    QString title;
    if (report_)
        title =
            tr("%1 %2, %3 samples, %4 s (%5 % intervals)")
                .arg(group_title(sensor()), QString::fromLatin1(analysis::to_string(
                                                chans.empty() ? analysis::Estimator::OADEV
                                                              : chans.front()->allan.estimator)))
                .arg(report_->samples)
                .arg(report_->t_end - report_->t_begin, 0, 'f', 1)
                .arg(report_->channels.empty() ? 68.3
                                               : report_->channels.front().allan.ci_level * 100.0,
                     0, 'f', 1);
    plot_->setChannels(report_, chans, unit, si_to(sensor(), unit), title);
}

}  // namespace imuwb::ui
