#include "imuwb/protocol/line.hpp"

#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace imuwb::protocol {
namespace {

int hex_value(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

bool parse_hex(std::string_view digits, std::uint16_t& out) noexcept {
    unsigned v = 0;
    for (char c : digits) {
        const int h = hex_value(c);
        if (h < 0) return false;
        v = (v << 4) | static_cast<unsigned>(h);
    }
    out = static_cast<std::uint16_t>(v);
    return true;
}

// Marks `c` Malformed; check_line then returns `c` itself (one named result: no copies of it).
void malformed(LineCheck& c, const char* reason) noexcept {
    c.status = LineStatus::Malformed;
    c.reason = reason;
}

}  // namespace

const char* to_string(LineStatus s) noexcept {
    switch (s) {
        case LineStatus::Ok:
            return "ok";
        case LineStatus::BadChecksum:
            return "bad checksum";
        case LineStatus::Malformed:
            return "malformed";
    }
    return "?";
}

namespace {

// Eight bytes at a time (SWAR): whether every byte is printable ASCII other than '$' and '*',
// and the XOR of all bytes. The per-word tests are exact for "some byte matches" (Bit Twiddling
// Hacks: haszero / hasless / hasmore), which is all that is needed here.
bool printable_xor(std::string_view body, std::uint8_t& xor_out) noexcept {
    constexpr std::uint64_t kOnes = ~std::uint64_t{0} / 255;  // 0x0101...
    constexpr std::uint64_t kHigh = kOnes * 0x80;
    const auto has_zero = [](std::uint64_t v) { return (v - kOnes) & ~v & kHigh; };
    std::uint64_t acc = 0, bad = 0;
    std::size_t i = 0;
#if defined(__SSE2__)
    // Sixteen bytes at a time first (signed bytes: 0x20..0x7E is > 0x1F and < 0x7F; bytes of
    // 0x80 and up are negative and fail the first test).
    {
        __m128i vacc = _mm_setzero_si128(), vbad = _mm_setzero_si128();
        const __m128i lo = _mm_set1_epi8(0x1F), hi = _mm_set1_epi8(0x7F);
        const __m128i dollar = _mm_set1_epi8('$'), star = _mm_set1_epi8('*');
        for (; i + 16 <= body.size(); i += 16) {
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(body.data() + i));
            vacc = _mm_xor_si128(vacc, v);
            const __m128i printable = _mm_and_si128(_mm_cmpgt_epi8(v, lo), _mm_cmplt_epi8(v, hi));
            const __m128i stray = _mm_or_si128(_mm_cmpeq_epi8(v, dollar), _mm_cmpeq_epi8(v, star));
            vbad = _mm_or_si128(vbad, _mm_andnot_si128(printable, _mm_set1_epi8(-1)));
            vbad = _mm_or_si128(vbad, stray);
        }
        std::uint64_t halves[2];
        _mm_storeu_si128(reinterpret_cast<__m128i*>(halves), vacc);
        acc = halves[0] ^ halves[1];
        bad = static_cast<std::uint64_t>(_mm_movemask_epi8(vbad));
    }
#endif
    for (; i + 8 <= body.size(); i += 8) {
        std::uint64_t w;
        std::memcpy(&w, body.data() + i, 8);
        acc ^= w;
        bad |= (w - kOnes * 0x20) & ~w & kHigh;           // some byte < 0x20
        bad |= ((w + kOnes * (127 - 0x7E)) | w) & kHigh;  // some byte > 0x7E
        bad |= has_zero(w ^ (kOnes * '$')) | has_zero(w ^ (kOnes * '*'));
    }
    std::uint8_t x = 0;
    for (int shift = 0; shift < 64; shift += 8)
        x ^= static_cast<std::uint8_t>(acc >> shift);
    for (; i < body.size(); ++i) {
        const char ch = body[i];
        if (ch < 0x20 || ch > 0x7E || ch == '$' || ch == '*') return false;
        x ^= static_cast<std::uint8_t>(ch);
    }
    xor_out = x;
    return bad == 0;
}

}  // namespace

LineCheck check_line(std::string_view line) noexcept {
    LineCheck c;
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n'))
        line.remove_suffix(1);
    if (line.empty() || line.front() != '$') {
        malformed(c, "line does not start with '$'");
        return c;
    }
    if (line.size() > kMaxLineLength) {
        malformed(c, "line longer than 320 bytes");
        return c;
    }
    const std::size_t star = line.rfind('*');
    if (star == std::string_view::npos) {
        malformed(c, "no '*' before the checksum");
        return c;
    }
    c.body = line.substr(1, star - 1);
    // One pass: the printable check and the XOR (most lines carry an XOR-8 checksum).
    std::uint8_t x = 0;
    if (!printable_xor(c.body, x)) {
        malformed(c, "non-printable or stray byte between '$' and '*'");
        return c;
    }
    const std::size_t comma = c.body.find(',');
    c.header = c.body.substr(0, comma);
    if (c.header.size() != 5 || c.header[0] != 'V' || c.header[1] != 'N') {
        malformed(c, "header is not 'VN' followed by a three-letter code");
        return c;
    }
    for (char ch : c.header.substr(2))
        if (ch < 'A' || ch > 'Z') {
            malformed(c, "header is not 'VN' followed by a three-letter code");
            return c;
        }
    c.code = c.header.substr(2);

    const std::string_view digits = line.substr(star + 1);
    if (digits.empty() || digits == "XX" || digits == "XXXX") {
        c.mode = ChecksumMode::None;
        c.status = LineStatus::Ok;
        return c;
    }
    if (digits.size() == 2) {
        c.mode = ChecksumMode::Xor8;
        if (!parse_hex(digits, c.expected)) {
            malformed(c, "checksum digits are not hex");
            return c;
        }
        c.computed = x;
    } else if (digits.size() == 4) {
        c.mode = ChecksumMode::Crc16;
        if (!parse_hex(digits, c.expected)) {
            malformed(c, "checksum digits are not hex");
            return c;
        }
        c.computed = crc16(c.body);
    } else {
        malformed(c, "checksum is neither 2 nor 4 hex digits");
        return c;
    }
    if (c.expected != c.computed) {
        c.status = LineStatus::BadChecksum;
        c.reason = "checksum does not match the line";
        return c;
    }
    c.status = LineStatus::Ok;
    return c;
}

}  // namespace imuwb::protocol
