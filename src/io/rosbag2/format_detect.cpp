// Bag format detection by magic bytes.
#include "io/rosbag2/format_detect.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace frlio::io::rosbag2 {
namespace {

bool starts_with(std::span<const uint8_t> head, const char* magic, size_t n) {
  return head.size() >= n && std::memcmp(head.data(), magic, n) == 0;
}

}  // namespace

BagPathKind detect_bytes(std::span<const uint8_t> head) {
  if (starts_with(head, "SQLite format 3\0", 16)) return BagPathKind::kSqlite3;
  if (starts_with(head, "\x89MCAP0\r\n", 8)) return BagPathKind::kMcap;
  if (starts_with(head, "#ROSBAG V", 9)) return BagPathKind::kRos1;
  return BagPathKind::kUnknown;
}

BagPathKind detect_path(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return BagPathKind::kMissing;
  if (std::filesystem::is_directory(status)) return BagPathKind::kDirectory;
  std::ifstream in(path, std::ios::binary);
  std::array<uint8_t, 16> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const auto got = static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0));
  return detect_bytes(std::span<const uint8_t>(head.data(), got));
}

const char* kind_name(BagPathKind kind) {
  switch (kind) {
    case BagPathKind::kDirectory:
      return "directory";
    case BagPathKind::kSqlite3:
      return "sqlite3";
    case BagPathKind::kMcap:
      return "mcap";
    case BagPathKind::kRos1:
      return "ros1";
    case BagPathKind::kMissing:
      return "missing";
    case BagPathKind::kUnknown:
      break;
  }
  return "unknown";
}

}  // namespace frlio::io::rosbag2
