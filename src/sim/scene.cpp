// Exact ray casting and distance queries on analytic primitives, with a median-split BVH.
#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

namespace frlio::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Matrix3d yaw_matrix(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Slab test; returns the entry/exit parameters of the line o + t d through [-h, h].
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
          double& t_in, double& t_out, int& axis_in, int& axis_out) {
  t_in = -kInf;
  t_out = kInf;
  axis_in = axis_out = 0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double t0 = (-h[k] - o[k]) * inv;
    double t1 = (h[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_in) {
      t_in = t0;
      axis_in = k;
    }
    if (t1 < t_out) {
      t_out = t1;
      axis_out = k;
    }
  }
  return t_in <= t_out;
}

bool aabb_hit(const Aabb& b, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d, double max_t) {
  double t0 = 0.0, t1 = max_t;
  for (int k = 0; k < 3; ++k) {
    double a = (b.lo[k] - o[k]) * inv_d[k];
    double c = (b.hi[k] - o[k]) * inv_d[k];
    if (a > c) std::swap(a, c);
    // NaN (0 * inf) comparisons fail and leave the interval unchanged: conservative.
    if (a > t0) t0 = a;
    if (c < t1) t1 = c;
    if (t0 > t1) return false;
  }
  return true;
}

bool intersect_box(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                   double min_t, double max_t, double& t, Eigen::Vector3d& normal) {
  const Eigen::Vector3d ol = p.R_w_p.transpose() * (o - p.center_w);
  const Eigen::Vector3d dl = p.R_w_p.transpose() * d;
  double t_in, t_out;
  int ax_in, ax_out;
  if (!slab(ol, dl, p.half_extent_m, t_in, t_out, ax_in, ax_out)) return false;
  int axis;
  if (p.interior) {
    // Room: the surface is the far side of the slab interval.
    if (t_out <= min_t || t_out >= max_t || t_in > min_t) return false;
    t = t_out;
    axis = ax_out;
  } else {
    if (t_in > min_t) {
      t = t_in;
      axis = ax_in;
    } else {
      return false;  // origin inside a solid or box behind: no visible surface
    }
    if (t >= max_t) return false;
  }
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  nl[axis] = dl[axis] > 0 ? -1.0 : 1.0;
  normal = p.R_w_p * nl;
  return true;
}

bool intersect_cylinder(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        double min_t, double max_t, double& t, Eigen::Vector3d& normal) {
  const Eigen::Vector3d axis = p.R_w_p.col(2);
  const Eigen::Vector3d oc = o - p.center_w;
  const double oa = oc.dot(axis), da = d.dot(axis);
  const Eigen::Vector3d op = oc - oa * axis, dp = d - da * axis;
  double best = kInf;
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  // Side: |op + t dp|^2 = r^2.
  const double a = dp.squaredNorm();
  if (a > 1e-300) {
    const double b = op.dot(dp), c = op.squaredNorm() - p.radius_m * p.radius_m;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double tc : {(-b - sq) / a, (-b + sq) / a}) {
        if (tc > min_t && tc < best && std::abs(oa + tc * da) <= p.half_length_m) {
          best = tc;
          best_n = (op + tc * dp).normalized();
        }
      }
    }
  }
  // Caps.
  if (da != 0.0) {
    for (double s : {-1.0, 1.0}) {
      const double tc = (s * p.half_length_m - oa) / da;
      if (tc > min_t && tc < best && (op + tc * dp).squaredNorm() <= p.radius_m * p.radius_m) {
        best = tc;
        best_n = s * axis;
      }
    }
  }
  if (best >= max_t) return false;
  t = best;
  normal = best_n.dot(d) > 0 ? Eigen::Vector3d(-best_n) : best_n;
  return true;
}

}  // namespace

Primitive Primitive::box(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                         double reflectivity, std::string label) {
  return oriented_box(center_w, size_m, 0.0, reflectivity, std::move(label));
}

Primitive Primitive::oriented_box(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                                  double yaw_rad, double reflectivity, std::string label) {
  Primitive p;
  p.kind = Kind::kBox;
  p.center_w = center_w;
  p.R_w_p = yaw_matrix(yaw_rad);
  p.half_extent_m = 0.5 * size_m;
  p.reflectivity = reflectivity;
  p.label = std::move(label);
  return p;
}

Primitive Primitive::room(const Eigen::Vector3d& center_w, const Eigen::Vector3d& size_m,
                          double reflectivity, std::string label) {
  Primitive p = box(center_w, size_m, reflectivity, std::move(label));
  p.interior = true;
  return p;
}

Primitive Primitive::cylinder(const Eigen::Vector3d& a_w, const Eigen::Vector3d& b_w,
                              double radius_m, double reflectivity, std::string label) {
  Primitive p;
  p.kind = Kind::kCylinder;
  p.center_w = 0.5 * (a_w + b_w);
  const Eigen::Vector3d axis = (b_w - a_w).normalized();
  p.R_w_p = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  p.radius_m = radius_m;
  p.half_length_m = 0.5 * (b_w - a_w).norm();
  p.reflectivity = reflectivity;
  p.label = std::move(label);
  return p;
}

bool intersect(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double min_t,
               double max_t, double& t, Eigen::Vector3d& normal) {
  return p.kind == Primitive::Kind::kBox ? intersect_box(p, o, d, min_t, max_t, t, normal)
                                         : intersect_cylinder(p, o, d, min_t, max_t, t, normal);
}

double signed_free_distance(const Primitive& p, const Eigen::Vector3d& x) {
  double inside_depth;  // > 0: distance to the surface from inside the solid volume
  double outside_dist;  // > 0: distance to the surface from outside
  if (p.kind == Primitive::Kind::kBox) {
    const Eigen::Vector3d q = (p.R_w_p.transpose() * (x - p.center_w)).cwiseAbs();
    const Eigen::Vector3d e = q - p.half_extent_m;
    outside_dist = e.cwiseMax(0.0).norm();
    inside_depth = -e.maxCoeff();
  } else {
    const Eigen::Vector3d axis = p.R_w_p.col(2);
    const Eigen::Vector3d q = x - p.center_w;
    const double z = q.dot(axis);
    const double rho = (q - z * axis).norm();
    const double dr = rho - p.radius_m, dz = std::abs(z) - p.half_length_m;
    outside_dist = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    inside_depth = -std::max(dr, dz);
  }
  const double signed_outside = outside_dist > 0 ? outside_dist : -inside_depth;
  return p.interior ? -signed_outside : signed_outside;
}

Aabb primitive_bounds(const Primitive& p) {
  Aabb b;
  Eigen::Vector3d ext;
  if (p.kind == Primitive::Kind::kBox) {
    ext = p.R_w_p.cwiseAbs() * p.half_extent_m;
  } else {
    const Eigen::Vector3d axis = p.R_w_p.col(2);
    for (int k = 0; k < 3; ++k) {
      ext[k] = std::abs(axis[k]) * p.half_length_m +
               p.radius_m * std::sqrt(std::max(0.0, 1.0 - axis[k] * axis[k]));
    }
  }
  b.lo = p.center_w - ext;
  b.hi = p.center_w + ext;
  return b;
}

Scene::Scene(std::string name, std::vector<Primitive> primitives)
    : name_(std::move(name)), primitives_(std::move(primitives)) {
  prim_bounds_.reserve(primitives_.size());
  for (const auto& p : primitives_) prim_bounds_.push_back(primitive_bounds(p));
  order_.resize(primitives_.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  if (!primitives_.empty()) build(0, static_cast<int>(primitives_.size()));
}

int Scene::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Aabb box;
  for (int i = first; i < first + count; ++i) box.extend(prim_bounds_[order_[i]]);
  nodes_[index].box = box;
  if (count <= 2) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split of centroids along the widest axis.
  Eigen::Vector3d clo = Eigen::Vector3d::Constant(1e300), chi = -clo;
  for (int i = first; i < first + count; ++i) {
    const Eigen::Vector3d c = 0.5 * (prim_bounds_[order_[i]].lo + prim_bounds_[order_[i]].hi);
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
  }
  int axis;
  (chi - clo).maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     return prim_bounds_[a].lo[axis] + prim_bounds_[a].hi[axis] <
                            prim_bounds_[b].lo[axis] + prim_bounds_[b].hi[axis];
                   });
  const int left = build(first, mid - first);
  const int right = build(mid, first + count - mid);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

RayHit Scene::cast(const Eigen::Vector3d& origin_w, const Eigen::Vector3d& dir_w,
                   double min_range_m) const {
  RayHit result;
  if (nodes_.empty()) return result;
  const Eigen::Vector3d inv_d = dir_w.cwiseInverse();
  double best = kInf;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!aabb_hit(node.box, origin_w, inv_d, best)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        double t;
        Eigen::Vector3d n;
        const Primitive& p = primitives_[order_[i]];
        if (intersect(p, origin_w, dir_w, min_range_m, best, t, n)) {
          best = t;
          result.hit = true;
          result.range_m = t;
          result.normal_w = n;
          result.primitive = order_[i];
          result.reflectivity = p.reflectivity;
        }
      }
    } else if (top + 2 <= 64) {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return result;
}

double Scene::distance_to_surface(const Eigen::Vector3d& p_w) const {
  double best = kInf;
  for (const auto& p : primitives_) best = std::min(best, std::abs(signed_free_distance(p, p_w)));
  return best;
}

double Scene::clearance(const Eigen::Vector3d& p_w) const {
  double best = kInf;
  for (const auto& p : primitives_) best = std::min(best, signed_free_distance(p, p_w));
  return best;
}

Aabb Scene::bounds() const {
  return nodes_.empty() ? Aabb{} : nodes_[0].box;
}

}  // namespace frlio::sim
