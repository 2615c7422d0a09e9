// metadata.yaml parser (yaml-cpp, tolerant, reports problems) and emitter (rosbag2 layout).
#include "io/rosbag2/bag_metadata.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <sstream>

namespace frlio::io::rosbag2 {
namespace {

constexpr const char* kRoot = "rosbag2_bagfile_information";
constexpr size_t kMaxMetadataBytes = 64u << 20;  // a real metadata.yaml is a few KB

/// Reads an integer scalar at `node[key]`; records a problem (with the key path) when it is
/// missing, not a scalar, not an integer or negative where that is absurd.
template <typename T>
bool read_int(const YAML::Node& node, const char* key, const std::string& where, T& out,
              std::vector<std::string>& problems, bool required = true) {
  const YAML::Node value = node[key];
  if (!value) {
    if (required) problems.push_back(where + "." + key + ": missing");
    return false;
  }
  if (!value.IsScalar()) {
    problems.push_back(where + "." + key + ": expected an integer, got a " +
                       (value.IsMap()        ? "map"
                        : value.IsSequence() ? "list"
                                             : "null"));
    return false;
  }
  const std::string& text = value.Scalar();
  T parsed{};
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    problems.push_back(where + "." + key + ": '" + text.substr(0, 40) + "' is not a valid " +
                       (std::is_signed_v<T> ? "integer" : "non-negative integer"));
    return false;
  }
  out = parsed;
  return true;
}

bool read_string(const YAML::Node& node, const char* key, const std::string& where,
                 std::string& out, std::vector<std::string>& problems, bool required = true) {
  const YAML::Node value = node[key];
  if (!value || value.IsNull()) {
    if (required && !value) problems.push_back(where + "." + key + ": missing");
    return false;
  }
  if (!value.IsScalar()) {
    problems.push_back(where + "." + key + ": expected a string");
    return false;
  }
  out = value.Scalar();
  return true;
}

/// `duration: {nanoseconds: N}` / `starting_time: {nanoseconds_since_epoch: N}`.
void read_nested_ns(const YAML::Node& node, const char* key, const char* inner,
                    const std::string& where, int64_t& out, std::vector<std::string>& problems) {
  const YAML::Node value = node[key];
  if (!value) {
    problems.push_back(where + "." + key + ": missing");
    return;
  }
  if (!value.IsMap()) {
    problems.push_back(where + "." + key + ": expected a map with '" + inner + "'");
    return;
  }
  read_int(value, inner, where + "." + key, out, problems);
  if (out < 0) {
    problems.push_back(where + "." + key + "." + inner + ": negative (" + std::to_string(out) +
                       ")");
    out = 0;
  }
}

TopicInfo parse_topic(const YAML::Node& entry, const std::string& where,
                      std::vector<std::string>& problems) {
  TopicInfo topic;
  if (!entry.IsMap()) {
    problems.push_back(where + ": expected a map");
    return topic;
  }
  read_int(entry, "message_count", where, topic.message_count, problems);
  const YAML::Node meta = entry["topic_metadata"];
  if (!meta || !meta.IsMap()) {
    problems.push_back(where + ".topic_metadata: missing or not a map");
    return topic;
  }
  const std::string mwhere = where + ".topic_metadata";
  read_string(meta, "name", mwhere, topic.name, problems);
  read_string(meta, "type", mwhere, topic.type, problems);
  read_string(meta, "serialization_format", mwhere, topic.serialization_format, problems);
  read_string(meta, "type_description_hash", mwhere, topic.type_description_hash, problems, false);
  const YAML::Node qos = meta["offered_qos_profiles"];
  if (qos && qos.IsScalar()) {
    topic.offered_qos_profiles = qos.Scalar();
  } else if (qos && qos.IsSequence()) {
    topic.offered_qos_profiles = qos.size() == 0 ? std::string() : YAML::Dump(qos);
  } else if (qos && !qos.IsNull()) {
    problems.push_back(mwhere + ".offered_qos_profiles: expected a string or a list");
  }
  return topic;
}

void parse_document(const YAML::Node& info, MetadataParseResult& result) {
  BagMetadata& m = result.metadata;
  auto& problems = result.problems;
  const std::string where = kRoot;
  if (read_int(info, "version", where, m.version, problems) && (m.version < 1 || m.version > 9)) {
    problems.push_back(where + ".version: " + std::to_string(m.version) +
                       " is outside the known range 1..9");
  }
  read_string(info, "storage_identifier", where, m.storage_identifier, problems);
  read_nested_ns(info, "duration", "nanoseconds", where, m.duration_ns, problems);
  read_nested_ns(info, "starting_time", "nanoseconds_since_epoch", where, m.starting_time_ns,
                 problems);
  read_int(info, "message_count", where, m.message_count, problems);
  read_string(info, "compression_format", where, m.compression_format, problems, false);
  read_string(info, "compression_mode", where, m.compression_mode, problems, false);
  read_string(info, "ros_distro", where, m.ros_distro, problems, false);

  const YAML::Node topics = info["topics_with_message_count"];
  if (topics && topics.IsSequence()) {
    uint64_t sum = 0;
    for (size_t i = 0; i < topics.size(); ++i) {
      m.topics.push_back(parse_topic(
          topics[i], where + ".topics_with_message_count[" + std::to_string(i) + "]", problems));
      sum += m.topics.back().message_count;
    }
    if (sum != m.message_count) {
      problems.push_back(where + ": topic message counts sum to " + std::to_string(sum) +
                         " but message_count is " + std::to_string(m.message_count));
    }
  } else if (topics && !topics.IsNull()) {
    problems.push_back(where + ".topics_with_message_count: expected a list");
  } else if (!topics) {
    problems.push_back(where + ".topics_with_message_count: missing");
  }

  const YAML::Node paths = info["relative_file_paths"];
  if (paths && paths.IsSequence()) {
    for (size_t i = 0; i < paths.size(); ++i) {
      if (paths[i].IsScalar()) {
        m.relative_file_paths.push_back(paths[i].Scalar());
      } else {
        problems.push_back(where + ".relative_file_paths[" + std::to_string(i) +
                           "]: expected a string");
      }
    }
  } else if (paths && !paths.IsNull()) {
    problems.push_back(where + ".relative_file_paths: expected a list");
  }

  const YAML::Node files = info["files"];
  if (files && files.IsSequence()) {
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string fwhere = where + ".files[" + std::to_string(i) + "]";
      if (!files[i].IsMap()) {
        problems.push_back(fwhere + ": expected a map");
        continue;
      }
      BagFileInfo file;
      read_string(files[i], "path", fwhere, file.path, problems);
      read_nested_ns(files[i], "starting_time", "nanoseconds_since_epoch", fwhere,
                     file.starting_time_ns, problems);
      read_nested_ns(files[i], "duration", "nanoseconds", fwhere, file.duration_ns, problems);
      read_int(files[i], "message_count", fwhere, file.message_count, problems);
      m.files.push_back(std::move(file));
    }
  } else if (files && !files.IsNull()) {
    problems.push_back(where + ".files: expected a list");
  }

  const YAML::Node custom = info["custom_data"];
  if (custom && custom.IsMap()) {
    for (const auto& kv : custom) {
      if (kv.first.IsScalar() && kv.second.IsScalar()) {
        m.custom_data.emplace_back(kv.first.Scalar(), kv.second.Scalar());
      } else {
        problems.push_back(where + ".custom_data: entries must be string: string");
      }
    }
  } else if (custom && !custom.IsNull()) {
    problems.push_back(where + ".custom_data: expected a map");
  }
}

bool is_plain_safe(const std::string& s) {
  if (s.empty()) return false;
  if (s.front() == '-' || s.front() == ' ' || s.back() == ' ') return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/' || c == '.' || c == '-';
    if (!ok) return false;
  }
  // Words YAML would read as something other than a string.
  static constexpr const char* kReserved[] = {"true", "false", "null",  "yes",  "no", "on",
                                              "off",  "True",  "False", "Null", "~"};
  for (const char* r : kReserved) {
    if (s == r) return false;
  }
  return !(s.front() >= '0' && s.front() <= '9') && s.front() != '.';
}

/// A YAML scalar for `s`: plain when unambiguous, else double-quoted with escapes.
std::string yaml_scalar(const std::string& s) {
  if (is_plain_safe(s)) return s;
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static constexpr char kHex[] = "0123456789abcdef";
          out += "\\x";
          out += kHex[(c >> 4) & 0xF];
          out += kHex[c & 0xF];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string indent_block(const std::string& block, const std::string& prefix) {
  std::string out;
  std::istringstream in(block);
  std::string line;
  while (std::getline(in, line)) out += prefix + line + "\n";
  return out;
}

}  // namespace

MetadataParseResult parse_metadata_yaml(const std::string& text) {
  MetadataParseResult result;
  if (text.size() > kMaxMetadataBytes) {
    result.problems.push_back("metadata is " + std::to_string(text.size()) +
                              " bytes, more than the 64 MiB accepted");
    return result;
  }
  try {
    const YAML::Node doc = YAML::Load(text);
    const YAML::Node info = doc.IsMap() ? doc[kRoot] : YAML::Node();
    if (!info || !info.IsMap()) {
      result.problems.push_back(std::string("no '") + kRoot + "' map at the top level");
      return result;
    }
    parse_document(info, result);
    result.ok = true;
  } catch (const std::exception& e) {
    result.problems.push_back(std::string("YAML error: ") + e.what());
    result.ok = false;
  }
  return result;
}

std::string emit_metadata_yaml(const BagMetadata& m) {
  std::ostringstream o;
  o << kRoot << ":\n";
  o << "  version: " << m.version << "\n";
  o << "  storage_identifier: " << yaml_scalar(m.storage_identifier) << "\n";
  o << "  duration:\n    nanoseconds: " << m.duration_ns << "\n";
  o << "  starting_time:\n    nanoseconds_since_epoch: " << m.starting_time_ns << "\n";
  o << "  message_count: " << m.message_count << "\n";
  o << "  topics_with_message_count:";
  if (m.topics.empty()) o << " []";
  o << "\n";
  for (const TopicInfo& t : m.topics) {
    o << "    - topic_metadata:\n";
    o << "        name: " << yaml_scalar(t.name) << "\n";
    o << "        type: " << yaml_scalar(t.type) << "\n";
    o << "        serialization_format: " << yaml_scalar(t.serialization_format) << "\n";
    if (m.version >= 9) {
      // v9 stores the profiles as a real YAML list.
      std::string list;
      try {
        const YAML::Node qos = YAML::Load(t.offered_qos_profiles);
        if (qos.IsSequence() && qos.size() > 0) list = YAML::Dump(qos);
      } catch (const std::exception&) {
        list.clear();  // unparseable profile text: write an empty list
      }
      if (list.empty()) {
        o << "        offered_qos_profiles: []\n";
      } else {
        o << "        offered_qos_profiles:\n" << indent_block(list, "          ");
      }
    } else {
      o << "        offered_qos_profiles: " << yaml_scalar(t.offered_qos_profiles) << "\n";
    }
    if (m.version >= 7) {
      o << "        type_description_hash: " << yaml_scalar(t.type_description_hash) << "\n";
    }
    o << "      message_count: " << t.message_count << "\n";
  }
  o << "  compression_format: " << yaml_scalar(m.compression_format) << "\n";
  o << "  compression_mode: " << yaml_scalar(m.compression_mode) << "\n";
  o << "  relative_file_paths:";
  if (m.relative_file_paths.empty()) o << " []";
  o << "\n";
  for (const std::string& p : m.relative_file_paths) o << "    - " << yaml_scalar(p) << "\n";
  o << "  files:";
  if (m.files.empty()) o << " []";
  o << "\n";
  for (const BagFileInfo& f : m.files) {
    o << "    - path: " << yaml_scalar(f.path) << "\n";
    o << "      starting_time:\n        nanoseconds_since_epoch: " << f.starting_time_ns << "\n";
    o << "      duration:\n        nanoseconds: " << f.duration_ns << "\n";
    o << "      message_count: " << f.message_count << "\n";
  }
  if (m.version >= 6) {
    if (m.custom_data.empty()) {
      o << "  custom_data: ~\n";
    } else {
      o << "  custom_data:\n";
      for (const auto& [k, v] : m.custom_data)
        o << "    " << yaml_scalar(k) << ": " << yaml_scalar(v) << "\n";
    }
  }
  if (m.version >= 8) o << "  ros_distro: " << yaml_scalar(m.ros_distro) << "\n";
  return o.str();
}

std::string default_offered_qos_profiles() {
  // Integer enum codes (interop.md §3): history 1 keep_last, reliability 1 reliable,
  // durability 2 volatile, liveliness 1 automatic; "infinite" durations.
  constexpr const char* kInfinite = "\n    sec: 9223372036\n    nsec: 854775807";
  std::string s = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n";
  s += std::string("  deadline:") + kInfinite + "\n";
  s += std::string("  lifespan:") + kInfinite + "\n";
  s += "  liveliness: 1\n";
  s += std::string("  liveliness_lease_duration:") + kInfinite + "\n";
  s += "  avoid_ros_namespace_conventions: false";
  return s;
}

int metadata_version_for(RosDistro distro) {
  return distro == RosDistro::kHumble ? 5 : 9;
}

const char* distro_name(RosDistro distro) {
  return distro == RosDistro::kHumble ? "humble" : "jazzy";
}

}  // namespace frlio::io::rosbag2
