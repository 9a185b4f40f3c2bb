#include "imuwb/pipeline/json.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imuwb::pipeline {

using nlohmann::json;

json to_json(const analysis::ChannelStats& s) {
    json j = {{"count", s.count},
              {"nan_count", s.nan_count},
              {"inf_count", s.inf_count},
              {"mean", number(s.mean)},
              {"stddev", s.spread_defined ? number(s.stddev) : json(nullptr)},
              {"min", number(s.min)},
              {"max", number(s.max)},
              {"range", number(s.range)}};
    if (s.shape_defined) {
        j["skewness"] = number(s.skewness);
        j["excess_kurtosis"] = number(s.excess_kurtosis);
        j["skewness_adjusted"] = number(s.skewness_adjusted);
        j["excess_kurtosis_adjusted"] = number(s.excess_kurtosis_adjusted);
    } else {
        j["skewness"] = j["excess_kurtosis"] = nullptr;
        j["skewness_adjusted"] = j["excess_kurtosis_adjusted"] = nullptr;
    }
    if (s.quantiles_defined) {
        j["median"] = number(s.median);
        j["q1"] = number(s.q1);
        j["q3"] = number(s.q3);
    }
    if (s.normality_defined) {
        j["jarque_bera"] = {{"statistic", number(s.jarque_bera)}, {"p", number(s.jarque_bera_p)}};
    }
    if (s.anderson_darling_defined) {
        j["anderson_darling"] = {{"statistic", number(s.anderson_darling)},
                                 {"p", number(s.anderson_darling_p)}};
    }
    return j;
}

json to_json(const analysis::Histogram& h) {
    json j = {{"rule", analysis::to_string(h.rule)},
              {"bins", h.bins()},
              {"lo", number(h.lo)},
              {"width", number(h.width)},
              {"count", h.count},
              {"mean", number(h.mean)},
              {"stddev", number(h.stddev)},
              {"counts", h.counts}};
    json expected = json::array();
    for (double e : h.normal_expected)
        expected.push_back(number(e));
    j["normal_expected"] = std::move(expected);
    if (!h.note.empty()) j["note"] = h.note;
    return j;
}

json to_json(const analysis::StationarySummary& s) {
    json j = json::object();
    if (s.accel_defined) {
        j["mean_specific_force"] = {number(s.mean_specific_force.x()),
                                    number(s.mean_specific_force.y()),
                                    number(s.mean_specific_force.z())};
        j["gravity_m_s2"] = number(s.gravity);
        j["tilt_rad"] = {{"roll", number(s.tilt.roll)}, {"pitch", number(s.tilt.pitch)}};
        j["tilt_deg"] = {{"roll", number(s.tilt.roll * 180.0 / std::numbers::pi)},
                         {"pitch", number(s.tilt.pitch * 180.0 / std::numbers::pi)}};
        j["accel_samples"] = s.accel_samples;
    }
    if (s.mag_defined) {
        j["mean_field_T"] = {number(s.mean_field.x()), number(s.mean_field.y()),
                             number(s.mean_field.z())};
        j["field_T"] = number(s.field);
        j["mag_samples"] = s.mag_samples;
    }
    return j;
}

namespace {
const char* noise_id_name(analysis::AllanPoint::NoiseIdMethod m) {
    using M = analysis::AllanPoint::NoiseIdMethod;
    switch (m) {
        case M::Lag1:
            return "lag1";
        case M::B1:
            return "b1";
        case M::Assumed:
            return "assumed";
        case M::None:
            break;
    }
    return "none";
}
}  // namespace

json to_json(const analysis::AllanResult& r) {
    json j = {{"status", to_string(r.status)},
              {"estimator", analysis::to_string(r.estimator)},
              {"tau0", number(r.tau0)},
              {"samples", r.samples},
              {"ci_level", number(r.ci_level)}};
    if (!r.message.empty()) j["message"] = r.message;
    json pts = json::array();
    for (const auto& p : r.points) {
        pts.push_back({{"tau", number(p.tau)},
                       {"m", p.m},
                       {"n", p.n},
                       {"dev", number(p.dev)},
                       {"alpha", p.alpha},
                       {"alpha_known", p.alpha_known},
                       {"noise_id", noise_id_name(p.noise_id)},
                       {"edf", number(p.edf)},
                       {"lo", number(p.lo)},
                       {"hi", number(p.hi)}});
    }
    j["points"] = std::move(pts);
    return j;
}

namespace {

json term_json(const noise::TermEstimate& t) {
    json j = {{"symbol", noise::symbol(t.term)},
              {"name", noise::to_string(t.term)},
              {"resolved", t.resolved},
              {"unit", t.unit},
              {"value", number(t.value)},
              {"uncertainty", number(t.uncertainty)},
              {"points", t.points}};
    if (t.resolved) {
        j["tau_range"] = {number(t.tau_lo), number(t.tau_hi)};
    } else {
        j["reason"] = t.reason;
        j["upper_bound"] = number(t.upper_bound);
    }
    if (!t.note.empty()) j["note"] = t.note;
    if (std::isfinite(t.evidence)) j["evidence"] = number(std::min(t.evidence, 1e12));
    return j;
}

json periodic_json(const noise::PeriodicTerm& p) {
    json j = {{"found", p.found}, {"unit", p.unit}};
    if (p.found) {
        j["frequency_hz"] = number(p.frequency_hz);
        j["period_s"] = number(1.0 / p.frequency_hz);
        j["amplitude"] = number(p.amplitude);
        j["amplitude_uncertainty"] = number(p.amplitude_uncertainty);
        j["tau_peak"] = number(p.tau_peak);
        j["evidence"] = number(p.deviance_gain);
        const auto& sp = p.spectrum;
        json spec = {{"checked", sp.checked}, {"note", sp.note}};
        if (sp.checked)
            spec.update({{"found", sp.found},
                         {"frequency_hz", number(sp.frequency_hz)},
                         {"bin_hz", number(sp.bin_hz)},
                         {"amplitude", number(sp.amplitude)},
                         {"ratio", number(sp.ratio)},
                         {"threshold", number(sp.threshold)}});
        j["spectrum"] = std::move(spec);
    } else {
        j["reason"] = p.reason;
    }
    return j;
}

json adequacy_json(const noise::ModelAdequacy& a) {
    json misfits = json::array();
    for (const auto& f : a.misfits)
        misfits.push_back({{"tau_lo", number(f.tau_lo)},
                           {"tau_hi", number(f.tau_hi)},
                           {"points", f.points},
                           {"worst_ratio", number(f.worst_ratio)},
                           {"below_filter", f.below_filter}});
    json tau = json::array(), model = json::array(), ratio = json::array(), lo = json::array(),
         hi = json::array(), edf = json::array(), z = json::array();
    for (const auto& r : a.residuals) {
        tau.push_back(number(r.tau));
        model.push_back(number(r.model));
        ratio.push_back(number(r.ratio));
        lo.push_back(number(r.lo));
        hi.push_back(number(r.hi));
        edf.push_back(number(r.edf));
        z.push_back(number(r.z));
    }
    return {{"evaluated", a.evaluated},
            {"explains", a.explains()},
            {"chi2", number(a.chi2)},
            {"dof", number(a.dof)},
            {"chi2_per_dof", number(a.chi2_per_dof)},
            {"confidence", noise::kAdequacyConfidence},
            {"outside", a.outside},
            {"misfits", std::move(misfits)},
            {"residuals",
             {{"tau", std::move(tau)},
              {"model", std::move(model)},
              {"ratio", std::move(ratio)},
              {"lo", std::move(lo)},
              {"hi", std::move(hi)},
              {"edf", std::move(edf)},
              {"z", std::move(z)}}},
            {"text", noise::describe(a)}};
}

json method_json(const noise::MethodResult& m) {
    json terms = json::object();
    for (const auto& t : m.terms)
        terms[noise::symbol(t.term)] = term_json(t);
    json j = {{"method", m.method}, {"terms", std::move(terms)}, {"notes", m.notes}};
    if (m.method == "fit") {
        j["chi2_per_dof"] = number(m.chi2_per_dof);
        j["periodic"] = periodic_json(m.periodic);
        j["adequacy"] = adequacy_json(m.adequacy);
    }
    return j;
}

}  // namespace

json to_json(const noise::NoiseParams& p) {
    json j = {{"status", to_string(p.status)},
              {"quantity", noise::to_string(p.quantity)},
              {"channel", p.channel},
              {"slope", method_json(p.slope)},
              {"fit", method_json(p.fit)},
              {"sigma_min", number(p.sigma_min)},
              {"tau_at_min", number(p.tau_at_min)},
              {"sigma_min_interval", {number(p.sigma_min_lo), number(p.sigma_min_hi)}},
              {"b_from_sigma_min", number(p.b_from_sigma_min)},
              {"minimum_is_interior", p.minimum_is_interior}};
    if (!p.message.empty()) j["message"] = p.message;
    return j;
}

json to_json(const noise::SpecComparison& c) {
    json j = {{"parameter", noise::to_string(c.spec.parameter)},
              {"measured", c.measured_name},
              {"available", c.available},
              {"spec_value", number(c.spec.value)},
              {"spec_unit", c.spec.unit},
              {"spec_limit", c.spec.limit == noise::SpecLimit::Max ? "max" : "typical"},
              {"spec_si", number(c.spec_si)},
              {"si_unit", c.si_unit},
              {"verdict", noise::to_string(c.verdict)},
              {"text", c.text}};
    if (c.available) {
        j["measured_si"] = number(c.measured_si);
        j["measured_sigma_si"] = number(c.measured_sigma_si);
        j["measured_in_spec_unit"] = number(c.measured_in_spec_unit);
        j["measured_sigma_in_spec_unit"] = number(c.measured_sigma_in_spec_unit);
        j["ratio"] = number(c.ratio);
    } else {
        j["reason"] = c.reason;
    }
    if (!c.spec.source.empty()) j["source"] = c.spec.source;
    j["verified"] = c.spec.verified;
    return j;
}

json session_json(const session::Session& s) {
    json chans = json::array();
    for (const auto& c : s.channels)
        chans.push_back(
            {{"name", c.name}, {"quantity", session::to_string(c.quantity)}, {"unit", c.unit}});
    return {{"source", s.source_path},
            {"samples", s.size()},
            {"duration_s", number(s.duration_s())},
            {"rate_hz", number(s.rate_hz)},
            {"device",
             {{"model", s.device.model},
              {"hardware_revision", s.device.hardware_revision},
              {"serial", s.device.serial},
              {"firmware", s.device.firmware}}},
            {"channels", std::move(chans)},
            {"load", to_json(s.report)}};
}

json to_json(const AnalysisReport& r, bool with_histograms) {
    json j = {{"status", to_string(r.status)},
              {"source", r.source},
              {"range",
               {{"first_sample", r.first_sample},
                {"samples", r.samples},
                {"t_begin", number(r.t_begin)},
                {"t_end", number(r.t_end)}}},
              {"rate_hz", number(r.rate_hz)},
              {"tau0", number(r.tau0)},
              {"notes", r.notes}};
    if (!r.message.empty()) j["message"] = r.message;
    if (r.stationary) j["stationary"] = to_json(*r.stationary);
    if (r.stationarity.checked) {
        json d = json::array();
        for (const auto& s : r.stationarity.disturbed)
            d.push_back({number(s.begin), number(s.end)});
        j["stationarity"] = {
            {"stationary", r.stationarity.stationary},
            {"window_s", number(r.stationarity.window_s)},
            {"disturbed", std::move(d)},
            {"proposed_range",
             {number(r.stationarity.proposed.begin), number(r.stationarity.proposed.end)}},
            {"proposed_fraction", number(r.stationarity.proposed_fraction)},
            {"text", r.stationarity.text}};
    }
    if (!r.datasheet_model.empty()) j["datasheet"] = r.datasheet_model;
    json chans = json::array();
    for (const auto& c : r.channels) {
        json cj = {{"name", c.name},
                   {"quantity", session::to_string(c.quantity)},
                   {"unit", c.unit},
                   {"stats", to_json(c.stats)}};
        if (with_histograms && c.histogram.bins() > 0) cj["histogram"] = to_json(c.histogram);
        if (c.allan.samples > 0 || c.allan.status != Status::Ok) cj["allan"] = to_json(c.allan);
        if (c.noise) cj["noise"] = to_json(*c.noise);
        if (!c.comparison.empty()) {
            json cmp = json::array();
            for (const auto& x : c.comparison)
                cmp.push_back(to_json(x));
            cj["datasheet_comparison"] = std::move(cmp);
        }
        chans.push_back(std::move(cj));
    }
    j["channels"] = std::move(chans);
    return j;
}

}  // namespace imuwb::pipeline
