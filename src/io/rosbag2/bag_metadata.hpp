// rosbag2 metadata.yaml (`rosbag2_bagfile_information`, versions 5..9): model, parser, emitter.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/bag/bag_types.hpp"

namespace frlio::io::rosbag2 {

/// One entry of `files:` (per storage file statistics).
struct BagFileInfo {
  std::string path;  ///< relative to the bag directory
  int64_t starting_time_ns = 0;
  int64_t duration_ns = 0;
  uint64_t message_count = 0;
};

/// The content of metadata.yaml (and of the sqlite3 `metadata` table / MCAP `rosbag2` record).
struct BagMetadata {
  int version = 9;                 ///< 5 (Humble) .. 9 (Jazzy)
  std::string storage_identifier;  ///< "sqlite3" | "mcap"
  int64_t duration_ns = 0;
  int64_t starting_time_ns = 0;
  uint64_t message_count = 0;
  std::vector<TopicInfo> topics;   ///< with message_count
  std::string compression_format;  ///< "" | "zstd" (file-level compression; we never write it)
  std::string compression_mode;    ///< "" | "FILE" | "MESSAGE"
  std::vector<std::string> relative_file_paths;
  std::vector<BagFileInfo> files;
  std::vector<std::pair<std::string, std::string>> custom_data;
  std::string ros_distro;  ///< "humble" | "jazzy" | "" (unknown)
};

/// Result of parsing: what could be read, plus every problem (wrong types, missing keys,
/// absurd values). `ok` is false only when the document is not a rosbag2 metadata at all.
struct MetadataParseResult {
  bool ok = false;
  BagMetadata metadata;
  std::vector<std::string> problems;
};

/// Parses metadata.yaml text. Never throws; bounded work for any input.
MetadataParseResult parse_metadata_yaml(const std::string& text);

/// Emits metadata.yaml in the layout of `metadata.version` (5: Humble, 9: Jazzy; 6..8 also
/// accepted). offered_qos_profiles goes out as a string before v9 and as a list in v9.
std::string emit_metadata_yaml(const BagMetadata& metadata);

/// Default offered_qos_profiles YAML (one publisher: reliable, keep_last 10, volatile, all
/// durations infinite), with integer enum codes that both Humble and Jazzy parse.
std::string default_offered_qos_profiles();

/// Metadata version and distro name a writer uses for `distro`.
int metadata_version_for(RosDistro distro);
const char* distro_name(RosDistro distro);

}  // namespace frlio::io::rosbag2
