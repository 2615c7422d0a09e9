// IESKF increment and covariance transport.
#include "core/iterated_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace frlio::core {

StateMatrix invert_error_jacobian(const StateMatrix& J) {
  StateMatrix inv = StateMatrix::Identity();
  inv.block<3, 3>(kIdxR, kIdxR) = J.block<3, 3>(kIdxR, kIdxR).inverse();
  inv.block<3, 3>(kIdxRil, kIdxRil) = J.block<3, 3>(kIdxRil, kIdxRil).inverse();
  inv.block<2, 2>(kIdxG, kIdxG) = J.block<2, 2>(kIdxG, kIdxG).inverse();
  return inv;
}

StateMatrix transport_covariance(const NavState& from, const NavState& to,
                                 const StateMatrix& P_from) {
  const StateMatrix J_inv = invert_error_jacobian(boxplus_error_jacobian(from, to));
  StateMatrix P = J_inv * P_from * J_inv.transpose();
  return 0.5 * (P + P.transpose());
}

void ieskf_increment(const NavState& x_prior, const StateMatrix& P_prior_inverse,
                     const NavState& x_j, const MeasurementSystem& sys, double meas_var,
                     StateVector& delta, StateMatrix* posterior_at_x_j) {
  const StateMatrix J = boxplus_error_jacobian(x_prior, x_j);
  const StateMatrix J_inv = invert_error_jacobian(J);
  const StateVector delta0 = -J_inv * boxminus(x_j, x_prior);
  StateMatrix S = J.transpose() * P_prior_inverse * J;
  const double w = 1.0 / meas_var;
  S.topLeftCorner<kMeasDim, kMeasDim>() += w * sys.HtH;
  StateVector g = StateVector::Zero();
  g.head<kMeasDim>() = w * (sys.Htr + sys.HtH * delta0.head<kMeasDim>());
  const Eigen::LLT<StateMatrix> llt(0.5 * (S + S.transpose()));
  delta = delta0 - llt.solve(g);
  if (posterior_at_x_j != nullptr) {
    StateMatrix P = llt.solve(StateMatrix::Identity());
    *posterior_at_x_j = 0.5 * (P + P.transpose());
  }
}

}  // namespace frlio::core
