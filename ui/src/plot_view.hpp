#pragma once
// The base of every plot: a QChartView with zoom and pan (rubber band, wheel, keyboard), an
// overlay hook painted in the foreground (error bars, labels) that is part of every export, and
// PNG / SVG / PDF export of exactly what is shown.
#include <vector>

#include <QAbstractSeries>
#include <QChartView>
#include <QList>
#include <QPointF>
#include <QString>
#include <QValueAxis>

namespace imuwb::ui {

class PlotView : public QChartView {
    Q_OBJECT
  public:
    explicit PlotView(QWidget* parent = nullptr);

    // Shows `chart` and deletes the one shown before. (QChartView's constructor makes a default
    // chart, and QChartView::setChart only releases the previous one: calling it alone leaked a
    // chart per plot, found by LeakSanitizer in the GUI tests.)
    void adoptChart(QChart* chart);
    // The chart's colours from the widget's palette (background, title, axes, grid, legend), so
    // that the charts follow the window's theme; called on adoption and on every palette change.
    // Series keep their own colours.
    void applyPalette();

    // Points drawn for `series` (in its axes' values) as a 1 px polyline in its colour, clipped
    // to the plot area, under the overlay. The series itself stays empty: it names the trace in
    // the legend and ties it to the axes. (Qt Charts strokes every point of a line series again
    // on each update, for its hover shape: half of a live or zoomed frame went there.)
    void setTrace(QAbstractSeries* series, QList<QPointF> points);
    void clearTraces() { traces_.clear(); }
    const QList<QPointF>& tracePoints(const QAbstractSeries* series) const;

    // Zoom/pan on the horizontal axis only (time series) or on both (log-log plots).
    void setHorizontalOnly(bool on) { horizontal_only_ = on; }
    // Back to the full range (the owner decides what that is: resetRequested()). Virtual: a plot
    // with round dynamic ticks sets its ticks before its range (TimeSeriesPlot).
    virtual void resetZoom();
    // A legend beside a narrow plot has its labels cut to "x + 185...." by Qt (it gives the
    // legend at most 40 % of the chart's width): the legend's font is made smaller, down to
    // 6.5 pt, until its widest label fits. Called on every resize; call it after renaming series.
    void fitLegend();
    void zoomBy(double factor);   // > 1 zooms in, around the centre
    void panBy(double fraction);  // of the visible width, positive to the right

  signals:
    void resetRequested();

  protected:
    void changeEvent(QEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;
    // Drawn on top of the chart in scene coordinates (chart()->mapToPosition works).
    virtual void paintOverlay(QPainter& /*painter*/) {}

  private:
    void paintTraces(QPainter& painter);
    struct DrawnTrace {
        QAbstractSeries* series = nullptr;
        QList<QPointF> points;
    };
    std::vector<DrawnTrace> traces_;
    bool horizontal_only_ = true;
    double legend_points_ = 0.0;  // the legend's own font size, before any fitting
    bool panning_ = false;
    QPoint last_pos_;
};

// A chart title of `parts` joined with ", " into as many lines as `room` pixels need (greedy:
// each part on the current line while it fits), as rich text with <br> between lines; `lines`
// gets the count. Nothing is cut short (the histograms' and the narrow live plots' titles).
QString reflow_title(const QStringList& parts, const QFont& font, double room,
                     int* lines = nullptr);
// The width a chart's title has before Qt Charts elides it: the chart's width less its margins
// and its layout's (the view's width less a guess was too generous by a few digits).
double title_room(const QChart& chart);

// Exports of a plot as shown. Each returns an empty string on success, else a message naming the
// file. PNG: `size` pixels (the view is rendered scaled to it).
QString save_png(QChartView& view, const QString& path, QSize size);
QString save_svg(QChartView& view, const QString& path);
QString save_pdf(QChartView& view, const QString& path);
// Round ticks on a value axis by the shared rules (imuwb/common/axis_ticks.hpp), for [lo, hi]
// with about `target` ticks: every linear axis of every plot (call it before setRange).
void apply_ticks(QValueAxis* axis, double lo, double hi, int target);
// How many ticks an axis of `pixels` can carry: a label every 30 px upright (Qt cuts a label
// taller than its tick spacing to "..." and hides one that overlaps the last), every 90 px
// across; never fewer than 3, never more than `most`.
int tick_target(double pixels, Qt::Orientation o, int most);

// By extension: .png (at 2x the view size unless `png_size` is valid), .svg, .pdf.
QString save_plot(QChartView& view, const QString& path, QSize png_size = {});

}  // namespace imuwb::ui
