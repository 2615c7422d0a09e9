// DdsOutputSink: conversion (output/ros_messages, dds/px4_conversion) and one dds_write per topic.
#include "node/dds_output_sink.hpp"

#include <cstdlib>
#include <ctime>

#include "flight/level_frame.hpp"
#include "io/codec/message_types.hpp"
#include "runtime/flight_runtime.hpp"
#include "runtime/scan_outputs.hpp"

namespace frlio::node {

int64_t system_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {

template <class T>
std::unique_ptr<dds::Publisher> make_publisher(
    dds::Participant& p, const std::string& topic,
    const dds::QosProfile& qos = dds::ros_default_qos()) {
  return std::make_unique<dds::Publisher>(p, topic, io::codec::ros2_type_name<T>(), qos);
}

}  // namespace

DdsOutputSink::DdsOutputSink(dds::Participant& participant, const SinkOptions& options,
                             runtime::OutputSink* observer)
    : options_(options), observer_(observer) {
  odom_ = make_publisher<io::msg::Odometry>(participant, options.odom_topic);
  if (options.publish_tf) tf_ = make_publisher<io::msg::TFMessage>(participant, options.tf_topic);
  if (options.publish_path) path_ = make_publisher<io::msg::Path>(participant, options.path_topic);
  if (options.publish_cloud) {
    cloud_ = make_publisher<io::msg::PointCloud2>(participant, options.cloud_topic);
  }
  if (options.px4) {
    px4_ = make_publisher<io::msg::VehicleOdometry>(participant, options.px4_topic,
                                                    dds::px4_output_qos());
  }
  window_ns_.reserve(1024);
}

void DdsOutputSink::count_write(const dds::PublishResult& r) {
  if (!r.ok) write_errors_.fetch_add(1, std::memory_order_relaxed);
}

void DdsOutputSink::on_odometry(const flight::FlightOutput& out, int64_t arrival_wall_ns) {
  count_write(odom_->publish(output::to_odometry(out, options_.frames)));
  odometry_.fetch_add(1, std::memory_order_relaxed);
  // The diagnostics' latency ends when /odom is on the wire; TF and PX4 follow it.
  const int64_t written_ns = runtime::wall_now_ns();
  const bool has_arrival = arrival_wall_ns != 0;
  if (tf_) count_write(tf_->publish(output::to_tf(out, options_.frames)));
  if (px4_) {
    const int64_t now_ns = system_now_ns();
    io::msg::VehicleOdometry vo =
        dds::to_vehicle_odometry(out, static_cast<uint64_t>(now_ns / 1000), options_.px4_options);
    // PX4 compares timestamp_sample with its own (agent-synchronised) clock: a sensor clock that
    // is not the system clock (Livox without PTP counts from power-up) would read as a huge
    // delay, so then use the sample's arrival on the system clock instead.
    if (std::llabs(out.t_ns - now_ns) > 1'000'000'000 && has_arrival) {
      vo.timestamp_sample =
          static_cast<uint64_t>((now_ns - (runtime::wall_now_ns() - arrival_wall_ns)) / 1000);
    }
    count_write(px4_->publish(vo));
    px4_count_.fetch_add(1, std::memory_order_relaxed);
  }
  {
    std::lock_guard<std::mutex> lock(latest_mutex_);
    latest_.has_output = true;
    latest_.health = out.health;
    latest_.last_t_ns = out.t_ns;
    latest_.correction_age_s = out.correction_age_s;
    latest_.reset_counter = out.reset_counter;
    if (has_arrival && window_ns_.size() < 100'000)
      window_ns_.push_back(written_ns - arrival_wall_ns);
  }
  if (observer_ != nullptr) observer_->on_odometry(out, arrival_wall_ns);
}

void DdsOutputSink::on_path(const std::vector<runtime::PathPose>& poses) {
  if (path_) {
    count_write(path_->publish(output::to_path(poses, options_.frames)));
    paths_.fetch_add(1, std::memory_order_relaxed);
  }
  if (observer_ != nullptr) observer_->on_path(poses);
}

void DdsOutputSink::on_scan(const pipeline::ScanOutput& scan) {
  if (cloud_ && runtime::scan_has_state(scan)) {
    const std::vector<Eigen::Vector3f>* points = &scan.result.registered_points_w;
    if (options_.level_clouds) {
      const Eigen::Matrix3f W = flight::level_rotation(scan.result.state.g_w).cast<float>();
      levelled_.resize(points->size());
      for (std::size_t k = 0; k < points->size(); ++k) levelled_[k] = W * (*points)[k];
      points = &levelled_;
    }
    count_write(
        cloud_->publish(output::to_cloud(*points, scan.result.state.t_ns, options_.frames)));
    clouds_.fetch_add(1, std::memory_order_relaxed);
  }
  if (observer_ != nullptr) observer_->on_scan(scan);
}

OutputCounters DdsOutputSink::counters() const {
  OutputCounters c;
  {
    std::lock_guard<std::mutex> lock(latest_mutex_);
    c = latest_;
  }
  c.odometry = odometry_.load(std::memory_order_relaxed);
  c.px4 = px4_count_.load(std::memory_order_relaxed);
  c.paths = paths_.load(std::memory_order_relaxed);
  c.clouds = clouds_.load(std::memory_order_relaxed);
  c.write_errors = write_errors_.load(std::memory_order_relaxed);
  return c;
}

std::vector<int64_t> DdsOutputSink::take_latency_window() {
  std::vector<int64_t> out;
  out.reserve(1024);
  std::lock_guard<std::mutex> lock(latest_mutex_);
  out.swap(window_ns_);
  return out;
}

}  // namespace frlio::node
