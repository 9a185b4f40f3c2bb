#pragma once
// The Calibration page: fits the loaded session (magnetometer hard and soft iron, 3-D or planar;
// bias against temperature; accelerometer and gyro by static poses) off the GUI thread
// (QtConcurrent + QFutureWatcher, cancelled on close), shows the numbers and the before/after plots
// (raw and corrected field in three projections with the fitted ellipsoid's sections; each axis'
// bin means with the fitted bias), saves the calibration (JSON with the registers), writes its
// report, and applies it to the connected unit the safe way (Link::writeCompensation: read first,
// write, read back; a unit that already holds a compensation asks whether to combine or replace),
// with a roll-back.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QFutureWatcher>
#include <QWidget>
#include <nlohmann/json.hpp>

#include "imuwb/calib/imu_static.hpp"
#include "imuwb/calib/magnetometer.hpp"
#include "imuwb/calib/registers.hpp"
#include "imuwb/calib/temperature.hpp"
#include "imuwb/link/types.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QStackedWidget;

namespace imuwb::link {
class Link;
}

namespace imuwb::ui {

class SessionDocument;
class PlotView;

// What a fit run returns (worker thread -> GUI thread).
struct CalibrationOutcome {
    enum class Kind { Mag3d, MagPlanar, Temperature, Imu } kind = Kind::Mag3d;
    QString error;  // the session lacks what the fit needs
    calib::MagCalibration mag;
    std::vector<Eigen::Vector3d> raw_gauss;
    calib::TemperatureCalibration temp;
    calib::ImuCalibration imu;
};

class CalibrationPage : public QWidget {
    Q_OBJECT
  public:
    // `link_of` gives the live link (may be null or not streaming) when Apply is pressed.
    CalibrationPage(SessionDocument* doc, std::function<link::Link*()> link_of,
                    QWidget* parent = nullptr);
    ~CalibrationPage() override;

    void fit();  // with the chosen kind, on the loaded session
    void setKind(CalibrationOutcome::Kind k);
    bool busy() const;
    void cancelAndWait();
    const std::optional<CalibrationOutcome>& outcome() const { return outcome_; }
    // The calibration file (what Save writes; "applied" once it went to a unit). Empty before a
    // successful fit.
    const nlohmann::json& calibrationJson() const { return json_; }
    QString saveCalibration(const QString& path) const;  // "" or a message naming the file
    QString writeReport(const QString& path) const;      // blocking; the button runs it off-thread
    void applyToUnit();
    void rollBack();
    QString summary() const;  // the text shown
    QString statusText() const;
    std::vector<PlotView*> plots() const;

  signals:
    void fitted();
    void applyFinished(bool ok);

  protected:
    void resizeEvent(QResizeEvent* event) override;

  private:
    void onFitFinished();
    void showOutcome();
    void showMag();
    void showTemperature();
    void showImu();
    void onCompensation(const link::CompensationReport& r);
    void nextTransaction();
    void setStatus(const QString& s);

    SessionDocument* doc_;
    std::function<link::Link*()> link_of_;
    QComboBox* kind_ = nullptr;
    QComboBox* channel_ = nullptr;
    QPushButton* fit_ = nullptr;
    QPushButton* save_ = nullptr;
    QPushButton* report_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* rollback_ = nullptr;
    QCheckBox* flash_ = nullptr;
    QLabel* status_ = nullptr;
    QPlainTextEdit* text_ = nullptr;
    QStackedWidget* stack_ = nullptr;
    std::vector<PlotView*> mag_plots_;
    PlotView* temp_plot_ = nullptr;
    QFutureWatcher<CalibrationOutcome> watcher_;
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::optional<CalibrationOutcome> outcome_;
    nlohmann::json json_;
    // The apply / roll-back transactions in flight.
    enum class Step { Idle, Read, Write } step_ = Step::Idle;
    bool rolling_back_ = false;
    std::vector<calib::RegisterValue> queue_, before_, written_;
    link::Link* connected_ = nullptr;
};

}  // namespace imuwb::ui
