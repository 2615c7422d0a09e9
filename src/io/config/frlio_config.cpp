// FrlioConfig::validate: one message per bad key, naming the YAML key and the reason.
#include "io/config/frlio_config.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>  // determinant()

namespace frlio::io {
namespace {

constexpr double kMsPerNs = 1e-6;

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}
  void require(bool ok, const std::string& key, const std::string& why) {
    if (!ok) out_.push_back(key + ": " + why);
  }
  void positive(double v, const std::string& key) {
    require(std::isfinite(v) && v > 0.0, key, "must be a finite number > 0, got " + num(v));
  }
  void non_negative(double v, const std::string& key) {
    require(std::isfinite(v) && v >= 0.0, key, "must be a finite number >= 0, got " + num(v));
  }
  void in_range(double v, double lo, double hi, const std::string& key) {
    require(std::isfinite(v) && v >= lo && v <= hi, key,
            "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
  }
  [[nodiscard]] bool has(const std::string& key) const {
    for (const auto& m : out_) {
      if (m.compare(0, key.size() + 1, key + ":") == 0) return true;
    }
    return false;
  }
  static std::string num(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0' && s.find('.') != std::string::npos) s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

 private:
  std::vector<std::string>& out_;
};

}  // namespace

std::vector<std::string> FrlioConfig::validate() const {
  std::vector<std::string> errors;
  Checker c(errors);

  c.require(!common.lid_topic.empty(), "common.lid_topic", "must not be empty");
  c.require(!common.imu_topic.empty(), "common.imu_topic", "must not be empty");
  c.require(common.lid_topic != common.imu_topic, "common.imu_topic",
            "must differ from common.lid_topic");

  const core::PreprocessParams& p = preprocess;
  const int type = static_cast<int>(p.lidar_type);
  c.require(type >= 1 && type <= 4, "preprocess.lidar_type",
            "must be 1 (livox), 2 (velodyne), 3 (ouster) or 4 (generic)");
  c.require(p.scan_line >= 1 && p.scan_line <= 256, "preprocess.scan_line",
            "must be in [1, 256], got " + std::to_string(p.scan_line));
  c.non_negative(p.blind_m, "preprocess.blind");
  if (std::isfinite(p.blind_m) && p.blind_m >= estimator.det_range_m) {
    c.require(false, "preprocess.blind",
              "must be below mapping.det_range, else every point is dropped");
  }
  const int unit = static_cast<int>(p.timestamp_unit);
  c.require(unit >= 0 && unit <= 3, "preprocess.timestamp_unit",
            "must be 0 (s), 1 (ms), 2 (us) or 3 (ns)");
  c.in_range(p.scan_rate_hz, 0.1, 100.0, "preprocess.scan_rate");
  c.require(p.point_filter_num >= 1 && p.point_filter_num <= 1000, "preprocess.point_filter_num",
            "must be in [1, 1000], got " + std::to_string(p.point_filter_num));
  c.non_negative(p.voxel_size_m, "preprocess.voxel_size");
  c.positive(p.max_abs_coord_m, "preprocess.max_abs_coord");

  c.require(std::isfinite(fov.fov_degree) && fov.fov_degree > 0.0 && fov.fov_degree <= 360.0,
            "mapping.fov_degree", "must be in (0, 360], got " + Checker::num(fov.fov_degree));

  // Estimator keys: the estimator's own check names its first bad key; add ours around it.
  const double det = estimator.det_range_m;
  const double cube = estimator.cube_side_length_m;
  if (std::isfinite(det) && std::isfinite(cube) && det > 0 && !(cube > 3.0 * det)) {
    c.require(false, "mapping.cube_side_length",
              "must exceed 3 x mapping.det_range (" + Checker::num(3.0 * det) + "), got " +
                  Checker::num(cube));
  }
  const Eigen::Matrix3d& R = estimator.extrinsic.R_i_l;
  if (R.allFinite()) {
    const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
    const double d = R.determinant();
    c.require(orth < 1e-6 && std::abs(d - 1.0) < 1e-6, "mapping.extrinsic_R",
              "must be a rotation matrix (|R^T R - I| = " + Checker::num(orth) +
                  ", det = " + Checker::num(d) + ")");
  }
  c.require(estimator.extrinsic.t_i_l_m.allFinite() && estimator.extrinsic.t_i_l_m.norm() < 10.0,
            "mapping.extrinsic_T", "must be finite and shorter than 10 m");
  const std::string est = estimator.validate();
  if (!est.empty()) {
    const std::string key = est.substr(0, est.find(':'));
    if (!c.has(key)) errors.push_back(est);
  }

  const core::AccumulatorParams& a = accumulator;
  const double window_ms = static_cast<double>(a.window_ns) * kMsPerNs;
  c.require(a.window_ns >= 1'000'000 && a.window_ns <= 10'000'000'000LL, "accumulator.window_ms",
            "must be in [1, 10000] ms, got " + Checker::num(window_ms));
  c.require(a.whole_scan_min_span_ns > 0, "accumulator.whole_scan_min_span_ms", "must be > 0");
  c.require(a.max_gap_ns > 0 && a.max_gap_ns < a.window_ns, "accumulator.max_gap_ms",
            "must be in (0, accumulator.window_ms)");
  c.require(a.close_tolerance_ns >= 0 && a.close_tolerance_ns < a.window_ns,
            "accumulator.close_tolerance_ms", "must be in [0, accumulator.window_ms)");
  c.require(a.clock_jump_forward_ns > a.max_gap_ns, "accumulator.clock_jump_forward_ms",
            "must exceed accumulator.max_gap_ms");
  c.require(a.clock_jump_backward_ns > 0, "accumulator.clock_jump_backward_ms", "must be > 0");
  c.require(a.backward_confirm_packets >= 1 && a.backward_confirm_packets <= 100,
            "accumulator.backward_confirm_packets", "must be in [1, 100]");
  c.require(a.max_packet_span_ns > 0, "accumulator.max_packet_span_ms", "must be > 0");
  c.require(a.max_points_per_scan >= 1 && a.max_points_per_scan <= 100'000'000,
            "accumulator.max_points_per_scan", "must be in [1, 1e8]");
  c.in_range(a.short_fraction, 0.0, 1.0, "accumulator.short_fraction");

  c.require(sync.imu_lead_ns >= 0 && sync.imu_lead_ns < 1'000'000'000, "sync.imu_lead_ms",
            "must be in [0, 1000) ms");
  c.require(sync.imu_gap_ns > 0, "sync.imu_gap_ms", "must be > 0");
  c.require(sync.max_pending_scans >= 1 && sync.max_pending_scans <= 1000, "sync.max_pending_scans",
            "must be in [1, 1000]");
  c.require(sync.max_imu_buffer >= 16 && sync.max_imu_buffer <= 1'000'000, "sync.max_imu_buffer",
            "must be in [16, 1e6]");

  c.in_range(publish.path_rate_hz, 0.01, 1000.0, "publish.path_rate_hz");
  c.require(std::isfinite(publish.vel_filter_alpha) && publish.vel_filter_alpha > 0.0 &&
                publish.vel_filter_alpha <= 1.0,
            "publish.vel_filter_alpha", "must be in (0, 1] (1 = no filtering)");
  c.require(!publish.odom_frame.empty(), "publish.odom_frame", "must not be empty");
  c.require(!publish.body_frame.empty() && publish.body_frame != publish.odom_frame,
            "publish.body_frame", "must be non-empty and differ from publish.odom_frame");

  // The flight layer's own checks (one struct, one validation), each naming its key.
  for (std::string& problem : flight.problems()) errors.push_back(std::move(problem));

  c.require(pcd_save.interval == -1 || pcd_save.interval >= 1, "pcd_save.interval",
            "must be -1 (one file) or >= 1");
  return errors;
}

}  // namespace frlio::io
