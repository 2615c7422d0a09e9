// IMU sampling: truth from the flat trajectory, then bias, noise, vibration, saturation, units.
#include "sim/imu_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace frlio::sim {
namespace {

Eigen::Vector3d gaussian3(RandomStream& r) {
  return {r.gaussian(), r.gaussian(), r.gaussian()};
}

}  // namespace

int64_t ImuModelConfig::period_ns() const {
  return std::llround(1e9 / rate_hz);
}

void ImuModelConfig::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("ImuModelConfig: " + what);
  };
  if (!(rate_hz >= 10 && rate_hz <= 5000)) fail("rate_hz must be in [10, 5000]");
  if (!(jitter_sigma_s >= 0 && jitter_sigma_s < 0.1 / rate_hz)) {
    fail("jitter_sigma_s must be in [0, 0.1 / rate_hz)");
  }
  for (double v : {gyro_noise_density, acc_noise_density, gyro_bias_random_walk,
                   acc_bias_random_walk, gyro_turn_on_bias_sigma, acc_turn_on_bias_sigma,
                   vibration_acc_m_s2, vibration_gyro_rad_s, second_harmonic_ratio}) {
    if (!(v >= 0 && std::isfinite(v))) fail("noise/vibration parameters must be finite and >= 0");
  }
  if (!(gyro_saturation_rad_s > 0 && acc_saturation_m_s2 > kGravity_m_s2)) {
    fail("saturation limits must be > 0 (acc > 1 g)");
  }
  for (double f : rotor_hz) {
    if (!(f > 0 && f < 1000)) fail("rotor_hz must be in (0, 1000)");
  }
}

ImuModel::ImuModel(ImuModelConfig config, const Trajectory& trajectory, int64_t start_ns,
                   uint64_t seed)
    : config_(std::move(config)),
      trajectory_(trajectory),
      start_ns_(start_ns),
      noise_rng_(seed, "imu.noise"),
      jitter_rng_(seed, "imu.jitter") {
  config_.validate();
  RandomStream setup(seed, "imu.setup");
  if (config_.noise) {
    b_g_ = config_.gyro_turn_on_bias_sigma * gaussian3(setup);
    b_a_ = config_.acc_turn_on_bias_sigma * gaussian3(setup);
  }
  RandomStream vib(seed, "imu.vibration");
  for (int r = 0; r < 4; ++r) {
    for (int h = 0; h < 2; ++h) {
      Harmonic& hm = harmonics_[2 * r + h];
      const double scale = h == 0 ? 1.0 : config_.second_harmonic_ratio;
      // Small shaft-rate variation per seed (±1 Hz) keeps the aliases seed-specific.
      hm.freq_hz = (h + 1) * (config_.rotor_hz[r] + (2 * vib.uniform() - 1));
      hm.phase_rad = 2 * std::numbers::pi * vib.uniform();
      // Mostly vertical (thrust axis), some lateral shake; gyro: mostly roll/pitch rocking.
      Eigen::Vector3d a(0.3 * (2 * vib.uniform() - 1), 0.3 * (2 * vib.uniform() - 1), 1.0);
      Eigen::Vector3d g(2 * vib.uniform() - 1, 2 * vib.uniform() - 1,
                        0.3 * (2 * vib.uniform() - 1));
      hm.acc_dir = scale * config_.vibration_acc_m_s2 * a;
      hm.gyro_dir = scale * config_.vibration_gyro_rad_s * g.normalized();
    }
  }
}

void ImuModel::ideal(double t_s, Eigen::Vector3d& gyro, Eigen::Vector3d& specific_force) const {
  const TruthState s = trajectory_.state(t_s);
  gyro = s.omega_i;
  specific_force = s.specific_force_i();
}

void ImuModel::vibration(double t_s, Eigen::Vector3d& gyro, Eigen::Vector3d& acc) const {
  gyro.setZero();
  acc.setZero();
  if (!config_.vibration) return;
  for (const auto& h : harmonics_) {
    const double s = std::sin(2 * std::numbers::pi * h.freq_hz * t_s + h.phase_rad);
    acc += s * h.acc_dir;
    gyro += s * h.gyro_dir;
  }
}

core::ImuSample ImuModel::sample(int64_t k) {
  if (k != next_k_) throw std::logic_error("ImuModel::sample: samples must be drawn in order");
  ++next_k_;
  const int64_t period = config_.period_ns();
  int64_t t_rel_ns = k * period;
  if (config_.noise && config_.jitter_sigma_s > 0) {
    const double j = std::clamp(config_.jitter_sigma_s * jitter_rng_.gaussian(),
                                -0.4 / config_.rate_hz, 0.4 / config_.rate_hz);
    t_rel_ns += std::llround(j * 1e9);
  }
  const double t_s = static_cast<double>(t_rel_ns) * 1e-9;
  Eigen::Vector3d gyro, acc, vg, va;
  ideal(t_s, gyro, acc);
  vibration(t_s, vg, va);
  gyro += vg;
  acc += va;
  if (config_.noise) {
    const double dt = 1.0 / config_.rate_hz;
    gyro += b_g_ + config_.gyro_noise_density / std::sqrt(dt) * gaussian3(noise_rng_);
    acc += b_a_ + config_.acc_noise_density / std::sqrt(dt) * gaussian3(noise_rng_);
    b_g_ += config_.gyro_bias_random_walk * std::sqrt(dt) * gaussian3(noise_rng_);
    b_a_ += config_.acc_bias_random_walk * std::sqrt(dt) * gaussian3(noise_rng_);
  }
  const double gs = config_.gyro_saturation_rad_s, as = config_.acc_saturation_m_s2;
  gyro = gyro.cwiseMax(-gs).cwiseMin(gs);
  acc = acc.cwiseMax(-as).cwiseMin(as);
  core::ImuSample out;
  out.t_ns = start_ns_ + t_rel_ns;
  out.gyro_rad_s = gyro;
  out.acc_raw = config_.acc_in_g ? Eigen::Vector3d(acc / kGravity_m_s2) : acc;
  return out;
}

}  // namespace frlio::sim
