// Diagnostics and summary text of a NodeStatus.
#include "node/node_status.hpp"

#include <cstdio>

namespace frlio::node {
namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void add(io::msg::DiagnosticStatus& s, std::string key, std::string value) {
  s.values.push_back({std::move(key), std::move(value)});
}

void add_input(io::msg::DiagnosticStatus& s, const std::string& prefix, const InputCounters& in,
               double rate_hz) {
  add(s, prefix + ".topic", in.topic);
  add(s, prefix + ".type", in.ros_type.empty() ? "(discovering)" : in.ros_type);
  add(s, prefix + ".rate_hz", fixed(rate_hz, 1));
  add(s, prefix + ".publishers", std::to_string(in.publishers));
  add(s, prefix + ".received", std::to_string(in.received));
  add(s, prefix + ".accepted", std::to_string(in.accepted));
  add(s, prefix + ".rejected", std::to_string(in.rejected()));
  add(s, prefix + ".rejected_decode", std::to_string(in.rejected_decode));
  add(s, prefix + ".rejected_inconsistent", std::to_string(in.rejected_inconsistent));
  add(s, prefix + ".rejected_non_finite", std::to_string(in.rejected_non_finite));
  add(s, prefix + ".rejected_oversized", std::to_string(in.rejected_oversized));
  add(s, prefix + ".rejected_unusable", std::to_string(in.rejected_unusable));
  add(s, prefix + ".dropped_points", std::to_string(in.dropped_points));
  if (!in.last_reject.empty()) add(s, prefix + ".last_reject", in.last_reject);
  if (in.incompatible_qos > 0) {
    add(s, prefix + ".qos_mismatch",
        in.incompatible_policy + " (" + std::to_string(in.incompatible_qos) + " writer(s))");
  }
}

}  // namespace

io::msg::DiagnosticArray to_diagnostics(const NodeStatus& st, int64_t stamp_ns,
                                        const std::string& hardware_id) {
  using io::msg::DiagnosticStatus;
  io::msg::DiagnosticArray arr;
  arr.header.stamp = io::msg::Time::from_ns(stamp_ns);

  DiagnosticStatus odo;
  odo.name = "frlio: odometry";
  odo.hardware_id = hardware_id;
  const OutputCounters& o = st.outputs;
  if (!o.has_output || st.odom_rate_hz <= 0) {
    odo.level = DiagnosticStatus::kStale;
    odo.message = !o.has_output
                      ? "no odometry yet (initialising or waiting for " + st.imu.topic + ")"
                      : "no odometry in the last " + fixed(st.window_s, 1) + " s";
  } else if (o.health == flight::Health::kCorrected) {
    odo.level = DiagnosticStatus::kOk;
    odo.message = "corrected";
  } else if (o.health == flight::Health::kDegraded) {
    odo.level = DiagnosticStatus::kWarn;
    odo.message = "degraded: the LiDAR leaves one direction nearly unconstrained (see covariance)";
  } else if (o.health == flight::Health::kImuOnly) {
    odo.level = DiagnosticStatus::kWarn;
    odo.message = "imu_only: no LiDAR correction for " + fixed(o.correction_age_s, 2) + " s";
  } else {
    odo.level = DiagnosticStatus::kError;
    odo.message = "invalid: do not fly on this output";
  }
  add(odo, "health", o.has_output ? std::string(flight::to_string(o.health)) : "none");
  add(odo, "odom_rate_hz", fixed(st.odom_rate_hz, 1));
  add(odo, "correction_age_s", fixed(o.correction_age_s, 3));
  add(odo, "reset_counter", std::to_string(o.reset_counter));
  add(odo, "odometry_published", std::to_string(o.odometry));
  add(odo, "paths_published", std::to_string(o.paths));
  add(odo, "clouds_published", std::to_string(o.clouds));
  add(odo, "px4_published", std::to_string(o.px4));
  add(odo, "write_errors", std::to_string(o.write_errors));
  add(odo, "latency_window_samples", std::to_string(st.latency.count));
  add(odo, "latency_p50_us", fixed(st.latency.p50_us, 1));
  add(odo, "latency_p99_us", fixed(st.latency.p99_us, 1));
  add(odo, "latency_max_us", fixed(st.latency.max_us, 1));
  add(odo, "window_s", fixed(st.window_s, 2));
  arr.status.push_back(std::move(odo));

  DiagnosticStatus in;
  in.name = "frlio: inputs";
  in.hardware_id = hardware_id;
  if (st.imu.publishers == 0) {
    in.level = DiagnosticStatus::kError;
    in.message = "no publisher of " + st.imu.topic;
  } else if (st.lidar.publishers == 0) {
    in.level = DiagnosticStatus::kWarn;
    in.message = "no publisher of " + st.lidar.topic;
  } else if (st.imu.incompatible_qos + st.lidar.incompatible_qos > 0) {
    in.level = DiagnosticStatus::kWarn;
    in.message = "QoS mismatch with some writer";
  } else {
    in.level = DiagnosticStatus::kOk;
    in.message = "receiving";
  }
  add_input(in, "imu", st.imu, st.imu_rate_hz);
  add_input(in, "lidar", st.lidar, st.lidar_rate_hz);
  arr.status.push_back(std::move(in));
  return arr;
}

std::string to_summary_line(const NodeStatus& st) {
  const OutputCounters& o = st.outputs;
  std::string s = "odom " + fixed(st.odom_rate_hz, 1) + " Hz " +
                  (o.has_output ? std::string(flight::to_string(o.health)) : "none") + " | imu " +
                  fixed(st.imu_rate_hz, 1) + " Hz | lidar " + fixed(st.lidar_rate_hz, 1) +
                  " Hz | rx->odom p50 " + fixed(st.latency.p50_us, 0) + " us p99 " +
                  fixed(st.latency.p99_us, 0) + " us";
  const uint64_t rejected = st.imu.rejected() + st.lidar.rejected();
  if (rejected > 0) s += " | rejected " + std::to_string(rejected);
  return s;
}

}  // namespace frlio::node
