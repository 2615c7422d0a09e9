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

/// A surface faces a direction when |n·axis| reaches this (within 60°): the degeneracy measure
/// and the point budget use the same cone.
inline constexpr double kFacingCos = 0.5;

/// Buffers reused across scans (allocation-free once warm). neighbours[i] holds the last k-NN
/// result of point i (the map insertion policy reads it).
struct RegistrationWorkspace {
  /// Where the last tree search for a point was made and how far its k-th and (k+1)-th
  /// neighbours were: a later pass may reuse the k neighbours if the point moved too little to
  /// change them (see register_scan).
  struct Search {
    Eigen::Vector3f query = Eigen::Vector3f::Zero();
    float kth_m = 0;   ///< distance of the k-th neighbour
    float next_m = 0;  ///< distance of the (k+1)-th, or the search radius if there was none
  };
  std::vector<map::KnnResult> neighbours;
  std::vector<Search> searches;
  std::vector<Plane> planes;
  std::vector<uint8_t> plane_ok;  ///< the last fit to neighbours[i] succeeded
  std::vector<uint8_t> selected;
};

struct RegistrationOutcome {
  bool updated = false;         ///< at least one pass had effective points
  int iterations = 0;           ///< passes run
  bool converged = false;       ///< stopped on the second converged pass
  int effective_points = 0;     ///< of the last fused pass
  double min_eig_position = 0;  ///< smallest eigenvalue of HᵀH's position block (last pass)
  double min_eig_rotation = 0;  ///< same, rotation block (m²)
  /// Eigenvector of min_eig_position (world): the least constrained position direction.
  Eigen::Vector3d weak_axis_position = Eigen::Vector3d::Zero();
  /// Σ (n·axis)² and count over the last pass's points whose plane faces that axis (within 60°):
  /// what real surfaces give there, without the normals' fit noise that min_eig_position holds.
  double weak_axis_information = 0;
  int weak_axis_facing_points = 0;
};

/// k nearest map points of q within max_dist (<= 0: unbounded) into `nb`, nearest first, as
/// IkdTree::knn(q, k, max_dist) returns them; one more is searched so that `rec` records how far
/// the (k+1)-th is, for reuse_neighbours().
void search_neighbours(const map::IkdTree& tree, const Eigen::Vector3f& q, int k, float max_dist,
                       map::KnnResult& nb, RegistrationWorkspace::Search& rec);

/// search_neighbours() again for a point whose last search (`nb`, `rec`; tree unchanged since)
/// was at rec.query: the same result, with the search radius cut to what the old (k+1)
/// neighbours prove. Returns true when the k nearest are the same points in the same order as
/// before (their plane fit then needs no repeat).
[[nodiscard]] bool research_neighbours(const map::IkdTree& tree, const Eigen::Vector3f& q, int k,
                                       float max_dist, map::KnnResult& nb,
                                       RegistrationWorkspace::Search& rec);

/// Turns `nb` (k neighbours searched at rec.query, tree unchanged since) into the k nearest of q
/// without a search, when the move from rec.query provably cannot change the set: returns true
/// and refreshes the distances and the order (`reordered` if it changed). Returns false when a
/// new search is needed. The result equals a fresh search except where distances tie exactly.
[[nodiscard]] bool reuse_neighbours(const Eigen::Vector3f& q, int k, float max_dist,
                                    const RegistrationWorkspace::Search& rec, map::KnnResult& nb,
                                    bool& reordered);

/// Runs up to params.max_iteration + 1 passes from the prior (x, P) with the points p_l (LiDAR
/// frame at x's time) and writes the posterior into x and P. Without effective points in any
/// pass, x and P are left as given.
RegistrationOutcome register_scan(const EstimatorParams& params, const map::IkdTree& tree,
                                  std::span<const Eigen::Vector3f> points_l, NavState& x,
                                  StateMatrix& P, RegistrationWorkspace& ws);

}  // namespace frlio::core
