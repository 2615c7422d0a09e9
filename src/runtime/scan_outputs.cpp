// Baseline odometry from a scan result.
#include "runtime/scan_outputs.hpp"

#include <Eigen/Geometry>

#include "core/so3.hpp"
#include "flight/level_frame.hpp"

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

flight::FlightOutput baseline_output(const pipeline::ScanOutput& scan, bool level) {
  const core::NavState& x = scan.result.state;
  flight::FlightOutput out;
  out.t_ns = x.t_ns;
  const Eigen::Matrix3d W = level ? flight::level_rotation(x.g_w) : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R = core::so3::normalise(x.R_w_i);
  const Eigen::Matrix3d WR = W * R;
  out.p_w_i = out.p_w_i_raw = W * x.p_w_i;
  out.q_w_i = out.q_w_i_raw = Eigen::Quaterniond(WR).normalized();
  out.v_w_raw = W * x.v_w;  // kept for analysis; the published twist stays zero as in FAST-LIO
  const core::StateMatrix& P = scan.result.covariance;
  out.pose_covariance.block<3, 3>(0, 0) =
      W * P.block<3, 3>(core::kIdxP, core::kIdxP) * W.transpose();
  out.pose_covariance.block<3, 3>(3, 3) =
      WR * P.block<3, 3>(core::kIdxR, core::kIdxR) * WR.transpose();
  out.pose_covariance.block<3, 3>(0, 3) =
      W * P.block<3, 3>(core::kIdxP, core::kIdxR) * WR.transpose();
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
