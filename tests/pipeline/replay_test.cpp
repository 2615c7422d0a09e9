// End to end on simulated flights: in-memory through LioPipeline (accuracy vs ground truth), and a
// rosbag2 bag written from the simulator through run_replay (files, determinism).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <Eigen/Geometry>

#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/config/config_yaml.hpp"
#include "io/files/csv.hpp"
#include "io/files/tum.hpp"
#include "pipeline/config_bridge.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "pipeline/replay.hpp"
#include "sim/flight.hpp"
#include "sim_feed.hpp"

namespace frlio::pipeline {
namespace {

io::FrlioConfig mid360_config() {
  const io::ConfigLoadResult r =
      io::load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/mid360.yaml");
  EXPECT_TRUE(r.ok());
  return r.config;
}

sim::SimulatedFlight fly(const std::string& trajectory, double duration_s, uint64_t seed) {
  sim::FlightConfig c;
  c.trajectory = trajectory;
  c.duration_s = duration_s;
  c.seed = seed;
  // Rotor vibration runs through the sim's static phase; the default init (mid360.yaml: acc std
  // ratio 0.05) rightly calls that motion, so these pipeline tests fly without it.
  c.imu.vibration = false;
  return sim::simulate(c);
}

struct Pose {
  int64_t t_ns;
  Eigen::Vector3d p;
};

/// Feeds a flight in receive order; returns the corrected positions.
std::vector<Pose> run_in_memory(const sim::SimulatedFlight& f, LioPipeline& pl, int64_t& ok_scans) {
  std::vector<Pose> poses;
  ok_scans = 0;
  pl.set_scan_observer([&](const ScanOutput& o) {
    if (o.result.status == core::ScanStatus::kOk || o.result.status == core::ScanStatus::kDegraded)
      ++ok_scans;
    if (core::has_state(o.result.status))
      poses.push_back({o.result.state.t_ns, o.result.state.p_w_i});
  });
  size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool take_imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    if (take_imu) {
      pl.add_imu(f.imu[i++]);
    } else {
      pl.add_lidar(f.lidar[l++]);
    }
  }
  pl.finish();
  return poses;
}

/// Rigid alignment (no scale) of estimated to true positions; RMSE of the residuals, m.
double ate_rmse(const std::vector<Pose>& est, const sim::GroundTruth& truth) {
  Eigen::Matrix3Xd a(3, est.size()), b(3, est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = est[k].p;
    b.col(static_cast<Eigen::Index>(k)) = truth.at(est[k].t_ns).p_w_i;
  }
  const Eigen::Matrix4d T = Eigen::umeyama(a, b, false);
  const Eigen::Matrix3Xd aligned =
      (T.topLeftCorner<3, 3>() * a).colwise() + T.topRightCorner<3, 1>();
  return std::sqrt((aligned - b).colwise().squaredNorm().mean());
}

TEST(PipelineEndToEnd, SimulatedFigureEightInMemoryTracksGroundTruth) {
  const sim::SimulatedFlight f = fly("figure8", 10.0, 3);
  LioPipeline pl(pipeline_params(mid360_config()));
  int64_t ok = 0;
  const std::vector<Pose> poses = run_in_memory(f, pl, ok);
  const PipelineStats& s = pl.stats();
  // 100 Hz packets → 10 Hz scans by time window; a 10 s flight gives ~100 scans.
  EXPECT_GE(pl.accumulator_stats().scans_out, 95);
  EXPECT_EQ(pl.accumulator_stats().gaps, 0);
  EXPECT_GE(s.scans_processed, 95);
  ASSERT_GT(poses.size(), 50u);
  // After the 1 s init and the map-building scan every scan should update.
  EXPECT_GE(ok, s.scans_processed - 15) << "ok " << ok << " of " << s.scans_processed;
  const double rmse = ate_rmse(poses, *f.truth);
  std::printf("figure8 10 s in memory: %lld scans, %lld updated, ATE RMSE %.4f m\n",
              static_cast<long long>(s.scans_processed), static_cast<long long>(ok), rmse);
  EXPECT_LT(rmse, 0.10) << "ATE RMSE " << rmse << " m";
  RecordProperty("ate_rmse_m", std::to_string(rmse));
}

// The world frame is levelled at init from the mean specific force, so it starts tilted by the
// accelerometer bias over g (a few mrad); that tilt must stay, not grow. When map insertion
// skipped a wall's noisy points on one side of a voxel face only, each wall's map points moved
// towards its voxel's interior: the map rotated towards the voxel grid, and with it the pose
// (this flight: roll / pitch error 3.1 / 3.1 -> 9.9 / 9.3 mrad in 30 s; every arena flight looked
// at ended at 2-3x its init tilt).
TEST(PipelineEndToEnd, AttitudeKeepsItsInitLevellingTiltOverAFlight) {
  const sim::SimulatedFlight f = fly("figure8", 30.0, 1);
  LioPipeline pl(pipeline_params(mid360_config()));
  std::vector<std::pair<int64_t, Eigen::Vector3d>> tilt;  // world-frame rotation error, roll/pitch
  pl.set_scan_observer([&](const ScanOutput& o) {
    if (o.result.status != core::ScanStatus::kOk && o.result.status != core::ScanStatus::kDegraded)
      return;
    const Eigen::Matrix3d E =
        o.result.state.R_w_i * f.truth->at(o.result.state.t_ns).R_w_i.transpose();
    const Eigen::AngleAxisd aa(E);
    tilt.emplace_back(o.result.state.t_ns, aa.angle() * aa.axis());
  });
  test::feed_in_receive_order(f, pl);
  ASSERT_GT(tilt.size(), 250u);
  const Eigen::Vector2d first = tilt.front().second.head<2>();
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  int n_last = 0;
  for (const auto& [t_ns, e] : tilt) {
    if (t_ns >= tilt.back().first - 10'000'000'000) {
      last += e.head<2>();
      ++n_last;
    }
  }
  last /= n_last;
  std::printf("tilt at the first update %.2f %.2f mrad, over the last 10 s %.2f %.2f mrad\n",
              1e3 * first.x(), 1e3 * first.y(), 1e3 * last.x(), 1e3 * last.y());
  EXPECT_GT(first.norm(), 1e-3);  // the flight's accelerometer bias does tilt the levelling
  EXPECT_LT((last - first).norm(), 2.5e-3) << "the attitude tilted away from its init levelling";
}

void write_sim_bag(const sim::SimulatedFlight& f, const std::string& dir) {
  io::BagWriteOptions opt;
  opt.format = io::BagFormat::kSqlite3;
  auto w = io::create_bag(dir, opt);
  const std::string lidar_type = "livox_ros_driver2/msg/CustomMsg";
  const std::string imu_type = "sensor_msgs/msg/Imu";
  w->add_topic({"/livox/lidar", lidar_type, "cdr", "", "", 0},
               io::codec::ros2msg_schema(lidar_type).value());
  w->add_topic({"/livox/imu", imu_type, "cdr", "", "", 0},
               io::codec::ros2msg_schema(imu_type).value());
  std::vector<uint8_t> bytes;
  size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool take_imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    if (take_imu) {
      const core::ImuSample& s = f.imu[i];
      io::msg::Imu m;
      m.header.stamp = io::msg::Time::from_ns(s.t_ns);
      m.header.frame_id = "livox_frame";
      m.angular_velocity = {s.gyro_rad_s.x(), s.gyro_rad_s.y(), s.gyro_rad_s.z()};
      m.linear_acceleration = {s.acc_raw.x(), s.acc_raw.y(), s.acc_raw.z()};
      io::codec::encode_cdr(m, bytes);
      w->write("/livox/imu", f.imu_receive_ns[i++], bytes);
    } else {
      const core::LidarPacket& p = f.lidar[l];
      io::msg::CustomMsg m;
      m.header.stamp = io::msg::Time::from_ns(p.stamp_ns);
      m.header.frame_id = "livox_frame";
      m.timebase = static_cast<uint64_t>(p.stamp_ns);
      for (const core::LidarPoint& q : p.points) {
        io::msg::CustomPoint c;
        c.offset_time = static_cast<uint32_t>(q.t_ns - p.stamp_ns);
        c.x = q.x_m;
        c.y = q.y_m;
        c.z = q.z_m;
        c.reflectivity = static_cast<uint8_t>(std::clamp(q.intensity, 0.0f, 255.0f));
        c.tag = q.tag;
        c.line = q.line;
        m.points.push_back(c);
      }
      m.point_num = static_cast<uint32_t>(m.points.size());
      io::codec::encode_cdr(m, bytes);
      w->write("/livox/lidar", f.lidar_receive_ns[l++], bytes);
    }
  }
  w->close();
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PipelineEndToEnd, ReplayOfSimulatedBagWritesFilesAndIsDeterministic) {
  const sim::SimulatedFlight f = fly("hover", 6.0, 5);
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("frlio_replay_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const std::string bag = (root / "bag").string();
  write_sim_bag(f, bag);

  ReplayOptions opt;
  opt.bag_path = bag;
  opt.config = mid360_config();
  opt.out_dir = (root / "out1").string();
  double last_fraction = -1;
  opt.progress = [&](double fraction, int64_t) {
    EXPECT_GE(fraction, last_fraction);
    last_fraction = fraction;
  };
  const ReplaySummary a = run_replay(opt);
  std::printf("%s", format_summary(a).c_str());  // the numbers docs/results/core-input.md quotes
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);
  EXPECT_EQ(a.lidar_type, "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(a.source.decode_failures, 0);
  EXPECT_EQ(a.source.lidar_messages, static_cast<int64_t>(f.lidar.size()));
  EXPECT_EQ(a.source.imu_messages, static_cast<int64_t>(f.imu.size()));
  EXPECT_GE(a.scans, 55);
  EXPECT_EQ(a.failures, 0);
  EXPECT_GT(a.map_points, 1000);
  EXPECT_GT(a.realtime_factor, 0.0);
  const auto poses = io::read_tum((root / "out1" / "trajectory.tum").string());
  EXPECT_EQ(static_cast<int64_t>(poses.size()), a.poses_written);
  const io::CsvTable csv = io::read_csv((root / "out1" / "scans.csv").string());
  EXPECT_EQ(static_cast<int64_t>(csv.rows()), a.scans);
  EXPECT_TRUE(csv.has("deskew_ms"));
  EXPECT_TRUE(csv.has("min_eig_position"));
  EXPECT_TRUE(std::filesystem::exists(root / "out1" / "map.pcd"));
  const io::ConfigLoadResult echoed =
      io::load_config_file((root / "out1" / "config.yaml").string());
  EXPECT_TRUE(echoed.ok() && echoed.warnings.empty());
  EXPECT_NE(format_summary(a).find("real-time factor"), std::string::npos);

  // Hovering: the trajectory stays within a few cm of the truth's motion.
  std::vector<Pose> est;
  for (const auto& p : poses) est.push_back({p.t_ns, p.p});
  EXPECT_LT(ate_rmse(est, *f.truth), 0.05);

  opt.out_dir = (root / "out2").string();
  opt.progress = nullptr;
  const ReplaySummary b = run_replay(opt);
  EXPECT_EQ(b.scans, a.scans);
  EXPECT_EQ(slurp(root / "out1" / "trajectory.tum"), slurp(root / "out2" / "trajectory.tum"));
  EXPECT_EQ(slurp(root / "out1" / "map.pcd"), slurp(root / "out2" / "map.pcd"));
  std::filesystem::remove_all(root);
}

TEST(PipelineEndToEnd, ReplayNamesAMissingTopic) {
  const sim::SimulatedFlight f = fly("hover", 3.0, 1);
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("frlio_replay_topic_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  write_sim_bag(f, (root / "bag").string());
  ReplayOptions opt;
  opt.bag_path = (root / "bag").string();
  opt.config = mid360_config();
  opt.config.common.lid_topic = "/velodyne_points";
  opt.out_dir = (root / "out").string();
  try {
    (void)run_replay(opt);
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'/velodyne_points' (common.lid_topic) not in the bag"), std::string::npos)
        << what;
    EXPECT_NE(what.find("/livox/lidar [livox_ros_driver2/msg/CustomMsg]"), std::string::npos)
        << what;
  }
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace frlio::pipeline
