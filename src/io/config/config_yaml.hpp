// YAML ↔ FrlioConfig (FAST-LIO keys plus ours). Problems are returned, never printed.
#pragma once

#include <string>
#include <vector>

#include "io/config/frlio_config.hpp"

namespace frlio::io {

/// Result of loading a config: the effective values, fatal errors and warnings.
struct ConfigLoadResult {
  FrlioConfig config;               ///< defaults overridden by every key that parsed
  std::vector<std::string> errors;  ///< parse/type errors and FrlioConfig::validate() failures
  std::vector<std::string>
      warnings;  ///< unknown or ignored keys ("mapping.foo (line 7): unknown key")
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

/// Parses YAML text. Accepts FAST-LIO layouts: sections at the root, FAST-LIO launch parameters
/// at the root (point_filter_num, max_iteration, filter_size_surf, ...), and the ROS 2 form
/// `<node or /**>: {ros__parameters: {...}}`. `source` names the text in messages.
ConfigLoadResult load_config_string(const std::string& yaml,
                                    const std::string& source = "<string>");

/// Reads and parses a file; an unreadable file is an error naming the path.
ConfigLoadResult load_config_file(const std::string& path);

/// The effective configuration as YAML (every key, our layout); loading it gives the same config.
std::string to_yaml(const FrlioConfig& config);

}  // namespace frlio::io
