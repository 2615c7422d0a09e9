// open_bag(): picks the format of a path by magic bytes (directory, .db3, .mcap, ROS 1 .bag).
#include <filesystem>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/bag_directory.hpp"
#include "io/rosbag2/format_detect.hpp"
#include "io/rosbag2/storage_file.hpp"

namespace frlio::io {

std::unique_ptr<BagReader> open_bag(const std::string& path) {
  using rosbag2::BagPathKind;
  const BagPathKind kind = rosbag2::detect_path(path);
  switch (kind) {
    case BagPathKind::kMissing:
      throw BagError(path + ": no such file or directory");
    case BagPathKind::kDirectory:
      return rosbag2::open_bag_directory(path);
    case BagPathKind::kSqlite3:
    case BagPathKind::kMcap:
    case BagPathKind::kRos1:
      return rosbag2::open_storage_file(path, kind);
    case BagPathKind::kUnknown:
      break;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  throw BagError(path + ": unknown bag format (magic bytes are not sqlite3, MCAP or ROS 1" +
                 (ext.empty() ? std::string(")") : "; extension '" + ext + "' ignored)"));
}

}  // namespace frlio::io
