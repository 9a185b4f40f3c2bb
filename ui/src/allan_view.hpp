#pragma once
// The Allan page: sensor and axes to show, estimator, tau grid and confidence level (which the
// analysis uses), Run and Cancel, the worker's progress, and the log-log plot.
#include <memory>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QWidget>

#include "allan_plot.hpp"
#include "display_units.hpp"
#include "imuwb/pipeline/analyze.hpp"

namespace imuwb::ui {

class AllanView : public QWidget {
    Q_OBJECT
  public:
    explicit AllanView(QWidget* parent = nullptr);

    // Writes the estimator, grid and confidence level into `o`.
    void applyTo(analysis::AllanOptions& o) const;
    void setReport(std::shared_ptr<const pipeline::AnalysisReport> r);
    void setBusy(bool busy);
    // How the last run ended, shown in the progress bar: "done" (full), "cancelled", "failed".
    void setOutcome(const QString& text, bool completed);
    QString progressText() const;
    void setProgress(double fraction);
    void setMessage(const QString& text);
    AllanPlot* plot() const { return plot_; }
    Group sensor() const;

  signals:
    void runRequested();
    void cancelRequested();
    void settingsChanged();  // estimator, grid or level

  private:
    void redraw();

    std::shared_ptr<const pipeline::AnalysisReport> report_;
    QComboBox* sensor_ = nullptr;
    QComboBox* unit_ = nullptr;
    QCheckBox* axes_[3] = {nullptr, nullptr, nullptr};
    QComboBox* estimator_ = nullptr;
    QComboBox* grid_ = nullptr;
    QDoubleSpinBox* ci_ = nullptr;
    QPushButton* run_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* message_ = nullptr;
    AllanPlot* plot_ = nullptr;
};

}  // namespace imuwb::ui
