#include "report_text.hpp"

#include <exception>

#include "imuwb/noise/units.hpp"
#include "imuwb/render/report.hpp"

namespace imuwb::render::detail {

std::string sensor_of(const std::string& channel) {
    return channel.substr(0, channel.find('_'));
}

std::vector<SensorGroup> sensor_groups(const pipeline::AnalysisReport& r) {
    std::vector<SensorGroup> out;
    for (const auto& c : r.channels) {
        const std::string s = sensor_of(c.name);
        auto it = out.begin();
        for (; it != out.end(); ++it)
            if (it->sensor == s) break;
        if (it == out.end()) {
            out.push_back({s, {}});
            it = out.end() - 1;
        }
        it->channels.push_back(&c);
    }
    return out;
}

QString term_name(noise::Term t, noise::SensorQuantity q) {
    using noise::SensorQuantity;
    using noise::Term;
    switch (t) {
        case Term::Quantization:
            return "quantization noise";
        case Term::RandomWalk:
            return q == SensorQuantity::AngularRate     ? "angle random walk"
                   : q == SensorQuantity::SpecificForce ? "velocity random walk"
                                                        : "noise density";
        case Term::BiasInstability:
            return "bias instability";
        case Term::RateRandomWalk:
            return q == SensorQuantity::AngularRate     ? "rate random walk"
                   : q == SensorQuantity::SpecificForce ? "acceleration random walk"
                                                        : "random walk";
        case Term::RateRamp:
            return "rate ramp";
    }
    return "?";
}

QString customary(double si_value, const std::string& si_unit, noise::SensorQuantity q,
                  noise::Term t) {
    const char* u = noise::customary_unit(q, t);
    if (!u || si_unit.empty()) return {};
    try {
        return format_number(noise::convert(si_value, si_unit, u), 4) + " " +
               QString::fromStdString(noise::unit_display(u));
    } catch (const std::exception&) {
        return {};
    }
}

}  // namespace imuwb::render::detail
