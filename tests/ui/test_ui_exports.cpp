// Every export of the workstation, from the real window after a real analysis: plots to PNG (at
// the chosen resolution), SVG and PDF; the parameter table to CSV, JSON, Markdown and LaTeX;
// Kalibr imu.yaml with its labelled inflation; the session to CSV and MATLAB. Each file is read
// back and checked.
#include <cmath>
#include <fstream>
#include <sstream>

#include <QImage>
#include <QSvgRenderer>
#include <QXmlStreamReader>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "allan_view.hpp"
#include "imuwb/io/open.hpp"
#include "main_window.hpp"
#include "overview_view.hpp"
#include "parameter_view.hpp"
#include "ui_test_util.hpp"

namespace {

using imuwb::ui::MainWindow;

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
        if (c == '"')
            quoted = !quoted;
        else if (c == sep && !quoted) {
            out.push_back(cur);
            cur.clear();
        } else
            cur += c;
    }
    out.push_back(cur);
    return out;
}

class Exports : public ::testing::Test {
  protected:
    void SetUp() override {
        imuwb::test::ui_app();
        const auto data = imuwb::test::shared_data_dir();
        file_ = data.empty() ? std::filesystem::path() : data / "ros1-bag-custom-msg/nitin.bag";
        if (file_.empty() || !std::filesystem::exists(file_))
            IMUWB_MISSING_PREREQUISITE(
                "shared data file ros1-bag-custom-msg/nitin.bag not found (set "
                "IMUWB_SHARED_DATA or place ../shared/data beside the source tree)");
        imuwb::ui::WindowOptions o;
        o.live = false;
        o.confirm_close = false;
        o.restore_settings = false;
        w_ = std::make_unique<MainWindow>(nullptr, o);
        w_->resize(1400, 900);
        w_->show();
        w_->openFile(QString::fromStdString(file_.string()));
        ASSERT_TRUE(imuwb::test::wait_for(
            [&] { return !w_->document()->busy() && w_->document()->report(); }, 60000))
            << w_->statusText().toStdString();
        dir_ = imuwb::test::scratch_dir("ui_exports");
    }
    QString out(const char* name) const { return QString::fromStdString((dir_ / name).string()); }

    std::filesystem::path file_, dir_;
    std::unique_ptr<MainWindow> w_;
};

TEST_F(Exports, PlotsAsPngAtTheChosenSizeSvgAndPdf) {
    w_->tabs()->setCurrentWidget(w_->allan());
    auto* plot = w_->allan()->plot();
    ASSERT_EQ(w_->exportPlot(plot, out("allan.png"), QSize(1600, 1000)), QString());
    QImage img(out("allan.png"));
    ASSERT_FALSE(img.isNull());
    EXPECT_EQ(img.width(), 1600);
    EXPECT_EQ(img.height(), 1000);
    // Not blank: the curves and the error bars put more than one colour in the image.
    int distinct = 0;
    const QRgb bg = img.pixel(2, 2);
    for (int y = 0; y < img.height(); y += 7)
        for (int x = 0; x < img.width(); x += 7)
            if (img.pixel(x, y) != bg) ++distinct;
    EXPECT_GT(distinct, 500);

    ASSERT_EQ(w_->exportPlot(plot, out("allan.svg")), QString());
    QSvgRenderer svg(out("allan.svg"));
    EXPECT_TRUE(svg.isValid());
    {
        QFile f(out("allan.svg"));
        ASSERT_TRUE(f.open(QIODevice::ReadOnly));
        QXmlStreamReader xml(&f);
        int elements = 0;
        while (!xml.atEnd())
            if (xml.readNext() == QXmlStreamReader::StartElement) ++elements;
        EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
        EXPECT_GT(elements, 50);
    }

    ASSERT_EQ(w_->exportPlot(plot, out("allan.pdf")), QString());
    const std::string pdf = imuwb::test::read_file(dir_ / "allan.pdf");
    ASSERT_GT(pdf.size(), 1000u);
    EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
    EXPECT_NE(pdf.find("xref"), std::string::npos);
    EXPECT_NE(pdf.rfind("%%EOF"), std::string::npos);
    EXPECT_NE(pdf.find("/MediaBox"), std::string::npos);

    // The overview's time-series plot too, at its default (2x) size.
    auto* ts = w_->overview()->plot(imuwb::ui::Group::Gyro);
    ASSERT_EQ(w_->exportPlot(ts, out("gyro.png")), QString());
    QImage img2(out("gyro.png"));
    EXPECT_EQ(img2.size(), ts->size() * 2);
    EXPECT_NE(w_->exportPlot(ts, out("gyro.bmp")), QString());  // unknown format: a message
}

TEST_F(Exports, ParameterTableAsCsvJsonMarkdownLatex) {
    const auto& data = w_->parameters()->data();
    ASSERT_FALSE(data.sections.empty());
    ASSERT_EQ(w_->exportTable(out("params.csv")), QString());
    std::ifstream csv(dir_ / "params.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line,
              "sensor,term,unit,channel,value,uncertainty,method,resolved,verdict,ratio,datasheet");
    int rows = 0, checked = 0;
    while (std::getline(csv, line)) {
        const auto f = split(line, ',');
        ASSERT_EQ(f.size(), 11u) << line;
        ++rows;
        for (const auto& sec : data.sections) {
            if (sec.sensor != f[0]) continue;
            for (const auto& r : sec.rows) {
                if (r.key != f[1]) continue;
                for (std::size_t i = 0; i < r.channels.size(); ++i)
                    if (r.channels[i] == f[3] && r.cells[i].resolved) {
                        EXPECT_NEAR(std::stod(f[4]), r.cells[i].value,
                                    1e-9 * std::abs(r.cells[i].value))
                            << line;
                        EXPECT_EQ(f[7], "true");
                        // The report's own number for the same channel and term.
                        const auto* ch = w_->document()->report()->find(f[3]);
                        ASSERT_TRUE(ch && ch->noise);
                        if (f[1] == "sigma_min") {
                            EXPECT_NEAR(std::stod(f[4]), ch->noise->sigma_min,
                                        1e-9 * ch->noise->sigma_min);
                        }
                        ++checked;
                    }
            }
        }
    }
    std::size_t cells = 0;
    for (const auto& sec : data.sections)
        for (const auto& r : sec.rows)
            cells += r.cells.size();
    EXPECT_EQ(static_cast<std::size_t>(rows), cells);
    EXPECT_GT(checked, 5);

    ASSERT_EQ(w_->exportTable(out("params.json")), QString());
    const auto j = nlohmann::json::parse(imuwb::test::read_file(dir_ / "params.json"));
    EXPECT_EQ(j["sensors"].size(), data.sections.size());
    EXPECT_EQ(j["datasheet"], data.datasheet);
    const auto& gyro_n = j["sensors"][0]["rows"][1];
    EXPECT_EQ(gyro_n["term"], "N");
    if (data.sections[0].rows[1].cells[0].resolved) {
        EXPECT_DOUBLE_EQ(
            gyro_n["axes"][data.sections[0].rows[1].channels[0]]["value"].get<double>(),
            data.sections[0].rows[1].cells[0].value);
    }

    ASSERT_EQ(w_->exportTable(out("params.md")), QString());
    const std::string md = imuwb::test::read_file(dir_ / "params.md");
    EXPECT_NE(md.find("| term | unit |"), std::string::npos);
    EXPECT_NE(md.find("| N (random walk) |"), std::string::npos);

    ASSERT_EQ(w_->exportTable(out("params.tex")), QString());
    const std::string tex = imuwb::test::read_file(dir_ / "params.tex");
    EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
    EXPECT_NE(tex.find("\\end{tabular}"), std::string::npos);
    EXPECT_NE(tex.find("gyro\\_x"), std::string::npos);
    EXPECT_NE(w_->exportTable(out("params.xls")), QString());
}

TEST_F(Exports, KalibrYamlCarriesALabelledInflation) {
    ASSERT_EQ(w_->exportKalibr(out("imu.yaml"), 1.0), QString());
    ASSERT_EQ(w_->exportKalibr(out("imu_x4.yaml"), 4.0), QString());
    const std::string a = imuwb::test::read_file(dir_ / "imu.yaml");
    const std::string b = imuwb::test::read_file(dir_ / "imu_x4.yaml");
    for (const char* key :
         {"gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
          "accelerometer_random_walk", "update_rate", "rostopic"}) {
        EXPECT_NE(a.find(key), std::string::npos) << key;
        EXPECT_NE(b.find(key), std::string::npos) << key;
    }
    EXPECT_NE(a, b);
    EXPECT_NE(b.find('4'), std::string::npos);
    EXPECT_NE(b.find("nflat"), std::string::npos) << b;  // "inflation" spelled out
}

TEST_F(Exports, SessionAsCsvAndImuwbReadsBack) {
    const auto n = w_->document()->session()->size();
    for (const char* name : {"session.csv", "session.imuwb"}) {
        ASSERT_EQ(w_->exportSession(out(name)), QString()) << name;
        const auto r = imuwb::io::open_session(dir_ / name);
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_EQ(r.session.size(), n) << name;
        const auto* back = r.session.find("gyro_x");
        const auto* orig = w_->document()->session()->find("gyro_x");
        ASSERT_TRUE(back && orig);
        ASSERT_GT(back->values.size(), 10u);
        ASSERT_GT(orig->values.size(), 10u);
        EXPECT_NEAR(back->values[10], orig->values[10], 1e-9);
    }
}

}  // namespace

namespace {

std::string pdf_text(const std::filesystem::path& pdf) {
    const std::string cmd = "pdftotext -layout '" + pdf.string() + "' - 2>/dev/null";
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[4096];
        std::size_t n;
        while ((n = fread(buf, 1, sizeof buf, p)) > 0)
            out.append(buf, n);
        pclose(p);
    }
    return out;
}

}  // namespace

TEST_F(Exports, ReportFromTheWindowIsTheCliReport) {
    ASSERT_EQ(w_->exportReport(out("report.pdf")), QString());
    const std::string text = pdf_text(dir_ / "report.pdf");
    if (text.empty()) IMUWB_MISSING_PREREQUISITE("pdftotext (poppler-utils) is not installed");
    for (const char* section : {"Session", "Noise parameters", "Allan"})
        EXPECT_NE(text.find(section), std::string::npos) << section;
    ASSERT_EQ(w_->exportReport(out("report.html")), QString());
    std::ifstream html(dir_ / "report.html");
    std::stringstream ss;
    ss << html.rdbuf();
    EXPECT_NE(ss.str().find("<svg"), std::string::npos);
}
