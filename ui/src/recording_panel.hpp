#pragma once
// Recording: file name, notes, start and stop; elapsed time, size and lines recorded (from the
// link's health: the link thread writes every received byte, so a slow GUI never loses a line);
// and a live overlapping ADEV (analysis::StreamingAdev) of the gyro or accelerometer axes that
// fills in as the recording grows.
//
// Nothing recorded is replaced unasked: each recording gets a new name (session::
// unique_recording_path: a time stamp, then a counter), the folder is created when missing and
// remembered, and a name the user typed that exists is replaced only after a question. Errors of
// the recording (not of the link) show here, and clear when a recording starts.
#include <array>
#include <functional>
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
    // A name the user chose (replacing it, if it exists, is asked first).
    void setPath(const QString& p);
    QString errorText() const;
    // The folder new recordings go to (remembered in the settings).
    QString folder() const;
    void setFolder(const QString& dir);
    // The question "replace this file?"; a QMessageBox unless a test sets its own answer.
    void setConfirmReplace(std::function<bool(const QString& path)> ask) {
        confirm_replace_ = std::move(ask);
    }

  signals:
    void recordingChanged(bool recording);
    void finished(const QString& path, quint64 lines);

  private:
    void updateLabels();
    void newName();  // a fresh unique name in folder()
    void showError(const QString& text);

    link::Link* link_ = nullptr;
    QLineEdit* path_ = nullptr;
    QLineEdit* notes_ = nullptr;
    QLabel* error_ = nullptr;
    bool auto_name_ = true;  // path_ is a name we made (not typed or chosen by the user)
    std::function<bool(const QString&)> confirm_replace_;
    QString confirmed_replace_;  // the save dialog already asked about this existing file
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
