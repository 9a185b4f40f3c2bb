// number.hpp: locale-independent conversion of the device's number spellings.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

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

// ---- scan_decimal's digit runs (eight digits at a time) against one digit at a time -------

namespace {

// scan_decimal as it was written before the digit runs took eight bytes at a time: one digit
// per step everywhere (the reference the word-at-a-time runs must agree with, pointer and bits).
const char* reference_scan_decimal(const char* p, const char* end, double& out) {
    bool negative = false;
    if (p != end && (*p == '+' || *p == '-')) {
        negative = *p == '-';
        ++p;
    }
    auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
    std::uint64_t mantissa = 0;
    const char* const int_begin = p;
    while (p != end && is_digit(*p))
        mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p++ - '0');
    const auto int_digits = p - int_begin;
    std::ptrdiff_t frac = 0;
    if (p != end && *p == '.') {
        const char* const frac_begin = ++p;
        while (p != end && is_digit(*p))
            mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p++ - '0');
        frac = p - frac_begin;
    }
    const auto digits = int_digits + frac;
    std::ptrdiff_t exp10 = -frac;
    if (p != end && (*p == 'e' || *p == 'E') && digits > 0) {
        ++p;
        bool exp_negative = false;
        if (p != end && (*p == '+' || *p == '-')) exp_negative = *p++ == '-';
        const char* const exp_begin = p;
        std::ptrdiff_t e = 0;
        while (p != end && is_digit(*p) && p - exp_begin < 4)
            e = e * 10 + (*p++ - '0');
        if (p == exp_begin) return nullptr;
        exp10 += exp_negative ? -e : e;
    }
    if (digits == 0 || digits > 19) return nullptr;
    if (exp10 < -22 || exp10 > 22 || mantissa > (std::uint64_t{1} << 53)) return nullptr;
    const double m = static_cast<double>(mantissa);
    const double v = exp10 < 0 ? m / p::kExactPow10[static_cast<std::size_t>(-exp10)]
                               : m * p::kExactPow10[static_cast<std::size_t>(exp10)];
    out = negative ? -v : v;
    return p;
}

// The text at every end position (so that the eight-byte runs meet the end at every offset):
// scan_decimal and the reference stop at the same place with the same bits, and where it takes
// the whole text, std::from_chars agrees.
// Also check_decimal, scan_plain_decimal, and the text padded with NULs. (The 16-byte window path
// needs 25 readable bytes: the callers pass texts with a long tail, so both paths are taken.)
void expect_same_scan(const std::string& s) {
    for (std::size_t len = 0; len <= s.size(); ++len) {
        const char* b = s.data();
        const char* e = b + len;
        double mine = 12345.0, ref = 12345.0, plain = 12345.0;
        const char* pm = p::scan_decimal(b, e, mine);
        const char* pr = reference_scan_decimal(b, e, ref);
        ASSERT_EQ(pm, pr) << "'" << s.substr(0, len) << "'";
        const char* pp = p::scan_plain_decimal(b, e, plain);
        ASSERT_EQ(p::check_decimal(b, e), pm) << "'" << s.substr(0, len) << "'";
        ASSERT_EQ(pp != nullptr, pm != nullptr && (pm == e || *pm == ','));
        // The text cut at len and padded with NULs (as the message parsers pad their fields):
        // the same stop and value when reading past the cut.
        std::string padded = s.substr(0, len) + std::string(32, '\0');
        double pv = 12345.0;
        const char* ps = p::scan_decimal(padded.data(), padded.data() + padded.size(), pv);
        ASSERT_EQ(ps ? ps - padded.data() : -1, pm ? pm - b : -1) << "'" << s.substr(0, len) << "'";
        if (pm) {
            ASSERT_EQ(std::memcmp(&pv, &mine, sizeof pv), 0);
        }
        if (!pm) continue;
        ASSERT_EQ(std::memcmp(&mine, &ref, sizeof mine), 0) << "'" << s.substr(0, len) << "'";
        // The correctly rounded double of the text it took.
        std::string u(b, pm);
        const bool neg = !u.empty() && u[0] == '-';
        if (!u.empty() && (u[0] == '-' || u[0] == '+')) u.erase(0, 1);
        double fc = 0;
        const auto r = std::from_chars(u.data(), u.data() + u.size(), fc);
        ASSERT_EQ(r.ptr, u.data() + u.size()) << u;
        if (neg) fc = -fc;
        ASSERT_EQ(std::memcmp(&mine, &fc, sizeof mine), 0) << "'" << s.substr(0, len) << "'";
    }
}

}  // namespace

TEST(ProtocolNumber, NonDigitBytesIsExactForEveryByteAtEveryPosition) {
    for (int b = 0; b < 256; ++b) {
        for (int at = 0; at < 8; ++at) {
            char buf[8];
            std::memset(buf, '7', sizeof buf);
            buf[at] = static_cast<char>(b);
            std::uint64_t w;
            std::memcpy(&w, buf, 8);
            const std::uint64_t m = p::detail::non_digit_bytes(w);
            for (int k = 0; k < 8; ++k) {
                const auto c = static_cast<unsigned char>(buf[k]);
                const bool digit = c >= '0' && c <= '9';
                const bool flagged = ((m >> (8 * k + 7)) & 1) != 0;
                ASSERT_EQ(flagged, !digit) << "byte " << b << " at " << at << ", lane " << k;
                ASSERT_EQ((m >> (8 * k)) & 0x7F, 0u);
            }
        }
    }
}

TEST(ProtocolNumber, DigitRunsMatchOneDigitAtATime) {
    // Signs, leading zeros, runs of 0..20 digits on each side of the point (through the eight-
    // byte boundaries), what may follow a number, exponents, and malformed spellings.
    const std::vector<std::string> cases = {
        "+041.995,-001.195",
        "-00.000388*64",
        "+00.1648,",
        "0",
        "-0",
        "+0.0",
        "00000000",
        "000000000",
        "0000000000000000000000001",
        "12345678",
        "123456789",
        "1234567812345678",
        "12345678901234567890",
        "1234567890123456789",
        "9007199254740992",
        "9007199254740993",
        "18446744073709551615",
        "18446744073709551616",
        "99999999999999999999999",
        ".5",
        "+.5",
        "-.",
        ".",
        "+",
        "-",
        "",
        "5.",
        "1.e5",
        "12345678.12345678",
        "0.1234567890123456789",
        "0.12345678901234567890",
        "00000000.00000001",
        "1e22",
        "1e23",
        "1e-22",
        "1.5e-23",
        "1E+0022",
        "1e00001",
        "1e",
        "1e+",
        "e5",
        "+-1",
        "--1",
        "1..2",
        "1.2.3",
        "12a45678",
        "1234567/",
        "1234567:",
        "12 345",
        "1,2",
        "123\x80"
        "5678",
        "123\xB0"
        "5678",
        "123\xF9"
        "5678",
        std::string("1234\0"
                    "5678",
                    9),
        "nan",
        "inf",
        "0x10",
        "+00.000000000000000001",
        "-99999999.9999999999",
        "4503599627370496.5",
    };
    const std::string after = ",-1.0,+22.125,+041.995,-001.195,+000.797";
    for (const auto& c : cases) {
        expect_same_scan(std::string(c) + after);
        expect_same_scan(std::string(c) + "*64" + after);
        expect_same_scan(std::string(c));
    }
    std::mt19937_64 rng(4242);
    const std::string alphabet = "0123456789.+-eE,*/:\x7F ";
    for (int i = 0; i < 30000; ++i) {
        std::string s;
        if (rng() % 3 == 0) s.push_back(rng() % 2 ? '-' : '+');
        const int int_digits = static_cast<int>(rng() % 21);
        for (int k = 0; k < int_digits; ++k)
            s.push_back(static_cast<char>('0' + (rng() % 3 == 0 ? 0 : rng() % 10)));
        if (rng() % 4) {
            s.push_back('.');
            const int frac_digits = static_cast<int>(rng() % 21);
            for (int k = 0; k < frac_digits; ++k)
                s.push_back(static_cast<char>('0' + rng() % 10));
        }
        if (rng() % 5 == 0) {
            s.push_back(rng() % 2 ? 'e' : 'E');
            if (rng() % 2) s.push_back(rng() % 2 ? '-' : '+');
            const int ed = static_cast<int>(rng() % 6);
            for (int k = 0; k < ed; ++k)
                s.push_back(static_cast<char>('0' + rng() % 10));
        }
        // Random trailing bytes, or a random byte replaced anywhere (malformed numbers).
        const int tail = static_cast<int>(rng() % 10);
        for (int k = 0; k < tail; ++k)
            s.push_back(alphabet[rng() % alphabet.size()]);
        if (!s.empty() && rng() % 6 == 0) s[rng() % s.size()] = static_cast<char>(rng() % 256);
        expect_same_scan(s + after);
    }
}
