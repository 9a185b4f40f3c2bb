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

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

namespace detail {

inline constexpr std::array<std::uint64_t, 9> kPow10u64 = {
    1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u};

// The bytes of `w` that are not ASCII digits: the high bit of each such byte, exactly (no carry
// crosses a byte: (x & 0x7F) + 0x76 <= 0xF5).
inline std::uint64_t non_digit_bytes(std::uint64_t w) noexcept {
    const std::uint64_t x = w ^ 0x3030303030303030u;  // a digit byte becomes 0..9
    return (((x & 0x7F7F7F7F7F7F7F7Fu) + 0x7676767676767676u) | x) & 0x8080808080808080u;
}

// The value of eight digit values 0..9 (one per byte, the first in the lowest byte).
inline std::uint32_t eight_digit_values(std::uint64_t v) noexcept {
    constexpr std::uint64_t mask = 0x000000FF000000FFu;
    constexpr std::uint64_t mul1 = 0x000F424000000064u;  // 100 + (1000000 << 32)
    constexpr std::uint64_t mul2 = 0x0000271000000001u;  // 1 + (10000 << 32)
    v = (v * 10) + (v >> 8);                             // pairs
    v = (((v & mask) * mul1) + (((v >> 16) & mask) * mul2)) >> 32;
    return static_cast<std::uint32_t>(v);
}

// The run of ASCII digits at p: appended to `mantissa` (mantissa * 10^n + value, wrapping on
// overlong input, which the caller rejects by the digit count); returns where the run ends.
// Up to eight digits at a time (SWAR) while eight bytes are there, then one at a time.
inline const char* digit_run(const char* p, const char* end, std::uint64_t& mantissa) noexcept {
    if constexpr (std::endian::native == std::endian::little) {
        while (end - p >= 8) {
            std::uint64_t w;
            std::memcpy(&w, p, 8);
            const std::uint64_t stop = non_digit_bytes(w);
            const std::uint64_t x = w ^ 0x3030303030303030u;
            if (stop == 0) {
                mantissa = mantissa * 100000000u + eight_digit_values(x);
                p += 8;
                continue;
            }
            const int n = std::countr_zero(stop) >> 3;  // digits before the first non-digit
            if (n > 0) {
                // The n digits moved to the top bytes; the bytes below them read as zeros.
                const auto shift = static_cast<unsigned>(64 - 8 * n);
                mantissa = mantissa * kPow10u64[static_cast<std::size_t>(n)] +
                           eight_digit_values(x << shift);
                p += n;
            }
            return p;
        }
    }
    while (p != end && static_cast<unsigned>(*p) - static_cast<unsigned>('0') < 10)
        mantissa = mantissa * 10 + (static_cast<unsigned>(*p++) - static_cast<unsigned>('0'));
    return p;
}

}  // namespace detail

// The shape of a number at p read from one 16-byte window: [sign] int digits [. frac digits],
// then a byte that is neither a digit nor (after the point) another point. `ok` is false when
// the window cannot decide it alone (the run goes on past the window, more than eight digits on
// a side, an exponent follows, or fewer than 16 + 9 bytes are readable): then the caller takes
// the general path, which gives the same answer for everything this one decides.
struct DecimalShape {
    bool ok = false;
    bool negative = false;
    unsigned sign = 0;      // 0 or 1: where the integer digits begin
    unsigned int_end = 0;   // offset of the first byte after the integer digits
    unsigned frac_len = 0;  // digits after the point
    unsigned stop = 0;      // offset of the first byte after the number
};

#if defined(__SSE2__)
inline DecimalShape decimal_shape(const char* p, const char* end) noexcept {
    DecimalShape d;
    if (end - p < 16 + 9) return d;
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i t = _mm_sub_epi8(v, _mm_set1_epi8('0'));
    const __m128i digit = _mm_cmpeq_epi8(_mm_min_epu8(t, _mm_set1_epi8(9)), t);  // t <= 9
    // Bit i set: byte i is not a digit (bits 16 and up: beyond the window, "not a digit").
    const unsigned other = ~static_cast<unsigned>(_mm_movemask_epi8(digit));
    d.negative = p[0] == '-';
    d.sign = (d.negative || p[0] == '+') ? 1u : 0u;
    d.int_end = static_cast<unsigned>(std::countr_zero(other >> d.sign)) + d.sign;
    d.stop = d.int_end;
    if (d.int_end < 16 && p[d.int_end] == '.')
        d.stop = static_cast<unsigned>(std::countr_zero(other >> (d.int_end + 1))) + d.int_end + 1;
    d.frac_len = d.stop > d.int_end ? d.stop - d.int_end - 1 : 0;
    d.ok = d.stop < 16 && d.int_end - d.sign <= 8 && d.frac_len <= 8 && p[d.stop] != 'e' &&
           p[d.stop] != 'E';
    return d;
}
#else
inline DecimalShape decimal_shape(const char*, const char*) noexcept {
    return {};
}
#endif

inline const char* scan_decimal_general(const char* p, const char* end, double& out) noexcept;

// scan_decimal: the same number at the start of [p, end), whatever follows it: returns where it
// stopped (the caller checks what is there), or nullptr when it is not such a number.
inline const char* scan_decimal(const char* p, const char* end, double& out) noexcept {
    const DecimalShape d = decimal_shape(p, end);
    if (!d.ok) return scan_decimal_general(p, end, out);
    // At most eight digits on each side: each side one word, its digits moved to the top bytes.
    const unsigned int_len = d.int_end - d.sign;
    if (int_len + d.frac_len == 0) return nullptr;
    std::uint64_t a, b;
    std::memcpy(&a, p + d.sign, 8);
    std::memcpy(&b, p + d.int_end + 1, 8);  // readable: int_end < 16, 16 + 9 bytes checked
    a ^= 0x3030303030303030u;
    b ^= 0x3030303030303030u;
    const std::uint64_t int_value =
        int_len ? detail::eight_digit_values(a << (64 - 8 * int_len)) : 0;
    const std::uint64_t frac_value =
        d.frac_len ? detail::eight_digit_values(b << (64 - 8 * d.frac_len)) : 0;
    const std::uint64_t mantissa = int_value * detail::kPow10u64[d.frac_len] + frac_value;
    if (mantissa > (std::uint64_t{1} << 53)) return nullptr;
    // Clinger, as below: exact mantissa, exact power of ten, one correctly rounded division.
    const double v = static_cast<double>(mantissa) / kExactPow10[d.frac_len];
    out = d.negative ? -v : v;
    return p + d.stop;
}

// The general form of scan_decimal (any digit count, exponents, short buffers).
inline const char* scan_decimal_general(const char* p, const char* end, double& out) noexcept {
    bool negative = false;
    if (p != end && (*p == '+' || *p == '-')) {
        negative = *p == '-';
        ++p;
    }
    // Two digit runs (integer part, fraction); the digit count is checked afterwards
    // (unsigned wrap-around on overlong input is harmless: the result is discarded).
    std::uint64_t mantissa = 0;
    const char* const int_begin = p;
    p = detail::digit_run(p, end, mantissa);
    const auto int_digits = p - int_begin;
    std::ptrdiff_t frac = 0;
    if (p != end && *p == '.') {
        const char* const frac_begin = ++p;
        p = detail::digit_run(p, end, mantissa);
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

// Where scan_decimal(p, end, ...) stops (or nullptr), without converting the number when its
// shape alone says so: at most 15 digits and no exponent (the mantissa is then below
// 10^15 < 2^53, so it always converts).
inline const char* check_decimal(const char* p, const char* end) noexcept {
    const DecimalShape d = decimal_shape(p, end);
    const unsigned digits = d.int_end - d.sign + d.frac_len;
    if (d.ok && digits != 0 && digits <= 15) return p + d.stop;
    double v = 0.0;
    return scan_decimal(p, end, v);
}

// Unsigned integers: [+] digits in base 10, or hex digits (no "0x") in base 16.
NumberStatus parse_uint(std::string_view text, std::uint64_t& out, int base = 10) noexcept;

// Signed decimal integers: [+-] digits.
NumberStatus parse_int(std::string_view text, std::int64_t& out) noexcept;

// Uppercase hex with at least `min_digits` digits ("%0*X").
std::string format_hex(std::uint64_t value, int min_digits);

}  // namespace imuwb::protocol
