#include "time_series_plot.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QPainter>

namespace imuwb::ui {

TimeSeriesPlot::TimeSeriesPlot(const QString& title, QWidget* parent)
    : PlotView(parent), title_(title) {
    auto* c = new QChart;
    c->setTitle(title);
    c->legend()->setAlignment(Qt::AlignRight);
    c->setMargins(QMargins(4, 4, 4, 4));
    x_ = new QValueAxis;
    x_->setTitleText(tr("time (s)"));
    y_ = new QValueAxis;
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);
    adoptChart(c);
    // Dense traces on screen without antialiasing (a few times faster to paint); exports set
    // their own render hints.
    setRenderHint(QPainter::Antialiasing, false);
    connect(x_, &QValueAxis::rangeChanged, this, &TimeSeriesPlot::onRangeChanged);
    connect(this, &PlotView::resetRequested, this, [this] { setVisibleRange(full0_, full1_); });
    setMinimumHeight(160);
}

void TimeSeriesPlot::setTraces(std::vector<Trace> traces, double t0, double t1) {
    for (QLineSeries* s : series_) {
        chart()->removeSeries(s);
        delete s;
    }
    series_.clear();
    refreshing_ = true;  // attachAxis emits rangeChanged before the series list is complete
    traces_ = std::move(traces);
    for (const Trace& t : traces_) {
        auto* s = new QLineSeries;
        s->setName(t.name);
        s->setUseOpenGL(false);
        chart()->addSeries(s);
        s->attachAxis(x_);
        s->attachAxis(y_);
        series_.append(s);
    }
    refreshing_ = false;
    full0_ = t0;
    full1_ = t1 > t0 ? t1 : t0 + 1.0;
    setVisibleRange(full0_, full1_);
    refresh();
}

void TimeSeriesPlot::setUnit(const QString& unit, double scale) {
    scale_ = scale;
    y_->setTitleText(unit);
    refresh();
}

void TimeSeriesPlot::setSelection(double t0, double t1) {
    sel0_ = t0;
    sel1_ = t1;
    viewport()->update();
}

void TimeSeriesPlot::setVisibleRange(double t0, double t1) {
    if (!(t1 > t0)) return;
    x_->setRange(t0, t1);
}

void TimeSeriesPlot::onRangeChanged(double t0, double t1) {
    if (refreshing_) return;
    refresh();
    emit visibleRangeChanged(t0, t1);
}

qsizetype TimeSeriesPlot::refresh() {
    if (refreshing_ || series_.size() != static_cast<qsizetype>(traces_.size())) return 0;
    refreshing_ = true;
    const double t0 = x_->min(), t1 = x_->max();
    const int pixels = std::max(50, static_cast<int>(chart()->plotArea().width()));
    double lo = INFINITY, hi = -INFINITY;
    qsizetype drawn = 0;
    for (std::size_t i = 0; i < traces_.size(); ++i) {
        // Min and max of every pixel column: the extremes are kept, half the points of 4/column.
        QList<QPointF> pts = traces_[i].data.points(t0, t1, pixels, scale_, true);
        double a = 0, b = 0;
        if (traces_[i].data.range(t0, t1, a, b)) {
            lo = std::min(lo, std::min(a * scale_, b * scale_));
            hi = std::max(hi, std::max(a * scale_, b * scale_));
        }
        drawn += pts.size();
        series_[static_cast<qsizetype>(i)]->replace(pts);
    }
    if (lo <= hi) {
        const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(std::abs(lo) * 1e-3, 1e-12);
        y_->setRange(lo - pad, hi + pad);
    }
    refreshing_ = false;
    return drawn;
}

void TimeSeriesPlot::resizeEvent(QResizeEvent* event) {
    PlotView::resizeEvent(event);
    refresh();
}

void TimeSeriesPlot::paintOverlay(QPainter& painter) {
    if (!(sel1_ > sel0_) || series_.isEmpty()) return;
    const QRectF area = chart()->plotArea();
    const double xa = chart()->mapToPosition(QPointF(sel0_, 0), series_.first()).x();
    const double xb = chart()->mapToPosition(QPointF(sel1_, 0), series_.first()).x();
    QRectF band(QPointF(std::max(area.left(), xa), area.top()),
                QPointF(std::min(area.right(), xb), area.bottom()));
    if (band.width() <= 0) return;
    QColor c = palette().color(QPalette::Highlight);
    c.setAlpha(40);
    painter.fillRect(band, c);
    c.setAlpha(160);
    painter.setPen(QPen(c, 1.0));
    painter.drawLine(band.topLeft(), band.bottomLeft());
    painter.drawLine(band.topRight(), band.bottomRight());
}

}  // namespace imuwb::ui
