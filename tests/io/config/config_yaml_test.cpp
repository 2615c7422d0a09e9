// YAML loading: shipped configs, round trip, FAST-LIO layouts, unknown keys, type and syntax
// errors.
#include "io/config/config_yaml.hpp"
#include "io/config/default_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace frlio::io {
namespace {

bool any_starts_with(const std::vector<std::string>& v, const std::string& prefix) {
  return std::any_of(v.begin(), v.end(),
                     [&](const std::string& s) { return s.rfind(prefix, 0) == 0; });
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(ConfigYaml, DefaultMid360ConfigLoadsCleanly) {
  const ConfigLoadResult r =
      load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/mid360.yaml");
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  const FrlioConfig& c = r.config;
  EXPECT_EQ(c.common.lid_topic, "/livox/lidar");
  EXPECT_EQ(c.preprocess.lidar_type, core::LidarType::kLivox);
  EXPECT_EQ(c.preprocess.scan_line, 4);
  EXPECT_DOUBLE_EQ(c.preprocess.blind_m, 0.4);
  EXPECT_EQ(c.estimator.extrinsic.t_i_l_m, Eigen::Vector3d(-0.011, -0.02329, 0.04412));
  EXPECT_TRUE(c.estimator.extrinsic.R_i_l.isIdentity());
  EXPECT_DOUBLE_EQ(c.estimator.det_range_m, 40.0);
  EXPECT_DOUBLE_EQ(c.estimator.cube_side_length_m, 200.0);
  EXPECT_EQ(c.accumulator.window_ns, 100'000'000);
  EXPECT_EQ(c.accumulator.max_gap_ns, 5'000'000);
  EXPECT_EQ(c.estimator.init.acc_unit, core::AccelerationUnit::kAuto);
  EXPECT_EQ(c.publish.mode, PublishMode::kImuRate);
  EXPECT_EQ(c.flight.propagation, PropagationMode::kIntegrated);
}

TEST(ConfigYaml, BuiltInDefaultIsTheMid360File) {
  const ConfigLoadResult built_in = load_default_config();
  ASSERT_TRUE(built_in.ok()) << joined(built_in.errors);
  EXPECT_TRUE(built_in.warnings.empty()) << joined(built_in.warnings);
  const ConfigLoadResult file =
      load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/mid360.yaml");
  EXPECT_EQ(to_yaml(built_in.config), to_yaml(file.config));
}

TEST(ConfigYaml, Velodyne16ConfigLoadsCleanly) {
  const ConfigLoadResult r =
      load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/velodyne16.yaml");
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  EXPECT_EQ(r.config.preprocess.lidar_type, core::LidarType::kVelodyne);
  EXPECT_EQ(r.config.preprocess.timestamp_unit, core::TimestampUnit::kSecond);
  EXPECT_EQ(r.config.accumulator.mode, core::AccumulationMode::kPassThrough);
  EXPECT_EQ(r.config.estimator.init.acc_unit, core::AccelerationUnit::kMetersPerSecond2);
  EXPECT_EQ(r.config.publish.mode, PublishMode::kScanRate);
}

TEST(ConfigYaml, RoundTripPreservesEveryField) {
  FrlioConfig c;
  c.common.lid_topic = "/a \"quoted\" topic";
  c.common.imu_topic = "/imu\t\n\x01\\x";  // control characters and a backslash
  c.common.time_sync_en = true;
  c.preprocess.lidar_type = core::LidarType::kOuster;
  c.preprocess.scan_line = 64;
  c.preprocess.blind_m = 0.123456789012345;
  c.preprocess.timestamp_unit = core::TimestampUnit::kMicrosecond;
  c.preprocess.point_filter_num = 3;
  c.preprocess.voxel_size_m = 0.1;
  c.preprocess.voxel_mode = core::VoxelMode::kCentroid;
  c.estimator.imu_noise.acc_cov = 0.3;
  c.estimator.imu_noise.continuous_time = true;
  c.estimator.extrinsic.t_i_l_m = {0.1, -0.2, 0.3};
  c.estimator.extrinsic.R_i_l =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.estimator.extrinsic.estimate_online = true;
  c.estimator.max_iteration = 5;
  c.estimator.det_range_m = 30;
  c.estimator.cube_side_length_m = 95;
  c.estimator.time_offset_lidar_to_imu_s = -0.0125;
  c.estimator.init.acc_unit = core::AccelerationUnit::kG;
  c.estimator.init.gravity_align = false;
  c.estimator.initial_cov.b_a_var = 2e-3;
  c.estimator.max_imu_buffer = 999;
  c.fov.fov_degree = 70.4;
  c.accumulator.mode = core::AccumulationMode::kWindow;
  c.accumulator.window_ns = 50'000'000;
  c.accumulator.max_gap_ns = 1'234'567;
  c.accumulator.backward_confirm_packets = 5;
  c.sync.imu_gap_ns = 20'000'000;
  c.sync.drop_short_scans = true;
  c.publish.mode = PublishMode::kScanRate;
  c.publish.vel_filter_alpha = 0.1;
  c.flight.propagation = PropagationMode::kSingleStep;
  c.flight.imu_only_horizon_s = 2.5;
  c.pcd_save.interval = 10;
  c.extra["flight.blend_time_s"] = "0.08";
  ASSERT_TRUE(c.validate().empty()) << joined(c.validate());

  const std::string text = to_yaml(c);
  const ConfigLoadResult r = load_config_string(text);
  ASSERT_TRUE(r.ok()) << joined(r.errors) << text;
  const FrlioConfig& d = r.config;
  EXPECT_EQ(to_yaml(d), text);
  EXPECT_EQ(d.common.lid_topic, c.common.lid_topic);
  EXPECT_EQ(d.common.imu_topic, c.common.imu_topic);
  EXPECT_EQ(d.preprocess.blind_m, c.preprocess.blind_m);  // exact: shortest round-trip printing
  EXPECT_EQ(d.preprocess.voxel_mode, core::VoxelMode::kCentroid);
  EXPECT_EQ(d.estimator.extrinsic.R_i_l, c.estimator.extrinsic.R_i_l);
  EXPECT_EQ(d.estimator.extrinsic.t_i_l_m, c.estimator.extrinsic.t_i_l_m);
  EXPECT_EQ(d.estimator.time_offset_lidar_to_imu_s, -0.0125);
  EXPECT_EQ(d.estimator.max_imu_buffer, 999u);
  EXPECT_EQ(d.accumulator.max_gap_ns, 1'234'567);
  EXPECT_EQ(d.sync.imu_gap_ns, 20'000'000);
  EXPECT_EQ(d.flight.propagation, PropagationMode::kSingleStep);
  EXPECT_EQ(d.extra.at("flight.blend_time_s"), "0.08");
  EXPECT_EQ(d.pcd_save.interval, 10);
}

TEST(ConfigYaml, DefaultsRoundTripAndEmptyDocumentGivesDefaults) {
  const ConfigLoadResult empty = load_config_string("");
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(to_yaml(empty.config), to_yaml(FrlioConfig{}));
  const ConfigLoadResult r = load_config_string(to_yaml(FrlioConfig{}));
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  EXPECT_EQ(to_yaml(r.config), to_yaml(FrlioConfig{}));
}

TEST(ConfigYaml, UnknownKeysWarnWithLineAndAreNotFatal) {
  const ConfigLoadResult r = load_config_string(
      "common:\n"
      "  lid_topic: /x\n"
      "  lid_topik: /typo\n"
      "mapping:\n"
      "  det_range: 30\n"
      "  filter_size_surff: 0.2\n"
      "publish:\n"
      "  blend_ms: 80\n"
      "flight:\n"
      "  horizon_mode: strict\n"
      "colour: blue\n");
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  ASSERT_EQ(r.warnings.size(), 5u) << joined(r.warnings);
  EXPECT_TRUE(any_starts_with(r.warnings, "common.lid_topik (line 3): unknown key"))
      << joined(r.warnings);
  EXPECT_TRUE(any_starts_with(r.warnings, "mapping.filter_size_surff (line 6): unknown key"));
  EXPECT_TRUE(any_starts_with(r.warnings, "colour (line 11): unknown key"));
  EXPECT_TRUE(any_starts_with(r.warnings, "publish.blend_ms (line 8): unknown key, kept"));
  EXPECT_EQ(r.config.extra.at("publish.blend_ms"), "80");
  EXPECT_EQ(r.config.extra.at("flight.horizon_mode"), "strict");
  EXPECT_EQ(r.config.common.lid_topic, "/x");
  EXPECT_DOUBLE_EQ(r.config.estimator.det_range_m, 30.0);
}

TEST(ConfigYaml, TypeErrorsNameKeyLineAndValue) {
  const ConfigLoadResult r = load_config_string(
      "preprocess:\n"
      "  blind: abc\n"
      "  scan_line: 4.5\n"
      "  lidar_type: lidarX\n"
      "mapping:\n"
      "  extrinsic_T: [1, 2]\n"
      "  extrinsic_R: [1, 0, 0, 0, 1, 0, 0, 0, nope]\n"
      "  extrinsic_est_en: maybe\n"
      "  acc_cov: .nan\n"
      "init:\n"
      "  acc_unit: furlongs\n"
      "common: [1, 2]\n");
  EXPECT_FALSE(r.ok());
  const auto& e = r.errors;
  EXPECT_TRUE(any_starts_with(e, "preprocess.blind (line 2): cannot read 'abc' as a number"))
      << joined(e);
  EXPECT_TRUE(any_starts_with(e, "preprocess.scan_line (line 3): cannot read '4.5' as an integer"));
  EXPECT_TRUE(any_starts_with(e, "preprocess.lidar_type (line 4): unknown value 'lidarX'"));
  EXPECT_TRUE(any_starts_with(e, "mapping.extrinsic_T (line 6): expected a list of 3 numbers"));
  EXPECT_TRUE(any_starts_with(e, "mapping.extrinsic_R (line 7): element 8 is not a finite number"));
  EXPECT_TRUE(
      any_starts_with(e, "mapping.extrinsic_est_en (line 8): cannot read 'maybe' as a boolean"));
  EXPECT_TRUE(any_starts_with(e, "mapping.acc_cov (line 9): must be finite"));
  EXPECT_TRUE(any_starts_with(
      e, "init.acc_unit (line 11): unknown value 'furlongs' (expected auto, g, m/s2)"));
  EXPECT_TRUE(any_starts_with(e, "common (line 12): expected a mapping of keys"));
}

TEST(ConfigYaml, SyntaxErrorNamesSourceAndLine) {
  const ConfigLoadResult r = load_config_string("common:\n  lid_topic: [unclosed\n", "bad.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(any_starts_with(r.errors, "bad.yaml: YAML syntax error at line")) << joined(r.errors);
  const ConfigLoadResult s = load_config_string("- just\n- a list\n", "list.yaml");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(any_starts_with(s.errors, "list.yaml: top level must be a mapping"))
      << joined(s.errors);
}

TEST(ConfigYaml, MissingFileIsAnErrorNamingThePath) {
  const ConfigLoadResult r = load_config_file("/nonexistent/dir/cfg.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0], "/nonexistent/dir/cfg.yaml: cannot open config file");
}

TEST(ConfigYaml, AcceptsFastLioRos2LayoutAndRootLaunchParameters) {
  const ConfigLoadResult r = load_config_string(
      "/**:\n"
      "  ros__parameters:\n"
      "    feature_extract_enable: false\n"
      "    point_filter_num: 4\n"
      "    max_iteration: 4\n"
      "    filter_size_surf: 0.3\n"
      "    filter_size_map: 0.4\n"
      "    cube_side_length: 1000.0\n"
      "    runtime_pos_log_enable: false\n"
      "    map_file_path: ./test.pcd\n"
      "    common:\n"
      "      lid_topic: /velodyne_points\n"
      "      imu_topic: /imu/data\n"
      "    preprocess:\n"
      "      lidar_type: 2\n"
      "      scan_line: 32\n"
      "      timestamp_unit: 2\n"
      "    mapping:\n"
      "      det_range: 100.0\n");
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  EXPECT_EQ(r.config.preprocess.point_filter_num, 4);
  EXPECT_EQ(r.config.estimator.max_iteration, 4);
  EXPECT_DOUBLE_EQ(r.config.estimator.filter_size_surf_m, 0.3);
  EXPECT_DOUBLE_EQ(r.config.estimator.cube_side_length_m, 1000.0);
  EXPECT_EQ(r.config.preprocess.lidar_type, core::LidarType::kVelodyne);
  EXPECT_EQ(r.config.preprocess.timestamp_unit, core::TimestampUnit::kMicrosecond);
  EXPECT_EQ(r.config.common.lid_topic, "/velodyne_points");
}

TEST(ConfigYaml, FeatureExtractionRequestWarns) {
  const ConfigLoadResult r = load_config_string("feature_extract_enable: true\n");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(any_starts_with(r.warnings, "feature_extract_enable: LOAM feature extraction"));
}

TEST(ConfigYaml, EnumsByNameOrNumber) {
  ConfigLoadResult r = load_config_string("preprocess: {lidar_type: ouster, timestamp_unit: ms}\n");
  ASSERT_TRUE(r.ok()) << joined(r.errors);
  EXPECT_EQ(r.config.preprocess.lidar_type, core::LidarType::kOuster);
  EXPECT_EQ(r.config.preprocess.timestamp_unit, core::TimestampUnit::kMillisecond);
  r = load_config_string("preprocess: {lidar_type: 7}\n");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(any_starts_with(r.errors, "preprocess.lidar_type: must be 1 (livox)"))
      << joined(r.errors);
}

TEST(ConfigYaml, ValidationErrorsRejectTheConfig) {
  const ConfigLoadResult r = load_config_string(
      "preprocess:\n  blind: -1\nmapping:\n  cube_side_length: 100\n", "cfg.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(any_starts_with(r.errors, "cfg.yaml: preprocess.blind: must be a finite number >= 0"))
      << joined(r.errors);
  EXPECT_TRUE(any_starts_with(r.errors, "cfg.yaml: mapping.cube_side_length: must exceed 3 x"));
}

}  // namespace
}  // namespace frlio::io
