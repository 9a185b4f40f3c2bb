// The plot engine: axes, ticks, series, error bars, asymptotes, histograms, legend.
#include "imuwb/render/plot.hpp"

#include "fonts.hpp"
#include "imuwb/common/axis_ticks.hpp"
#include "imuwb/common/label_layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QFontMetricsF>
#include <QPaintDevice>
#include <QPainter>
#include <QPainterPath>

namespace imuwb::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Range {
    double lo = kNaN, hi = kNaN;
    void add(double v, bool log) {
        if (!std::isfinite(v) || (log && v <= 0)) return;
        if (!(lo <= v)) lo = v;
        if (!(hi >= v)) hi = v;
    }
    bool valid() const { return std::isfinite(lo) && std::isfinite(hi); }
};

// Maps data to device coordinates on one axis.
struct Mapper {
    bool log = false;
    double d0 = 0, d1 = 1;  // data range (log10 when log)
    double p0 = 0, p1 = 1;  // pixel range
    double operator()(double v) const {
        const double t = log ? std::log10(v) : v;
        return p0 + (t - d0) / (d1 - d0) * (p1 - p0);
    }
};

Range finish(Range r, const Axis& axis) {
    const bool log = axis.scale == AxisScale::Log;
    if (!r.valid()) r = log ? Range{1.0, 10.0} : Range{0.0, 1.0};
    if (log) {
        if (r.hi <= r.lo) {
            r.lo /= 2;
            r.hi *= 2;
        }
        // Whole decades (or a little margin) so that the decade ticks frame the curve.
        r.lo = std::pow(10.0, std::floor(std::log10(r.lo) + 1e-9));
        r.hi = std::pow(10.0, std::ceil(std::log10(r.hi) - 1e-9));
        if (r.hi <= r.lo) r.hi = r.lo * 10;
    } else {
        if (r.hi <= r.lo) {
            const double d = std::max(std::abs(r.lo) * 1e-3, 1e-12);
            r.lo -= d;
            r.hi += d;
        }
        const double m = 0.04 * (r.hi - r.lo);
        r.lo -= m;
        r.hi += m;
    }
    if (axis.min) r.lo = *axis.min;
    if (axis.max) r.hi = *axis.max;
    return r;
}

Range data_range_x(const Plot& p) {
    Range r;
    const bool log = p.x.scale == AxisScale::Log;
    for (const auto& s : p.lines)
        for (double v : s.x)
            r.add(v, log);
    if (p.histogram && !p.histogram->counts.empty()) {
        r.add(p.histogram->lo, log);
        r.add(
            p.histogram->lo + p.histogram->width * static_cast<double>(p.histogram->counts.size()),
            log);
    }
    return r;
}

Range data_range_y(const Plot& p) {
    Range r;
    const bool log = p.y.scale == AxisScale::Log;
    for (const auto& s : p.lines) {
        for (double v : s.y)
            r.add(v, log);
        for (double v : s.lo)
            r.add(v, log);
        for (double v : s.hi)
            r.add(v, log);
    }
    if (p.histogram) {
        if (!log) r.add(0.0, log);
        for (double v : p.histogram->counts)
            r.add(v, log);
        for (double v : p.histogram->expected)
            r.add(v, log);
    }
    return r;
}

double pt_scale(QPainter& painter) {
    const QPaintDevice* d = painter.device();
    return d ? d->logicalDpiY() / 72.0 : 1.0;
}

QPen pen(const QColor& c, double width_pt, double s, bool dashed = false) {
    QPen p(c, width_pt * s);
    p.setCapStyle(Qt::FlatCap);
    p.setJoinStyle(Qt::RoundJoin);
    if (dashed) p.setStyle(Qt::DashLine);
    return p;
}

void draw_polyline(QPainter& painter, const Mapper& mx, const Mapper& my, const LineSeries& s,
                   bool xlog, bool ylog) {
    QPainterPath path;
    bool pen_down = false;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
        const double x = s.x[i], y = s.y[i];
        const bool ok =
            std::isfinite(x) && std::isfinite(y) && (!xlog || x > 0) && (!ylog || y > 0);
        if (!ok) {
            pen_down = false;
            continue;
        }
        const QPointF p(mx(x), my(y));
        if (pen_down)
            path.lineTo(p);
        else
            path.moveTo(p);
        pen_down = true;
    }
    painter.drawPath(path);
}

}  // namespace

QColor series_color(std::size_t i) {
    static const QColor palette[] = {
        QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),   QColor(148, 103, 189),
        QColor(255, 127, 14), QColor(140, 86, 75), QColor(227, 119, 194), QColor(127, 127, 127)};
    return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

// The tick rules live once, in imuwb/common/axis_ticks.hpp (the workstation uses them too).
std::vector<double> linear_ticks(double lo, double hi, int target) {
    return ticks::linear(lo, hi, target).values;
}

std::vector<double> decade_ticks(double lo, double hi) {
    return ticks::logarithmic(lo, hi).major;
}

QString tick_label(double v) {
    return QString::number(v, 'g', 4);
}

LineSeries decimate_minmax(std::span<const double> x, std::span<const double> y,
                           std::size_t buckets) {
    LineSeries out;
    const std::size_t n = std::min(x.size(), y.size());
    if (buckets == 0 || n <= 2 * buckets) {
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(y[i])) continue;
            out.x.push_back(x[i]);
            out.y.push_back(y[i]);
        }
        return out;
    }
    out.x.reserve(2 * buckets);
    out.y.reserve(2 * buckets);
    for (std::size_t b = 0; b < buckets; ++b) {
        const std::size_t i0 = b * n / buckets, i1 = (b + 1) * n / buckets;
        std::size_t imin = i1, imax = i1;
        for (std::size_t i = i0; i < i1; ++i) {
            if (!std::isfinite(y[i])) continue;
            if (imin == i1 || y[i] < y[imin]) imin = i;
            if (imax == i1 || y[i] > y[imax]) imax = i;
        }
        if (imin == i1) continue;
        const std::size_t a = std::min(imin, imax), c = std::max(imin, imax);
        out.x.push_back(x[a]);
        out.y.push_back(y[a]);
        if (c != a) {
            out.x.push_back(x[c]);
            out.y.push_back(y[c]);
        }
    }
    return out;
}

void draw_plot(QPainter& painter, const QRectF& rect, const Plot& plot) {
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, true);
    const double s = pt_scale(painter);
    QFont font = detail::font(6.5);
    painter.setFont(font);
    const QFontMetricsF fm(font, painter.device());
    QFont title_font = detail::font(7.5, true);
    const QFontMetricsF tfm(title_font, painter.device());

    const bool xlog = plot.x.scale == AxisScale::Log, ylog = plot.y.scale == AxisScale::Log;
    const Range rx = finish(data_range_x(plot), plot.x), ry = finish(data_range_y(plot), plot.y);

    // Tick labels decide the left margin.
    const ticks::Linear ylin = ticks::linear(ry.lo, ry.hi, 5),
                        xlin = ticks::linear(rx.lo, rx.hi, 6);
    const auto yt = ylog ? decade_ticks(ry.lo, ry.hi) : ylin.values;
    const auto xt = xlog ? decade_ticks(rx.lo, rx.hi) : xlin.values;
    // Labels by the shared rules: decimals from the step on linear axes, decades on log axes.
    auto ylabel = [&](double v) {
        return QString::fromStdString(ylog ? ticks::log_label(v) : ticks::label(v, ylin));
    };
    auto xlabel = [&](double v) {
        return QString::fromStdString(xlog ? ticks::log_label(v) : ticks::label(v, xlin));
    };
    double ylab_w = 0;
    for (double v : yt)
        ylab_w = std::max(ylab_w, fm.horizontalAdvance(ylabel(v)));
    const double gap = 3 * s;
    const double left = rect.left() + fm.height() + gap + ylab_w + gap;
    const double top = rect.top() + (plot.title.isEmpty() ? gap : tfm.height() + gap);
    const double bottom = rect.bottom() - 2 * fm.height() - 2 * gap;
    const double right = rect.right() - gap;
    const QRectF area(QPointF(left, top), QPointF(right, bottom));
    if (area.width() <= 0 || area.height() <= 0) {
        painter.restore();
        return;
    }

    Mapper mx{xlog, xlog ? std::log10(rx.lo) : rx.lo, xlog ? std::log10(rx.hi) : rx.hi, area.left(),
              area.right()};
    Mapper my{ylog, ylog ? std::log10(ry.lo) : ry.lo, ylog ? std::log10(ry.hi) : ry.hi,
              area.bottom(), area.top()};

    // Title.
    if (!plot.title.isEmpty()) {
        painter.setFont(title_font);
        painter.setPen(Qt::black);
        painter.drawText(QRectF(rect.left(), rect.top(), rect.width(), tfm.height()),
                         Qt::AlignHCenter | Qt::AlignTop, plot.title);
        painter.setFont(font);
    }

    // Grid and ticks.
    const QPen grid = pen(QColor(225, 225, 225), 0.4, s),
               minor = pen(QColor(242, 242, 242), 0.3, s);
    if (xlog) {
        for (double d = std::floor(std::log10(rx.lo)); d < std::log10(rx.hi); d += 1)
            for (int k = 2; k < 10; ++k) {
                const double v = k * std::pow(10.0, d);
                if (v <= rx.lo || v >= rx.hi) continue;
                painter.setPen(minor);
                painter.drawLine(QPointF(mx(v), area.top()), QPointF(mx(v), area.bottom()));
            }
    }
    if (ylog) {
        for (double d = std::floor(std::log10(ry.lo)); d < std::log10(ry.hi); d += 1)
            for (int k = 2; k < 10; ++k) {
                const double v = k * std::pow(10.0, d);
                if (v <= ry.lo || v >= ry.hi) continue;
                painter.setPen(minor);
                painter.drawLine(QPointF(area.left(), my(v)), QPointF(area.right(), my(v)));
            }
    }
    for (double v : xt) {
        const double px = mx(v);
        if (px < area.left() - 0.5 || px > area.right() + 0.5) continue;
        painter.setPen(grid);
        painter.drawLine(QPointF(px, area.top()), QPointF(px, area.bottom()));
        painter.setPen(Qt::black);
        const QString t = xlabel(v);
        const double w = fm.horizontalAdvance(t);
        painter.drawText(QRectF(px - w / 2 - gap, area.bottom() + gap, w + 2 * gap, fm.height()),
                         Qt::AlignHCenter | Qt::AlignTop, t);
    }
    for (double v : yt) {
        const double py = my(v);
        if (py < area.top() - 0.5 || py > area.bottom() + 0.5) continue;
        painter.setPen(grid);
        painter.drawLine(QPointF(area.left(), py), QPointF(area.right(), py));
        painter.setPen(Qt::black);
        painter.drawText(
            QRectF(area.left() - gap - ylab_w, py - fm.height() / 2, ylab_w, fm.height()),
            Qt::AlignRight | Qt::AlignVCenter, ylabel(v));
    }

    // Axis labels.
    painter.setPen(Qt::black);
    painter.drawText(
        QRectF(area.left(), area.bottom() + gap + fm.height() + gap, area.width(), fm.height()),
        Qt::AlignHCenter | Qt::AlignTop, plot.x.label);
    painter.save();
    painter.translate(rect.left() + fm.height(), area.center().y());
    painter.rotate(-90);
    painter.drawText(QRectF(-area.height() / 2, -fm.height(), area.height(), fm.height()),
                     Qt::AlignHCenter | Qt::AlignBottom, plot.y.label);
    painter.restore();

    painter.save();
    painter.setClipRect(area);
    // Histogram bars and the normal curve.
    if (plot.histogram) {
        const auto& h = *plot.histogram;
        painter.setPen(pen(h.color.darker(130), 0.3, s));
        painter.setBrush(h.color.lighter(150));
        for (std::size_t i = 0; i < h.counts.size(); ++i) {
            const double x0 = h.lo + h.width * static_cast<double>(i);
            const double base = ylog ? ry.lo : 0.0;
            if (ylog && h.counts[i] <= 0) continue;
            painter.drawRect(
                QRectF(QPointF(mx(x0), my(h.counts[i])), QPointF(mx(x0 + h.width), my(base))));
        }
        painter.setBrush(Qt::NoBrush);
        if (!h.expected.empty()) {
            LineSeries curve;
            for (std::size_t i = 0; i < h.expected.size(); ++i) {
                curve.x.push_back(h.lo + h.width * (static_cast<double>(i) + 0.5));
                curve.y.push_back(h.expected[i]);
            }
            painter.setPen(pen(QColor(200, 40, 40), 1.0, s));
            draw_polyline(painter, mx, my, curve, xlog, ylog);
        }
    }
    // Series, error bars and markers.
    for (const auto& ser : plot.lines) {
        painter.setPen(pen(ser.color, ser.width_pt, s, ser.dashed));
        if (ser.line) draw_polyline(painter, mx, my, ser, xlog, ylog);
        const std::size_t n = std::min(ser.x.size(), ser.y.size());
        if (ser.lo.size() == n && ser.hi.size() == n) {
            painter.setPen(pen(ser.color, 0.5, s));
            const double cap = 1.2 * s;
            for (std::size_t i = 0; i < n; ++i) {
                const double x = ser.x[i], a = ser.lo[i], b = ser.hi[i];
                if (!std::isfinite(x) || !std::isfinite(a) || !std::isfinite(b)) continue;
                if ((xlog && x <= 0) || (ylog && (a <= 0 || b <= 0))) continue;
                const double px = mx(x);
                painter.drawLine(QPointF(px, my(a)), QPointF(px, my(b)));
                painter.drawLine(QPointF(px - cap, my(a)), QPointF(px + cap, my(a)));
                painter.drawLine(QPointF(px - cap, my(b)), QPointF(px + cap, my(b)));
            }
        }
        if (ser.markers) {
            painter.setPen(Qt::NoPen);
            painter.setBrush(ser.color);
            const double r = 0.9 * s;
            for (std::size_t i = 0; i < n; ++i) {
                const double x = ser.x[i], y = ser.y[i];
                if (!std::isfinite(x) || !std::isfinite(y) || (xlog && x <= 0) || (ylog && y <= 0))
                    continue;
                painter.drawEllipse(QPointF(mx(x), my(y)), r, r);
            }
            painter.setBrush(Qt::NoBrush);
        }
    }
    // Asymptotes.
    std::vector<labels::Wanted> wanted;
    std::vector<const Asymptote*> wanted_of;
    for (const auto& a : plot.asymptotes) {
        if (!(a.x_hi > a.x_lo) || !std::isfinite(a.coefficient) || a.coefficient <= 0) continue;
        LineSeries l;
        for (int i = 0; i <= 32; ++i) {
            const double t = i / 32.0;
            const double x =
                xlog ? a.x_lo * std::pow(a.x_hi / a.x_lo, t) : a.x_lo + (a.x_hi - a.x_lo) * t;
            l.x.push_back(x);
            l.y.push_back(a.coefficient * std::pow(x, a.exponent));
        }
        painter.setPen(pen(a.color, 0.7, s, true));
        draw_polyline(painter, mx, my, l, xlog, ylog);
        const double ye = l.y.back();
        if (std::isfinite(ye) && (!ylog || ye > 0) && !a.label.isEmpty()) {
            wanted.push_back({mx(a.x_hi), my(ye), fm.horizontalAdvance(a.label), fm.height()});
            wanted_of.push_back(&a);
        }
    }
    // Their labels at the right ends, placed so that no two overlap (common/label_layout.hpp,
    // as the workstation's Allan plot does).
    const auto boxes =
        labels::place(wanted, {area.x(), area.y(), area.width(), area.height()}, gap / 2);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        painter.setPen(wanted_of[i]->color);
        painter.drawText(QRectF(boxes[i].x, boxes[i].y, boxes[i].w, boxes[i].h),
                         Qt::AlignLeft | Qt::AlignVCenter, wanted_of[i]->label);
    }
    painter.restore();

    // Frame.
    painter.setPen(pen(Qt::black, 0.6, s));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(area);

    // Legend (top right, inside the frame).
    if (plot.legend) {
        double lw = 0;
        int entries = 0;
        for (const auto& ser : plot.lines)
            if (!ser.name.isEmpty()) {
                lw = std::max(lw, fm.horizontalAdvance(ser.name));
                ++entries;
            }
        if (entries > 0) {
            const double sw = 10 * s, lh = fm.height();
            const QRectF box(area.right() - lw - sw - 3 * gap, area.top() + gap, lw + sw + 2 * gap,
                             lh * entries + gap);
            painter.setPen(pen(QColor(180, 180, 180), 0.4, s));
            painter.setBrush(QColor(255, 255, 255));
            painter.drawRect(box);
            painter.setBrush(Qt::NoBrush);
            double y = box.top() + gap / 2;
            for (const auto& ser : plot.lines) {
                if (ser.name.isEmpty()) continue;
                painter.setPen(pen(ser.color, 1.2, s, ser.dashed));
                painter.drawLine(QPointF(box.left() + gap / 2, y + lh / 2),
                                 QPointF(box.left() + gap / 2 + sw, y + lh / 2));
                painter.setPen(Qt::black);
                painter.drawText(QRectF(box.left() + gap + sw, y, lw + gap, lh),
                                 Qt::AlignLeft | Qt::AlignVCenter, ser.name);
                y += lh;
            }
        }
    }
    painter.restore();
}

}  // namespace imuwb::render
