#include "time_series_plot.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QMouseEvent>
#include <QPainter>

#include "display_units.hpp"
#include "imuwb/common/axis_ticks.hpp"
#include "imuwb/noise/units.hpp"
#include "imuwb/render/plot.hpp"

namespace imuwb::ui {

namespace {
constexpr int kMargin = 4;  // the chart's own margin, before any inset
}  // namespace

TimeSeriesPlot::TimeSeriesPlot(const QString& title, QWidget* parent)
    : PlotView(parent), title_(title) {
    setToolTip(
        tr("Drag to zoom, Shift + drag to set the analysis range, Ctrl + drag or the middle "
           "button to pan, right click to see the whole record"));
    auto* c = new QChart;
    c->setTitle(title);
    c->legend()->setAlignment(Qt::AlignRight);
    c->setMargins(QMargins(kMargin, kMargin, kMargin, kMargin));
    x_ = new QValueAxis;
    x_->setTitleText(tr("time (s)"));
    y_ = new QValueAxis;
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);
    adoptChart(c);
    // Dense traces on screen without antialiasing (a few times faster to paint); exports set
    // their own render hints.
    setRenderHint(QPainter::Antialiasing, false);
    // Ticks follow every range change at once: a tick interval left from the previous range
    // (0.5 s of a 4 s file, then a 1 h file) made Qt lay out thousands of labels.
    connect(x_, &QValueAxis::rangeChanged, this,
            [this](double lo, double hi) { apply_ticks(x_, lo, hi, 6); });
    connect(y_, &QValueAxis::rangeChanged, this, [this](double lo, double hi) {
        apply_ticks(y_, lo, hi, tick_target(chart()->plotArea().height(), Qt::Vertical, 5));
    });
    connect(x_, &QValueAxis::rangeChanged, this, &TimeSeriesPlot::onRangeChanged);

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
    clearTraces();
    for (std::size_t i = 0; i < traces_.size(); ++i) {
        const Trace& t = traces_[i];
        auto* s = new QLineSeries;
        s->setName(t.name);
        s->setUseOpenGL(false);
        chart()->addSeries(s);  // then the colour: adding decorates it with the theme's
        s->setColor(render::series_color(t.axis >= 0 ? static_cast<std::size_t>(t.axis) : i));
        s->attachAxis(x_);
        s->attachAxis(y_);
        series_.append(s);
    }
    refreshing_ = false;
    applyOffsets();
    full0_ = t0;
    full1_ = t1 > t0 ? t1 : t0 + 1.0;
    setVisibleRange(full0_, full1_);
    refresh();
}

void TimeSeriesPlot::setTitle(const QString& title) {
    title_ = title;
    chart()->setTitle(title);
}

void TimeSeriesPlot::setPlotInsets(int left, int right) {
    left = std::max(0, left);
    right = std::max(0, right);
    if (left == inset_left_ && right == inset_right_) return;
    inset_left_ = left;
    inset_right_ = right;
    chart()->setMargins(QMargins(kMargin + left, kMargin, kMargin + right, kMargin));
}

void TimeSeriesPlot::setUnit(const QString& unit, double scale) {
    scale_ = scale;
    unit_ = unit;
    y_->setTitleText(unit);
    applyOffsets();
    refresh();
}

void TimeSeriesPlot::setOffsetsRemoved(bool on) {
    offsets_removed_ = on;
    applyOffsets();
    refresh();
}

void TimeSeriesPlot::applyOffsets() {
    for (std::size_t i = 0; i < traces_.size(); ++i) {
        Trace& t = traces_[i];
        const double m = t.data.mean();
        t.offset = offsets_removed_ && std::isfinite(m) ? m : 0.0;
        const QString name = offset_name(t.name, t.offset * scale_, unit_);
        if (auto* s = series_.value(static_cast<qsizetype>(i))) s->setName(name);
    }
    fitLegend();
}

void TimeSeriesPlot::setSelection(double t0, double t1) {
    sel0_ = t0;
    sel1_ = t1;
    viewport()->update();
}

void TimeSeriesPlot::setVisibleRange(double t0, double t1) {
    if (!(t1 > t0)) return;
    // Ticks before the range: Qt lays the axis out inside setRange, with the tick interval it
    // has then (a 0.5 s interval left from a 4 s file on a 1 h range: thousands of labels).
    apply_ticks(x_, t0, t1, 6);
    x_->setRange(t0, t1);
}

void TimeSeriesPlot::resetZoom() {
    setVisibleRange(full0_, full1_);  // not QChart::zoomReset(): that sets the range first
    emit resetRequested();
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
    // The visible range first: it picks the SI prefix (47e-6 T reads 47 uT).
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& tr : traces_) {
        double a = 0, b = 0;
        if (tr.data.range(t0, t1, a, b)) {
            a -= tr.offset;
            b -= tr.offset;
            lo = std::min(lo, std::min(a * scale_, b * scale_));
            hi = std::max(hi, std::max(a * scale_, b * scale_));
        }
    }
    const ticks::Prefix prefix =
        lo <= hi ? ticks::prefix_for(std::max(std::abs(lo), std::abs(hi))) : ticks::Prefix{};
    const double k = scale_ * prefix.factor;
    qsizetype drawn = 0;
    for (std::size_t i = 0; i < traces_.size(); ++i) {
        // Min and max of every pixel column: the extremes are kept, half the points of 4/column.
        QList<QPointF> pts = traces_[i].data.points(t0, t1, pixels, k, true);
        if (const double off = traces_[i].offset * k; off != 0.0)
            for (QPointF& p : pts)
                p.ry() -= off;
        drawn += pts.size();
        setTrace(series_[static_cast<qsizetype>(i)], std::move(pts));
    }
    const QString delta = offsets_removed_ ? QStringLiteral("\u0394 ") : QString();
    y_->setTitleText(unit_.isEmpty()
                         ? QString()
                         : delta + shown_unit(QString::fromStdString(prefix.display) + unit_));
    shown_prefix_ = QString::fromStdString(prefix.display);
    if (lo <= hi) {
        lo *= prefix.factor;
        hi *= prefix.factor;
        const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(std::abs(lo) * 1e-3, 1e-12);
        apply_ticks(y_, lo - pad, hi + pad,
                    tick_target(chart()->plotArea().height(), Qt::Vertical, 5));
        y_->setRange(lo - pad, hi + pad);
    }
    refreshing_ = false;
    return drawn;
}

void TimeSeriesPlot::resizeEvent(QResizeEvent* event) {
    PlotView::resizeEvent(event);
    refresh();
}

double TimeSeriesPlot::timeAt(const QPointF& pos) const {
    const QPointF scene = mapToScene(pos.toPoint());
    const QPointF v = chart()->mapToValue(chart()->mapFromScene(scene));
    return std::clamp(v.x(), full0_, full1_);
}

void TimeSeriesPlot::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier)) {
        drag0_ = timeAt(event->position());
        drag1_ = *drag0_;
        event->accept();
        return;
    }
    PlotView::mousePressEvent(event);
}

void TimeSeriesPlot::mouseMoveEvent(QMouseEvent* event) {
    if (drag0_) {
        drag1_ = timeAt(event->position());
        viewport()->update();
        event->accept();
        return;
    }
    PlotView::mouseMoveEvent(event);
}

void TimeSeriesPlot::mouseReleaseEvent(QMouseEvent* event) {
    if (drag0_ && event->button() == Qt::LeftButton) {
        drag1_ = timeAt(event->position());
        const double a = std::min(*drag0_, drag1_), b = std::max(*drag0_, drag1_);
        drag0_.reset();
        viewport()->update();
        event->accept();
        // A click without a drag is no range.
        if (b - a > 1e-6 * std::max(1.0, full1_ - full0_)) emit rangeDragged(a, b);
        return;
    }
    PlotView::mouseReleaseEvent(event);
}

void TimeSeriesPlot::paintOverlay(QPainter& painter) {
    if (series_.isEmpty()) return;
    const QRectF area = chart()->plotArea();

    if (drag0_) {  // the range being marked
        const double xa = chart()->mapToPosition(QPointF(*drag0_, 0), series_.first()).x();
        const double xb = chart()->mapToPosition(QPointF(drag1_, 0), series_.first()).x();
        QColor c = palette().color(QPalette::Highlight);
        c.setAlpha(70);
        painter.fillRect(
            QRectF(QPointF(std::min(xa, xb), area.top()), QPointF(std::max(xa, xb), area.bottom())),
            c);
    }
    if (!(sel1_ > sel0_)) return;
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
