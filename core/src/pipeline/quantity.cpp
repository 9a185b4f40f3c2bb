#include "imuwb/pipeline/quantity.hpp"

#include <algorithm>
#include <stdexcept>

#include "imuwb/noise/units.hpp"

namespace imuwb::pipeline {

bool parse_quantity(std::string_view t, session::Quantity& out) {
    if (t == "gyro" || t == "angular_rate" || t == "rate") {
        out = session::Quantity::AngularRate;
    } else if (t == "accel" || t == "specific_force" || t == "acceleration") {
        out = session::Quantity::SpecificForce;
    } else if (t == "mag" || t == "magnetic_field") {
        out = session::Quantity::MagneticField;
    } else {
        return false;
    }
    return true;
}

const char* si_unit_of(session::Quantity q) noexcept {
    switch (q) {
        case session::Quantity::AngularRate:
            return "rad/s";
        case session::Quantity::SpecificForce:
            return "m/s^2";
        case session::Quantity::MagneticField:
            return "T";
        default:
            return "";
    }
}

std::string channel_list(const session::Session& s) {
    std::string have;
    for (const auto& c : s.channels)
        have += (have.empty() ? "" : ", ") + c.name;
    return have.empty() ? "no channels" : have;
}

void assign_quantity(session::Session& s, const std::vector<std::string>& channels,
                     session::Quantity q, const std::string& unit) {
    const std::string si = si_unit_of(q);
    if (si.empty())
        throw std::invalid_argument(
            "a quantity is gyro, accel or mag (angular rate, specific "
            "force or magnetic field)");
    double factor = 1.0;
    if (!unit.empty()) {
        try {
            factor = noise::conversion_factor(noise::Unit::parse(unit), noise::Unit::parse(si));
        } catch (const std::exception& e) {
            throw std::invalid_argument("--unit " + unit + ": not a unit of " + si + " (" +
                                        e.what() + ")");
        }
    }
    std::vector<session::Channel*> targets;
    if (channels.empty()) {
        for (auto& c : s.channels)
            if (c.quantity == session::Quantity::Other) targets.push_back(&c);
        if (targets.empty())
            throw std::invalid_argument("every channel already has a quantity (" + channel_list(s) +
                                        "): name the ones to change");
    } else {
        for (const auto& name : channels) {
            auto it = std::find_if(s.channels.begin(), s.channels.end(),
                                   [&](const session::Channel& c) { return c.name == name; });
            if (it == s.channels.end())
                throw std::invalid_argument("no channel '" + name +
                                            "' (the session has: " + channel_list(s) + ")");
            targets.push_back(&*it);
        }
    }
    for (auto* c : targets) {
        c->quantity = q;
        c->unit = si;
        if (factor != 1.0) c->values.transform([factor](double v) { return v * factor; });
    }
}

}  // namespace imuwb::pipeline
