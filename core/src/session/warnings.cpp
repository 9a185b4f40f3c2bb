// Loader warnings grouped by kind (warnings.hpp).
#include "imuwb/session/warnings.hpp"

#include <unordered_map>

namespace imuwb::session {

std::string warning_kind(std::string_view warning) {
    std::string k;
    k.reserve(warning.size());
    bool in_digits = false;
    for (const char c : warning) {
        const bool digit = c >= '0' && c <= '9';
        if (digit && !in_digits) k.push_back('#');
        if (!digit) k.push_back(c);
        in_digits = digit;
    }
    return k;
}

std::vector<std::string> collapse_warnings(const std::vector<std::string>& warnings,
                                           std::size_t keep) {
    std::vector<std::vector<std::size_t>> groups;  // indices into warnings, by kind
    std::unordered_map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < warnings.size(); ++i) {
        const auto [it, fresh] = index.try_emplace(warning_kind(warnings[i]), groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(i);
    }
    std::vector<std::string> out;
    for (const auto& g : groups) {
        const std::size_t shown = g.size() <= keep + 1 ? g.size() : keep;
        for (std::size_t k = 0; k < shown; ++k)
            out.push_back(warnings[g[k]]);
        if (shown < g.size())
            out.push_back("... and " + std::to_string(g.size() - shown) +
                          " more like the one above");
    }
    return out;
}

}  // namespace imuwb::session
