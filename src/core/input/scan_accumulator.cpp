// ScanAccumulator: time-window grouping with gap / clock-jump / duplicate / reorder handling.
#include "core/input/scan_accumulator.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace frlio::core {
namespace {

constexpr size_t kRecentPackets = 32;  // duplicate detection looks this far back
constexpr size_t kMaxQueuedEvents = 4096;

int64_t floor_div(int64_t a, int64_t b) {
  int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

bool by_time(const LidarPoint& a, const LidarPoint& b) {
  return a.t_ns < b.t_ns;
}

// FNV-1a over the coordinates of the first and last points: two packets with the same time
// extent but different content (a timebase shifted by whole packets) are not duplicates.
uint64_t fingerprint(const LidarPoint& a, const LidarPoint& b) {
  uint64_t h = 1469598103934665603ULL;
  for (const LidarPoint* p : {&a, &b}) {
    for (float v : {p->x_m, p->y_m, p->z_m}) {
      uint32_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      for (int i = 0; i < 4; ++i) {
        h ^= (bits >> (8 * i)) & 0xFFu;
        h *= 1099511628211ULL;
      }
    }
  }
  return h;
}

}  // namespace

ScanAccumulator::ScanAccumulator(const AccumulatorParams& params) : params_(params) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("ScanAccumulator: ") + what);
  };
  require(params.window_ns > 0, "window_ns must be > 0");
  require(params.whole_scan_min_span_ns > 0, "whole_scan_min_span_ns must be > 0");
  require(params.max_gap_ns > 0, "max_gap_ns must be > 0");
  require(params.close_tolerance_ns >= 0 && params.close_tolerance_ns < params.window_ns,
          "close_tolerance_ns must be in [0, window_ns)");
  require(params.clock_jump_forward_ns > params.max_gap_ns,
          "clock_jump_forward_ns must exceed max_gap_ns");
  require(params.clock_jump_backward_ns > 0, "clock_jump_backward_ns must be > 0");
  require(params.backward_confirm_packets >= 1, "backward_confirm_packets must be >= 1");
  require(params.max_packet_span_ns > 0, "max_packet_span_ns must be > 0");
  require(params.max_points_per_scan > 0, "max_points_per_scan must be > 0");
  require(params.short_fraction >= 0.0 && params.short_fraction <= 1.0,
          "short_fraction must be in [0, 1]");
}

void ScanAccumulator::event(AccumulatorEvent::Kind kind, int64_t t_ns, int64_t value) {
  if (events_.size() < kMaxQueuedEvents) events_.push_back({kind, t_ns, value});
}

std::vector<AccumulatorEvent> ScanAccumulator::take_events() {
  std::vector<AccumulatorEvent> out;
  out.swap(events_);
  return out;
}

bool ScanAccumulator::is_recent_duplicate(const PacketKey& key) const {
  return std::find(recent_.begin(), recent_.end(), key) != recent_.end();
}

void ScanAccumulator::remember(const PacketKey& key) {
  recent_.push_back(key);
  if (recent_.size() > kRecentPackets) recent_.pop_front();
}

void ScanAccumulator::drop_behind() {
  for (const Pending& p : behind_) {
    ++stats_.out_of_order_packets;
    event(AccumulatorEvent::Kind::kOutOfOrderPacket, p.key.first_ns,
          last_.last_ns - p.key.first_ns);
  }
  behind_.clear();
}

void ScanAccumulator::add(const LidarPacket& packet_in, std::vector<AssembledScan>& out) {
  ++stats_.packets_in;
  // Keep only points whose time is plausible for this packet: a corrupt offset must not stretch
  // the scan by seconds (the reference accumulator clamps such offsets to 4.29 s instead).
  const int64_t lo = packet_in.stamp_ns - params_.max_packet_span_ns;
  const int64_t hi = packet_in.stamp_ns + params_.max_packet_span_ns;
  std::size_t bad_count = 0;
  bool sorted = true;
  int64_t previous_ns = std::numeric_limits<int64_t>::min();
  for (const LidarPoint& p : packet_in.points) {
    if (p.t_ns < lo || p.t_ns > hi) {
      ++bad_count;
      continue;
    }
    sorted = sorted && p.t_ns >= previous_ns;
    previous_ns = p.t_ns;
  }
  // A clean, sorted packet (the normal case) is read in place; only a packet that needs
  // filtering or sorting is copied, into a reused buffer.
  std::span<const LidarPoint> points = packet_in.points;
  if (bad_count > 0 || !sorted) {
    filtered_.clear();
    for (const LidarPoint& p : packet_in.points) {
      if (p.t_ns >= lo && p.t_ns <= hi) filtered_.push_back(p);
    }
    if (!sorted) std::stable_sort(filtered_.begin(), filtered_.end(), by_time);
    points = filtered_;
  }
  const auto bad = static_cast<int64_t>(bad_count);
  if (bad > 0) {
    stats_.bad_time_points += bad;
    event(AccumulatorEvent::Kind::kBadPointTimes, packet_in.stamp_ns, bad);
  }
  if (points.empty()) {
    ++stats_.empty_packets;
    event(AccumulatorEvent::Kind::kEmptyPacket, packet_in.stamp_ns, 0);
    return;
  }
  const PacketKey key{points.front().t_ns, points.back().t_ns, points.size(),
                      fingerprint(points.front(), points.back())};

  if (is_recent_duplicate(key)) {
    ++stats_.duplicate_packets;
    event(AccumulatorEvent::Kind::kDuplicatePacket, key.first_ns, 0);
    return;
  }

  if (have_last_ && key.first_ns < last_.last_ns) {
    const int64_t back_ns = last_.last_ns - key.first_ns;
    if (back_ns > params_.clock_jump_backward_ns) {
      behind_.clear();  // the earlier candidates were stragglers of the old timebase
      ++stats_.clock_jumps_backward;
      event(AccumulatorEvent::Kind::kClockJumpBackward, key.first_ns, back_ns);
      reset(out);
      add_valid(points, key, out);
      return;
    }
    // Small backward step: a straggler, unless several consecutive packets agree on a new,
    // earlier timebase.
    if (!behind_.empty() && key.first_ns < behind_.back().key.last_ns) {
      drop_behind();
    }
    behind_.push_back({std::vector<LidarPoint>(points.begin(), points.end()), key});
    if (static_cast<int>(behind_.size()) >= params_.backward_confirm_packets) {
      ++stats_.clock_jumps_backward;
      event(AccumulatorEvent::Kind::kClockJumpBackward, behind_.front().key.first_ns,
            last_.last_ns - behind_.front().key.first_ns);
      std::vector<Pending> replay;
      replay.swap(behind_);
      reset(out);
      for (const Pending& p : replay) add_valid(p.points, p.key, out);
    }
    return;
  }

  drop_behind();

  if (have_last_ && key.first_ns - last_.last_ns > params_.clock_jump_forward_ns) {
    ++stats_.clock_jumps_forward;
    event(AccumulatorEvent::Kind::kClockJumpForward, key.first_ns, key.first_ns - last_.last_ns);
    reset(out);
  }
  add_valid(points, key, out);
}

void ScanAccumulator::add_valid(std::span<const LidarPoint> points, const PacketKey& key,
                                std::vector<AssembledScan>& out) {
  remember(key);
  const bool pass_through = params_.mode == AccumulationMode::kPassThrough ||
                            (params_.mode == AccumulationMode::kAuto &&
                             key.last_ns - key.first_ns >= params_.whole_scan_min_span_ns);

  // Gap = hole between the previous packet's last point and this packet's first point.
  int64_t hole_start_ns = 0;
  int64_t hole_ns = 0;
  if (have_last_ && key.first_ns - last_.last_ns > params_.max_gap_ns) {
    hole_start_ns = last_.last_ns;
    hole_ns = key.first_ns - last_.last_ns;
    ++stats_.gaps;
    stats_.gap_total_ns += hole_ns;
    event(AccumulatorEvent::Kind::kGap, hole_start_ns, hole_ns);
  }
  last_ = key;
  have_last_ = true;

  if (pass_through) {
    close_window(out);
    AssembledScan s;
    s.window_start_ns = key.first_ns;
    s.window_end_ns = key.last_ns;
    s.flags = kScanPassThrough | (hole_ns > 0 ? kScanGap : kScanNone);
    s.missing_ns = 0;  // the hole lies before the scan, not inside it
    s.packets = 1;
    if (static_cast<int64_t>(points.size()) > params_.max_points_per_scan) {
      points = points.first(static_cast<size_t>(params_.max_points_per_scan));
      s.flags |= kScanTruncated;
      ++stats_.overflow_packets;
      event(AccumulatorEvent::Kind::kScanOverflow, key.first_ns, 0);
    }
    s.scan.points.assign(points.begin(), points.end());
    s.scan.start_ns = s.scan.points.front().t_ns;
    s.scan.end_ns = s.scan.points.back().t_ns;
    if (reset_pending_flag_) s.flags |= kScanAfterReset;
    reset_pending_flag_ = false;
    ++stats_.packets_used;
    ++stats_.passthrough_scans;
    ++stats_.scans_out;
    if (s.flags & kScanGap) ++stats_.gap_scans;
    out.push_back(std::move(s));
    return;
  }

  if (!have_origin_) {
    origin_ns_ = key.first_ns;
    have_origin_ = true;
  }
  // A packet starting just before the boundary of a window that already closed early (it ended
  // within close_tolerance) joins the next window instead of reopening the closed one.
  const int64_t index =
      std::max(floor_div(key.first_ns - origin_ns_, params_.window_ns), last_closed_index_ + 1);
  if (window_open_ && index != window_index_) {
    if (hole_ns > 0) {  // the hole began inside the window being closed
      const int64_t w_end = origin_ns_ + (window_index_ + 1) * params_.window_ns;
      current_.flags |= kScanGap;
      current_.missing_ns += std::min(key.first_ns, w_end) - hole_start_ns;
    }
    close_window(out);
  }
  if (!window_open_) {
    const int64_t previous = last_closed_index_;
    if (previous != kNoWindow && index > previous + 1) {
      const int64_t skipped = index - previous - 1;
      stats_.empty_windows += skipped;
      event(AccumulatorEvent::Kind::kEmptyWindows, key.first_ns, skipped);
    }
    window_open_ = true;
    window_index_ = index;
    current_ = AssembledScan{};
    current_.window_start_ns = origin_ns_ + index * params_.window_ns;
    current_.window_end_ns = current_.window_start_ns + params_.window_ns;
    if (reset_pending_flag_) current_.flags |= kScanAfterReset;
    reset_pending_flag_ = false;
  }
  if (hole_ns > 0) {  // part of the hole that falls inside this window
    const int64_t from = std::max(hole_start_ns, current_.window_start_ns);
    if (key.first_ns > from) {
      current_.flags |= kScanGap;
      current_.missing_ns += key.first_ns - from;
    }
  }
  const auto have = static_cast<int64_t>(current_.scan.points.size());
  if (have + static_cast<int64_t>(points.size()) > params_.max_points_per_scan) {
    current_.flags |= kScanTruncated;
    ++stats_.overflow_packets;
    event(AccumulatorEvent::Kind::kScanOverflow, key.first_ns, 0);
    return;
  }
  ++stats_.packets_used;
  ++current_.packets;
  auto& pts = current_.scan.points;
  if (pts.empty()) pts.reserve(scan_capacity_hint_);  // one allocation per scan, not log2(n)
  pts.insert(pts.end(), points.begin(), points.end());
  if (key.last_ns >= current_.window_end_ns - params_.close_tolerance_ns) close_window(out);
}

void ScanAccumulator::close_window(std::vector<AssembledScan>& out) {
  if (!window_open_) return;
  window_open_ = false;
  last_closed_index_ = window_index_;
  AssembledScan s = std::move(current_);
  current_ = AssembledScan{};
  if (s.scan.points.empty()) return;  // every packet of the window overflowed
  auto& pts = s.scan.points;
  // Packets are sorted and non-overlapping by construction; sort anyway if a driver interleaves.
  if (!std::is_sorted(pts.begin(), pts.end(), by_time))
    std::stable_sort(pts.begin(), pts.end(), by_time);
  s.scan.start_ns = pts.front().t_ns;
  s.scan.end_ns = pts.back().t_ns;
  // Next window: room for this one's size plus a margin (bounded by the scan size limit).
  scan_capacity_hint_ =
      std::min(pts.size() + pts.size() / 4, static_cast<size_t>(params_.max_points_per_scan));
  const double covered = static_cast<double>(s.scan.end_ns - s.scan.start_ns);
  if (covered < params_.short_fraction * static_cast<double>(params_.window_ns)) {
    s.flags |= kScanShort;
    ++stats_.short_scans;
  }
  if (s.flags & kScanGap) ++stats_.gap_scans;
  ++stats_.scans_out;
  out.push_back(std::move(s));
}

void ScanAccumulator::reset(std::vector<AssembledScan>& out) {
  close_window(out);
  have_origin_ = false;
  have_last_ = false;
  last_closed_index_ = kNoWindow;
  recent_.clear();
  reset_pending_flag_ = true;
}

void ScanAccumulator::flush(std::vector<AssembledScan>& out) {
  drop_behind();
  close_window(out);
}

}  // namespace frlio::core
