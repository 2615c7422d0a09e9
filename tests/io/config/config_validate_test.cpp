// FrlioConfig::validate: every rule rejects its bad value and names the key.
#include "io/config/frlio_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace frlio::io {
namespace {

struct Rule {
  const char* key;  // expected prefix of the message
  std::function<void(FrlioConfig&)> break_it;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(ConfigValidate, DefaultsAreValid) {
  EXPECT_TRUE(FrlioConfig{}.validate().empty()) << joined(FrlioConfig{}.validate());
}

TEST(ConfigValidate, EveryRuleNamesItsKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Rule> rules = {
      {"common.lid_topic", [](FrlioConfig& c) { c.common.lid_topic.clear(); }},
      {"common.imu_topic", [](FrlioConfig& c) { c.common.imu_topic.clear(); }},
      {"common.imu_topic", [](FrlioConfig& c) { c.common.imu_topic = c.common.lid_topic; }},
      {"common.time_offset_lidar_to_imu",
       [](FrlioConfig& c) { c.estimator.time_offset_lidar_to_imu_s = 11; }},
      {"preprocess.lidar_type",
       [](FrlioConfig& c) { c.preprocess.lidar_type = static_cast<core::LidarType>(9); }},
      {"preprocess.scan_line", [](FrlioConfig& c) { c.preprocess.scan_line = 0; }},
      {"preprocess.blind", [](FrlioConfig& c) { c.preprocess.blind_m = -0.1; }},
      {"preprocess.blind", [nan](FrlioConfig& c) { c.preprocess.blind_m = nan; }},
      {"preprocess.blind", [](FrlioConfig& c) { c.preprocess.blind_m = c.estimator.det_range_m; }},
      {"preprocess.timestamp_unit",
       [](FrlioConfig& c) { c.preprocess.timestamp_unit = static_cast<core::TimestampUnit>(4); }},
      {"preprocess.scan_rate", [](FrlioConfig& c) { c.preprocess.scan_rate_hz = 0; }},
      {"preprocess.point_filter_num", [](FrlioConfig& c) { c.preprocess.point_filter_num = 0; }},
      {"preprocess.voxel_size", [](FrlioConfig& c) { c.preprocess.voxel_size_m = -1; }},
      {"preprocess.max_abs_coord", [](FrlioConfig& c) { c.preprocess.max_abs_coord_m = 0; }},
      {"mapping.fov_degree", [](FrlioConfig& c) { c.fov.fov_degree = 0; }},
      {"mapping.fov_degree", [](FrlioConfig& c) { c.fov.fov_degree = 361; }},
      {"mapping.cube_side_length",
       [](FrlioConfig& c) { c.estimator.cube_side_length_m = 3 * c.estimator.det_range_m; }},
      {"mapping.extrinsic_R", [](FrlioConfig& c) { c.estimator.extrinsic.R_i_l *= 1.01; }},
      {"mapping.extrinsic_R",
       [](FrlioConfig& c) { c.estimator.extrinsic.R_i_l(2, 2) = -1; }},  // reflection
      {"mapping.extrinsic_R", [nan](FrlioConfig& c) { c.estimator.extrinsic.R_i_l(0, 1) = nan; }},
      {"mapping.extrinsic_T", [](FrlioConfig& c) { c.estimator.extrinsic.t_i_l_m.x() = 20; }},
      {"mapping.acc_cov", [](FrlioConfig& c) { c.estimator.imu_noise.acc_cov = -1; }},
      {"init.standstill_velocity_sigma_m_s",
       [](FrlioConfig& c) { c.estimator.init.standstill.velocity_sigma_m_s = 0; }},
      {"init.standstill_max_gyro_change_rad_s",
       [nan](FrlioConfig& c) { c.estimator.init.standstill.max_gyro_change_rad_s = nan; }},
      {"init.standstill_max_acc_change_m_s2",
       [](FrlioConfig& c) { c.estimator.init.standstill.max_acc_change_m_s2 = -0.3; }},
      {"init.standstill_max_displacement_m",
       [](FrlioConfig& c) { c.estimator.init.standstill.max_displacement_m = 0; }},
      {"mapping.max_iteration", [](FrlioConfig& c) { c.estimator.max_iteration = -1; }},
      {"mapping.filter_size_surf", [](FrlioConfig& c) { c.estimator.filter_size_surf_m = 0; }},
      {"mapping.det_range", [](FrlioConfig& c) { c.estimator.det_range_m = -5; }},
      {"mapping.degeneracy_confirm_scans",
       [](FrlioConfig& c) { c.estimator.degeneracy_confirm_scans = 0; }},
      {"init.duration_s", [](FrlioConfig& c) { c.estimator.init.duration_s = 0; }},
      {"accumulator.window_ms", [](FrlioConfig& c) { c.accumulator.window_ns = 0; }},
      {"accumulator.whole_scan_min_span_ms",
       [](FrlioConfig& c) { c.accumulator.whole_scan_min_span_ns = 0; }},
      {"accumulator.max_gap_ms",
       [](FrlioConfig& c) { c.accumulator.max_gap_ns = c.accumulator.window_ns; }},
      {"accumulator.close_tolerance_ms",
       [](FrlioConfig& c) { c.accumulator.close_tolerance_ns = -1; }},
      {"accumulator.clock_jump_forward_ms",
       [](FrlioConfig& c) { c.accumulator.clock_jump_forward_ns = c.accumulator.max_gap_ns; }},
      {"accumulator.clock_jump_backward_ms",
       [](FrlioConfig& c) { c.accumulator.clock_jump_backward_ns = 0; }},
      {"accumulator.backward_confirm_packets",
       [](FrlioConfig& c) { c.accumulator.backward_confirm_packets = 0; }},
      {"accumulator.max_packet_span_ms",
       [](FrlioConfig& c) { c.accumulator.max_packet_span_ns = 0; }},
      {"accumulator.max_points_per_scan",
       [](FrlioConfig& c) { c.accumulator.max_points_per_scan = 0; }},
      {"accumulator.short_fraction", [](FrlioConfig& c) { c.accumulator.short_fraction = 1.5; }},
      {"sync.imu_lead_ms", [](FrlioConfig& c) { c.sync.imu_lead_ns = -1; }},
      {"sync.imu_gap_ms", [](FrlioConfig& c) { c.sync.imu_gap_ns = 0; }},
      {"sync.max_pending_scans", [](FrlioConfig& c) { c.sync.max_pending_scans = 0; }},
      {"sync.max_imu_buffer", [](FrlioConfig& c) { c.sync.max_imu_buffer = 1; }},
      {"publish.path_rate_hz", [](FrlioConfig& c) { c.publish.path_rate_hz = 0; }},
      {"publish.vel_filter_alpha", [](FrlioConfig& c) { c.publish.vel_filter_alpha = 0; }},
      {"publish.vel_filter_alpha", [](FrlioConfig& c) { c.publish.vel_filter_alpha = 1.5; }},
      {"publish.odom_frame", [](FrlioConfig& c) { c.publish.odom_frame.clear(); }},
      {"publish.body_frame", [](FrlioConfig& c) { c.publish.body_frame = c.publish.odom_frame; }},
      {"flight.chain_after_s", [](FrlioConfig& c) { c.flight.chain_after_s = 0; }},
      {"flight.alpha", [](FrlioConfig& c) { c.flight.alpha = 0; }},
      {"flight.imu_only_horizon_s", [](FrlioConfig& c) { c.flight.imu_only_horizon_s = -1; }},
      {"pcd_save.interval", [](FrlioConfig& c) { c.pcd_save.interval = 0; }},
  };
  for (const Rule& rule : rules) {
    FrlioConfig c;
    rule.break_it(c);
    const std::vector<std::string> errors = c.validate();
    ASSERT_FALSE(errors.empty()) << rule.key << " was not rejected";
    const std::string want = std::string(rule.key) + ":";
    const bool named = std::any_of(errors.begin(), errors.end(),
                                   [&](const std::string& e) { return e.rfind(want, 0) == 0; });
    EXPECT_TRUE(named) << "wanted " << want << " got:\n" << joined(errors);
  }
}

TEST(ConfigValidate, ReportsAllProblemsNotJustTheFirst) {
  FrlioConfig c;
  c.preprocess.scan_line = 0;
  c.flight.alpha = 2;
  c.sync.max_pending_scans = 0;
  EXPECT_EQ(c.validate().size(), 3u) << joined(c.validate());
}

TEST(ConfigValidate, CubeMessageGivesTheBound) {
  FrlioConfig c;
  c.estimator.det_range_m = 40;
  c.estimator.cube_side_length_m = 100;
  const auto e = c.validate();
  ASSERT_EQ(e.size(), 1u) << joined(e);
  EXPECT_EQ(e[0], "mapping.cube_side_length: must exceed 3 x mapping.det_range (120), got 100");
}

}  // namespace
}  // namespace frlio::io
