// ScanAccumulator on crafted packet streams: tiling, drops, stalls, clock jumps, duplicates, 10 Hz.
#include "core/input/scan_accumulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "packet_stream.hpp"

namespace frlio::core {
namespace {

using testing::kMs;
using testing::kPacketNs;
using testing::kPointDtNs;
using testing::kPointsPerPacket;
using testing::livox_packet;
using testing::make_packet;

constexpr int64_t kT0 = 1'700'000'000'123'456'789LL;  // absolute epoch ns, far beyond 2^32
constexpr int64_t kWindow = 100 * kMs;

struct StreamRun {
  std::vector<AssembledScan> scans;
  std::vector<AccumulatorEvent> events;
};

template <typename PacketIndices>
StreamRun feed(ScanAccumulator& acc, int64_t t0, const PacketIndices& ks, bool flush = true) {
  StreamRun r;
  for (int k : ks) acc.add(livox_packet(t0, k), r.scans);
  if (flush) acc.flush(r.scans);
  r.events = acc.take_events();
  return r;
}

std::vector<int> range(int a, int b) {  // [a, b)
  std::vector<int> v;
  for (int k = a; k < b; ++k) v.push_back(k);
  return v;
}

int count_events(const StreamRun& r, AccumulatorEvent::Kind kind) {
  return static_cast<int>(std::count_if(r.events.begin(), r.events.end(),
                                        [&](const AccumulatorEvent& e) { return e.kind == kind; }));
}

void expect_sorted_within_window(const AssembledScan& s) {
  ASSERT_FALSE(s.scan.points.empty());
  EXPECT_TRUE(
      std::is_sorted(s.scan.points.begin(), s.scan.points.end(),
                     [](const LidarPoint& a, const LidarPoint& b) { return a.t_ns < b.t_ns; }));
  EXPECT_EQ(s.scan.start_ns, s.scan.points.front().t_ns);
  EXPECT_EQ(s.scan.end_ns, s.scan.points.back().t_ns);
  if (!(s.flags & kScanPassThrough)) {
    EXPECT_GE(s.scan.start_ns, s.window_start_ns);
    EXPECT_LT(s.scan.start_ns, s.window_end_ns);
  }
}

TEST(ScanAccumulator, NormalTilingGivesTenPacketScansAlignedToFirstPacket) {
  ScanAccumulator acc;
  std::vector<AssembledScan> out;
  for (int k = 0; k < 10; ++k) acc.add(livox_packet(kT0, k), out);
  // The 10th packet ends 100 µs before the window end (within close tolerance): emitted at once.
  ASSERT_EQ(out.size(), 1u);
  for (int k = 10; k < 50; ++k) acc.add(livox_packet(kT0, k), out);
  acc.flush(out);
  ASSERT_EQ(out.size(), 5u);
  for (size_t i = 0; i < out.size(); ++i) {
    const AssembledScan& s = out[i];
    expect_sorted_within_window(s);
    EXPECT_EQ(s.window_start_ns, kT0 + static_cast<int64_t>(i) * kWindow);
    EXPECT_EQ(s.window_end_ns, s.window_start_ns + kWindow);
    EXPECT_EQ(s.scan.start_ns, s.window_start_ns);
    EXPECT_EQ(s.scan.end_ns, s.window_end_ns - kPointDtNs);
    EXPECT_EQ(s.packets, 10);
    EXPECT_EQ(s.scan.points.size(), 10u * kPointsPerPacket);
    EXPECT_EQ(s.flags, kScanNone);
    EXPECT_EQ(s.missing_ns, 0);
  }
  EXPECT_EQ(acc.stats().packets_in, 50);
  EXPECT_EQ(acc.stats().packets_used, 50);
  EXPECT_EQ(acc.stats().scans_out, 5);
  EXPECT_EQ(acc.stats().gaps, 0);
  EXPECT_TRUE(acc.take_events().empty());
}

TEST(ScanAccumulator, DroppedPacketInsideWindowFlagsGapWithMissingTime) {
  ScanAccumulator acc;
  std::vector<int> ks = range(0, 30);
  ks.erase(std::find(ks.begin(), ks.end(), 13));
  const StreamRun r = feed(acc, kT0, ks);
  ASSERT_EQ(r.scans.size(), 3u);
  const AssembledScan& s = r.scans[1];
  EXPECT_EQ(s.packets, 9);
  EXPECT_TRUE(s.flags & kScanGap);
  EXPECT_FALSE(s.flags & kScanShort);  // still spans its whole window
  // Hole from the last point of packet 12 to the first point of packet 14.
  EXPECT_EQ(s.missing_ns, kPacketNs + kPointDtNs);
  EXPECT_EQ(r.scans[0].flags, kScanNone);
  EXPECT_EQ(r.scans[2].flags, kScanNone);
  EXPECT_EQ(acc.stats().gaps, 1);
  EXPECT_EQ(acc.stats().gap_total_ns, kPacketNs + kPointDtNs);
  EXPECT_EQ(count_events(r, AccumulatorEvent::Kind::kGap), 1);
}

TEST(ScanAccumulator, DroppedLastPacketOfWindowGivesShortScanNotA110msScan) {
  ScanAccumulator acc;
  std::vector<int> ks = range(0, 30);
  ks.erase(std::find(ks.begin(), ks.end(), 19));
  const StreamRun r = feed(acc, kT0, ks);
  ASSERT_EQ(r.scans.size(), 3u);
  const AssembledScan& s = r.scans[1];
  EXPECT_EQ(s.packets, 9);
  EXPECT_TRUE(s.flags & kScanShort);
  EXPECT_TRUE(s.flags & kScanGap);
  EXPECT_EQ(s.missing_ns, kPacketNs + kPointDtNs);
  EXPECT_EQ(s.scan.end_ns, kT0 + 190 * kMs - kPointDtNs);
  // The next window is whole and not blamed for the hole before its start.
  EXPECT_EQ(r.scans[2].flags, kScanNone);
  EXPECT_EQ(r.scans[2].packets, 10);
  for (const auto& sc : r.scans) EXPECT_LE(sc.scan.end_ns - sc.scan.start_ns, kWindow);
}

TEST(ScanAccumulator, DriverStallDoesNotMergePacketsAcrossTheGap) {
  ScanAccumulator acc;
  std::vector<int> ks = range(0, 15);
  for (int k : range(43, 60)) ks.push_back(k);  // 280 ms stall, resumes mid-window
  const StreamRun r = feed(acc, kT0, ks);
  ASSERT_EQ(r.scans.size(), 4u);
  EXPECT_EQ(r.scans[0].packets, 10);
  EXPECT_EQ(r.scans[1].packets, 5);
  EXPECT_TRUE(r.scans[1].flags & kScanShort);
  EXPECT_TRUE(r.scans[1].flags & kScanGap);
  EXPECT_EQ(r.scans[1].missing_ns, 50 * kMs + kPointDtNs);  // rest of window 1
  // Windows 2 and 3 had no packet; window 4 starts with a 30 ms hole.
  EXPECT_EQ(r.scans[2].window_start_ns, kT0 + 4 * kWindow);
  EXPECT_EQ(r.scans[2].packets, 7);
  EXPECT_TRUE(r.scans[2].flags & kScanGap);
  EXPECT_TRUE(r.scans[2].flags & kScanShort);
  EXPECT_EQ(r.scans[2].missing_ns, 30 * kMs);
  EXPECT_EQ(r.scans[3].flags, kScanNone);
  for (const auto& s : r.scans) expect_sorted_within_window(s);
  EXPECT_EQ(acc.stats().empty_windows, 2);
  EXPECT_EQ(count_events(r, AccumulatorEvent::Kind::kEmptyWindows), 1);
  EXPECT_EQ(acc.stats().gaps, 1);
  EXPECT_EQ(acc.stats().clock_jumps_forward, 0);
}

TEST(ScanAccumulator, LargeBackwardTimebaseResetsInsteadOfClampingOffsets) {
  ScanAccumulator acc;
  StreamRun r = feed(acc, kT0, range(0, 15), false);
  const int64_t t1 = kT0 - 10'000'000'000LL;  // timebase jumps back 10 s
  for (int k = 0; k < 25; ++k) acc.add(livox_packet(t1 + 3 * kMs, k), r.scans);
  acc.flush(r.scans);
  r.events = acc.take_events();
  EXPECT_EQ(acc.stats().clock_jumps_backward, 1);
  ASSERT_EQ(count_events(r, AccumulatorEvent::Kind::kClockJumpBackward), 1);
  ASSERT_EQ(r.scans.size(), 5u);
  EXPECT_EQ(r.scans[1].packets, 5);  // pre-jump partial window emitted, not merged
  EXPECT_TRUE(r.scans[2].flags & kScanAfterReset);
  EXPECT_EQ(r.scans[2].window_start_ns, t1 + 3 * kMs);  // grid re-aligned to the new timebase
  EXPECT_EQ(r.scans[2].packets, 10);
  for (const auto& s : r.scans) {
    expect_sorted_within_window(s);
    EXPECT_LE(s.scan.end_ns - s.scan.start_ns, kWindow);
  }
  EXPECT_EQ(acc.stats().packets_used, 40);
}

TEST(ScanAccumulator, SmallBackwardJumpConfirmedByConsecutivePacketsKeepsThem) {
  AccumulatorParams p;
  p.backward_confirm_packets = 3;
  ScanAccumulator acc(p);
  StreamRun r = feed(acc, kT0, range(0, 10), false);
  ASSERT_EQ(r.scans.size(), 1u);
  const int64_t t1 = kT0 + 100 * kMs - 30 * kMs;  // new timebase 30 ms behind the stream
  for (int k = 0; k < 10; ++k) acc.add(livox_packet(t1, k), r.scans);
  acc.flush(r.scans);
  r.events = acc.take_events();
  EXPECT_EQ(acc.stats().clock_jumps_backward, 1);
  EXPECT_EQ(acc.stats().out_of_order_packets, 0);
  EXPECT_EQ(acc.stats().packets_used, 20);
  ASSERT_EQ(r.scans.size(), 2u);
  EXPECT_EQ(r.scans[1].packets, 10);
  EXPECT_EQ(r.scans[1].window_start_ns, t1);
  EXPECT_TRUE(r.scans[1].flags & kScanAfterReset);
}

TEST(ScanAccumulator, ForwardClockJumpResets) {
  ScanAccumulator acc;
  StreamRun r = feed(acc, kT0, range(0, 5), false);
  const int64_t t1 = kT0 + 5'000'000'000LL + 7 * kMs;
  for (int k = 0; k < 10; ++k) acc.add(livox_packet(t1, k), r.scans);
  acc.flush(r.scans);
  r.events = acc.take_events();
  EXPECT_EQ(acc.stats().clock_jumps_forward, 1);
  EXPECT_EQ(acc.stats().gaps, 0);  // a jump is not counted as a gap
  ASSERT_EQ(r.scans.size(), 2u);
  EXPECT_EQ(r.scans[1].window_start_ns, t1);
  EXPECT_TRUE(r.scans[1].flags & kScanAfterReset);
  EXPECT_EQ(r.scans[1].flags & kScanGap, 0u);
}

TEST(ScanAccumulator, DuplicateAndOutOfOrderPacketsAreDroppedAndCounted) {
  ScanAccumulator acc;
  StreamRun r;
  for (int k : {0, 1, 2, 3, 4, 5, 5, 6, 8, 7, 9, 3}) acc.add(livox_packet(kT0, k), r.scans);
  acc.flush(r.scans);
  r.events = acc.take_events();
  EXPECT_EQ(acc.stats().duplicate_packets, 2);     // the second 5 and the late 3
  EXPECT_EQ(acc.stats().out_of_order_packets, 1);  // 7 after 8
  EXPECT_EQ(count_events(r, AccumulatorEvent::Kind::kDuplicatePacket), 2);
  EXPECT_EQ(count_events(r, AccumulatorEvent::Kind::kOutOfOrderPacket), 1);
  EXPECT_EQ(acc.stats().clock_jumps_backward, 0);
  ASSERT_EQ(r.scans.size(), 1u);
  EXPECT_EQ(r.scans[0].packets, 9);
  EXPECT_TRUE(r.scans[0].flags & kScanGap);  // packet 7's slot is a hole
  expect_sorted_within_window(r.scans[0]);
}

TEST(ScanAccumulator, WholeScansPassStraightThroughSorted) {
  ScanAccumulator acc;  // kAuto: 100 ms messages are whole scans
  std::vector<AssembledScan> out;
  for (int k = 0; k < 3; ++k) {
    LidarPacket p = make_packet(kT0 + k * kWindow, 1000, 100'000);
    std::reverse(p.points.begin(), p.points.end());  // e.g. a PointCloud2 in azimuth order
    acc.add(p, out);
    ASSERT_EQ(out.size(), static_cast<size_t>(k + 1));  // emitted immediately
  }
  for (const auto& s : out) {
    EXPECT_TRUE(s.flags & kScanPassThrough);
    EXPECT_EQ(s.packets, 1);
    EXPECT_EQ(s.scan.points.size(), 1000u);
    expect_sorted_within_window(s);
    EXPECT_EQ(s.scan.end_ns - s.scan.start_ns, 999 * 100'000);
  }
  EXPECT_EQ(acc.stats().passthrough_scans, 3);
  // A missing 10 Hz scan is a gap before the next one.
  acc.add(make_packet(kT0 + 4 * kWindow, 1000, 100'000), out);
  EXPECT_TRUE(out.back().flags & kScanGap);
}

TEST(ScanAccumulator, PassThroughModeNeverGroups) {
  AccumulatorParams p;
  p.mode = AccumulationMode::kPassThrough;
  ScanAccumulator acc(p);
  const StreamRun r = feed(acc, kT0, range(0, 4));
  ASSERT_EQ(r.scans.size(), 4u);
  for (const auto& s : r.scans)
    EXPECT_EQ(s.scan.points.size(), static_cast<size_t>(kPointsPerPacket));
}

TEST(ScanAccumulator, LongWindowKeepsOffsetsBeyondUint32) {
  AccumulatorParams p;
  p.mode = AccumulationMode::kWindow;
  p.window_ns = 10'000'000'000LL;  // 10 s window: offsets exceed 2^32 ns = 4.29 s
  ScanAccumulator acc(p);
  const StreamRun r = feed(acc, kT0, range(0, 1000));
  ASSERT_EQ(r.scans.size(), 1u);
  const int64_t span = r.scans[0].scan.end_ns - r.scans[0].scan.start_ns;
  EXPECT_EQ(span, 10'000'000'000LL - kPointDtNs);
  EXPECT_GT(span, static_cast<int64_t>(std::numeric_limits<uint32_t>::max()));
}

TEST(ScanAccumulator, CorruptPointTimesAndEmptyPacketsAreDropped) {
  ScanAccumulator acc;
  std::vector<AssembledScan> out;
  LidarPacket p = livox_packet(kT0, 0);
  p.points[50].t_ns = 0;  // corrupt offset
  acc.add(p, out);
  acc.add(LidarPacket{kT0 + kPacketNs, {}}, out);
  acc.flush(out);
  EXPECT_EQ(acc.stats().bad_time_points, 1);
  EXPECT_EQ(acc.stats().empty_packets, 1);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].scan.points.size(), static_cast<size_t>(kPointsPerPacket - 1));
  EXPECT_EQ(out[0].scan.start_ns, kT0);
}

TEST(ScanAccumulator, PointBoundTruncatesInsteadOfGrowing) {
  AccumulatorParams p;
  p.max_points_per_scan = 250;
  ScanAccumulator acc(p);
  const StreamRun r = feed(acc, kT0, range(0, 10));
  ASSERT_EQ(r.scans.size(), 1u);
  EXPECT_EQ(r.scans[0].scan.points.size(), 200u);
  EXPECT_TRUE(r.scans[0].flags & kScanTruncated);
  EXPECT_EQ(acc.stats().overflow_packets, 8);
}

TEST(ScanAccumulator, JitteredPacketJustBeforeAnEarlyClosedBoundaryJoinsNextWindow) {
  ScanAccumulator acc;
  std::vector<AssembledScan> out;
  for (int k = 0; k < 10; ++k) acc.add(livox_packet(kT0, k), out);
  ASSERT_EQ(out.size(), 1u);
  // Next packet starts 50 µs before the boundary of the window that already closed.
  acc.add(make_packet(kT0 + kWindow - 50'000, kPointsPerPacket, kPointDtNs), out);
  acc.flush(out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].window_start_ns, kT0 + kWindow);
  EXPECT_EQ(acc.stats().out_of_order_packets, 0);
}

TEST(ScanAccumulator, RejectsInconsistentParams) {
  AccumulatorParams p;
  p.window_ns = 0;
  EXPECT_THROW(ScanAccumulator{p}, std::invalid_argument);
  p = {};
  p.close_tolerance_ns = p.window_ns;
  EXPECT_THROW(ScanAccumulator{p}, std::invalid_argument);
  p = {};
  p.backward_confirm_packets = 0;
  EXPECT_THROW(ScanAccumulator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace frlio::core
