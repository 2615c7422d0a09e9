// Bag inputs for builds without the io bag/codec libraries: a clear error instead.
#include <stdexcept>

#include "eval/inputs.hpp"

namespace frlio::eval {

Estimate load_estimate_from_bag(const EstimateSource& source) {
  throw std::runtime_error(source.path +
                           ": bag inputs are not built into this frlio (no io bag library)");
}

std::vector<PoseSample> load_poses_from_bag(const std::string& path, const std::string&) {
  throw std::runtime_error(path + ": bag inputs are not built into this frlio (no io bag library)");
}

bool bag_inputs_supported() {
  return false;
}

}  // namespace frlio::eval
