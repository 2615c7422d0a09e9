// The same pipeline, propagator and outputs as FlightRuntime, on one thread and reproducible: an
// anchor becomes usable after a modelled processing latency instead of whenever a thread gets to
// it.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>

#include "flight/forward_propagator.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/anchor_exchange.hpp"
#include "runtime/latency_histogram.hpp"
#include "runtime/output_sink.hpp"
#include "runtime/path_builder.hpp"
#include "runtime/run_report.hpp"
#include "runtime/runtime_params.hpp"

namespace frlio::runtime {

class DeterministicRuntime {
 public:
  DeterministicRuntime(const pipeline::PipelineParams& pipeline_params, const RuntimeParams& params,
                       OutputSink& sink);
  ~DeterministicRuntime();

  /// Messages in arrival (bag) order.
  void push_imu(const core::ImuSample& sample);
  void push_lidar(const core::LidarPacket& packet);
  /// End of stream: processes what is left.
  void finish();
  [[nodiscard]] RunReport report() const;
  [[nodiscard]] const pipeline::LioPipeline& pipeline() const { return *pipeline_; }

 private:
  struct PendingAnchor {
    int64_t available_ns = 0;  ///< sensor time from which the IMU path may use it
    AnchorMessage anchor;
  };
  void on_scan(const pipeline::ScanOutput& scan);
  void publish(const flight::FlightOutput& out);

  RuntimeParams params_;
  OutputSink& sink_;
  std::unique_ptr<pipeline::LioPipeline> pipeline_;
  flight::ForwardPropagator propagator_;
  std::deque<PendingAnchor> pending_;
  PathBuilder path_;
  std::vector<PathPose> path_snapshot_;
  int64_t newest_imu_ns_ = 0;
  uint64_t imu_samples_ = 0, imu_after_anchor_ = 0, outputs_ = 0, paths_ = 0;
  LatencyHistogram scan_total_;
  int64_t start_wall_ns_ = 0;
  double wall_s_ = 0;
};

}  // namespace frlio::runtime
