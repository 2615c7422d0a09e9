// propagate_with_covariance_sparse: F P Fᵀ on the changed rows only.
#include "flight/sparse_propagation.hpp"

namespace frlio::flight {

namespace {
// Rows of F_x that differ from the identity: p (0-2), R (3-5) and v (12-14).
constexpr int kFirstRows = 6;  // p and R are contiguous from 0
static_assert(core::kIdxP == 0 && core::kIdxR == 3, "p, R expected at rows 0-5");

bool identity_outside_pRv(const core::StateMatrix& F) {
  for (int r = 0; r < core::kStateDim; ++r) {
    if (r < kFirstRows || (r >= core::kIdxV && r < core::kIdxV + 3)) continue;
    for (int c = 0; c < core::kStateDim; ++c) {
      if (F(r, c) != (r == c ? 1.0 : 0.0)) return false;
    }
  }
  return true;
}
}  // namespace

void propagate_with_covariance_sparse(core::NavState& x, core::StateMatrix& P,
                                      const core::ImuInput& u, double dt_s,
                                      const core::ImuNoiseParams& noise) {
  const core::PropagationJacobians J = core::propagation_jacobians(x, u, dt_s);
  const Eigen::Matrix<double, 12, 1> q = core::process_noise(noise, dt_s).diagonal();
  core::StateMatrix next;
  if (identity_outside_pRv(J.F_x)) {
    core::StateMatrix M = P;  // M = F P: only the p, R, v rows change
    M.topRows<kFirstRows>().noalias() = J.F_x.topRows<kFirstRows>() * P;
    M.middleRows<3>(core::kIdxV).noalias() = J.F_x.middleRows<3>(core::kIdxV) * P;
    next = M;  // F P Fᵀ = M Fᵀ: only the p, R, v columns change
    next.leftCols<kFirstRows>().noalias() = M * J.F_x.topRows<kFirstRows>().transpose();
    next.middleCols<3>(core::kIdxV).noalias() = M * J.F_x.middleRows<3>(core::kIdxV).transpose();
  } else {
    next = J.F_x * P * J.F_x.transpose();
  }
  next.noalias() += J.F_w * q.asDiagonal() * J.F_w.transpose();
  P = 0.5 * (next + next.transpose());
  x = core::integrate(x, u, dt_s);
}

}  // namespace frlio::flight
