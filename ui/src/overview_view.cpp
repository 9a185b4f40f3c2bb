#include "overview_view.hpp"

#include <cmath>

#include <QChart>
#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>

#include "imuwb/noise/units.hpp"
#include "page_scroll.hpp"

namespace imuwb::ui {

namespace {
QString num(double v, int digits = 6) {
    return QString::fromStdString(noise::format_number(v, digits));
}
}  // namespace

OverviewView::OverviewView(QWidget* parent) : QWidget(parent) {
    auto* top = new QHBoxLayout;
    for (Group g : kGroups) {
        auto* combo = new QComboBox;
        combo->setObjectName(QStringLiteral("overviewUnit%1").arg(static_cast<int>(g)));
        combo->addItems(group_units(g));
        connect(combo, &QComboBox::currentIndexChanged, this, [this] {
            updateUnits();
            updateHistogram();
            updateTable();
        });
        units_[g] = combo;
        top->addWidget(new QLabel(group_title(g)));
        top->addWidget(combo);
    }
    offsets_ = new QCheckBox(tr("&Offsets removed"));
    offsets_->setObjectName(QStringLiteral("overviewRemoveOffsets"));
    offsets_->setToolTip(
        tr("Draw each axis about its own mean (named in the legend), so that "
           "the noise of every axis shows on one scale"));
    offsets_->setChecked(true);
    connect(offsets_, &QCheckBox::toggled, this, [this](bool on) {
        for (TimeSeriesPlot* p : timePlots())
            p->setOffsetsRemoved(on);
    });
    top->addWidget(offsets_);
    per_axis_ = new QCheckBox(tr("A plot per a&xis"));
    per_axis_->setObjectName(QStringLiteral("overviewPlotPerAxis"));
    per_axis_->setToolTip(tr("Each axis in a plot of its own, on its own scale"));
    connect(per_axis_, &QCheckBox::toggled, this, &OverviewView::setPlotPerAxis);
    top->addWidget(per_axis_);
    top->addStretch();
    from_ = new QDoubleSpinBox;
    from_->setObjectName(QStringLiteral("selectionFrom"));
    to_ = new QDoubleSpinBox;
    to_->setObjectName(QStringLiteral("selectionTo"));
    for (auto* s : {from_, to_}) {
        s->setDecimals(3);
        s->setSuffix(QStringLiteral(" s"));
        s->setKeyboardTracking(false);
        s->setRange(0, 0);
        connect(s, &QDoubleSpinBox::valueChanged, this, [this] {
            for (TimeSeriesPlot* p : timePlots())
                p->setSelection(from_->value(), to_->value());
            emit selectionChanged();
        });
    }
    auto* visible = new QPushButton(tr("Use &visible range"));
    visible->setObjectName(QStringLiteral("useVisibleRange"));
    connect(visible, &QPushButton::clicked, this, &OverviewView::selectVisibleRange);
    auto* all = new QPushButton(tr("Whole record"));
    all->setObjectName(QStringLiteral("selectAll"));
    connect(all, &QPushButton::clicked, this, &OverviewView::selectAll);
    stationary_ = new QPushButton(tr("&Stationary part"));
    stationary_->setObjectName(QStringLiteral("selectStationary"));
    stationary_->setEnabled(false);
    stationary_->setToolTip(tr("The longest part of the record with no disturbed window"));
    connect(stationary_, &QPushButton::clicked, this, &OverviewView::selectStationary);
    // The analysis range on a row of its own: the window stays narrow (1280 and 1024 px).
    auto* range_row = new QHBoxLayout;
    range_row->addWidget(new QLabel(tr("Analyse from")));
    range_row->addWidget(from_);
    range_row->addWidget(new QLabel(tr("to")));
    range_row->addWidget(to_);
    range_row->addWidget(visible);
    range_row->addWidget(all);
    range_row->addWidget(stationary_);
    range_row->addStretch();

    align_ = new QTimer(this);
    align_->setSingleShot(true);
    align_->setInterval(0);
    connect(align_, &QTimer::timeout, this, &OverviewView::alignPlots);

    auto* plots = new QWidget;
    auto* plots_layout = new QVBoxLayout(plots);
    plots_layout->setContentsMargins(0, 0, 0, 0);
    for (Group g : kGroups) {
        plots_[g] = makePlot(g, QStringLiteral("overviewPlot%1").arg(static_cast<int>(g)));
        plots_layout->addWidget(plots_[g]);
        auto& axes = axis_plots_[g];
        for (std::size_t k = 0; k < group_channels(g).size(); ++k) {
            axes.push_back(makePlot(
                g, QStringLiteral("overviewPlot%1Axis%2").arg(static_cast<int>(g)).arg(k)));
            plots_layout->addWidget(axes.back());
        }
    }

    auto* side = new QWidget;
    auto* side_layout = new QVBoxLayout(side);
    side_layout->setContentsMargins(0, 0, 0, 0);
    hist_channel_ = new QComboBox;
    hist_channel_->setObjectName(QStringLiteral("histogramChannel"));
    connect(hist_channel_, &QComboBox::currentIndexChanged, this, &OverviewView::updateHistogram);
    auto* form = new QFormLayout;
    form->addRow(tr("Histogram of"), hist_channel_);
    side_layout->addLayout(form);
    hist_ = new HistogramPlot;
    hist_->setObjectName(QStringLiteral("overviewHistogram"));
    side_layout->addWidget(hist_, 2);
    table_ = new QTableWidget;
    table_->setObjectName(QStringLiteral("statisticsTable"));
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    side_layout->addWidget(table_, 1);

    auto* split = new QSplitter(Qt::Horizontal);
    split->setObjectName(QStringLiteral("overviewSplitter"));
    // The stacked plots scroll below their minimum height instead of holding the window taller
    // than the screen (usable at 1280x720 and 1024x700).
    auto* plots_scroll = new QScrollArea;
    plots_scroll->setWidgetResizable(true);
    plots_scroll->setFrameShape(QFrame::NoFrame);
    plots_scroll->setWidget(plots);
    plots_scroll->setObjectName(QStringLiteral("overviewPlotsScroll"));
    split->addWidget(plots_scroll);
    split->addWidget(side);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    // A scroll area's size hint is small: the plots would start squeezed to nothing.
    plots_scroll->setMinimumWidth(360);
    split->setSizes({900, 600});

    auto* layout = new QVBoxLayout;
    layout->addLayout(top);
    layout->addLayout(range_row);
    layout->addWidget(split, 1);
    set_scrolling_layout(this, layout);  // 1024 px wide: the rows scroll, never clip
}

TimeSeriesPlot* OverviewView::makePlot(Group g, const QString& name) {
    auto* p = new TimeSeriesPlot(group_title(g));
    p->setObjectName(name);
    p->setOffsetsRemoved(offsets_->isChecked());
    connect(p, &TimeSeriesPlot::visibleRangeChanged, this, &OverviewView::syncRange);
    connect(p, &TimeSeriesPlot::rangeDragged, this, &OverviewView::setSelection);
    connect(p->chart(), &QChart::plotAreaChanged, align_, qOverload<>(&QTimer::start));
    p->hide();
    return p;
}

std::vector<TimeSeriesPlot*> OverviewView::timePlots() const {
    std::vector<TimeSeriesPlot*> out;
    for (Group g : kGroups) {
        out.push_back(plots_.at(g));
        for (TimeSeriesPlot* p : axis_plots_.at(g))
            out.push_back(p);
    }
    return out;
}

bool OverviewView::plotPerAxis() const {
    return per_axis_->isChecked();
}

void OverviewView::setPlotPerAxis(bool on) {
    if (per_axis_->isChecked() != on) {
        per_axis_->setChecked(on);  // toggled comes back here
        return;
    }
    // The same span shown before and after: the plots are rebuilt at the whole record.
    std::optional<std::pair<double, double>> shown;
    for (TimeSeriesPlot* p : timePlots())
        if (p->traceCount() > 0) {
            shown = {p->visibleBegin(), p->visibleEnd()};
            break;
        }
    syncing_ = true;
    rebuildPlots();
    syncing_ = false;
    if (shown)
        for (TimeSeriesPlot* p : timePlots())
            if (p->traceCount() > 0) p->setVisibleRange(shown->first, shown->second);
}

Group OverviewView::groupOf(const std::string& channel) const {
    for (Group g : kGroups)
        for (const auto& c : group_channels(g))
            if (c == channel) return g;
    return Group::Gyro;
}

void OverviewView::setSession(std::shared_ptr<const session::Session> s) {
    // A swap is atomic for every plot: no range sync runs while some plots hold the new session
    // and others the old one (each plot's traces also keep their own session alive).
    syncing_ = true;
    for (TimeSeriesPlot* plot : timePlots())
        plot->setTraces({}, 0.0, 1.0);
    session_ = std::move(s);
    report_.reset();
    stationary_->setEnabled(false);
    const double dur = session_ ? session_->duration_s() : 0.0;
    for (auto* spin : {from_, to_}) {
        QSignalBlocker block(spin);
        spin->setRange(0, dur);
    }
    {
        QSignalBlocker b1(from_), b2(to_);
        from_->setValue(0);
        to_->setValue(dur);
    }
    rebuildPlots();
    syncing_ = false;
    hist_channel_->clear();
    hist_->clear();
    table_->clear();
    table_->setRowCount(0);
}

void OverviewView::rebuildPlots() {
    const bool per_axis = per_axis_->isChecked();
    const double t0 = session_ && session_->size() ? session_->time_s.front() : 0.0;
    const double t1 = session_ && session_->size() ? session_->time_s.back() : 1.0;
    for (Group g : kGroups) {
        std::vector<TimeSeriesPlot::Trace> traces;
        const auto names = group_channels(g);
        if (session_) {
            for (std::size_t k = 0; k < names.size(); ++k)
                if (const auto* c = session_->find(names[k])) {
                    traces.push_back({axis_label(names[k]),
                                      Decimator(session_->time_s, c->values.samples()), session_,
                                      0.0, static_cast<int>(k)});
                    // A spilled column's pages back to its file once its pyramid is built: a
                    // zoom reads only the stretch it shows.
                    c->values.drop_resident();
                }
        }
        // Together in the group's plot, or each in its axis' plot (the others emptied: no
        // plot keeps a trace of a session it does not show).
        std::vector<std::vector<TimeSeriesPlot::Trace>> by_axis(axis_plots_[g].size());
        if (per_axis)
            for (auto& t : traces)
                by_axis[static_cast<std::size_t>(t.axis)].push_back(std::move(t));
        TimeSeriesPlot* group = plots_[g];
        group->setVisible(!per_axis && !traces.empty());
        group->setTraces(per_axis ? std::vector<TimeSeriesPlot::Trace>{} : std::move(traces), t0,
                         t1);
        group->setSelection(from_->value(), to_->value());
        for (std::size_t k = 0; k < by_axis.size(); ++k) {
            TimeSeriesPlot* p = axis_plots_[g][k];
            p->setTitle(group_title(g) + QStringLiteral(": ") + axis_label(names[k]));
            p->setVisible(!by_axis[k].empty());
            p->setTraces(std::move(by_axis[k]), t0, t1);
            p->setSelection(from_->value(), to_->value());
        }
    }
    updateUnits();
}

void OverviewView::updateUnits() {
    for (Group g : kGroups) {
        const QString u = units_[g]->currentText();
        plots_[g]->setUnit(u, si_to(g, u));
        for (TimeSeriesPlot* p : axis_plots_[g])
            p->setUnit(u, si_to(g, u));
    }
}

TimeSeriesPlot* OverviewView::plot(Group g) const {
    return plots_.at(g);
}

std::vector<PlotView*> OverviewView::plots() const {
    std::vector<PlotView*> out;
    for (TimeSeriesPlot* p : timePlots())
        if (p->traceCount() > 0) out.push_back(p);
    out.push_back(hist_);
    return out;
}

void OverviewView::alignPlots() {
    // Each area's edges without its inset (what its own labels and legend leave it), then the
    // insets that bring every area to the innermost edges. A second pass changes nothing, so
    // the plotAreaChanged this causes ends here.
    std::vector<TimeSeriesPlot*> shown;
    double left = -INFINITY, right = INFINITY;
    for (TimeSeriesPlot* p : timePlots()) {
        if (!p->isVisible() || p->traceCount() == 0) continue;
        const QRectF a = p->chart()->plotArea();
        if (!a.isValid()) continue;
        shown.push_back(p);
        left = std::max(left, a.left() - p->insetLeft());
        right = std::min(right, a.right() + p->insetRight());
    }
    if (shown.size() < 2 || !(right > left)) return;
    for (TimeSeriesPlot* p : shown) {
        const QRectF a = p->chart()->plotArea();
        const double natural_left = a.left() - p->insetLeft();
        const double natural_right = a.right() + p->insetRight();
        p->setPlotInsets(static_cast<int>(std::lround(left - natural_left)),
                         static_cast<int>(std::lround(natural_right - right)));
    }
}

void OverviewView::syncRange(double t0, double t1) {
    if (syncing_) return;
    syncing_ = true;
    for (TimeSeriesPlot* p : timePlots())
        if (p != sender() && p->traceCount() > 0) p->setVisibleRange(t0, t1);
    syncing_ = false;
}

std::optional<double> OverviewView::selectionBegin() const {
    if (!session_ || from_->value() <= 0.0) return std::nullopt;
    return from_->value();
}

std::optional<double> OverviewView::selectionEnd() const {
    if (!session_ || to_->value() >= to_->maximum()) return std::nullopt;
    return to_->value();
}

void OverviewView::setSelection(double t0, double t1) {
    {
        QSignalBlocker b1(from_), b2(to_);
        from_->setValue(t0);
        to_->setValue(t1);
    }
    for (TimeSeriesPlot* p : timePlots())
        p->setSelection(from_->value(), to_->value());
    emit selectionChanged();
}

void OverviewView::selectVisibleRange() {
    for (TimeSeriesPlot* p : timePlots())
        if (p->traceCount() > 0) {
            setSelection(p->visibleBegin(), p->visibleEnd());
            return;
        }
}

void OverviewView::selectAll() {
    setSelection(0, to_->maximum());
}

void OverviewView::selectStationary() {
    if (!report_ || !report_->stationarity.checked) return;
    const auto& p = report_->stationarity.proposed;
    setSelection(p.begin, p.end);
}

void OverviewView::setReport(std::shared_ptr<const pipeline::AnalysisReport> r) {
    report_ = std::move(r);
    // Where the record is not stationary (the whole session's, whatever range is analysed).
    const bool disturbed =
        report_ && report_->stationarity.checked && !report_->stationarity.stationary;
    stationary_->setEnabled(disturbed);
    stationary_->setToolTip(report_ && !report_->stationarity.text.empty()
                                ? QString::fromStdString(report_->stationarity.text)
                                : tr("The longest part of the record with no disturbed window"));
    const QString keep = hist_channel_->currentText();
    {
        QSignalBlocker block(hist_channel_);
        hist_channel_->clear();
        if (report_)
            for (const auto& c : report_->channels)
                hist_channel_->addItem(QString::fromStdString(c.name));
        const int i = hist_channel_->findText(keep);
        hist_channel_->setCurrentIndex(i >= 0 ? i : 0);
    }
    updateHistogram();
    updateTable();
}

void OverviewView::updateHistogram() {
    if (!report_) return;
    const auto* c = report_->find(hist_channel_->currentText().toStdString());
    if (!c) {
        hist_->clear();
        return;
    }
    const Group g = groupOf(c->name);
    const QString u = units_[g]->currentText();
    hist_->setHistogram(QString::fromStdString(c->name), c->histogram, c->stats, u, si_to(g, u));
}

void OverviewView::updateTable() {
    table_->clear();
    if (!report_) return;
    const QStringList cols = {
        tr("channel"), tr("unit"), tr("count"),  tr("mean"),     tr("std"),
        tr("min"),     tr("max"),  tr("median"), tr("skewness"), tr("excess kurtosis")};
    table_->setColumnCount(static_cast<int>(cols.size()));
    table_->setHorizontalHeaderLabels(cols);
    table_->setRowCount(static_cast<int>(report_->channels.size()));
    int row = 0;
    for (const auto& c : report_->channels) {
        const Group g = groupOf(c.name);
        const bool known = c.quantity != session::Quantity::Other;
        const QString u = known ? units_[g]->currentText() : QString::fromStdString(c.unit);
        const double k = known ? si_to(g, u) : 1.0;
        const auto& s = c.stats;
        const QStringList cells = {QString::fromStdString(c.name),
                                   u,
                                   QString::number(s.count),
                                   num(s.mean * k),
                                   num(s.stddev * k),
                                   num(s.min * k),
                                   num(s.max * k),
                                   num(s.median * k),
                                   num(s.skewness, 4),
                                   num(s.excess_kurtosis, 4)};
        for (int col = 0; col < cells.size(); ++col)
            table_->setItem(row, col, new QTableWidgetItem(cells[col]));
        ++row;
    }
}

}  // namespace imuwb::ui
