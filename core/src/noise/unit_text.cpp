// Unit text for readers: UTF-8 on screen and in the report, LaTeX math in the LaTeX export
// (units.hpp: unit_display, unit_latex, number_latex).
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "imuwb/noise/units.hpp"

namespace imuwb::noise {

namespace {

// The UTF-8 spellings Unit::parse takes, and their ASCII ones.
constexpr std::pair<std::string_view, std::string_view> kSpellings[] = {
    {"\xC2\xB0", "deg"}, {"\xC2\xB5", "u"},  {"\xCE\xBC", "u"},
    {"\xC2\xB2", "^2"},  {"\xC2\xB3", "^3"}, {"\xC2\xB7", "*"}};

// The UTF-8 spellings back to ASCII ("√Hz" to "sqrt(Hz)", as far as the next '/').
std::string ascii(std::string_view in) {
    std::string s;
    for (std::size_t i = 0; i < in.size();) {
        const std::string_view rest = in.substr(i);
        if (rest.starts_with("\xE2\x88\x9A")) {
            std::size_t end = in.find('/', i + 3);
            if (end == std::string_view::npos) end = in.size();
            s += "sqrt(" + std::string(in.substr(i + 3, end - i - 3)) + ")";
            i = end;
            continue;
        }
        bool replaced = false;
        for (const auto& [utf8, plain] : kSpellings)
            if (rest.starts_with(utf8)) {
                s += plain;
                i += utf8.size();
                replaced = true;
                break;
            }
        if (!replaced) s += in[i++];
    }
    return s;
}

// One factor of a unit ("sqrt(Hz)", "s^2", "uT", "deg") in its parts.
struct Factor {
    bool root = false;
    std::string prefix;  // "u" for micro (a known unit after it), else empty
    std::string name;    // "T", "deg", "m", "mdeg" ...
    std::string power;   // "2", "3", or another exponent; empty for 1
};

bool known_after_micro(std::string_view n) {
    for (std::string_view u : {"T", "g", "Gauss", "s", "m", "rad", "Hz"})
        if (n == u) return true;
    return false;
}

std::vector<Factor> factors(const std::string& s) {
    // Split at each '/' outside parentheses ("sqrt(a/b)" is one factor).
    std::vector<std::string> parts(1);
    int depth = 0;
    for (char ch : s) {
        if (ch == ' ') continue;
        depth += ch == '(' ? 1 : ch == ')' ? -1 : 0;
        if (ch == '/' && depth == 0)
            parts.emplace_back();
        else
            parts.back() += ch;
    }
    std::vector<Factor> out;
    for (std::string f : parts) {
        Factor x;
        if (f.starts_with("sqrt(") && f.ends_with(")")) {
            x.root = true;
            f = f.substr(5, f.size() - 6);
        }
        if (const auto caret = f.find('^'); caret != std::string::npos) {
            x.power = f.substr(caret + 1);
            f = f.substr(0, caret);
        }
        if (f.size() > 1 && f[0] == 'u' && known_after_micro(f.substr(1))) {
            x.prefix = "u";
            f = f.substr(1);
        }
        x.name = f;
        out.push_back(std::move(x));
    }
    return out;
}

bool is_unit(std::string_view u) {
    try {
        (void)Unit::parse(u);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace

std::string unit_display(std::string_view unit) {
    const std::string a = ascii(unit);
    if (a.empty() || !is_unit(a)) return std::string(unit);
    std::string out;
    for (const Factor& f : factors(a)) {
        if (!out.empty()) out += '/';
        if (f.root) out += "\xE2\x88\x9A";
        if (f.prefix == "u") out += "\xC2\xB5";
        std::string name = f.name == "deg" ? std::string("\xC2\xB0") : f.name;
        for (std::size_t k = name.find('*'); k != std::string::npos; k = name.find('*', k))
            name.replace(k, 1, "\xC2\xB7");  // T*s: T·s
        out += name;
        if (f.power == "2")
            out += "\xC2\xB2";
        else if (f.power == "3")
            out += "\xC2\xB3";
        else if (!f.power.empty())
            out += "^" + f.power;
    }
    return is_unit(out) ? out : std::string(unit);
}

std::string unit_latex(std::string_view unit) {
    const std::string a = ascii(unit);
    if (a.empty() || !is_unit(a)) {
        std::string t;  // no unit: the text, escaped
        for (char ch : a)
            t += (ch == '_' || ch == '%' || ch == '&' || ch == '#' || ch == '$')
                     ? std::string("\\") + ch
                     : std::string(1, ch);
        return t;
    }
    std::string out;
    for (const Factor& f : factors(a)) {
        if (!out.empty()) out += '/';
        std::string name = f.name == "deg" ? std::string("{}^{\\circ}") : f.name;
        for (std::size_t k = name.find('*'); k != std::string::npos; k = name.find('*', k))
            name.replace(k, 1, "\\cdot ");
        std::string body = (f.prefix == "u" ? "\\mu " : "") + name;
        if (f.root) body = "\\sqrt{" + body + "}";
        if (!f.power.empty()) body += "^{" + f.power + "}";
        out += body;
    }
    return "$\\mathrm{" + out + "}$";
}

std::string number_latex(double v, int digits) {
    if (!std::isfinite(v)) return std::isnan(v) ? "---" : (v > 0 ? "$\\infty$" : "$-\\infty$");
    const std::string s = format_number(v, digits);
    const auto e = s.find_first_of("eE");
    if (e == std::string::npos) return "$" + s + "$";
    const int exp = std::stoi(s.substr(e + 1));
    std::string mant = s.substr(0, e);
    return "$" + (mant == "1" ? std::string() : mant + "\\times") + "10^{" + std::to_string(exp) +
           "}$";
}

}  // namespace imuwb::noise
