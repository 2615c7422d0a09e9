// Iterated ESKF registration of one deskewed, downsampled scan against the map (FAST-LIO2's
// update loop: 5-NN, plane fit, gate, convergence test, neighbour re-search, posterior).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/estimator_params.hpp"
#include "core/nav_state.hpp"
#include "core/point_to_plane.hpp"
#include "map/ikd_tree.hpp"

namespace frlio::core {

/// Buffers reused across scans (allocation-free once warm). neighbours[i] holds the last k-NN
/// result of point i (the map insertion policy reads it).
struct RegistrationWorkspace {
  std::vector<map::KnnResult> neighbours;
  std::vector<Plane> planes;
  std::vector<uint8_t> selected;
};

struct RegistrationOutcome {
  bool updated = false;         ///< at least one pass had effective points
  int iterations = 0;           ///< passes run
  bool converged = false;       ///< stopped on the second converged pass
  int effective_points = 0;     ///< of the last fused pass
  double min_eig_position = 0;  ///< smallest eigenvalue of HᵀH's position block (last pass)
  double min_eig_rotation = 0;  ///< same, rotation block (m²)
};

/// Runs up to params.max_iteration + 1 passes from the prior (x, P) with the points p_l (LiDAR
/// frame at x's time) and writes the posterior into x and P. Without effective points in any
/// pass, x and P are left as given.
RegistrationOutcome register_scan(const EstimatorParams& params, const map::IkdTree& tree,
                                  std::span<const Eigen::Vector3f> points_l, NavState& x,
                                  StateMatrix& P, RegistrationWorkspace& ws);

}  // namespace frlio::core
