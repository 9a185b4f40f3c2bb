// The generated plain-language reading of an analysis.
#include <algorithm>
#include <cmath>
#include <map>

#include "imuwb/calib/calib.hpp"
#include "imuwb/render/report.hpp"
#include "report_text.hpp"

namespace imuwb::render {
namespace {

using detail::customary;
using detail::sensor_groups;
using detail::term_name;

using detail::q;
using detail::u;

// The comparison verdicts of one datasheet parameter over a sensor's axes.
struct Compared {
    double worst_ratio = 0;
    std::string worst_channel;
    int within = 0, marginal = 0, outside = 0;  // axes, by their worst verdict
    bool typical = false;
    bool not_reached = false;
    std::map<std::string, int> axis_worst;  // channel -> 0 within, 1 marginal, 2 outside

    void count() {
        within = marginal = outside = 0;
        for (const auto& [ch, v] : axis_worst)
            (v == 2 ? outside : v == 1 ? marginal : within)++;
    }
};

QString compared_text(const QString& what, const Compared& c) {
    const int total = c.within + c.marginal + c.outside;
    if (c.not_reached) return what + " is not reached: the record is too short to see its floor";
    if (total == 0)  // typical figures only: a ratio, no verdict
        return what + " is at most " + format_number(c.worst_ratio, 3) +
               "x the datasheet's typical figure (on " + q(c.worst_channel) +
               "; a typical figure is no limit)";
    if (c.outside == 0 && c.marginal == 0)
        return what + " is within spec" + (total > 1 ? " on every axis" : "") + " (at most " +
               format_number(c.worst_ratio, 3) + "x the datasheet figure)";
    QString s = what + " is " + format_number(c.worst_ratio, 3) + "x the datasheet figure on " +
                q(c.worst_channel);
    if (c.outside > 0)
        s += QString(" (%1 of %2 axes outside%3)")
                 .arg(c.outside)
                 .arg(total)
                 .arg(c.typical ? " the typical value, not a guaranteed limit" : " the limit");
    else
        s += QString(" (%1 of %2 axes marginal: within the uncertainty of the limit)")
                 .arg(c.marginal)
                 .arg(total);
    return s;
}

}  // namespace

QStringList plain_language_reading(const pipeline::AnalysisReport& r) {
    QStringList out;
    if (r.status != Status::Ok) {
        out << "The analysis failed: " + q(r.message);
        return out;
    }
    out << QString(
               "The record holds %1 samples over %2 s at %3 Hz; the longest averaging time "
               "that can be read from it is about a quarter of that.")
               .arg(r.samples)
               .arg(format_number(r.t_end - r.t_begin, 4))
               .arg(format_number(r.rate_hz, 4));
    for (const auto& g : sensor_groups(r)) {
        QStringList parts;
        // Measured values (largest axis), in the customary unit.
        noise::SensorQuantity qty = noise::SensorQuantity::AngularRate;
        bool have = false;
        for (noise::Term t :
             {noise::Term::RandomWalk, noise::Term::BiasInstability, noise::Term::RateRandomWalk}) {
            double best = -1;
            std::string best_ch, unit;
            int unresolved = 0, total = 0;
            for (const auto* c : g.channels) {
                if (!c->noise || c->noise->status != Status::Ok) continue;
                qty = c->noise->quantity;
                have = true;
                ++total;
                if (t == noise::Term::BiasInstability) {
                    // What datasheets call bias instability: the curve minimum.
                    if (c->noise->minimum_is_interior && c->noise->sigma_min > best) {
                        best = c->noise->sigma_min;
                        best_ch = c->name;
                        unit = c->unit;
                    } else if (!c->noise->minimum_is_interior) {
                        ++unresolved;
                    }
                    continue;
                }
                const auto v = calib::best_estimate(*c->noise, t);
                if (!v.resolved) {
                    ++unresolved;
                    continue;
                }
                if (v.value > best) {
                    best = v.value;
                    best_ch = c->name;
                    unit = v.unit;
                }
            }
            if (total == 0) continue;
            const QString name = term_name(t, qty);
            if (best > 0) {
                const QString cu = customary(best, unit, qty, t);
                QString s = name + (t == noise::Term::BiasInstability ? " (Allan minimum) " : " ") +
                            format_number(best, 3) + " " + u(unit) +
                            (cu.isEmpty() ? QString() : " = " + cu) + " at most (" + q(best_ch) +
                            ")";
                if (unresolved > 0)
                    s += QString(", not resolved on %1 of %2 axes").arg(unresolved).arg(total);
                parts << s;
            } else {
                parts << name + (t == noise::Term::BiasInstability
                                     ? " is not reached: the curve still falls at the longest tau "
                                       "(a longer record is needed)"
                                     : " is not resolved by this record");
            }
        }
        if (!have) continue;
        out << q(g.sensor) + ": " + parts.join("; ") + ".";

        // Datasheet verdicts.
        std::vector<std::pair<noise::SpecParameter, Compared>> cmp;
        for (const auto* c : g.channels)
            for (const auto& sc : c->comparison) {
                if (!sc.available || sc.verdict == noise::Verdict::NotCompared) continue;
                auto it = std::find_if(cmp.begin(), cmp.end(),
                                       [&](const auto& p) { return p.first == sc.spec.parameter; });
                if (it == cmp.end()) {
                    cmp.push_back({sc.spec.parameter, {}});
                    it = cmp.end() - 1;
                }
                auto& x = it->second;
                if (sc.ratio > x.worst_ratio) {
                    x.worst_ratio = sc.ratio;
                    x.worst_channel = c->name;
                }
                x.typical = x.typical || sc.spec.limit == noise::SpecLimit::Typical;
                if (sc.verdict == noise::Verdict::NotReached) x.not_reached = true;
                if (sc.verdict == noise::Verdict::Typical ||
                    sc.verdict == noise::Verdict::NotReached)
                    continue;  // no within / outside for these
                const int v = sc.verdict == noise::Verdict::Outside    ? 2
                              : sc.verdict == noise::Verdict::Marginal ? 1
                                                                       : 0;
                auto [it2, fresh] = x.axis_worst.emplace(c->name, v);
                if (!fresh) it2->second = std::max(it2->second, v);
            }
        for (auto& p : cmp)
            p.second.count();
        QStringList verdicts;
        for (const auto& [param, c] : cmp) {
            QString what;
            switch (param) {
                case noise::SpecParameter::NoiseDensity:
                    what = term_name(noise::Term::RandomWalk, qty);
                    break;
                case noise::SpecParameter::BiasInstability:
                    what = "bias instability";
                    break;
                case noise::SpecParameter::RateRandomWalk:
                    what = term_name(noise::Term::RateRandomWalk, qty);
                    break;
                default:
                    what = noise::to_string(param);
            }
            verdicts << compared_text(what, c);
        }
        if (!verdicts.isEmpty())
            out << "Against the " + q(r.datasheet_model) + " datasheet, " + q(g.sensor) + " " +
                       verdicts.join("; ") + ".";
    }
    if (!r.datasheet_model.empty()) {
        bool any = false;
        for (const auto& c : r.channels)
            any = any || !c.comparison.empty();
        if (!any)
            out << "The datasheet " + q(r.datasheet_model) +
                       " has no figure that applies to these channels.";
    }
    return out;
}

}  // namespace imuwb::render
