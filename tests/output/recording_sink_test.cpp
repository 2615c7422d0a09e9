// RecordingSink: files and the MCAP bag of a run, read back with our readers.
#include "output/recording_sink.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "flight/level_frame.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/point_cloud2_access.hpp"
#include "io/files/csv.hpp"
#include "io/files/tum.hpp"
#include "pipeline/lio_pipeline.hpp"

namespace frlio::output {
namespace {

flight::FlightOutput output_at(int k) {
  flight::FlightOutput o;
  o.t_ns = 1'000'000'000 + k * 5'000'000LL;
  o.p_w_i = o.p_w_i_raw = Eigen::Vector3d(0.01 * k, -0.02 * k, 1.0);
  o.q_w_i = o.q_w_i_raw =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ()));
  o.v_i = Eigen::Vector3d(2.0, -4.0, 0.1);
  o.omega_i = Eigen::Vector3d(0, 0, 0.2);
  o.pose_covariance = Eigen::Matrix<double, 6, 6>::Identity() * (1e-4 * (k + 1));
  o.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-3;
  o.pose_covariance(0, 3) = o.pose_covariance(3, 0) = 1e-6;
  o.health = flight::Health::kCorrected;
  return o;
}

TEST(Odometry, CovarianceRowMajorAndTwistInBody) {
  const flight::FlightOutput o = output_at(3);
  const io::msg::Odometry m = to_odometry(o, FrameNames{});
  EXPECT_EQ(m.header.frame_id, "odom");
  EXPECT_EQ(m.child_frame_id, "imu_link");
  EXPECT_EQ(m.header.stamp.to_ns(), o.t_ns);
  EXPECT_DOUBLE_EQ(m.pose.covariance[0 * 6 + 3], 1e-6);
  EXPECT_DOUBLE_EQ(m.pose.covariance[3 * 6 + 0], 1e-6);
  EXPECT_DOUBLE_EQ(m.pose.covariance[5 * 6 + 5], 4e-4);
  EXPECT_DOUBLE_EQ(m.twist.twist.linear.y, -4.0);
  EXPECT_DOUBLE_EQ(m.twist.twist.angular.z, 0.2);
  EXPECT_DOUBLE_EQ(m.pose.pose.orientation.w, o.q_w_i.w());
}

TEST(RecordingSink, WritesFilesAndABagThatReadsBack) {
  const std::string dir = ::testing::TempDir() + "/frlio_recording_sink";
  std::filesystem::remove_all(dir);
  RecordingSink sink(RecordingOptions{});
  std::vector<runtime::PathPose> path;
  for (int k = 0; k < 100; ++k) {
    const flight::FlightOutput o = output_at(k);
    sink.on_odometry(o, 0);
    if (k % 20 == 0) {
      path.push_back(runtime::PathPose{o.t_ns, o.p_w_i, o.q_w_i});
      sink.on_path(path);
    }
  }
  sink.write(dir);

  const auto tum = io::read_tum(dir + "/odometry.tum");
  ASSERT_EQ(tum.size(), 100u);
  EXPECT_EQ(tum[7].t_ns, output_at(7).t_ns);
  EXPECT_NEAR((tum[7].p - output_at(7).p_w_i).norm(), 0.0, 1e-9);
  const io::CsvTable csv = io::read_csv(dir + "/odometry.csv");
  ASSERT_EQ(csv.rows(), 100u);

  auto reader = io::open_bag(dir + "/bag");
  std::map<std::string, int> counts;
  io::BagMessageView view;
  int odom_index = 0;
  while (reader->next(view)) {
    ++counts[view.topic->name];
    if (view.topic->name == "/odom") {
      io::msg::Odometry m;
      ASSERT_TRUE(io::codec::decode_cdr(view.data, m).ok());
      const io::msg::Odometry expected = to_odometry(output_at(odom_index), FrameNames{});
      EXPECT_EQ(m, expected);
      EXPECT_EQ(view.log_time_ns, expected.header.stamp.to_ns());
      ++odom_index;
    } else if (view.topic->name == "/path") {
      io::msg::Path p;
      ASSERT_TRUE(io::codec::decode_cdr(view.data, p).ok());
      EXPECT_EQ(static_cast<int>(p.poses.size()), counts["/path"]);  // grows by one per message
    }
  }
  EXPECT_TRUE(reader->issues().empty());
  EXPECT_EQ(counts["/odom"], 100);
  EXPECT_EQ(counts["/tf"], 100);
  EXPECT_EQ(counts["/path"], 5);
  EXPECT_EQ(reader->message_definition("nav_msgs/msg/Odometry").empty(), false);
}

// The registered cloud of a scan, recorded and read back from the bag, in the frame asked for.
std::vector<Eigen::Vector3f> recorded_cloud(bool level, const Eigen::Vector3d& g_w,
                                            const std::vector<Eigen::Vector3f>& points_w) {
  const std::string dir = ::testing::TempDir() + "/frlio_recording_sink_cloud";
  std::filesystem::remove_all(dir);
  RecordingOptions options;
  options.level_clouds = level;
  RecordingSink sink(options);
  pipeline::ScanOutput scan;
  scan.result.status = core::ScanStatus::kOk;
  scan.result.state.t_ns = 2'000'000'000;
  scan.result.state.g_w = g_w;
  scan.result.registered_points_w = points_w;
  sink.on_odometry(output_at(0), 0);
  sink.on_scan(scan);
  sink.write(dir);
  auto reader = io::open_bag(dir + "/bag");
  io::BagMessageView view;
  std::vector<Eigen::Vector3f> out;
  while (reader->next(view)) {
    if (view.topic->name != "/cloud_registered") continue;
    io::msg::PointCloud2 cloud;
    EXPECT_TRUE(io::codec::decode_cdr(view.data, cloud).ok());
    const io::codec::PointCloud2View v(cloud);
    EXPECT_TRUE(v.ok());
    for (std::size_t i = 0; i < v.size(); ++i) out.emplace_back(v.x(i), v.y(i), v.z(i));
  }
  return out;
}

TEST(RecordingSink, CloudsFollowTheOdometrysLevelledFrame) {
  const Eigen::Vector3d g =
      Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 0, 0)) * Eigen::Vector3d(0, 0, -9.81);
  const std::vector<Eigen::Vector3f> points = {{5, 0, 0}, {0, 5, 1}, {-2, 3, -1}};
  const Eigen::Matrix3f W = flight::level_rotation(g).cast<float>();
  const std::vector<Eigen::Vector3f> levelled = recorded_cloud(true, g, points);
  const std::vector<Eigen::Vector3f> map = recorded_cloud(false, g, points);
  ASSERT_EQ(levelled.size(), points.size());
  ASSERT_EQ(map.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR((map[i] - points[i]).norm(), 0.0f, 1e-6f);
    EXPECT_NEAR((levelled[i] - W * points[i]).norm(), 0.0f, 1e-5f);
  }
  EXPECT_GT((levelled[1] - points[1]).norm(), 0.05f);  // 20 mrad at 5 m
}

}  // namespace
}  // namespace frlio::output
