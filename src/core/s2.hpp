// S² (fixed-length vectors, here gravity): tangent basis, ⊞ and ⊟ (2-dim tangent space).
#pragma once

#include <Eigen/Core>

namespace frlio::core::s2 {

/// Orthonormal tangent basis B(g) (3×2, columns ⟂ g), right-handed with ĝ. For ĝ·x̂ > −0.5 the
/// x-referenced choice of FAST-LIO (minimal rotation taking x̂ to ĝ applied to ŷ, ẑ); FAST-LIO's
/// version is singular at ĝ = −x̂ (IMU x-axis up). Ours switches there to the −x̂-referenced
/// branch (Rz(π) then the minimal rotation from −x̂), so both branches stay well-conditioned.
/// The switch is a basis change; every covariance transport in the filter goes through
/// boxplus_error_jacobian, which handles it.
[[nodiscard]] Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& g);
/// g ⊞ δ = Exp(B(g) δ) g (keeps |g|).
[[nodiscard]] Eigen::Vector3d boxplus(const Eigen::Vector3d& g, const Eigen::Vector2d& delta);
/// a ⊟ b = B(b)ᵀ θ, θ = minimal rotation vector taking b̂ to â (so b ⊞ (a ⊟ b) = a).
[[nodiscard]] Eigen::Vector2d boxminus(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
/// ∂(g ⊞ δ)/∂δ at δ = 0: −[g]× B(g) (3×2).
[[nodiscard]] Eigen::Matrix<double, 3, 2> boxplus_jacobian(const Eigen::Vector3d& g);

}  // namespace frlio::core::s2
