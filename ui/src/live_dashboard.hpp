#pragma once
// The live dashboard: accelerometer, gyro, magnetometer and attitude, each axis a time series
// over the chosen window (10 s to 1 h), with pause, autoscale or a fixed range, selectable units,
// decimated to the pixel width keeping extremes and redrawn on the display tick with one
// replace() per series per frame; live histograms of one group's axes (mean, std, min, max, the
// fitted normal curve) and a statistics table of every channel over the window.
#include <map>
#include <optional>
#include <vector>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineSeries>
#include <QTableWidget>
#include <QValueAxis>
#include <QWidget>

#include "display_units.hpp"
#include "histogram_plot.hpp"
#include "live_buffer.hpp"
#include "plot_view.hpp"

namespace imuwb::ui {

class LiveDashboard : public QWidget {
    Q_OBJECT
  public:
    explicit LiveDashboard(QWidget* parent = nullptr);

    // Redraws the plots from `buffer` (nothing when paused); returns the points drawn.
    qsizetype render(const LiveBuffer& buffer);
    // Recomputes one part of the statistics (part 0..2: the histogram of that axis, 3: the table);
    // the page spreads the parts over ticks so that no frame pays for all of them. A histogram
    // bins at most kBinPerTick samples a call of render() (an hour at 800 Hz is 2.9 million:
    // eight ticks), then shows, and the next histogram waits for it; the table comes from the
    // buffer's blocks at once.
    void updateStatistics(const LiveBuffer& buffer, int part);
    static constexpr std::size_t kBinPerTick = 400'000;
    static constexpr int kStatisticsParts = 4;

    double windowSeconds() const;
    void setWindowSeconds(double s);
    bool paused() const;
    bool offsetsRemoved() const;
    void setPaused(bool p);
    std::vector<PlotView*> plots() const;
    QLineSeries* series(Group g, int axis) const { return plots_.at(g).series[axis]; }
    PlotView* plot(Group g) const { return plots_.at(g).view; }
    // What that trace draws now (the plot draws it, PlotView::setTrace).
    const QList<QPointF>& drawnPoints(Group g, int axis) const {
        return plots_.at(g).view->tracePoints(plots_.at(g).series[axis]);
    }
    QTableWidget* statsTable() const { return table_; }

  private:
    struct GroupPlot {
        PlotView* view = nullptr;
        QValueAxis* x = nullptr;
        QValueAxis* y = nullptr;
        QLineSeries* series[3] = {nullptr, nullptr, nullptr};
        QComboBox* unit = nullptr;
        QDoubleSpinBox* range = nullptr;
        double offset[3] = {0.0, 0.0, 0.0};  // SI, subtracted before display (offsets removed)
        QStringList means;  // "z + 9.773 m/s²" of each axis drawn about its mean, for the title
    };
    // The offsets and legend names from the window's means (with the table, twice a second).
    void updateOffsets(const std::array<LiveBuffer::Stats, LiveBuffer::kChannels>& stats);
    // The plot's title: the group, then the means removed, reflowed into the lines its width
    // needs (the legend beside a 260 px plot at 1024x700 cut "x + 185.2 m..."; it names only
    // the axes now). On every change of the means and of the plot's size.
    void layoutTitle(Group g);
    double scale(Group g) const;
    // Bins the running histogram's next samples (all of them when `all`); shows it when done.
    void continueHistogram(const LiveBuffer& buffer, bool all);
    struct HistogramJob {
        int part = -1;  // -1: none running
        std::size_t channel = 0;
        std::uint64_t next = 0, end = 0;  // absolute sample indices (LiveBuffer::firstIndex)
        analysis::ChannelStats stats;
        std::optional<analysis::FixedBinner> binner;
        QString name, unit;
        double scale = 1.0;
    };
    HistogramJob job_;

    std::map<Group, GroupPlot> plots_;
    QComboBox* window_ = nullptr;
    QCheckBox* pause_ = nullptr;
    QCheckBox* autoscale_ = nullptr;
    QCheckBox* offsets_ = nullptr;  // each axis drawn about the window's mean
    QComboBox* hist_group_ = nullptr;
    HistogramPlot* hist_[3] = {nullptr, nullptr, nullptr};
    QTableWidget* table_ = nullptr;
};

}  // namespace imuwb::ui
