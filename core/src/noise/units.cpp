#include "imuwb/noise/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace imuwb::noise {
namespace {

constexpr int kTime = 2;  // index of time in Dimension::twice (angle, length, time, tesla)
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG0 = 9.80665;

struct Atom {
    const char* name;
    double scale;
    std::array<int, 4> twice;
};

// Explicit table rather than general SI prefixes: "mg" (milli-g) and "mG" (milli-Gauss) must not
// be guessed from each other.
constexpr std::array<Atom, 36> kAtoms{{
    {"1", 1.0, {0, 0, 0, 0}},
    {"rad", 1.0, {2, 0, 0, 0}},
    {"mrad", 1e-3, {2, 0, 0, 0}},
    {"urad", 1e-6, {2, 0, 0, 0}},
    {"deg", kDeg, {2, 0, 0, 0}},
    {"mdeg", 1e-3 * kDeg, {2, 0, 0, 0}},
    {"m", 1.0, {0, 2, 0, 0}},
    {"mm", 1e-3, {0, 2, 0, 0}},
    {"cm", 1e-2, {0, 2, 0, 0}},
    {"km", 1e3, {0, 2, 0, 0}},
    {"s", 1.0, {0, 0, 2, 0}},
    {"sec", 1.0, {0, 0, 2, 0}},
    {"ms", 1e-3, {0, 0, 2, 0}},
    {"us", 1e-6, {0, 0, 2, 0}},
    {"ns", 1e-9, {0, 0, 2, 0}},
    {"min", 60.0, {0, 0, 2, 0}},
    {"h", 3600.0, {0, 0, 2, 0}},
    {"hr", 3600.0, {0, 0, 2, 0}},
    {"Hz", 1.0, {0, 0, -2, 0}},
    {"kHz", 1e3, {0, 0, -2, 0}},
    {"g", kG0, {0, 2, -4, 0}},
    {"mg", 1e-3 * kG0, {0, 2, -4, 0}},
    {"ug", 1e-6 * kG0, {0, 2, -4, 0}},
    {"T", 1.0, {0, 0, 0, 2}},
    {"mT", 1e-3, {0, 0, 0, 2}},
    {"uT", 1e-6, {0, 0, 0, 2}},
    {"nT", 1e-9, {0, 0, 0, 2}},
    {"G", 1e-4, {0, 0, 0, 2}},
    {"Gauss", 1e-4, {0, 0, 0, 2}},
    {"gauss", 1e-4, {0, 0, 0, 2}},
    {"mG", 1e-7, {0, 0, 0, 2}},
    {"mGauss", 1e-7, {0, 0, 0, 2}},
    {"uG", 1e-10, {0, 0, 0, 2}},
    {"uGauss", 1e-10, {0, 0, 0, 2}},
    {"dph", kDeg / 3600.0, {2, 0, -2, 0}},  // deg/h, as some datasheets write it
    {"dps", kDeg, {2, 0, -2, 0}},           // deg/s
}};

struct UnitTerm {
    double scale = 1.0;
    Dimension dim;
};

UnitTerm power(const UnitTerm& t, int twice_exp) {  // t^(twice_exp/2)
    UnitTerm r;
    r.scale = std::pow(t.scale, twice_exp / 2.0);
    for (int i = 0; i < 4; ++i) {
        const int e = t.dim.twice[static_cast<std::size_t>(i)] * twice_exp;
        if (e % 2 != 0) throw UnitError("unit exponent below one half");
        r.dim.twice[static_cast<std::size_t>(i)] = e / 2;
    }
    return r;
}

UnitTerm multiply(const UnitTerm& a, const UnitTerm& b, int sign) {
    UnitTerm r;
    r.scale = sign > 0 ? a.scale * b.scale : a.scale / b.scale;
    for (std::size_t i = 0; i < 4; ++i)
        r.dim.twice[i] = a.dim.twice[i] + sign * b.dim.twice[i];
    return r;
}

// Replaces the few UTF-8 spellings by ASCII ones.
std::string normalise(std::string_view in) {
    std::string s(in);
    auto replace_all = [&s](std::string_view from, std::string_view to) {
        for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
            s.replace(p, from.size(), to);
    };
    replace_all("\xC2\xB0", "deg");        // degree sign
    replace_all("\xC2\xB5", "u");          // micro sign
    replace_all("\xCE\xBC", "u");          // Greek mu
    replace_all("\xE2\x88\x9A", "sqrt ");  // square root sign, applies to the next factor
    replace_all("\xC2\xB2", "^2");
    replace_all("\xC2\xB3", "^3");
    replace_all("\xC2\xB7", "*");  // middle dot: a product
    return s;
}

class Parser {
  public:
    Parser(std::string_view original, std::string text)
        : original_(original), s_(std::move(text)) {}

    UnitTerm parse() {
        skip_space();
        if (pos_ == s_.size()) fail("empty unit");
        UnitTerm t = expr();
        skip_space();
        if (pos_ != s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'");
        return t;
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw UnitError("bad unit \"" + std::string(original_) + "\" at character " +
                        std::to_string(pos_ + 1) + ": " + what);
    }
    void skip_space() {
        while (pos_ < s_.size() && s_[pos_] == ' ')
            ++pos_;
    }
    bool at(char c) {
        skip_space();
        return pos_ < s_.size() && s_[pos_] == c;
    }

    UnitTerm expr() {
        UnitTerm t = factor();
        for (;;) {
            skip_space();
            if (pos_ >= s_.size() || s_[pos_] == ')') return t;
            int sign = 1;
            if (s_[pos_] == '/') {
                sign = -1;
                ++pos_;
            } else if (s_[pos_] == '*' || s_[pos_] == '.') {
                ++pos_;
            }  // juxtaposition ("N m") also multiplies
            t = multiply(t, factor(), sign);
        }
    }

    UnitTerm factor() {
        skip_space();
        if (pos_ >= s_.size()) fail("expected a unit");
        UnitTerm base;
        if (s_[pos_] == '(') {
            ++pos_;
            base = expr();
            if (!at(')')) fail("expected ')'");
            ++pos_;
        } else if (s_.compare(pos_, 4, "sqrt") == 0) {
            pos_ += 4;
            UnitTerm inner;
            if (at('(')) {
                ++pos_;
                inner = expr();
                if (!at(')')) fail("expected ')'");
                ++pos_;
            } else {
                inner = factor();
            }
            try {
                base = power(inner, 1);
            } catch (const UnitError& e) {
                fail(e.what());
            }
        } else {
            base = atom();
        }
        if (at('^')) {
            ++pos_;
            base = apply_exponent(base);
        }
        return base;
    }

    UnitTerm apply_exponent(const UnitTerm& base) {
        skip_space();
        const std::size_t start = pos_;
        bool paren = false;
        if (pos_ < s_.size() && s_[pos_] == '(') {
            paren = true;
            ++pos_;
        }
        std::size_t end = pos_;
        while (end < s_.size() &&
               (std::isdigit(static_cast<unsigned char>(s_[end])) || s_[end] == '-' ||
                s_[end] == '+' || s_[end] == '.' || (paren && s_[end] == '/')))
            ++end;
        const std::string num = s_.substr(pos_, end - pos_);
        double value = 0.0;
        const auto slash = num.find('/');
        try {
            std::size_t used = 0;
            if (slash == std::string::npos) {
                value = std::stod(num, &used);
                if (used != num.size()) throw std::invalid_argument("x");
            } else {
                const std::string a = num.substr(0, slash), b = num.substr(slash + 1);
                value = std::stod(a) / std::stod(b);
            }
        } catch (const std::exception&) {
            pos_ = start;
            fail("expected an exponent");
        }
        pos_ = end;
        if (paren) {
            if (!at(')')) fail("expected ')' after the exponent");
            ++pos_;
        }
        const double twice = value * 2.0;
        if (std::abs(twice - std::round(twice)) > 1e-9 || std::abs(twice) > 16) {
            pos_ = start;
            fail("exponent must be a multiple of 1/2");
        }
        return power(base, static_cast<int>(std::lround(twice)));
    }

    UnitTerm atom() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
            ++pos_;
        const std::string name = s_.substr(start, pos_ - start);
        for (const auto& a : kAtoms) {
            if (name == a.name) {
                UnitTerm t;
                t.scale = a.scale;
                t.dim.twice = a.twice;
                return t;
            }
        }
        pos_ = start;
        if (name.empty()) fail("expected a unit name");
        fail("unknown unit \"" + name + "\"");
    }

    std::string_view original_;
    std::string s_;
    std::size_t pos_ = 0;
};

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
        ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
        --e;
    return std::string(s.substr(b, e - b));
}

}  // namespace

std::string Dimension::describe() const {
    static constexpr std::array<const char*, 4> names{"angle", "length", "time", "magnetic-field"};
    std::string out;
    for (std::size_t i = 0; i < 4; ++i) {
        const int e = twice[i];
        if (e == 0) continue;
        if (!out.empty()) out += ' ';
        out += names[i];
        if (e == 2) continue;
        out += '^';
        out += e % 2 == 0 ? std::to_string(e / 2) : std::to_string(e) + "/2";
    }
    return out.empty() ? "dimensionless" : out;
}

Unit Unit::parse(std::string_view text) {
    const std::string t = trim(text);
    Parser p(text, normalise(t));
    const UnitTerm term = p.parse();
    return Unit{t, term.scale, term.dim};
}

Unit Unit::si(const Dimension& dim) {
    std::string num, den;
    auto put = [](std::string& out, const char* sym, int e, const char* sep) {
        const int k = e / 2;
        if (k > 0) {
            out += sep;
            out += sym;
            if (k > 1) out += "^" + std::to_string(k);
        }
        if (e % 2 != 0) out += std::string(sep) + "sqrt(" + sym + ")";
    };
    static constexpr std::array<const char*, 4> syms{"rad", "m", "s", "T"};
    for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) {
        const int e = dim.twice[i];
        if (e > 0) put(num, syms[i], e, "*");
        if (e < 0) put(den, syms[i], -e, "/");
    }
    // Time: an odd exponent reads as s^j / sqrt(Hz) (rad/s/sqrt(Hz), T/sqrt(Hz), m/s^3/sqrt(Hz)).
    const int et = dim.twice[kTime];
    const int j2 = et % 2 == 0 ? et : et - 1;  // twice the integer power of s
    if (j2 > 0) put(num, "s", j2, "*");
    if (j2 < 0) put(den, "s", -j2, "/");
    if (et % 2 != 0) den += "/sqrt(Hz)";
    if (!num.empty()) num.erase(0, 1);  // the leading '*'
    if (num.empty()) num = "1";
    return Unit{den.empty() ? num : num + den, 1.0, dim};
}

double conversion_factor(const Unit& from, const Unit& to) {
    if (!from.compatible(to))
        throw UnitError("cannot convert " + from.text + " (" + from.dim.describe() + ") to " +
                        to.text + " (" + to.dim.describe() + ")");
    return from.scale / to.scale;
}

double convert(double value, std::string_view from, std::string_view to) {
    return value * conversion_factor(Unit::parse(from), Unit::parse(to));
}

std::string format_number(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string Quantity::str(int digits) const {
    if (unit.text == "1" || unit.text.empty()) return format_number(value, digits);
    return format_number(value, digits) + " " + unit.text;
}

}  // namespace imuwb::noise
