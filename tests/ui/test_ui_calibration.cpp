// The Calibration page, driven as a user drives it: open a tumble of a distorted unit (made by the
// simulator), press Fit with the mouse, read the hard iron off the page, see the corrected field
// in the plots, save the calibration, write its report, apply it to the connected (simulated)
// unit and roll it back; a warm-up gives the bias against temperature; a stationary record's
// magnetometer fit says why it cannot be trusted.
#include <fstream>

#include <gtest/gtest.h>
#include <QChart>
#include <QComboBox>
#include <QPushButton>
#include <QScatterSeries>
#include <QTabWidget>

#include "../render/cli_run.hpp"
#include "calibration_page.hpp"
#include "imuwb/link/link.hpp"
#include "live_page.hpp"
#include "main_window.hpp"
#include "plot_view.hpp"
#include "session_document.hpp"
#include "ui_test_util.hpp"

using imuwb::link::LinkState;
using imuwb::ui::CalibrationOutcome;

namespace {

imuwb::ui::WindowOptions options() {
    imuwb::ui::WindowOptions o;
    o.confirm_close = false;
    o.restore_settings = false;
    return o;
}

void open_and_wait(imuwb::ui::MainWindow& w, const std::filesystem::path& p) {
    w.openFile(QString::fromStdString(p.string()));
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return w.document()->session() && !w.document()->loading(); }, 30000));
}

// `imuwb simulate --duration S --rate R --type T --noise N --out DIR/NAME`: a recording to fit.
std::filesystem::path simulated(const std::string& name, const std::string& duration,
                                const std::string& rate, const std::string& type,
                                const std::string& noise) {
    const auto p = imuwb::test::scratch_dir("ui_calibration_" + name) / (name + ".imuwb");
    const auto r = imuwb::test::imuwb_run({"simulate", "--duration", duration, "--rate", rate,
                                           "--type", type, "--noise", noise, "--out", p.string()});
    EXPECT_EQ(r.code, 0) << r.err;
    return p;
}

// The window with `rec` open and the Calibration page shown, fitting `kind`.
imuwb::ui::CalibrationPage* calibration_page(imuwb::ui::MainWindow& w,
                                             const std::filesystem::path& rec,
                                             CalibrationOutcome::Kind kind) {
    w.show();
    open_and_wait(w, rec);
    auto* page = w.calibration();
    w.tabs()->setCurrentWidget(page);
    page->findChild<QComboBox*>(QStringLiteral("calibrationKind"))
        ->setCurrentIndex(static_cast<int>(kind));
    return page;
}

void press_fit(imuwb::ui::CalibrationPage* page) {
    auto* fit = page->findChild<QPushButton*>(QStringLiteral("calibrationFit"));
    ASSERT_NE(fit, nullptr);
    bool done = false;
    QObject::connect(page, &imuwb::ui::CalibrationPage::fitted, page, [&] { done = true; });
    QTest::mouseClick(fit, Qt::LeftButton);
    ASSERT_TRUE(imuwb::test::wait_for([&] { return done; }, 30000));
}

}  // namespace

TEST(CalibrationPage, ATumbleIsFittedShownSavedReportedAppliedAndRolledBack) {
    imuwb::test::ui_app();
    const auto dir = imuwb::test::scratch_dir("ui_calibration");
    const auto rec = dir / "tumble.imuwb";
    ASSERT_EQ(imuwb::test::imuwb_run({"simulate", "--duration", "30", "--rate", "100", "--noise",
                                      "tumble=90,hard_x_uT=12,hard_y_uT=-7,soft_xy=0.05", "--out",
                                      rec.string()})
                  .code,
              0);
    imuwb::ui::MainWindow w(nullptr, options());
    w.show();
    open_and_wait(w, rec);
    auto* page = w.calibration();
    ASSERT_NE(page, nullptr);
    w.tabs()->setCurrentWidget(page);
    press_fit(page);
    ASSERT_TRUE(page->outcome());
    const auto& mag = page->outcome()->mag;
    ASSERT_EQ(mag.status, imuwb::Status::Ok) << mag.message;
    EXPECT_NEAR(mag.offset.x(), 0.12, 2e-3);
    EXPECT_NEAR(mag.offset.y(), -0.07, 2e-3);
    EXPECT_NE(page->summary().indexOf(QStringLiteral("hard iron B (G)")), -1);
    EXPECT_EQ(page->statusText(), QStringLiteral("Done."));
    // Three projections, each with the raw and the corrected cloud and their curves.
    const auto plots = page->plots();
    ASSERT_EQ(plots.size(), 3u);
    for (auto* p : plots) {
        ASSERT_EQ(p->chart()->series().size(), 4);
        auto* corrected = qobject_cast<QScatterSeries*>(p->chart()->series().at(2));
        ASSERT_NE(corrected, nullptr);
        EXPECT_GT(corrected->count(), 1000);
    }
    EXPECT_EQ(w.currentPlots().size(), 3u);  // File > Export plot sees them
    // Saved, with the registers that Apply and `imuwb calibrate apply` take.
    const auto json = dir / "cal.json";
    EXPECT_EQ(page->saveCalibration(QString::fromStdString(json.string())), QString());
    std::ifstream f(json);
    const auto j = nlohmann::json::parse(f);
    EXPECT_TRUE(j.contains("registers"));
    EXPECT_EQ(j["registers"]["23"]["B"][0].get<double>(), mag.offset.x());
    const auto html = dir / "cal.html";
    EXPECT_EQ(page->writeReport(QString::fromStdString(html.string())), QString());
    EXPECT_TRUE(std::filesystem::file_size(html) > 10000);

    // Applied to the simulated unit: read first, written, read back; then rolled back.
    auto* apply = page->findChild<QPushButton*>(QStringLiteral("calibrationApply"));
    ASSERT_NE(apply, nullptr);
    std::optional<bool> applied;
    QObject::connect(page, &imuwb::ui::CalibrationPage::applyFinished, page,
                     [&](bool ok) { applied = ok; });
    QTest::mouseClick(apply, Qt::LeftButton);  // not connected yet: says so
    ASSERT_TRUE(applied.has_value());
    EXPECT_FALSE(*applied);
    EXPECT_NE(page->statusText().indexOf(QStringLiteral("Connect")), -1)
        << page->statusText().toStdString();
    w.live()->connectSimulated();
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return w.live()->linkObject()->state() == LinkState::Streaming; }, 15000));
    applied.reset();
    QTest::mouseClick(apply, Qt::LeftButton);
    ASSERT_TRUE(imuwb::test::wait_for([&] { return applied.has_value(); }, 15000));
    EXPECT_TRUE(*applied) << page->statusText().toStdString();
    const auto& applied_json = page->calibrationJson()["applied"];
    EXPECT_EQ(applied_json["before"]["23"]["C"][0].get<double>(), 1.0);
    EXPECT_EQ(applied_json["written"]["23"]["B"][0].get<double>(), mag.offset.x());
    applied.reset();
    page->rollBack();
    ASSERT_TRUE(imuwb::test::wait_for([&] { return applied.has_value(); }, 15000));
    EXPECT_TRUE(*applied);
    EXPECT_NE(page->statusText().indexOf(QStringLiteral("Rolled back")), -1);
    EXPECT_TRUE(w.close());
}

TEST(CalibrationPage, AMultiPositionRunGivesRegisters25And84ReadyToApply) {
    imuwb::test::ui_app();
    const auto rec = simulated("imu", "120", "100", "IMU", "poses=16,accel_m_xx=1.01");
    imuwb::ui::MainWindow w(nullptr, options());
    auto* page = calibration_page(w, rec, CalibrationOutcome::Kind::Imu);
    press_fit(page);
    const auto& c = page->outcome()->imu;
    ASSERT_EQ(c.status, imuwb::Status::Ok) << c.message;
    EXPECT_NEAR(c.accel.C(0, 0), 1 / 1.01, 1e-3);
    EXPECT_TRUE(page->calibrationJson()["registers"].contains("25"));
    EXPECT_TRUE(page->calibrationJson()["registers"].contains("84"));
    EXPECT_TRUE(page->findChild<QPushButton*>(QStringLiteral("calibrationApply"))->isEnabled());
    ASSERT_EQ(page->plots().size(), 1u);
    EXPECT_EQ(page->plots().front()->chart()->series().size(), 1);
    EXPECT_NE(page->summary().indexOf(QStringLiteral("$VNWRG,25")), -1);
    EXPECT_TRUE(w.close());
}

TEST(CalibrationPage, AWarmUpGivesTheBiasAgainstTemperatureAndAStillUnitCannotBeTrusted) {
    imuwb::test::ui_app();
    const auto rec =
        simulated("temp", "1800", "20", "IMU", "warmup=15,warmup_tau=600,gyro_x.tc=2e-4");
    imuwb::ui::MainWindow w(nullptr, options());
    auto* page = calibration_page(w, rec, CalibrationOutcome::Kind::Temperature);
    auto* kind = page->findChild<QComboBox*>(QStringLiteral("calibrationKind"));
    press_fit(page);
    const auto& t = page->outcome()->temp;
    ASSERT_EQ(t.status, imuwb::Status::Ok) << t.message;
    const auto* gx = t.find("gyro_x");
    ASSERT_NE(gx, nullptr);
    EXPECT_NEAR(gx->slope, 2e-4, 2e-5);
    ASSERT_EQ(page->plots().size(), 1u);
    EXPECT_EQ(page->plots().front()->chart()->series().size(), 2);
    // The registers have no temperature term: nothing to apply.
    EXPECT_FALSE(page->findChild<QPushButton*>(QStringLiteral("calibrationApply"))->isEnabled());

    // The same still record's magnetometer: a fit of one direction is not a calibration.
    kind->setCurrentIndex(static_cast<int>(CalibrationOutcome::Kind::Mag3d));
    press_fit(page);
    const auto& mag = page->outcome()->mag;
    EXPECT_EQ(mag.status, imuwb::Status::Error);
    EXPECT_TRUE(page->statusText().startsWith(QStringLiteral("No calibration")))
        << page->statusText().toStdString();
    EXPECT_NE(page->statusText().indexOf(QStringLiteral("did not turn")), -1);
    EXPECT_FALSE(page->findChild<QPushButton*>(QStringLiteral("calibrationApply"))->isEnabled());
    EXPECT_TRUE(w.close());
}
