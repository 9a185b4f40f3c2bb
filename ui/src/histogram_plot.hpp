#pragma once
// A histogram (bars as a step outline) with the fitted normal curve and the mean, std, min and
// max in the title. Used by the overview (from the analysis report) and the live view. The title
// reflows into as many lines as the plot's width needs (nothing is cut short); a compact plot
// (the live view's narrow column) leaves out the legend and the count axis' title.
#include <QLineSeries>
#include <QStringList>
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
    void setCompact(bool on);

  protected:
    void resizeEvent(QResizeEvent* event) override;

  private:
    void layoutTitle();
    void fitAxisTitle(const QRectF& area);
    QStringList title_parts_;  // joined with ", " into lines that fit the width
    QLineSeries* bars_ = nullptr;
    QLineSeries* normal_ = nullptr;
    QValueAxis* x_ = nullptr;
    QValueAxis* y_ = nullptr;
    bool compact_ = false;
};

}  // namespace imuwb::ui
