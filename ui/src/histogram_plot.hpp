#pragma once
// A histogram (bars as a step outline) with the fitted normal curve and the mean, std, min and
// max in the title. Used by the overview (from the analysis report) and the live view.
#include <QLineSeries>
#include <QValueAxis>

#include "imuwb/analysis/statistics.hpp"
#include "plot_view.hpp"

namespace imuwb::ui {

class HistogramPlot : public PlotView {
    Q_OBJECT
  public:
    explicit HistogramPlot(QWidget* parent = nullptr);
    // Values scaled by `scale` into `unit` for display.
    void setHistogram(const QString& name, const analysis::Histogram& h,
                      const analysis::ChannelStats& stats, const QString& unit, double scale);
    void clear();
    QLineSeries* bars() const { return bars_; }
    QLineSeries* normal() const { return normal_; }

  private:
    QLineSeries* bars_ = nullptr;
    QLineSeries* normal_ = nullptr;
    QValueAxis* x_ = nullptr;
    QValueAxis* y_ = nullptr;
};

}  // namespace imuwb::ui
