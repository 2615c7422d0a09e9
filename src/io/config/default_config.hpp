// The default configuration (config/mid360.yaml, compiled in so the CLI needs no data files).
#pragma once

#include <string_view>

#include "io/config/config_yaml.hpp"

namespace frlio::io {

/// Text of config/mid360.yaml as it was at build time.
std::string_view default_config_yaml();

/// Parses default_config_yaml(); always ok for a correctly built tree (a test checks it).
ConfigLoadResult load_default_config();

}  // namespace frlio::io
