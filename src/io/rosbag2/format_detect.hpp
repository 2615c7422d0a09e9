// Bag format detection from magic bytes (extension only as a hint for error messages).
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace frlio::io::rosbag2 {

enum class BagPathKind { kDirectory, kSqlite3, kMcap, kRos1, kUnknown, kMissing };

/// Classifies the first bytes of a file: "SQLite format 3\0", MCAP magic 89 "MCAP0" 0D 0A, or
/// "#ROSBAG V". Needs at most 16 bytes.
BagPathKind detect_bytes(std::span<const uint8_t> head);

/// Classifies a path: a directory, a file by its magic bytes, kMissing if it does not exist.
BagPathKind detect_path(const std::string& path);

const char* kind_name(BagPathKind kind);

}  // namespace frlio::io::rosbag2
