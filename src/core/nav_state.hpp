// The estimator's navigation state (FAST-LIO2's 24-ambient / 23-dim error state) and its ⊞/⊟.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace frlio::core {

/// Error-state layout, FAST-LIO's order (keeps the LiDAR Jacobian in the first 12 columns).
inline constexpr int kStateDim = 23;
inline constexpr int kIdxP = 0;    ///< position p_w_i (R³)
inline constexpr int kIdxR = 3;    ///< attitude R_w_i (SO(3), right perturbation)
inline constexpr int kIdxRil = 6;  ///< extrinsic R_i_l (SO(3), right perturbation)
inline constexpr int kIdxTil = 9;  ///< extrinsic t_i_l (R³)
inline constexpr int kIdxV = 12;   ///< velocity v_w (R³)
inline constexpr int kIdxBg = 15;  ///< gyro bias (R³)
inline constexpr int kIdxBa = 18;  ///< accelerometer bias (R³)
inline constexpr int kIdxG = 21;   ///< gravity g_w (S², 2-dim tangent)
inline constexpr int kMeasDim =
    12;  ///< columns of the point-to-plane Jacobian that can be non-zero

using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;

/// IMU-centric navigation state. World frame w (gravity-aligned, z up, by default), IMU/body i,
/// LiDAR l. Points map as p_w = R_w_i (R_i_l p_l + t_i_l) + p_w_i.
struct NavState {
  int64_t t_ns = 0;                                     ///< time the state refers to
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();      ///< IMU position in world, m
  Eigen::Matrix3d R_w_i = Eigen::Matrix3d::Identity();  ///< IMU attitude (body → world)
  Eigen::Matrix3d R_i_l = Eigen::Matrix3d::Identity();  ///< LiDAR rotation in the IMU frame
  Eigen::Vector3d t_i_l = Eigen::Vector3d::Zero();      ///< LiDAR origin in the IMU frame, m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();        ///< velocity in world, m/s
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();        ///< gyro bias, rad/s
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();        ///< accelerometer bias, m/s²
  Eigen::Vector3d g_w{0.0, 0.0, -9.80665};              ///< gravity in world, m/s² (on S²)
};

/// x ⊞ δ: vector blocks add, SO(3) blocks R·Exp(δ), gravity Exp(B(g)δ)·g. Time is kept.
[[nodiscard]] NavState boxplus(const NavState& x, const StateVector& delta);
/// a ⊟ b: the δ with b ⊞ δ = a.
[[nodiscard]] StateVector boxminus(const NavState& a, const NavState& b);

/// Block-diagonal J = ∂((x_ref ⊞ d ⊞ ε) ⊟ x_ref)/∂ε at ε = 0, for x = x_ref ⊞ d: how an error
/// expressed at x maps into the tangent space of x_ref (SO(3) blocks Jr⁻¹(d); S² numeric 2×2).
[[nodiscard]] StateMatrix boxplus_error_jacobian(const NavState& x_ref, const NavState& x);

}  // namespace frlio::core
