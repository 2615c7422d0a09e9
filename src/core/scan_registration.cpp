// The IESKF update loop; docs/estimator.md §Update.
#include "core/scan_registration.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/iterated_update.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

// Smallest eigenvalue of a symmetric 3×3 block.
double min_eigenvalue(const Eigen::Matrix3d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

}  // namespace

RegistrationOutcome register_scan(const EstimatorParams& params, const map::IkdTree& tree,
                                  std::span<const Eigen::Vector3f> down, NavState& x,
                                  StateMatrix& P, RegistrationWorkspace& ws) {
  RegistrationOutcome out;
  const std::size_t n = down.size();
  if (ws.neighbours.size() < n) ws.neighbours.resize(n);
  ws.planes.resize(n);
  ws.selected.assign(n, 0);
  const int k = params.num_neighbors;
  const float max_dist = static_cast<float>(std::sqrt(params.max_neighbor_sq_dist_m2));
  const bool with_extrinsic = params.extrinsic.estimate_online;

  const NavState x_prior = x;
  const StateMatrix P_prior = P;
  const StateMatrix P_prior_inv = P_prior.llt().solve(StateMatrix::Identity());

  MeasurementSystem sys;
  MeasurementSystem last_sys;
  bool have_posterior = false;
  StateMatrix posterior = P_prior;
  bool research = true;
  int converged_passes = 0;
  const int passes = params.max_iteration + 1;
  int pass = 0;
  for (; pass < passes; ++pass) {
    sys.clear();
    const Eigen::Matrix3d R_w_l = x.R_w_i * x.R_i_l;
    const Eigen::Vector3d t_w_l = x.R_w_i * x.t_i_l + x.p_w_i;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p_l = down[i].cast<double>();
      const Eigen::Vector3d p_w = R_w_l * p_l + t_w_l;
      if (research) {
        map::KnnResult& nb = ws.neighbours[i];
        tree.knn(p_w.cast<float>(), k, max_dist, nb);
        ws.selected[i] = static_cast<int>(nb.points.size()) >= k &&
                         fit_plane(std::span<const Eigen::Vector3f>(nb.points.data(), k),
                                   params.plane_threshold_m, ws.planes[i]);
      }
      if (ws.selected[i] == 0) continue;
      const double r = ws.planes[i].n.dot(p_w) + ws.planes[i].d;
      // FAST-LIO's gate 1 − 0.9|r|/√range > 0.9: larger residuals allowed for far points.
      if (!(std::abs(r) < params.residual_gate_factor * std::sqrt(p_l.norm()))) {
        ws.selected[i] = 0;  // out until the next neighbour search (FAST-LIO)
        continue;
      }
      sys.add(point_to_plane_jacobian(x, p_l, ws.planes[i].n, with_extrinsic), r);
    }
    research = false;
    if (sys.count == 0) continue;  // this pass has nothing to fuse (FAST-LIO skips it)

    StateVector delta;
    StateMatrix post_j;
    ieskf_increment(x_prior, P_prior_inv, x, sys, params.laser_point_cov, delta, &post_j);
    const NavState x_next = boxplus(x, delta);
    posterior = transport_covariance(x, x_next, post_j);
    have_posterior = true;
    last_sys = sys;
    x = x_next;
    const bool converged = (delta.array().abs() < params.convergence_eps).all();
    research = converged;
    if (converged) ++converged_passes;
    if (converged_passes == 0 && pass == passes - 2) research = true;  // fresh search for the last
    if (converged_passes > 1) {
      ++pass;
      out.converged = true;
      break;
    }
  }
  out.iterations = pass;
  out.effective_points = last_sys.count;
  if (!have_posterior) return out;
  out.updated = true;
  x.R_w_i = so3::normalise(x.R_w_i);  // bound round-off drift over long runs
  P = posterior;
  out.min_eig_position = min_eigenvalue(last_sys.HtH.block<3, 3>(kIdxP, kIdxP));
  out.min_eig_rotation = min_eigenvalue(last_sys.HtH.block<3, 3>(kIdxR, kIdxR));
  return out;
}

}  // namespace frlio::core
