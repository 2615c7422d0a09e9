// Gravity-aligned output frame; see level_frame.hpp.
#include "flight/level_frame.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace frlio::flight {

Eigen::Matrix3d level_rotation(const Eigen::Vector3d& g_w) {
  const double n = g_w.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return Eigen::Matrix3d::Identity();
  // FromTwoVectors gives the rotation about u × (−z), the smallest one, which is horizontal.
  return Eigen::Quaterniond::FromTwoVectors(g_w / n, -Eigen::Vector3d::UnitZ())
      .normalized()
      .toRotationMatrix();
}

}  // namespace frlio::flight
