// The lab report of one session as a Document.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "imuwb/calib/calib.hpp"
#include "imuwb/render/report.hpp"
#include "imuwb/session/warnings.hpp"
#include "report_sections.hpp"
#include "report_text.hpp"

namespace imuwb::render {
namespace {

using detail::allan_section;
using detail::customary;
using detail::magnitude_plots;
using detail::sensor_groups;
using detail::series_section;
using detail::term_name;

using detail::n;
using detail::q;
using detail::u;
QString count(std::uint64_t v) {
    return QString::number(v);
}

void metadata_section(Document& d, const session::Session& s, const pipeline::AnalysisReport& r) {
    d.heading("1. Session");
    Table t;
    t.header = {"item", "value"};
    t.left_columns = {0, 1};
    auto row = [&](const QString& k, const QString& v) { t.rows.push_back({k, v}); };
    row("file", q(s.source_path.empty() ? r.source : s.source_path));
    const auto& dev = s.device;
    row("device", q(dev.model.empty() ? "(not recorded)" : dev.model));
    if (!dev.serial.empty()) row("serial number", q(dev.serial));
    if (!dev.hardware_revision.empty()) row("hardware revision", q(dev.hardware_revision));
    if (!dev.firmware.empty()) row("firmware", q(dev.firmware));
    row("loader", q(s.report.loader));
    row("clock", q(s.report.clock));
    row("samples in the file", count(s.size()));
    row("duration of the file (s)", n(s.duration_s()));
    row("nominal rate (Hz)", n(s.rate_hz));
    row("range analysed (s)", n(r.t_begin) + " .. " + n(r.t_end));
    if (r.stationarity.checked) row("stationarity", q(r.stationarity.text));
    row("samples analysed", count(r.samples));
    row("rate used (Hz)", n(r.rate_hz));
    // The channels, a few per row so that no row runs off the page.
    QStringList names;
    for (const auto& c : s.channels)
        names << q(c.name) + (c.unit.empty() ? QString() : " [" + u(c.unit) + "]");
    for (qsizetype i = 0; i < names.size(); i += 6)
        row(i == 0 ? QString("channels (%1)").arg(names.size()) : QString(),
            names.mid(i, 6).join(", "));
    // Configuration and anything else the source said, one line per top-level key.
    for (auto it = s.metadata.begin(); it != s.metadata.end(); ++it) {
        std::string v = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
        if (v.size() > 110) v = v.substr(0, 107) + "...";
        row(q("metadata: " + it.key()), q(v));
    }
    d.table(std::move(t));

    d.subheading("Data quality");
    const auto& lr = s.report;
    Table dq;
    dq.header = {"counter", "value"};
    dq.rows = {{"lines or messages seen", count(lr.lines_total)},
               {"decoded into samples", count(lr.lines_good)},
               {"bad (checksum, malformed, truncated)", count(lr.lines_bad)},
               {"gaps (places where samples are missing)", count(lr.gaps)},
               {"samples missing", count(lr.missing_samples)},
               {"samples repeated", count(lr.duplicates)},
               {"non-monotonic times (dt < 0)", count(lr.non_monotonic)},
               {"closed cleanly", lr.closed_cleanly ? "yes" : "no"}};
    d.table(std::move(dq));
    if (!lr.warnings.empty()) {
        QString w = "Loader warnings:";
        const auto kinds = session::collapse_warnings(lr.warnings);
        std::size_t shown = 0;
        for (const auto& x : kinds) {
            if (++shown > 12) {
                w += QString("\n... and %1 more lines of warnings").arg(kinds.size() - 12);
                break;
            }
            w += "\n- " + q(x);
        }
        d.paragraph(w);
    }
    for (const auto& note : r.notes)
        d.paragraph("Note: " + q(note));
}

void statistics_section(Document& d, const pipeline::AnalysisReport& r) {
    d.heading("2. Statistics");
    Table t;
    t.header = {"channel", "unit", "count",  "mean",        "std dev",
                "min",     "max",  "median", "skewness g1", "excess kurtosis g2",
                "JB p",    "AD p"};
    t.left_columns = {0, 1};
    for (const auto& c : r.channels) {
        const auto& s = c.stats;
        t.rows.push_back({q(c.name), u(c.unit), QString::number(s.count), n(s.mean), n(s.stddev),
                          n(s.min), n(s.max), s.quantiles_defined ? n(s.median) : "-",
                          s.shape_defined ? n(s.skewness, 4) : "-",
                          s.shape_defined ? n(s.excess_kurtosis, 4) : "-",
                          s.normality_defined ? n(s.jarque_bera_p, 3) : "-",
                          s.anderson_darling_defined ? n(s.anderson_darling_p, 3) : "-"});
    }
    d.table(std::move(t),
            "Sample standard deviation (n - 1); JB Jarque-Bera, AD Anderson-Darling "
            "normality p-values.");

    d.subheading("Tilt and field magnitude");
    if (!r.stationary) {
        d.paragraph("No accelerometer or magnetometer channels: no tilt or field magnitude.");
        return;
    }
    const auto& st = *r.stationary;
    Table t2;
    t2.header = {"quantity", "value", "unit"};
    t2.left_columns = {0, 2};
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    if (st.accel_defined) {
        t2.rows.push_back({"|mean specific force| (gravity)", n(st.gravity), "m/s^2"});
        t2.rows.push_back({"roll", n(st.tilt.roll * kDeg, 4), "deg"});
        t2.rows.push_back({"pitch", n(st.tilt.pitch * kDeg, 4), "deg"});
    }
    if (st.mag_defined) t2.rows.push_back({"|mean magnetic field|", n(st.field), "T"});
    d.table(std::move(t2),
            "From the means of a (supposedly) stationary record; the VN-100 frame "
            "is x forward, y right, z down.");
}

QString term_cell(const noise::TermEstimate& e) {
    if (!e.resolved) {
        QString s = "unresolved";
        if (std::isfinite(e.upper_bound)) s += " (< " + n(e.upper_bound, 3) + ")";
        return s;
    }
    return n(e.value, 4) + " +- " + n(e.uncertainty, 2);
}

void noise_section(Document& d, const pipeline::AnalysisReport& r) {
    d.heading("5. Noise parameters");
    d.paragraph(
        "IEEE 952 terms from the Allan deviation: Q quantization, N angle/velocity random walk, "
        "B bias instability, K rate random walk, R rate ramp. Two methods: a weighted "
        "non-negative least-squares fit of all five terms (fit), and the robust slope read-off "
        "(slope). Values in SI with their 1-sigma uncertainty; the customary unit is for the fit "
        "value (or the slope value when the fit does not resolve the term).");
    for (const auto& g : sensor_groups(r)) {
        Table t;
        t.header = {"channel", "term",      "fit (SI)",         "slope (SI)",
                    "SI unit", "customary", "fit tau range (s)"};
        t.left_columns = {0, 1, 4};
        QStringList minima;
        for (const auto* c : g.channels) {
            if (!c->noise) continue;
            const auto& np = *c->noise;
            if (np.status != Status::Ok) {
                t.rows.push_back({q(c->name), "-", q(np.message), "", "", "", ""});
                continue;
            }
            for (std::size_t k = 0; k < noise::kTermCount; ++k) {
                const auto term = static_cast<noise::Term>(k);
                const auto& f = np.fit[term];
                const auto& s = np.slope[term];
                const auto best = calib::best_estimate(np, term);
                t.rows.push_back(
                    {q(c->name), QString(noise::symbol(term)) + " " + term_name(term, np.quantity),
                     term_cell(f), term_cell(s), u(f.unit),
                     best.resolved ? customary(best.value, best.unit, np.quantity, term) : "",
                     f.resolved ? n(f.tau_lo, 3) + " .. " + n(f.tau_hi, 3) : ""});
            }
            minima << q(c->name) + ": sigma_min " + n(np.sigma_min, 4) + " " + u(c->unit) +
                          " at tau " + n(np.tau_at_min, 4) + " s" +
                          (np.minimum_is_interior ? ""
                                                  : " (last point: the curve never flattens)") +
                          ", B = sigma_min / 0.664 = " + n(np.b_from_sigma_min, 4);
        }
        if (t.rows.empty()) continue;
        d.subheading(q(g.sensor));
        d.table(std::move(t));
        if (!minima.isEmpty()) d.paragraph(minima.join("\n"));
    }
}

void datasheet_section(Document& d, const pipeline::AnalysisReport& r) {
    d.heading("6. Datasheet comparison");
    if (r.datasheet_model.empty()) {
        d.paragraph("No datasheet was chosen (imuwb report --datasheet NAME, e.g. vn100).");
        return;
    }
    Table t;
    t.header = {"channel", "parameter", "measured", "datasheet",
                "unit",    "limit",     "ratio",    "verdict"};
    t.left_columns = {0, 1, 4, 5, 7};
    QStringList texts;
    for (const auto& c : r.channels)
        for (const auto& cmp : c.comparison) {
            if (!cmp.available) {
                t.rows.push_back({q(c.name),
                                  cmp.measured_name.empty() ? noise::to_string(cmp.spec.parameter)
                                                            : q(cmp.measured_name),
                                  "-", n(cmp.spec.value, 4), u(cmp.spec.unit),
                                  cmp.spec.limit == noise::SpecLimit::Max ? "max" : "typical", "-",
                                  "not compared"});
                texts << q(c.name + ": " + noise::to_string(cmp.spec.parameter) +
                           " not compared: " + cmp.reason);
                continue;
            }
            t.rows.push_back(
                {q(c.name), q(cmp.measured_name),
                 n(cmp.measured_in_spec_unit, 4) + " +- " + n(cmp.measured_sigma_in_spec_unit, 2),
                 n(cmp.spec.value, 4), u(cmp.spec.unit),
                 cmp.spec.limit == noise::SpecLimit::Max ? "max" : "typical", n(cmp.ratio, 4),
                 q(noise::verdict_label(cmp))});
            texts << q(c.name + ": " + cmp.text);
        }
    d.table(std::move(t), "Datasheet " + q(r.datasheet_model) +
                              ": measured values converted to the datasheet's units; ratio = "
                              "measured / datasheet.");
    if (!texts.isEmpty()) d.paragraph(texts.join("\n"));
}

void method_section(Document& d, const pipeline::AnalysisReport& r) {
    d.heading("8. Method");
    QString est = "-";
    double ci = 0;
    for (const auto& c : r.channels)
        if (c.allan.status == Status::Ok) {
            est = analysis::to_string(c.allan.estimator);
            ci = c.allan.ci_level;
            break;
        }
    d.paragraph("Numbers computed by imuwb analyze (IMU Workbench " IMUWB_VERSION
                ") with the same defaults: estimator " +
                est + ", dense tau grid, " + n(100 * ci, 3) +
                " % chi-square intervals with the Greenhall-Riley edf; rate samples integrated to "
                "N+1 phase points with a leading zero (NIST SP 1065); tau0 = " +
                n(r.tau0) + " s.");
}

}  // namespace

QString format_number(double v, int digits) {
    if (!std::isfinite(v)) return "-";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

Document compose_report(const session::Session& session, const pipeline::AnalysisReport& report,
                        const ReportOptions& options) {
    Document d;
    const std::string name =
        std::filesystem::path(session.source_path.empty() ? report.source : session.source_path)
            .filename()
            .string();
    d.title = options.title.isEmpty() ? "IMU characterisation: " + q(name) : options.title;
    d.subtitle =
        QString("%1 samples, %2 s at %3 Hz (%4, clock %5)%6")
            .arg(report.samples)
            .arg(n(report.t_end - report.t_begin))
            .arg(n(report.rate_hz))
            .arg(q(session.report.loader), q(session.report.clock),
                 report.datasheet_model.empty() ? QString()
                                                : "; datasheet " + q(report.datasheet_model));
    metadata_section(d, session, report);
    statistics_section(d, report);
    magnitude_plots(d, session, report, options);
    series_section(d, session, report, options);
    allan_section(d, report);
    noise_section(d, report);
    datasheet_section(d, report);
    d.heading("7. Reading of the results");
    for (const auto& line : plain_language_reading(report))
        d.paragraph(line);
    method_section(d, report);
    return d;
}

}  // namespace imuwb::render
