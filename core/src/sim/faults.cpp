// The --faults specification (virtual_vn100.hpp).
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

#include "imuwb/protocol/number.hpp"
#include "imuwb/sim/virtual_vn100.hpp"

namespace imuwb::sim {

namespace {

double number(std::string_view text, std::string_view token, const char* what) {
    double v = 0;
    if (protocol::parse_double(text, v) != protocol::NumberStatus::Ok)
        throw std::invalid_argument("--faults: '" + std::string(token) + "': expected " + what);
    return v;
}

double probability(std::string_view text, std::string_view token) {
    const double p = number(text, token, "a probability in [0, 1]");
    if (p < 0 || p > 1)
        throw std::invalid_argument("--faults: '" + std::string(token) +
                                    "': expected a probability in [0, 1]");
    return p;
}

void pair_of_times(std::string_view text, std::string_view token, double& a, double& b) {
    const auto colon = text.find(':');
    if (colon == std::string_view::npos)
        throw std::invalid_argument("--faults: '" + std::string(token) +
                                    "': expected AFTER_S:FOR_S (e.g. stall=30:5)");
    a = number(text.substr(0, colon), token, "AFTER_S:FOR_S, two numbers of seconds");
    b = number(text.substr(colon + 1), token, "AFTER_S:FOR_S, two numbers of seconds");
    if (a < 0 || b < 0)
        throw std::invalid_argument("--faults: '" + std::string(token) +
                                    "': times must be >= 0 seconds");
}

}  // namespace

Faults parse_faults(std::string_view spec) {
    Faults f;
    if (spec.empty() || spec == "none") return f;
    std::size_t pos = 0;
    while (true) {
        std::size_t comma = spec.find(',', pos);
        if (comma == std::string_view::npos) comma = spec.size();
        const std::string_view token = spec.substr(pos, comma - pos);
        const auto eq = token.find('=');
        if (token.empty() || eq == std::string_view::npos)
            throw std::invalid_argument(
                "--faults: '" + std::string(token) +
                "': expected NAME=VALUE with NAME one of corrupt, garbage, drop, stall, "
                "disconnect");
        const std::string_view name = token.substr(0, eq), value = token.substr(eq + 1);
        if (name == "corrupt") {
            f.corrupt_checksum_prob = probability(value, token);
        } else if (name == "garbage") {
            f.garbage_prob = probability(value, token);
        } else if (name == "drop") {
            f.drop_prob = probability(value, token);
        } else if (name == "stall") {
            pair_of_times(value, token, f.stall_after_s, f.stall_for_s);
        } else if (name == "disconnect") {
            pair_of_times(value, token, f.disconnect_after_s, f.reconnect_after_s);
        } else {
            throw std::invalid_argument("--faults: unknown fault '" + std::string(name) +
                                        "' (expected corrupt, garbage, drop, stall or disconnect)");
        }
        if (comma >= spec.size()) break;
        pos = comma + 1;
    }
    return f;
}

std::string to_string(const Faults& f) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    const char* sep = "";
    auto add = [&](const char* text) {
        s << sep << text;
        sep = ",";
    };
    if (f.corrupt_checksum_prob > 0) {
        add("corrupt=");
        s << f.corrupt_checksum_prob;
    }
    if (f.garbage_prob > 0) {
        add("garbage=");
        s << f.garbage_prob;
    }
    if (f.drop_prob > 0) {
        add("drop=");
        s << f.drop_prob;
    }
    if (f.stall_after_s >= 0) {
        add("stall=");
        s << f.stall_after_s << ':' << f.stall_for_s;
    }
    if (f.disconnect_after_s >= 0) {
        add("disconnect=");
        s << f.disconnect_after_s << ':' << f.reconnect_after_s;
    }
    const std::string out = s.str();
    return out.empty() ? "none" : out;
}

}  // namespace imuwb::sim
