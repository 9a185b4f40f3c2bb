// imuwb report: the lab report (PDF or HTML) of one session, or of a batch with a summary.
#include <QCoreApplication>
#include <QGuiApplication>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>

#include "analysis_options.hpp"
#include "cmd_decls.hpp"
#include "gui_context.hpp"
#include "imuwb/render/report.hpp"
#include "session_input.hpp"

namespace imuwb::cli {

const char* const kReportUsage =
    "Usage: imuwb report FILE --out REPORT.pdf|REPORT.html [options]\n"
    "       imuwb report FILE|FOLDER... --out FOLDER [--format pdf|html] [options]\n\n"
    "The lab report of a session, one self-contained document: the session's metadata (device,\n"
    "configuration, duration, rate, loader and clock, data-quality counters), time series and\n"
    "histograms of every channel with the statistics table, tilt and field magnitude, the Allan\n"
    "deviation per sensor with error bars and the fitted asymptotes, the noise parameters with\n"
    "their uncertainties and methods, the datasheet comparison and a generated plain-language\n"
    "reading. Every number is the one `imuwb analyze` prints for the same options. The PDF is\n"
    "vector (A4); the HTML embeds its plots as inline SVG and references no other file.\n"
    "Renders without a display (the offscreen Qt platform is used unless QT_QPA_PLATFORM is "
    "set).\n\n"
    "Batch: with several files, or a folder (its files, not recursive), --out is a folder that\n"
    "receives one report per file (FILE-NAME.pdf or .html) plus summary.pdf|html and summary.csv,\n"
    "a table comparing the sessions. Two sessions are loaded and analysed at a time (--jobs). A\n"
    "file that cannot be read is named, with the reason, in the summary (PDF/HTML and CSV) and\n"
    "on stderr; the others are still reported. The exit status of a batch is the number of\n"
    "files that failed (at most 100; 0 when every file was reported).\n\n"
    "  --out PATH         the report file (.pdf or .html), or the batch folder (created)\n"
    "  --format F         batch: pdf (default) or html\n"
    "  --jobs N           batch: sessions loaded and analysed at once (1 ... 16; default 2)\n"
    "  --title TEXT       the report's title (default: IMU characterisation: FILE-NAME)\n"
    "  --no-series        leave out the time-series and histogram plots\n" IMUWB_ANALYSIS_HELP
        IMUWB_INPUT_HELP;

namespace {

struct Job {
    std::string file;
    std::filesystem::path out;
    OpenedSession input;
    pipeline::AnalysisReport report;
    std::string error;
    std::string warnings;
};

void load_and_analyze(Job& job, const Args& args, int threads) {
    std::ostringstream out, err;
    Io io{out, err};
    try {
        job.input = open_input("report", job.file, args, io);
        auto opt = analysis_options(args);
        opt.channels = channels_for(args, job.input.columns);
        opt.threads = threads;
        job.report = pipeline::analyze(job.input.session, opt);
        if (job.report.status != Status::Ok) job.error = job.report.message;
    } catch (const std::invalid_argument& e) {
        job.error = e.what();
    } catch (const std::exception& e) {
        job.error = e.what();
    }
    job.warnings = err.str();
}

std::vector<std::string> expand_inputs(const std::vector<std::string>& positional,
                                       bool& any_folder) {
    std::vector<std::string> files;
    any_folder = false;
    static const std::set<std::string> skip = {".md",  ".pdf",  ".html", ".htm", ".yaml",
                                               ".yml", ".json", ".png",  ".svg"};
    for (const auto& p : positional) {
        std::error_code ec;
        // A folder of sessions (a rosbag2 folder, with its metadata.yaml, is one session).
        if (std::filesystem::is_directory(p, ec) &&
            !std::filesystem::exists(std::filesystem::path(p) / "metadata.yaml")) {
            any_folder = true;
            std::vector<std::string> in;
            for (const auto& e : std::filesystem::directory_iterator(p)) {
                if (!e.is_regular_file() && !e.is_directory()) continue;
                if (e.is_directory() && !std::filesystem::exists(e.path() / "metadata.yaml"))
                    continue;
                if (skip.count(e.path().extension().string())) continue;
                in.push_back(e.path().string());
            }
            std::sort(in.begin(), in.end());
            files.insert(files.end(), in.begin(), in.end());
        } else {
            files.push_back(p);
        }
    }
    return files;
}

int report_one(Job& job, const Args& args, const render::ReportOptions& ro, Io& io) {
    io.err << job.warnings;
    if (!job.error.empty()) {
        io.err << "imuwb report: " << job.file << ": " << job.error << "\n";
        return kExitFailure;
    }
    const auto r = render::write_report(job.input.session, job.report, job.out, ro);
    if (r.status != Status::Ok) {
        job.error = r.message;
        io.err << "imuwb report: " << r.message << "\n";
        return kExitFailure;
    }
    io.out << job.out.string() << ": report of " << job.file << " (" << job.report.samples
           << " samples";
    if (r.pages > 0) io.out << ", " << r.pages << " pages";
    io.out << ")\n";
    (void)args;
    return kExitOk;
}

}  // namespace

int cmd_report(const std::vector<std::string>& argv, Io& io) {
    const Args args(argv, {"max-n2", "no-series"});
    std::set<std::string> known = kInputOptions;
    known.insert(kAnalysisOptions.begin(), kAnalysisOptions.end());
    known.insert({"out", "format", "title", "no-series", "jobs"});
    args.allow_only(known);
    if (args.positional().empty()) throw std::invalid_argument("expects at least one FILE");
    const auto out = args.value("out");
    if (!out) throw std::invalid_argument("--out REPORT.pdf|REPORT.html (or a folder) is required");
    (void)analysis_options(args);  // usage errors before any work
    std::size_t jobs_at_once = 2;
    if (const auto j = args.number("jobs")) {
        if (!(*j >= 1 && *j <= 16) || *j != static_cast<double>(static_cast<int>(*j)))
            throw std::invalid_argument("--jobs expects a whole number from 1 to 16");
        jobs_at_once = static_cast<std::size_t>(*j);
    }

    render::ReportOptions ro;
    ro.time_series = ro.histograms = !args.flag("no-series");
    if (auto t = args.value("title")) ro.title = QString::fromStdString(*t);

    bool any_folder = false;
    const auto files = expand_inputs(args.positional(), any_folder);
    const bool batch = any_folder || args.positional().size() > 1;
    std::string ext = ".pdf";
    if (auto f = args.value("format")) {
        if (*f != "pdf" && *f != "html")
            throw std::invalid_argument("--format expects pdf or html, got '" + *f + "'");
        ext = "." + *f;
    }
    render::ReportFormat fmt{};
    if (!batch && !render::format_from_path(*out, fmt))
        throw std::invalid_argument(
            "--out must end in .pdf or .html for one FILE (a folder for "
            "several), got '" +
            *out + "'");
    if (batch && files.empty()) throw std::runtime_error("no input files found");

    GuiContext gui;
    if (!batch) {
        Job job;
        job.file = files.front();
        job.out = *out;
        load_and_analyze(job, args, 0);
        return report_one(job, args, ro, io);
    }

    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (ec) throw std::runtime_error(*out + ": cannot create the folder: " + ec.message());
    std::vector<render::SummaryRow> rows;
    std::set<std::string> used;
    int failed = 0;
    for (std::size_t i = 0; i < files.size(); i += jobs_at_once) {
        std::vector<Job> jobs(std::min(jobs_at_once, files.size() - i));
        for (std::size_t k = 0; k < jobs.size(); ++k) {
            jobs[k].file = files[i + k];
            std::string stem = std::filesystem::path(files[i + k]).stem().string();
            std::string name = stem + ext;
            for (int n = 2; used.count(name); ++n)
                name = stem + "-" + std::to_string(n) + ext;
            used.insert(name);
            jobs[k].out = std::filesystem::path(*out) / name;
        }
        // The heavy part (loading and the analysis) on both cores; drawing stays on this
        // thread, the one that owns the QGuiApplication.
        std::vector<std::thread> workers;
        for (std::size_t k = 1; k < jobs.size(); ++k)
            workers.emplace_back([&jobs, &args, k] { load_and_analyze(jobs[k], args, 1); });
        load_and_analyze(jobs[0], args, jobs.size() > 1 ? 1 : 0);
        for (auto& w : workers)
            w.join();
        for (auto& job : jobs) {
            if (report_one(job, args, ro, io) != kExitOk) ++failed;
            render::SummaryRow row;
            row.file = job.file;
            row.error = job.error;
            if (job.error.empty()) row.report = job.out.string();
            row.analysis = std::move(job.report);
            for (auto& c : row.analysis.channels) {  // the summary needs no curves
                c.histogram = {};
                c.allan.points.clear();
            }
            rows.push_back(std::move(row));
        }
    }
    const auto summary = std::filesystem::path(*out) / ("summary" + ext);
    const auto doc = render::compose_summary(rows);
    const auto r = ext == ".pdf"
                       ? render::write_pdf(doc, QString::fromStdString(summary.string()))
                       : render::write_html(doc, QString::fromStdString(summary.string()));
    if (r.status != Status::Ok) throw std::runtime_error(r.message);
    const auto csv = std::filesystem::path(*out) / "summary.csv";
    std::ofstream f(csv);
    f << render::summary_csv(rows);
    if (!f) throw std::runtime_error(csv.string() + ": cannot be written");
    io.out << summary.string() << ": summary of " << rows.size() << " sessions (also "
           << csv.string() << ")";
    if (failed > 0) io.out << "; " << failed << " of " << rows.size() << " files failed";
    io.out << "\n";
    return std::min(failed, 100);
}

}  // namespace imuwb::cli
