#pragma once
// The overview of a loaded session: every channel group's time series (zoom and pan, linked time
// axes), the time range the analysis uses (spin boxes, "use visible range", "whole record"),
// and the histogram and statistics table of the selection, from the analysis report.
#include <map>
#include <memory>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QWidget>

#include "display_units.hpp"
#include "histogram_plot.hpp"
#include "imuwb/pipeline/analyze.hpp"
#include "time_series_plot.hpp"

namespace imuwb::ui {

class OverviewView : public QWidget {
    Q_OBJECT
  public:
    explicit OverviewView(QWidget* parent = nullptr);

    void setSession(std::shared_ptr<const session::Session> s);
    void setReport(std::shared_ptr<const pipeline::AnalysisReport> r);
    // The selection; unset bounds mean the whole record.
    std::optional<double> selectionBegin() const;
    std::optional<double> selectionEnd() const;
    void setSelection(double t0, double t1);  // emits selectionChanged
    void selectVisibleRange();
    void selectAll();
    // The analysis range becomes the record's longest stationary part (from the report).
    void selectStationary();

    // The plot of a group's axes together (hidden while a plot per axis is chosen).
    TimeSeriesPlot* plot(Group g) const;
    // The plots of a group's axes one by one (x, y, z; shown while a plot per axis is chosen).
    const std::vector<TimeSeriesPlot*>& axisPlots(Group g) const { return axis_plots_.at(g); }
    void setPlotPerAxis(bool on);
    bool plotPerAxis() const;
    HistogramPlot* histogram() const { return hist_; }
    QTableWidget* statsTable() const { return table_; }
    std::vector<PlotView*> plots() const;

  signals:
    void selectionChanged();

  private:
    void rebuildPlots();
    void updateUnits();
    void updateHistogram();
    void updateTable();
    void syncRange(double t0, double t1);
    // Lines up the stacked plots' plot areas (their y labels and legends differ in width): each
    // plot's left and right insets make its area's edges those of the narrowest common area.
    void alignPlots();
    Group groupOf(const std::string& channel) const;
    // Every time plot, in page order (a group's plot, then its axes' plots).
    std::vector<TimeSeriesPlot*> timePlots() const;
    TimeSeriesPlot* makePlot(Group g, const QString& name);

    std::shared_ptr<const session::Session> session_;
    std::shared_ptr<const pipeline::AnalysisReport> report_;
    std::map<Group, TimeSeriesPlot*> plots_;
    std::map<Group, QComboBox*> units_;
    QDoubleSpinBox* from_ = nullptr;
    QDoubleSpinBox* to_ = nullptr;
    QPushButton* stationary_ = nullptr;
    std::map<Group, std::vector<TimeSeriesPlot*>> axis_plots_;
    QCheckBox* offsets_ = nullptr;   // the time plots draw each axis about its mean
    QCheckBox* per_axis_ = nullptr;  // a plot per axis, each on its own scale
    QComboBox* hist_channel_ = nullptr;
    HistogramPlot* hist_ = nullptr;
    QTableWidget* table_ = nullptr;
    bool syncing_ = false;
    QTimer* align_ = nullptr;  // coalesces alignPlots() after the plots' layouts change
};

}  // namespace imuwb::ui
