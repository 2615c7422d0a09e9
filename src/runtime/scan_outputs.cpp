// Baseline odometry from a scan result.
#include "runtime/scan_outputs.hpp"

#include <Eigen/Geometry>

#include "core/so3.hpp"

namespace frlio::runtime {

bool scan_has_state(const pipeline::ScanOutput& scan) {
  return core::has_state(scan.result.status) &&
         scan.result.status != core::ScanStatus::kInitialised;
}

bool scan_is_correction(const pipeline::ScanOutput& scan) {
  const core::ScanStatus s = scan.result.status;
  return s == core::ScanStatus::kMapInitialised || s == core::ScanStatus::kOk ||
         s == core::ScanStatus::kDegraded;
}

AnchorMessage make_anchor(const pipeline::ScanOutput& scan, const core::AccelNormaliser& normaliser,
                          int64_t ready_wall_ns) {
  return AnchorMessage{scan.result.state, scan.result.covariance, normaliser, ready_wall_ns,
                       scan.result.status == core::ScanStatus::kDegraded};
}

flight::FlightOutput baseline_output(const pipeline::ScanOutput& scan) {
  const core::NavState& x = scan.result.state;
  flight::FlightOutput out;
  out.t_ns = x.t_ns;
  const Eigen::Matrix3d R = core::so3::normalise(x.R_w_i);
  out.p_w_i = out.p_w_i_raw = x.p_w_i;
  out.q_w_i = out.q_w_i_raw = Eigen::Quaterniond(R).normalized();
  out.v_w_raw = x.v_w;  // kept for analysis; the published twist stays zero as in FAST-LIO
  const core::StateMatrix& P = scan.result.covariance;
  out.pose_covariance.block<3, 3>(0, 0) = P.block<3, 3>(core::kIdxP, core::kIdxP);
  out.pose_covariance.block<3, 3>(3, 3) =
      R * P.block<3, 3>(core::kIdxR, core::kIdxR) * R.transpose();
  out.pose_covariance.block<3, 3>(0, 3) = P.block<3, 3>(core::kIdxP, core::kIdxR) * R.transpose();
  out.pose_covariance.block<3, 3>(3, 0) = out.pose_covariance.block<3, 3>(0, 3).transpose();
  if (scan.result.status == core::ScanStatus::kDegraded) {
    out.health = flight::Health::kDegraded;
  } else if (!scan_is_correction(scan)) {
    out.health = flight::Health::kImuOnly;
  } else {
    out.health = flight::Health::kCorrected;
  }
  return out;
}

}  // namespace frlio::runtime
