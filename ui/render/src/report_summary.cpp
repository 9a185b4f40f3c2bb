// The comparison table of a batch of reports.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "imuwb/calib/calib.hpp"
#include "imuwb/render/report.hpp"
#include "report_text.hpp"

namespace imuwb::render {
namespace {

using detail::q;

// Largest over the axes of `prefix`: N or K (best estimate) or, for B, sigma_min.
double largest(const pipeline::AnalysisReport& r, const char* prefix, noise::Term t) {
    double best = std::nan("");
    for (const auto& c : r.channels) {
        if (c.name.rfind(prefix, 0) != 0 || !c.noise || c.noise->status != Status::Ok) continue;
        double v = std::nan("");
        if (t == noise::Term::BiasInstability) {
            v = c.noise->sigma_min;
        } else {
            const auto e = calib::best_estimate(*c.noise, t);
            if (e.resolved) v = e.value;
        }
        if (std::isfinite(v) && !(best >= v)) best = v;
    }
    return best;
}

QString verdicts(const pipeline::AnalysisReport& r) {
    int w = 0, m = 0, o = 0;
    for (const auto& c : r.channels)
        for (const auto& s : c.comparison) {
            if (s.verdict == noise::Verdict::Within) ++w;
            if (s.verdict == noise::Verdict::Marginal) ++m;
            if (s.verdict == noise::Verdict::Outside) ++o;
        }
    if (w + m + o == 0) return "-";
    return QString("%1 within, %2 marginal, %3 outside").arg(w).arg(m).arg(o);
}

QStringList header() {
    return {"file",
            "samples",
            "duration (s)",
            "rate (Hz)",
            "gyro N (rad/s/sqrt(Hz))",
            "gyro sigma_min (rad/s)",
            "gyro K (rad/s^2/sqrt(Hz))",
            "accel N (m/s^2/sqrt(Hz))",
            "accel sigma_min (m/s^2)",
            "accel K (m/s^3/sqrt(Hz))",
            "datasheet",
            "report"};
}

QStringList row(const SummaryRow& s) {
    const QString file = q(std::filesystem::path(s.file).filename().string());
    if (!s.error.empty())
        return {file, "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "FAILED: " + q(s.error)};
    const auto& r = s.analysis;
    using noise::Term;
    return {file,
            QString::number(r.samples),
            format_number(r.t_end - r.t_begin, 6),
            format_number(r.rate_hz, 6),
            format_number(largest(r, "gyro_", Term::RandomWalk), 4),
            format_number(largest(r, "gyro_", Term::BiasInstability), 4),
            format_number(largest(r, "gyro_", Term::RateRandomWalk), 4),
            format_number(largest(r, "accel_", Term::RandomWalk), 4),
            format_number(largest(r, "accel_", Term::BiasInstability), 4),
            format_number(largest(r, "accel_", Term::RateRandomWalk), 4),
            verdicts(r),
            q(std::filesystem::path(s.report).filename().string())};
}

std::string csv_cell(const QString& c) {
    std::string s = c.toStdString();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string o = "\"";
    for (char ch : s) {
        if (ch == '"') o += '"';
        o += ch;
    }
    return o + "\"";
}

}  // namespace

Table summary_table(const std::vector<SummaryRow>& rows) {
    Table t;
    t.header = header();
    t.left_columns = {0, 10, 11};
    for (const auto& r : rows)
        t.rows.push_back(row(r));
    return t;
}

Document compose_summary(const std::vector<SummaryRow>& rows) {
    Document d;
    d.title = "IMU characterisation: summary of " + QString::number(rows.size()) + " sessions";
    d.subtitle =
        "One row per file; each sensor figure is the largest of its three axes (N and K: "
        "the fit when resolved, else the slope method; sigma_min: the Allan minimum).";
    d.heading("Summary");
    d.table(summary_table(rows));
    for (const auto& r : rows)
        if (!r.error.empty()) d.paragraph(q(r.file + ": " + r.error));
    return d;
}

std::string summary_csv(const std::vector<SummaryRow>& rows) {
    const Table t = summary_table(rows);
    std::string out;
    auto line = [&](const QStringList& cells) {
        for (qsizetype i = 0; i < cells.size(); ++i)
            out += (i ? "," : "") + csv_cell(cells[i]);
        out += "\n";
    };
    line(t.header);
    for (const auto& r : t.rows)
        line(r);
    return out;
}

}  // namespace imuwb::render
