// ⊞/⊟ on the 23-dim error state and the tangent-space transport Jacobian.
#include "core/nav_state.hpp"

#include "core/s2.hpp"
#include "core/so3.hpp"

namespace frlio::core {

NavState boxplus(const NavState& x, const StateVector& d) {
  NavState out = x;
  out.p_w_i += d.segment<3>(kIdxP);
  out.R_w_i = x.R_w_i * so3::exp(d.segment<3>(kIdxR));
  out.R_i_l = x.R_i_l * so3::exp(d.segment<3>(kIdxRil));
  out.t_i_l += d.segment<3>(kIdxTil);
  out.v_w += d.segment<3>(kIdxV);
  out.b_g += d.segment<3>(kIdxBg);
  out.b_a += d.segment<3>(kIdxBa);
  out.g_w = s2::boxplus(x.g_w, d.segment<2>(kIdxG));
  return out;
}

StateVector boxminus(const NavState& a, const NavState& b) {
  StateVector d;
  d.segment<3>(kIdxP) = a.p_w_i - b.p_w_i;
  d.segment<3>(kIdxR) = so3::log(b.R_w_i.transpose() * a.R_w_i);
  d.segment<3>(kIdxRil) = so3::log(b.R_i_l.transpose() * a.R_i_l);
  d.segment<3>(kIdxTil) = a.t_i_l - b.t_i_l;
  d.segment<3>(kIdxV) = a.v_w - b.v_w;
  d.segment<3>(kIdxBg) = a.b_g - b.b_g;
  d.segment<3>(kIdxBa) = a.b_a - b.b_a;
  d.segment<2>(kIdxG) = s2::boxminus(a.g_w, b.g_w);
  return d;
}

StateMatrix boxplus_error_jacobian(const NavState& x_ref, const NavState& x) {
  StateMatrix J = StateMatrix::Identity();
  J.block<3, 3>(kIdxR, kIdxR) =
      so3::right_jacobian_inverse(so3::log(x_ref.R_w_i.transpose() * x.R_w_i));
  J.block<3, 3>(kIdxRil, kIdxRil) =
      so3::right_jacobian_inverse(so3::log(x_ref.R_i_l.transpose() * x.R_i_l));
  // S²: central differences of ε ↦ (g ⊞ ε) ⊟ g_ref; both maps are smooth and cheap, and the
  // numeric form stays exact across the tangent-basis branch switch.
  constexpr double kStep = 1e-6;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[k] = kStep;
    const Eigen::Vector2d plus = s2::boxminus(s2::boxplus(x.g_w, e), x_ref.g_w);
    const Eigen::Vector2d minus = s2::boxminus(s2::boxplus(x.g_w, -e), x_ref.g_w);
    J.block<2, 1>(kIdxG, kIdxG + k) = (plus - minus) / (2.0 * kStep);
  }
  return J;
}

}  // namespace frlio::core
