// Helpers of the node tests: a loopback participant on a domain of its own, a player that
// publishes a simulated flight at its recorded timing (the Livox driver's topics and types), and an
// /odom subscriber that keeps everything it receives.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "../dds/test_domain.hpp"
#include "dds/participant.hpp"
#include "dds/publisher.hpp"
#include "dds/subscriber.hpp"
#include "io/codec/sensor_conversions.hpp"
#include "sim/flight.hpp"
#include "sim/flight_output.hpp"

namespace frlio::node::test {

using namespace std::chrono_literals;

/// Loopback only, on a domain this process has claimed (shared with the DDS tests' lock files).
inline dds::ParticipantOptions loopback_options() {
  return dds::test::loopback_options();
}

/// One sensor message of a flight in receive order.
struct FlightMessage {
  int64_t receive_ns = 0;
  bool is_imu = false;
  std::size_t index = 0;
};

/// IMU and LiDAR merged by receive time, as a driver would emit them (like the runtime tests).
inline std::vector<FlightMessage> receive_order(const sim::SimulatedFlight& f) {
  std::vector<FlightMessage> out;
  std::size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    if (imu) {
      out.push_back({f.imu_receive_ns[i], true, i});
      ++i;
    } else {
      out.push_back({f.lidar_receive_ns[l], false, l});
      ++l;
    }
  }
  return out;
}

/// The flight as the node sees it after the wire: sim → ROS message → core (what LiveNode does).
inline core::ImuSample wire_imu(const sim::SimulatedFlight& f, std::size_t i) {
  return io::codec::to_imu_sample(sim::to_imu_msg(f.imu[i]));
}
inline core::LidarPacket wire_lidar(const sim::SimulatedFlight& f, std::size_t l) {
  return io::codec::to_lidar_packet(sim::to_custom_msg(f.lidar[l])).packet;
}

/// Publishes /livox/imu and /livox/lidar of a flight from its own participant (a "driver").
class FlightPlayer {
 public:
  FlightPlayer(const dds::ParticipantOptions& options)
      : participant_(options),
        imu_(participant_, "/livox/imu", "sensor_msgs/msg/Imu"),
        lidar_(participant_, "/livox/lidar", "livox_ros_driver2/msg/CustomMsg") {}

  /// Waits for the node's readers (volatile samples sent before a match are lost).
  bool wait_for_node(std::chrono::milliseconds timeout) {
    return imu_.wait_for_subscribers(timeout).ok && lidar_.wait_for_subscribers(timeout).ok;
  }

  /// Plays messages with receive time in [from_ns, to_ns) at recorded timing (`rate` × speed);
  /// LiDAR in [mute_from_ns, mute_to_ns) is not sent (a LiDAR silence).
  void play(const sim::SimulatedFlight& f, const std::vector<FlightMessage>& order, int64_t from_ns,
            int64_t to_ns, int64_t mute_from_ns = 0, int64_t mute_to_ns = 0, double rate = 1.0) {
    const auto wall0 = std::chrono::steady_clock::now();
    for (const FlightMessage& m : order) {
      if (m.receive_ns < from_ns || m.receive_ns >= to_ns) continue;
      std::this_thread::sleep_until(
          wall0 + std::chrono::nanoseconds(int64_t(double(m.receive_ns - from_ns) / rate)));
      if (m.is_imu) {
        imu_.publish(sim::to_imu_msg(f.imu[m.index]));
      } else if (m.receive_ns < mute_from_ns || m.receive_ns >= mute_to_ns) {
        lidar_.publish(sim::to_custom_msg(f.lidar[m.index]));
      }
    }
  }

 private:
  dds::Participant participant_;
  dds::Publisher imu_, lidar_;
};

/// Received /odom samples (stamp, pose, health not on the wire) on a thread of its own.
class OdomRecorder {
 public:
  struct Pose {
    int64_t t_ns;
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    int64_t receive_ns;
  };
  OdomRecorder(dds::Participant& p, const std::string& topic = "/odom")
      : sub_(p, topic, "nav_msgs/msg/Odometry"), thread_([this] { loop(); }) {}
  ~OdomRecorder() { stop(); }
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  bool wait_for_node(std::chrono::milliseconds timeout) const {
    return sub_.wait_for_publishers(timeout).ok;
  }
  std::vector<Pose> poses() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return poses_;
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return poses_.size();
  }

 private:
  void loop() {
    std::vector<io::msg::Odometry> batch;
    std::vector<int64_t> source_ns;
    while (!done_.load()) {
      if (!sub_.wait(20ms)) continue;
      batch.clear();
      sub_.take(batch);
      const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
      std::lock_guard<std::mutex> lock(mutex_);
      for (const io::msg::Odometry& m : batch) {
        const auto& pp = m.pose.pose.position;
        const auto& q = m.pose.pose.orientation;
        poses_.push_back({m.header.stamp.to_ns(),
                          {pp.x, pp.y, pp.z},
                          Eigen::Quaterniond(q.w, q.x, q.y, q.z),
                          now});
      }
    }
  }

  dds::Subscriber sub_;
  mutable std::mutex mutex_;
  std::vector<Pose> poses_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace frlio::node::test
