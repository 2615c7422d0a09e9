// Helpers shared by the eval tests: poses from yaw, uniform stamps.
#pragma once

#include <cmath>

#include "eval/types.hpp"

namespace frlio::eval::testing {

inline Eigen::Quaterniond yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

inline int64_t ns(double seconds) {
  return static_cast<int64_t>(std::llround(seconds * 1e9));
}

inline PoseSample pose(double t_s, const Eigen::Vector3d& p,
                       const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {ns(t_s), p, q};
}

}  // namespace frlio::eval::testing
