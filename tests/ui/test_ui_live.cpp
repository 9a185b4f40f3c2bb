// The Live page against the in-process Simulated VN-100 at 200 Hz, through the real window: the
// plots update every frame, a recording loses nothing (every line the link wrote is in the file,
// and the file holds at least every sample the view saw), and the display tick stays under
// 33 ms (its 99th percentile is printed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <QLineSeries>
#include <QPushButton>

#include <gtest/gtest.h>

#include "connection_panel.hpp"
#include "imuwb/io/open.hpp"
#include "live_dashboard.hpp"
#include "live_page.hpp"
#include "main_window.hpp"
#include "recording_panel.hpp"
#include "session_document.hpp"
#include "ui_test_util.hpp"

namespace {

using imuwb::link::LinkState;

TEST(LivePage, SimulatedVn100At200HzIsPlottedAndEverythingIsRecorded) {
    imuwb::test::ui_app();
    imuwb::ui::WindowOptions o;
    o.confirm_close = false;
    o.restore_settings = false;
    imuwb::ui::MainWindow w(nullptr, o);
    w.resize(1400, 900);
    w.show();
    auto* live = w.live();
    auto* link = live->linkObject();
    ASSERT_NE(link, nullptr);
    QObject::connect(link, &imuwb::link::Link::stateChanged, [](LinkState st) {
        std::printf("link state: %s\n", imuwb::link::to_string(st));
    });
    QObject::connect(link, &imuwb::link::Link::errorOccurred, [](const imuwb::link::LinkError& e) {
        std::printf("link error: %s\n", e.message.toStdString().c_str());
    });
    live->connectSimulated();
    ASSERT_TRUE(imuwb::test::wait_for([&] { return link->state() == LinkState::Streaming; }, 15000))
        << "link state " << imuwb::link::to_string(link->state()) << "; "
        << live->connection()->errorText().toStdString();
    EXPECT_FALSE(live->connection()->identityText().isEmpty());

    // 200 Hz YMR needs more than 115200 baud: the configuration changes both.
    imuwb::link::DeviceConfig cfg;
    cfg.baud = 921600;
    cfg.rate_hz = 200;
    link->configure(cfg);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            return live->health().configured_rate_hz == 200 && live->health().lines_per_s > 150;
        },
        15000))
        << "rate " << live->health().configured_rate_hz << " Hz, " << live->health().lines_per_s
        << " lines/s; " << live->connection()->errorText().toStdString();

    const auto dir = imuwb::test::scratch_dir("ui_live");
    const auto path = dir / "live.imuwb";
    QString finished_path;
    quint64 finished_lines = 0;
    QObject::connect(live->recorder(), &imuwb::ui::RecordingPanel::finished,
                     [&](const QString& p, quint64 n) {
                         finished_path = p;
                         finished_lines = n;
                     });
    live->recorder()->start(QString::fromStdString(path.string()), QStringLiteral("ui live test"));
    ASSERT_TRUE(imuwb::test::wait_for([&] { return live->isRecording(); }, 5000));
    live->clearFrameTimes();

    // Plots update: the gyro x series changes between frames while data flows.
    auto* dash = live->dashboard();
    QTest::qWait(1000);
    const auto before = dash->drawnPoints(imuwb::ui::Group::Gyro, 0);
    QTest::qWait(1500);
    const auto after = dash->drawnPoints(imuwb::ui::Group::Gyro, 0);
    EXPECT_GT(after.size(), 50);
    EXPECT_NE(before, after);
    // Offsets removed (the default): accel z is drawn about its mean over the window, which the
    // plot's title names ("Accelerometer: ..., z + 9.8 m/s^2"), so its noise shows instead of a
    // flat line at -9.8; the legend names the axis.
    {
        using imuwb::ui::Group;
        ASSERT_TRUE(dash->offsetsRemoved());
        const auto& z = dash->drawnPoints(Group::Accel, 2);
        ASSERT_GT(z.size(), 10);
        double lo = INFINITY, hi = -INFINITY;
        for (const QPointF& p : z) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
        EXPECT_LT(std::max(std::abs(lo), std::abs(hi)), 1.0) << lo << " .. " << hi;
        EXPECT_EQ(dash->series(Group::Accel, 2)->name(), QStringLiteral("z"));
        const QString title = dash->plot(Group::Accel)->chart()->title();
        EXPECT_TRUE(title.contains(QStringLiteral("z + ")) ||
                    title.contains(QStringLiteral("z \u2212 ")))
            << title.toStdString();
    }
    EXPECT_TRUE(
        w.findChild<QLabel*>(QStringLiteral("liveStatus"))->text().contains(QStringLiteral("REC")));
    QTest::qWait(2500);

    live->recorder()->stop();
    ASSERT_TRUE(imuwb::test::wait_for([&] { return !finished_path.isEmpty(); }, 10000));
    QTest::qWait(100);  // the last tick drains what arrived before the stop
    live->tick();
    const auto& view = live->buffer();  // cleared when the recording started
    const auto frames = live->frameTimes();
    const auto health = live->health();

    // Nothing recorded is lost: every line the link counted is in the file, the file decodes
    // without a bad line, and it holds at least every sample the view received.
    const auto r = imuwb::io::open_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.session.report.lines_bad, 0u);
    // Every sample the view received while recording (bar a few at either end, which may have
    // arrived just before the start or after the stop) is in the file, in order, none missing.
    const auto* fx = r.session.find("gyro_x");
    const auto* fy = r.session.find("gyro_y");
    ASSERT_TRUE(fx && fy);
    ASSERT_GT(view.size(), 400u);
    const auto vx = view.channel(0), vy = view.channel(1);
    // The file's columns hold the unit's digits as float32 (session/column.hpp), the view the
    // decoded doubles: the same sample is the nearest float to the view's value.
    ASSERT_TRUE(fx->values.is_f32());
    const auto f32 = [](double v) { return static_cast<double>(static_cast<float>(v)); };
    std::size_t j = 0;
    while (j < fx->values.size() && !(fx->values[j] == f32(vx[50]) && fy->values[j] == f32(vy[50])))
        ++j;
    ASSERT_LT(j, fx->values.size()) << "the view's 50th sample is not in the file";
    std::size_t matched = 0;
    // From there on, view and file agree sample for sample until the file ends; what the view
    // holds beyond that arrived after the stop (under ASan the queued stop can take longer than
    // a fixed margin of 50 samples: regression of a run that read past the file's end).
    for (std::size_t i = 50; i < view.size() && j < fx->values.size(); ++i, ++j) {
        ASSERT_EQ(f32(vx[i]), fx->values[j]) << "view sample " << i << ", file sample " << j;
        ASSERT_EQ(f32(vy[i]), fy->values[j]) << "view sample " << i << ", file sample " << j;
        ++matched;
    }
    EXPECT_GT(matched, 300u);
    EXPECT_GE(finished_lines, r.session.size());
    EXPECT_GT(r.session.size(), 200u * 4);
    EXPECT_NEAR(r.session.rate_hz, 200.0, 10.0);
    EXPECT_EQ(health.ring_overflows, 0u);
    EXPECT_GT(live->recorder()->adevSamples(0), 200u * 3);

    // The display tick: drain + decimate + one replace() per series.
    ASSERT_GT(frames.size(), 50u);
    const auto p = [](std::vector<double> v, double q) {
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    };
    const auto& cpu = live->frameCpuTimes();
    std::printf(
        "live frame at 200 Hz, %zu frames: wall median %.2f ms, p99 %.2f ms; GUI-thread "
        "CPU median %.2f ms, p99 %.2f ms\n",
        frames.size(), p(frames, 0.5), p(frames, 0.99), p(cpu, 0.5), p(cpu, 0.99));
    // Printed for the log only: the frame-time target (p99 < 33 ms) is bench_ui_live_frame's,
    // measured on a quiet machine; this test runs in the Debug ASan build too, several times
    // slower (103 ms p99 there), so a time limit here would measure the build, not the code.
    EXPECT_FALSE(cpu.empty());
    w.close();
}

TEST(LivePage, ClosingTheWindowWhileRecordingClosesTheFile) {
    imuwb::test::ui_app();
    const auto dir = imuwb::test::scratch_dir("ui_live_close");
    const auto path = dir / "closing.imuwb";
    {
        imuwb::ui::WindowOptions o;
        o.confirm_close = false;  // the question is answered "close"
        o.restore_settings = false;
        imuwb::ui::MainWindow w(nullptr, o);
        w.show();
        w.live()->connectSimulated();
        ASSERT_TRUE(imuwb::test::wait_for(
            [&] { return w.live()->linkObject()->state() == LinkState::Streaming; }, 15000));
        w.live()->recorder()->start(QString::fromStdString(path.string()), {});
        ASSERT_TRUE(imuwb::test::wait_for([&] { return w.live()->isRecording(); }, 5000));
        QTest::qWait(1000);
        EXPECT_TRUE(w.close());
    }
    const auto r = imuwb::io::open_session(path);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(r.session.report.closed_cleanly);
    EXPECT_GT(r.session.size(), 20u);
}

TEST(LivePage, RecordingAgainNeverReplacesAFileAndStopOffersToOpenIt) {
    imuwb::test::ui_app();
    // A folder that does not exist yet: the first Record creates it.
    const auto dir = imuwb::test::scratch_dir("ui_live_names") / "new" / "folder";
    imuwb::ui::WindowOptions o;
    o.confirm_close = false;
    o.restore_settings = false;
    imuwb::ui::MainWindow w(nullptr, o);
    w.show();
    auto* rec = w.live()->recorder();
    rec->setFolder(QString::fromStdString(dir.string()));
    int asked = 0;
    bool answer = false;
    rec->setConfirmReplace([&](const QString&) {
        ++asked;
        return answer;
    });
    w.live()->connectSimulated();
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return w.live()->linkObject()->state() == LinkState::Streaming; }, 15000));
    auto* record = rec->findChild<QPushButton*>(QStringLiteral("recordStart"));
    auto* stop = rec->findChild<QPushButton*>(QStringLiteral("recordStop"));
    ASSERT_TRUE(record && stop);
    auto record_for = [&](int ms) -> QString {
        QTest::mouseClick(record, Qt::LeftButton);
        if (!imuwb::test::wait_for([&] { return w.live()->isRecording(); }, 5000)) return {};
        QTest::qWait(ms);
        const QString p = rec->pathText();
        QTest::mouseClick(stop, Qt::LeftButton);
        imuwb::test::wait_for([&] { return !w.live()->isRecording(); }, 5000);
        return p;
    };
    const QString first = record_for(1200);
    ASSERT_FALSE(first.isEmpty()) << rec->errorText().toStdString();
    EXPECT_TRUE(first.startsWith(QString::fromStdString(dir.string()))) << first.toStdString();
    const auto first_size = std::filesystem::file_size(first.toStdString());
    EXPECT_GT(first_size, 1000u);
    // Stop offers to open the recording.
    auto* open = w.findChild<QPushButton*>(QStringLiteral("openRecording"));
    ASSERT_NE(open, nullptr);
    EXPECT_TRUE(open->isVisible());
    // Record again at once (same second): a new name, the first file untouched, nothing asked.
    const QString second = record_for(300);
    ASSERT_FALSE(second.isEmpty()) << rec->errorText().toStdString();
    EXPECT_NE(second, first);
    EXPECT_EQ(std::filesystem::file_size(first.toStdString()), first_size);
    EXPECT_EQ(asked, 0);
    EXPECT_EQ(rec->folder(), QString::fromStdString(dir.string())) << "the folder is remembered";
    // A name the user typed that exists: asked first; "no" keeps the file and says why.
    rec->setPath(first);
    QTest::mouseClick(record, Qt::LeftButton);
    QTest::qWait(300);
    EXPECT_EQ(asked, 1);
    EXPECT_FALSE(w.live()->isRecording());
    EXPECT_TRUE(rec->errorText().contains(QStringLiteral("kept")))
        << rec->errorText().toStdString();
    EXPECT_EQ(std::filesystem::file_size(first.toStdString()), first_size);
    // "yes" replaces it, and the stale error goes when the recording starts.
    answer = true;
    rec->setPath(first);
    const QString replaced = record_for(300);
    EXPECT_EQ(replaced, first);
    EXPECT_EQ(asked, 2);
    EXPECT_TRUE(rec->errorText().isEmpty()) << rec->errorText().toStdString();
    // The offer opens what was just recorded.
    ASSERT_TRUE(imuwb::test::wait_for([&] { return open->isVisible(); }, 5000));
    QTest::mouseClick(open, Qt::LeftButton);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto s = w.document()->session();
            return s && s->source_path == first.toStdString() && !w.document()->loading();
        },
        20000))
        << w.statusText().toStdString();
    EXPECT_GT(w.document()->session()->size(), 5u);
    w.close();
}

}  // namespace
