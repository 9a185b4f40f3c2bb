#include "parameter_data.hpp"

#include <cmath>

#include "imuwb/noise/units.hpp"

namespace imuwb::ui {

namespace {

using noise::SensorQuantity;
using noise::Term;

struct KeyDef {
    const char* key;
    const char* label;
    Term term;
};
const KeyDef kKeys[] = {
    {"Q", "Q (quantization)", Term::Quantization},
    {"N", "N (random walk)", Term::RandomWalk},
    {"B", "B (bias instability, IEEE)", Term::BiasInstability},
    {"sigma_min", "sigma_min (Allan minimum)", Term::BiasInstability},
    {"K", "K (rate random walk)", Term::RateRandomWalk},
    {"R", "R (rate ramp)", Term::RateRamp},
};

const char* sensor_name(SensorQuantity q) {
    switch (q) {
        case SensorQuantity::AngularRate:
            return "gyro";
        case SensorQuantity::SpecificForce:
            return "accel";
        case SensorQuantity::MagneticField:
            return "mag";
    }
    return "?";
}

double factor(const std::string& from, const std::string& to) {
    try {
        return noise::conversion_factor(noise::Unit::parse(from), noise::Unit::parse(to));
    } catch (const std::exception&) {
        return std::nan("");
    }
}

std::string verdict_text(noise::Verdict v) {
    switch (v) {
        case noise::Verdict::Within:
            return "within";
        case noise::Verdict::Marginal:
            return "marginal";
        case noise::Verdict::Outside:
            return "outside";
        case noise::Verdict::Typical:
            return "typical";
        case noise::Verdict::NotReached:
            return "not reached";
        case noise::Verdict::NotCompared:
            return "";
    }
    return "";
}

// The comparison that belongs to a row, if any.
const noise::SpecComparison* comparison_for(const pipeline::ChannelAnalysis& c,
                                            const std::string& key) {
    for (const auto& cmp : c.comparison) {
        using P = noise::SpecParameter;
        const P p = cmp.spec.parameter;
        const bool match =
            (key == "Q" && p == P::Quantization) || (key == "N" && p == P::NoiseDensity) ||
            (key == "K" && p == P::RateRandomWalk) || (key == "R" && p == P::RateRamp) ||
            (p == P::BiasInstability && ((key == "sigma_min") == cmp.spec.sigma_min_convention));
        if (match) return &cmp;
    }
    return nullptr;
}

}  // namespace

const std::vector<std::string>& parameter_keys() {
    static const std::vector<std::string> keys = {"Q", "N", "B", "sigma_min", "K", "R"};
    return keys;
}

std::vector<std::string> parameter_units(SensorQuantity q, const std::string& key) {
    const Term t = key == "sigma_min" ? Term::BiasInstability : [&] {
        for (const auto& k : kKeys)
            if (key == k.key) return k.term;
        return Term::RandomWalk;
    }();
    std::vector<std::string> out = {noise::si_unit(t, q)};
    const bool gyro = q == SensorQuantity::AngularRate, acc = q == SensorQuantity::SpecificForce;
    switch (t) {
        case Term::Quantization:
            if (gyro) out.insert(out.end(), {"deg", "arcsec"});
            break;
        case Term::RandomWalk:
            if (gyro) out.insert(out.end(), {"deg/sqrt(h)", "deg/s/sqrt(Hz)", "deg/h/sqrt(Hz)"});
            if (acc) out.insert(out.end(), {"m/s/sqrt(h)", "ug/sqrt(Hz)", "mg/sqrt(Hz)"});
            if (!gyro && !acc) out.insert(out.end(), {"uT/sqrt(Hz)", "uGauss/sqrt(Hz)"});
            break;
        case Term::BiasInstability:
            if (gyro) out.insert(out.end(), {"deg/h", "deg/s"});
            if (acc) out.insert(out.end(), {"mg", "ug"});
            if (!gyro && !acc) out.insert(out.end(), {"uT", "mGauss"});
            break;
        case Term::RateRandomWalk:
            if (gyro) out.insert(out.end(), {"deg/h/sqrt(h)", "deg/s/sqrt(s)"});
            if (acc) out.insert(out.end(), {"mg/sqrt(h)"});
            break;
        case Term::RateRamp:
            if (gyro) out.insert(out.end(), {"deg/h^2"});
            if (acc) out.insert(out.end(), {"mg/h"});
            break;
    }
    return out;
}

ParameterTableData build_parameter_table(const pipeline::AnalysisReport& report,
                                         MethodChoice method,
                                         const std::map<std::string, std::string>& units) {
    ParameterTableData out;
    out.source = report.source;
    out.datasheet = report.datasheet_model;
    out.t_begin = report.t_begin;
    out.t_end = report.t_end;
    for (SensorQuantity q : {SensorQuantity::AngularRate, SensorQuantity::SpecificForce,
                             SensorQuantity::MagneticField}) {
        std::vector<const pipeline::ChannelAnalysis*> chans;
        for (const auto& c : report.channels)
            if (c.noise && c.noise->quantity == q) chans.push_back(&c);
        if (chans.empty()) continue;
        ParameterSection sec;
        sec.sensor = sensor_name(q);
        sec.quantity = q;
        for (const auto& k : kKeys) {
            ParameterRow row;
            row.key = k.key;
            row.label = k.label;
            const std::string si = noise::si_unit(k.term, q);
            auto it = units.find(sec.sensor + "/" + k.key);
            row.unit = it != units.end() ? it->second : si;
            double f = factor(si, row.unit);
            if (!std::isfinite(f)) {
                row.unit = si;
                f = 1.0;
            }
            for (const auto* c : chans) {
                row.channels.push_back(c->name);
                ParameterCell cell;
                const auto& n = *c->noise;
                if (n.status != Status::Ok) {
                    cell.reason = n.message;
                } else if (row.key == "sigma_min") {
                    cell.resolved = n.sigma_min > 0;
                    cell.value = n.sigma_min * f;
                    cell.uncertainty = n.sigma_min_hi > n.sigma_min_lo
                                           ? 0.5 * (n.sigma_min_hi - n.sigma_min_lo) * f
                                           : 0.0;
                    cell.method =
                        n.minimum_is_interior ? "curve minimum" : "curve minimum (last point)";
                } else {
                    const auto& fit = n.fit[k.term];
                    const auto& slope = n.slope[k.term];
                    const noise::TermEstimate* e = method == MethodChoice::Fit     ? &fit
                                                   : method == MethodChoice::Slope ? &slope
                                                   : fit.resolved                  ? &fit
                                                                                   : &slope;
                    cell.resolved = e->resolved;
                    cell.method = e == &fit ? "fit" : "slope";
                    if (e->resolved) {
                        cell.value = e->value * f;
                        cell.uncertainty = std::isfinite(e->uncertainty) ? e->uncertainty * f : 0.0;
                    } else {
                        cell.reason = e->reason;
                    }
                }
                if (const auto* cmp = comparison_for(*c, row.key)) {
                    cell.verdict = verdict_text(cmp->verdict);
                    cell.verdict_label = noise::verdict_label(*cmp);
                    cell.ratio = cmp->ratio;
                    if (row.spec.empty()) {
                        const double v = cmp->spec_si * f;  // spec_si is in the row's SI unit
                        row.spec = noise::format_number(v, 4) +
                                   (cmp->spec.limit == noise::SpecLimit::Max ? " (max)" : " (typ)");
                    }
                }
                row.cells.push_back(cell);
            }
            sec.rows.push_back(std::move(row));
        }
        out.sections.push_back(std::move(sec));
    }
    return out;
}

}  // namespace imuwb::ui
