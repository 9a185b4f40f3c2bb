#pragma once
// The Allan deviation on log-log axes (QLogValueAxis): one curve per axis with points, error bars
// from the confidence intervals, the fitted noise asymptotes (Q, N, B, K, R where resolved)
// dashed over the tau span each was read from and faded outside it, a sinusoidal disturbance's
// bump when the fit found one, the fitted model's whole curve with the spans it does not explain
// shaded, and the read-off points marked. Hovering a point shows tau, deviation, interval, n, edf,
// the identified noise type and the point's ratio to the model.
#include <memory>
#include <vector>

#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>

#include "imuwb/pipeline/analyze.hpp"
#include "plot_view.hpp"

namespace imuwb::ui {

class AllanPlot : public PlotView {
    Q_OBJECT
  public:
    explicit AllanPlot(QWidget* parent = nullptr);

    // The channels to draw (their Allan results and noise parameters), values scaled by `scale`
    // into `unit`.
    // `report` owns the channels and is kept alive while they are shown.
    void setChannels(std::shared_ptr<const pipeline::AnalysisReport> report,
                     std::vector<const pipeline::ChannelAnalysis*> channels, const QString& unit,
                     double scale, const QString& title);
    int curveCount() const { return static_cast<int>(curves_.size()); }
    int asymptoteCount() const { return asymptotes_; }
    // Where the last paint put the term labels (device coordinates): never overlapping.
    const std::vector<QRectF>& labelRects() const { return label_rects_; }
    int periodicCount() const { return periodic_; }
    // The labels the last paint added at 2 and 5 of each decade, on an axis that shows fewer
    // than two decades (Qt's log axis labels the decades only: a zoom left "1" and "10").
    const QStringList& minorLabels(Qt::Orientation o) const {
        return o == Qt::Horizontal ? minor_x_ : minor_y_;
    }
    // The fitted model's own curves (one per channel with a fit) and the tau spans where the
    // model does not explain its curve (shaded; noise::ModelAdequacy).
    int modelCurveCount() const { return models_; }
    struct Misfit {
        std::string channel;
        double tau_lo = 0.0, tau_hi = 0.0;
    };
    const std::vector<Misfit>& misfits() const { return misfits_; }
    // The tau span each asymptote is drawn solid over (its read-off span, within the curve).
    struct Span {
        noise::Term term;
        std::string channel;
        double tau_lo = 0.0, tau_hi = 0.0;
    };
    const std::vector<Span>& asymptoteSpans() const { return spans_; }
    int errorBarCount() const;
    // The hover text of point `i` of curve `c` (what the tooltip shows).
    QString pointText(int c, int i) const;

  protected:
    void paintOverlay(QPainter& painter) override;

  private:
    QString residualText(const pipeline::ChannelAnalysis* ch, double tau) const;
    struct Curve {
        const pipeline::ChannelAnalysis* channel = nullptr;
        QColor colour;
        QScatterSeries* points = nullptr;
    };
    struct Label {
        QPointF at;  // data coordinates
        QString text;
        QColor colour;
    };
    void addAsymptotes(const Curve& c, double tau_lo, double tau_hi);
    void addModel(const Curve& c);
    // A line on both axes, kept out of the legend (asymptotes, the sinusoid).
    void addUnlisted(QLineSeries* line, const QList<QPointF>& pts);

    std::shared_ptr<const pipeline::AnalysisReport> report_;
    std::vector<Curve> curves_;
    std::vector<Label> labels_;
    mutable std::vector<QRectF> label_rects_;  // where the last paint put them
    QStringList minor_x_, minor_y_;
    void paintMinorLabels(QPainter& painter);
    QLogValueAxis* x_ = nullptr;
    QLogValueAxis* y_ = nullptr;
    QString unit_;
    double scale_ = 1.0;
    int asymptotes_ = 0;
    int periodic_ = 0;
    int models_ = 0;
    std::vector<Span> spans_;
    std::vector<Misfit> misfits_;
};

}  // namespace imuwb::ui
