#include "csv_tokenize.hpp"

#include <array>

namespace imuwb::session::csvdetail {

namespace {
std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}
}  // namespace

void split_fields(std::string_view line, char delim, std::vector<std::string_view>& out,
                  std::string& arena) {
    out.clear();
    arena.clear();
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n'))
        line.remove_suffix(1);
    const bool ws = delim == ' ';
    const auto is_sep = [&](char c) { return ws ? (c == ' ' || c == '\t') : c == delim; };
    std::size_t i = 0;
    if (ws) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
            ++i;
        if (i == line.size()) return;
    }
    // Every byte of the line goes into the arena at most once, so with this capacity it never
    // reallocates and the views into it stay valid.
    bool reserved = false;
    while (true) {
        // Leading spaces of a field.
        while (!ws && i < line.size() && line[i] == ' ')
            ++i;
        if (i < line.size() && line[i] == '"') {
            if (!reserved) {
                arena.reserve(line.size());
                reserved = true;
            }
            const std::size_t from = arena.size();
            ++i;
            while (i < line.size()) {
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        arena.push_back('"');
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                arena.push_back(line[i++]);
            }
            // Anything after the closing quote up to the delimiter is kept.
            while (i < line.size() && !is_sep(line[i]))
                arena.push_back(line[i++]);
            out.emplace_back(arena.data() + from, arena.size() - from);
        } else {
            std::size_t j = i;
            if (ws) {
                while (j < line.size() && !is_sep(line[j]))
                    ++j;
            } else {
                j = line.find(delim, i);
                if (j == std::string_view::npos) j = line.size();
            }
            out.push_back(trim(line.substr(i, j - i)));
            i = j;
        }
        if (i >= line.size()) break;
        // Skip the delimiter (a run of blanks in whitespace mode).
        if (ws) {
            while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
                ++i;
            if (i >= line.size()) break;
        } else {
            ++i;
            if (i == line.size()) {
                out.emplace_back();  // a trailing delimiter ends with an empty field
                break;
            }
        }
    }
}

char detect_delimiter(std::string_view line) {
    constexpr std::array<char, 3> cands = {',', '\t', ';'};
    std::array<int, 3> n{};
    bool q = false;
    for (char c : line) {
        if (c == '"') q = !q;
        if (q) continue;
        for (std::size_t k = 0; k < cands.size(); ++k)
            if (c == cands[k]) ++n[k];
    }
    std::size_t best = 0;
    for (std::size_t k = 1; k < cands.size(); ++k)
        if (n[k] > n[best]) best = k;
    return n[best] > 0 ? cands[best] : ' ';
}

std::string lower(std::string_view s) {
    std::string r(s);
    for (auto& c : r)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return r;
}

}  // namespace imuwb::session::csvdetail
