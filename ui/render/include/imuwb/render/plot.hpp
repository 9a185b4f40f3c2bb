#pragma once
// A small QPainter plot engine: linear and log-log axes (decade ticks), line series decimated by
// min/max buckets, error bars, labelled asymptote lines, histogram bars with a normal curve.
// draw_plot paints onto any QPaintDevice, so the same code makes PDF pages (QPdfWriter, vector),
// SVG (QSvgGenerator) and PNG (QImage). Sizes of text and lines are in points, scaled by the
// device's logical DPI, so a plot looks the same on every device.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <QByteArray>
#include <QColor>
#include <QImage>
#include <QRectF>
#include <QSizeF>
#include <QString>

class QPainter;

namespace imuwb::render {

enum class AxisScale { Linear, Log };

struct Axis {
    QString label;
    AxisScale scale = AxisScale::Linear;
    std::optional<double> min, max;  // unset: from the data (with a small margin when linear)
};

struct LineSeries {
    QString name;  // legend entry; empty: not in the legend
    std::vector<double> x, y;
    // Error bars: lower and upper y per point (both empty, or both the size of y).
    std::vector<double> lo, hi;
    QColor color = Qt::black;
    double width_pt = 0.8;
    bool dashed = false;
    bool markers = false;  // a small dot at every point
    bool line = true;      // false: markers (and error bars) only, a scatter
};

// A straight line on log-log axes, y = coefficient * x^exponent over [x_lo, x_hi], with a label
// at its right end (for the Allan asymptotes of the noise terms). On linear axes: the same curve.
struct Asymptote {
    QString label;
    double coefficient = 0.0;
    double exponent = 0.0;
    double x_lo = 0.0, x_hi = 0.0;
    QColor color = Qt::darkGray;
};

struct HistogramSeries {
    double lo = 0.0, width = 0.0;  // left edge of bin 0, bin width
    std::vector<double> counts;    // per bin
    std::vector<double> expected;  // the normal curve's expected count per bin (may be empty)
    QColor color = QColor(70, 110, 170);
};

struct Plot {
    QString title;
    Axis x, y;
    std::vector<LineSeries> lines;
    std::vector<Asymptote> asymptotes;
    std::optional<HistogramSeries> histogram;
    bool legend = true;
};

// Paints `plot` into `rect` (device coordinates) of the painter's device.
void draw_plot(QPainter& painter, const QRectF& rect, const Plot& plot);

// At most 2 * buckets points that keep the visual envelope of (x, y): per bucket of consecutive
// samples, the minimum and the maximum in their original order. Non-finite y are skipped.
// Series shorter than 2 * buckets are returned as they are.
LineSeries decimate_minmax(std::span<const double> x, std::span<const double> y,
                           std::size_t buckets);

// "Nice" tick positions for a linear axis over [lo, hi] (steps 1, 2, 5 x 10^k), about `target`.
std::vector<double> linear_ticks(double lo, double hi, int target = 6);
// Decades 10^k within [lo, hi] (lo > 0).
std::vector<double> decade_ticks(double lo, double hi);
// Tick label: "0", "0.25", "-3", "1e-05" (%g with up to 4 significant digits).
QString tick_label(double v);

// One plot as a standalone SVG document (size in points) / PNG image (pixels at `dpi`) /
// one-page vector PDF (size in points). write_* return false and set `error` (naming the file)
// when the file cannot be written.
QByteArray plot_svg(const Plot& plot, QSizeF size_pt);
QImage plot_image(const Plot& plot, QSizeF size_pt, double dpi = 150.0);
bool write_plot_svg(const Plot& plot, const QString& path, QSizeF size_pt, QString* error);
bool write_plot_png(const Plot& plot, const QString& path, QSizeF size_pt, double dpi,
                    QString* error);
bool write_plot_pdf(const Plot& plot, const QString& path, QSizeF size_pt, QString* error);

// A palette of distinguishable colours for the x, y, z axes and further series.
QColor series_color(std::size_t i);

}  // namespace imuwb::render
