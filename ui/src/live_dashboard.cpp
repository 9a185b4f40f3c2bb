#include "live_dashboard.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>

#include "decimator.hpp"
#include "imuwb/analysis/statistics.hpp"
#include "imuwb/noise/units.hpp"
#include "imuwb/render/plot.hpp"

namespace imuwb::ui {

namespace {

std::size_t first_channel(Group g) {
    return static_cast<std::size_t>(g) * 3;
}

// The window's statistics from the buffer's blocks, as the histogram's title reads them.
analysis::ChannelStats channel_stats(const LiveBuffer::Stats& b) {
    analysis::ChannelStats s;
    s.count = b.count;
    s.mean = b.mean;
    s.stddev = b.stddev;
    s.min = b.min;
    s.max = b.max;
    return s;
}

QString num(double v) {
    return QString::fromStdString(noise::format_number(v, 5));
}

}  // namespace

LiveDashboard::LiveDashboard(QWidget* parent) : QWidget(parent) {
    auto* bar = new QHBoxLayout;
    window_ = new QComboBox;
    window_->setObjectName(QStringLiteral("liveWindow"));
    for (double s : {10.0, 30.0, 60.0, 300.0, 600.0, 1800.0, 3600.0})
        window_->addItem(s < 60 ? tr("%1 s").arg(s) : tr("%1 min").arg(s / 60), s);
    pause_ = new QCheckBox(tr("&Pause"));
    pause_->setObjectName(QStringLiteral("livePause"));
    autoscale_ = new QCheckBox(tr("A&utoscale"));
    autoscale_->setObjectName(QStringLiteral("liveAutoscale"));
    autoscale_->setChecked(true);
    offsets_ = new QCheckBox(tr("&Offsets removed"));
    offsets_->setObjectName(QStringLiteral("liveRemoveOffsets"));
    offsets_->setToolTip(
        tr("Draw each axis about its mean over the window (named in the plot's title), so that the "
           "noise of every axis shows on one scale"));
    offsets_->setChecked(true);
    bar->addWidget(new QLabel(tr("Window")));
    bar->addWidget(window_);
    bar->addWidget(pause_);
    bar->addWidget(autoscale_);
    bar->addWidget(offsets_);
    bar->addStretch();

    auto* grid = new QGridLayout;
    int row = 0;
    for (Group g : {Group::Accel, Group::Gyro, Group::Mag, Group::Attitude}) {
        GroupPlot gp;
        gp.view = new PlotView;
        gp.view->setObjectName(QStringLiteral("livePlot%1").arg(static_cast<int>(g)));
        auto* c = new QChart;
        c->setTitle(group_title(g));
        c->setMargins(QMargins(2, 2, 2, 2));
        c->legend()->setAlignment(Qt::AlignRight);
        gp.x = new QValueAxis;
        gp.x->setTitleText(tr("time (s)"));
        gp.y = new QValueAxis;
        c->addAxis(gp.x, Qt::AlignBottom);
        c->addAxis(gp.y, Qt::AlignLeft);
        const auto names = group_channels(g);
        for (int i = 0; i < 3; ++i) {
            gp.series[i] = new QLineSeries;
            gp.series[i]->setName(axis_label(names[static_cast<std::size_t>(i)]));
            c->addSeries(gp.series[i]);
            gp.series[i]->setColor(render::series_color(static_cast<std::size_t>(i)));
            gp.series[i]->attachAxis(gp.x);
            gp.series[i]->attachAxis(gp.y);
        }
        gp.view->adoptChart(c);
        // A new width may need another flow of the title (which changes only the area's height).
        connect(c, &QChart::plotAreaChanged, this, [this, g] { layoutTitle(g); });
        gp.view->setRenderHint(QPainter::Antialiasing, false);  // dense traces, 30 frames a second
        gp.view->setMinimumHeight(170);  // a title of two lines leaves the time axis its labels
        gp.unit = new QComboBox;
        gp.unit->setObjectName(QStringLiteral("liveUnit%1").arg(static_cast<int>(g)));
        gp.unit->addItems(group_units(g));
        if (g == Group::Gyro) gp.unit->setCurrentText(QStringLiteral("\u00b0/s"));
        if (g == Group::Mag) gp.unit->setCurrentText(QStringLiteral("Gauss"));
        gp.unit->setCurrentIndex(std::max(0, gp.unit->currentIndex()));
        gp.range = new QDoubleSpinBox;
        gp.range->setObjectName(QStringLiteral("liveRange%1").arg(static_cast<int>(g)));
        gp.range->setPrefix(QStringLiteral("± "));
        gp.range->setDecimals(4);
        gp.range->setRange(1e-4, 1e6);
        gp.range->setValue(g == Group::Accel  ? 12
                           : g == Group::Gyro ? 10
                           : g == Group::Mag  ? 1
                                              : 180);
        gp.range->setToolTip(tr("Fixed range (when autoscale is off), in the chosen unit"));
        auto* controls = new QVBoxLayout;
        controls->addWidget(gp.unit);
        controls->addWidget(gp.range);
        controls->addStretch();
        grid->addWidget(gp.view, row, 0);
        grid->addLayout(controls, row, 1);
        plots_[g] = gp;
        ++row;
    }
    auto* plots_widget = new QWidget;
    auto* pl = new QVBoxLayout(plots_widget);
    pl->setContentsMargins(0, 0, 0, 0);
    pl->addLayout(bar);
    pl->addLayout(grid, 1);

    // The histograms and the statistics scroll in their column rather than squeeze below what
    // their labels need (at 1280x720 every tick read "..." and the titles were cut).
    auto* side = new QWidget;
    auto* sl = new QVBoxLayout(side);
    sl->setContentsMargins(0, 0, 0, 0);
    hist_group_ = new QComboBox;
    hist_group_->setObjectName(QStringLiteral("liveHistogramGroup"));
    for (Group g : kGroups)
        hist_group_->addItem(group_title(g), static_cast<int>(g));
    sl->addWidget(hist_group_);
    for (int i = 0; i < 3; ++i) {
        hist_[i] = new HistogramPlot;
        hist_[i]->setObjectName(QStringLiteral("liveHistogram%1").arg(i));
        hist_[i]->setCompact(true);
        hist_[i]->setMinimumHeight(210);
        sl->addWidget(hist_[i], 1);
    }
    table_ = new QTableWidget(static_cast<int>(LiveBuffer::kChannels), 6);
    table_->setObjectName(QStringLiteral("liveStatistics"));
    table_->setHorizontalHeaderLabels(
        {tr("channel"), tr("unit"), tr("mean"), tr("std"), tr("min"), tr("max")});
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->verticalHeader()->hide();
    table_->setMinimumHeight(260);
    sl->addWidget(table_, 1);
    auto* side_scroll = new QScrollArea;
    side_scroll->setObjectName(QStringLiteral("liveSideScroll"));
    side_scroll->setWidgetResizable(true);
    side_scroll->setFrameShape(QFrame::NoFrame);
    side_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    side_scroll->setWidget(side);
    side_scroll->setMinimumWidth(280);

    auto* split = new QSplitter(Qt::Horizontal);
    split->setObjectName(QStringLiteral("liveDashboardSplitter"));
    split->addWidget(plots_widget);
    split->addWidget(side_scroll);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    split->setSizes({600, 360});
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);
}

double LiveDashboard::windowSeconds() const {
    return window_->currentData().toDouble();
}

void LiveDashboard::setWindowSeconds(double s) {
    const int i = window_->findData(s);
    if (i >= 0) window_->setCurrentIndex(i);
}

bool LiveDashboard::offsetsRemoved() const {
    return offsets_->isChecked();
}

void LiveDashboard::updateOffsets(const std::array<LiveBuffer::Stats, LiveBuffer::kChannels>& st) {
    for (auto& [g, gp] : plots_) {
        const auto names = group_channels(g);
        const QString unit = gp.unit->currentText();
        const double k = scale(g);
        QStringList means;
        for (std::size_t i = 0; i < 3; ++i) {
            double off = 0.0;
            if (offsets_->isChecked())
                if (const auto& s = st[first_channel(g) + i]; s.count > 0) off = s.mean;
            gp.offset[i] = off;
            if (off != 0.0) means.append(offset_name(axis_label(names[i]), off * k, unit));
        }
        if (means != gp.means) {
            gp.means = std::move(means);
            layoutTitle(g);
        }
    }
}

void LiveDashboard::layoutTitle(Group g) {
    const auto it = plots_.find(g);
    if (it == plots_.end()) return;  // still being built
    GroupPlot& gp = it->second;
    QStringList parts = gp.means;
    QString title = group_title(g);
    if (!parts.isEmpty()) {
        parts.front() = title + QStringLiteral(": ") + parts.front();
        title = reflow_title(parts, gp.view->chart()->titleFont(), title_room(*gp.view->chart()));
    }
    if (gp.view->chart()->title() != title) gp.view->chart()->setTitle(title);
}

bool LiveDashboard::paused() const {
    return pause_->isChecked();
}
void LiveDashboard::setPaused(bool p) {
    pause_->setChecked(p);
}

std::vector<PlotView*> LiveDashboard::plots() const {
    std::vector<PlotView*> out;
    for (const auto& [g, gp] : plots_)
        out.push_back(gp.view);
    for (auto* h : hist_)
        out.push_back(h);
    return out;
}

double LiveDashboard::scale(Group g) const {
    return si_to(g, plots_.at(g).unit->currentText());
}

qsizetype LiveDashboard::render(const LiveBuffer& buffer) {
    if (paused() || buffer.size() == 0) return 0;
    continueHistogram(buffer, false);
    const double t1 = std::max(buffer.latest(), 1e-3);
    const double t0 = t1 - windowSeconds();
    qsizetype drawn = 0;
    for (auto& [g, gp] : plots_) {
        const double k = scale(g);
        const int pixels = std::max(50, static_cast<int>(gp.view->chart()->plotArea().width()));
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < 3; ++i) {
            QList<QPointF> pts =
                buffer.points(first_channel(g) + static_cast<std::size_t>(i), t0, t1, pixels, k);
            if (const double off = gp.offset[i] * k; off != 0.0)
                for (QPointF& p : pts)
                    p.ry() -= off;
            for (const QPointF& p : pts) {
                lo = std::min(lo, p.y());
                hi = std::max(hi, p.y());
            }
            drawn += pts.size();
            gp.view->setTrace(gp.series[i], std::move(pts));
        }
        // Round ticks by the shared rules, set before each range (Qt lays the axis out in it).
        const double x0 = std::max(0.0, t0), x1 = std::max(t1, windowSeconds());
        const QRectF area = gp.view->chart()->plotArea();
        apply_ticks(gp.x, x0, x1, tick_target(area.width(), Qt::Horizontal, 6));
        gp.x->setRange(x0, x1);
        double y0 = -gp.range->value(), y1 = gp.range->value();
        if (autoscale_->isChecked()) {
            if (!(lo <= hi)) continue;
            const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(std::abs(hi) * 0.01, 1e-9);
            y0 = lo - pad;
            y1 = hi + pad;
        }
        apply_ticks(gp.y, y0, y1, tick_target(area.height(), Qt::Vertical, 5));
        gp.y->setRange(y0, y1);
    }
    return drawn;
}

void LiveDashboard::continueHistogram(const LiveBuffer& buffer, bool all) {
    if (job_.part < 0) return;
    // Samples trimmed from the front while the job ran are gone (the buffer holds more than
    // the window, so only a changed window or a cleared buffer does that): start where it is.
    const std::uint64_t first = buffer.firstIndex();
    if (job_.end > first + buffer.size() || buffer.total() < job_.end) {
        job_.part = -1;  // cleared under it: the next round starts afresh
        return;
    }
    job_.next = std::max(job_.next, first);
    const std::uint64_t stop =
        all ? job_.end : std::min<std::uint64_t>(job_.end, job_.next + kBinPerTick);
    const auto values = buffer.channel(job_.channel)
                            .subspan(static_cast<std::size_t>(job_.next - first),
                                     static_cast<std::size_t>(stop - job_.next));
    if (job_.binner->valid()) job_.binner->add(values);
    job_.next = stop;
    if (job_.next < job_.end) return;
    const int part = job_.part;
    job_.part = -1;
    if (job_.binner->valid())
        hist_[part]->setHistogram(job_.name, job_.binner->finish(), job_.stats, job_.unit,
                                  job_.scale);
    else {  // one value only: make_histogram's single bin
        analysis::HistogramOptions ho;
        ho.bins = 40;
        const auto v = buffer.since(job_.channel, buffer.latest() - windowSeconds());
        hist_[part]->setHistogram(job_.name, analysis::make_histogram(v, ho), job_.stats, job_.unit,
                                  job_.scale);
    }
}

void LiveDashboard::updateStatistics(const LiveBuffer& buffer, int part) {
    if (paused() || buffer.size() == 0) return;
    const double t0 = buffer.latest() - windowSeconds();
    if (part < 3) {
        // One histogram at a time: while one is still binning (a long window), this turn is
        // skipped, so that a frame never bins more than kBinPerTick samples.
        if (job_.part >= 0) return;
        const Group g = static_cast<Group>(hist_group_->currentData().toInt());
        const std::size_t c = first_channel(g) + static_cast<std::size_t>(part);
        const auto st = channel_stats(buffer.stats(c, t0));
        if (st.count == 0) {
            hist_[part]->clear();
            return;
        }
        // The window as it is now: its samples, range and moments, binned over the next ticks.
        job_ = HistogramJob{};
        job_.part = part;
        job_.channel = c;
        job_.end = buffer.firstIndex() + buffer.size();
        job_.next = job_.end - buffer.since(c, t0).size();
        job_.stats = st;
        job_.binner.emplace(40, st);
        job_.name = QString::fromStdString(group_channels(g)[static_cast<std::size_t>(part)]);
        job_.unit = plots_.at(g).unit->currentText();
        job_.scale = scale(g);
        continueHistogram(buffer, false);
        return;
    }
    // Every channel's window once: for the offsets and for the table.
    std::array<LiveBuffer::Stats, LiveBuffer::kChannels> all;
    for (std::size_t c = 0; c < all.size(); ++c)
        all[c] = buffer.stats(c, t0);
    updateOffsets(all);
    int row = 0;
    for (Group g : kGroups) {
        const auto names = group_channels(g);
        const QString unit = plots_.at(g).unit->currentText();
        const double k = scale(g);
        for (int i = 0; i < 3; ++i) {
            const auto& st = all[first_channel(g) + static_cast<std::size_t>(i)];
            const QStringList cells = {QString::fromStdString(names[static_cast<std::size_t>(i)]),
                                       unit,
                                       num(st.mean * k),
                                       num(st.stddev * k),
                                       num(st.min * k),
                                       num(st.max * k)};
            for (int c = 0; c < cells.size(); ++c) {
                auto* item = table_->item(row, c);
                if (!item) table_->setItem(row, c, item = new QTableWidgetItem);
                if (item->text() != cells[c]) item->setText(cells[c]);
            }
            ++row;
        }
    }
}

}  // namespace imuwb::ui
