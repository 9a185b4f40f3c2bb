#pragma once
// The Live page: the connection panel, the live dashboard and the recording panel around one
// link::Link. A display tick (30 Hz) drains the link's sample ring into the LiveBuffer (and the
// streaming ADEV while recording) and redraws; the frame time of every tick is kept so that tests
// and benchmarks can check it. The status line (connection, lines/s against the configured rate,
// checksum failures, skipped bytes, overflows, recording) comes from the link's health.
#include <memory>
#include <vector>

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include "imuwb/link/link.hpp"
#include "live_buffer.hpp"

namespace imuwb::ui {

class ConnectionPanel;
class LiveDashboard;
class RecordingPanel;
class PlotView;

class LivePage : public QWidget {
    Q_OBJECT
  public:
    explicit LivePage(bool enable_link, QWidget* parent = nullptr);
    ~LivePage() override;

    void connectSimulated();
    bool isRecording() const;
    // Stops recording (file closed), closes the port and joins the link thread.
    void shutdown();
    std::vector<PlotView*> plots() const;

    link::Link* linkObject() const { return link_.get(); }
    ConnectionPanel* connection() const { return panel_; }
    LiveDashboard* dashboard() const { return dash_; }
    RecordingPanel* recorder() const { return rec_; }
    const LiveBuffer& buffer() const { return buffer_; }
    // Milliseconds spent in each display tick (drain + redraw), most recent last (bounded).
    const std::vector<double>& frameTimes() const { return frame_ms_; }
    // The same ticks in CPU time of the GUI thread (what the frame costs, without the time the
    // thread waited for a core on a loaded machine).
    const std::vector<double>& frameCpuTimes() const { return frame_cpu_ms_; }
    void clearFrameTimes() {
        frame_ms_.clear();
        frame_cpu_ms_.clear();
    }
    const link::Health& health() const { return health_; }
    QString statusLine() const;
    // One display tick, as the timer runs it (tests call it to force a frame).
    void tick();

  signals:
    void statusChanged(const QString& status);
    void recordingFinished(const QString& path);

  private:
    void updateStatus();

    std::unique_ptr<link::Link> link_;
    ConnectionPanel* panel_ = nullptr;
    LiveDashboard* dash_ = nullptr;
    RecordingPanel* rec_ = nullptr;
    LiveBuffer buffer_;
    QTimer tick_;
    int tick_count_ = 0;
    std::vector<double> frame_ms_, frame_cpu_ms_;
    link::Health health_;
    link::LinkState state_ = link::LinkState::Closed;
    bool shut_down_ = false;
};

}  // namespace imuwb::ui
