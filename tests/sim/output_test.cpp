// Flight output: the bag reads back through frlio_io with the expected topics, types, CDR
// contents, receive-time order; PointCloud2 layout by hand; ground-truth files and config.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "io/bag/bag_reader.hpp"
#include "io/codec/cdr.hpp"
#include "io/files/csv.hpp"
#include "io/files/tum.hpp"
#include "sim/flight_output.hpp"

namespace frlio::sim {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("frlio_sim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

void check_bag(io::BagFormat format, bool point_cloud2) {
  FlightConfig c;
  c.trajectory = "figure8";
  c.duration_s = 3.0;
  c.faults.duplicate_probability = 0.02;
  FlightOutputOptions o;
  o.out_dir = temp_dir(point_cloud2 ? "pc2" : "custom");
  o.format = format;
  o.lidar_as_point_cloud2 = point_cloud2;
  const FlightOutputSummary s = write_flight(c, o);
  const SimulatedFlight mem = simulate(c);  // same seed: same messages
  EXPECT_EQ(s.imu_messages, mem.imu.size());
  EXPECT_EQ(s.lidar_messages, mem.lidar.size());
  EXPECT_EQ(s.mocap_messages, 300u);
  EXPECT_EQ(s.ground_truth_rows, 601u);  // 200 Hz including both ends

  auto reader = io::open_bag(o.out_dir);
  ASSERT_NE(reader, nullptr);
  std::map<std::string, std::string> types;
  for (const auto& t : reader->topics()) types[t.name] = t.type;
  EXPECT_EQ(types["/livox/lidar"],
            point_cloud2 ? "sensor_msgs/msg/PointCloud2" : "livox_ros_driver2/msg/CustomMsg");
  EXPECT_EQ(types["/livox/imu"], "sensor_msgs/msg/Imu");
  EXPECT_EQ(types["/mocap/pose"], "geometry_msgs/msg/PoseStamped");
  io::BagMessageView v;
  int64_t prev_log = 0;
  size_t imu_i = 0, lidar_i = 0, mocap_i = 0;
  while (reader->next(v)) {
    EXPECT_GE(v.log_time_ns, prev_log);
    prev_log = v.log_time_ns;
    if (v.topic->name == "/livox/imu") {
      io::msg::Imu m;
      ASSERT_TRUE(io::codec::decode_cdr(v.data, m).ok());
      ASSERT_LT(imu_i, mem.imu.size());
      EXPECT_EQ(m.header.stamp.to_ns(), mem.imu[imu_i].t_ns);
      EXPECT_EQ(m.linear_acceleration.z, mem.imu[imu_i].acc_raw.z());
      EXPECT_EQ(v.log_time_ns, mem.imu_receive_ns[imu_i]);
      EXPECT_EQ(m.header.frame_id, "livox_frame");
      ++imu_i;
    } else if (v.topic->name == "/livox/lidar") {
      const auto& pkt = mem.lidar[lidar_i];
      if (point_cloud2) {
        io::msg::PointCloud2 m;
        ASSERT_TRUE(io::codec::decode_cdr(v.data, m).ok());
        ASSERT_EQ(m.width, pkt.points.size());
        EXPECT_EQ(m.point_step, 26u);
        float x;
        double t;
        std::memcpy(&x, m.data.data() + 26 * 3, 4);
        std::memcpy(&t, m.data.data() + 26 * 3 + 18, 8);
        EXPECT_EQ(x, pkt.points[3].x_m);
        EXPECT_EQ(t, static_cast<double>(pkt.points[3].t_ns));
        EXPECT_EQ(m.data[26 * 3 + 17], pkt.points[3].line);
      } else {
        io::msg::CustomMsg m;
        ASSERT_TRUE(io::codec::decode_cdr(v.data, m).ok());
        EXPECT_EQ(m.header.stamp.to_ns(), static_cast<int64_t>(m.timebase));
        EXPECT_EQ(static_cast<int64_t>(m.timebase), pkt.stamp_ns);
        ASSERT_EQ(m.point_num, pkt.points.size());
        for (size_t i = 0; i < m.points.size(); i += 97) {
          EXPECT_EQ(static_cast<int64_t>(m.timebase + m.points[i].offset_time), pkt.points[i].t_ns);
          EXPECT_EQ(m.points[i].y, pkt.points[i].y_m);
          EXPECT_EQ(m.points[i].line, pkt.points[i].line);
          EXPECT_LT(m.points[i].offset_time, 10'000'000u);
        }
      }
      EXPECT_EQ(v.log_time_ns, mem.lidar_receive_ns[lidar_i]);
      ++lidar_i;
    } else if (v.topic->name == "/mocap/pose") {
      io::msg::PoseStamped m;
      ASSERT_TRUE(io::codec::decode_cdr(v.data, m).ok());
      EXPECT_EQ(m.pose.position.x, mem.mocap[mocap_i].p_w_m.x());
      ++mocap_i;
    }
  }
  EXPECT_EQ(imu_i, mem.imu.size());
  EXPECT_EQ(lidar_i, mem.lidar.size());
  EXPECT_EQ(mocap_i, mem.mocap.size());
  EXPECT_TRUE(reader->issues().empty());

  // Ground truth files.
  const auto poses = io::read_tum(o.out_dir + "/ground_truth_imu.tum");
  ASSERT_EQ(poses.size(), 601u);
  const TruthState x = mem.truth->at(poses[450].t_ns);
  EXPECT_LT((poses[450].p - x.p_w_i).norm(), 1e-12);
  EXPECT_EQ(poses[1].t_ns - poses[0].t_ns, 5'000'000);
  const io::CsvTable vel = io::read_csv(o.out_dir + "/ground_truth_velocity.csv");
  ASSERT_EQ(vel.rows(), 601u);
  EXPECT_NEAR(vel.column("v_i_x")[450], x.v_i.x(), 1e-12);
  EXPECT_NEAR(vel.column("omega_i_z")[450], x.omega_i.z(), 1e-12);
  EXPECT_NEAR(vel.column("v_w_y")[450], x.v_w.y(), 1e-12);
  std::ifstream cfg(o.out_dir + "/config.yaml");
  std::stringstream text;
  text << cfg.rdbuf();
  EXPECT_NE(text.str().find("lid_topic: \"/livox/lidar\""), std::string::npos);
  EXPECT_NE(text.str().find("extrinsic_T: [-0.011, -0.02329, 0.04412]"), std::string::npos);
  EXPECT_NE(text.str().find("acc_unit: g"), std::string::npos);
  EXPECT_TRUE(fs::exists(o.out_dir + "/sim_info.yaml"));
  fs::remove_all(o.out_dir);
}

TEST(SimOutput, McapBagWithCustomMsgReadsBack) {
  check_bag(io::BagFormat::kMcap, false);
}
TEST(SimOutput, Sqlite3BagWithPointCloud2ReadsBack) {
  check_bag(io::BagFormat::kSqlite3, true);
}

TEST(SimOutput, CustomMsgConversionByHand) {
  core::LidarPacket p;
  p.stamp_ns = 1'000'000'000'123;
  core::LidarPoint a;
  a.x_m = 1.5f;
  a.t_ns = p.stamp_ns + 5000;
  a.intensity = 300;  // clamped to the uint8 range
  a.line = 3;
  p.points.push_back(a);
  const io::msg::CustomMsg m = to_custom_msg(p);
  EXPECT_EQ(m.header.stamp.sec, 1000);
  EXPECT_EQ(m.header.stamp.nanosec, 123u);
  EXPECT_EQ(m.timebase, 1'000'000'000'123u);
  EXPECT_EQ(m.point_num, 1u);
  EXPECT_EQ(m.points[0].offset_time, 5000u);
  EXPECT_EQ(m.points[0].reflectivity, 255);
  EXPECT_EQ(m.points[0].line, 3);
  const io::msg::PointCloud2 pc = to_livox_point_cloud2(p);
  ASSERT_EQ(pc.fields.size(), 7u);
  EXPECT_EQ(pc.fields[6].name, "timestamp");
  EXPECT_EQ(pc.fields[6].offset, 18u);
  EXPECT_EQ(pc.fields[6].datatype, io::msg::PointField::kFloat64);
  EXPECT_EQ(pc.row_step, 26u);
  EXPECT_EQ(pc.data.size(), 26u);
}

TEST(SimOutput, RefusesANonEmptyDirectory) {
  const std::string dir = temp_dir("nonempty");
  fs::create_directories(dir);
  std::ofstream(dir + "/x") << "x";
  FlightConfig c;
  c.duration_s = 1.0;
  FlightOutputOptions o;
  o.out_dir = dir;
  EXPECT_THROW(write_flight(c, o), io::BagError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace frlio::sim
