// libFuzzer: arbitrary text through the YAML config loader and, when it loads, back out again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/config/config_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const frlio::io::ConfigLoadResult r = frlio::io::load_config_string(text, "fuzz");
  if (r.ok()) {
    const frlio::io::ConfigLoadResult again =
        frlio::io::load_config_string(frlio::io::to_yaml(r.config));
    if (!again.ok() || frlio::io::to_yaml(again.config) != frlio::io::to_yaml(r.config))
      __builtin_trap();
  }
  return 0;
}
