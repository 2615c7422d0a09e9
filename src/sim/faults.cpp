// Fault configuration parsing and validation.
#include "sim/faults.hpp"

#include <cmath>
#include <stdexcept>

namespace frlio::sim {

TimeWindow parse_time_window(const std::string& text) {
  const auto colon = text.find(':');
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("bad window '" + text +
                                 "' (expected START:LEN in seconds): " + why);
  };
  if (colon == std::string::npos) throw bad("missing ':'");
  TimeWindow w;
  try {
    size_t used = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    w.start_s = std::stod(a, &used);
    if (used != a.size()) throw bad("trailing characters in START");
    w.length_s = std::stod(b, &used);
    if (used != b.size()) throw bad("trailing characters in LEN");
  } catch (const std::invalid_argument&) {
    throw bad("not a number");
  } catch (const std::out_of_range&) {
    throw bad("number out of range");
  }
  if (!std::isfinite(w.start_s) || !std::isfinite(w.length_s) || w.start_s < 0 || w.length_s <= 0) {
    throw bad("need START >= 0 and LEN > 0");
  }
  return w;
}

void FaultConfig::validate() const {
  auto check_p = [](double p, const char* name) {
    if (!(p >= 0 && p <= 0.5)) {
      throw std::invalid_argument(std::string("FaultConfig: ") + name + " must be in [0, 0.5]");
    }
  };
  check_p(duplicate_probability, "duplicate_probability");
  check_p(reorder_probability, "reorder_probability");
  if (!(std::abs(lidar_clock_offset_s) <= 10.0)) {
    throw std::invalid_argument("FaultConfig: |lidar_clock_offset_s| must be <= 10 s");
  }
  for (const auto* list : {&lidar_dropouts, &imu_gaps}) {
    for (const auto& w : *list) {
      if (!(w.start_s >= 0 && w.length_s > 0)) {
        throw std::invalid_argument("FaultConfig: windows need start >= 0 and length > 0");
      }
    }
  }
}

bool FaultConfig::any() const {
  return !lidar_dropouts.empty() || !imu_gaps.empty() || lidar_clock_offset_s != 0.0 ||
         duplicate_probability > 0 || reorder_probability > 0;
}

}  // namespace frlio::sim
