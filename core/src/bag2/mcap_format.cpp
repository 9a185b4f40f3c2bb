// The MCAP format's fixed parts: opcode names, the magic test and the CRC-32 (mcap_format.hpp,
// imuwb/bag2/mcap.hpp).
#include "mcap_format.hpp"

#include <cstring>
#include <span>

#include "imuwb/bag2/mcap.hpp"

namespace imuwb::bag2 {
namespace detail {

const char* mcap_op_name(std::uint8_t op) noexcept {
    switch (op) {
        case kHeader:
            return "Header";
        case kFooter:
            return "Footer";
        case kSchema:
            return "Schema";
        case kChannel:
            return "Channel";
        case kMessage:
            return "Message";
        case kChunk:
            return "Chunk";
        case kMessageIndex:
            return "MessageIndex";
        case kChunkIndex:
            return "ChunkIndex";
        case kAttachment:
            return "Attachment";
        case kAttachmentIndex:
            return "AttachmentIndex";
        case kStatistics:
            return "Statistics";
        case kMetadata:
            return "Metadata";
        case kMetadataIndex:
            return "MetadataIndex";
        case kSummaryOffset:
            return "SummaryOffset";
        case kDataEnd:
            return "DataEnd";
        default:
            return "unknown";
    }
}

}  // namespace detail

namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k)
            c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        t[i] = c;
    }
    return t;
}
constexpr auto kCrcTable = make_crc_table();

}  // namespace

bool is_mcap(std::span<const std::uint8_t> bytes) noexcept {
    return bytes.size() >= detail::kMcapMagic.size() &&
           std::memcmp(bytes.data(), detail::kMcapMagic.data(), detail::kMcapMagic.size()) == 0;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) noexcept {
    crc = ~crc;
    for (const std::uint8_t b : bytes)
        crc = kCrcTable[(crc ^ b) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

}  // namespace imuwb::bag2
