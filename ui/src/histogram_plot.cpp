#include "histogram_plot.hpp"

#include "imuwb/common/axis_ticks.hpp"
#include "time_series_plot.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QFontMetricsF>
#include <QLegend>

#include "display_units.hpp"
#include "imuwb/noise/units.hpp"

namespace imuwb::ui {

HistogramPlot::HistogramPlot(QWidget* parent) : PlotView(parent) {
    auto* c = new QChart;
    c->setMargins(QMargins(4, 4, 4, 4));
    bars_ = new QLineSeries;
    bars_->setName(tr("count"));
    normal_ = new QLineSeries;
    normal_->setName(tr("normal fit"));
    normal_->setPen(QPen(QColor(220, 60, 40), 2.0));
    c->addSeries(bars_);
    c->addSeries(normal_);
    x_ = new QValueAxis;
    y_ = new QValueAxis;
    y_->setTitleText(tr("samples per bin"));
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);
    for (auto* s : {bars_, normal_}) {
        s->attachAxis(x_);
        s->attachAxis(y_);
    }
    c->legend()->setAlignment(Qt::AlignBottom);
    adoptChart(c);
    connect(c, &QChart::plotAreaChanged, this, &HistogramPlot::fitAxisTitle);
    setMinimumHeight(200);
}

void HistogramPlot::clear() {
    bars_->clear();
    normal_->clear();
    title_parts_.clear();
    chart()->setTitle({});
}

void HistogramPlot::setCompact(bool on) {
    compact_ = on;
    chart()->legend()->setVisible(!on);
    y_->setTitleVisible(!on);
    setToolTip(on ? tr("Samples per bin (outline) and the fitted normal curve (red)") : QString());
}

void HistogramPlot::resizeEvent(QResizeEvent* event) {
    PlotView::resizeEvent(event);
    layoutTitle();
}

void HistogramPlot::layoutTitle() {
    chart()->setTitle(reflow_title(title_parts_, chart()->titleFont(), title_room(*chart())));
}

void HistogramPlot::fitAxisTitle(const QRectF& area) {
    // The vertical axis title only where the plot area's height holds it (a short histogram
    // beside stacked plots at 1024x700 cut "samples per bin" to "samples per ..."). Showing or
    // hiding it changes the area's width, not its height: no loop.
    const QFontMetricsF fm(y_->titleFont());
    constexpr double kTitleSlack = 24;  // Qt leaves the title less than the whole axis
    const bool fits = fm.horizontalAdvance(y_->titleText()) + kTitleSlack <= area.height();
    if (y_->isTitleVisible() != (!compact_ && fits)) y_->setTitleVisible(!compact_ && fits);
}

void HistogramPlot::setHistogram(const QString& name, const analysis::Histogram& h,
                                 const analysis::ChannelStats& st, const QString& unit_in,
                                 double scale_in) {
    // The SI prefix of the value range (47e-6 T reads 47 uT); counts are whole numbers.
    const double span =
        h.bins() > 0 ? std::max(std::abs(h.edge(0)), std::abs(h.edge(h.bins()))) : 0.0;
    const ticks::Prefix prefix = ticks::prefix_for(span * std::abs(scale_in));
    const double scale = scale_in * prefix.factor;
    const QString unit = shown_unit(QString::fromStdString(prefix.display) + unit_in);
    QList<QPointF> bars, curve;
    double top = 1.0;
    bars.reserve(static_cast<qsizetype>(h.bins()) * 2 + 2);
    if (h.bins() > 0) bars.append(QPointF(h.edge(0) * scale, 0));
    for (std::size_t i = 0; i < h.bins(); ++i) {
        const double c = static_cast<double>(h.counts[i]);
        bars.append(QPointF(h.edge(i) * scale, c));
        bars.append(QPointF(h.edge(i + 1) * scale, c));
        top = std::max(top, c);
        if (i < h.normal_expected.size()) {
            curve.append(QPointF(h.centre(i) * scale, h.normal_expected[i]));
            top = std::max(top, h.normal_expected[i]);
        }
    }
    if (h.bins() > 0) bars.append(QPointF(h.edge(h.bins()) * scale, 0));
    bars_->replace(bars);
    normal_->replace(curve);
    if (h.bins() > 0) {
        double a = h.edge(0) * scale, b = h.edge(h.bins()) * scale;
        if (a > b) std::swap(a, b);
        // Snapped to round ticks, fixed count: no dynamic ticks to outlive a zoom.
        const ticks::Linear t = ticks::linear(a, b > a ? b : a + 1e-12, 5);
        if (!t.values.empty()) {
            a = std::min(a, std::floor(a / t.step + 1e-9) * t.step);
            b = std::max(b, std::ceil(b / t.step - 1e-9) * t.step);
            x_->setTickType(QValueAxis::TicksFixed);
            x_->setTickCount(static_cast<int>(std::llround((b - a) / t.step)) + 1);
            x_->setLabelFormat(QString::fromStdString(ticks::label_format(t)));
        }
        x_->setRange(a, b > a ? b : a + 1e-12);
    }
    {
        // Counts: whole, round steps, the top snapped to a tick.
        ticks::Linear t = ticks::linear(0, std::max(4.0, top * 1.08), 4);
        const double step = std::max(1.0, t.step);
        const double y1 = std::ceil(std::max(4.0, top * 1.08) / step - 1e-9) * step;
        y_->setTickType(QValueAxis::TicksFixed);
        y_->setTickCount(static_cast<int>(std::llround(y1 / step)) + 1);
        y_->setLabelFormat(QStringLiteral("%.0f"));
        y_->setRange(0, y1);
    }
    x_->setTitleText(unit);
    const auto f = [](double v) { return QString::fromStdString(noise::format_number(v, 5)); };
    title_parts_ = {
        tr("%1 (%2)").arg(name, unit),
        tr("mean %1").arg(f(st.mean * scale)),
        tr("std %1").arg(f(st.stddev * std::abs(scale))),
        tr("min %1").arg(f(std::min(st.min * scale, st.max * scale))),
        tr("max %1").arg(f(std::max(st.min * scale, st.max * scale))),
        tr("%1 bins (%2)").arg(h.bins()).arg(QString::fromLatin1(analysis::to_string(h.rule)))};
    layoutTitle();
}

}  // namespace imuwb::ui
