// IESKF increment and covariance transport.
#include "core/iterated_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace frlio::core {
namespace {

// Bᵀ A B for a B that is the identity outside its SO(3) and S² diagonal blocks (an error
// Jacobian or its inverse): those block rows and columns of A are transformed, the rest is
// copied — ~20× fewer operations than two dense 23×23 products.
template <int Size>
void transform_block(StateMatrix& M, const StateMatrix& B, int at) {
  const Eigen::Matrix<double, Size, Size> b = B.block<Size, Size>(at, at);
  M.middleCols<Size>(at) = (M.middleCols<Size>(at) * b).eval();
  M.middleRows<Size>(at) = (b.transpose() * M.middleRows<Size>(at)).eval();
}

StateMatrix block_congruence(const StateMatrix& A, const StateMatrix& B) {
  StateMatrix M = A;
  transform_block<3>(M, B, kIdxR);
  transform_block<3>(M, B, kIdxRil);
  transform_block<2>(M, B, kIdxG);
  return M;
}

}  // namespace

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
  const StateMatrix P = block_congruence(P_from, J_inv.transpose());  // J⁻¹ P J⁻ᵀ
  return 0.5 * (P + P.transpose());
}

void ieskf_increment(const NavState& x_prior, const StateMatrix& P_prior_inverse,
                     const NavState& x_j, const MeasurementSystem& sys, double meas_var,
                     StateVector& delta, StateMatrix* information_at_x_j) {
  const StateMatrix J = boxplus_error_jacobian(x_prior, x_j);
  const StateMatrix J_inv = invert_error_jacobian(J);
  const StateVector delta0 = -J_inv * boxminus(x_j, x_prior);
  StateMatrix S = block_congruence(P_prior_inverse, J);  // Jᵀ P⁻¹ J
  const double w = 1.0 / meas_var;
  S.topLeftCorner<kMeasDim, kMeasDim>() += w * sys.HtH;
  S = 0.5 * (S + S.transpose());
  StateVector g = StateVector::Zero();
  g.head<kMeasDim>() = w * (sys.Htr + sys.HtH * delta0.head<kMeasDim>());
  const Eigen::LLT<StateMatrix> llt(S);
  delta = delta0 - llt.solve(g);
  if (information_at_x_j != nullptr) *information_at_x_j = S;
}

StateMatrix covariance_from_information(const StateMatrix& S) {
  const StateMatrix P = S.llt().solve(StateMatrix::Identity());
  return 0.5 * (P + P.transpose());
}

}  // namespace frlio::core
