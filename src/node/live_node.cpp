// LiveNode: DDS readers → FlightRuntime → DdsOutputSink, and the diagnostics thread.
#include "node/live_node.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "dds/discovery.hpp"
#include "dds/subscriber.hpp"
#include "io/codec/message_types.hpp"
#include "output/flight_replay.hpp"
#include "pipeline/bag_source.hpp"
#include "pipeline/config_bridge.hpp"
#include "runtime/realtime_threads.hpp"
#include "runtime/runtime_params.hpp"

namespace frlio::node {

using namespace std::chrono_literals;

namespace {
constexpr const char* kCustomMsgType = "livox_ros_driver2/msg/CustomMsg";
constexpr const char* kPointCloud2Type = "sensor_msgs/msg/PointCloud2";
constexpr const char* kImuType = "sensor_msgs/msg/Imu";
constexpr auto kReaderWait = 50ms;  // bounds how long stop() waits for a reader thread

dds::QosProfile input_qos(const LiveNodeOptions& options, int32_t depth) {
  dds::QosProfile q = options.input_qos;
  q.depth = std::max<int32_t>(1, depth);
  return q;
}
}  // namespace

/// One input topic. The reader thread owns `sub` and `local`; it copies `local` into `shared`
/// after every batch so other threads read a consistent set of counters.
struct LiveNode::Input {
  std::string topic;
  std::unique_ptr<dds::Subscriber> sub;  // set once (lidar: after discovery in auto mode)
  InputCounters local;
  mutable std::mutex mutex;  // guards `shared` and the publication of `sub`
  InputCounters shared;
  bool sub_ready = false;
  std::string seen_subscriber_reject;  // reader thread

  /// Copies the subscriber's counters; call right after a take, so its rejects (decode, NaN,
  /// point_num) are ordered before ours of the same batch in `last_reject`.
  void absorb_subscriber_stats() {
    const dds::SubscriberStats& s = sub->stats();
    local.received = s.received;
    local.rejected_decode = s.rejected_decode;
    local.rejected_inconsistent = s.rejected_inconsistent;
    local.rejected_non_finite = s.rejected_non_finite;
    if (s.last_reject != seen_subscriber_reject) {
      seen_subscriber_reject = s.last_reject;
      local.last_reject = s.last_reject;
    }
  }
  void publish_counters() {
    std::lock_guard<std::mutex> lock(mutex);
    shared = local;
  }
  void reject_locally(std::string detail) { local.last_reject = topic + ": " + std::move(detail); }
  /// Counters plus the reader's matching status (Cyclone status calls are thread-safe).
  InputCounters snapshot() const {
    std::lock_guard<std::mutex> lock(mutex);
    InputCounters c = shared;
    if (sub_ready) {
      const dds::EndpointStatus st = sub->status();
      c.publishers = st.matched;
      c.incompatible_qos = st.incompatible_qos_total;
      c.incompatible_policy = st.incompatible_policy;
    }
    return c;
  }
};

std::optional<LidarMessage> parse_lidar_message(const std::string& name) {
  if (name == "auto") return LidarMessage::kAuto;
  if (name == "config") return LidarMessage::kFromConfig;
  if (name == "custom") return LidarMessage::kCustomMsg;
  if (name == "pointcloud2") return LidarMessage::kPointCloud2;
  return std::nullopt;
}

LiveNode::LiveNode(dds::Participant& participant, const io::FrlioConfig& config,
                   const LiveNodeOptions& options)
    : config_(config),
      options_(options),
      participant_(participant),
      time_policy_(pipeline::point_time_policy(config.preprocess)) {
  SinkOptions sink_options = options.sink;
  sink_options.frames = {config.publish.odom_frame, config.publish.body_frame};
  sink_options.publish_path = sink_options.publish_path && config.publish.path_en;
  sink_options.publish_cloud = sink_options.publish_cloud && config.publish.scan_publish_en;
  sink_options.level_clouds = output::levels_outputs(config);
  sink_ = std::make_unique<DdsOutputSink>(participant, sink_options, options.observer);

  runtime::RuntimeParams params = output::runtime_params(config);
  params.imu_thread = options.imu_thread;
  runtime_ =
      std::make_unique<runtime::FlightRuntime>(pipeline::pipeline_params(config), params, *sink_);

  imu_ = std::make_unique<Input>();
  imu_->topic = config.common.imu_topic;
  imu_->local.topic = imu_->topic;
  imu_->local.ros_type = kImuType;
  imu_->sub = std::make_unique<dds::Subscriber>(participant, imu_->topic, kImuType,
                                                input_qos(options, options.imu_history_depth));
  imu_->sub_ready = true;
  imu_->publish_counters();

  lidar_ = std::make_unique<Input>();
  lidar_->topic = config.common.lid_topic;
  lidar_->local.topic = lidar_->topic;
  std::string lidar_type;
  switch (options.lidar_message) {
    case LidarMessage::kAuto:
      break;  // decided by discovery in lidar_loop
    case LidarMessage::kFromConfig:
      lidar_type = config.preprocess.lidar_type == core::LidarType::kLivox ? kCustomMsgType
                                                                           : kPointCloud2Type;
      break;
    case LidarMessage::kCustomMsg:
      lidar_type = kCustomMsgType;
      break;
    case LidarMessage::kPointCloud2:
      lidar_type = kPointCloud2Type;
      break;
  }
  if (!lidar_type.empty()) {
    lidar_->sub = std::make_unique<dds::Subscriber>(
        participant, lidar_->topic, lidar_type, input_qos(options, options.lidar_history_depth));
    lidar_->local.ros_type = lidar_type;
    lidar_->sub_ready = true;
  }
  lidar_->publish_counters();

  if (!options.diagnostics_topic.empty()) {
    diagnostics_ =
        std::make_unique<dds::Publisher>(participant, options.diagnostics_topic,
                                         io::codec::ros2_type_name<io::msg::DiagnosticArray>());
  }
}

LiveNode::~LiveNode() {
  stop();
}

void LiveNode::start() {
  if (running_.exchange(true)) return;
  window_start_ns_ = runtime::wall_now_ns();
  runtime_->start();
  imu_thread_ = std::thread([this] { imu_loop(); });
  if (options_.imu_thread.cpu >= 0) {
    reader_setup_ = runtime::pin_thread(imu_thread_.native_handle(), options_.imu_thread.cpu)
                        ? "; IMU reader on CPU " + std::to_string(options_.imu_thread.cpu)
                        : "; IMU reader: CPU pinning refused";
    if (options_.imu_thread.fifo) {
      // Below the IMU thread (which it wakes), above everything that is not real-time.
      const int priority = runtime::fifo_priority(runtime::kImuSourceFifoAboveMin);
      reader_setup_ += runtime::set_fifo(imu_thread_.native_handle(), priority) == 0
                           ? " (SCHED_FIFO)"
                           : " (SCHED_FIFO refused)";
    }
  }
  lidar_thread_ = std::thread([this] { lidar_loop(); });
  diagnostics_thread_ = std::thread([this] { diagnostics_loop(); });
}

void LiveNode::stop() {
  std::lock_guard<std::mutex> lock(stop_mutex_);
  if (stopped_ || !running_.load()) return;
  running_.store(false);
  for (std::thread* t : {&imu_thread_, &lidar_thread_, &diagnostics_thread_}) {
    if (t->joinable()) t->join();
  }
  runtime_->stop();
  stopped_ = true;
}

void LiveNode::imu_loop() {
  std::vector<io::msg::Imu> batch;
  while (running_.load(std::memory_order_relaxed)) {
    if (!imu_->sub->wait(kReaderWait)) continue;
    batch.clear();
    imu_->sub->take(batch, nullptr, 256);
    imu_->absorb_subscriber_stats();
    const int64_t arrival_ns = runtime::wall_now_ns();
    for (const io::msg::Imu& m : batch) {
      const core::ImuSample sample = to_imu_input(m);
      runtime_->push_imu(sample, arrival_ns);
      ++imu_->local.accepted;
    }
    imu_->publish_counters();
  }
}

void LiveNode::lidar_loop() {
  if (!lidar_->sub) {
    // Auto: subscribe with whatever type the driver advertises once it shows up.
    dds::TopicDiscovery discovery(participant_);
    std::string type;
    while (type.empty() && running_.load()) {
      for (const dds::DiscoveredTopic& t : discovery.poll()) {
        if (t.ros_topic == lidar_->topic &&
            (t.ros_type == kCustomMsgType || t.ros_type == kPointCloud2Type)) {
          type = t.ros_type;
        }
      }
      if (type.empty()) std::this_thread::sleep_for(kReaderWait);
    }
    if (type.empty()) return;
    auto sub = std::make_unique<dds::Subscriber>(participant_, lidar_->topic, type,
                                                 input_qos(options_, options_.lidar_history_depth));
    std::lock_guard<std::mutex> lock(lidar_->mutex);
    lidar_->sub = std::move(sub);
    lidar_->local.ros_type = type;
    lidar_->sub_ready = true;
  }
  const bool custom = lidar_->sub->ros_type() == kCustomMsgType;
  std::vector<io::msg::CustomMsg> customs;
  std::vector<io::msg::PointCloud2> clouds;
  const auto use = [this](LidarInput in) {
    InputCounters& c = lidar_->local;
    c.dropped_points += in.dropped_points;
    if (in.ok()) {
      runtime_->push_lidar(std::move(in.packet));
      ++c.accepted;
      return;
    }
    if (in.reject == LidarReject::kOversized) {
      ++c.rejected_oversized;
    } else {
      ++c.rejected_unusable;
    }
    lidar_->reject_locally(std::string(to_string(in.reject)) + ": " + in.detail);
  };
  while (running_.load(std::memory_order_relaxed)) {
    if (!lidar_->sub->wait(kReaderWait)) continue;
    if (custom) {
      customs.clear();
      lidar_->sub->take(customs, nullptr, 16);
      lidar_->absorb_subscriber_stats();
      for (const io::msg::CustomMsg& m : customs) use(to_lidar_input(m, options_.limits));
    } else {
      clouds.clear();
      lidar_->sub->take(clouds, nullptr, 16);
      lidar_->absorb_subscriber_stats();
      for (const io::msg::PointCloud2& m : clouds) {
        use(to_lidar_input(m, time_policy_, options_.limits));
      }
    }
    lidar_->publish_counters();
  }
}

NodeStatus LiveNode::close_window() {
  NodeStatus st;
  st.imu = imu_->snapshot();
  st.lidar = lidar_->snapshot();
  st.outputs = sink_->counters();
  const int64_t now = runtime::wall_now_ns();
  st.window_s = std::max(1e-9, double(now - window_start_ns_) * 1e-9);
  st.imu_rate_hz = double(st.imu.received - window_imu_) / st.window_s;
  st.lidar_rate_hz = double(st.lidar.received - window_lidar_) / st.window_s;
  st.odom_rate_hz = double(st.outputs.odometry - window_odom_) / st.window_s;
  runtime::LatencyHistogram window;
  for (int64_t ns : sink_->take_latency_window()) window.record_ns(ns);
  st.latency = window.summary();
  window_start_ns_ = now;
  window_imu_ = st.imu.received;
  window_lidar_ = st.lidar.received;
  window_odom_ = st.outputs.odometry;
  return st;
}

void LiveNode::diagnostics_loop() {
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(std::max(0.05, options_.diagnostics_period_s)));
  auto next = std::chrono::steady_clock::now() + period;
  while (running_.load()) {
    if (std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(
          std::min<std::chrono::nanoseconds>(kReaderWait, next - std::chrono::steady_clock::now()));
      continue;
    }
    next += period;
    NodeStatus st = close_window();
    if (diagnostics_) {
      if (diagnostics_->publish(to_diagnostics(st, system_now_ns(), "frlio")).ok) {
        ++diagnostics_published_;
      }
    }
    std::lock_guard<std::mutex> lock(status_mutex_);
    last_status_ = std::move(st);
  }
}

NodeStatus LiveNode::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return last_status_;
}

NodeReport LiveNode::node_report() const {
  NodeReport r;
  r.imu = imu_->snapshot();
  r.lidar = lidar_->snapshot();
  r.outputs = sink_->counters();
  r.diagnostics_published = diagnostics_published_;
  return r;
}

}  // namespace frlio::node
