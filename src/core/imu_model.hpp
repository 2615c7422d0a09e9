// The IMU model: accelerometer unit normalisation and the discrete propagation of state and
// covariance (FAST-LIO2's kinematics with midpoint inputs). Non-mutating functions so the flight
// layer reuses exactly the estimator's model at IMU rate.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "core/estimator_params.hpp"
#include "core/nav_state.hpp"
#include "core/sensor_types.hpp"

namespace frlio::core {

/// Converts raw accelerometer values to m/s². Decided once at init from the static mean norm and
/// then applied identically by every consumer (estimator, deskew, flight layer), never twice.
class AccelNormaliser {
 public:
  /// Identity (raw values are already m/s²).
  AccelNormaliser() = default;
  /// From the static mean specific-force norm in raw units. kAuto: norm < 4 means g, else m/s².
  /// With rescale_to_gravity the scale makes the static norm exactly gravity_m_s2 (FAST-LIO's
  /// 9.81/|ā|, which also absorbs accelerometer scale error); otherwise the pure unit factor.
  static AccelNormaliser from_static_mean(double mean_norm_raw, AccelerationUnit unit,
                                          double gravity_m_s2, bool rescale_to_gravity);
  /// Unit the raw data was found (or declared) to be in: kG or kMetersPerSecond2.
  [[nodiscard]] AccelerationUnit unit() const { return unit_; }
  /// Multiplier raw → m/s².
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] Eigen::Vector3d to_m_s2(const Eigen::Vector3d& acc_raw) const {
    return acc_raw * scale_;
  }

 private:
  AccelerationUnit unit_ = AccelerationUnit::kMetersPerSecond2;
  double scale_ = 1.0;
};

/// IMU input held over one interval (midpoint of the two bounding samples), SI units.
struct ImuInput {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2 = Eigen::Vector3d::Zero();
};

/// Midpoint input of two consecutive samples, acceleration normalised.
[[nodiscard]] ImuInput midpoint_input(const ImuSample& a, const ImuSample& b,
                                      const AccelNormaliser& normaliser);

/// One discrete step of the kinematics over dt_s (may be negative for back-extrapolation):
/// ω = ω_m − b_g, a_w = R (a_m − b_a) + g, R' = R Exp(ω dt), p' = p + v dt + ½ a_w dt²,
/// v' = v + a_w dt; biases, gravity and extrinsic constant. t_ns advances by round(dt·1e9).
[[nodiscard]] NavState integrate(const NavState& x, const ImuInput& u, double dt_s);

/// Propagates x (at x.t_ns) to b.t_ns with the midpoint input of samples a and b over
/// [max(a.t_ns, x.t_ns), b.t_ns]. Returns x unchanged if b is not after x. The flight layer's
/// IMU-rate propagation.
[[nodiscard]] NavState propagate_state(const NavState& x, const ImuSample& a, const ImuSample& b,
                                       const AccelNormaliser& normaliser);

/// Error-state transition of `integrate`: δx' = F_x δx + F_w w, w = [n_g n_a n_bg n_ba].
struct PropagationJacobians {
  StateMatrix F_x;
  Eigen::Matrix<double, kStateDim, 12> F_w;
};
[[nodiscard]] PropagationJacobians propagation_jacobians(const NavState& x, const ImuInput& u,
                                                         double dt_s);

/// Per-step process noise covariance Q (12×12, diagonal) in the convention of `noise`
/// (FAST-LIO's per-sample variances with Δt inside F_w, or continuous densities; see docs).
[[nodiscard]] Eigen::Matrix<double, 12, 12> process_noise(const ImuNoiseParams& noise, double dt_s);

/// F_x P F_xᵀ + F_w Q F_wᵀ, symmetric. For Jacobians of propagation_jacobians()'s structure
/// (F_x the identity outside the rows of p, θ, v; F_w zero outside those of p, θ, v, b_g, b_a)
/// and a diagonal Q it touches only those rows and columns; any other input takes the dense
/// products (same result to rounding).
[[nodiscard]] StateMatrix propagate_covariance(const StateMatrix& P, const PropagationJacobians& J,
                                               const Eigen::Matrix<double, 12, 12>& Q);

/// State and covariance one step forward: P ← F_x P F_xᵀ + F_w Q F_wᵀ.
void propagate_with_covariance(NavState& x, StateMatrix& P, const ImuInput& u, double dt_s,
                               const ImuNoiseParams& noise);

}  // namespace frlio::core
