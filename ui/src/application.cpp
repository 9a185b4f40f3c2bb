#include "imuwb/ui/application.hpp"

#include <sys/resource.h>

#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QSettings>
#include <QTimer>

#include "main_window.hpp"
#include "session_document.hpp"

namespace imuwb::ui {

int run_application(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("IMU Workbench"));
    QApplication::setOrganizationDomain(QStringLiteral("imuworkbench.example"));
    QApplication::setApplicationName(QStringLiteral("imu-workbench"));
    QApplication::setApplicationVersion(QStringLiteral(IMUWB_VERSION));

    QCommandLineParser cli;
    cli.setApplicationDescription(QStringLiteral(
        "IMU Workbench: live VN-100 acquisition and the characterisation of IMU recordings.\n"
        "Without FILE it connects to the Simulated VN-100 and opens the bundled sample session\n"
        "(first launch) or the last file."));
    cli.addHelpOption();
    cli.addVersionOption();
    QCommandLineOption no_sim(QStringLiteral("no-sim"),
                              QStringLiteral("Do not connect to the Simulated VN-100 at start."));
    cli.addOption(no_sim);
    QCommandLineOption timings(
        QStringLiteral("timings"),
        QStringLiteral("Print when FILE is shown and when its analysis is done (seconds since "
                       "start, and the peak memory), then quit: tests/bench/day.sh uses it."));
    cli.addOption(timings);
    cli.addPositionalArgument(QStringLiteral("FILE"),
                              QStringLiteral("A session or recording to open (any format)."));
    cli.process(app);

    WindowOptions opt;
    opt.connect_sim = !cli.isSet(no_sim);
    MainWindow window(nullptr, opt);
    window.show();
    const QStringList files = cli.positionalArguments();
    if (cli.isSet(timings)) {
        QElapsedTimer clock;
        clock.start();
        auto print = [clock](const char* what) {
            rusage u{};
            getrusage(RUSAGE_SELF, &u);
            std::fprintf(stderr, "%s after %.2f s (peak RSS %ld MiB)\n", what,
                         static_cast<double>(clock.nsecsElapsed()) * 1e-9, u.ru_maxrss / 1024);
        };
        // The window draws the new session's plots in the slot of loaded(): shown after it.
        QObject::connect(window.document(), &SessionDocument::loaded, &window,
                         [print] { QTimer::singleShot(0, [print] { print("shown"); }); });
        QObject::connect(window.document(), &SessionDocument::analysisFinished, &window, [print] {
            print("analysed");
            QTimer::singleShot(0, qApp, &QApplication::quit);
        });
        QObject::connect(window.document(), &SessionDocument::loadFailed, &window,
                         [](const QString& m) {
                             std::fprintf(stderr, "failed: %s\n", qPrintable(m));
                             QApplication::exit(1);
                         });
    }
    if (!files.isEmpty()) {
        window.openFile(files.front());
    } else {
        const QStringList recent = QSettings().value(QStringLiteral("files/recent")).toStringList();
        // First launch: the bundled sample session; later: the last file opened.
        if (!recent.isEmpty() && QFileInfo::exists(recent.front()))
            window.openFile(recent.front());
        else
            window.openSampleSession();
    }
    return QApplication::exec();
}

}  // namespace imuwb::ui
