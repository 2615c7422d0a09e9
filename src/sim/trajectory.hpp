// Quadrotor trajectories: smooth flat outputs (position, yaw) with analytic derivatives to order 4,
// and the attitude and body rates they imply by differential flatness.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::sim {

/// Standard gravity in the world frame (z up).
inline constexpr double kGravity_m_s2 = 9.80665;

/// Ground truth of the IMU (body) frame at one instant. World frame w (z up), body frame i.
struct TruthState {
  double t_s = 0.0;                                  ///< seconds since flight start
  Eigen::Vector3d p_w_i = Eigen::Vector3d::Zero();   ///< position, m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();     ///< world velocity, m/s
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();     ///< world acceleration, m/s²
  Eigen::Vector3d jerk_w = Eigen::Vector3d::Zero();  ///< m/s³
  Eigen::Matrix3d R_w_i = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_i = Eigen::Vector3d::Zero();      ///< body velocity R_w_iᵀ v_w, m/s
  Eigen::Vector3d omega_i = Eigen::Vector3d::Zero();  ///< body angular rate, rad/s
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;

  [[nodiscard]] Eigen::Quaterniond q_w_i() const { return Eigen::Quaterniond(R_w_i); }
  /// Specific force in the body frame, R_w_iᵀ (a_w − g_w), m/s².
  [[nodiscard]] Eigen::Vector3d specific_force_i() const {
    return R_w_i.transpose() * (a_w + Eigen::Vector3d(0, 0, kGravity_m_s2));
  }
};

/// Value and first four time derivatives of a scalar signal.
using Jet = std::array<double, 5>;

/// C⁴ smooth step: 0 for u ≤ 0, 1 for u ≥ 1, 70u⁹ − 315u⁸ + 540u⁷ − 420u⁶ + 126u⁵ between
/// (first four derivatives vanish at both ends).
Jet smoothstep_jet(double t_s, double t_start_s, double duration_s);

/// Smooth time warp τ(t) = ∫ S: 0 before t_start, then speeds up with the smooth step to rate 1
/// (τ = t − t_start − duration/2 after the blend). Derivatives to order 4.
Jet time_warp_jet(double t_s, double t_start_s, double duration_s);

/// One term of a scalar profile: amp · wave(t) · Π envelopes(t). A sine's phase is
/// θ = ω τ(t) + phase with τ the time warp starting at t_ref (when warp_duration_s > 0: the motion
/// starts from rest with speed ≤ amp·ω throughout) or τ = t − t_ref.
struct ProfileTerm {
  enum class Wave { kConstant, kSine };
  struct Envelope {
    double t_start_s = 0.0;
    double duration_s = 1.0;
    bool rising = true;  ///< rising: smooth step 0→1; falling: 1→0
  };
  Wave wave = Wave::kConstant;
  double amp = 0.0;
  double omega_rad_s = 0.0;  ///< sine: sin(omega (t − t_ref) + phase)
  double phase_rad = 0.0;
  double t_ref_s = 0.0;
  double warp_duration_s = 0.0;
  std::vector<Envelope> envelopes;
};

/// A scalar flat output as a sum of terms.
struct Profile {
  std::vector<ProfileTerm> terms;
  [[nodiscard]] Jet eval(double t_s, int max_order = 4) const;
};

/// A trajectory: x, y, z (m) and yaw (rad) profiles of the IMU frame, plus attitude by flatness
/// (body z along a_w − g_w, heading from yaw as in Mellinger & Kumar 2011).
class Trajectory {
 public:
  Trajectory(std::string name, std::array<Profile, 3> position, Profile yaw, double static_until_s);

  /// Full ground truth at `t_s` (analytic: ω from the exact derivative of the flatness map).
  [[nodiscard]] TruthState state(double t_s) const;
  /// Pose only (cheaper; used per LiDAR point).
  void pose(double t_s, Eigen::Matrix3d& R_w_i, Eigen::Vector3d& p_w_i) const;
  /// d^order p / dt^order, order 0..4.
  [[nodiscard]] Eigen::Vector3d position_derivative(double t_s, int order) const;
  [[nodiscard]] Jet yaw(double t_s) const { return yaw_.eval(t_s); }

  [[nodiscard]] const std::string& name() const { return name_; }
  /// Before this time the body is exactly at rest.
  [[nodiscard]] double static_until_s() const { return static_until_s_; }

 private:
  std::string name_;
  std::array<Profile, 3> position_;
  Profile yaw_;
  double static_until_s_;
};

/// Attitude from flat outputs: thrust direction f = a_w − g_w, yaw ψ. Also returns dR/dt when
/// `jerk_w` and `yaw_rate` are given (R_dot may be null).
void flatness_attitude(const Eigen::Vector3d& a_w, const Eigen::Vector3d& jerk_w, double yaw,
                       double yaw_rate, Eigen::Matrix3d& R_w_i, Eigen::Matrix3d* R_dot);

}  // namespace frlio::sim
