// number.hpp: locale-independent conversion of the device's number spellings.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "imuwb/protocol/number.hpp"

namespace p = imuwb::protocol;

// ---- parse_double / parse_uint ----------------------------------------------------------

TEST(ProtocolNumber, AcceptsDeviceSpellings) {
    double v = 0;
    ASSERT_EQ(p::parse_double("+100.949", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 100.949);
    ASSERT_EQ(p::parse_double("-00.000018", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, -0.000018);
    ASSERT_EQ(p::parse_double("+007.34", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 7.34);
    ASSERT_EQ(p::parse_double("1.5e3", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 1500.0);
    ASSERT_EQ(p::parse_double("-2E-2", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, -0.02);
    ASSERT_EQ(p::parse_double("42", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 42.0);
    ASSERT_EQ(p::parse_double("+.5", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 0.5);
    ASSERT_EQ(p::parse_double("-0.000", v), p::NumberStatus::Ok);
    EXPECT_TRUE(v == 0.0 && std::signbit(v));
    // More than 19 significant digits: the slow path.
    ASSERT_EQ(p::parse_double("0.12345678901234567890123", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 0.12345678901234567890123);
}

TEST(ProtocolNumber, RejectsNonNumbers) {
    double v = 7;
    EXPECT_EQ(p::parse_double("", v), p::NumberStatus::Empty);
    EXPECT_EQ(p::parse_double("nan", v), p::NumberStatus::NotFinite);
    EXPECT_EQ(p::parse_double("+NaN", v), p::NumberStatus::NotFinite);
    EXPECT_EQ(p::parse_double("-inf", v), p::NumberStatus::NotFinite);
    EXPECT_EQ(p::parse_double("Infinity", v), p::NumberStatus::NotFinite);
    EXPECT_EQ(p::parse_double("1e999", v), p::NumberStatus::OutOfRange);
    for (const char* bad :
         {"+", "-", ".", "1.2.3", "1,5", " 1", "1 ", "++1", "+-1", "0x10", "1e", "abc", "1.0*69"})
        EXPECT_EQ(p::parse_double(bad, v), p::NumberStatus::Syntax) << bad;
    EXPECT_EQ(v, 7) << "failed conversions leave the output alone";
}

// The fast path must agree bit for bit with std::from_chars (correct rounding).
TEST(ProtocolNumber, FastPathMatchesFromChars) {
    std::mt19937_64 rng(12345);
    for (int i = 0; i < 20000; ++i) {
        const int int_digits = static_cast<int>(rng() % 8);
        const int frac_digits = static_cast<int>(rng() % 18);
        std::string s;
        s.push_back(rng() % 2 ? '-' : '+');
        for (int k = 0; k < int_digits; ++k)
            s.push_back(static_cast<char>('0' + rng() % 10));
        if (int_digits == 0) s.push_back('0');
        s.push_back('.');
        for (int k = 0; k < frac_digits; ++k)
            s.push_back(static_cast<char>('0' + rng() % 10));
        if (frac_digits == 0) s.push_back('0');
        double mine = 0, ref = 0;
        ASSERT_EQ(p::parse_double(s, mine), p::NumberStatus::Ok) << s;
        const std::string unsigned_text = s.substr(1);
        std::from_chars(unsigned_text.data(), unsigned_text.data() + unsigned_text.size(), ref);
        if (s[0] == '-') ref = -ref;
        ASSERT_EQ(std::memcmp(&mine, &ref, sizeof mine), 0) << s;
    }
}

TEST(ProtocolNumber, Integers) {
    std::uint64_t u = 0;
    EXPECT_EQ(p::parse_uint("+115200", u), p::NumberStatus::Ok);
    EXPECT_EQ(u, 115200u);
    EXPECT_EQ(p::parse_uint("0C", u, 16), p::NumberStatus::Ok);
    EXPECT_EQ(u, 12u);
    EXPECT_EQ(p::parse_uint("-1", u), p::NumberStatus::Syntax);
    EXPECT_EQ(p::parse_uint("99999999999999999999", u), p::NumberStatus::OutOfRange);
    std::int64_t i = 0;
    EXPECT_EQ(p::parse_int("-42", i), p::NumberStatus::Ok);
    EXPECT_EQ(i, -42);
    EXPECT_EQ(p::parse_int("+42", i), p::NumberStatus::Ok);
    EXPECT_EQ(i, 42);
    EXPECT_EQ(p::format_hex(0x15, 2), "15");
    EXPECT_EQ(p::format_hex(0xC, 4), "000C");
    EXPECT_EQ(p::format_hex(0x12345, 2), "12345");
}

// Overlong but valid numbers leave the fast path and still convert exactly.
TEST(ProtocolNumber, OverlongDigitsUseGeneralPath) {
    double v = 0;
    ASSERT_EQ(p::parse_double("+00000000000000000000001.5", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 1.5);
    ASSERT_EQ(p::parse_double("12345678901234567890123", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 12345678901234567890123.0);
    ASSERT_EQ(p::parse_double("9007199254740993", v), p::NumberStatus::Ok);  // 2^53 + 1
    EXPECT_EQ(v, 9007199254740992.0);                                        // round to even
    double w = 0;
    const std::string s = "+1.5";
    EXPECT_EQ(p::scan_plain_decimal(s.data(), s.data() + s.size(), w), s.data() + s.size());
    EXPECT_EQ(w, 1.5);
    const std::string t = "-2.25,rest";
    EXPECT_EQ(p::scan_plain_decimal(t.data(), t.data() + t.size(), w), t.data() + 5);
    EXPECT_EQ(w, -2.25);
    const std::string e = "1e5";
    EXPECT_EQ(p::scan_plain_decimal(e.data(), e.data() + e.size(), w), e.data() + e.size());
    EXPECT_EQ(w, 1e5);
    // Beyond 1e+-22 (or an exponent of more than 4 digits, or none) the fast path declines.
    for (const std::string d : {"1e23", "1.5e-23", "1e00001", "1e", "1e+", "e5"})
        EXPECT_EQ(p::scan_plain_decimal(d.data(), d.data() + d.size(), w), nullptr) << d;
    ASSERT_EQ(p::parse_double("1.5e-23", v), p::NumberStatus::Ok);
    EXPECT_EQ(v, 1.5e-23);
}

// Exponent spellings (printf's %e, loggers' 1.2E+03): the fast path or the general one, the
// result is std::from_chars' to the bit, for random digits and exponents on both sides of the
// fast path's 1e+-22 limit, and for printf's own output of random values of every magnitude.
TEST(ProtocolNumber, ExponentsMatchFromChars) {
    std::mt19937_64 rng(777);
    auto check = [](const std::string& s) {
        double mine = 0, ref = 0;
        ASSERT_EQ(p::parse_double(s, mine), p::NumberStatus::Ok) << s;
        const bool neg = s[0] == '-';
        const std::string u = s.substr(s[0] == '-' || s[0] == '+' ? 1 : 0);
        const auto r = std::from_chars(u.data(), u.data() + u.size(), ref);
        ASSERT_EQ(r.ptr, u.data() + u.size()) << s;
        if (neg) ref = -ref;
        ASSERT_EQ(std::memcmp(&mine, &ref, sizeof mine), 0) << s;
    };
    int fast = 0;
    for (int i = 0; i < 20000; ++i) {
        std::string s;
        if (rng() % 2) s.push_back('-');
        const int int_digits = 1 + static_cast<int>(rng() % 6);
        const int frac_digits = static_cast<int>(rng() % 14);
        for (int k = 0; k < int_digits; ++k)
            s.push_back(static_cast<char>('0' + rng() % 10));
        if (frac_digits > 0) s.push_back('.');
        for (int k = 0; k < frac_digits; ++k)
            s.push_back(static_cast<char>('0' + rng() % 10));
        s.push_back(rng() % 2 ? 'e' : 'E');
        const int e = static_cast<int>(rng() % 61) - 30;
        if (e >= 0 && rng() % 2) s.push_back('+');
        if (e < 0) s.push_back('-');
        if (rng() % 2 && std::abs(e) < 10) s.push_back('0');
        s += std::to_string(std::abs(e));
        check(s);
        double w = 0;
        if (p::scan_plain_decimal(s.data(), s.data() + s.size(), w)) ++fast;
    }
    EXPECT_GT(fast, 5000) << "the fast path took too few exponent spellings to be tested";
    std::uniform_real_distribution<double> mant(-10.0, 10.0);
    for (int i = 0; i < 20000; ++i) {
        const double x = mant(rng) * std::pow(10.0, static_cast<int>(rng() % 41) - 20);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*e", static_cast<int>(rng() % 17), x);
        check(buf);
    }
}
