#include "histogram_plot.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>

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
    setMinimumHeight(200);
}

void HistogramPlot::clear() {
    bars_->clear();
    normal_->clear();
    chart()->setTitle({});
}

void HistogramPlot::setHistogram(const QString& name, const analysis::Histogram& h,
                                 const analysis::ChannelStats& st, const QString& unit,
                                 double scale) {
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
        x_->setRange(a, b > a ? b : a + 1e-12);
    }
    y_->setRange(0, top * 1.08);
    x_->setTitleText(unit);
    const auto f = [](double v) { return QString::fromStdString(noise::format_number(v, 5)); };
    chart()->setTitle(tr("%1: mean %2, std %3, min %4, max %5 %6 (%7 bins, %8)")
                          .arg(name, f(st.mean * scale), f(st.stddev * std::abs(scale)),
                               f(std::min(st.min * scale, st.max * scale)),
                               f(std::max(st.min * scale, st.max * scale)), unit)
                          .arg(h.bins())
                          .arg(QString::fromLatin1(analysis::to_string(h.rule))));
}

}  // namespace imuwb::ui
