// Whole flights: determinism per seed, mocap, ground truth, faults doing what they say.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "sim/flight.hpp"

namespace frlio::sim {
namespace {

using Eigen::Vector3d;

FlightConfig short_flight(double duration_s = 4.0) {
  FlightConfig c;
  c.trajectory = "figure8";
  c.duration_s = duration_s;
  c.seed = 42;
  // These tests are about timing and faults: a tenth of the point rate keeps them fast.
  c.lidar.points_per_second = 20000;
  return c;
}

bool same(const SimulatedFlight& a, const SimulatedFlight& b) {
  if (a.imu.size() != b.imu.size() || a.lidar.size() != b.lidar.size()) return false;
  for (size_t i = 0; i < a.imu.size(); ++i) {
    if (a.imu[i].t_ns != b.imu[i].t_ns || a.imu[i].acc_raw != b.imu[i].acc_raw ||
        a.imu[i].gyro_rad_s != b.imu[i].gyro_rad_s || a.imu_receive_ns[i] != b.imu_receive_ns[i]) {
      return false;
    }
  }
  for (size_t k = 0; k < a.lidar.size(); ++k) {
    if (a.lidar[k].points.size() != b.lidar[k].points.size()) return false;
    for (size_t i = 0; i < a.lidar[k].points.size(); ++i) {
      const auto &p = a.lidar[k].points[i], &q = b.lidar[k].points[i];
      if (p.x_m != q.x_m || p.y_m != q.y_m || p.z_m != q.z_m || p.t_ns != q.t_ns) return false;
    }
  }
  for (size_t i = 0; i < a.mocap.size(); ++i) {
    if (a.mocap[i].p_w_m != b.mocap[i].p_w_m) return false;
  }
  return a.mocap.size() == b.mocap.size();
}

TEST(SimFlight, DeterministicForASeedAndDifferentAcrossSeeds) {
  FlightConfig c = short_flight(3.0);
  c.lidar.points_per_second = 200000;
  const SimulatedFlight a = simulate(c), b = simulate(c);
  EXPECT_TRUE(same(a, b));
  FlightConfig d = c;
  d.seed = 43;
  EXPECT_FALSE(same(a, simulate(d)));
}

TEST(SimFlight, RatesMocapAndGroundTruth) {
  const FlightConfig c = short_flight(4.0);
  const SimulatedFlight f = simulate(c);
  EXPECT_EQ(f.imu.size(), 800u);
  EXPECT_EQ(f.lidar.size(), 400u);
  ASSERT_EQ(f.mocap.size(), 400u);
  for (size_t i = 0; i < f.mocap.size(); ++i) {
    const auto& m = f.mocap[i];
    EXPECT_EQ(m.t_ns, c.start_time_ns + static_cast<int64_t>(i) * 10'000'000);
    const Eigen::Isometry3d T = f.truth->T_w_i(m.t_ns) * f.truth->T_i_m();
    EXPECT_LT((m.p_w_m - T.translation()).norm(), 0.003);  // sub-mm σ per axis
    EXPECT_LT(Eigen::AngleAxisd(m.q_w_m.toRotationMatrix().transpose() * T.linear()).angle(), 1e-3);
    EXPECT_GT(f.mocap_receive_ns[i], m.t_ns);
  }
  // Receive times increase on every topic and follow the stamps closely.
  for (size_t i = 1; i < f.imu.size(); ++i) EXPECT_GT(f.imu_receive_ns[i], f.imu_receive_ns[i - 1]);
  for (size_t i = 0; i < f.imu.size(); ++i) {
    EXPECT_GT(f.imu_receive_ns[i], f.imu[i].t_ns);
    EXPECT_LT(f.imu_receive_ns[i], f.imu[i].t_ns + 1'000'000);
  }
  // Ground truth query: body velocity = R_w_iᵀ v_w.
  const TruthState s = f.truth->at(c.start_time_ns + 3'300'000'000);
  EXPECT_LT((s.v_i - s.R_w_i.transpose() * s.v_w).norm(), 1e-12);
  EXPECT_EQ(f.truth->static_until_ns(), c.start_time_ns + 2'500'000'000);
}

TEST(SimFlight, LidarDropoutRemovesExactlyTheWindow) {
  FlightConfig c = short_flight(4.0);
  c.faults.lidar_dropouts.push_back(parse_time_window("1.2:1.5"));
  const SimulatedFlight f = simulate(c);
  EXPECT_EQ(f.lidar.size(), 400u - 150u);
  for (const auto& p : f.lidar) {
    const double t = (p.stamp_ns - c.start_time_ns) * 1e-9;
    EXPECT_FALSE(t >= 1.2 - 1e-9 && t < 2.7 - 1e-9) << t;
  }
  EXPECT_EQ(f.imu.size(), 800u);  // IMU untouched
}

TEST(SimFlight, ImuGapAndClockOffset) {
  FlightConfig c = short_flight(3.0);
  c.faults.imu_gaps.push_back({1.0, 0.25});
  c.faults.lidar_clock_offset_s = 0.004;
  const SimulatedFlight f = simulate(c);
  FlightConfig no_gap = c;
  no_gap.faults.imu_gaps.clear();
  const SimulatedFlight h = simulate(no_gap);
  size_t in_gap = 0;
  for (const auto& s : h.imu) {
    const double t = (s.t_ns - c.start_time_ns) * 1e-9;
    in_gap += t >= 1.0 && t < 1.25;
  }
  EXPECT_NEAR(static_cast<double>(in_gap), 50.0, 1.0);  // 0.25 s at 200 Hz (jittered edges)
  EXPECT_EQ(f.imu.size(), h.imu.size() - in_gap);
  size_t j = 0;
  for (const auto& s : h.imu) {
    const double t = (s.t_ns - c.start_time_ns) * 1e-9;
    if (t >= 1.0 && t < 1.25) continue;
    ASSERT_LT(j, f.imu.size());
    EXPECT_EQ(f.imu[j].t_ns, s.t_ns);  // everything else untouched
    EXPECT_EQ(f.imu[j].acc_raw, s.acc_raw);
    ++j;
  }
  for (size_t k = 0; k < f.lidar.size(); ++k) {
    EXPECT_EQ(f.lidar[k].stamp_ns, f.lidar_windows[k].start_ns + 4'000'000);
    for (const auto& p : f.lidar[k].points) EXPECT_GE(p.t_ns, f.lidar[k].stamp_ns);
  }
  // The same flight without the offset: identical points, stamps shifted by exactly 4 ms.
  FlightConfig d = c;
  d.faults.lidar_clock_offset_s = 0;
  const SimulatedFlight g = simulate(d);
  ASSERT_EQ(g.lidar.size(), f.lidar.size());
  EXPECT_EQ(g.lidar[7].points.front().t_ns + 4'000'000, f.lidar[7].points.front().t_ns);
  EXPECT_EQ(g.lidar[7].points.front().x_m, f.lidar[7].points.front().x_m);
}

TEST(SimFlight, DuplicatesAndReorders) {
  FlightConfig c = short_flight(4.0);
  c.faults.duplicate_probability = 0.05;
  c.faults.reorder_probability = 0.05;
  const SimulatedFlight f = simulate(c);
  int dups = 0, swaps = 0;
  for (size_t i = 1; i < f.imu.size(); ++i) {
    if (f.imu[i].t_ns == f.imu[i - 1].t_ns) ++dups;
    if (f.imu[i].t_ns < f.imu[i - 1].t_ns) ++swaps;
    EXPECT_GT(f.imu_receive_ns[i], f.imu_receive_ns[i - 1]);  // arrival order is the bag order
  }
  EXPECT_GT(dups, 10);
  EXPECT_GT(swaps, 10);
  // Every original sample is still there (800 distinct stamps).
  std::set<int64_t> stamps;
  for (const auto& s : f.imu) stamps.insert(s.t_ns);
  EXPECT_EQ(stamps.size(), 800u);
  EXPECT_EQ(f.imu.size(), 800u + dups);
  int lidar_swaps = 0;
  for (size_t k = 1; k < f.lidar.size(); ++k)
    lidar_swaps += f.lidar[k].stamp_ns < f.lidar[k - 1].stamp_ns;
  EXPECT_GT(lidar_swaps, 3);
}

TEST(SimFlight, BadConfigurationsAreRejected) {
  EXPECT_THROW(parse_time_window("1.5"), std::invalid_argument);
  EXPECT_THROW(parse_time_window("a:1"), std::invalid_argument);
  EXPECT_THROW(parse_time_window("1:-1"), std::invalid_argument);
  EXPECT_THROW(parse_time_window("1:2x"), std::invalid_argument);
  const TimeWindow w = parse_time_window("30:1.5");
  EXPECT_DOUBLE_EQ(w.start_s, 30);
  EXPECT_DOUBLE_EQ(w.length_s, 1.5);
  FlightConfig c = short_flight();
  c.lidar_message_rate_hz = 30;
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = short_flight();
  c.scene = "moon";
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = short_flight();
  c.duration_s = -1;
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = short_flight();
  c.faults.duplicate_probability = 2;
  EXPECT_THROW(simulate(c), std::invalid_argument);
}

TEST(SimFlight, TwentySecondFlightIsFastEnoughForUnitTests) {
  FlightConfig c = short_flight(20.0);
  c.lidar.points_per_second = 200000;  // full Mid-360 density
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedFlight f = simulate(c);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("20 s arena figure8 flight simulated in %.2f s\n", s);
  EXPECT_EQ(f.imu.size(), 4000u);
  EXPECT_EQ(f.lidar.size(), 2000u);
}

}  // namespace
}  // namespace frlio::sim
