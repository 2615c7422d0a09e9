// Flight output: message conversion, receive-time ordering across topics, bag and files.
#include "sim/flight_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/files/csv.hpp"
#include "io/files/file_error.hpp"
#include "io/files/tum.hpp"

namespace frlio::sim {
namespace {

constexpr const char* kLidarTopic = "/livox/lidar";
constexpr const char* kImuTopic = "/livox/imu";
constexpr const char* kMocapTopic = "/mocap/pose";

struct Pending {
  int64_t receive_ns;
  uint64_t seq;  // tie-break: generation order
  std::string topic;
  std::vector<uint8_t> bytes;
  bool operator>(const Pending& o) const {
    return receive_ns != o.receive_ns ? receive_ns > o.receive_ns : seq > o.seq;
  }
};

std::string definition_of(const std::string& type) {
  const auto def = io::codec::ros2msg_schema(type);
  if (!def) throw std::logic_error("no message definition for " + type);
  return *def;
}

template <class T>
void put(std::vector<uint8_t>& data, size_t offset, T value) {
  std::memcpy(data.data() + offset, &value, sizeof(T));
}

std::string vec3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(12);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

std::string mat3(const Eigen::Matrix3d& m) {
  std::ostringstream s;
  s.precision(12);
  s << "[";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) s << m(r, c) << (r == 2 && c == 2 ? "" : ", ");
  }
  s << "]";
  return s.str();
}

std::string windows(const std::vector<TimeWindow>& ws) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < ws.size(); ++i) {
    s << (i ? ", " : "") << "[" << ws[i].start_s << ", " << ws[i].length_s << "]";
  }
  s << "]";
  return s.str();
}

}  // namespace

io::msg::CustomMsg to_custom_msg(const core::LidarPacket& packet) {
  io::msg::CustomMsg m;
  m.header.stamp = io::msg::Time::from_ns(packet.stamp_ns);
  m.header.frame_id = kLivoxFrame;
  m.timebase = static_cast<uint64_t>(packet.stamp_ns);
  m.point_num = static_cast<uint32_t>(packet.points.size());
  m.points.reserve(packet.points.size());
  for (const auto& p : packet.points) {
    io::msg::CustomPoint c;
    c.offset_time = static_cast<uint32_t>(p.t_ns - packet.stamp_ns);
    c.x = p.x_m;
    c.y = p.y_m;
    c.z = p.z_m;
    c.reflectivity = static_cast<uint8_t>(std::clamp(p.intensity, 0.0f, 255.0f));
    c.tag = p.tag;
    c.line = p.line;
    m.points.push_back(c);
  }
  return m;
}

io::msg::PointCloud2 to_livox_point_cloud2(const core::LidarPacket& packet) {
  using F = io::msg::PointField;
  io::msg::PointCloud2 m;
  m.header.stamp = io::msg::Time::from_ns(packet.stamp_ns);
  m.header.frame_id = kLivoxFrame;
  m.height = 1;
  m.width = static_cast<uint32_t>(packet.points.size());
  m.fields = {F{"x", 0, F::kFloat32, 1},         F{"y", 4, F::kFloat32, 1},
              F{"z", 8, F::kFloat32, 1},         F{"intensity", 12, F::kFloat32, 1},
              F{"tag", 16, F::kUint8, 1},        F{"line", 17, F::kUint8, 1},
              F{"timestamp", 18, F::kFloat64, 1}};
  m.is_bigendian = false;
  m.point_step = 26;
  m.row_step = m.point_step * m.width;
  m.is_dense = true;
  m.data.assign(static_cast<size_t>(m.row_step), 0);
  for (size_t i = 0; i < packet.points.size(); ++i) {
    const auto& p = packet.points[i];
    const size_t o = i * 26;
    put(m.data, o + 0, p.x_m);
    put(m.data, o + 4, p.y_m);
    put(m.data, o + 8, p.z_m);
    put(m.data, o + 12, p.intensity);
    put(m.data, o + 16, p.tag);
    put(m.data, o + 17, p.line);
    put(m.data, o + 18, static_cast<double>(p.t_ns));
  }
  return m;
}

io::msg::Imu to_imu_msg(const core::ImuSample& s) {
  io::msg::Imu m;
  m.header.stamp = io::msg::Time::from_ns(s.t_ns);
  m.header.frame_id = kLivoxFrame;
  m.angular_velocity = {s.gyro_rad_s.x(), s.gyro_rad_s.y(), s.gyro_rad_s.z()};
  m.linear_acceleration = {s.acc_raw.x(), s.acc_raw.y(), s.acc_raw.z()};
  return m;
}

io::msg::PoseStamped to_pose_msg(const MocapSample& s) {
  io::msg::PoseStamped m;
  m.header.stamp = io::msg::Time::from_ns(s.t_ns);
  m.header.frame_id = "mocap";
  m.pose.position = {s.p_w_m.x(), s.p_w_m.y(), s.p_w_m.z()};
  m.pose.orientation = {s.q_w_m.x(), s.q_w_m.y(), s.q_w_m.z(), s.q_w_m.w()};
  return m;
}

std::string sensor_config_yaml(const FlightConfig& c, bool lidar_as_point_cloud2) {
  const ImuModelConfig& imu = c.imu;
  const double dt = 1.0 / imu.rate_hz;
  // Per-sample variances of the simulated noise (FAST-LIO's *_cov are used per sample).
  auto var = [&](double density) { return density * density / dt; };
  std::ostringstream y;
  y.precision(10);
  y << "# Sensor description of a simulated flight (frlio sim). FAST-LIO keys.\n"
    << "common:\n"
    << "  lid_topic: \"" << kLidarTopic << "\"\n"
    << "  imu_topic: \"" << kImuTopic << "\"\n"
    << "  time_sync_en: false\n"
    << "  time_offset_lidar_to_imu: 0.0\n"
    << "preprocess:\n"
    << "  lidar_type: "
    << (lidar_as_point_cloud2
            ? "4  # generic: Livox driver PointCloud2 (point_step 26, timestamp ns)\n"
            : "1  # livox: livox_ros_driver2/CustomMsg\n")
    << "  scan_line: 4\n"
    << "  blind: 0.5\n"
    << "  timestamp_unit: 3  # ns\n"
    << "mapping:\n"
    << "  acc_cov: " << var(imu.acc_noise_density) << "\n"
    << "  gyr_cov: " << var(imu.gyro_noise_density) << "\n"
    << "  b_acc_cov: " << imu.acc_bias_random_walk * imu.acc_bias_random_walk * dt << "\n"
    << "  b_gyr_cov: " << imu.gyro_bias_random_walk * imu.gyro_bias_random_walk * dt << "\n"
    << "  fov_degree: 360\n"
    << "  det_range: " << c.lidar.max_range_m << "\n"
    << "  extrinsic_est_en: false\n"
    << "  extrinsic_T: " << vec3(c.lidar.t_i_l_m) << "\n"
    << "  extrinsic_R: " << mat3(c.lidar.R_i_l) << "\n"
    << "init:\n"
    << "  acc_unit: " << (imu.acc_in_g ? "g" : "m/s2") << "\n";
  return y.str();
}

std::string sim_info_yaml(const FlightConfig& c) {
  std::ostringstream y;
  y.precision(10);
  const ImuModelConfig& i = c.imu;
  y << "# frlio sim: everything that defines this flight (docs/sim.md explains each model).\n"
    << "scene: " << c.scene << "\n"
    << "trajectory: " << c.trajectory << "\n"
    << "duration_s: " << c.duration_s << "\n"
    << "seed: " << c.seed << "\n"
    << "start_time_ns: " << c.start_time_ns << "\n"
    << "frames:\n"
    << "  world: \"z up, gravity (0, 0, -9.80665) m/s^2; mocap frame = world\"\n"
    << "  T_i_l: {t: " << vec3(c.lidar.t_i_l_m) << ", R: " << mat3(c.lidar.R_i_l) << "}\n"
    << "  T_i_m: {t: " << vec3(c.mocap.t_i_m_m) << ", R: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
    << "lidar:\n"
    << "  topic: " << kLidarTopic << "\n"
    << "  message_rate_hz: " << c.lidar_message_rate_hz << "\n"
    << "  points_per_second: " << c.lidar.points_per_second << "\n"
    << "  elevation_deg: [" << c.lidar.elevation_min_deg << ", " << c.lidar.elevation_max_deg
    << "]\n"
    << "  range_m: [" << c.lidar.min_range_m << ", " << c.lidar.max_range_m << "]\n"
    << "  range_bright_m: " << c.lidar.max_range_bright_m << "\n"
    << "  range_noise_sigma_m: " << (c.lidar_noise ? c.lidar.range_noise_sigma_m : 0.0) << "\n"
    << "  max_incidence_deg: " << c.lidar.max_incidence_deg << "\n"
    << "imu:\n"
    << "  topic: " << kImuTopic << "\n"
    << "  rate_hz: " << i.rate_hz << "\n"
    << "  acc_unit: " << (i.acc_in_g ? "g" : "m/s2") << "\n"
    << "  noise: " << (i.noise ? "true" : "false") << "\n"
    << "  jitter_sigma_s: " << i.jitter_sigma_s << "\n"
    << "  gyro_noise_density: " << i.gyro_noise_density << "  # rad/s/sqrt(Hz)\n"
    << "  acc_noise_density: " << i.acc_noise_density << "  # m/s^2/sqrt(Hz)\n"
    << "  gyro_bias_random_walk: " << i.gyro_bias_random_walk << "  # rad/s^2/sqrt(Hz)\n"
    << "  acc_bias_random_walk: " << i.acc_bias_random_walk << "  # m/s^3/sqrt(Hz)\n"
    << "  gyro_turn_on_bias_sigma: " << i.gyro_turn_on_bias_sigma << "\n"
    << "  acc_turn_on_bias_sigma: " << i.acc_turn_on_bias_sigma << "\n"
    << "  vibration: " << (i.vibration ? "true" : "false") << "\n"
    << "  vibration_acc_m_s2: " << i.vibration_acc_m_s2 << "\n"
    << "  vibration_gyro_rad_s: " << i.vibration_gyro_rad_s << "\n"
    << "  rotor_hz: [" << i.rotor_hz[0] << ", " << i.rotor_hz[1] << ", " << i.rotor_hz[2] << ", "
    << i.rotor_hz[3] << "]\n"
    << "mocap:\n"
    << "  topic: " << kMocapTopic << "\n"
    << "  rate_hz: " << c.mocap.rate_hz << "\n"
    << "  position_sigma_m: " << (c.mocap.noise ? c.mocap.position_sigma_m : 0.0) << "\n"
    << "  rotation_sigma_rad: " << (c.mocap.noise ? c.mocap.rotation_sigma_rad : 0.0) << "\n"
    << "faults:\n"
    << "  lidar_dropouts: " << windows(c.faults.lidar_dropouts) << "  # [start_s, length_s]\n"
    << "  imu_gaps: " << windows(c.faults.imu_gaps) << "\n"
    << "  lidar_clock_offset_s: " << c.faults.lidar_clock_offset_s << "\n"
    << "  duplicate_probability: " << c.faults.duplicate_probability << "\n"
    << "  reorder_probability: " << c.faults.reorder_probability << "\n"
    << "ground_truth:\n"
    << "  imu_pose: ground_truth_imu.tum  # t x y z qx qy qz qw of T_w_i\n"
    << "  velocity: ground_truth_velocity.csv  # t, v_i, omega_i, v_w\n";
  return y.str();
}

FlightOutputSummary write_flight(const FlightConfig& config, const FlightOutputOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("write_flight: out_dir is empty");
  if (!(options.ground_truth_rate_hz > 0 && options.ground_truth_rate_hz <= 10000)) {
    throw std::invalid_argument("write_flight: ground_truth_rate_hz must be in (0, 10000]");
  }
  FlightGenerator gen(config);  // validates before anything is created on disk
  io::BagWriteOptions bag_options;
  bag_options.format = options.format;
  bag_options.distro = options.distro;
  std::unique_ptr<io::BagWriter> bag = io::create_bag(options.out_dir, bag_options);

  const std::string lidar_type = options.lidar_as_point_cloud2 ? "sensor_msgs/msg/PointCloud2"
                                                               : "livox_ros_driver2/msg/CustomMsg";
  auto declare = [&](const std::string& name, const std::string& type) {
    io::TopicInfo t;
    t.name = name;
    t.type = type;
    bag->add_topic(t, definition_of(type));
  };
  declare(kLidarTopic, lidar_type);
  declare(kImuTopic, "sensor_msgs/msg/Imu");
  declare(kMocapTopic, "geometry_msgs/msg/PoseStamped");

  const std::string dir = options.out_dir;
  io::TumWriter gt_pose(dir + "/ground_truth_imu.tum");
  io::CsvWriter gt_vel(dir + "/ground_truth_velocity.csv",
                       {"t", "v_i_x", "v_i_y", "v_i_z", "omega_i_x", "omega_i_y", "omega_i_z",
                        "v_w_x", "v_w_y", "v_w_z"});

  FlightOutputSummary summary;
  summary.bag_dir = dir;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> pending;
  uint64_t seq = 0;
  auto flush_before = [&](int64_t limit_ns) {
    while (!pending.empty() && pending.top().receive_ns < limit_ns) {
      const Pending& p = pending.top();
      bag->write(p.topic, p.receive_ns, p.bytes);
      pending.pop();
    }
  };

  const GroundTruth& truth = gen.truth();
  const int64_t gt_period = std::llround(1e9 / options.ground_truth_rate_hz);
  const int64_t end_ns = config.start_time_ns + std::llround(config.duration_s * 1e9);
  int64_t gt_next = config.start_time_ns;
  // Ground-truth rows at gt_period from the start through the end time inclusive.
  auto write_truth_before = [&](int64_t limit_ns) {
    for (; gt_next < limit_ns && gt_next <= end_ns; gt_next += gt_period) {
      const TruthState s = truth.at(gt_next);
      gt_pose.write(gt_next, s.p_w_i, s.q_w_i());
      const double t = static_cast<double>(gt_next / 1'000'000'000) +
                       static_cast<double>(gt_next % 1'000'000'000) * 1e-9;
      gt_vel.write_row({t, s.v_i.x(), s.v_i.y(), s.v_i.z(), s.omega_i.x(), s.omega_i.y(),
                        s.omega_i.z(), s.v_w.x(), s.v_w.y(), s.v_w.z()});
      ++summary.ground_truth_rows;
    }
  };
  SimStep step;
  int64_t n = 0;
  while (gen.next(step)) {
    for (const auto& r : step.imu) {
      pending.push({r.receive_ns, seq++, kImuTopic, io::codec::encode_cdr(to_imu_msg(r.msg))});
      ++summary.imu_messages;
    }
    for (const auto& r : step.lidar) {
      std::vector<uint8_t> bytes = options.lidar_as_point_cloud2
                                       ? io::codec::encode_cdr(to_livox_point_cloud2(r.msg.packet))
                                       : io::codec::encode_cdr(to_custom_msg(r.msg.packet));
      pending.push({r.receive_ns, seq++, kLidarTopic, std::move(bytes)});
      ++summary.lidar_messages;
      summary.lidar_points += r.msg.packet.points.size();
    }
    for (const auto& r : step.mocap) {
      pending.push({r.receive_ns, seq++, kMocapTopic, io::codec::encode_cdr(to_pose_msg(r.msg))});
      ++summary.mocap_messages;
    }
    // Everything generated later is received after step_start − 2 ms (IMU jitter bound).
    flush_before(step.step_start_ns - 10'000'000);
    write_truth_before(step.step_start_ns + 10'000'000);
    if (options.progress && ++n % 100 == 0) options.progress(gen.progress());
  }
  flush_before(INT64_MAX);
  write_truth_before(INT64_MAX);
  bag->close();
  gt_pose.close();
  gt_vel.close();
  auto write_text = [&](const std::string& name, const std::string& text) {
    std::ofstream f(dir + "/" + name, std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw io::FileError(dir + "/" + name + ": cannot write");
  };
  write_text("config.yaml", sensor_config_yaml(config, options.lidar_as_point_cloud2));
  write_text("sim_info.yaml", sim_info_yaml(config));
  if (options.progress) options.progress(1.0);
  return summary;
}

}  // namespace frlio::sim
