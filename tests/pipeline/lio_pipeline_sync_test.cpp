// LioPipeline synchronisation on crafted streams: LiDAR ahead of IMU, IMU gaps, out-of-order and
// duplicate IMU, clock resets, bounded queues, the estimator feeding contract.
#include "pipeline/lio_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace frlio::pipeline {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kT0 = 1'700'000'000'000'000'000LL;

core::ImuSample imu_at(int64_t t) {
  core::ImuSample s;
  s.t_ns = t;
  s.acc_raw = {0.0, 0.0, 1.0};  // at rest, in g
  return s;
}

/// 10 ms packet k of a stream at kT0: points on the walls of a 6 m box around the sensor.
core::LidarPacket packet(int k, int64_t t0 = kT0) {
  core::LidarPacket p;
  p.stamp_ns = t0 + k * 10 * kMs;
  for (int i = 0; i < 100; ++i) {
    core::LidarPoint q;
    q.t_ns = p.stamp_ns + i * 100'000;
    const double a = 0.0628 * (i + 100 * k);
    q.x_m = static_cast<float>(3.0 * std::cos(a));
    q.y_m = static_cast<float>(3.0 * std::sin(a));
    q.z_m = static_cast<float>(0.01 * (i % 50) - 0.25);
    p.points.push_back(q);
  }
  return p;
}

PipelineParams params() {
  PipelineParams p;
  p.preprocess.point_filter_num = 1;
  return p;
}

struct Recorder {
  std::vector<ScanOutput> scans;
  std::vector<int64_t> imu_seen;
  std::vector<std::string> order;  // "imu" / "scan" in observer call order
  void attach(LioPipeline& pl) {
    pl.set_scan_observer([this](const ScanOutput& o) {
      ScanOutput copy = o;
      copy.result.registered_points_w.clear();
      scans.push_back(std::move(copy));
      order.push_back("scan");
    });
    pl.set_imu_observer([this](const core::ImuSample& s) {
      imu_seen.push_back(s.t_ns);
      order.push_back("imu");
    });
  }
};

int count(const std::vector<PipelineEvent>& ev, PipelineEvent::Kind kind) {
  return static_cast<int>(
      std::count_if(ev.begin(), ev.end(), [&](const PipelineEvent& e) { return e.kind == kind; }));
}

TEST(LioPipelineSync, LidarAheadOfImuWaitsUntilImuCoversScanEnd) {
  LioPipeline pl(params());
  Recorder rec;
  rec.attach(pl);
  for (int t = 0; t <= 50; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k));  // scan [kT0, kT0+99.9 ms] complete
  EXPECT_EQ(pl.pending_scans(), 1u);
  EXPECT_TRUE(rec.scans.empty());
  for (int t = 55; t < 100; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  EXPECT_TRUE(rec.scans.empty()) << "IMU at 95 ms does not cover a scan ending at 99.9 ms";
  pl.add_imu(imu_at(kT0 + 100 * kMs));
  ASSERT_EQ(rec.scans.size(), 1u);
  EXPECT_EQ(pl.pending_scans(), 0u);
  const ScanOutput& s = rec.scans[0];
  EXPECT_EQ(s.end_ns, kT0 + 100 * kMs - 100'000);
  EXPECT_EQ(s.start_ns, kT0);
  EXPECT_EQ(s.packets, 10);
  EXPECT_EQ(s.preprocess.input, 1000);
  // 20 samples 0..95 ms are <= end; the one after (100 ms) is fed too.
  EXPECT_EQ(s.imu_samples_fed, 21);
  // The sample completing the scan reached the IMU observer before the scan observer ran.
  ASSERT_GE(rec.order.size(), 2u);
  EXPECT_EQ(rec.order[rec.order.size() - 2], "imu");
  EXPECT_EQ(rec.order.back(), "scan");
  EXPECT_EQ(pl.stats().scans_processed, 1);
}

TEST(LioPipelineSync, ImuAheadOfLidarProcessesImmediately) {
  LioPipeline pl(params());
  Recorder rec;
  rec.attach(pl);
  for (int t = 0; t <= 300; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 20; ++k) pl.add_lidar(packet(k));
  ASSERT_EQ(rec.scans.size(), 2u);
  EXPECT_EQ(rec.scans[0].imu_samples_fed, 21);
  EXPECT_EQ(rec.scans[1].imu_samples_fed, 20);  // 105..195 ms plus 200 ms
  EXPECT_EQ(rec.scans[1].index, 1);
}

TEST(LioPipelineSync, ImuGapIsReportedAndScansStillFlow) {
  PipelineParams p = params();
  p.sync.imu_gap_ns = 20 * kMs;
  LioPipeline pl(p);
  Recorder rec;
  rec.attach(pl);
  for (int t = 0; t <= 40; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int t = 160; t <= 400; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));  // 120 ms hole
  for (int k = 0; k < 30; ++k) pl.add_lidar(packet(k));
  const auto ev = pl.take_events();
  EXPECT_EQ(pl.stats().imu_gaps, 1);
  EXPECT_EQ(pl.stats().imu_gap_max_ns, 120 * kMs);
  ASSERT_EQ(count(ev, PipelineEvent::Kind::kImuGap), 1);
  const auto gap = std::find_if(ev.begin(), ev.end(), [](const PipelineEvent& e) {
    return e.kind == PipelineEvent::Kind::kImuGap;
  });
  EXPECT_EQ(gap->t_ns, kT0 + 40 * kMs);
  EXPECT_EQ(gap->value_ns, 120 * kMs);
  EXPECT_EQ(rec.scans.size(), 3u);  // the pipeline does not hide scans; the estimator judges
}

TEST(LioPipelineSync, OutOfOrderAndDuplicateImuAreDroppedAndCounted) {
  LioPipeline pl(params());
  Recorder rec;
  rec.attach(pl);
  for (int64_t t : {0, 5, 10, 10, 20, 15, 25, 30}) pl.add_imu(imu_at(kT0 + t * kMs));
  pl.add_imu(core::ImuSample{kT0 + 35 * kMs, {std::nan(""), 0, 0}, {0, 0, 1}});
  EXPECT_EQ(pl.stats().imu_in, 9);
  EXPECT_EQ(pl.stats().imu_duplicates, 1);
  EXPECT_EQ(pl.stats().imu_out_of_order, 1);
  EXPECT_EQ(pl.stats().imu_invalid, 1);
  EXPECT_EQ(pl.stats().imu_used, 6);
  const std::vector<int64_t> want = {
      kT0, kT0 + 5 * kMs, kT0 + 10 * kMs, kT0 + 20 * kMs, kT0 + 25 * kMs, kT0 + 30 * kMs};
  EXPECT_EQ(rec.imu_seen, want);
  const auto ev = pl.take_events();
  EXPECT_EQ(count(ev, PipelineEvent::Kind::kImuOutOfOrder), 1);
  EXPECT_EQ(count(ev, PipelineEvent::Kind::kImuDuplicate), 1);
  EXPECT_EQ(count(ev, PipelineEvent::Kind::kImuInvalid), 1);
}

TEST(LioPipelineSync, ImuClockResetRestartsTheEstimator) {
  LioPipeline pl(params());
  for (int t = 0; t <= 200; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k));
  EXPECT_EQ(pl.stats().scans_processed, 1);
  const int64_t t1 = kT0 - 5'000'000'000LL;
  for (int t = 0; t <= 200; t += 5) pl.add_imu(imu_at(t1 + t * kMs));
  EXPECT_EQ(pl.stats().imu_clock_jumps, 1);
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k, t1));
  const auto ev = pl.take_events();
  EXPECT_EQ(count(ev, PipelineEvent::Kind::kImuClockJump), 1);
  // The LiDAR accumulator saw its own backward jump and the new-clock scan was processed.
  EXPECT_EQ(pl.accumulator_stats().clock_jumps_backward, 1);
  EXPECT_EQ(pl.stats().scans_processed, 2);
}

TEST(LioPipelineSync, ScansWaitingTooLongForImuAreDroppedOldestFirst) {
  PipelineParams p = params();
  p.sync.max_pending_scans = 2;
  LioPipeline pl(p);
  Recorder rec;
  rec.attach(pl);
  pl.add_imu(imu_at(kT0 - 10 * kMs));
  for (int k = 0; k < 50; ++k) pl.add_lidar(packet(k));  // 5 scans, IMU stalled
  EXPECT_EQ(pl.stats().scans_dropped_no_imu, 3);
  EXPECT_EQ(pl.pending_scans(), 2u);
  for (int t = 0; t <= 600; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  ASSERT_EQ(rec.scans.size(), 2u);
  EXPECT_EQ(rec.scans[0].window_start_ns, kT0 + 300 * kMs);  // the two newest survived
}

TEST(LioPipelineSync, ScanEndingBeforeFirstImuIsDropped) {
  LioPipeline pl(params());
  for (int t = 150; t <= 300; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 20; ++k) pl.add_lidar(packet(k));
  EXPECT_EQ(pl.stats().scans_before_imu, 1);
  EXPECT_EQ(pl.stats().scans_processed, 1);
}

TEST(LioPipelineSync, FinishProcessesScansWithoutFullImuCoverage) {
  LioPipeline pl(params());
  for (int t = 0; t <= 150; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 18; ++k) pl.add_lidar(packet(k));  // second window still open
  EXPECT_EQ(pl.stats().scans_processed, 1);
  pl.finish();
  EXPECT_EQ(pl.stats().scans_processed, 2);
  EXPECT_EQ(pl.stats().scans_at_finish, 1);
}

TEST(LioPipelineSync, TimeOffsetShiftsImuIntoTheLidarClock) {
  PipelineParams p = params();
  p.estimator.time_offset_lidar_to_imu_s = 0.02;  // IMU stamps 20 ms late: t_lidar = t_imu - 20 ms
  LioPipeline pl(p);
  for (int t = 0; t <= 115; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k));
  EXPECT_EQ(pl.stats().scans_processed, 0) << "IMU 115 ms = 95 ms LiDAR time < 99.9 ms";
  pl.add_imu(imu_at(kT0 + 120 * kMs));
  EXPECT_EQ(pl.stats().scans_processed, 1);
}

TEST(LioPipelineSync, TimeSyncEnAppliesOneCoarseOffset) {
  PipelineParams p = params();
  p.time_sync_en = true;
  LioPipeline pl(p);
  const int64_t imu0 = kT0 - 100'000'000'000LL;  // IMU clock 100 s behind
  for (int t = 0; t <= 50; t += 5) pl.add_imu(imu_at(imu0 + t * kMs));
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k));
  const auto ev = pl.take_events();
  ASSERT_EQ(count(ev, PipelineEvent::Kind::kTimeSyncOffset), 1);
  EXPECT_EQ(pl.stats().time_sync_offset_ns, kT0 - (imu0 + 50 * kMs));
  for (int t = 55; t <= 150; t += 5) pl.add_imu(imu_at(imu0 + t * kMs));
  EXPECT_EQ(pl.stats().scans_processed, 1);
}

TEST(LioPipelineSync, StaleScanAfterLidarClockStepBackIsDropped) {
  LioPipeline pl(params());
  for (int t = 0; t <= 400; t += 5) pl.add_imu(imu_at(kT0 + t * kMs));
  for (int k = 0; k < 20; ++k) pl.add_lidar(packet(k));
  EXPECT_EQ(pl.stats().scans_processed, 2);
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k, kT0 - 2'000'000'000LL));  // LiDAR-only jump
  EXPECT_EQ(pl.stats().scans_dropped_stale, 1);
  EXPECT_EQ(pl.stats().scans_processed, 2);
}

TEST(LioPipelineSync, WaitingScansOfAnOldLidarTimebaseAreDroppedWhenItStepsBack) {
  LioPipeline pl(params());
  Recorder rec;
  rec.attach(pl);
  pl.add_imu(imu_at(kT0 - 5 * kMs));
  for (int k = 0; k < 20; ++k) pl.add_lidar(packet(k));  // two scans wait for IMU
  EXPECT_EQ(pl.pending_scans(), 2u);
  const int64_t t1 = kT0 - 2'000'000'000LL;
  for (int k = 0; k < 10; ++k) pl.add_lidar(packet(k, t1));  // timebase steps back 2 s
  EXPECT_EQ(pl.stats().scans_dropped_stale, 2);
  // The new-timebase scan ends before the only IMU sample: dropped as before-IMU, not waiting.
  EXPECT_EQ(pl.stats().scans_before_imu, 1);
  EXPECT_EQ(pl.pending_scans(), 0u);
}

}  // namespace
}  // namespace frlio::pipeline
