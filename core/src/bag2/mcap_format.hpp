#pragma once
// The MCAP format's fixed parts (private to imuwb_bag2): the magic, the record opcodes and their
// names. The CRC-32 and is_mcap() are public (imuwb/bag2/mcap.hpp) and live in mcap_format.cpp.
#include <array>
#include <cstdint>

namespace imuwb::bag2::detail {

inline constexpr std::array<std::uint8_t, 8> kMcapMagic = {0x89, 'M', 'C',  'A',
                                                           'P',  '0', '\r', '\n'};

enum McapOp : std::uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kAttachment = 0x09,
    kAttachmentIndex = 0x0A,
    kStatistics = 0x0B,
    kMetadata = 0x0C,
    kMetadataIndex = 0x0D,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

// "Header", "Chunk", ... ("unknown" for an opcode the specification does not define).
const char* mcap_op_name(std::uint8_t op) noexcept;

}  // namespace imuwb::bag2::detail
