// Scenes made of analytic primitives (oriented boxes, capped cylinders), ray-cast exactly through
// a bounding-volume hierarchy. Hand-written: no Debian library offers exact analytic ray casting.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace frlio::sim {

/// An analytic solid. Boxes may be `interior`: the room's inner surface, seen from inside.
struct Primitive {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d center_w = Eigen::Vector3d::Zero();
  /// Box: columns are the box axes in the world. Cylinder: column 2 is the axis.
  Eigen::Matrix3d R_w_p = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Ones();  ///< box half sizes along its axes
  double radius_m = 0.0;                                    ///< cylinder radius
  double half_length_m = 0.0;                               ///< cylinder half length along its axis
  bool interior = false;  ///< box seen from inside (walls, floor, ceiling of a hall)
  double reflectivity =
      50.0;  ///< Livox scale: 0-150 diffuse reflectivity %, 151-255 retro-reflector
  std::string label;

  static Primitive box(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                       double reflectivity, std::string label);
  static Primitive oriented_box(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                                double yaw_rad, double reflectivity, std::string label);
  static Primitive room(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                        double reflectivity, std::string label);
  /// Cylinder between two end points.
  static Primitive cylinder(const Eigen::Vector3d& a_w, const Eigen::Vector3d& b_w, double radius_m,
                            double reflectivity, std::string label);
};

/// First surface a ray meets.
struct RayHit {
  bool hit = false;
  double range_m = 0.0;                                ///< distance along the unit direction
  Eigen::Vector3d normal_w = Eigen::Vector3d::Zero();  ///< unit, facing the ray origin
  int primitive = -1;
  double reflectivity = 0.0;
};

/// Axis-aligned bounds.
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  void extend(const Aabb& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
};

/// A set of primitives with a BVH. Immutable after construction.
class Scene {
 public:
  Scene(std::string name, std::vector<Primitive> primitives);

  /// Casts a ray from `origin_w` along unit `dir_w`; hits closer than `min_range_m` are skipped.
  [[nodiscard]] RayHit cast(const Eigen::Vector3d& origin_w, const Eigen::Vector3d& dir_w,
                            double min_range_m = 1e-9) const;
  /// Unsigned distance from `p_w` to the nearest primitive surface (m).
  [[nodiscard]] double distance_to_surface(const Eigen::Vector3d& p_w) const;
  /// Signed clearance: > 0 in free space (inside every room, outside every solid), in metres.
  [[nodiscard]] double clearance(const Eigen::Vector3d& p_w) const;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::vector<Primitive>& primitives() const { return primitives_; }
  [[nodiscard]] Aabb bounds() const;

 private:
  struct Node {
    Aabb box;
    int left = -1, right = -1;  ///< children (internal node)
    int first = 0, count = 0;   ///< range in order_ (leaf when count > 0)
  };
  int build(int first, int count);

  std::string name_;
  std::vector<Primitive> primitives_;
  std::vector<Aabb> prim_bounds_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// Ray/primitive intersection: nearest t > min_t, with the surface normal (unit, facing the ray).
bool intersect(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double min_t,
               double max_t, double& t, Eigen::Vector3d& normal);
/// Signed distance: > 0 on the free side of the primitive's surface.
double signed_free_distance(const Primitive& p, const Eigen::Vector3d& x);
Aabb primitive_bounds(const Primitive& p);

}  // namespace frlio::sim
