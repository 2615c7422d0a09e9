// Time-window scan assembly: groups LiDAR packets (100 Hz Livox) into scans, detects gaps, clock
// jumps, duplicate and out-of-order packets; whole-scan messages pass straight through.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <vector>

#include "core/sensor_types.hpp"

namespace frlio::core {

/// How packets become scans (accumulator.mode).
enum class AccumulationMode {
  kAuto,  ///< per packet: a packet spanning >= whole_scan_min_span_ns passes through, else windowed
  kWindow,       ///< always group packets into time windows
  kPassThrough,  ///< every message is one scan (10 Hz CustomMsg, PointCloud2)
};

/// Parameters of ScanAccumulator (YAML section `accumulator`). Times in ns.
struct AccumulatorParams {
  AccumulationMode mode = AccumulationMode::kAuto;
  int64_t window_ns = 100'000'000;  ///< scan length; windows are aligned to the first packet
  /// In kAuto a packet whose point times span at least this much is a whole scan.
  int64_t whole_scan_min_span_ns = 50'000'000;
  /// A hole between consecutive packets (previous last point → next first point) longer than
  /// this is a gap: missing packets. A Livox 100 Hz stream has µs holes; one lost packet is 10 ms.
  int64_t max_gap_ns = 5'000'000;
  /// A window is closed as soon as a packet ends within this of the window end (low latency);
  /// otherwise it closes when a later packet arrives or on flush().
  int64_t close_tolerance_ns = 1'000'000;
  /// A forward step larger than this between packets is a clock jump (reset), not a gap.
  int64_t clock_jump_forward_ns = 1'000'000'000;
  /// A packet starting more than this before the previous one ended is a backward clock jump
  /// (reset at once); smaller backward steps are out-of-order packets (dropped).
  int64_t clock_jump_backward_ns = 100'000'000;
  /// This many consecutive, mutually monotonic packets behind the stream also mean the clock
  /// jumped backwards (by less than clock_jump_backward_ns): reset and keep them.
  int backward_confirm_packets = 3;
  /// A point whose time lies outside [packet first time, first + this] is dropped (corrupt offset).
  int64_t max_packet_span_ns = 1'000'000'000;
  /// Bound on one scan's size: packets beyond it are dropped and counted (no unbounded growth).
  int64_t max_points_per_scan = 2'000'000;
  /// A scan whose points cover less than this fraction of its window is flagged kShort.
  double short_fraction = 0.9;
};

/// Bit flags describing an assembled scan.
enum ScanFlags : uint32_t {
  kScanNone = 0,
  kScanPassThrough = 1u << 0,  ///< one whole-scan message
  kScanShort = 1u << 1,        ///< covers less than short_fraction of its window
  kScanGap = 1u << 2,          ///< at least one gap (missing packets) inside or at its edges
  kScanAfterReset = 1u << 3,   ///< first scan after a clock jump reset
  kScanTruncated = 1u << 4,    ///< packets dropped because max_points_per_scan was reached
};

/// A scan with its provenance. scan.start_ns/end_ns are the min/max point times.
struct AssembledScan {
  LidarScan scan;
  int64_t window_start_ns = 0;  ///< window [start, end) the packets were assigned to
  int64_t window_end_ns = 0;
  uint32_t flags = kScanNone;
  int packets = 0;
  int64_t missing_ns = 0;  ///< total gap time inside the window (sum of holes > max_gap_ns)
};

/// Something the accumulator noticed (returned, never printed).
struct AccumulatorEvent {
  enum class Kind {
    kGap,                ///< missing data between two packets; value_ns = hole length
    kClockJumpForward,   ///< reset; value_ns = forward step
    kClockJumpBackward,  ///< reset; value_ns = backward step (positive)
    kOutOfOrderPacket,   ///< dropped; value_ns = how far behind the stream
    kDuplicatePacket,    ///< dropped
    kEmptyPacket,        ///< ignored
    kBadPointTimes,      ///< points dropped; value_ns = number of points
    kScanOverflow,       ///< packet dropped: scan full
    kEmptyWindows,       ///< windows without any packet were skipped; value_ns = count
  };
  Kind kind = Kind::kGap;
  int64_t t_ns = 0;  ///< stream time where it happened
  int64_t value_ns = 0;
};

/// Counters over the whole stream.
struct AccumulatorStats {
  int64_t packets_in = 0;
  int64_t packets_used = 0;
  int64_t empty_packets = 0;
  int64_t duplicate_packets = 0;
  int64_t out_of_order_packets = 0;
  int64_t overflow_packets = 0;
  int64_t bad_time_points = 0;
  int64_t gaps = 0;
  int64_t gap_total_ns = 0;
  int64_t clock_jumps_forward = 0;
  int64_t clock_jumps_backward = 0;
  int64_t empty_windows = 0;
  int64_t scans_out = 0;
  int64_t short_scans = 0;
  int64_t gap_scans = 0;
  int64_t passthrough_scans = 0;
};

/// Assembles scans from packets given in arrival order. Single-threaded; one instance per stream.
class ScanAccumulator {
 public:
  /// Throws std::invalid_argument if params are inconsistent (caller bug; validate config first).
  explicit ScanAccumulator(const AccumulatorParams& params = {});

  /// Adds one packet; completed scans are appended to `out` (zero, one or two per call).
  void add(const LidarPacket& packet, std::vector<AssembledScan>& out);
  /// Emits the open window, if any (end of stream).
  void flush(std::vector<AssembledScan>& out);

  /// Events since the last call (moved out).
  [[nodiscard]] std::vector<AccumulatorEvent> take_events();
  [[nodiscard]] const AccumulatorStats& stats() const { return stats_; }
  [[nodiscard]] const AccumulatorParams& params() const { return params_; }

 private:
  struct PacketKey {  // identity of a packet: time extent, size and a content fingerprint
    int64_t first_ns;
    int64_t last_ns;
    size_t count;
    uint64_t fingerprint;
    friend bool operator==(const PacketKey&, const PacketKey&) = default;
  };
  struct Pending {  // packet that looked out of order, kept until a backward jump is confirmed
    std::vector<LidarPoint> points;  // time-filtered and sorted
    PacketKey key;
  };

  static constexpr int64_t kNoWindow = std::numeric_limits<int64_t>::min();

  void add_valid(std::span<const LidarPoint> points, const PacketKey& key,
                 std::vector<AssembledScan>& out);
  void close_window(std::vector<AssembledScan>& out);
  void drop_behind();  // the held-back packets were stragglers: count them as out of order
  void reset(std::vector<AssembledScan>& out);
  bool is_recent_duplicate(const PacketKey& key) const;
  void remember(const PacketKey& key);
  void event(AccumulatorEvent::Kind kind, int64_t t_ns, int64_t value);

  AccumulatorParams params_;
  AccumulatorStats stats_;
  std::vector<AccumulatorEvent> events_;

  bool have_origin_ = false;
  int64_t origin_ns_ = 0;   // window grid origin
  bool have_last_ = false;  // last accepted packet (any mode)
  PacketKey last_{};
  bool reset_pending_flag_ = false;

  bool window_open_ = false;
  int64_t window_index_ = 0;
  int64_t last_closed_index_ = kNoWindow;
  AssembledScan current_;

  std::deque<PacketKey> recent_;      // duplicate detection ring
  std::vector<Pending> behind_;       // candidate backward-jump packets
  std::vector<LidarPoint> filtered_;  // a packet that needed time filtering or sorting
  size_t scan_capacity_hint_ = 0;     // points to reserve when a window opens
};

}  // namespace frlio::core
