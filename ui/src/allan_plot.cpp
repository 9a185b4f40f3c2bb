#include "allan_plot.hpp"

#include <QFontMetricsF>

#include "imuwb/common/label_layout.hpp"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPainter>
#include <QToolTip>

#include "display_units.hpp"
#include "imuwb/common/axis_ticks.hpp"
#include "imuwb/noise/units.hpp"
#include "imuwb/render/plot.hpp"

namespace imuwb::ui {

namespace {

QString num(double v, int d = 4) {
    return QString::fromStdString(noise::format_number(v, d));
}

// The power-law noise of an Allan point (SP 1065: S_y(f) ~ f^alpha).
QString noise_type(int alpha, bool known) {
    QString s;
    switch (alpha) {
        case 2:
            s = QStringLiteral("white PM (alpha 2, quantization)");
            break;
        case 1:
            s = QStringLiteral("flicker PM (alpha 1)");
            break;
        case 0:
            s = QStringLiteral("white FM (alpha 0, angle/velocity random walk)");
            break;
        case -1:
            s = QStringLiteral("flicker FM (alpha -1, bias instability)");
            break;
        case -2:
            s = QStringLiteral("random-walk FM (alpha -2, rate random walk)");
            break;
        default:
            s = QStringLiteral("alpha %1").arg(alpha);
    }
    return known ? s : s + QStringLiteral(" (assumed: too few points to identify)");
}

// The fitted value of a term: the weighted fit when resolved, else the slope read-off.
const noise::TermEstimate* best(const noise::NoiseParams& n, noise::Term t) {
    if (n.fit[t].resolved) return &n.fit[t];
    if (n.slope[t].resolved) return &n.slope[t];
    return nullptr;
}

}  // namespace

AllanPlot::AllanPlot(QWidget* parent) : PlotView(parent) {
    setHorizontalOnly(false);
    setRubberBand(QChartView::RectangleRubberBand);
    auto* c = new QChart;
    c->setMargins(QMargins(4, 4, 4, 4));
    x_ = new QLogValueAxis;
    x_->setBase(10);
    x_->setTitleText(tr("tau (s)"));
    x_->setLabelFormat(QStringLiteral("%g"));
    x_->setMinorTickCount(8);
    y_ = new QLogValueAxis;
    y_->setBase(10);
    y_->setLabelFormat(QStringLiteral("%.1e"));
    y_->setMinorTickCount(8);
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(y_, Qt::AlignLeft);
    c->legend()->setAlignment(Qt::AlignRight);
    adoptChart(c);
    setMinimumSize(400, 300);
    connect(this, &PlotView::resetRequested, this, [this] {
        setChannels(
            report_,
            [this] {
                std::vector<const pipeline::ChannelAnalysis*> v;
                for (const auto& cv : curves_)
                    v.push_back(cv.channel);
                return v;
            }(),
            unit_, scale_, chart()->title());
    });
}

int AllanPlot::errorBarCount() const {
    int n = 0;
    for (const auto& c : curves_)
        for (const auto& p : c.channel->allan.points)
            if (p.hi > p.lo && p.lo > 0) ++n;
    return n;
}

// The fit's residual at tau (when the point was fitted): "\nfit: model ..., data / model ...".
QString AllanPlot::residualText(const pipeline::ChannelAnalysis* ch, double tau) const {
    if (!ch->noise || ch->noise->status != Status::Ok) return {};
    for (const auto& r : ch->noise->fit.adequacy.residuals) {
        if (std::abs(r.tau - tau) > 1e-9 * tau) continue;
        return tr("\nfit: model %1 %2, data / model %3 (%4 %: %5 to %6)%7")
            .arg(num(r.model * scale_, 4), unit_, num(r.ratio, 3),
                 num(100.0 * noise::kAdequacyConfidence, 4), num(r.lo, 3), num(r.hi, 3),
                 r.outside() ? tr(", outside") : QString());
    }
    return tr("\nfit: this point was not fitted");
}

QString AllanPlot::pointText(int c, int i) const {
    if (c < 0 || c >= curveCount()) return {};
    const auto& pts = curves_[static_cast<std::size_t>(c)].channel->allan.points;
    if (i < 0 || static_cast<std::size_t>(i) >= pts.size()) return {};
    const auto& p = pts[static_cast<std::size_t>(i)];
    return tr("%1\ntau %2 s (m = %3)\ndeviation %4 %5\ninterval [%6, %7] %5\nn = %8, edf %9\n"
              "noise type: %10")
               .arg(QString::fromStdString(curves_[static_cast<std::size_t>(c)].channel->name),
                    num(p.tau, 6), QString::number(p.m), num(p.dev * scale_, 5), unit_,
                    num(p.lo * scale_), num(p.hi * scale_), QString::number(p.n), num(p.edf, 3))
               .arg(noise_type(p.alpha, p.alpha_known)) +
           residualText(curves_[static_cast<std::size_t>(c)].channel, p.tau);
}

void AllanPlot::setChannels(std::shared_ptr<const pipeline::AnalysisReport> report,
                            std::vector<const pipeline::ChannelAnalysis*> channels,
                            const QString& unit, double scale, const QString& title) {
    report_ = std::move(report);
    chart()->removeAllSeries();
    curves_.clear();
    labels_.clear();
    spans_.clear();
    asymptotes_ = 0;
    periodic_ = 0;
    models_ = 0;
    misfits_.clear();
    unit_ = unit;
    scale_ = std::abs(scale);
    chart()->setTitle(title);
    y_->setTitleText(unit.isEmpty() ? tr("deviation") : tr("deviation (%1)").arg(unit));
    double tlo = INFINITY, thi = -INFINITY, dlo = INFINITY, dhi = -INFINITY;
    int k = 0;
    for (const auto* ch : channels) {
        if (!ch || ch->allan.points.empty()) continue;
        Curve cv{ch, render::series_color(static_cast<std::size_t>(k++)), nullptr};
        auto* line = new QLineSeries;
        line->setName(QString::fromStdString(ch->name));
        line->setPen(QPen(cv.colour, 1.8));
        cv.points = new QScatterSeries;
        cv.points->setMarkerSize(6);
        cv.points->setColor(cv.colour);
        cv.points->setBorderColor(cv.colour);
        QList<QPointF> pts;
        for (const auto& p : ch->allan.points) {
            if (!(p.dev > 0) || !(p.tau > 0)) continue;
            pts.append(QPointF(p.tau, p.dev * scale_));
            tlo = std::min(tlo, p.tau);
            thi = std::max(thi, p.tau);
            dlo = std::min(dlo, (p.lo > 0 ? p.lo : p.dev) * scale_);
            dhi = std::max(dhi, std::max(p.hi, p.dev) * scale_);
        }
        line->replace(pts);
        cv.points->replace(pts);
        chart()->addSeries(line);
        chart()->addSeries(cv.points);
        for (QAbstractSeries* s :
             {static_cast<QAbstractSeries*>(line), static_cast<QAbstractSeries*>(cv.points)}) {
            s->attachAxis(x_);
            s->attachAxis(y_);
        }
        const int index = static_cast<int>(curves_.size());
        connect(cv.points, &QScatterSeries::hovered, this,
                [this, index, series = cv.points](const QPointF& at, bool state) {
                    if (!state) {
                        QToolTip::hideText();
                        return;
                    }
                    const auto& list = series->points();
                    int best_i = 0;
                    double best_d = INFINITY;
                    for (int i = 0; i < list.size(); ++i) {
                        const double d = std::abs(std::log(list[i].x() / at.x()));
                        if (d < best_d) {
                            best_d = d;
                            best_i = i;
                        }
                    }
                    QToolTip::showText(QCursor::pos(), pointText(index, best_i), this);
                });
        for (auto* m : chart()->legend()->markers(cv.points))
            m->setVisible(false);
        curves_.push_back(cv);
    }
    for (const auto& cv : curves_) {
        addModel(cv);
        addAsymptotes(cv, tlo, thi);
    }
    if (tlo < thi) {
        x_->setRange(tlo / 1.5, thi * 1.5);
        y_->setRange(dlo / 2, dhi * 2);
    }
}

void AllanPlot::addUnlisted(QLineSeries* line, const QList<QPointF>& pts) {
    line->replace(pts);
    chart()->addSeries(line);
    line->attachAxis(x_);
    line->attachAxis(y_);
    for (auto* m : chart()->legend()->markers(line))
        m->setVisible(false);
}

void AllanPlot::addModel(const Curve& c) {
    if (!c.channel->noise || c.channel->noise->status != Status::Ok) return;
    const auto& a = c.channel->noise->fit.adequacy;
    if (!a.evaluated || a.residuals.empty()) return;
    QList<QPointF> pts;
    for (const auto& r : a.residuals)
        if (r.model > 0) pts.append(QPointF(r.tau, r.model * scale_));
    auto* line = new QLineSeries;
    line->setName(tr("%1 fitted model").arg(QString::fromStdString(c.channel->name)));
    QColor col = c.colour.darker(160);
    col.setAlpha(160);
    line->setPen(QPen(col, 1.0, Qt::SolidLine));
    addUnlisted(line, pts);
    ++models_;
    for (const auto& f : a.misfits)
        if (!f.below_filter) misfits_.push_back({c.channel->name, f.tau_lo, f.tau_hi});
}

void AllanPlot::addAsymptotes(const Curve& c, double tau_lo, double tau_hi) {
    if (!c.channel->noise || c.channel->noise->status != Status::Ok) return;
    const auto& n = *c.channel->noise;
    using noise::Term;
    struct Def {
        Term term;
        double read_tau;                  // where sigma equals the parameter (or sigma_min)
        double (*sigma)(double, double);  // sigma(tau) from the parameter value
    };
    const Def defs[] = {
        {Term::Quantization, std::sqrt(3.0),
         [](double v, double t) { return std::sqrt(3.0) * v / t; }},
        {Term::RandomWalk, 1.0, [](double v, double t) { return v / std::sqrt(t); }},
        {Term::BiasInstability, 0.0, [](double v, double) { return v * noise::kFlickerFloor; }},
        {Term::RateRandomWalk, 3.0, [](double v, double t) { return v * std::sqrt(t / 3.0); }},
        {Term::RateRamp, std::sqrt(2.0), [](double v, double t) { return v * t / std::sqrt(2.0); }},
    };
    auto* readoff = new QScatterSeries;
    readoff->setName(tr("%1 read-off").arg(QString::fromStdString(c.channel->name)));
    readoff->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
    readoff->setMarkerSize(9);
    readoff->setColor(Qt::transparent);
    readoff->setBorderColor(c.colour.darker(140));
    QList<QPointF> marks;
    const QString axis = QString::fromStdString(c.channel->name);
    for (const Def& d : defs) {
        const auto* e = best(n, d.term);
        if (!e || !(e->value > 0)) continue;
        // Drawn over the tau span it was read from; faded outside it (a term's line continues,
        // but it was not measured there).
        const bool spanned =
            std::isfinite(e->tau_lo) && std::isfinite(e->tau_hi) && e->tau_hi > e->tau_lo;
        const double in_lo = spanned ? std::max(tau_lo, e->tau_lo) : tau_lo;
        const double in_hi = spanned ? std::min(tau_hi, e->tau_hi) : tau_hi;
        auto segment = [&](double a, double b, bool inside) {
            if (!(b > a)) return;
            QList<QPointF> pts;
            const int steps = 24;
            for (int i = 0; i <= steps; ++i) {
                const double t = a * std::pow(b / a, i / static_cast<double>(steps));
                pts.append(QPointF(t, d.sigma(e->value, t) * scale_));
            }
            auto* line = new QLineSeries;
            line->setName(QStringLiteral("%1 %2 = %3 %4%5")
                              .arg(QString::fromLatin1(noise::symbol(d.term)), axis,
                                   num(e->value, 3), shown_unit(QString::fromStdString(e->unit)),
                                   inside ? QString() : tr(" (outside its span)")));
            QColor col = c.colour;
            if (!inside) col.setAlpha(70);
            line->setPen(QPen(col, inside ? 2.0 : 1.0, inside ? Qt::DashLine : Qt::DotLine));
            addUnlisted(line, pts);
            if (inside) spans_.push_back({d.term, c.channel->name, a, b});
        };
        segment(tau_lo, in_lo, false);
        segment(in_lo, in_hi, true);
        segment(in_hi, tau_hi, false);
        ++asymptotes_;
        const double rt = d.term == Term::BiasInstability ? n.tau_at_min : d.read_tau;
        const double rs =
            d.term == Term::BiasInstability ? n.sigma_min * scale_ : d.sigma(e->value, rt) * scale_;
        if (rt >= tau_lo / 1.5 && rt <= tau_hi * 1.5) marks.append(QPointF(rt, rs));
        labels_.push_back(
            {QPointF(rt > 0 ? rt : tau_lo, rs),
             QStringLiteral("%1 %2").arg(QString::fromLatin1(noise::symbol(d.term)), axis),
             c.colour.darker(150)});
    }
    // A sinusoidal disturbance the fit found: its own bump, up to its first null at tau = 1/f
    // (beyond it a pure sinusoid's curve has nulls a real, slightly wandering one does not).
    if (const auto& per = n.fit.periodic; per.found) {
        QList<QPointF> pts;
        const int steps = 96;
        const double t_end = std::min(tau_hi, 0.98 / per.frequency_hz);
        for (int i = 0; i <= steps && t_end > tau_lo; ++i) {
            const double t = tau_lo * std::pow(t_end / tau_lo, i / static_cast<double>(steps));
            const double s = per.amplitude * noise::periodic_dev(per.frequency_hz, t) * scale_;
            if (s > 0) pts.append(QPointF(t, s));
        }
        auto* line = new QLineSeries;
        line->setName(tr("%1 sinusoid %2 Hz").arg(axis, num(per.frequency_hz, 3)));
        line->setPen(QPen(c.colour.darker(120), 1.4, Qt::DashDotLine));
        addUnlisted(line, pts);
        ++periodic_;
        const double top = per.amplitude * noise::periodic_dev(per.frequency_hz, per.tau_peak);
        labels_.push_back({QPointF(per.tau_peak, top * scale_),
                           tr("sin %1 Hz %2").arg(num(per.frequency_hz, 2), axis),
                           c.colour.darker(150)});
    }
    readoff->replace(marks);
    chart()->addSeries(readoff);
    readoff->attachAxis(x_);
    readoff->attachAxis(y_);
}

void AllanPlot::paintMinorLabels(QPainter& painter) {
    // Beside the axis like Qt's own decade labels, in their font, colour and format.
    minor_x_.clear();
    minor_y_.clear();
    const QRectF area = chart()->plotArea();
    painter.save();
    painter.setClipping(false);
    for (QLogValueAxis* axis : {x_, y_}) {
        const ticks::Log t = ticks::logarithmic(axis->min(), axis->max());
        if (!t.label_minor) continue;
        const bool horizontal = axis == x_;
        const QFont font = axis->labelsFont();
        const QFontMetricsF fm(font);
        painter.setFont(font);
        painter.setPen(QPen(axis->labelsBrush(), 1.0));
        for (double v : t.minor) {
            const QString text = QString::asprintf(horizontal ? "%g" : "%.1e", v);
            const QPointF at = chart()->mapToPosition(
                horizontal ? QPointF(v, y_->min()) : QPointF(x_->min(), v), curves_.front().points);
            const double w = fm.horizontalAdvance(text), h = fm.height();
            // Qt puts the labels a tick length (5 px) and a margin beyond the axis line.
            const QRectF r = horizontal ? QRectF(at.x() - w / 2, area.bottom() + 6, w, h)
                                        : QRectF(area.left() - 8 - w, at.y() - h / 2, w, h);
            painter.drawText(r, Qt::AlignCenter, text);
            (horizontal ? minor_x_ : minor_y_).append(text);
        }
    }
    painter.restore();
}

void AllanPlot::paintOverlay(QPainter& painter) {
    if (curves_.empty()) return;
    paintMinorLabels(painter);
    const QRectF area = chart()->plotArea();
    painter.setClipRect(area);
    // Where the fitted model does not explain the curve: a light band over the span, named.
    for (const auto& f : misfits_) {
        const double x0 =
            chart()->mapToPosition(QPointF(f.tau_lo / 1.08, 1.0), curves_.front().points).x();
        const double x1 =
            chart()->mapToPosition(QPointF(f.tau_hi * 1.08, 1.0), curves_.front().points).x();
        QColor band = palette().color(QPalette::Highlight);
        band.setAlpha(40);
        painter.fillRect(QRectF(QPointF(x0, area.top()), QPointF(x1, area.bottom())), band);
    }
    for (const auto& c : curves_) {
        painter.setPen(QPen(c.colour, 1.0));
        for (const auto& p : c.channel->allan.points) {
            if (!(p.hi > p.lo) || !(p.lo > 0)) continue;
            const QPointF a = chart()->mapToPosition(QPointF(p.tau, p.lo * scale_), c.points);
            const QPointF b = chart()->mapToPosition(QPointF(p.tau, p.hi * scale_), c.points);
            painter.drawLine(a, b);
            painter.drawLine(QPointF(a.x() - 3, a.y()), QPointF(a.x() + 3, a.y()));
            painter.drawLine(QPointF(b.x() - 3, b.y()), QPointF(b.x() + 3, b.y()));
        }
    }
    QFont f = painter.font();
    f.setPointSizeF(f.pointSizeF() * 0.85);
    painter.setFont(f);
    // Placed so that no two overlap (common/label_layout.hpp, as the report does).
    const QFontMetricsF fm(f);
    std::vector<labels::Wanted> wanted;
    std::vector<const Label*> shown;
    // The misfit bands' names first, at the top of their bands, then the terms.
    std::vector<Label> band_labels;
    for (const auto& m : misfits_) {
        const double x0 =
            chart()->mapToPosition(QPointF(m.tau_lo / 1.08, 1.0), curves_.front().points).x();
        band_labels.push_back({QPointF(x0, area.top() + fm.height() + 4),
                               tr("model misfit (%1)").arg(QString::fromStdString(m.channel)),
                               palette().color(QPalette::WindowText)});
    }
    for (const auto& l : band_labels) {  // anchors in device coordinates already
        wanted.push_back({l.at.x(), l.at.y(), fm.horizontalAdvance(l.text), fm.height()});
        shown.push_back(&l);
    }
    for (const auto& l : labels_) {
        const QPointF at = chart()->mapToPosition(l.at, curves_.front().points);
        if (!area.contains(at)) continue;
        wanted.push_back({at.x(), at.y(), fm.horizontalAdvance(l.text), fm.height()});
        shown.push_back(&l);
    }
    const auto boxes =
        labels::place(wanted, {area.x(), area.y(), area.width(), area.height()}, 5.0);
    label_rects_.clear();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const QRectF r(boxes[i].x, boxes[i].y, boxes[i].w, boxes[i].h);
        label_rects_.push_back(r);
        painter.setPen(shown[i]->colour);
        painter.drawText(r, Qt::AlignLeft | Qt::AlignVCenter, shown[i]->text);
    }
}

}  // namespace imuwb::ui
