#include "plot_view.hpp"

#include <QFontMetricsF>
#include <QLegendMarker>

#include <algorithm>

#include "imuwb/common/axis_ticks.hpp"

#include <QAbstractAxis>
#include <QChart>
#include <QFileInfo>
#include <QGraphicsLayout>
#include <QImage>
#include <QKeyEvent>
#include <QLegend>
#include <QMouseEvent>
#include <QPainter>
#include <QPdfWriter>
#include <QPolygonF>
#include <QSvgGenerator>
#include <QWheelEvent>
#include <QXYSeries>

namespace imuwb::ui {

PlotView::PlotView(QWidget* parent) : QChartView(parent) {
    setRenderHint(QPainter::Antialiasing);
    setRubberBand(QChartView::HorizontalRubberBand);
    setFocusPolicy(Qt::StrongFocus);
}

void PlotView::adoptChart(QChart* c) {
    QChart* old = chart();
    if (old == c) return;
    setChart(c);
    delete old;
    applyPalette();
}

void PlotView::applyPalette() {
    QChart* c = chart();
    if (!c) return;
    const QPalette p = palette();
    const QColor back = p.color(QPalette::Base), fore = p.color(QPalette::WindowText);
    // Opaque mixes of the two, not translucent lines: blending every grid line cost a third of a
    // redraw (zoom benchmark).
    const auto mix = [&](double f) {
        return QColor::fromRgbF(back.redF() + f * (fore.redF() - back.redF()),
                                back.greenF() + f * (fore.greenF() - back.greenF()),
                                back.blueF() + f * (fore.blueF() - back.blueF()));
    };
    const QColor grid = mix(0.18), minor = mix(0.07), line = mix(0.55);
    c->setBackgroundBrush(back);
    c->setTitleBrush(fore);
    c->legend()->setLabelColor(fore);
    for (QAbstractAxis* a : c->axes()) {
        a->setLabelsColor(fore);
        a->setTitleBrush(fore);
        // Cosmetic 1 px pens: an antialiased plot strokes a plain pen's every line.
        for (auto [colour, set] : {std::pair{grid, &QAbstractAxis::setGridLinePen},
                                   std::pair{minor, &QAbstractAxis::setMinorGridLinePen},
                                   std::pair{line, &QAbstractAxis::setLinePen}}) {
            QPen pen(colour, 1.0);
            pen.setCosmetic(true);
            (a->*set)(pen);
        }
    }
    setBackgroundBrush(p.color(QPalette::Window));
}

void PlotView::resizeEvent(QResizeEvent* event) {
    QChartView::resizeEvent(event);
    fitLegend();
}

void PlotView::fitLegend() {
    QChart* c = chart();
    if (!c || !c->legend()->isVisible()) return;
    QLegend* legend = c->legend();
    if (!(legend->alignment() & (Qt::AlignLeft | Qt::AlignRight))) return;
    QFont font = legend->font();
    if (legend_points_ <= 0) legend_points_ = font.pointSizeF();
    if (legend_points_ <= 0) return;      // a pixel-sized font: left alone
    constexpr double kLegendShare = 0.4;  // Qt Charts' cap on a side legend's width
    constexpr double kMinPoints = 6.5;
    const double room = kLegendShare * width();
    double pts = legend_points_;
    for (; pts > kMinPoints; pts -= 0.5) {
        font.setPointSizeF(pts);
        const QFontMetricsF fm(font);
        double need = 0;
        for (const QLegendMarker* m : legend->markers())
            if (m->isVisible())  // the marker square, its spacing and the legend margins
                need = std::max(need, fm.horizontalAdvance(m->label()) + 2.0 * fm.height() + 40);
        if (need <= room) break;
    }
    font.setPointSizeF(std::max(pts, kMinPoints));
    if (font != legend->font()) legend->setFont(font);
}

void PlotView::changeEvent(QEvent* event) {
    QChartView::changeEvent(event);
    if (event->type() == QEvent::PaletteChange) applyPalette();
}

void PlotView::resetZoom() {
    chart()->zoomReset();
    emit resetRequested();
}

void PlotView::zoomBy(double factor) {
    const QRectF area = chart()->plotArea();
    QRectF r = area;
    r.setWidth(area.width() / factor);
    if (!horizontal_only_) r.setHeight(area.height() / factor);
    r.moveCenter(area.center());
    chart()->zoomIn(r);
}

void PlotView::panBy(double fraction) {
    chart()->scroll(chart()->plotArea().width() * fraction, 0);
}

void PlotView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0.0) return;
    const QRectF area = chart()->plotArea();
    const QPointF at = chart()->mapFromScene(mapToScene(event->position().toPoint()));
    const double factor = steps > 0 ? 1.25 : 0.8;
    QRectF r = area;
    const double w = area.width() / factor;
    r.setLeft(at.x() - (at.x() - area.left()) / factor);
    r.setWidth(w);
    if (!horizontal_only_) {
        r.setTop(at.y() - (at.y() - area.top()) / factor);
        r.setHeight(area.height() / factor);
    }
    chart()->zoomIn(r);
    event->accept();
}

void PlotView::keyPressEvent(QKeyEvent* event) {
    switch (event->key()) {
        case Qt::Key_Plus:
        case Qt::Key_Equal:
            zoomBy(1.5);
            break;
        case Qt::Key_Minus:
            zoomBy(1.0 / 1.5);
            break;
        case Qt::Key_Left:
            panBy(-0.1);
            break;
        case Qt::Key_Right:
            panBy(0.1);
            break;
        case Qt::Key_Up:
            if (!horizontal_only_) chart()->scroll(0, chart()->plotArea().height() * 0.1);
            break;
        case Qt::Key_Down:
            if (!horizontal_only_) chart()->scroll(0, -chart()->plotArea().height() * 0.1);
            break;
        case Qt::Key_Home:
        case Qt::Key_0:
            resetZoom();
            break;
        default:
            QChartView::keyPressEvent(event);
            return;
    }
    event->accept();
}

void PlotView::mousePressEvent(QMouseEvent* event) {
    // Middle button, or Ctrl + left, pans; the left button draws the zoom rubber band.
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier))) {
        panning_ = true;
        last_pos_ = event->pos();
        event->accept();
        return;
    }
    if (event->button() == Qt::RightButton) {
        resetZoom();
        event->accept();
        return;
    }
    QChartView::mousePressEvent(event);
}

void PlotView::mouseMoveEvent(QMouseEvent* event) {
    if (panning_) {
        const QPoint d = event->pos() - last_pos_;
        last_pos_ = event->pos();
        chart()->scroll(-d.x(), horizontal_only_ ? 0 : d.y());
        event->accept();
        return;
    }
    QChartView::mouseMoveEvent(event);
}

void PlotView::mouseReleaseEvent(QMouseEvent* event) {
    if (panning_) {
        panning_ = false;
        event->accept();
        return;
    }
    if (event->button() == Qt::RightButton) {  // QChartView would zoom out; we reset instead
        event->accept();
        return;
    }
    QChartView::mouseReleaseEvent(event);
}

void PlotView::drawForeground(QPainter* painter, const QRectF& rect) {
    QChartView::drawForeground(painter, rect);
    painter->save();
    paintTraces(*painter);
    painter->restore();
    painter->save();
    paintOverlay(*painter);
    painter->restore();
}

void PlotView::setTrace(QAbstractSeries* series, QList<QPointF> points) {
    for (DrawnTrace& t : traces_)
        if (t.series == series) {
            t.points = std::move(points);
            viewport()->update();
            return;
        }
    traces_.push_back({series, std::move(points)});
    viewport()->update();
}

const QList<QPointF>& PlotView::tracePoints(const QAbstractSeries* series) const {
    static const QList<QPointF> none;
    for (const DrawnTrace& t : traces_)
        if (t.series == series) return t.points;
    return none;
}

void PlotView::paintTraces(QPainter& painter) {
    if (traces_.empty() || !chart()) return;
    const QRectF area = chart()->plotArea();
    painter.setClipRect(area);
    QPolygonF line;
    for (const DrawnTrace& t : traces_) {
        const auto* xy = qobject_cast<const QXYSeries*>(t.series);
        if (!xy || !xy->isVisible() || t.points.isEmpty()) continue;
        const auto xs = chart()->axes(Qt::Horizontal, t.series);
        const auto ys = chart()->axes(Qt::Vertical, t.series);
        const auto* x = xs.isEmpty() ? nullptr : qobject_cast<const QValueAxis*>(xs.front());
        const auto* y = ys.isEmpty() ? nullptr : qobject_cast<const QValueAxis*>(ys.front());
        if (!x || !y || !(x->max() > x->min()) || !(y->max() > y->min())) continue;
        const double x0 = x->min(), y0 = y->min();
        const double sx = area.width() / (x->max() - x0), sy = area.height() / (y->max() - y0);
        line.resize(t.points.size());
        for (qsizetype k = 0; k < t.points.size(); ++k)
            line[k] = QPointF(area.left() + (t.points[k].x() - x0) * sx,
                              area.bottom() - (t.points[k].y() - y0) * sy);
        QPen pen(xy->color(), 1.0);
        pen.setCosmetic(true);
        painter.setPen(pen);
        painter.drawPolyline(line);
    }
}

QString reflow_title(const QStringList& parts, const QFont& font, double room, int* lines_out) {
    const QFontMetricsF fm(font);
    QStringList lines;
    for (const QString& part : parts) {
        const QString joined = lines.isEmpty() ? part : lines.back() + QStringLiteral(", ") + part;
        if (!lines.isEmpty() && fm.horizontalAdvance(joined) <= room)
            lines.back() = joined;
        else
            lines.append(part);
    }
    if (lines_out) *lines_out = static_cast<int>(lines.size());
    return lines.join(QStringLiteral("<br>"));
}

double title_room(const QChart& chart) {
    qreal l = 0, t = 0, r = 0, b = 0;
    if (const QGraphicsLayout* layout = chart.layout()) layout->getContentsMargins(&l, &t, &r, &b);
    const QMargins m = chart.margins();
    // A few pixels besides: the title's own rounding of its text width.
    return std::max(60.0, chart.size().width() - l - r - m.left() - m.right() - 6.0);
}

void apply_ticks(QValueAxis* axis, double lo, double hi, int target) {
    // Round numbers (1, 2, 5 x 10^k) with just the decimals they need: the shared tick rules.
    const ticks::Linear t = ticks::linear(lo, hi, target);
    if (t.values.empty() || t.values.size() > 50) {
        axis->setTickType(QValueAxis::TicksFixed);  // never thousands of labels
        return;
    }
    axis->setTickType(QValueAxis::TicksDynamic);
    // Qt places the ticks by adding the interval to the first one, so the zero tick can come out
    // as -1e-17, which its printf format shows as "-0.0". Anchored a hair (1e-6 of a step, far
    // below a pixel) above the round values, every tick near zero lands on the positive side.
    axis->setTickAnchor(t.first + t.step * 1e-6);
    axis->setTickInterval(t.step);
    axis->setLabelFormat(QString::fromStdString(ticks::label_format(t)));
}

int tick_target(double pixels, Qt::Orientation o, int most) {
    const double per = o == Qt::Vertical ? 30.0 : 90.0;
    return std::clamp(static_cast<int>(pixels / per), 3, std::max(3, most));
}

QString save_png(QChartView& view, const QString& path, QSize size) {
    if (!size.isValid() || size.isEmpty()) size = view.size() * 2;
    QImage image(size, QImage::Format_ARGB32);
    image.fill(view.palette().color(QPalette::Window));
    {
        QPainter p(&image);
        p.setRenderHint(QPainter::Antialiasing);
        view.render(&p, QRectF(QPointF(0, 0), QSizeF(size)), view.viewport()->rect());
    }
    if (!image.save(path, "PNG")) return QObject::tr("%1: could not write the PNG file").arg(path);
    return {};
}

QString save_svg(QChartView& view, const QString& path) {
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(view.size());
    svg.setViewBox(QRect(QPoint(0, 0), view.size()));
    svg.setTitle(view.chart()->title().isEmpty() ? QStringLiteral("IMU Workbench plot")
                                                 : view.chart()->title());
    svg.setDescription(QStringLiteral("IMU Workbench"));
    QPainter p;
    if (!p.begin(&svg)) return QObject::tr("%1: could not write the SVG file").arg(path);
    view.render(&p, QRectF(QPointF(0, 0), QSizeF(view.size())), view.viewport()->rect());
    p.end();
    return QFileInfo(path).size() > 0 ? QString()
                                      : QObject::tr("%1: the SVG file is empty").arg(path);
}

QString save_pdf(QChartView& view, const QString& path) {
    QPdfWriter pdf(path);
    pdf.setPageSize(QPageSize(QSizeF(view.width(), view.height()), QPageSize::Point));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setResolution(72);
    pdf.setTitle(view.chart()->title());
    pdf.setCreator(QStringLiteral("IMU Workbench"));
    QPainter p;
    if (!p.begin(&pdf)) return QObject::tr("%1: could not write the PDF file").arg(path);
    view.render(&p, QRectF(QPointF(0, 0), QSizeF(view.size())), view.viewport()->rect());
    p.end();
    return QFileInfo(path).size() > 0 ? QString()
                                      : QObject::tr("%1: the PDF file is empty").arg(path);
}

QString save_plot(QChartView& view, const QString& path, QSize png_size) {
    const QString ext = QFileInfo(path).suffix().toLower();
    if (ext == QLatin1String("png")) return save_png(view, path, png_size);
    if (ext == QLatin1String("svg")) return save_svg(view, path);
    if (ext == QLatin1String("pdf")) return save_pdf(view, path);
    return QObject::tr("%1: unknown plot format '%2' (expected .png, .svg or .pdf)").arg(path, ext);
}

}  // namespace imuwb::ui
