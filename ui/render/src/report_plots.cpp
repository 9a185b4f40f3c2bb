// The plot sections of the report: |f|, tilt and |B| over time, per-channel time series and
// histograms, Allan deviation per sensor with error bars and the fitted asymptotes.
#include <algorithm>
#include <array>
#include <cmath>

#include <QStringList>

#include "report_sections.hpp"
#include "report_text.hpp"

namespace imuwb::render::detail {
namespace {

using detail::n;
using detail::q;
using detail::u;

}  // namespace

// |f|, roll and pitch, |B| per sample over the analysed range (a stationary record shows flat
// lines; motion or a loose mount shows at once).
void magnitude_plots(Document& d, const session::Session& s, const pipeline::AnalysisReport& r,
                     const ReportOptions& o) {
    if (!o.time_series) return;
    const std::size_t first = r.first_sample;
    const std::size_t count_n = std::min(r.samples, s.size() > first ? s.size() - first : 0);
    auto axes = [&](const std::string& prefix) {
        std::array<const session::Channel*, 3> a{};
        const char* suffix[] = {"_x", "_y", "_z"};
        for (std::size_t i = 0; i < 3; ++i) {
            a[i] = s.find(prefix + suffix[i]);
            if (!a[i] || a[i]->values.size() < first + count_n)
                return std::array<const session::Channel*, 3>{};
        }
        return a;
    };
    const auto t = std::span(s.time_s).subspan(first, count_n);
    auto line_plot = [&](const QString& title, const QString& ylabel,
                         std::vector<std::pair<QString, std::vector<double>>> series) {
        Plot p;
        p.title = title;
        p.x.label = "time (s)";
        p.y.label = ylabel;
        for (std::size_t k = 0; k < series.size(); ++k) {
            auto ser = decimate_minmax(t, series[k].second, o.time_series_buckets);
            ser.name = series.size() > 1 ? series[k].first : QString();
            ser.color = series_color(k);
            ser.width_pt = 0.5;
            p.lines.push_back(std::move(ser));
        }
        return p;
    };
    std::vector<Plot> row;
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    if (const auto a = axes("accel"); a[0]) {
        std::vector<double> mag(count_n), roll(count_n), pitch(count_n);
        for (std::size_t i = 0; i < count_n; ++i) {
            const double x = a[0]->values[first + i], y = a[1]->values[first + i],
                         z = a[2]->values[first + i];
            mag[i] = std::sqrt(x * x + y * y + z * z);
            const auto tl = analysis::tilt_from_specific_force(Eigen::Vector3d(x, y, z));
            roll[i] = tl.roll * kDeg;
            pitch[i] = tl.pitch * kDeg;
        }
        row.push_back(line_plot("|specific force|", "|f| (m/s^2)", {{"|f|", std::move(mag)}}));
        row.push_back(line_plot("tilt", "angle (deg)",
                                {{"roll", std::move(roll)}, {"pitch", std::move(pitch)}}));
    }
    if (const auto m = axes("mag"); m[0]) {
        std::vector<double> mag(count_n);
        for (std::size_t i = 0; i < count_n; ++i) {
            const double x = m[0]->values[first + i], y = m[1]->values[first + i],
                         z = m[2]->values[first + i];
            mag[i] = std::sqrt(x * x + y * y + z * z);
        }
        row.push_back(line_plot("|magnetic field|", "|B| (T)", {{"|B|", std::move(mag)}}));
    }
    if (!row.empty()) d.plots(std::move(row), 45);
}

void series_section(Document& d, const session::Session& s, const pipeline::AnalysisReport& r,
                    const ReportOptions& o) {
    if (!o.time_series && !o.histograms) return;
    d.heading("3. Time series and histograms");
    const std::size_t first = r.first_sample;
    const std::size_t count_n = std::min(r.samples, s.size() > first ? s.size() - first : 0);
    for (std::size_t k = 0; k < r.channels.size(); ++k) {
        const auto& c = r.channels[k];
        std::vector<Plot> row;
        const session::Channel* ch = s.find(c.name);
        if (o.time_series && ch && ch->values.size() >= first + count_n) {
            Plot p;
            p.title = q(c.name) + " over time";
            p.x.label = "time (s)";
            p.y.label = q(c.name) + " (" + u(c.unit) + ")";
            const session::DoubleView v(ch->values, first, count_n);
            auto ser = decimate_minmax(std::span(s.time_s).subspan(first, count_n), v.span(),
                                       o.time_series_buckets);
            ser.color = series_color(k % 3);
            ser.width_pt = 0.5;
            p.lines.push_back(std::move(ser));
            p.legend = false;
            row.push_back(std::move(p));
        }
        if (o.histograms && !c.histogram.counts.empty()) {
            Plot h;
            h.title = q(c.name) + " histogram (" + analysis::to_string(c.histogram.rule) + ")";
            h.x.label = q(c.name) + " (" + u(c.unit) + ")";
            h.y.label = "count";
            HistogramSeries hs;
            hs.lo = c.histogram.lo;
            hs.width = c.histogram.width;
            for (auto v : c.histogram.counts)
                hs.counts.push_back(static_cast<double>(v));
            hs.expected = c.histogram.normal_expected;
            h.histogram = std::move(hs);
            h.legend = false;
            row.push_back(std::move(h));
        }
        if (!row.empty()) d.plots(std::move(row), 48);
    }
}

// sigma(tau) of one term alone: coefficient * tau^exponent.
static bool asymptote_of(noise::Term t, double value, double& coef, double& expo) {
    using noise::Term;
    switch (t) {
        case Term::Quantization:
            coef = std::sqrt(3.0) * value, expo = -1;
            break;
        case Term::RandomWalk:
            coef = value, expo = -0.5;
            break;
        case Term::BiasInstability:
            coef = noise::kFlickerFloor * value, expo = 0;
            break;
        case Term::RateRandomWalk:
            coef = value / std::sqrt(3.0), expo = 0.5;
            break;
        case Term::RateRamp:
            coef = value / std::sqrt(2.0), expo = 1;
            break;
    }
    return std::isfinite(coef) && coef > 0;
}

void allan_section(Document& d, const pipeline::AnalysisReport& r) {
    d.heading("4. Allan deviation");
    bool any = false;
    for (const auto& g : sensor_groups(r)) {
        Plot p;
        std::string unit;
        double tmin = 0, tmax = 0;
        QStringList adequacy;
        for (std::size_t k = 0; k < g.channels.size(); ++k) {
            const auto& c = *g.channels[k];
            if (c.allan.status != Status::Ok || c.allan.points.empty()) continue;
            LineSeries ser;
            ser.name = q(c.name);
            ser.color = series_color(k);
            ser.markers = true;
            for (const auto& pt : c.allan.points) {
                ser.x.push_back(pt.tau);
                ser.y.push_back(pt.dev);
                ser.lo.push_back(pt.lo);
                ser.hi.push_back(pt.hi);
            }
            tmin = tmin == 0 ? ser.x.front() : std::min(tmin, ser.x.front());
            tmax = std::max(tmax, ser.x.back());
            unit = c.unit;
            p.lines.push_back(std::move(ser));
            if (!c.noise || c.noise->status != Status::Ok) continue;
            // The fitted model's whole curve, thin, out of the legend; and how well it fits.
            if (const auto& a = c.noise->fit.adequacy; a.evaluated) {
                LineSeries model;
                model.color = series_color(k).darker(160);
                model.width_pt = 0.5;
                for (const auto& res : a.residuals)
                    if (res.model > 0) {
                        model.x.push_back(res.tau);
                        model.y.push_back(res.model);
                    }
                if (!model.x.empty()) p.lines.push_back(std::move(model));
                adequacy << q(c.name) + ": " + q(noise::describe(a));
            }
            for (std::size_t t = 0; t < noise::kTermCount; ++t) {
                const auto term = static_cast<noise::Term>(t);
                const auto& e = c.noise->fit[term];
                double coef = 0, expo = 0;
                if (!e.resolved || !asymptote_of(term, e.value, coef, expo)) continue;
                Asymptote a;
                a.label =
                    QString(noise::symbol(term)) + " " + q(c.name.substr(c.name.find('_') + 1));
                a.coefficient = coef;
                a.exponent = expo;
                a.x_lo = e.tau_lo / 2;
                a.x_hi = e.tau_hi * 2;
                a.color = series_color(k).darker(140);
                p.asymptotes.push_back(std::move(a));
            }
        }
        if (p.lines.empty()) continue;
        any = true;
        for (auto& a : p.asymptotes) {
            a.x_lo = std::max(a.x_lo, tmin);
            a.x_hi = std::min(a.x_hi, tmax);
        }
        const auto& first = *g.channels.front();
        p.title = q(g.sensor) + ": " + analysis::to_string(first.allan.estimator) + ", " +
                  n(100 * first.allan.ci_level, 3) + " % intervals";
        p.x.label = "tau (s)";
        p.y.label = "sigma(tau) (" + u(unit) + ")";
        p.x.scale = p.y.scale = AxisScale::Log;
        d.plots({std::move(p)}, 95,
                "Error bars: chi-square intervals with the Greenhall-Riley edf; dashed lines: the "
                "fitted noise terms (weighted NNLS) over the tau range they were read from; thin "
                "line: the whole fitted model.");
        if (!adequacy.isEmpty())
            d.paragraph(
                "Model adequacy (each point against its 99.99 % interval; a run of "
                "points outside is a feature the model lacks): " +
                adequacy.join("; ") + ".");
    }
    if (!any) d.paragraph("No Allan deviation was computed.");
}

}  // namespace imuwb::render::detail
