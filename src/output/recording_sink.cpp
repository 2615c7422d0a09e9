// RecordingSink: in-memory recording and the writers.
#include "output/recording_sink.hpp"

#include <algorithm>
#include <filesystem>

#include "flight/level_frame.hpp"
#include "io/bag/bag_writer.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/message_definitions.hpp"
#include "io/files/csv.hpp"
#include "io/files/tum.hpp"
#include "io/rosbag2/bag_metadata.hpp"
#include "runtime/flight_runtime.hpp"
#include "runtime/scan_outputs.hpp"

namespace frlio::output {

RecordingSink::RecordingSink(const RecordingOptions& options)
    : options_(options), wall_origin_ns_(runtime::wall_now_ns()) {
  // Allocated and touched up front; longer runs add chunks without copying what is recorded.
  odometry_.reserve(options.expected_outputs);
  odometry_wall_ns_.reserve(options.expected_outputs);
}

void RecordingSink::on_odometry(const flight::FlightOutput& out, int64_t /*arrival_wall_ns*/) {
  odometry_.push_back(out);
  odometry_wall_ns_.push_back(runtime::wall_now_ns() - wall_origin_ns_);
}

void RecordingSink::on_path(const std::vector<runtime::PathPose>& poses) {
  if (poses.empty()) return;
  path_poses_.push_back(poses.back());  // the appended pose; messages are rebuilt at write()
}

void RecordingSink::on_scan(const pipeline::ScanOutput& scan) {
  if (!runtime::scan_has_state(scan)) return;
  scan_states_.push_back(scan.result.state);
  if (!options_.record_clouds) return;
  Cloud cloud;
  cloud.t_ns = scan.result.state.t_ns;
  const auto& pts = scan.result.registered_points_w;
  const std::size_t stride = std::max<std::size_t>(1, options_.cloud_stride);
  const Eigen::Matrix3f W = (options_.level_clouds ? flight::level_rotation(scan.result.state.g_w)
                                                   : Eigen::Matrix3d::Identity())
                                .cast<float>();
  cloud.points_w.reserve(pts.size() / stride + 1);
  for (std::size_t k = 0; k < pts.size(); k += stride) cloud.points_w.push_back(W * pts[k]);
  clouds_.push_back(std::move(cloud));
}

void RecordingSink::write(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  // IMU-rate (or scan-rate) odometry as TUM and CSV.
  {
    io::TumWriter tum(dir + "/odometry.tum");
    for (std::size_t k = 0; k < odometry_.size(); ++k)
      tum.write(odometry_[k].t_ns, odometry_[k].p_w_i, odometry_[k].q_w_i);
    tum.close();
  }
  {
    std::vector<std::string> columns = {"t_ns",
                                        "x",
                                        "y",
                                        "z",
                                        "qx",
                                        "qy",
                                        "qz",
                                        "qw",
                                        "vx",
                                        "vy",
                                        "vz",
                                        "wx",
                                        "wy",
                                        "wz",
                                        "vx_raw",
                                        "vy_raw",
                                        "vz_raw",
                                        "wx_raw",
                                        "wy_raw",
                                        "wz_raw",
                                        "vwx_raw",
                                        "vwy_raw",
                                        "vwz_raw",
                                        "var_x",
                                        "var_y",
                                        "var_z",
                                        "var_rx",
                                        "var_ry",
                                        "var_rz",
                                        "var_vx",
                                        "var_vy",
                                        "var_vz",
                                        "var_wx",
                                        "var_wy",
                                        "var_wz",
                                        "health",
                                        "correction_age_s",
                                        "reset_counter",
                                        "x_raw",
                                        "y_raw",
                                        "z_raw",
                                        "qx_raw",
                                        "qy_raw",
                                        "qz_raw",
                                        "qw_raw",
                                        "ax_raw",
                                        "ay_raw",
                                        "az_raw"};
    if (options_.wall_times) columns.push_back("recv_t");  // wall time only means something live
    io::CsvWriter csv(dir + "/odometry.csv", columns);
    std::vector<double> row;
    for (std::size_t k = 0; k < odometry_.size(); ++k) {
      const auto& o = odometry_[k];
      const auto& pc = o.pose_covariance;
      const auto& tc = o.twist_covariance;
      row = {static_cast<double>(o.t_ns),
             o.p_w_i.x(),
             o.p_w_i.y(),
             o.p_w_i.z(),
             o.q_w_i.x(),
             o.q_w_i.y(),
             o.q_w_i.z(),
             o.q_w_i.w(),
             o.v_i.x(),
             o.v_i.y(),
             o.v_i.z(),
             o.omega_i.x(),
             o.omega_i.y(),
             o.omega_i.z(),
             o.v_i_raw.x(),
             o.v_i_raw.y(),
             o.v_i_raw.z(),
             o.omega_i_raw.x(),
             o.omega_i_raw.y(),
             o.omega_i_raw.z(),
             o.v_w_raw.x(),
             o.v_w_raw.y(),
             o.v_w_raw.z(),
             pc(0, 0),
             pc(1, 1),
             pc(2, 2),
             pc(3, 3),
             pc(4, 4),
             pc(5, 5),
             tc(0, 0),
             tc(1, 1),
             tc(2, 2),
             tc(3, 3),
             tc(4, 4),
             tc(5, 5),
             static_cast<double>(o.health),
             o.correction_age_s,
             static_cast<double>(o.reset_counter),
             o.p_w_i_raw.x(),
             o.p_w_i_raw.y(),
             o.p_w_i_raw.z(),
             o.q_w_i_raw.x(),
             o.q_w_i_raw.y(),
             o.q_w_i_raw.z(),
             o.q_w_i_raw.w(),
             o.a_i_raw.x(),
             o.a_i_raw.y(),
             o.a_i_raw.z()};
      if (options_.wall_times) row.push_back(odometry_wall_ns_[k] * 1e-9);
      csv.write_row(row);
    }
    csv.close();
  }
  {
    io::TumWriter tum(dir + "/scans.tum");
    for (const auto& x : scan_states_) tum.write(x.t_ns, x.p_w_i, Eigen::Quaterniond(x.R_w_i));
    tum.close();
  }

  // The output bag, messages in time order.
  io::BagWriteOptions bag_options;
  bag_options.format = io::BagFormat::kMcap;
  const std::string bag_dir = dir + "/bag";
  std::filesystem::remove_all(bag_dir);
  std::unique_ptr<io::BagWriter> bag = io::create_bag(bag_dir, bag_options);
  const std::string qos = io::rosbag2::default_offered_qos_profiles();
  auto add = [&](const std::string& topic, const std::string& type) {
    io::TopicInfo t;
    t.name = topic;
    t.type = type;
    t.offered_qos_profiles = qos;
    bag->add_topic(t, io::codec::ros2msg_schema(type).value_or(""));
  };
  add("/odom", "nav_msgs/msg/Odometry");
  add("/tf", "tf2_msgs/msg/TFMessage");
  add("/path", "nav_msgs/msg/Path");
  if (options_.record_clouds) add("/cloud_registered", "sensor_msgs/msg/PointCloud2");

  enum class Kind { kOdom, kPath, kCloud };
  struct Event {
    int64_t t_ns;
    Kind kind;
    std::size_t index;
  };
  std::vector<Event> events;
  events.reserve(odometry_.size() + path_poses_.size() + clouds_.size());
  for (std::size_t k = 0; k < odometry_.size(); ++k)
    events.push_back({odometry_[k].t_ns, Kind::kOdom, k});
  for (std::size_t k = 0; k < path_poses_.size(); ++k)
    events.push_back({path_poses_[k].t_ns, Kind::kPath, k});
  for (std::size_t k = 0; k < clouds_.size(); ++k)
    events.push_back({clouds_[k].t_ns, Kind::kCloud, k});
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t_ns < b.t_ns; });
  std::vector<uint8_t> bytes;
  std::vector<runtime::PathPose> path_so_far;
  constexpr std::size_t kMaxPathPoses = 3000;  // a bag /path message covers the last 5 min at 10 Hz
  for (const Event& e : events) {
    switch (e.kind) {
      case Kind::kOdom: {
        const auto& o = odometry_[e.index];
        io::codec::encode_cdr(to_odometry(o, options_.frames), bytes);
        bag->write("/odom", e.t_ns, bytes);
        io::codec::encode_cdr(to_tf(o, options_.frames), bytes);
        bag->write("/tf", e.t_ns, bytes);
        break;
      }
      case Kind::kPath: {
        path_so_far.push_back(path_poses_[e.index]);
        const std::size_t first =
            path_so_far.size() > kMaxPathPoses ? path_so_far.size() - kMaxPathPoses : 0;
        io::codec::encode_cdr(to_path(std::span(path_so_far).subspan(first), options_.frames),
                              bytes);
        bag->write("/path", e.t_ns, bytes);
        break;
      }
      case Kind::kCloud: {
        io::codec::encode_cdr(to_cloud(clouds_[e.index].points_w, e.t_ns, options_.frames), bytes);
        bag->write("/cloud_registered", e.t_ns, bytes);
        break;
      }
    }
  }
  bag->close();
}

}  // namespace frlio::output
