// The iterated ESKF step in information form (FAST-LIO2 §IV-C, our derivation in
// docs/estimator.md §Update): normal equations of the point-to-plane system, the increment at
// the current iterate, and covariance transport between tangent spaces.
#pragma once

#include <Eigen/Core>

#include "core/nav_state.hpp"

namespace frlio::core {

/// HᵀH and Hᵀr accumulated over the effective points of one pass (12 live columns).
struct MeasurementSystem {
  Eigen::Matrix<double, kMeasDim, kMeasDim> HtH = Eigen::Matrix<double, kMeasDim, kMeasDim>::Zero();
  Eigen::Matrix<double, kMeasDim, 1> Htr = Eigen::Matrix<double, kMeasDim, 1>::Zero();
  int count = 0;
  void clear() {
    HtH.setZero();
    Htr.setZero();
    count = 0;
  }
  void add(const Eigen::Matrix<double, kMeasDim, 1>& h, double r) {
    HtH.noalias() += h * h.transpose();
    Htr.noalias() += h * r;
    ++count;
  }
  /// Same for an h whose extrinsic columns (6..11) are zero: only the pose block changes.
  void add_pose_only(const Eigen::Matrix<double, kMeasDim, 1>& h, double r) {
    const Eigen::Matrix<double, 6, 1> h6 = h.head<6>();
    HtH.topLeftCorner<6, 6>().noalias() += h6 * h6.transpose();
    Htr.head<6>().noalias() += h6 * r;
    ++count;
  }
};

/// Inverse of a boxplus_error_jacobian (block diagonal: identity except the SO(3)/S² blocks).
[[nodiscard]] StateMatrix invert_error_jacobian(const StateMatrix& J);

/// Covariance of the error at `from` re-expressed as error at `to`: J⁻¹ P J⁻ᵀ with
/// J = boxplus_error_jacobian(from, to).
[[nodiscard]] StateMatrix transport_covariance(const NavState& from, const NavState& to,
                                               const StateMatrix& P_from);

/// One IESKF pass at iterate x_j with prior (x_prior, P_prior⁻¹) and residual model r + Hδ:
///   P_j⁻¹ = Jᵀ P_prior⁻¹ J, δ₀ = −J⁻¹ (x_j ⊟ x_prior),
///   S = P_j⁻¹ + HᵀH/σ², δ* = δ₀ − S⁻¹ (Hᵀr + HᵀH δ₀)/σ² (≡ −K r − (I − K H) J⁻¹ (x_j ⊟ x̂)).
/// Writes δ* and, if requested, the information S at x_j, whose inverse (I − K H) P_j is the
/// posterior covariance there (covariance_from_information; only the last pass needs it).
void ieskf_increment(const NavState& x_prior, const StateMatrix& P_prior_inverse,
                     const NavState& x_j, const MeasurementSystem& system, double meas_var,
                     StateVector& delta, StateMatrix* information_at_x_j);

/// S⁻¹, symmetric (S symmetric positive definite, as ieskf_increment writes it).
[[nodiscard]] StateMatrix covariance_from_information(const StateMatrix& S);

}  // namespace frlio::core
