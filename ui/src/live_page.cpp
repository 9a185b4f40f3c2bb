#include "live_page.hpp"

#include <algorithm>
#include <ctime>

#include <QHBoxLayout>
#include <QScrollArea>
#include <QSplitter>
#include <QVBoxLayout>

#include "connection_panel.hpp"
#include "live_dashboard.hpp"
#include "recording_panel.hpp"
#include "wheel_guard.hpp"

namespace imuwb::ui {

namespace {
double thread_cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

LivePage::LivePage(bool enable_link, QWidget* parent) : QWidget(parent) {
    if (enable_link) link_ = std::make_unique<link::Link>();
    panel_ = new ConnectionPanel(link_.get());
    panel_->setObjectName(QStringLiteral("connectionPanel"));
    dash_ = new LiveDashboard;
    dash_->setObjectName(QStringLiteral("liveDashboard"));
    rec_ = new RecordingPanel(link_.get());
    rec_->setObjectName(QStringLiteral("recordingPanel"));

    auto* left = new QWidget;
    auto* ll = new QVBoxLayout(left);
    ll->setContentsMargins(0, 0, 0, 0);
    ll->addWidget(panel_);
    ll->addWidget(rec_, 1);
    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    scroll->setWidget(left);
    scroll->setObjectName(QStringLiteral("liveSidePanel"));
    guard_wheel(left);  // scrolling the panel never changes a device setting
    scroll->setMinimumWidth(340);
    auto* split = new QSplitter(Qt::Horizontal);
    split->setObjectName(QStringLiteral("liveSplitter"));
    split->addWidget(scroll);
    // The dashboard scrolls below its plots' minimum height instead of holding the window taller
    // than the screen (usable at 1280x720 and 1024x700).
    auto* dash_scroll = new QScrollArea;
    dash_scroll->setWidgetResizable(true);
    dash_scroll->setFrameShape(QFrame::NoFrame);
    dash_scroll->setWidget(dash_);
    dash_scroll->setObjectName(QStringLiteral("liveDashboardScroll"));
    split->addWidget(dash_scroll);
    split->setStretchFactor(1, 1);
    // A scroll area's size hint is small: the dashboard would start squeezed.
    dash_scroll->setMinimumWidth(420);
    split->setSizes({340, 1200});
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);

    tick_.setInterval(33);
    tick_.setTimerType(Qt::PreciseTimer);
    connect(&tick_, &QTimer::timeout, this, &LivePage::tick);
    if (!link_) return;
    connect(link_.get(), &link::Link::stateChanged, this, [this](link::LinkState s) {
        state_ = s;
        if (s == link::LinkState::Streaming && !tick_.isActive()) tick_.start();
        updateStatus();
    });
    connect(link_.get(), &link::Link::healthUpdated, this, [this](const link::Health& h) {
        health_ = h;
        rec_->onHealth(h);
        updateStatus();
    });
    connect(rec_, &RecordingPanel::recordingChanged, this, [this](bool on) {
        if (on) buffer_.clear();  // the view and the ADEV start with the recording
        updateStatus();
    });
    connect(rec_, &RecordingPanel::finished, this,
            [this](const QString& p, quint64) { emit recordingFinished(p); });
}

LivePage::~LivePage() {
    shutdown();
}

void LivePage::connectSimulated() {
    panel_->connectTo(QString::fromLatin1(link::kSimulatedPort));
}

bool LivePage::isRecording() const {
    return rec_->recording();
}

void LivePage::shutdown() {
    if (shut_down_) return;
    shut_down_ = true;
    tick_.stop();
    if (link_) link_->shutdown();
}

std::vector<PlotView*> LivePage::plots() const {
    auto v = dash_->plots();
    v.push_back(rec_->adevPlot());
    return v;
}

void LivePage::tick() {
    QElapsedTimer t;
    t.start();
    const double cpu0 = thread_cpu_ms();
    if (link_) {
        link_->samples().drain([this](link::LiveSample&& s) {
            rec_->addSample(s.sample);
            buffer_.append(s);
        });
    }
    // The buffer holds the whole window at the unit's rate (an hour at 800 Hz: 2.9 million
    // samples; its default of 800 000 held 17 minutes of it).
    const double rate = std::max(health_.configured_rate_hz, health_.lines_per_s);
    buffer_.setCapacity(std::max<std::size_t>(
        800000, static_cast<std::size_t>(dash_->windowSeconds() * rate * 1.05) + 1024));
    dash_->render(buffer_);
    // About twice a second each: one histogram or the table per tick (never all in one frame),
    // and the recording's ADEV on a tick of its own.
    ++tick_count_;
    if (tick_count_ % 4 == 0) {
        dash_->updateStatistics(buffer_, (tick_count_ / 4) % LiveDashboard::kStatisticsParts);
    } else if (tick_count_ % 30 == 1 && rec_->recording()) {
        rec_->refreshAdev();
    }
    if (frame_ms_.size() >= 100000) clearFrameTimes();
    frame_ms_.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
    frame_cpu_ms_.push_back(thread_cpu_ms() - cpu0);
}

QString LivePage::statusLine() const {
    if (!link_) return tr("live acquisition off");
    QString s = QString::fromLatin1(link::to_string(state_));
    if (state_ == link::LinkState::Streaming || state_ == link::LinkState::Reconnecting) {
        s += tr(" | %1 lines/s").arg(health_.lines_per_s, 0, 'f', 1);
        if (health_.configured_rate_hz > 0) s += tr(" of %1 Hz").arg(health_.configured_rate_hz);
        s += tr(" | checksum failures %1 | skipped bytes %2 | overflows %3")
                 .arg(health_.checksum_failures)
                 .arg(health_.skipped_bytes)
                 .arg(health_.ring_overflows);
    }
    s += rec_->recording() ? tr(" | REC %1 lines").arg(health_.lines_recorded)
                           : tr(" | not recording");
    return s;
}

void LivePage::updateStatus() {
    emit statusChanged(statusLine());
}

}  // namespace imuwb::ui
