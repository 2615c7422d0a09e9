// Point-to-plane measurement: plane fit to map neighbours, residual and its 12-column Jacobian.
#pragma once

#include <span>

#include <Eigen/Core>

#include "core/nav_state.hpp"

namespace frlio::core {

/// Plane nᵀp + d = 0 with |n| = 1 (world frame).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  // What the fit knows about its own error (first order): the centroid c of the k neighbours,
  // the in-plane scatter directions e1, e2 and their scatter Σ((q−c)·e)², whose inverses scale
  // the normal's tilt variance about each (docs/estimator.md §Plane uncertainty).
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
  double inv_scatter1 = 0.0;
  double inv_scatter2 = 0.0;
  /// The neighbours' own variance about the fitted plane, λ_min / (k − 3) (unbiased: the fit
  /// takes 3 degrees of freedom). Sensor noise on a real plane; more where the neighbourhood is
  /// not one (an edge, a post, a small box), whose residuals are then model error of that size.
  double fit_variance_m2 = 0.0;
  int k = 0;
};

/// Fits a plane through `points` by centroid + smallest scatter eigenvector (well-conditioned
/// for any plane, unlike FAST-LIO's A·x = −1, which degrades for planes through the origin).
/// Fails (returns false) for fewer than 3 points, a near-collinear set (second scatter
/// eigenvalue below (1 cm)² per point) or any point farther than threshold_m from the plane.
[[nodiscard]] bool fit_plane(std::span<const Eigen::Vector3f> points, double threshold_m,
                             Plane& out);

/// Variance of the fitted plane's offset at p_w, in units of one neighbour's noise variance:
/// 1/k (centroid) + Σ_i ((p_w − c)·e_i)² / scatter_i (normal tilt). Add 1 for the query point's
/// own noise to get the residual's variance.
[[nodiscard]] double plane_offset_variance_ratio(const Plane& plane, const Eigen::Vector3d& p_w);

/// Signed distance of the LiDAR point p_l, mapped with state x, to the plane.
[[nodiscard]] double point_to_plane_residual(const NavState& x, const Eigen::Vector3d& p_l,
                                             const Plane& plane);

/// ∂r/∂δx for the first 12 error-state columns [p, θ, θ_il, t_il] (the rest are zero):
/// nᵀ, ([p_i]× R_w_iᵀ n)ᵀ, ([p_l]× R_i_lᵀ R_w_iᵀ n)ᵀ, (R_w_iᵀ n)ᵀ with p_i = R_i_l p_l + t_i_l.
/// The extrinsic columns are zero unless with_extrinsic.
[[nodiscard]] Eigen::Matrix<double, kMeasDim, 1> point_to_plane_jacobian(const NavState& x,
                                                                         const Eigen::Vector3d& p_l,
                                                                         const Eigen::Vector3d& n,
                                                                         bool with_extrinsic);

}  // namespace frlio::core
