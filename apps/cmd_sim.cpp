// `frlio sim`: simulate a Mid-360 + IMU + mocap flight and write it as a rosbag2 with ground truth.
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sim/flight_output.hpp"
#include "sim/scenes.hpp"
#include "sim/trajectories.hpp"

namespace frlio::apps {
namespace {

struct SimArgs {
  sim::FlightConfig config;
  std::string out;
  std::string storage = "mcap";
  std::string distro = "jazzy";
  std::string lidar_format = "custom";
  std::string acc_unit = "g";
  double gt_rate_hz = 200.0;
  bool ideal = false;
  bool no_vibration = false;
  bool quiet = false;
  std::vector<std::string> dropouts, imu_gaps;
  double clock_offset_ms = 0.0;
  std::vector<double> extrinsic_t;
  std::vector<double> extrinsic_rpy_deg;
  double jitter_us = 20.0;
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " | ") + x;
  return s;
}

int run(SimArgs& a) {
  sim::FlightConfig& c = a.config;
  if (a.acc_unit != "g" && a.acc_unit != "m/s2")
    throw std::invalid_argument("--acc-unit must be g or m/s2");
  c.imu.acc_in_g = a.acc_unit == "g";
  c.imu.jitter_sigma_s = a.jitter_us * 1e-6;
  if (a.ideal) c.make_ideal();
  if (a.no_vibration) c.imu.vibration = false;
  for (const auto& w : a.dropouts) c.faults.lidar_dropouts.push_back(sim::parse_time_window(w));
  for (const auto& w : a.imu_gaps) c.faults.imu_gaps.push_back(sim::parse_time_window(w));
  c.faults.lidar_clock_offset_s = a.clock_offset_ms * 1e-3;
  if (!a.extrinsic_t.empty()) {
    if (a.extrinsic_t.size() != 3) throw std::invalid_argument("--extrinsic-t needs 3 values (m)");
    c.lidar.t_i_l_m = Eigen::Vector3d(a.extrinsic_t[0], a.extrinsic_t[1], a.extrinsic_t[2]);
  }
  if (!a.extrinsic_rpy_deg.empty()) {
    if (a.extrinsic_rpy_deg.size() != 3)
      throw std::invalid_argument("--extrinsic-rpy needs 3 values (deg)");
    const double d = M_PI / 180;
    c.lidar.R_i_l = (Eigen::AngleAxisd(a.extrinsic_rpy_deg[2] * d, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(a.extrinsic_rpy_deg[1] * d, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(a.extrinsic_rpy_deg[0] * d, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  }
  sim::FlightOutputOptions o;
  o.out_dir = a.out;
  o.format =
      a.storage == "db3" || a.storage == "sqlite3" ? io::BagFormat::kSqlite3 : io::BagFormat::kMcap;
  o.distro = a.distro == "humble" ? io::RosDistro::kHumble : io::RosDistro::kJazzy;
  o.lidar_as_point_cloud2 = a.lidar_format == "pointcloud2";
  o.ground_truth_rate_hz = a.gt_rate_hz;
  const auto t0 = std::chrono::steady_clock::now();
  int last_decile = -1;
  if (!a.quiet) {
    o.progress = [&](double f) {
      const int decile = static_cast<int>(f * 10);
      if (decile == last_decile) return;
      last_decile = decile;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\rfrlio sim: %3d %%  (%.1f s)", decile * 10, s);
      if (decile == 10) std::fprintf(stderr, "\n");
    };
    std::printf("frlio sim: scene %s, trajectory %s, %.1f s, seed %llu -> %s (%s)\n",
                c.scene.c_str(), c.trajectory.c_str(), c.duration_s,
                static_cast<unsigned long long>(c.seed), a.out.c_str(), a.storage.c_str());
  }
  const sim::FlightOutputSummary s = sim::write_flight(c, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "wrote %s: /livox/lidar %llu msgs (%llu points), /livox/imu %llu, /mocap/pose %llu; "
      "ground truth %llu rows; %.1f s\n",
      s.bag_dir.c_str(), static_cast<unsigned long long>(s.lidar_messages),
      static_cast<unsigned long long>(s.lidar_points),
      static_cast<unsigned long long>(s.imu_messages),
      static_cast<unsigned long long>(s.mocap_messages),
      static_cast<unsigned long long>(s.ground_truth_rows), wall);
  return 0;
}

}  // namespace

void add_sim_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "Simulate a Mid-360 + IMU + mocap flight; write a rosbag2 with ground truth (docs/sim.md)");
  sim::FlightConfig& c = args->config;
  cmd->add_option("--scene", c.scene, "scene: " + join(sim::scene_names()))->capture_default_str();
  cmd->add_option("--trajectory", c.trajectory, "trajectory: " + join(sim::trajectory_names()))
      ->capture_default_str();
  cmd->add_option("--duration", c.duration_s, "flight duration, s")->capture_default_str();
  cmd->add_option("--out", args->out, "output bag directory (must not exist or be empty)")
      ->required();
  cmd->add_option("--seed", c.seed, "random seed (the output is deterministic per seed)")
      ->capture_default_str();
  cmd->add_option("--storage", args->storage, "bag storage")
      ->check(CLI::IsMember({"mcap", "db3", "sqlite3"}))
      ->capture_default_str();
  cmd->add_option("--distro", args->distro, "rosbag2 flavour")
      ->check(CLI::IsMember({"humble", "jazzy"}))
      ->capture_default_str();
  cmd->add_option("--lidar-rate", c.lidar_message_rate_hz,
                  "LiDAR messages per second (100 = packets, 10 = scans)")
      ->capture_default_str();
  cmd->add_option("--lidar-format", args->lidar_format, "/livox/lidar type")
      ->check(CLI::IsMember({"custom", "pointcloud2"}))
      ->capture_default_str();
  cmd->add_option("--acc-unit", args->acc_unit,
                  "IMU acceleration unit on /livox/imu (g as the Livox driver, or m/s2)")
      ->capture_default_str();
  cmd->add_option("--imu-jitter-us", args->jitter_us, "IMU sample-instant jitter sigma, us")
      ->capture_default_str();
  cmd->add_option("--vibration-acc", c.imu.vibration_acc_m_s2, "rotor vibration per harmonic, m/s2")
      ->capture_default_str();
  cmd->add_option("--vibration-gyro", c.imu.vibration_gyro_rad_s,
                  "rotor vibration per harmonic, rad/s")
      ->capture_default_str();
  cmd->add_flag("--no-vibration", args->no_vibration, "no motor vibration");
  cmd->add_flag("--ideal", args->ideal, "noise-free sensors (no noise, bias, jitter, vibration)");
  cmd->add_option("--range-noise", c.lidar.range_noise_sigma_m, "LiDAR range noise sigma, m")
      ->capture_default_str();
  cmd->add_option("--extrinsic-t", args->extrinsic_t,
                  "LiDAR origin in the IMU frame x y z, m (default Mid-360)")
      ->expected(3);
  cmd->add_option("--extrinsic-rpy", args->extrinsic_rpy_deg,
                  "LiDAR rotation in the IMU frame roll pitch yaw, deg")
      ->expected(3);
  cmd->add_option("--lidar-dropout", args->dropouts,
                  "remove LiDAR messages stamped in START:LEN (s); repeatable");
  cmd->add_option("--imu-gap", args->imu_gaps,
                  "remove IMU samples stamped in START:LEN (s); repeatable");
  cmd->add_option("--clock-offset-ms", args->clock_offset_ms,
                  "constant LiDAR clock offset vs the IMU, ms")
      ->capture_default_str();
  cmd->add_option("--duplicate-prob", c.faults.duplicate_probability,
                  "probability a LiDAR/IMU message is sent twice")
      ->capture_default_str();
  cmd->add_option("--reorder-prob", c.faults.reorder_probability,
                  "probability a LiDAR/IMU message swaps with the next")
      ->capture_default_str();
  cmd->add_option("--gt-rate", args->gt_rate_hz, "ground-truth file rate, Hz")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  cmd->callback([args, &status] {
    try {
      status.exit_code = run(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "\nfrlio sim: error: %s\n", e.what());
      status.exit_code = 1;
    }
  });
}

}  // namespace frlio::apps
