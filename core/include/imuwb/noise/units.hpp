#pragma once
// A small units layer for noise parameters and datasheet figures (allan-variance.md section 7).
//
// A Unit is a scale to SI and a dimension over four base quantities: angle (rad), length (m),
// time (s) and magnetic flux density (T). Angle is kept as a dimension of its own so that rad/s
// and Hz are never confused. Exponents are held doubled, so that sqrt(Hz) and sqrt(h) are exact.
//
// Unit strings parse and print: "deg/sqrt(h)", "rad/s/sqrt(Hz)", "deg/h/sqrt(h)", "m/s^2", "mg",
// "ug/sqrt(Hz)", "m/s/sqrt(h)", "uGauss/sqrt(Hz)", "T", "rad/s^2". "a/b/c" means a/(b*c). A few
// UTF-8 spellings are accepted as well: "°/h", "µg/√Hz". Degrees use 180/pi, g0 = 9.80665 m/s^2,
// 1 Gauss = 1e-4 T.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace imuwb::noise {

// A bad unit string, or a conversion between incompatible units.
class UnitError : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

// Doubled exponents of angle, length, time and tesla: {2, 0, -3, 0} is rad s^-3/2.
struct Dimension {
    std::array<int, 4> twice{0, 0, 0, 0};
    friend bool operator==(const Dimension&, const Dimension&) = default;
    // "angle time^-1/2" style, for messages; "dimensionless" when all zero.
    std::string describe() const;
};

struct Unit {
    std::string text;    // as given (trimmed), or the canonical SI text
    double scale = 1.0;  // one of this unit, in the SI unit of the same dimension
    Dimension dim;

    // Throws UnitError naming the string and the position of the problem.
    static Unit parse(std::string_view text);
    // The SI unit of a dimension, spelled the way IMU people read it: "rad/s/sqrt(Hz)",
    // "m/s^3/sqrt(Hz)", "T", "rad".
    static Unit si(const Dimension& dim);

    bool compatible(const Unit& other) const noexcept { return dim == other.dim; }
    Unit si_unit() const { return si(dim); }
};

// Factor that converts a value in `from` to `to`: value_to = value_from * factor.
// Throws UnitError ("cannot convert deg/h (angle time^-1) to m/s^2 (length time^-2)").
double conversion_factor(const Unit& from, const Unit& to);
double convert(double value, std::string_view from, std::string_view to);

// A value with its unit.
struct Quantity {
    double value = 0.0;
    Unit unit;

    Quantity() = default;
    Quantity(double v, Unit u) : value(v), unit(std::move(u)) {}
    Quantity(double v, std::string_view u) : value(v), unit(Unit::parse(u)) {}

    Quantity to(const Unit& target) const {
        return {value * conversion_factor(unit, target), target};
    }
    Quantity to(std::string_view target) const { return to(Unit::parse(target)); }
    Quantity to_si() const { return to(unit.si_unit()); }
    double in_si() const { return value * unit.scale; }
    // "0.21 deg/sqrt(h)" with `digits` significant digits.
    std::string str(int digits = 6) const;
};

// Formats a number with `digits` significant digits (%g style).
std::string format_number(double v, int digits = 6);

// The one home of unit text as a reader reads it (the GUI, the report, the LaTeX export).
// A unit string (ASCII or the UTF-8 spellings Unit::parse takes, with any SI prefix) in UTF-8:
// "rad/s/√Hz", "m/s²", "°/√h", "µT", "µg/√Hz"; a prefixed degree stays "mdeg". What it
// returns parses back to the same unit. Text that is no unit is returned as it is.
std::string unit_display(std::string_view unit);
// The same unit as LaTeX math: "$\mathrm{rad/s/\sqrt{Hz}}$", "$\mathrm{m/s^{2}}$",
// "$\mathrm{{}^{\circ}/\sqrt{h}}$", "$\mathrm{\mu T}$".
std::string unit_latex(std::string_view unit);
// A number with `digits` significant digits as LaTeX math, a power of ten instead of
// e-notation: "$1.2\times10^{-5}$", "$0.21$".
std::string number_latex(double v, int digits = 6);

}  // namespace imuwb::noise
