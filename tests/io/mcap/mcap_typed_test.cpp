// Typed round trip of real CDR messages (io-codec encoders and schema texts) through MCAP, and the
// cross-check with the reference TypeScript reader (@mcap/core) and ROS 2 CDR decoder
// (@foxglove/rosmsg2-serialization) in tests/io/mcap_js/verify.mjs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "mcap_test_util.hpp"

namespace frlio::io::test {
namespace {

msg::Imu make_imu(int i) {
  msg::Imu m;
  m.header.stamp = msg::Time::from_ns(1'700'000'000'000'000'000 + int64_t{i} * 5'000'000);
  m.header.frame_id = "livox_frame";
  m.orientation = {0.1 * i, -0.2, 0.3, 0.9};
  for (int k = 0; k < 9; ++k) {
    m.orientation_covariance[k] = k == 0 ? -1.0 : 0.0;
    m.angular_velocity_covariance[k] = 1e-4 * (k + 1);
    m.linear_acceleration_covariance[k] = 1.0 / 3.0 + k;
  }
  m.angular_velocity = {0.01 * i, -0.02, 1e-9};
  m.linear_acceleration = {0.001, -0.98765432101234, 9.80665 + i};
  return m;
}

msg::Odometry make_odom(int i) {
  msg::Odometry m;
  m.header.stamp = msg::Time::from_ns(1'700'000'000'000'000'000 + int64_t{i} * 10'000'000);
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position = {1.5 * i, -2.25, 3.125};
  m.pose.pose.orientation = {0.0, 0.0, 0.38268343236508984, 0.9238795325112867};
  for (int k = 0; k < 36; ++k) {
    m.pose.covariance[k] = (k % 7 == 0) ? 0.01 * (i + 1) : 0.0;
    m.twist.covariance[k] = k * 0.5;
  }
  m.twist.twist.linear = {0.5, 0.25 * i, -0.125};
  m.twist.twist.angular = {-0.01, 0.02, 0.03 * i};
  return m;
}

msg::CustomMsg make_livox(int i, int points) {
  msg::CustomMsg m;
  m.header.stamp = msg::Time::from_ns(1'700'000'000'000'000'000 + int64_t{i} * 100'000'000);
  m.header.frame_id = "livox_frame";
  m.timebase = 1'700'000'000'000'000'000ull + static_cast<uint64_t>(i) * 100'000'000ull;
  m.lidar_id = 3;
  m.rsvd = {7, 8, 9};
  for (int k = 0; k < points; ++k) {
    msg::CustomPoint p;
    p.offset_time = static_cast<uint32_t>(k * 5000);
    p.x = 0.25f * static_cast<float>(k);  // exactly representable: compared with ===
    p.y = -0.5f * static_cast<float>(i);
    p.z = 1.0f + 0.125f * static_cast<float>(k % 8);
    p.reflectivity = static_cast<uint8_t>(k % 256);
    p.tag = static_cast<uint8_t>(0x10 | (k % 3));
    p.line = static_cast<uint8_t>(k % 4);
    m.points.push_back(p);
  }
  m.point_num = static_cast<uint32_t>(m.points.size());
  return m;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <size_t N>
std::string arr(const std::array<double, N>& a) {
  std::string s = "[";
  for (size_t k = 0; k < N; ++k) {
    if (k > 0) s += ',';
    s += num(a[k]);
  }
  return s + "]";
}
std::string vec(const msg::Vector3& v) {
  return "[" + num(v.x) + "," + num(v.y) + "," + num(v.z) + "]";
}
std::string stamp(const msg::Header& h) {
  return "\"sec\":" + std::to_string(h.stamp.sec) +
         ",\"nanosec\":" + std::to_string(h.stamp.nanosec) + ",\"frame_id\":\"" + h.frame_id + "\"";
}

std::string json(const msg::Imu& m) {
  return "{" + stamp(m.header) + ",\"orientation\":[" + num(m.orientation.x) + "," +
         num(m.orientation.y) + "," + num(m.orientation.z) + "," + num(m.orientation.w) +
         "],\"orientation_covariance\":" + arr(m.orientation_covariance) +
         ",\"angular_velocity\":" + vec(m.angular_velocity) +
         ",\"angular_velocity_covariance\":" + arr(m.angular_velocity_covariance) +
         ",\"linear_acceleration\":" + vec(m.linear_acceleration) +
         ",\"linear_acceleration_covariance\":" + arr(m.linear_acceleration_covariance) + "}";
}
std::string json(const msg::Odometry& m) {
  const auto& p = m.pose.pose;
  return "{" + stamp(m.header) + ",\"child_frame_id\":\"" + m.child_frame_id + "\",\"position\":[" +
         num(p.position.x) + "," + num(p.position.y) + "," + num(p.position.z) +
         "],\"orientation\":[" + num(p.orientation.x) + "," + num(p.orientation.y) + "," +
         num(p.orientation.z) + "," + num(p.orientation.w) +
         "],\"pose_covariance\":" + arr(m.pose.covariance) +
         ",\"linear\":" + vec(m.twist.twist.linear) + ",\"angular\":" + vec(m.twist.twist.angular) +
         ",\"twist_covariance\":" + arr(m.twist.covariance) + "}";
}
std::string json(const msg::CustomMsg& m) {
  std::string s = "{" + stamp(m.header) + ",\"timebase\":\"" + std::to_string(m.timebase) +
                  "\",\"point_num\":" + std::to_string(m.point_num) +
                  ",\"lidar_id\":" + std::to_string(m.lidar_id) + ",\"rsvd\":[" +
                  std::to_string(m.rsvd[0]) + "," + std::to_string(m.rsvd[1]) + "," +
                  std::to_string(m.rsvd[2]) + "],\"points\":[";
  for (size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    if (k > 0) s += ',';
    s += "[" + std::to_string(p.offset_time) + "," + num(p.x) + "," + num(p.y) + "," + num(p.z) +
         "," + std::to_string(p.reflectivity) + "," + std::to_string(p.tag) + "," +
         std::to_string(p.line) + "]";
  }
  return s + "]}";
}

struct Written {
  std::string topic;
  int64_t log_time_ns;
  std::vector<uint8_t> cdr;
  std::string json;
};

/// Writes an MCAP of IMU (200 Hz), Odometry and CustomMsg topics; returns what went in.
std::vector<Written> write_typed(const std::string& path, const McapWriteOptions& wo) {
  McapWriter w(path, wo);
  const auto add = [&](const std::string& topic, const char* type) {
    TopicInfo t = make_topic(topic, type);
    const auto schema = codec::ros2msg_schema(type);
    if (!schema) throw std::runtime_error(std::string("no schema for ") + type);
    w.add_topic(t, *schema);
  };
  add("/livox/imu", "sensor_msgs/msg/Imu");
  add("/odom", "nav_msgs/msg/Odometry");
  add("/livox/lidar", "livox_ros_driver2/msg/CustomMsg");
  std::vector<Written> out;
  for (int i = 0; i < 40; ++i) {
    const auto imu = make_imu(i);
    out.push_back(
        {"/livox/imu", imu.header.stamp.to_ns() + 1000, codec::encode_cdr(imu), json(imu)});
    if (i % 4 == 0) {
      const auto odom = make_odom(i);
      out.push_back(
          {"/odom", odom.header.stamp.to_ns() + 2000, codec::encode_cdr(odom), json(odom)});
    }
    if (i % 10 == 0) {
      const auto lidar = make_livox(i, 50 + i);
      out.push_back({"/livox/lidar", lidar.header.stamp.to_ns() + 3000, codec::encode_cdr(lidar),
                     json(lidar)});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Written& a, const Written& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  for (const auto& m : out) w.write(m.topic, m.log_time_ns, m.cdr);
  w.add_metadata("rosbag2",
                 {{"serialized_metadata", "rosbag2_bagfile_information:\n  version: 9\n"}});
  w.close();
  return out;
}

TEST(McapTyped, CdrMessagesRoundTripWithSchemas) {
  TempDir dir;
  for (BagCompression c : {BagCompression::kZstd, BagCompression::kLz4, BagCompression::kNone}) {
    McapWriteOptions wo;
    wo.compression = c;
    wo.chunk_size_bytes = 8 * 1024;
    const std::string path = dir.file("typed.mcap");
    const auto written = write_typed(path, wo);
    auto r = McapReader::open(path);
    EXPECT_TRUE(r->issues().empty());
    EXPECT_EQ(r->message_definition("nav_msgs/msg/Odometry"),
              *codec::ros2msg_schema("nav_msgs/msg/Odometry"));
    BagMessageView v;
    size_t i = 0;
    while (r->next(v)) {
      ASSERT_LT(i, written.size());
      EXPECT_EQ(v.topic->name, written[i].topic);
      EXPECT_EQ(v.log_time_ns, written[i].log_time_ns);
      if (v.topic->type == "sensor_msgs/msg/Imu") {
        msg::Imu m;
        ASSERT_TRUE(codec::decode_cdr(v.data, m).ok());
        EXPECT_EQ(json(m), written[i].json);
      } else if (v.topic->type == "nav_msgs/msg/Odometry") {
        msg::Odometry m;
        ASSERT_TRUE(codec::decode_cdr(v.data, m).ok());
        EXPECT_EQ(json(m), written[i].json);
      } else {
        msg::CustomMsg m;
        ASSERT_TRUE(codec::decode_cdr(v.data, m).ok());
        EXPECT_EQ(json(m), written[i].json);
      }
      ++i;
    }
    EXPECT_EQ(i, written.size());
  }
}

void write_expected(const std::string& path, const std::vector<Written>& written) {
  std::ofstream f(path);
  f << "[\n";
  for (size_t i = 0; i < written.size(); ++i) {
    f << (i ? ",\n" : "") << "{\"topic\":\"" << written[i].topic << "\",\"log_time\":\""
      << written[i].log_time_ns << "\",\"msg\":" << written[i].json << "}";
  }
  f << "\n]\n";
}

std::pair<int, std::string> run_verify(const std::filesystem::path& js, const std::string& mcap,
                                       const std::string& expected, const TempDir& dir) {
  const std::string log = dir.file("verify.log");
  const std::string cmd =
      "node " + (js / "verify.mjs").string() + " " + mcap + " " + expected + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream lf(log);
  std::stringstream out;
  out << lf.rdbuf();
  return {rc, out.str()};
}

bool command_exists(const std::string& cmd) {
  return std::system(("command -v " + cmd + " > /dev/null 2>&1").c_str()) == 0;
}

TEST(McapInterop, ReferenceTypeScriptReaderDecodesOurFiles) {
  const std::filesystem::path js = std::filesystem::path(FRLIO_SOURCE_DIR) / "tests/io/mcap_js";
  if (!command_exists("node")) GTEST_SKIP() << "node not installed";
  if (!std::filesystem::exists(js / "node_modules/@mcap/core") ||
      !std::filesystem::exists(js / "node_modules/@foxglove/rosmsg2-serialization")) {
    GTEST_SKIP() << "run `npm install` in " << js << " (scripts/setup.sh does)";
  }
  TempDir dir;
  struct Case {
    const char* name;
    BagCompression compression;
    uint64_t chunk;
  };
  for (const Case& c :
       {Case{"zstd", BagCompression::kZstd, 8 * 1024}, Case{"lz4", BagCompression::kLz4, 8 * 1024},
        Case{"none", BagCompression::kNone, 8 * 1024},
        Case{"unchunked", BagCompression::kNone, 0}}) {
    McapWriteOptions wo;
    wo.compression = c.compression;
    wo.chunk_size_bytes = c.chunk;
    const std::string mcap = dir.file(std::string(c.name) + ".mcap");
    const auto written = write_typed(mcap, wo);
    const std::string expected = dir.file(std::string(c.name) + ".json");
    write_expected(expected, written);
    const auto [rc, out] = run_verify(js, mcap, expected, dir);
    EXPECT_EQ(rc, 0) << c.name << ":\n" << out;
    EXPECT_NE(out.find("OK"), std::string::npos) << out;
    if (c.compression == BagCompression::kZstd) {
      // Negative control: one changed field must make the checker fail.
      auto wrong = written;
      const auto at = wrong.front().json.find("livox_frame");
      ASSERT_NE(at, std::string::npos);
      wrong.front().json.replace(at, 11, "other_frame");
      const std::string bad = dir.file("bad.json");
      write_expected(bad, wrong);
      const auto [bad_rc, bad_out] = run_verify(js, mcap, bad, dir);
      EXPECT_NE(bad_rc, 0) << bad_out;
      EXPECT_NE(bad_out.find("frame_id"), std::string::npos) << bad_out;
    }
  }
}

}  // namespace
}  // namespace frlio::io::test
