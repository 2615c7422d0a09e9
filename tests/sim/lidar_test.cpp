// Mid-360 model self-checks: points lie on surfaces at their own capture pose, packet timing,
// FoV and coverage of the non-repetitive pattern, range noise, range model.
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "sim/flight.hpp"
#include "sim/mid360.hpp"

namespace frlio::sim {
namespace {

using Eigen::Vector3d;

FlightConfig ideal_flight(const std::string& trajectory, double duration_s) {
  FlightConfig c;
  c.trajectory = trajectory;
  c.duration_s = duration_s;
  c.make_ideal();
  return c;
}

TEST(SimLidar, NoiseFreePointsLieOnSurfacesAtTheirOwnCapturePose) {
  const SimulatedFlight f = simulate(ideal_flight("aggressive", 5.5));
  const GroundTruth& gt = *f.truth;
  size_t checked = 0;
  double worst = 0, worst_at_stamp = 0;
  for (const auto& pkt : f.lidar) {
    const Eigen::Isometry3d T_w_l_stamp = gt.T_w_i(pkt.stamp_ns) * gt.T_i_l();
    for (size_t i = 0; i < pkt.points.size(); i += 5) {
      const auto& p = pkt.points[i];
      const Vector3d p_l(p.x_m, p.y_m, p.z_m);
      const Vector3d p_w = gt.T_w_i(p.t_ns) * gt.T_i_l() * p_l;
      worst = std::max(worst, gt.scene().distance_to_surface(p_w));
      worst_at_stamp = std::max(worst_at_stamp, gt.scene().distance_to_surface(T_w_l_stamp * p_l));
      ++checked;
    }
  }
  EXPECT_GT(checked, 200000u);
  EXPECT_LE(worst, 1e-6);
  // Motion distortion is real: using one pose per packet misplaces points by centimetres.
  EXPECT_GT(worst_at_stamp, 0.01);
}

TEST(SimLidar, PacketsTileTimeAndPointTimesAreMonotonic) {
  for (double rate : {100.0, 10.0}) {
    FlightConfig c = ideal_flight("figure8", 2.0);
    c.lidar_message_rate_hz = rate;
    const SimulatedFlight f = simulate(c);
    const int64_t period = static_cast<int64_t>(1e9 / rate);
    ASSERT_EQ(f.lidar.size(), static_cast<size_t>(2.0 * rate)) << rate;
    for (size_t k = 0; k < f.lidar.size(); ++k) {
      const auto& pkt = f.lidar[k];
      const LidarWindow& w = f.lidar_windows[k];
      EXPECT_EQ(w.start_ns, c.start_time_ns + static_cast<int64_t>(k) * period);
      EXPECT_EQ(w.end_ns - w.start_ns, period);
      if (k > 0) {
        EXPECT_EQ(w.start_ns, f.lidar_windows[k - 1].end_ns);  // no gap, no overlap
      }
      EXPECT_EQ(pkt.stamp_ns, w.start_ns);  // timebase = first slot time
      ASSERT_FALSE(pkt.points.empty());
      int64_t prev = pkt.stamp_ns - 1;
      for (const auto& p : pkt.points) {
        EXPECT_GT(p.t_ns, prev);
        EXPECT_LT(p.t_ns, w.end_ns);
        EXPECT_EQ((p.t_ns - c.start_time_ns) % 5000, 0);  // 200 kHz firing slots
        prev = p.t_ns;
      }
      // Closed hall: almost every slot returns (grazing floor returns are lost).
      EXPECT_GT(pkt.points.size(), static_cast<size_t>(0.9 * 200000 / rate));
      EXPECT_LE(pkt.points.size(), static_cast<size_t>(200000 / rate));
      EXPECT_GE(f.lidar_receive_ns[k], w.end_ns);
      EXPECT_LT(f.lidar_receive_ns[k], w.end_ns + 2'000'000);
    }
  }
}

// Fraction of 1° x 1° azimuth/elevation cells of the FoV hit by the pattern in `seconds`.
double coverage(const Mid360Config& c, double seconds, double t0_s = 0.0, double cell_deg = 1.0) {
  const int el_cells =
      static_cast<int>(std::lround((c.elevation_max_deg - c.elevation_min_deg) / cell_deg));
  const int az_cells = static_cast<int>(std::lround(360 / cell_deg));
  std::vector<char> hit(az_cells * el_cells, 0);
  const int64_t s0 = static_cast<int64_t>(t0_s * c.points_per_second);
  const int64_t n = static_cast<int64_t>(seconds * c.points_per_second);
  for (int64_t s = s0; s < s0 + n; ++s) {
    uint8_t line;
    const Vector3d d = mid360_direction(c, s, line);
    const double az = std::atan2(d.y(), d.x()) * 180 / M_PI + 180;
    const double el = std::asin(d.z()) * 180 / M_PI - c.elevation_min_deg;
    const int ia = std::min(az_cells - 1, static_cast<int>(az / cell_deg));
    const int ie = std::min(el_cells - 1, static_cast<int>(el / cell_deg));
    hit[ia * el_cells + ie] = 1;
  }
  double count = 0;
  for (char h : hit) count += h;
  return count / static_cast<double>(hit.size());
}

TEST(SimLidar, PatternCoversTheFovNonRepetitively) {
  Mid360Config c;
  const double c01 = coverage(c, 0.1), c1 = coverage(c, 1.0), c1b = coverage(c, 1.0, 7.3);
  const double f01 = coverage(c, 0.1, 0, 0.25), f1 = coverage(c, 1.0, 0, 0.25);
  RecordProperty("coverage_0_1s", std::to_string(c01));
  RecordProperty("coverage_1s", std::to_string(c1));
  std::printf(
      "coverage of 1 deg cells: 0.1 s %.4f, 1 s %.4f (from t = 7.3 s: %.4f); "
      "0.25 deg cells: 0.1 s %.4f, 1 s %.4f\n",
      c01, c1, c1b, f01, f1);
  // Measured (docs/sim.md): 1° cells 0.633 after 0.1 s, 1.000 after 1 s; 0.25° cells 0.058 / 0.456.
  EXPECT_GT(c1, 0.995);
  EXPECT_LT(c01, 0.7);     // a single 10 Hz scan is sparse ...
  EXPECT_GT(c1b, 0.995);   // ... and the pattern keeps filling in, wherever it starts
  EXPECT_GT(f1, 5 * f01);  // fine cells keep filling: nothing repeats within 1 s
  // Directions stay inside the FoV and lines cycle 0..3.
  for (int64_t s = 0; s < 20000; ++s) {
    uint8_t line;
    const Vector3d d = mid360_direction(c, s, line);
    EXPECT_EQ(line, s % 4);
    const double el = std::asin(d.z()) * 180 / M_PI;
    EXPECT_GE(el, c.elevation_min_deg - 1e-9);
    EXPECT_LE(el, c.elevation_max_deg + 1e-9);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
  // Non-repetitive: the pattern 0.1 s (one azimuth turn) later is not the same.
  uint8_t l;
  EXPECT_GT((mid360_direction(c, 0, l) - mid360_direction(c, 20060, l)).norm(), 1e-3);
}

TEST(SimLidar, RangeNoiseIsAlongTheRayWithTheConfiguredSigma) {
  FlightConfig a = ideal_flight("hover", 0.5);
  FlightConfig b = a;
  b.lidar_noise = true;
  const SimulatedFlight fa = simulate(a), fb = simulate(b);
  ASSERT_EQ(fa.lidar.size(), fb.lidar.size());
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (size_t k = 0; k < fa.lidar.size(); ++k) {
    ASSERT_EQ(fa.lidar[k].points.size(), fb.lidar[k].points.size());
    for (size_t i = 0; i < fa.lidar[k].points.size(); ++i) {
      const auto& p = fa.lidar[k].points[i];
      const auto& q = fb.lidar[k].points[i];
      const Vector3d u(p.x_m, p.y_m, p.z_m), v(q.x_m, q.y_m, q.z_m);
      EXPECT_LT((u.normalized() - v.normalized()).norm(), 1e-5);
      const double e = v.norm() - u.norm();
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, 0.02, 0.0005);
  EXPECT_NEAR(mean, 0.0, 0.0005);
}

TEST(SimLidar, RangeModelAndValidation) {
  Mid360Config c;
  EXPECT_DOUBLE_EQ(mid360_max_range(c, 50), 40.0);
  EXPECT_DOUBLE_EQ(mid360_max_range(c, 200), 70.0);
  EXPECT_DOUBLE_EQ(mid360_max_range(c, 2.5), 20.0);  // 40 · sqrt(0.25)
  EXPECT_NO_THROW(c.validate());
  c.R_i_l(0, 0) = 2;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(SimLidar, CorridorEndWallsAreOutOfRangeSoTheAxisIsDegenerate) {
  FlightConfig c = ideal_flight("hover", 0.5);
  c.scene = "corridor";
  const SimulatedFlight f = simulate(c);
  const GroundTruth& gt = *f.truth;
  size_t n = 0;
  for (const auto& pkt : f.lidar) {
    for (const auto& p : pkt.points) {
      const Vector3d p_w = gt.T_w_i(p.t_ns) * gt.T_i_l() * Vector3d(p.x_m, p.y_m, p.z_m);
      EXPECT_LT(std::abs(p_w.y()), 19.0);  // nothing from the dark end walls
      ++n;
    }
  }
  EXPECT_GT(n, 50000u);
}

}  // namespace
}  // namespace frlio::sim
