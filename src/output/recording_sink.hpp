// An OutputSink that records a run in memory (cheap on the IMU thread: a chunked append) and writes
// it afterwards: IMU-rate TUM and CSV, scan-rate TUM, and an MCAP bag (/odom, /path, /tf,
// /cloud_registered) that Foxglove opens.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "output/ros_messages.hpp"
#include "runtime/chunked_vector.hpp"
#include "runtime/output_sink.hpp"

namespace frlio::output {

struct RecordingOptions {
  FrameNames frames;
  bool record_clouds = true;     ///< keep each scan's registered points for /cloud_registered
  std::size_t cloud_stride = 1;  ///< keep every n-th registered point
  /// Clouds in the gravity-aligned frame of the odometry (flight.level_output).
  bool level_clouds = true;
  bool wall_times = true;  ///< write the publish wall time (recv_t) of each output to the CSV
  /// Odometry outputs the run is expected to give: their memory is allocated and touched before
  /// the run (~0.9 kB each), so recording takes no page fault on the IMU thread; more still work.
  std::size_t expected_outputs = 1 << 14;  // 82 s at 200 Hz
};

class RecordingSink : public runtime::OutputSink {
 public:
  explicit RecordingSink(const RecordingOptions& options);

  void on_odometry(const flight::FlightOutput& out, int64_t arrival_wall_ns) override;
  void on_path(const std::vector<runtime::PathPose>& poses) override;
  void on_scan(const pipeline::ScanOutput& scan) override;

  /// Writes into `dir` (created): odometry.tum, odometry.csv, scans.tum, and the bag `dir/bag`.
  /// Call after the runtime stopped. Throws io::FileError / io::BagError.
  void write(const std::string& dir) const;

  [[nodiscard]] const runtime::ChunkedVector<flight::FlightOutput>& odometry() const {
    return odometry_;
  }

 private:
  struct Cloud {
    int64_t t_ns = 0;
    std::vector<Eigen::Vector3f> points_w;
  };
  RecordingOptions options_;
  int64_t wall_origin_ns_ = 0;
  // Each container has one writer thread (odometry: IMU or mapping; paths: path; scans: mapping).
  // The IMU-rate ones are chunked: appending never reallocates on the IMU thread.
  runtime::ChunkedVector<flight::FlightOutput> odometry_;
  runtime::ChunkedVector<int64_t> odometry_wall_ns_;
  std::vector<runtime::PathPose> path_poses_;  ///< the pose each /path message appended
  std::vector<core::NavState> scan_states_;
  std::vector<Cloud> clouds_;
};

}  // namespace frlio::output
