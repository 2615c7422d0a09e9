// IMU model self-checks: dead-reckoning the ideal IMU reproduces ground truth, static specific
// force is 1 g, units, noise statistics, vibration aliasing, saturation, jitter.
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sim/imu_model.hpp"
#include "sim/scenes.hpp"
#include "sim/trajectories.hpp"

namespace frlio::sim {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr int64_t kStart = 1'000'000'000'000;

ImuModelConfig ideal_config() {
  ImuModelConfig c;
  c.noise = false;
  c.vibration = false;
  return c;
}

struct Deriv {
  Vector3d dp, dv;
  Eigen::Vector4d dq;
};

// Kinematics driven by measured (gyro, specific force): q̇ = ½ q ⊗ ω, v̇ = R f + g, ṗ = v.
Deriv kinematics(const Quaterniond& q, const Vector3d& v, const Vector3d& w, const Vector3d& f) {
  const Quaterniond qd = q * Quaterniond(0, w.x(), w.y(), w.z());
  return {v, q.toRotationMatrix() * f + Vector3d(0, 0, -kGravity_m_s2),
          0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z())};
}

TEST(SimImu, IdealImuDeadReckoningReproducesGroundTruthOverTenSecondsOfFigure8) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("figure8", spec.volume, 20.0);
  ImuModel imu(ideal_config(), tr, kStart, 1);
  std::vector<core::ImuSample> s;
  for (int k = 0; k <= 3000; ++k) s.push_back(imu.sample(k));
  // RK4 over 10 ms steps with the samples at t, t + 5 ms (midpoint) and t + 10 ms, from 4 s on.
  const int k0 = 800, k1 = 800 + 2000;
  TruthState x0 = tr.state(k0 * 0.005);
  Quaterniond q(x0.R_w_i);
  Vector3d v = x0.v_w, p = x0.p_w_i;
  const double h = 0.01;
  for (int k = k0; k < k1; k += 2) {
    auto in = [&](int i, Vector3d& w, Vector3d& f) {
      w = s[i].gyro_rad_s;
      f = s[i].acc_raw * kGravity_m_s2;  // published in g
    };
    Vector3d w0, f0, w1, f1, w2, f2;
    in(k, w0, f0);
    in(k + 1, w1, f1);
    in(k + 2, w2, f2);
    auto add = [](const Quaterniond& q, const Eigen::Vector4d& d, double s) {
      return Quaterniond(q.w() + s * d[0], q.x() + s * d[1], q.y() + s * d[2], q.z() + s * d[3]);
    };
    const Deriv a = kinematics(q, v, w0, f0);
    const Deriv b = kinematics(add(q, a.dq, h / 2), v + h / 2 * a.dv, w1, f1);
    const Deriv c = kinematics(add(q, b.dq, h / 2), v + h / 2 * b.dv, w1, f1);
    const Deriv d = kinematics(add(q, c.dq, h), v + h * c.dv, w2, f2);
    p += h / 6 * (a.dp + 2 * b.dp + 2 * c.dp + d.dp);
    v += h / 6 * (a.dv + 2 * b.dv + 2 * c.dv + d.dv);
    q = add(q, a.dq + 2 * b.dq + 2 * c.dq + d.dq, h / 6).normalized();
  }
  const TruthState x1 = tr.state(k1 * 0.005);
  EXPECT_LT((p - x1.p_w_i).norm(), 0.005);
  const double angle_deg =
      Eigen::AngleAxisd(q.toRotationMatrix().transpose() * x1.R_w_i).angle() * 180 / M_PI;
  EXPECT_LT(angle_deg, 0.05);
  // Much better than required in fact; record it for docs/sim.md.
  std::printf("dead reckoning over 10 s: position error %.3g m, attitude error %.3g deg\n",
              (p - x1.p_w_i).norm(), angle_deg);
  // The trajectory actually moved a lot in those 10 s.
  EXPECT_GT((x1.p_w_i - x0.p_w_i).norm() + (x1.v_w - x0.v_w).norm(), 0.5);
}

TEST(SimImu, StaticSpecificForceNormIsOneG) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("hover", spec.volume, 20.0);
  {
    ImuModel ideal(ideal_config(), tr, kStart, 3);
    Vector3d mean = Vector3d::Zero();
    for (int k = 0; k < 400; ++k) mean += ideal.sample(k).acc_raw / 400;
    EXPECT_NEAR(mean.norm(), 1.0, 1e-12);
    EXPECT_NEAR(mean.z(), 1.0, 1e-12);  // level at rest: body z up
  }
  // White noise and vibration on, biases off: the mean over the 2.5 s rest is still 1 g.
  ImuModelConfig c;
  c.acc_turn_on_bias_sigma = c.gyro_turn_on_bias_sigma = 0;
  c.acc_bias_random_walk = c.gyro_bias_random_walk = 0;
  ImuModel noisy(c, tr, kStart, 3);
  Vector3d mean = Vector3d::Zero();
  for (int k = 0; k < 500; ++k) mean += noisy.sample(k).acc_raw / 500;
  EXPECT_NEAR(mean.norm(), 1.0, 1e-3);
}

TEST(SimImu, UnitsAndWhiteNoiseMatchTheDensities) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("hover", spec.volume, 20.0);
  ImuModelConfig c;
  c.vibration = false;
  c.acc_in_g = false;
  c.acc_bias_random_walk = c.gyro_bias_random_walk = 0;
  ImuModel imu(c, tr, kStart, 11);
  const int n = 480;  // the 2.4 s rest
  std::vector<core::ImuSample> s;
  for (int k = 0; k < n; ++k) s.push_back(imu.sample(k));
  Vector3d ma = Vector3d::Zero(), mg = Vector3d::Zero();
  for (const auto& x : s) {
    ma += x.acc_raw / n;
    mg += x.gyro_rad_s / n;
  }
  double va = 0, vg = 0;
  for (const auto& x : s) {
    va += (x.acc_raw - ma).squaredNorm() / (3 * (n - 1));
    vg += (x.gyro_rad_s - mg).squaredNorm() / (3 * (n - 1));
  }
  EXPECT_NEAR(ma.z(), kGravity_m_s2 + imu.acc_bias().z(), 0.01);  // m/s² by option
  EXPECT_NEAR(std::sqrt(va), c.acc_noise_density * std::sqrt(c.rate_hz),
              0.1 * c.acc_noise_density * std::sqrt(c.rate_hz));
  EXPECT_NEAR(std::sqrt(vg), c.gyro_noise_density * std::sqrt(c.rate_hz),
              0.1 * c.gyro_noise_density * std::sqrt(c.rate_hz));
  // Turn-on bias is drawn per seed and shows in the gyro mean at rest.
  EXPECT_NEAR(mg.x(), imu.gyro_bias().x(), 5e-4);
  EXPECT_GT(imu.gyro_bias().norm(), 0.0);
}

TEST(SimImu, BiasRandomWalkGrowsLikeSqrtTime) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("hover", spec.volume, 200.0);
  ImuModelConfig c;
  c.vibration = false;
  c.acc_turn_on_bias_sigma = c.gyro_turn_on_bias_sigma = 0;
  // Across 64 seeds, var(b_g(T)) = σ_rw² T per axis.
  const double T = 20.0;
  const int n = static_cast<int>(T * c.rate_hz);
  double var = 0;
  const int seeds = 64;
  for (int seed = 0; seed < seeds; ++seed) {
    ImuModel imu(c, tr, kStart, seed);
    for (int k = 0; k < n; ++k) imu.sample(k);
    var += imu.gyro_bias().squaredNorm() / (3 * seeds);
  }
  const double expected = c.gyro_bias_random_walk * c.gyro_bias_random_walk * T;
  EXPECT_NEAR(var, expected, 0.35 * expected);
}

TEST(SimImu, VibrationIsSampledAtTheInstantsAndAliases) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("hover", spec.volume, 20.0);
  ImuModelConfig c;
  c.noise = false;
  c.acc_in_g = false;
  ImuModel imu(c, tr, kStart, 5);
  ImuModel ideal(ideal_config(), tr, kStart, 5);
  const int n = 400;  // 2 s at rest
  std::vector<double> z(n);
  for (int k = 0; k < n; ++k) {
    const core::ImuSample s = imu.sample(k);
    Vector3d vg, va;
    imu.vibration(k * 0.005, vg, va);
    const Vector3d clean = ideal.sample(k).acc_raw * kGravity_m_s2;
    EXPECT_LT((s.acc_raw - clean - va).norm(), 1e-9);
    z[k] = s.acc_raw.z() - kGravity_m_s2;
  }
  // Rotor content at 117-129 Hz and 234-258 Hz must appear below Nyquist at 71-83 Hz and
  // 34-66 Hz; with no content near 10-25 Hz.
  auto power = [&](double f) {
    std::complex<double> acc = 0;
    for (int k = 0; k < n; ++k) acc += z[k] * std::polar(1.0, -2 * M_PI * f * k * 0.005);
    return std::norm(acc) / n;
  };
  double alias_band = 0, low_band = 0;
  for (double f = 71; f <= 83; f += 0.5) alias_band = std::max(alias_band, power(f));
  for (double f = 10; f <= 25; f += 0.5) low_band = std::max(low_band, power(f));
  EXPECT_GT(alias_band, 50 * low_band);
  double rms = 0;
  for (double x : z) rms += x * x / n;
  EXPECT_GT(std::sqrt(rms), 1.0);  // "a few m/s²"
  EXPECT_LT(std::sqrt(rms), 5.0);
}

TEST(SimImu, SaturationJitterAndOrder) {
  const SceneSpec spec = make_scene("arena");
  const Trajectory tr = make_trajectory("hover", spec.volume, 20.0);
  // Saturation: aggressive flight exceeds 10 m/s² of specific force, yaw sweeps exceed 0.5 rad/s.
  ImuModelConfig c = ideal_config();
  c.acc_saturation_m_s2 = 10.0;
  c.gyro_saturation_rad_s = 0.5;
  c.acc_in_g = false;
  const Trajectory agg = make_trajectory("aggressive", spec.volume, 20.0);
  const Trajectory yaw = make_trajectory("yaw_sweep", spec.volume, 20.0);
  ImuModel sat_a(c, agg, kStart, 1), sat_g(c, yaw, kStart, 1);
  double max_acc = 0, max_gyro = 0, max_true_acc = 0, max_true_gyro = 0;
  for (int k = 0; k < 4000; ++k) {
    const core::ImuSample a = sat_a.sample(k), g = sat_g.sample(k);
    max_acc = std::max(max_acc, a.acc_raw.cwiseAbs().maxCoeff());
    max_gyro = std::max(max_gyro, g.gyro_rad_s.cwiseAbs().maxCoeff());
    max_true_acc =
        std::max(max_true_acc, agg.state(k * 0.005).specific_force_i().cwiseAbs().maxCoeff());
    max_true_gyro = std::max(max_true_gyro, yaw.state(k * 0.005).omega_i.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_true_acc, 10.5);
  EXPECT_GT(max_true_gyro, 3.0);
  EXPECT_DOUBLE_EQ(max_acc, 10.0);
  EXPECT_DOUBLE_EQ(max_gyro, 0.5);
  ImuModelConfig j;
  j.jitter_sigma_s = 200e-6;
  ImuModel jit(j, tr, kStart, 9);
  int64_t prev = -1;
  double max_dev = 0;
  for (int64_t k = 0; k < 1000; ++k) {
    const int64_t t = jit.sample(k).t_ns;
    EXPECT_GT(t, prev);
    prev = t;
    max_dev = std::max(max_dev, std::abs(static_cast<double>(t - kStart - k * 5'000'000)));
  }
  EXPECT_GT(max_dev, 100e3);  // jitter present (ns)
  EXPECT_LE(max_dev, 2e6);    // clamped at 40 % of the period
  EXPECT_THROW(jit.sample(5), std::logic_error);
  ImuModelConfig bad;
  bad.rate_hz = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::sim
