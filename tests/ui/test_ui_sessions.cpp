// The workstation driven offscreen through its real MainWindow: open each kind of file from
// ../shared/data, let the analysis run in its worker, and check that what the window shows (the
// statistics table, the Allan plot, the parameter table) is what `imuwb analyze` prints for the
// same input.
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QLogValueAxis>
#include <QPushButton>
#include <QTableWidget>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "allan_view.hpp"
#include "cli/cli.hpp"
#include "main_window.hpp"
#include "open_options_dialog.hpp"
#include "overview_view.hpp"
#include "parameter_view.hpp"
#include "ui_test_util.hpp"

namespace {

using imuwb::ui::MainWindow;
using imuwb::ui::WindowOptions;

WindowOptions analysis_only() {
    WindowOptions o;
    o.live = false;
    o.confirm_close = false;
    o.restore_settings = false;
    return o;
}

// Opens `path` and waits for its analysis; false (with a message) on failure.
::testing::AssertionResult open_and_analyse(MainWindow& w, const std::string& path,
                                            int timeout_ms = 60000) {
    w.openFile(QString::fromStdString(path));
    const bool done = imuwb::test::wait_for(
        [&] {
            return !w.document()->busy() &&
                   (w.document()->report() || w.statusText().contains(QLatin1String("rror")));
        },
        timeout_ms);
    if (!done || !w.document()->report() || w.document()->path() != QString::fromStdString(path))
        return ::testing::AssertionFailure() << path << ": no analysis within " << timeout_ms
                                             << " ms; status: " << w.statusText().toStdString();
    return ::testing::AssertionSuccess();
}

nlohmann::json cli_analyze(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    std::vector<std::string> a = {"analyze"};
    a.insert(a.end(), args.begin(), args.end());
    a.push_back("--json");
    const int rc = imuwb::cli::run(a, out, err);
    EXPECT_EQ(rc, 0) << err.str();
    return rc == 0 ? nlohmann::json::parse(out.str()) : nlohmann::json();
}

double rel(double a, double b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// Every resolved cell of the window's parameter table (SI units, "fit, else slope") against the
// CLI's fit/slope value of the same channel and term.
void expect_table_matches_cli(const MainWindow& w, const nlohmann::json& cli) {
    const auto& data = w.parameters()->data();
    int compared = 0;
    for (const auto& sec : data.sections)
        for (const auto& row : sec.rows)
            for (std::size_t i = 0; i < row.cells.size(); ++i) {
                const auto& cell = row.cells[i];
                const nlohmann::json* ch = nullptr;
                for (const auto& c : cli["channels"])
                    if (c["name"] == row.channels[i]) ch = &c;
                ASSERT_NE(ch, nullptr) << row.channels[i] << " missing from the CLI output";
                const auto& n = (*ch)["noise"];
                if (row.key == "sigma_min") {
                    ASSERT_TRUE(cell.resolved);
                    EXPECT_LT(rel(cell.value, n["sigma_min"].get<double>()), 1e-9)
                        << row.channels[i];
                    ++compared;
                    continue;
                }
                const auto& term = n[cell.method == "fit" ? "fit" : "slope"]["terms"][row.key];
                EXPECT_EQ(cell.resolved, term["resolved"].get<bool>())
                    << row.channels[i] << " " << row.key;
                if (cell.resolved && term["resolved"].get<bool>()) {
                    EXPECT_LT(rel(cell.value, term["value"].get<double>()), 1e-9)
                        << row.channels[i] << " " << row.key;
                    ++compared;
                }
            }
    EXPECT_GT(compared, 0) << "no resolved parameter to compare";
}

struct SharedFile {
    const char* path;
    const char* loader_hint;  // part of the loader name the window reports
};

class OpensSharedFile : public ::testing::TestWithParam<SharedFile> {};

TEST_P(OpensSharedFile, ShowsWhatTheLoaderFoundAndTheCliNumbers) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(file, GetParam().path);
    MainWindow w(nullptr, analysis_only());
    w.show();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    const auto s = w.document()->session();
    const auto r = w.document()->report();
    ASSERT_TRUE(s && r);
    // The session panel names the loader and the clock it used.
    const QString info =
        w.findChild<QWidget*>(QStringLiteral("sessionInfo"))->property("plainText").toString();
    EXPECT_TRUE(info.contains(QString::fromStdString(s->report.loader))) << info.toStdString();
    EXPECT_TRUE(info.contains(QString::fromStdString(s->report.clock))) << info.toStdString();
    EXPECT_TRUE(info.contains(QLatin1String(GetParam().loader_hint))) << info.toStdString();
    for (const auto& warning : s->report.warnings)
        EXPECT_TRUE(info.contains(QString::fromStdString(warning)));
    // The overview plots every group the session has, decimated to at most 4 points a pixel.
    auto* gyro = w.overview()->plot(imuwb::ui::Group::Gyro);
    if (s->find("gyro_x")) {
        ASSERT_EQ(gyro->traceCount(), 3);
        EXPECT_GT(gyro->drawnPoints(0).size(), 1);
        EXPECT_LE(gyro->drawnPoints(0).size(), 4 * 2000 + 4);
    }
    // The statistics table: one row per analysed channel, the mean as the CLI prints it.
    const auto cli = cli_analyze({file.string(), "--datasheet", "VN-100"});
    auto* table = w.overview()->statsTable();
    ASSERT_EQ(table->rowCount(), static_cast<int>(cli["channels"].size()));
    w.overview()->findChild<QComboBox*>(QStringLiteral("overviewUnit0"))->setCurrentIndex(0);
    for (int row = 0; row < table->rowCount(); ++row) {
        const auto& c = cli["channels"][static_cast<std::size_t>(row)];
        EXPECT_EQ(table->item(row, 0)->text().toStdString(), c["name"].get<std::string>());
        EXPECT_EQ(table->item(row, 2)->text().toULongLong(),
                  c["stats"]["count"].get<unsigned long long>());
        if (c["name"].get<std::string>().rfind("gyro", 0) == 0) {
            EXPECT_LT(rel(table->item(row, 3)->text().toDouble(), c["stats"]["mean"].get<double>()),
                      1e-5)
                << c["name"];
        }
    }
    if (!w.parameters()->data().sections.empty()) expect_table_matches_cli(w, cli);
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, OpensSharedFile,
    ::testing::Values(SharedFile{"vnymr-course-sample/imu_data.txt", "vectornav"},
                      SharedFile{"serial-captures/ascii-only.bin", "vectornav"},
                      SharedFile{"serial-captures/both-streams.bin", "vectornav"},
                      SharedFile{"moving-raw/0513test.bin", "vectornav"},
                      SharedFile{"raw-logs/dead_reckoning_circle.txt", "vectornav"},
                      SharedFile{"csv-export/stationary_data_5min_0.csv", "csv"},
                      SharedFile{"ros1-bag-custom-msg/nitin.bag", "ros1"},
                      SharedFile{"ros1-bag-raw-string/imu.bag", "ros1"},
                      SharedFile{"ros2-sqlite/Adrian_stationary_0.db3", "ros2"},
                      SharedFile{"ros2-mcap/11sec_motion_0.mcap", "mcap"},
                      SharedFile{"matlab/stationary_imu_data.mat", "mat"}),
    [](const ::testing::TestParamInfo<SharedFile>& p) {
        std::string n = p.param.path;
        for (char& ch : n)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return n;
    });

TEST(SessionAnalysis, SelectedRangeIsWhatTheAllanAndTableUse) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(file, "matlab/stationary_imu_data.mat");
    MainWindow w(nullptr, analysis_only());
    w.show();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    // Cut the bumps near 4.2 s and 227-229 s out of the stationary record.
    w.overview()->setSelection(230.0, 1140.0);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto r = w.document()->report();
            return !w.document()->busy() && r && std::abs(r->t_begin - 230.0) < 0.05;
        },
        60000))
        << w.statusText().toStdString();
    const auto r = w.document()->report();
    EXPECT_NEAR(r->t_end, 1140.0, 0.05);
    auto* plot = w.allan()->plot();
    EXPECT_EQ(plot->curveCount(), 3);  // gyro x, y, z overlaid
    EXPECT_GT(plot->errorBarCount(), 30);
    EXPECT_GE(plot->asymptoteCount(), 3);  // at least N of every axis
    // The term labels of three overlaid axes (N x, N y, N z at about the same place, ...): drawn
    // where no two overlap, all inside the plot area (issue 11: they ran into each other).
    w.tabs()->setCurrentWidget(w.allan());
    plot->resize(900, 600);
    (void)plot->grab();  // paints, placing the labels
    const auto& rects = plot->labelRects();
    EXPECT_GE(rects.size(), 3u);
    const QRectF area = plot->chart()->plotArea();
    for (std::size_t i = 0; i < rects.size(); ++i) {
        EXPECT_TRUE(area.contains(rects[i])) << i;
        for (std::size_t k = i + 1; k < rects.size(); ++k)
            EXPECT_FALSE(rects[i].intersects(rects[k])) << i << " and " << k;
    }
    EXPECT_TRUE(plot->pointText(0, 0).contains(QStringLiteral("tau")));
    EXPECT_TRUE(plot->pointText(0, 0).contains(QStringLiteral("noise type")));
    // The whole curve spans several decades: Qt's decade labels alone. Zoomed to less than two
    // decades on each axis, 2 and 5 of each decade are labelled too (issue 11: a zoom left "1"
    // and "10"), in the decade labels' formats.
    EXPECT_TRUE(plot->minorLabels(Qt::Horizontal).isEmpty());
    auto* lx = qobject_cast<QLogValueAxis*>(plot->chart()->axes(Qt::Horizontal).front());
    auto* ly = qobject_cast<QLogValueAxis*>(plot->chart()->axes(Qt::Vertical).front());
    ASSERT_TRUE(lx && ly);
    lx->setRange(1.5, 40.0);
    ly->setRange(2.1e-4, 9e-4);
    (void)plot->grab();
    EXPECT_EQ(plot->minorLabels(Qt::Horizontal),
              QStringList({QStringLiteral("2"), QStringLiteral("5"), QStringLiteral("20")}));
    EXPECT_EQ(plot->minorLabels(Qt::Vertical), QStringList({QStringLiteral("5.0e-04")}));
    ly->setRange(1.5e-4, 9e-4);
    (void)plot->grab();
    EXPECT_EQ(plot->minorLabels(Qt::Vertical),
              QStringList({QStringLiteral("2.0e-04"), QStringLiteral("5.0e-04")}));
    plot->resetZoom();
    // Each asymptote is drawn solid only over the span it was read from.
    for (const auto& s : plot->asymptoteSpans()) {
        const auto* c = r->find(s.channel);
        ASSERT_NE(c, nullptr);
        const auto& fit = c->noise->fit[s.term];
        const auto& e = fit.resolved ? fit : c->noise->slope[s.term];
        EXPECT_GE(s.tau_lo, e.tau_lo * (1 - 1e-12)) << s.channel;
        EXPECT_LE(s.tau_hi, e.tau_hi * (1 + 1e-12)) << s.channel;
    }
    // The 24 s disturbance of gyro_x and gyro_y is drawn as its own bump.
    EXPECT_GE(plot->periodicCount(), 2);
    // The fitted model is drawn whole for each axis, its misfit spans are the fit's, and a
    // fitted point's hover text gives its ratio to the model.
    EXPECT_EQ(plot->modelCurveCount(), 3);
    std::size_t misfits = 0;
    for (const auto& c : r->channels)
        if (c.name.starts_with("gyro_") && c.noise && c.noise->status == imuwb::Status::Ok)
            for (const auto& f : c.noise->fit.adequacy.misfits)
                misfits += f.below_filter ? 0 : 1;
    EXPECT_EQ(plot->misfits().size(), misfits);
    bool ratio_shown = false;
    for (int i = 0; i < 40 && !ratio_shown; ++i)
        ratio_shown = plot->pointText(0, i).contains(QStringLiteral("data / model"));
    EXPECT_TRUE(ratio_shown) << plot->pointText(0, 20).toStdString();
    // The Parameters tab says how well the model fits each axis.
    EXPECT_TRUE(w.parameters()->notesText().contains(QStringLiteral("chi2/dof")))
        << w.parameters()->notesText().toStdString();
    // The finished run says so.
    EXPECT_EQ(w.allan()->progressText(), QStringLiteral("done"));
    const auto cli = cli_analyze({file.string(), "--datasheet", "VN-100", "--range", "230:1140"});
    EXPECT_EQ(cli["channels"][0]["stats"]["count"].get<std::size_t>(), r->samples);
    expect_table_matches_cli(w, cli);
    // The datasheet marks: every gyro N cell was compared with the VN-100 figure.
    const auto& data = w.parameters()->data();
    ASSERT_FALSE(data.sections.empty());
    EXPECT_EQ(data.datasheet, "VN-100");
    for (const auto& row : data.sections.front().rows)
        if (row.key == "N") {
            EXPECT_FALSE(row.spec.empty());
            for (const auto& c : row.cells)
                EXPECT_FALSE(c.verdict.empty());
        }
    // A unit picked by the user converts the shown values (deg/sqrt(h) = rad/s/sqrt(Hz) * 60 *
    // 180/pi).
    const double si = data.sections.front().rows[1].cells[0].value;
    w.parameters()->setUnit("gyro", "N", "deg/sqrt(h)");
    EXPECT_NEAR(w.parameters()->data().sections.front().rows[1].cells[0].value,
                si * 60.0 * 180.0 / M_PI, 1e-9 * si * 3437.0);
    auto* table = w.parameters()->table("gyro");
    ASSERT_NE(table, nullptr);
    // The VN-100's noise density is a typical figure: the ratio, never within or outside spec.
    const QString n_cell = table->item(1, imuwb::ui::ParameterView::kFirstChannelColumn)->text();
    EXPECT_TRUE(n_cell.contains(QStringLiteral("x typical"))) << n_cell.toStdString();
    EXPECT_FALSE(n_cell.contains(QStringLiteral("within")) ||
                 n_cell.contains(QStringLiteral("outside")) ||
                 n_cell.contains(QStringLiteral("marginal")))
        << n_cell.toStdString();
    // The datasheet figure is in view beside the values at 1280x720, not scrolled off.
    w.resize(1280, 720);
    for (int i = 0; i < w.tabs()->count(); ++i)
        if (w.tabs()->widget(i) == w.parameters() ||
            w.tabs()->widget(i)->isAncestorOf(w.parameters()))
            w.tabs()->setCurrentIndex(i);
    QCoreApplication::processEvents();
    ASSERT_TRUE(table->isVisible());
    const int ds = imuwb::ui::ParameterView::kDatasheetColumn;
    EXPECT_EQ(table->horizontalHeaderItem(ds)->text(), QStringLiteral("datasheet"));
    EXPECT_FALSE(table->item(1, ds)->text().isEmpty());
    EXPECT_LE(table->columnViewportPosition(ds) + table->columnWidth(ds),
              table->viewport()->width())
        << "the datasheet column is off screen";
}

TEST(SessionAnalysis, EstimatorChangeRerunsAndCancelStopsTheWorker) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(file, "matlab/stationary_imu_data.mat");
    MainWindow w(nullptr, analysis_only());
    w.show();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    auto* est = w.allan()->findChild<QComboBox*>(QStringLiteral("allanEstimator"));
    est->setCurrentText(QStringLiteral("mdev"));
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto r = w.document()->report();
            return !w.document()->busy() && r &&
                   r->channels.front().allan.estimator == imuwb::analysis::Estimator::MDEV;
        },
        60000));
    // Run with the densest grid, then cancel before the worker can finish.
    w.allan()->findChild<QComboBox*>(QStringLiteral("allanGrid"))->setCurrentIndex(2);
    w.runAnalysisNow();
    ASSERT_TRUE(w.document()->analyzing());
    w.document()->cancel();
    ASSERT_TRUE(imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000));
    EXPECT_TRUE(w.statusText().contains(QStringLiteral("cancelled")))
        << w.statusText().toStdString();
    // The previous report is still shown: nothing half-computed replaced it.
    EXPECT_EQ(w.document()->report()->channels.front().allan.estimator,
              imuwb::analysis::Estimator::MDEV);
}

TEST(SessionAnalysis, StationaryPartButtonSkipsTheDisturbedStartOfTheMatlabFile) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(file, "matlab/stationary_imu_data.mat");
    MainWindow w(nullptr, analysis_only());
    w.show();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    auto* button = w.overview()->findChild<QPushButton*>(QStringLiteral("selectStationary"));
    ASSERT_NE(button, nullptr);
    ASSERT_TRUE(button->isEnabled()) << "the file's disturbed start was not found";
    EXPECT_TRUE(button->toolTip().contains(QStringLiteral("not stationary at")))
        << button->toolTip().toStdString();
    const auto proposed = w.document()->report()->stationarity.proposed;
    QTest::mouseClick(button, Qt::LeftButton);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto r = w.document()->report();
            return !w.document()->busy() && r && std::abs(r->t_begin - proposed.begin) < 0.1;
        },
        60000))
        << "the analysis did not move to the stationary part " << proposed.begin << ".."
        << proposed.end << " s";
    EXPECT_GT(w.document()->report()->t_begin, 225.0);
}

TEST(SessionAnalysis, BadFileGivesAClearMessageAndKeepsTheWindowUsable) {
    imuwb::test::ui_app();
    const auto dir = imuwb::test::scratch_dir("ui_bad_file");
    const auto bad = dir / "broken.bag";
    {
        std::ofstream out(bad, std::ios::binary);
        out << "#ROSBAG V2.0\n" << std::string(40, '\x07');
    }
    MainWindow w(nullptr, analysis_only());
    w.openFile(QString::fromStdString(bad.string()));
    ASSERT_TRUE(imuwb::test::wait_for([&] { return !w.document()->busy(); }, 30000));
    EXPECT_FALSE(w.document()->session());
    EXPECT_TRUE(w.statusText().contains(QStringLiteral("broken.bag")))
        << w.statusText().toStdString();
}

}  // namespace

// File > Open with Options (issue 11, item 5): the settings a loader's warning names. A bare
// column of numbers in deg/s at 100 Hz: without options it loads at the 40 Hz guess as an
// unknown quantity and the Session panel points to the dialog; with rate 100, gyro and deg/s it
// is a 100 Hz gyro channel in rad/s. A bad MATLAB column layout is refused before loading.
TEST(SessionAnalysis, OpenWithOptionsSetsWhatTheWarningsName) {
    imuwb::test::ui_app();
    const auto dir = imuwb::test::scratch_dir("ui_open_options");
    const auto file = dir / "column.txt";
    {
        std::ofstream f(file);
        for (int i = 0; i < 2000; ++i)
            f << (i % 2 ? "0.5\n" : "-0.5\n");
    }
    MainWindow w(nullptr, analysis_only());
    w.show();
    w.openFile(QString::fromStdString(file.string()));
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] { return w.document()->session() && !w.document()->loading(); }, 60000));
    const auto plain = w.document()->session();
    EXPECT_NEAR(plain->rate_hz, 40.0, 1e-9);
    imuwb::ui::OpenOptionsDialog d(QString::fromStdString(file.string()));
    d.rateBox()->setValue(100.0);
    d.quantityBox()->setCurrentIndex(1);  // gyro
    d.unitEdit()->setText(QStringLiteral("deg/s"));
    QString why;
    auto req = d.request(&why);
    ASSERT_TRUE(req) << why.toStdString();
    w.openRequest(*req);
    ASSERT_TRUE(imuwb::test::wait_for(
        [&] {
            const auto s = w.document()->session();
            return s && s != plain && !w.document()->loading();
        },
        60000));
    const auto s = w.document()->session();
    EXPECT_NEAR(s->rate_hz, 100.0, 1e-9);
    ASSERT_FALSE(s->channels.empty());
    EXPECT_EQ(s->channels.front().quantity, imuwb::session::Quantity::AngularRate);
    EXPECT_NEAR(std::fabs(s->channels.front().values.front()), 0.5 * M_PI / 180.0, 1e-12);
    // Refused, saying which field and why, before anything is loaded.
    d.matColumnsEdit()->setText(QStringLiteral("time,gyro_x,nonsense_q"));
    EXPECT_FALSE(d.request(&why));
    EXPECT_TRUE(why.startsWith(QStringLiteral("MATLAB columns:"))) << why.toStdString();
    d.matColumnsEdit()->clear();
    d.quantityBox()->setCurrentIndex(0);
    EXPECT_FALSE(d.request(&why));  // a unit without a quantity
    EXPECT_TRUE(why.startsWith(QStringLiteral("in unit:"))) << why.toStdString();
}

// The column cache from the workstation: a file decoded for the first time is shown and
// analysed while its cache is written beside it; the next open reads the cache and shows the
// same numbers. (The threshold is lowered so that a small real recording counts as large.)
TEST(SessionAnalysis, ColumnCacheIsWrittenBesideTheAnalysisAndReadOnTheNextOpen) {
    imuwb::test::ui_app();
    IMUWB_REQUIRE_SHARED(shared, "ros1-bag-raw-string/imu.bag");
    const auto dir = imuwb::test::scratch_dir("ui_column_cache");
    const auto file = dir / "imu.bag";
    std::filesystem::copy_file(shared, file);
    struct Threshold {  // unset again whatever happens: other tests open the shared files
        Threshold() { ::setenv("IMUWB_COLUMN_CACHE_MIN_MB", "0", 1); }
        ~Threshold() { ::unsetenv("IMUWB_COLUMN_CACHE_MIN_MB"); }
    } threshold;
    MainWindow w(nullptr, analysis_only());
    w.show();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    ASSERT_TRUE(imuwb::test::wait_for([&] { return !w.document()->writingCache(); }, 30000));
    const std::string cache = file.string() + ".imuwbcache";
    EXPECT_EQ(w.document()->columnCacheNote().toStdString(), "written to " + cache);
    ASSERT_TRUE(std::filesystem::exists(cache));
    auto info = [&] {
        return w.findChild<QWidget*>(QStringLiteral("sessionInfo"))
            ->property("plainText")
            .toString()
            .toStdString();
    };
    EXPECT_NE(info().find("column cache: written to " + cache), std::string::npos) << info();
    const auto first = w.document()->report();
    ASSERT_TRUE(open_and_analyse(w, file.string()));
    EXPECT_EQ(w.document()->columnCacheNote().toStdString(), "read from " + cache);
    EXPECT_NE(info().find("column cache: read from " + cache), std::string::npos) << info();
    EXPECT_FALSE(w.document()->writingCache());
    const auto second = w.document()->report();
    ASSERT_EQ(first->channels.size(), second->channels.size());
    for (std::size_t i = 0; i < first->channels.size(); ++i) {
        EXPECT_EQ(first->channels[i].stats.mean, second->channels[i].stats.mean);
        ASSERT_EQ(first->channels[i].allan.points.size(), second->channels[i].allan.points.size());
        for (std::size_t k = 0; k < first->channels[i].allan.points.size(); ++k)
            EXPECT_EQ(first->channels[i].allan.points[k].dev,
                      second->channels[i].allan.points[k].dev);
    }
}
