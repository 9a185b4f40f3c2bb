// Units: the conversions of allan-variance.md section 7, parsing, printing and errors.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "imuwb/noise/units.hpp"

using imuwb::noise::convert;
using imuwb::noise::Quantity;
using imuwb::noise::Unit;
using imuwb::noise::UnitError;

namespace {
// The reference prints its factors to 5-6 significant digits: compare to that precision.
constexpr double kRef6 = 5e-6;    // relative, for 6-digit reference values
constexpr double kRef5 = 5e-5;    // relative, for 5-digit reference values
constexpr double kExact = 1e-12;  // relative, for exact definitions (180/pi, g0, 1e-4)

void expect_rel(double got, double want, double rel) {
    EXPECT_NEAR(got, want, std::abs(want) * rel) << "got " << got << " want " << want;
}
}  // namespace

TEST(Units, ReferenceSection7AngleRandomWalk) {
    expect_rel(convert(1.0, "deg/sqrt(h)", "rad/s/sqrt(Hz)"), 2.90888e-4, kRef6);
    expect_rel(convert(1.0, "deg/s/sqrt(Hz)", "deg/sqrt(h)"), 60.0, kExact);
    // Independent: 1 deg/sqrt(h) = (pi/180) rad / sqrt(3600 s).
    expect_rel(convert(1.0, "deg/sqrt(h)", "rad/sqrt(s)"), std::numbers::pi / 180.0 / 60.0, kExact);
    expect_rel(convert(1.0, "deg/h/sqrt(Hz)", "rad/s/sqrt(Hz)"), std::numbers::pi / 180.0 / 3600.0,
               kExact);
}

TEST(Units, ReferenceSection7RatesAndRateRandomWalk) {
    expect_rel(convert(1.0, "deg/h", "rad/s"), 4.84814e-6, kRef6);
    expect_rel(convert(1.0, "deg/s", "deg/h"), 3600.0, kExact);
    expect_rel(convert(1.0, "deg/h/sqrt(h)", "rad/s^2/sqrt(Hz)"), 8.0802e-8, kRef5);
    // VN-100 gyro: 0.0035 deg/s/sqrt(Hz) = 6.11e-5 rad/s/sqrt(Hz), ARW about 0.21 deg/sqrt(h).
    EXPECT_NEAR(convert(0.0035, "deg/s/sqrt(Hz)", "rad/s/sqrt(Hz)"), 6.11e-5, 0.005e-5);
    EXPECT_NEAR(convert(0.0035, "deg/s/sqrt(Hz)", "deg/sqrt(h)"), 0.21, 0.005);
}

TEST(Units, ReferenceSection7Acceleration) {
    expect_rel(convert(1.0, "mg", "m/s^2"), 9.80665e-3, kExact);
    expect_rel(convert(1.0, "ug", "m/s^2"), 9.80665e-6, kExact);
    expect_rel(convert(1.0, "g", "mg"), 1000.0, kExact);
    // 0.14 mg/sqrt(Hz) = 1.373e-3 m/s^2/sqrt(Hz) (4 digits in the reference).
    EXPECT_NEAR(convert(0.14, "mg/sqrt(Hz)", "m/s^2/sqrt(Hz)"), 1.373e-3, 0.0005e-3);
    // VRW: m/s^2/sqrt(Hz) = m/s/sqrt(s) = 60 m/s/sqrt(h); VN-100 accel about 0.082 m/s/sqrt(h).
    expect_rel(convert(1.0, "m/s^2/sqrt(Hz)", "m/s/sqrt(h)"), 60.0, kExact);
    EXPECT_NEAR(convert(0.14, "mg/sqrt(Hz)", "m/s/sqrt(h)"), 0.082, 0.0005);
    expect_rel(convert(1.0, "ug/sqrt(Hz)", "mg/sqrt(Hz)"), 1e-3, kExact);
    // The accel K unit stays itself.
    expect_rel(convert(5e-5, "m/s^3/sqrt(Hz)", "m/s^3/sqrt(Hz)"), 5e-5, kExact);
}

TEST(Units, MagneticAndAngle) {
    expect_rel(convert(1.0, "Gauss", "T"), 1e-4, kExact);
    expect_rel(convert(1.0, "G", "uT"), 100.0, kExact);
    expect_rel(convert(140.0, "uGauss/sqrt(Hz)", "T/sqrt(Hz)"), 1.4e-8, kExact);
    expect_rel(convert(180.0, "deg", "rad"), std::numbers::pi, kExact);
    expect_rel(convert(1.0, "rad", "deg"), 180.0 / std::numbers::pi, kExact);
    // 57.3 is not 180/pi: the difference is visible at 1e-4.
    EXPECT_GT(std::abs(convert(1.0, "rad", "deg") - 57.3), 1e-3);
}

TEST(Units, Utf8Spellings) {
    expect_rel(convert(1.0, "\xC2\xB0/\xE2\x88\x9Ah", "deg/sqrt(h)"), 1.0, kExact);
    expect_rel(convert(1.0, "\xC2\xB5g/\xE2\x88\x9AHz", "ug/sqrt(Hz)"), 1.0, kExact);
}

TEST(Units, ParsePrintAndSi) {
    const Unit u = Unit::parse("  deg/sqrt(h) ");
    EXPECT_EQ(u.text, "deg/sqrt(h)");
    EXPECT_EQ(u.si_unit().text, "rad/s/sqrt(Hz)");
    EXPECT_EQ(Unit::parse("m/s^3/sqrt(Hz)").si_unit().text, "m/s^3/sqrt(Hz)");
    EXPECT_EQ(Unit::parse("deg/h/sqrt(h)").si_unit().text, "rad/s^2/sqrt(Hz)");
    EXPECT_EQ(Unit::parse("mg").si_unit().text, "m/s^2");
    EXPECT_EQ(Unit::parse("uGauss/sqrt(Hz)").si_unit().text, "T/sqrt(Hz)");
    EXPECT_EQ(Unit::parse("deg").si_unit().text, "rad");
    EXPECT_EQ(Unit::parse("m/s/sqrt(h)").si_unit().text, "m/s^2/sqrt(Hz)");
    // Printing what was parsed round-trips.
    for (const char* s : {"rad/s/sqrt(Hz)", "m/s^3/sqrt(Hz)", "rad/s^2", "T/sqrt(Hz)", "m/s^2"}) {
        const Unit a = Unit::parse(s);
        EXPECT_EQ(Unit::parse(a.si_unit().text).dim, a.dim) << s;
    }
    const Quantity q(0.21, "deg/sqrt(h)");
    EXPECT_EQ(q.str(3), "0.21 deg/sqrt(h)");
    EXPECT_NEAR(q.to_si().value, 0.21 * 2.90888e-4, 0.21 * 2.90888e-4 * kRef6);
    EXPECT_EQ(q.to_si().unit.text, "rad/s/sqrt(Hz)");
    // Exponent forms.
    expect_rel(convert(1.0, "s^(1/2)", "sqrt(s)"), 1.0, kExact);
    expect_rel(convert(1.0, "rad*s^-1", "rad/s"), 1.0, kExact);
}

TEST(Units, IncompatibleConversionThrowsWithBothUnits) {
    try {
        (void)convert(1.0, "deg/h", "m/s^2");
        FAIL() << "no exception";
    } catch (const UnitError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("deg/h"), std::string::npos) << m;
        EXPECT_NE(m.find("m/s^2"), std::string::npos) << m;
        EXPECT_NE(m.find("angle time^-1"), std::string::npos) << m;
    }
    // rad/s and Hz differ: angle is a dimension here.
    EXPECT_THROW((void)convert(1.0, "rad/s", "Hz"), UnitError);
    EXPECT_THROW((void)convert(1.0, "mg", "mG"), UnitError);  // milli-g is not milli-Gauss
}

TEST(Units, BadStringsNameThePosition) {
    for (const char* bad : {"", "deg/", "furlong", "sqrt(h", "m/s^x", "m/s^0.3", "deg)/h"}) {
        try {
            (void)Unit::parse(bad);
            ADD_FAILURE() << "accepted \"" << bad << "\"";
        } catch (const UnitError& e) {
            EXPECT_NE(std::string(e.what()).find("bad unit"), std::string::npos) << e.what();
        }
    }
}

// Unit text for readers (issue 11: "m/s^2" and "sqrt(Hz)" on screen, \texttt{rad/s\^{}2} in
// the LaTeX export): known spellings, and every one parses back to the unit it came from.
TEST(UnitText, ScreenSpellingsAreUnicodeAndParseBackToTheSameUnit) {
    using imuwb::noise::unit_display;
    const std::pair<const char*, const char*> known[] = {
        {"rad/s/sqrt(Hz)", "rad/s/\u221aHz"},
        {"m/s^2", "m/s\u00b2"},
        {"deg/sqrt(h)", "\u00b0/\u221ah"},
        {"deg/h", "\u00b0/h"},
        {"uT", "\u00b5T"},
        {"ug/sqrt(Hz)", "\u00b5g/\u221aHz"},
        {"m/s^3/sqrt(Hz)", "m/s\u00b3/\u221aHz"},
        {"mdeg/s", "mdeg/s"},
        {"uGauss/sqrt(Hz)", "\u00b5Gauss/\u221aHz"},
        {"deg", "\u00b0"},
        {"m/s/sqrt(h)", "m/s/\u221ah"},
        {"rad/s^2", "rad/s\u00b2"},
        {"T", "T"},
        {"mg", "mg"},
        {"T*s", "T\u00b7s"}};
    for (const auto& [ascii, shown] : known) {
        EXPECT_EQ(unit_display(ascii), shown) << ascii;
        EXPECT_EQ(unit_display(shown), shown) << "idempotent: " << ascii;
        const auto a = imuwb::noise::Unit::parse(ascii);
        const auto b = imuwb::noise::Unit::parse(unit_display(ascii));
        EXPECT_EQ(a.dim, b.dim) << ascii;
        EXPECT_DOUBLE_EQ(a.scale, b.scale) << ascii;
    }
    // "m" + "°/s" (an SI prefix put before a display unit) reads as millidegrees.
    EXPECT_EQ(unit_display("m\u00b0/s"), "mdeg/s");
    EXPECT_EQ(unit_display("samples per bin"), "samples per bin") << "no unit: as it is";
}

TEST(UnitText, LatexIsMathNotTypewriterText) {
    using imuwb::noise::number_latex;
    using imuwb::noise::unit_latex;
    EXPECT_EQ(unit_latex("rad/s/sqrt(Hz)"), "$\\mathrm{rad/s/\\sqrt{Hz}}$");
    EXPECT_EQ(unit_latex("m/s^2"), "$\\mathrm{m/s^{2}}$");
    EXPECT_EQ(unit_latex("deg/sqrt(h)"), "$\\mathrm{{}^{\\circ}/\\sqrt{h}}$");
    EXPECT_EQ(unit_latex("uT"), "$\\mathrm{\\mu T}$");
    EXPECT_EQ(unit_latex("T*s"), "$\\mathrm{T\\cdot s}$");
    EXPECT_EQ(unit_latex("m/s\u00b2"), "$\\mathrm{m/s^{2}}$") << "from the screen's spelling";
    EXPECT_EQ(unit_latex("a_b"), "a\\_b") << "no unit: escaped text";
    EXPECT_EQ(number_latex(1.2e-5, 4), "$1.2\\times10^{-5}$");
    EXPECT_EQ(number_latex(0.21, 4), "$0.21$");
    EXPECT_EQ(number_latex(1e-7, 4), "$10^{-7}$");
    EXPECT_EQ(number_latex(-3.5e6, 2), "$-3.5\\times10^{6}$");
}
