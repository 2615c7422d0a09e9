// Data the evaluation works on: stamped poses and velocities, an estimate, the ground truth.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::eval {

/// Pose T_w_b at t_ns: p_w_b (m) and unit q_w_b (body → world).
struct PoseSample {
  int64_t t_ns = 0;
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
};

/// Body-frame linear velocity v_b (m/s) at t_ns.
struct VelocitySample {
  int64_t t_ns = 0;
  Eigen::Vector3d v_b = Eigen::Vector3d::Zero();
};

/// Ground-truth velocity from a simulator: body linear v_b, body angular w_b, world v_w.
struct TrueVelocitySample {
  int64_t t_ns = 0;
  Eigen::Vector3d v_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
};

/// Which correction an output was propagated from: the anchor's stamp (output stamp minus the
/// correction age the output reports).
struct CorrectionSample {
  int64_t t_ns = 0;         ///< the output's stamp
  int64_t anchor_t_ns = 0;  ///< the stamp of the IESKF-corrected state it stands on
};

/// One estimator output to evaluate.
struct Estimate {
  std::string label;
  std::vector<PoseSample> poses;              ///< increasing t_ns
  std::vector<VelocitySample> velocity;       ///< published (filtered) body velocity; may be empty
  std::vector<VelocitySample> velocity_raw;   ///< unfiltered body velocity; may be empty
  std::vector<CorrectionSample> corrections;  ///< per output, from `correction_age_s`; may be empty
  std::vector<int64_t> header_stamps_ns;      ///< message stamps in arrival order (empty: poses)
  std::vector<int64_t> receive_stamps_ns;  ///< receive / wall times in arrival order; may be empty
  std::vector<std::string> warnings;       ///< problems met while loading (kept in the report)
};

/// The reference: mocap or simulator poses, and (optionally) exact simulator velocity.
struct GroundTruth {
  std::vector<PoseSample> poses;             ///< increasing t_ns
  std::vector<TrueVelocitySample> velocity;  ///< may be empty
};

/// Summary statistics of a set of non-negative errors (units as documented where used).
struct ErrorStats {
  size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};

/// A time window [start_ns, end_ns].
struct TimeWindow {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
};

}  // namespace frlio::eval
