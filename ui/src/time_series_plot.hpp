#pragma once
// A time-series plot of a loaded session: one line per channel, decimated to the plot width for
// the visible range on every zoom or pan (one polyline per trace), the y axis fitted to what is
// visible, and the analysis selection drawn as a shaded band. Shift + drag marks a new analysis
// range (rangeDragged); a plain drag zooms, Ctrl + drag pans, as on every plot.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QLineSeries>
#include <QValueAxis>

#include "decimator.hpp"
#include "plot_view.hpp"

namespace imuwb::ui {

class TimeSeriesPlot : public PlotView {
    Q_OBJECT
  public:
    explicit TimeSeriesPlot(const QString& title, QWidget* parent = nullptr);
    void setTitle(const QString& title);

    struct Trace {
        QString name;
        Decimator data;
        // Whatever owns the columns `data` views (the loaded session): a plot keeps its traces'
        // data alive, so that no signal reaching it during a session swap reads freed memory.
        std::shared_ptr<const void> owner;
        double offset = 0.0;  // subtracted before display (SI units): setOffsetsRemoved
        // Its place among the axes of its quantity (x, y, z: 0, 1, 2), which picks its colour
        // from the palette shared with the Allan plot and the report (render::series_color);
        // -1: its place in this plot.
        int axis = -1;
    };
    // Replaces every trace; the full range becomes [t0, t1].
    void setTraces(std::vector<Trace> traces, double t0, double t1);
    void setUnit(const QString& unit, double scale);
    // Each trace drawn about its own mean (named in its legend entry, "accel_z + 9.785 m/s²"),
    // so that three axes of very different offsets each show their noise on one y scale.
    void setOffsetsRemoved(bool on);
    bool offsetsRemoved() const { return offsets_removed_; }
    void setSelection(double t0, double t1);  // shaded band; t1 <= t0 hides it
    void setVisibleRange(double t0, double t1);
    void resetZoom() override;
    double visibleBegin() const { return x_->min(); }
    double visibleEnd() const { return x_->max(); }
    double fullBegin() const { return full0_; }
    double fullEnd() const { return full1_; }
    // Re-decimates for the visible range (called on every axis change); returns the points drawn.
    qsizetype refresh();
    // Trace i's series: its name and colour in the legend, attached to the axes; its points are
    // drawn by the plot (PlotView::setTrace), not held by the series.
    QLineSeries* series(int i) const { return series_.value(i); }
    // What trace i draws now: the decimated points, in the axis' unit and prefix, offset removed.
    const QList<QPointF>& drawnPoints(int i) const { return tracePoints(series_.value(i)); }
    // The SI prefix the y axis shows now ("", "m", "\u00b5", ...), chosen from the visible range.
    QString shownPrefix() const { return shown_prefix_; }
    QValueAxis* xAxis() const { return x_; }
    QValueAxis* yAxis() const { return y_; }
    int traceCount() const { return static_cast<int>(traces_.size()); }
    // Extra space left of the y axis and right of the legend (pixels), so that the plot areas
    // of stacked plots line up whatever their labels' and legends' widths (OverviewView).
    void setPlotInsets(int left, int right);
    int insetLeft() const { return inset_left_; }
    int insetRight() const { return inset_right_; }

  signals:
    void visibleRangeChanged(double t0, double t1);
    // Shift + drag across the plot: the analysis range the user marked (t0 < t1, seconds).
    void rangeDragged(double t0, double t1);

  protected:
    void paintOverlay(QPainter& painter) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

  private:
    void onRangeChanged(double t0, double t1);

    QString title_;
    std::vector<Trace> traces_;
    QList<QLineSeries*> series_;
    QValueAxis* x_ = nullptr;
    QValueAxis* y_ = nullptr;
    double full0_ = 0.0, full1_ = 1.0;
    double sel0_ = 0.0, sel1_ = 0.0;
    double scale_ = 1.0;
    QString unit_;
    QString shown_prefix_;
    bool refreshing_ = false;
    int inset_left_ = 0, inset_right_ = 0;
    bool offsets_removed_ = false;
    void applyOffsets();  // trace offsets and legend names from offsets_removed_, scale_, unit_
    // A Shift-drag in progress: where it started and where it is, in seconds.
    std::optional<double> drag0_;
    double drag1_ = 0.0;
    double timeAt(const QPointF& pos) const;
};

}  // namespace imuwb::ui
