#pragma once
// Recording: file name, notes, start and stop; elapsed time, size and lines recorded (from the
// link's health: the link thread writes every received byte, so a slow GUI never loses a line);
// and a live overlapping ADEV (analysis::StreamingAdev) of the gyro or accelerometer axes that
// fills in as the recording grows.
#include <array>
#include <memory>

#include <QComboBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QLogValueAxis>
#include <QPushButton>
#include <QWidget>

#include "imuwb/analysis/streaming_adev.hpp"
#include "imuwb/link/link.hpp"
#include "plot_view.hpp"

class QLineSeries;

namespace imuwb::ui {

class RecordingPanel : public QWidget {
    Q_OBJECT
  public:
    RecordingPanel(link::Link* link, QWidget* parent = nullptr);

    void start(const QString& path, const QString& notes);
    void stop();
    bool recording() const { return recording_; }
    // Feeds one decoded sample to the streaming ADEV (only while recording).
    void addSample(const protocol::Sample& s);
    void onHealth(const link::Health& h);
    // Redraws the ADEV plot (about once a second).
    void refreshAdev();
    PlotView* adevPlot() const { return plot_; }
    std::size_t adevSamples(int axis) const;
    QString pathText() const { return path_->text(); }
    void setPath(const QString& p) { path_->setText(p); }

  signals:
    void recordingChanged(bool recording);
    void finished(const QString& path, quint64 lines);

  private:
    void updateLabels();

    link::Link* link_ = nullptr;
    QLineEdit* path_ = nullptr;
    QLineEdit* notes_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* stop_ = nullptr;
    QLabel* elapsed_ = nullptr;
    QLabel* size_ = nullptr;
    QLabel* lines_ = nullptr;
    QComboBox* adev_group_ = nullptr;
    PlotView* plot_ = nullptr;
    QLogValueAxis* x_ = nullptr;
    QLogValueAxis* y_ = nullptr;
    std::array<QLineSeries*, 3> series_{};
    std::array<std::unique_ptr<analysis::StreamingAdev>, 6> adev_;  // gyro xyz, accel xyz
    QElapsedTimer clock_;
    bool recording_ = false;
    double rate_hz_ = 0.0;
    qint64 bytes_ = 0;
    quint64 recorded_lines_ = 0;
};

}  // namespace imuwb::ui
