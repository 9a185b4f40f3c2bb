#pragma once
// The workstation's main window: Live (connection + dashboard), Overview, Allan, Parameters and
// Calibration pages; File menu (open, recent, sample session, exports), drag and drop, a non-modal
// progress bar with Cancel in the status bar, settings and layout persisted with QSettings.
#include <memory>

#include <QLabel>
#include <QMainWindow>
#include <QProgressBar>
#include <QPushButton>
#include <QTabWidget>
#include <QTimer>

#include "open_options_dialog.hpp"
#include "session_document.hpp"

class QPlainTextEdit;
class QMenu;

namespace imuwb::ui {

class OverviewView;
class AllanView;
class ParameterView;
class LivePage;
class PlotView;
class CalibrationPage;

struct WindowOptions {
    bool live = true;           // create the live page's link (tests of the analysis half: false)
    bool connect_sim = false;   // connect to the simulated VN-100 at start
    bool confirm_close = true;  // ask before closing during a computation or recording
    bool restore_settings = true;
};

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(QWidget* parent = nullptr, WindowOptions options = {});
    ~MainWindow() override;

    void openFile(const QString& path);
    // The file with the loader options of File > Open with Options.
    void openRequest(const LoadRequest& request);
    // Offers the bundled sample session (loads it); false when it is not installed.
    bool openSampleSession();
    SessionDocument* document() const { return doc_; }
    OverviewView* overview() const { return overview_; }
    AllanView* allan() const { return allan_; }
    ParameterView* parameters() const { return params_; }
    LivePage* live() const { return live_; }
    CalibrationPage* calibration() const { return calib_; }
    QTabWidget* tabs() const { return tabs_; }
    // The plots of the current page (what File > Export plot saves).
    std::vector<PlotView*> currentPlots() const;
    // Exports. Each returns "" or a message naming the file.
    QString exportPlot(PlotView* plot, const QString& path, QSize png_size = {});
    QString exportTable(const QString& path);
    QString exportKalibr(const QString& path, double inflation);
    QString exportSession(const QString& path);
    // The lab report (PDF or HTML by extension) of the loaded session and its analysis, the same
    // document `imuwb report` writes. Blocking; the File menu runs it in a worker thread.
    QString exportReport(const QString& path);
    // Copies the current page's first plot (image) or the parameter table (text) to the clipboard.
    void copyToClipboard();
    // Requests an analysis with the current settings (debounced).
    void scheduleAnalysis();
    void runAnalysisNow();
    QString statusText() const;

  protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

  private:
    void buildMenus();
    void buildStatusBar();
    void updateRecentMenu();
    void addRecent(const QString& path);
    void onLoaded();
    void onAnalysisFinished();
    void showSessionInfo();
    void setBusyUi(bool busy);
    void saveSettings() const;
    void restoreSettings();
    void setDark(bool dark);
    void showAbout();
    void exportPlotDialog();
    void exportTableDialog();
    void exportKalibrDialog();
    void exportReportDialog();
    void exportSessionDialog();
    void openDialog();
    void openWithOptionsDialog();

    WindowOptions options_;
    SessionDocument* doc_ = nullptr;
    QTabWidget* tabs_ = nullptr;
    LivePage* live_ = nullptr;
    OverviewView* overview_ = nullptr;
    AllanView* allan_ = nullptr;
    ParameterView* params_ = nullptr;
    CalibrationPage* calib_ = nullptr;
    QPlainTextEdit* info_ = nullptr;
    QMenu* recent_ = nullptr;
    QLabel* status_ = nullptr;
    QLabel* live_status_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QPushButton* open_recording_ = nullptr;  // shown after a recording stops
    QTimer debounce_;
    bool dark_ = false;
};

}  // namespace imuwb::ui
