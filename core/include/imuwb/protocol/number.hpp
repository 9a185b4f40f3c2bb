#pragma once
// Locale-independent number conversion for the VN-100 ASCII protocol.
// The device writes numbers with an explicit sign and zero padding of firmware-dependent width
// ("+100.949", "-00.000018", "+007.34"): these helpers accept a leading '+' or '-', any width,
// and never depend on the C or C++ locale. The whole text must be consumed.
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace imuwb::protocol {

enum class NumberStatus : std::uint8_t {
    Ok,
    Empty,       // no characters at all
    Syntax,      // not a number, or trailing characters
    NotFinite,   // "nan", "inf", "infinity" (any case)
    OutOfRange,  // does not fit the target type (or overflows a double)
};

const char* to_string(NumberStatus s) noexcept;

// Decimal floating point: [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits.
// Correctly rounded (same result as std::from_chars).
NumberStatus parse_double(std::string_view text, double& out) noexcept;

// Fast path for the common case, inline for the message parsers: a plain decimal
// "[+-]digits[.digits][(e|E)[+-]digits]" (at most 19 digits, mantissa <= 2^53, the power of ten
// it comes to within 1e+-22) that ends at `end` or at a ','. Returns the position of that end or
// ',' and sets `out`; returns nullptr for anything else (use parse_double on the token then). Same
// result as parse_double.
inline constexpr std::array<double, 23> kExactPow10 = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Eight ASCII digits in a little-endian word: whether they are, and their value.
inline bool eight_digits(std::uint64_t w) noexcept {
    return ((w & 0xF0F0F0F0F0F0F0F0u) | (((w + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) >> 4)) ==
           0x3333333333333333u;
}
inline std::uint32_t eight_digits_value(std::uint64_t w) noexcept {
    constexpr std::uint64_t mask = 0x000000FF000000FFu;
    constexpr std::uint64_t mul1 = 0x000F424000000064u;  // 100 + (1000000 << 32)
    constexpr std::uint64_t mul2 = 0x0000271000000001u;  // 1 + (10000 << 32)
    w -= 0x3030303030303030u;
    w = (w * 10) + (w >> 8);  // pairs
    w = (((w & mask) * mul1) + (((w >> 16) & mask) * mul2)) >> 32;
    return static_cast<std::uint32_t>(w);
}

// scan_decimal: the same number at the start of [p, end), whatever follows it: returns where it
// stopped (the caller checks what is there), or nullptr when it is not such a number.
inline const char* scan_decimal(const char* p, const char* end, double& out) noexcept {
    bool negative = false;
    if (p != end && (*p == '+' || *p == '-')) {
        negative = *p == '-';
        ++p;
    }
    // Two tight digit loops (integer part, fraction); the digit count is checked afterwards
    // (unsigned wrap-around on overlong input is harmless: the result is discarded).
    std::uint64_t mantissa = 0;
    const char* const int_begin = p;
    while (p != end && static_cast<unsigned>(*p) - static_cast<unsigned>('0') < 10)
        mantissa = mantissa * 10 + (static_cast<unsigned>(*p++) - static_cast<unsigned>('0'));
    const auto int_digits = p - int_begin;
    std::ptrdiff_t frac = 0;
    if (p != end && *p == '.') {
        const char* const frac_begin = ++p;
        // Eight digits at a time where eight are there (SWAR, as fast_float does).
        while (std::endian::native == std::endian::little && end - p >= 8) {
            std::uint64_t w;
            std::memcpy(&w, p, 8);
            if (!eight_digits(w)) break;
            mantissa = mantissa * 100000000u + eight_digits_value(w);
            p += 8;
        }
        while (p != end && static_cast<unsigned>(*p) - static_cast<unsigned>('0') < 10)
            mantissa = mantissa * 10 + (static_cast<unsigned>(*p++) - static_cast<unsigned>('0'));
        frac = p - frac_begin;
    }
    const auto digits = int_digits + frac;
    // An exponent (1.288184753e-03, as printf's %e and most loggers write).
    std::ptrdiff_t exp10 = -frac;
    if (p != end && (*p == 'e' || *p == 'E') && digits > 0) {
        ++p;
        bool exp_negative = false;
        if (p != end && (*p == '+' || *p == '-')) exp_negative = *p++ == '-';
        const char* const exp_begin = p;
        std::ptrdiff_t e = 0;
        while (p != end && static_cast<unsigned>(*p) - static_cast<unsigned>('0') < 10 &&
               p - exp_begin < 4)
            e = e * 10 + (static_cast<unsigned>(*p++) - static_cast<unsigned>('0'));
        if (p == exp_begin) return nullptr;
        exp10 += exp_negative ? -e : e;
    }
    if (digits == 0 || digits > 19) return nullptr;
    if (exp10 < -22 || exp10 > 22 || mantissa > (std::uint64_t{1} << 53)) return nullptr;
    // Clinger: the mantissa and the power of ten are exact doubles, so one multiplication or
    // division is correctly rounded.
    const double m = static_cast<double>(mantissa);
    const double v = exp10 < 0 ? m / kExactPow10[static_cast<std::size_t>(-exp10)]
                               : m * kExactPow10[static_cast<std::size_t>(exp10)];
    out = negative ? -v : v;
    return p;
}

inline const char* scan_plain_decimal(const char* p, const char* end, double& out) noexcept {
    double v = 0.0;
    const char* stop = scan_decimal(p, end, v);
    if (!stop || (stop != end && *stop != ',')) return nullptr;
    out = v;
    return stop;
}

// Unsigned integers: [+] digits in base 10, or hex digits (no "0x") in base 16.
NumberStatus parse_uint(std::string_view text, std::uint64_t& out, int base = 10) noexcept;

// Signed decimal integers: [+-] digits.
NumberStatus parse_int(std::string_view text, std::int64_t& out) noexcept;

// Uppercase hex with at least `min_digits` digits ("%0*X").
std::string format_hex(std::uint64_t value, int min_digits);

}  // namespace imuwb::protocol
