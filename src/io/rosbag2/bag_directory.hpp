// rosbag2 bag directories: metadata.yaml (optional) + one or more storage files (split bags).
#pragma once

#include <memory>
#include <string>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/rosbag2/bag_metadata.hpp"

namespace frlio::io::rosbag2 {

/// Opens a bag directory: files listed in metadata.yaml (or, without a usable metadata.yaml,
/// every .db3/.mcap found, by split index), merged in time order. Problems with metadata.yaml
/// or missing files become issues; BagError only when no storage file can be read.
std::unique_ptr<BagReader> open_bag_directory(const std::string& dir);

/// Reads and parses `<dir>/metadata.yaml` when present. Problems are appended to `problems`.
/// Returns false when the file is absent or unusable.
bool read_metadata_file(const std::string& dir, BagMetadata& out,
                        std::vector<std::string>& problems);

}  // namespace frlio::io::rosbag2
