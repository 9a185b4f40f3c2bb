#include "imuwb/ui/application.hpp"

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSettings>

#include "main_window.hpp"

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
    cli.addPositionalArgument(QStringLiteral("FILE"),
                              QStringLiteral("A session or recording to open (any format)."));
    cli.process(app);

    WindowOptions opt;
    opt.connect_sim = !cli.isSet(no_sim);
    MainWindow window(nullptr, opt);
    window.show();
    const QStringList files = cli.positionalArguments();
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
