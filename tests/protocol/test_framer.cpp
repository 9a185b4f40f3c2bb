// Binary packet layout and the stream framer on hand-made streams.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/protocol/binary_layout.hpp"
#include "imuwb/protocol/framer.hpp"

namespace imuwb::protocol {
namespace {

// Bitwise CRC-16 XMODEM as spelled out in vectornav-protocol.md section 2.2 (independent of the
// table-driven implementation under test).
std::uint16_t ref_crc(const std::string& bytes) {
    std::uint16_t crc = 0;
    for (unsigned char b : bytes) {
        crc = static_cast<std::uint16_t>(crc ^ (b << 8));
        for (int i = 0; i < 8; ++i)
            crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                                 : static_cast<std::uint16_t>(crc << 1);
    }
    return crc;
}

std::string ref_xor_line(const std::string& body) {
    unsigned x = 0;
    for (unsigned char c : body)
        x ^= c;
    char buf[4];
    std::snprintf(buf, sizeof buf, "%02X", x);
    return "$" + body + "*" + buf;
}

// 0xFA + groups + masks + payload + big-endian CRC over everything after 0xFA.
std::string make_packet(std::uint8_t groups, const std::vector<std::uint16_t>& masks,
                        const std::string& payload) {
    std::string p;
    p.push_back(static_cast<char>(groups));
    for (auto m : masks) {
        p.push_back(static_cast<char>(m & 0xFF));
        p.push_back(static_cast<char>(m >> 8));
    }
    p += payload;
    const std::uint16_t crc = ref_crc(p);
    p.push_back(static_cast<char>(crc >> 8));
    p.push_back(static_cast<char>(crc & 0xFF));
    return std::string(1, '\xFA') + p;
}

std::vector<std::uint8_t> hex_bytes(const std::string& hex) {
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i + 1 < hex.size();) {
        if (hex[i] == ' ') {
            ++i;
            continue;
        }
        out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
        i += 2;
    }
    return out;
}

struct Rec {
    FrameKind kind;
    FrameStatus status;
    std::uint64_t offset, size;
    std::string text;
    bool first, last;
};

struct Framed {
    std::vector<Rec> frames;
    FramerCounters counters;
};

// Fed in pieces of the given sizes (the rest at once after them).
Framed frame_split(const std::string& s, const std::vector<std::size_t>& pieces) {
    Framed r;
    StreamFramer f([&](const Frame& fr) {
        r.frames.push_back(
            {fr.kind, fr.status, fr.offset, fr.size, std::string(fr.text()), fr.first, fr.last});
    });
    std::size_t at = 0;
    for (std::size_t n : pieces) {
        n = std::min(n, s.size() - at);
        f.feed(std::string_view(s).substr(at, n));
        at += n;
    }
    f.feed(std::string_view(s).substr(at));
    f.finish();
    r.counters = f.counters();
    return r;
}

void expect_same(const Framed& a, const Framed& b, const std::string& what) {
    ASSERT_EQ(a.frames.size(), b.frames.size()) << what;
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
        const Rec &x = a.frames[i], &y = b.frames[i];
        ASSERT_TRUE(x.kind == y.kind && x.status == y.status && x.offset == y.offset &&
                    x.size == y.size && x.text == y.text && x.first == y.first && x.last == y.last)
            << what << ", frame " << i;
    }
    ASSERT_TRUE(a.counters == b.counters) << what;
}

Framed frame_all(const std::string& s) {
    Framed r;
    StreamFramer f([&](const Frame& fr) {
        r.frames.push_back(
            {fr.kind, fr.status, fr.offset, fr.size, std::string(fr.text()), fr.first, fr.last});
    });
    f.feed(s);
    f.finish();
    r.counters = f.counters();
    return r;
}

// The reference's good YMR line (vectornav-protocol.md 1.2, checksum 0x69 verified there).
const std::string kYmr =
    "$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,-09.701,"
    "-00.000018,+00.001122,-00.000551*69";

// ---- binary layout --------------------------------------------------------------------------

TEST(BinaryLayout, ReferenceExamplePacketParsesAndVerifies) {
    // vectornav-protocol.md section 5: YPR + AngularRate + Accel in Common, 42 bytes, CRC 0x61C3.
    const auto pkt = hex_bytes(
        "fa 01 28 01 00 00 20 41 00 00 20 c0 00 00 a0 3f 6f 12 83 3a 6f 12 03 bb a6 9b 44 3b cd "
        "cc cc 3d cd cc 4c be c3 f5 1c c1 61 c3");
    ASSERT_EQ(pkt.size(), 42u);
    BinaryHeader h;
    ASSERT_EQ(parse_binary_header(pkt, h), HeaderParse::Ok);
    EXPECT_EQ(h.groups, group::Common);
    EXPECT_EQ(h.masks[kGroupCommon], 0x0128);
    EXPECT_EQ(h.header_size, 4u);
    EXPECT_EQ(h.payload_size, 36u);
    EXPECT_EQ(h.packet_size(), 42u);
    EXPECT_TRUE(binary_crc_ok(pkt));
    std::array<std::uint8_t, 42> bad{};
    std::copy(pkt.begin(), pkt.end(), bad.begin());
    bad[10] ^= 0x01;
    EXPECT_FALSE(binary_crc_ok(bad));
    EXPECT_EQ(binary_field_offset(h.groups, h.masks, kGroupCommon, 3), 0);   // YPR
    EXPECT_EQ(binary_field_offset(h.groups, h.masks, kGroupCommon, 5), 12);  // AngularRate
    EXPECT_EQ(binary_field_offset(h.groups, h.masks, kGroupCommon, 8), 24);  // Accel
    EXPECT_EQ(binary_field_offset(h.groups, h.masks, kGroupCommon, 0), -1);  // absent
}

TEST(BinaryLayout, FieldSizesMatchTheReferenceTable) {
    // vectornav-protocol.md section 5, Common group in bit order.
    const int common[] = {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8};
    for (int b = 0; b < 15; ++b)
        EXPECT_EQ(binary_field_size(kGroupCommon, b), common[b]) << b;
    const int imu[] = {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 40};
    for (int b = 0; b < 13; ++b)
        EXPECT_EQ(binary_field_size(kGroupImu, b), imu[b]) << b;
    const int att[] = {2, 12, 16, 36, 12, 12, 12, 12, 12};  // VpeStatus .. YprU
    for (int b = 0; b < 9; ++b)
        EXPECT_EQ(binary_field_size(kGroupAttitude, b), att[b]) << b;
    EXPECT_EQ(binary_field_size(kGroupAttitude, 12), 12u);  // Heave
    EXPECT_EQ(binary_field_size(kGroupTime, 0), 8u);        // TimeStartup
    for (int g = 0; g < 8; ++g)
        EXPECT_EQ(binary_field_size(g, 15), 0u);  // extension bit
    EXPECT_EQ(binary_field_size(7, 0), 0u);
    EXPECT_EQ(binary_field_size(-1, 0), 0u);
    EXPECT_EQ(binary_field_size(0, 16), 0u);
}

TEST(BinaryLayout, RejectsExtensionAndUnknownBits) {
    BinaryHeader h;
    const char* why = nullptr;
    const std::vector<std::uint8_t> group_ext = {0xFA, 0x81, 0x01, 0x00};
    EXPECT_EQ(parse_binary_header(group_ext, h, &why), HeaderParse::Invalid);
    EXPECT_NE(std::string(why).find("extension"), std::string::npos);
    const std::vector<std::uint8_t> field_ext = {0xFA, 0x01, 0x01, 0x80};
    EXPECT_EQ(parse_binary_header(field_ext, h, &why), HeaderParse::Invalid);
    const std::vector<std::uint8_t> unknown = {0xFA, 0x02, 0x00, 0x04};  // Time bit 10
    EXPECT_EQ(parse_binary_header(unknown, h, &why), HeaderParse::Invalid);
    const std::vector<std::uint8_t> no_group = {0xFA, 0x00};
    EXPECT_EQ(parse_binary_header(no_group, h, &why), HeaderParse::Invalid);
    const std::vector<std::uint8_t> empty_mask = {0xFA, 0x01, 0x00, 0x00};
    EXPECT_EQ(parse_binary_header(empty_mask, h, &why), HeaderParse::Invalid);
    const std::vector<std::uint8_t> not_sync = {0x24, 0x01};
    EXPECT_EQ(parse_binary_header(not_sync, h, &why), HeaderParse::Invalid);
}

TEST(BinaryLayout, NeedsMoreBytesInsideTheHeader) {
    BinaryHeader h;
    const std::vector<std::uint8_t> two_groups = {0xFA, 0x05, 0x01, 0x00, 0x04};
    for (std::size_t n = 0; n < two_groups.size(); ++n)
        EXPECT_EQ(parse_binary_header(std::span(two_groups).first(n), h), HeaderParse::NeedMore)
            << n;
    const std::vector<std::uint8_t> full = {0xFA, 0x05, 0x01, 0x00, 0x04, 0x00};
    ASSERT_EQ(parse_binary_header(full, h), HeaderParse::Ok);
    EXPECT_EQ(h.header_size, 6u);
    EXPECT_EQ(h.payload_size, 8u + 12u);  // TimeStartup + UncompAccel
    EXPECT_EQ(h.masks[kGroupImu], 0x0004);
}

TEST(BinaryLayout, MaxPacketIsTheSumOfTheTable) {
    std::size_t sum = 4;  // 0xFA, groups, CRC
    for (int g = 0; g < kBinaryGroupCount; ++g) {
        sum += 2;
        for (int b = 0; b < 16; ++b)
            sum += binary_field_size(g, b);
    }
    EXPECT_EQ(max_binary_packet_size(), sum);
}

// ---- framer: lines ----------------------------------------------------------------------------

TEST(Framer, LineEndingsCrLfLfCr) {
    const std::string s = kYmr + "\r\n" + kYmr + "\n" + kYmr + "\r" + kYmr + "\r\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 4u);
    const std::uint64_t n = kYmr.size();
    const std::uint64_t sizes[] = {n + 2, n + 1, n + 1, n + 2};
    std::uint64_t off = 0;
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(r.frames[i].status, FrameStatus::Ok);
        EXPECT_EQ(r.frames[i].text, kYmr);
        EXPECT_EQ(r.frames[i].offset, off);
        EXPECT_EQ(r.frames[i].size, sizes[i]);
        off += sizes[i];
    }
    EXPECT_TRUE(r.frames[0].first);
    EXPECT_FALSE(r.frames[1].first);
    EXPECT_EQ(r.counters.good_lines, 4u);
    EXPECT_EQ(r.counters.good_line_bytes, s.size());
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, ChecksumFailureAndPerCodeCounts) {
    // Bad-path vectors of vectornav-protocol.md 2.5 and good manual examples.
    const std::string s = "$VNRRG,07,40*4C\r\n$VNRRG,5,9600*65\r\n$VNERR,03*72\r\n" + kYmr +
                          "\r\n$VNWRG,07,100*2B\r\n$VNRRG,06,1,1*0865\r\n";
    StreamFramer f;
    f.feed(s);
    f.finish();
    const auto& c = f.counters();
    EXPECT_EQ(c.good_lines, 4u);
    EXPECT_EQ(c.checksum_failures, 2u);
    EXPECT_EQ(f.good_lines_of("RRG"), 2u);
    EXPECT_EQ(f.good_lines_of("ERR"), 1u);
    EXPECT_EQ(f.good_lines_of("YMR"), 1u);
    EXPECT_EQ(f.good_lines_of("WRG"), 0u);
    const auto codes = f.code_counts();
    ASSERT_EQ(codes.size(), 4u);  // sorted: ERR RRG WRG YMR
    EXPECT_EQ(codes[0].name(), "ERR");
    EXPECT_EQ(codes[1].name(), "RRG");
    EXPECT_EQ(codes[1].bad_checksum, 1u);
    EXPECT_EQ(codes[2].name(), "WRG");
    EXPECT_EQ(codes[2].good, 0u);
    EXPECT_EQ(codes[2].bad_checksum, 1u);
    EXPECT_EQ(codes[3].name(), "YMR");
    EXPECT_TRUE(c.balanced());
}

TEST(Framer, DollarInsideALineRestartsIt) {
    const std::string s = "$VNYMR,+100.9" + kYmr + "\r\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Malformed);
    EXPECT_EQ(r.frames[0].size, 13u);
    EXPECT_EQ(r.frames[1].status, FrameStatus::Ok);
    EXPECT_EQ(r.frames[1].offset, 13u);
    EXPECT_EQ(r.counters.malformed_lines, 1u);
    EXPECT_EQ(r.counters.bad_line_bytes, 13u);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, NulAndGarbageAreSkipped) {
    const std::string garbage("\x00\x00\x89\x9a\xfe\r\n\x00", 8);
    const std::string s = garbage + kYmr + "\r\n" + std::string(3, '\0') + kYmr + "\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[0].offset, garbage.size());
    EXPECT_EQ(r.counters.good_lines, 2u);
    EXPECT_EQ(r.counters.skipped_bytes, garbage.size() + 3);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, NonPrintableByteEndsALineAsMalformed) {
    const std::string s = std::string("$VNYMR,+1\x01") + kYmr + "\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Malformed);
    EXPECT_EQ(r.frames[0].size, 9u);
    EXPECT_EQ(r.counters.skipped_bytes, 1u);
    EXPECT_EQ(r.frames[1].status, FrameStatus::Ok);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, LineOf320BytesIsGoodAnd321IsOversized) {
    // '$' + body + '*' + 2 digits: body of 316 bytes gives exactly kMaxLineLength.
    std::string body = "VNRRG,01,";
    body += std::string(316 - body.size(), 'A');
    const std::string line320 = ref_xor_line(body);
    ASSERT_EQ(line320.size(), kMaxLineLength);
    const std::string line321 = ref_xor_line(body + "B");
    const std::string s = line320 + "\r\n" + line321 + "\r\n" + kYmr + "\r\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 3u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Ok);
    EXPECT_EQ(r.frames[1].status, FrameStatus::Oversized);
    EXPECT_EQ(r.frames[1].offset, 322u);
    EXPECT_EQ(r.frames[1].size, 323u);
    EXPECT_EQ(r.frames[1].text.size(), kMaxLineLength + 1);  // the kept prefix
    EXPECT_EQ(r.frames[2].status, FrameStatus::Ok);
    EXPECT_EQ(r.counters.oversized_lines, 1u);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, TruncatedFirstAndLastLines) {
    const std::string head = "0.000018,+00.001122,-00.000551*69\r\n";
    const std::string tail = "$VNYMR,+100.949,-007.3";
    const std::string s = head + kYmr + "\r\n" + tail;
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 3u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Truncated);
    EXPECT_TRUE(r.frames[0].first);
    EXPECT_FALSE(r.frames[0].last);
    EXPECT_EQ(r.frames[0].offset, 0u);
    EXPECT_EQ(r.frames[0].size, head.size());
    EXPECT_EQ(r.frames[1].status, FrameStatus::Ok);
    EXPECT_EQ(r.frames[2].status, FrameStatus::Truncated);
    EXPECT_TRUE(r.frames[2].last);
    EXPECT_EQ(r.frames[2].offset, head.size() + kYmr.size() + 2);
    EXPECT_EQ(r.frames[2].text, tail);
    EXPECT_EQ(r.counters.truncated_lines, 2u);
    EXPECT_EQ(r.counters.good_lines, 1u);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, UnterminatedFinalLineWithGoodChecksumIsKept) {
    const Framed r = frame_all(kYmr + "\n" + kYmr);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[1].status, FrameStatus::Ok);
    EXPECT_TRUE(r.frames[1].last);
    EXPECT_EQ(r.counters.good_lines, 2u);
    // Cut right after '*': no digits to prove it complete.
    const Framed cut = frame_all(kYmr.substr(0, kYmr.size() - 2));
    ASSERT_EQ(cut.frames.size(), 1u);
    EXPECT_EQ(cut.frames[0].status, FrameStatus::Truncated);
}

TEST(Framer, GarbageHeadWithoutLineEndingIsSkippedNotTruncated) {
    const std::string head("\x89\x9a\xaa\xa2\x62\x5a", 6);
    const Framed r = frame_all(head + kYmr + "\r\n");
    ASSERT_EQ(r.frames.size(), 1u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Ok);
    EXPECT_TRUE(r.frames[0].first);
    EXPECT_EQ(r.counters.skipped_bytes, head.size());
    EXPECT_EQ(r.counters.truncated_lines, 0u);
}

TEST(Framer, PendingBytesKeepTheInvariantMidStream) {
    StreamFramer f;
    f.feed(kYmr + "\r\n" + kYmr.substr(0, 50));
    EXPECT_EQ(f.counters().good_lines, 1u);
    EXPECT_EQ(f.counters().pending_bytes, 50u);
    EXPECT_TRUE(f.counters().balanced());
    f.feed(kYmr.substr(50) + "\r");
    EXPECT_EQ(f.counters().good_lines, 1u);  // CR: waits to see whether LF follows
    f.feed("\n");
    EXPECT_EQ(f.counters().good_lines, 2u);
    EXPECT_EQ(f.counters().pending_bytes, 0u);
    EXPECT_EQ(f.offset(), 2 * (kYmr.size() + 2));
    EXPECT_TRUE(f.counters().balanced());
}

// ---- framer: binary ---------------------------------------------------------------------------

TEST(Framer, BinaryPacketsInterleavedWithLines) {
    // Common: TimeStartup + YPR; the payload holds 0xFA and '$' bytes.
    std::string payload(20, '\0');
    payload[0] = '\xFA';
    payload[3] = '$';
    payload[9] = '\xFA';
    payload[10] = '\x01';
    const std::string pkt = make_packet(0x01, {0x0009}, payload);
    ASSERT_EQ(pkt.size(), 4u + 20u + 2u);
    const std::string s = kYmr + "\r\n" + pkt + pkt + kYmr + "\r\n" + pkt;
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 5u);
    EXPECT_EQ(r.frames[1].kind, FrameKind::Binary);
    EXPECT_EQ(r.frames[1].offset, kYmr.size() + 2);
    EXPECT_EQ(r.frames[1].size, pkt.size());
    EXPECT_EQ(r.frames[1].text, pkt);
    EXPECT_EQ(r.frames[2].kind, FrameKind::Binary);
    EXPECT_EQ(r.frames[3].kind, FrameKind::Line);
    EXPECT_EQ(r.frames[4].kind, FrameKind::Binary);
    EXPECT_EQ(r.counters.binary_packets, 3u);
    EXPECT_EQ(r.counters.binary_bytes, 3 * pkt.size());
    EXPECT_EQ(r.counters.good_lines, 2u);
    EXPECT_EQ(r.counters.skipped_bytes, 0u);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, BinaryCrcFailureResyncsOneByteAfterTheSync) {
    // A corrupted packet whose payload holds a complete good packet: the inner packet survives.
    const std::string inner = make_packet(0x01, {0x0001}, std::string(8, '\x11'));
    std::string outer = make_packet(0x01, {0x0008}, std::string(12, '\x22'));  // 18 bytes
    std::string corrupt = outer.substr(0, 4) + inner + outer.substr(4 + inner.size());
    ASSERT_EQ(corrupt.size(), outer.size());
    ASSERT_NE(ref_crc(corrupt.substr(1)), 0);
    const std::string s = corrupt + kYmr + "\r\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[0].kind, FrameKind::Binary);
    EXPECT_EQ(r.frames[0].offset, 4u);
    EXPECT_EQ(r.frames[0].text, inner);
    EXPECT_EQ(r.frames[1].status, FrameStatus::Ok);
    EXPECT_EQ(r.counters.binary_crc_failures, 1u);
    EXPECT_EQ(r.counters.binary_packets, 1u);
    EXPECT_EQ(r.counters.skipped_bytes, corrupt.size() - inner.size());
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, FalseSyncClaimingALongPacketDoesNotSwallowLines) {
    // 0xFA + an Attitude DCM header claims 36 payload bytes; a line begins right after it.
    const std::string fake = std::string("\xFA\x10\x08\x00", 4);
    const std::string s = fake + kYmr + "\r\n" + kYmr + "\r\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 2u);
    EXPECT_EQ(r.frames[0].offset, fake.size());
    EXPECT_EQ(r.counters.good_lines, 2u);
    EXPECT_EQ(r.counters.binary_crc_failures, 1u);
    EXPECT_EQ(r.counters.skipped_bytes, fake.size());
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, PacketCutByTheEndIsRescannedAtFinish) {
    const std::string pkt = make_packet(0x01, {0x0009}, std::string(20, '\x33'));
    const std::string s = kYmr + "\r\n" + pkt.substr(0, 10);
    const Framed r = frame_all(s);
    EXPECT_EQ(r.counters.good_lines, 1u);
    EXPECT_EQ(r.counters.binary_packets, 0u);
    EXPECT_EQ(r.counters.skipped_bytes, 10u);
    EXPECT_EQ(r.counters.pending_bytes, 0u);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, LineInterruptedByBinarySync) {
    const std::string pkt = make_packet(0x01, {0x0001}, std::string(8, '\x44'));
    const std::string s = "$VNYMR,+1" + pkt + kYmr + "\n";
    const Framed r = frame_all(s);
    ASSERT_EQ(r.frames.size(), 3u);
    EXPECT_EQ(r.frames[0].status, FrameStatus::Malformed);
    EXPECT_EQ(r.frames[1].kind, FrameKind::Binary);
    EXPECT_EQ(r.frames[2].status, FrameStatus::Ok);
    EXPECT_TRUE(r.counters.balanced());
}

TEST(Framer, ResetForgetsEverything) {
    StreamFramer f;
    f.feed(kYmr + "\r\n$VNY");
    f.reset();
    EXPECT_EQ(f.counters(), FramerCounters{});
    EXPECT_TRUE(f.code_counts().empty());
    f.feed(kYmr + "\n");
    f.finish();
    EXPECT_EQ(f.counters().good_lines, 1u);
    EXPECT_EQ(f.counters().total_bytes, kYmr.size() + 1);
}

// The line scan takes eight bytes at a time: every byte value at every offset of a line ends it
// exactly where a byte-at-a-time scan would, however the line is split across feeds (a session
// file's records feed each line, then its "\r\n"; a serial port splits anywhere).
TEST(Framer, EveryByteAtEveryOffsetEndsALineWhereItShould) {
    for (int b = 0; b < 256; ++b) {
        for (std::size_t at = 1; at < 26; ++at) {
            std::string line = kYmr;
            line[at] = static_cast<char>(b);
            const std::string s = line + "\r\n" + kYmr + "\r\n";
            const Framed whole = frame_all(s);
            ASSERT_FALSE(whole.frames.empty());
            const bool plain = b >= 0x20 && b <= 0x7E && b != '$';
            if (plain)
                EXPECT_EQ(whole.frames[0].text, line) << "byte " << b << " at " << at;
            else
                EXPECT_EQ(whole.frames[0].text, line.substr(0, at)) << "byte " << b << " at " << at;
            EXPECT_TRUE(whole.counters.balanced());
            const std::string what = "byte " + std::to_string(b) + " at " + std::to_string(at);
            expect_same(frame_split(s, {line.size(), 2}), whole, what + ", line then CR LF");
            expect_same(frame_split(s, {at, 1, 7}), whole, what + ", split around it");
            if (at % 5 == 0)
                expect_same(frame_split(s, std::vector<std::size_t>(s.size(), 1)), whole,
                            what + ", one byte at a time");
        }
    }
}

// The 320-byte limit when a line is scanned in several feeds: split at every offset.
TEST(Framer, LengthLimitHoldsAcrossEverySplit) {
    std::string body = "VNRRG,01,";
    body += std::string(316 - body.size(), 'A');
    const std::string s =
        ref_xor_line(body) + "\r\n" + ref_xor_line(body + "B") + "\r\n" + kYmr + "\r\n";
    const Framed whole = frame_all(s);
    ASSERT_EQ(whole.frames.size(), 3u);
    ASSERT_EQ(whole.frames[1].status, FrameStatus::Oversized);
    for (std::size_t k = 0; k <= s.size(); ++k) {
        expect_same(frame_split(s, {k}), whole, "split at " + std::to_string(k));
        expect_same(frame_split(s, {k, 3, 9}), whole, "split at " + std::to_string(k) + "+3+9");
    }
    expect_same(frame_split(s, std::vector<std::size_t>(s.size(), 1)), whole, "bytewise");
}

}  // namespace
}  // namespace imuwb::protocol
