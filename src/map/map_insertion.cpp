// FAST-LIO's three map insertion cases (see docs/map.md, "Map insertion policy").
#include "map/map_insertion.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace frlio::map {
namespace {

/// Voxel centre with the tree's own floor rule (double arithmetic on the float voxel side).
Eigen::Vector3d voxel_centre(const Eigen::Vector3f& p, double side_m) {
  Eigen::Vector3d c;
  for (int a = 0; a < 3; ++a) {
    c[a] = (std::floor(static_cast<double>(p[a]) / side_m) + 0.5) * side_m;
  }
  return c;
}

}  // namespace

InsertionCase classify_insertion(const Eigen::Vector3f& p_w,
                                 std::span<const Eigen::Vector3f> nearest,
                                 const MapInsertionParams& params, const InsertionPlane& plane) {
  if (!p_w.allFinite()) return InsertionCase::kInvalid;
  if (nearest.empty()) return InsertionCase::kDownsampled;
  const double side = params.voxel_m;
  const Eigen::Vector3d c = voxel_centre(p_w, side);
  if (params.skip_represented_surface && plane.n.allFinite() && plane.n.squaredNorm() > 0.25f) {
    const Eigen::Vector3d n = plane.n.cast<double>().normalized();
    const double r = n.dot(p_w.cast<double>()) + double(plane.d);
    if (std::abs(r) < 0.25 * side) {
      // Whichever side of a voxel face the noise put the point: deciding by the side would keep
      // the points on the mapped voxel's side only, and pull each surface towards the voxel grid
      // (docs/estimator.md, "Map insertion").
      const Eigen::Vector3f on_plane = (p_w.cast<double>() - r * n).cast<float>();
      const Eigen::Vector3d c_on = voxel_centre(on_plane, side);
      for (const Eigen::Vector3f& q : nearest) {
        if (voxel_centre(q, side) == c_on) return InsertionCase::kSkipSurface;
      }
    }
  }
  const Eigen::Vector3d off = (nearest.front().cast<double>() - c).cwiseAbs();
  if ((off.array() > 0.5 * side).all()) return InsertionCase::kPlain;
  // Only a full neighbour set is trusted to say the voxel is already well represented.
  const auto k = static_cast<std::size_t>(params.num_match_points);
  if (nearest.size() >= k) {
    const double own = (p_w.cast<double>() - c).squaredNorm();
    for (std::size_t i = 0; i < k; ++i) {
      if ((nearest[i].cast<double>() - c).squaredNorm() < own) return InsertionCase::kSkip;
    }
  }
  return InsertionCase::kDownsampled;
}

void plan_map_insertion(std::span<const Eigen::Vector3f> points_w,
                        std::span<const KnnResult> neighbours, const MapInsertionParams& params,
                        bool initial_phase, MapInsertionPlan& out,
                        std::span<const InsertionPlane> planes) {
  if (points_w.size() != neighbours.size()) {
    throw std::invalid_argument("plan_map_insertion: " + std::to_string(points_w.size()) +
                                " points but " + std::to_string(neighbours.size()) +
                                " neighbour lists");
  }
  if (!(params.voxel_m > 0.0f) || params.num_match_points < 1) {
    throw std::invalid_argument(
        "plan_map_insertion: voxel_m must be > 0 and num_match_points >= 1");
  }
  if (!planes.empty() && planes.size() != points_w.size()) {
    throw std::invalid_argument("plan_map_insertion: " + std::to_string(points_w.size()) +
                                " points but " + std::to_string(planes.size()) + " planes");
  }
  out.clear();
  for (std::size_t i = 0; i < points_w.size(); ++i) {
    const Eigen::Vector3f& p = points_w[i];
    const InsertionPlane plane = planes.empty() ? InsertionPlane{} : planes[i];
    const InsertionCase c = initial_phase && p.allFinite()
                                ? InsertionCase::kDownsampled
                                : classify_insertion(p, neighbours[i].points, params, plane);
    switch (c) {
      case InsertionCase::kDownsampled:
        out.with_downsample.push_back(p);
        break;
      case InsertionCase::kPlain:
        out.without_downsample.push_back(p);
        break;
      case InsertionCase::kSkip:
        ++out.skipped;
        break;
      case InsertionCase::kSkipSurface:
        ++out.skipped;
        ++out.skipped_surface;
        break;
      case InsertionCase::kInvalid:
        ++out.invalid;
        break;
    }
  }
}

MapInsertionCounts apply_map_insertion(IkdTree& tree, const MapInsertionPlan& plan) {
  MapInsertionCounts counts;
  counts.inserted_plain = tree.add_points(plan.without_downsample, false);
  counts.inserted_downsampled = tree.add_points(plan.with_downsample, true);
  return counts;
}

}  // namespace frlio::map
