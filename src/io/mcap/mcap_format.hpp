// MCAP container constants: magic, record opcodes, fixed record sizes (spec at mcap.dev/spec).
//
// Debian ships no MCAP library, so fr-lio's MCAP support (this directory) is a small
// hand-written implementation of the published specification; no upstream code is used.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace frlio::io::mcap {

/// "\x89MCAP0\r\n": starts and ends every MCAP file.
inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : uint8_t {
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

/// Every record: opcode u8 + body length u64 (little endian).
inline constexpr uint64_t kRecordPrefixBytes = 9;
/// Footer body: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr uint64_t kFooterBodyBytes = 20;
/// Footer record + trailing magic, the fixed tail of a complete file.
inline constexpr uint64_t kFooterTailBytes = kRecordPrefixBytes + kFooterBodyBytes + kMagic.size();
/// Message body before its payload: channel_id u16, sequence u32, log_time u64, publish_time u64.
inline constexpr uint64_t kMessageHeaderBytes = 2 + 4 + 8 + 8;
/// One MessageIndex entry: log_time u64 + offset u64.
inline constexpr uint64_t kMessageIndexEntryBytes = 16;

/// Chunk compression names as MCAP stores them ("" = uncompressed).
inline constexpr std::string_view kCompressionNone = "";
inline constexpr std::string_view kCompressionZstd = "zstd";
inline constexpr std::string_view kCompressionLz4 = "lz4";

/// ros2 profile names (interop.md §3).
inline constexpr std::string_view kProfileRos2 = "ros2";
inline constexpr std::string_view kSchemaEncodingRos2Msg = "ros2msg";
inline constexpr std::string_view kSchemaEncodingRos1Msg = "ros1msg";
inline constexpr std::string_view kChannelKeyQos = "offered_qos_profiles";
inline constexpr std::string_view kChannelKeyTypeHash = "topic_type_hash";

}  // namespace frlio::io::mcap
