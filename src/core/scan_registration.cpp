// The IESKF update loop; docs/estimator.md §Update.
#include "core/scan_registration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/iterated_update.hpp"
#include "core/so3.hpp"

namespace frlio::core {
namespace {

// Squared distance exactly as the k-d tree computes it (float, same order), so reordered reused
// neighbours sort as a fresh search would sort them.
float tree_sq_dist(const Eigen::Vector3f& a, const Eigen::Vector3f& q) {
  const float dx = a.x() - q.x();
  const float dy = a.y() - q.y();
  const float dz = a.z() - q.z();
  return dx * dx + dy * dy + dz * dz;
}

// Records where a search was made and the distances of its k-th and (k+1)-th neighbours, and
// trims `nb` to the k nearest (what a k-search returns).
void record_search(const Eigen::Vector3f& q, int k, float max_dist, map::KnnResult& nb,
                   RegistrationWorkspace::Search& rec) {
  rec.query = q;
  const auto found = static_cast<int>(nb.points.size());
  rec.kth_m = found >= k ? std::sqrt(nb.sq_dist_m2[k - 1]) : 0.0f;
  // No (k+1)-th within max_dist: every other map point is farther than that.
  rec.next_m = found > k ? std::sqrt(nb.sq_dist_m2[k])
                         : (max_dist > 0.0f ? max_dist : std::numeric_limits<float>::infinity());
  if (found > k) {
    nb.points.resize(static_cast<std::size_t>(k));
    nb.sq_dist_m2.resize(static_cast<std::size_t>(k));
  }
}

// Smallest eigenvalue of a symmetric 3×3 block and its eigenvector.
double min_eigenvalue(const Eigen::Matrix3d& A, Eigen::Vector3d* direction = nullptr) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(0.5 * (A + A.transpose()),
                   direction ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (direction) *direction = es.eigenvectors().col(0);
  return es.eigenvalues()(0);
}

// Information along `axis` from the points fused in the last pass whose plane faces it
// (|n·axis| ≥ 0.5, i.e. within 60°). The fitted normals of 2 cm-noise points scatter by ~5-15°, so
// raw HᵀH holds ~0.03-0.08 per point in every direction — that noise never reaches this sum.
double facing_information(const RegistrationWorkspace& ws, const Eigen::Vector3d& axis,
                          int& facing_points) {
  double info = 0.0;
  facing_points = 0;
  for (std::size_t i = 0; i < ws.selected.size(); ++i) {
    if (ws.selected[i] == 0) continue;
    const double c = ws.planes[i].n.dot(axis);
    if (std::abs(c) < kFacingCos) continue;
    info += c * c;
    ++facing_points;
  }
  return info;
}

}  // namespace

// k-NN of q through the tree, asking for one neighbour more to know how far the (k+1)-th is.
void search_neighbours(const map::IkdTree& tree, const Eigen::Vector3f& q, int k, float max_dist,
                       map::KnnResult& nb, RegistrationWorkspace::Search& rec) {
  tree.knn(q, k + 1, max_dist, nb);
  record_search(q, k, max_dist, nb, rec);
}

// A later search of the same point: the k+1 points found at rec.query are all within
// next_m + |q − rec.query| of q, so the k+1 nearest of q lie within that radius too and the
// search may stop there (same result, fewer nodes visited). Returns whether the k nearest are
// the same points in the same order as before, in which case their plane needs no new fit.
bool research_neighbours(const map::IkdTree& tree, const Eigen::Vector3f& q, int k, float max_dist,
                         map::KnnResult& nb, RegistrationWorkspace::Search& rec) {
  constexpr int kMaxKept = 16;
  std::array<Eigen::Vector3f, kMaxKept> before;
  const int kept = static_cast<int>(nb.points.size());
  const bool comparable = kept == k && k <= kMaxKept;
  if (comparable) std::copy(nb.points.begin(), nb.points.end(), before.begin());
  float bound = max_dist;
  const double moved_m = (q - rec.query).cast<double>().norm();
  // Relative and absolute margins cover float rounding of the tree's squared distances.
  const double reach_m = (double(rec.next_m) + moved_m) * (1.0 + 1e-4) + 1e-4;
  if (std::isfinite(reach_m) && (max_dist <= 0.0f || reach_m < double(max_dist))) {
    bound = static_cast<float>(reach_m);
  }
  search_neighbours(tree, q, k, bound, nb, rec);
  if (bound != max_dist && !(rec.next_m < bound)) {
    // No (k+1)-th inside the reach (record_search then reports the radius) cannot happen, as
    // the old k+1 are there; stay exact anyway.
    search_neighbours(tree, q, k, max_dist, nb, rec);
  }
  if (!comparable || static_cast<int>(nb.points.size()) != k) return false;
  for (int j = 0; j < k; ++j) {
    if (nb.points[j] != before[j]) return false;
  }
  return true;
}

// The k neighbours found at rec.query are still the k nearest of q when q moved by less than
// half the gap between the k-th and (k+1)-th distances (triangle inequality; a margin covers
// float rounding). Then only their distances and order are refreshed, exactly as a new search
// would return them.
bool reuse_neighbours(const Eigen::Vector3f& q, int k, float max_dist,
                      const RegistrationWorkspace::Search& rec, map::KnnResult& nb,
                      bool& reordered) {
  reordered = false;
  const float max_d2 = max_dist * max_dist;  // as the tree squares it
  if (static_cast<int>(nb.points.size()) < k) return false;
  const double moved_m = (q - rec.query).cast<double>().norm();
  const double margin_m = 1e-4 + 1e-4 * double(rec.next_m);
  if (!(double(rec.kth_m) + 2.0 * moved_m + margin_m < double(rec.next_m))) return false;
  for (int j = 0; j < k; ++j) {
    nb.sq_dist_m2[j] = tree_sq_dist(nb.points[j], q);
    if (max_dist > 0.0f && !(nb.sq_dist_m2[j] <= max_d2)) return false;
  }
  for (int j = 1; j < k; ++j) {  // insertion sort, stable (k is small)
    for (int m = j; m > 0 && nb.sq_dist_m2[m] < nb.sq_dist_m2[m - 1]; --m) {
      std::swap(nb.sq_dist_m2[m], nb.sq_dist_m2[m - 1]);
      std::swap(nb.points[m], nb.points[m - 1]);
      reordered = true;
    }
  }
  return true;
}

RegistrationOutcome register_scan(const EstimatorParams& params, const map::IkdTree& tree,
                                  std::span<const Eigen::Vector3f> down, NavState& x,
                                  StateMatrix& P, RegistrationWorkspace& ws) {
  RegistrationOutcome out;
  const std::size_t n = down.size();
  if (ws.neighbours.size() < n) ws.neighbours.resize(n);
  ws.searches.resize(n);
  ws.planes.resize(n);
  ws.plane_ok.assign(n, 0);
  ws.selected.assign(n, 0);
  const int k = params.num_neighbors;
  const float max_dist = static_cast<float>(std::sqrt(params.max_neighbor_sq_dist_m2));
  const bool with_extrinsic = params.extrinsic.estimate_online;

  const NavState x_prior = x;
  const StateMatrix P_prior_inv = P.llt().solve(StateMatrix::Identity());

  MeasurementSystem sys;
  MeasurementSystem last_sys;
  bool have_posterior = false;
  // The last fused pass: its iterate, its information there and where it moved to. Only that
  // pass's covariance is kept, so it is computed once, after the loop.
  NavState x_last_pass = x;
  StateMatrix information_last_pass;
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
        const Eigen::Vector3f q = p_w.cast<float>();
        bool reordered = false;
        // Later searches of the scan re-use the neighbours when provably unchanged.
        const bool reused =
            pass > 0 && reuse_neighbours(q, k, max_dist, ws.searches[i], nb, reordered);
        bool same_set = false;
        if (!reused) {
          if (pass > 0) {
            same_set = research_neighbours(tree, q, k, max_dist, nb, ws.searches[i]);
          } else {
            search_neighbours(tree, q, k, max_dist, nb, ws.searches[i]);
          }
        }
        if ((!reused && !same_set) || reordered) {
          ws.plane_ok[i] = static_cast<int>(nb.points.size()) >= k &&
                           fit_plane(std::span<const Eigen::Vector3f>(nb.points.data(), k),
                                     params.plane_threshold_m, ws.planes[i]);
        }
        ws.selected[i] = ws.plane_ok[i];
      }
      if (ws.selected[i] == 0) continue;
      const double r = ws.planes[i].n.dot(p_w) + ws.planes[i].d;
      // FAST-LIO's gate 1 − 0.9|r|/√range > 0.9: larger residuals allowed for far points.
      if (!(std::abs(r) < params.residual_gate_factor * std::sqrt(p_l.norm()))) {
        ws.selected[i] = 0;  // out until the next neighbour search (FAST-LIO)
        continue;
      }
      Eigen::Matrix<double, kMeasDim, 1> h =
          point_to_plane_jacobian(x, p_l, ws.planes[i].n, with_extrinsic);
      double r_w = r;
      if (params.plane_uncertainty || params.plane_fit_variance) {
        // Whitened to the common variance laser_point_cov: scale h and r by 1/sqrt(variance
        // ratio), the ratio being 1 (the point) + the fit's offset error + the fit's scatter.
        double ratio = 1.0;
        if (params.plane_uncertainty) ratio += plane_offset_variance_ratio(ws.planes[i], p_w);
        if (params.plane_fit_variance)
          ratio += ws.planes[i].fit_variance_m2 / params.laser_point_cov;
        const double s = 1.0 / std::sqrt(ratio);
        h *= s;
        r_w *= s;
      }
      if (with_extrinsic) {
        sys.add(h, r_w);
      } else {
        sys.add_pose_only(h, r_w);  // the extrinsic columns are zero
      }
    }
    research = false;
    if (sys.count == 0) continue;  // this pass has nothing to fuse (FAST-LIO skips it)

    StateVector delta;
    ieskf_increment(x_prior, P_prior_inv, x, sys, params.laser_point_cov, delta,
                    &information_last_pass);
    const NavState x_next = boxplus(x, delta);
    x_last_pass = x;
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
  P = transport_covariance(x_last_pass, x, covariance_from_information(information_last_pass));
  x.R_w_i = so3::normalise(x.R_w_i);  // bound round-off drift over long runs
  out.min_eig_position =
      min_eigenvalue(last_sys.HtH.block<3, 3>(kIdxP, kIdxP), &out.weak_axis_position);
  out.min_eig_rotation = min_eigenvalue(last_sys.HtH.block<3, 3>(kIdxR, kIdxR));
  out.weak_axis_information =
      facing_information(ws, out.weak_axis_position, out.weak_axis_facing_points);
  return out;
}

}  // namespace frlio::core
