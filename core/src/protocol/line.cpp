#include "imuwb/protocol/line.hpp"

#include <cstring>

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

LineCheck malformed(LineCheck c, const char* reason) noexcept {
    c.status = LineStatus::Malformed;
    c.reason = reason;
    return c;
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
    if (line.empty() || line.front() != '$') return malformed(c, "line does not start with '$'");
    if (line.size() > kMaxLineLength) return malformed(c, "line longer than 320 bytes");
    const std::size_t star = line.rfind('*');
    if (star == std::string_view::npos) return malformed(c, "no '*' before the checksum");
    c.body = line.substr(1, star - 1);
    // One pass: the printable check and the XOR (most lines carry an XOR-8 checksum).
    std::uint8_t x = 0;
    if (!printable_xor(c.body, x))
        return malformed(c, "non-printable or stray byte between '$' and '*'");
    const std::size_t comma = c.body.find(',');
    c.header = c.body.substr(0, comma);
    if (c.header.size() != 5 || c.header[0] != 'V' || c.header[1] != 'N')
        return malformed(c, "header is not 'VN' followed by a three-letter code");
    for (char ch : c.header.substr(2))
        if (ch < 'A' || ch > 'Z')
            return malformed(c, "header is not 'VN' followed by a three-letter code");
    c.code = c.header.substr(2);

    const std::string_view digits = line.substr(star + 1);
    if (digits.empty() || digits == "XX" || digits == "XXXX") {
        c.mode = ChecksumMode::None;
        c.status = LineStatus::Ok;
        return c;
    }
    if (digits.size() == 2) {
        c.mode = ChecksumMode::Xor8;
        if (!parse_hex(digits, c.expected)) return malformed(c, "checksum digits are not hex");
        c.computed = x;
    } else if (digits.size() == 4) {
        c.mode = ChecksumMode::Crc16;
        if (!parse_hex(digits, c.expected)) return malformed(c, "checksum digits are not hex");
        c.computed = crc16(c.body);
    } else {
        return malformed(c, "checksum is neither 2 nor 4 hex digits");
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
