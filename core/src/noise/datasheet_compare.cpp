// Measured noise parameters against a datasheet (datasheet.hpp).
#include <cmath>
#include <cstdio>

#include "imuwb/noise/datasheet.hpp"
#include "imuwb/noise/units.hpp"
#include "noise/detail.hpp"

namespace imuwb::noise {
namespace {

using detail::fmt;

bool term_of(SpecParameter p, Term& t) {
    switch (p) {
        case SpecParameter::Quantization:
            t = Term::Quantization;
            return true;
        case SpecParameter::NoiseDensity:
            t = Term::RandomWalk;
            return true;
        case SpecParameter::BiasInstability:
            t = Term::BiasInstability;
            return true;
        case SpecParameter::RateRandomWalk:
            t = Term::RateRandomWalk;
            return true;
        case SpecParameter::RateRamp:
            t = Term::RateRamp;
            return true;
        default:
            return false;
    }
}

}  // namespace

const char* to_string(Verdict v) noexcept {
    switch (v) {
        case Verdict::Within:
            return "within";
        case Verdict::Marginal:
            return "marginal";
        case Verdict::Outside:
            return "outside";
        case Verdict::Typical:
            return "typical";
        case Verdict::NotReached:
            return "not reached";
        case Verdict::NotCompared:
            return "not compared";
    }
    return "?";
}

std::string verdict_label(const SpecComparison& c) {
    switch (c.verdict) {
        case Verdict::Within:
            return "within spec";
        case Verdict::Marginal:
            return "marginal";
        case Verdict::Outside:
            return "outside spec";
        case Verdict::Typical: {
            char buf[32];
            std::snprintf(buf, sizeof buf, c.ratio >= 0.01 && c.ratio < 100 ? "%.2f" : "%.3g",
                          c.ratio);
            return std::string(buf) + "x typical";
        }
        case Verdict::NotReached:
            return "not reached";
        case Verdict::NotCompared:
            return "";
    }
    return "";
}

std::vector<SpecComparison> compare(const NoiseParams& m, const SensorSpec& sensor) {
    std::vector<SpecComparison> out;
    for (const auto& spec : sensor.specs) {
        Term term{};
        if (!term_of(spec.parameter, term)) continue;  // range, resolution, bandwidth
        SpecComparison c;
        c.spec = spec;
        c.si_unit = si_unit(term, m.quantity);
        const Unit su = Unit::parse(c.si_unit);
        const Unit du = Unit::parse(spec.unit);
        c.spec_si = spec.value * conversion_factor(du, su);
        if (!spec.compare) {
            c.reason = "the datasheet entry is marked compare=false" +
                       (spec.note.empty() ? std::string() : " (" + spec.note + ")");
            c.text = std::string(to_string(spec.parameter)) + ": not compared: " + c.reason;
            out.push_back(std::move(c));
            continue;
        }
        if (m.status != Status::Ok) {
            c.reason = "no measurement: " + m.message;
        } else if (spec.parameter == SpecParameter::BiasInstability && spec.sigma_min_convention) {
            c.measured_name = "sigma_min";
            c.available = m.sigma_min > 0;
            c.measured_si = m.sigma_min;
            c.measured_sigma_si = m.sigma_min_hi > m.sigma_min && m.sigma_min_lo > 0
                                      ? 0.5 * (m.sigma_min_hi - m.sigma_min_lo)
                                      : 0.0;
            if (!m.minimum_is_interior) {
                // The floor lies beyond the last point, at least an octave on; a point at tau
                // needs a record of about 4 tau: more than 8 times the last tau.
                const double record = static_cast<double>(m.samples) * m.tau0;
                c.reason = "not reached: the curve still falls at its last point (tau " +
                           fmt(m.tau_at_min) +
                           " s), so sigma_min only bounds the floor from "
                           "above; the record" +
                           (record > 0 ? " (" + fmt(record) + " s)" : std::string()) +
                           " is too short to see bias instability (needs > " +
                           fmt(8.0 * m.tau_at_min) + " s)";
            }
        } else {
            for (const MethodResult* r : {&m.fit, &m.slope}) {
                const auto& e = (*r)[term];
                if (!e.resolved) continue;
                c.available = true;
                c.measured_name = std::string(symbol(term)) + " (" + r->method + ")";
                c.measured_si = e.value;
                c.measured_sigma_si = e.uncertainty;
                break;
            }
            if (!c.available) {
                c.reason = std::string(symbol(term)) + " not resolved: " + m.fit[term].reason;
                if (std::isfinite(m.fit[term].upper_bound))
                    c.reason += "; upper bound " + fmt(m.fit[term].upper_bound) + " " + c.si_unit;
            }
        }
        const std::string label = std::string(to_string(spec.parameter)) + " [" +
                                  (spec.limit == SpecLimit::Max ? "max" : "typical") +
                                  (spec.verified ? "" : ", UNVERIFIED") + "]";
        const std::string spec_txt =
            fmt(spec.value, 4) + " " + spec.unit + " (" + fmt(c.spec_si, 4) + " " + c.si_unit + ")";
        if (!c.available) {
            c.text = label + ": spec " + spec_txt + "; " + c.reason;
            out.push_back(std::move(c));
            continue;
        }
        const double f = conversion_factor(su, du);
        c.measured_in_spec_unit = c.measured_si * f;
        c.measured_sigma_in_spec_unit = c.measured_sigma_si * f;
        c.ratio = c.spec_si > 0 ? c.measured_si / c.spec_si : detail::kNaN;
        const double hi = c.measured_si + 2.0 * c.measured_sigma_si;
        const double lo = c.measured_si - 2.0 * c.measured_sigma_si;
        const bool not_reached = spec.parameter == SpecParameter::BiasInstability &&
                                 spec.sigma_min_convention && !m.minimum_is_interior;
        c.verdict = not_reached                        ? Verdict::NotReached
                    : spec.limit == SpecLimit::Typical ? Verdict::Typical
                    : hi <= c.spec_si                  ? Verdict::Within
                    : lo > c.spec_si                   ? Verdict::Outside
                                                       : Verdict::Marginal;
        c.text =
            label + ": measured " + c.measured_name + " = " + fmt(c.measured_in_spec_unit, 4) +
            " +- " + fmt(c.measured_sigma_in_spec_unit, 2) + " " + spec.unit + " (" +
            fmt(c.measured_si, 4) + " " + c.si_unit + ") vs spec " + spec_txt + ": " +
            (c.verdict == Verdict::Typical ? verdict_label(c)
                                           : "ratio " + fmt(c.ratio, 3) + ", " + verdict_label(c));
        if (c.verdict == Verdict::Typical)
            c.text += " (a typical figure, not a guaranteed limit: no verdict)";
        if (!c.reason.empty()) c.text += "; " + c.reason;
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace imuwb::noise
