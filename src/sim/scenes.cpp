// Scene layouts. World frame: x east-ish along the first hall dimension, y the second, z up; floor
// at z = 0. Every number here is documented in docs/sim.md.
#include "sim/scenes.hpp"

#include <stdexcept>

namespace frlio::sim {
namespace {

using Eigen::Vector3d;
using P = Primitive;

// 6 (x) x 6 (y) x 12 (z) m motion-capture hall, floor at z = 0.
SceneSpec arena() {
  std::vector<P> s;
  s.push_back(P::room(Vector3d(0, 0, 6), Vector3d(6, 6, 12), 40, "hall"));
  // Floor-to-ceiling pillars in the corners of the flight area.
  for (double x : {-2.65, 2.65}) {
    for (double y : {-2.65, 2.65}) {
      s.push_back(P::cylinder(Vector3d(x, y, 0), Vector3d(x, y, 12), 0.15, 80, "pillar"));
    }
  }
  // Boxes along the y walls (one stacked, two rotated).
  s.push_back(P::box(Vector3d(-1.0, 2.4, 0.4), Vector3d(1.0, 0.8, 0.8), 30, "crate"));
  s.push_back(P::oriented_box(Vector3d(-1.1, 2.4, 1.0), Vector3d(0.5, 0.5, 0.4), 0.3, 35, "crate"));
  s.push_back(P::oriented_box(Vector3d(1.2, -2.4, 0.3), Vector3d(0.6, 0.6, 0.6), 0.4, 25, "crate"));
  s.push_back(P::oriented_box(Vector3d(2.3, 2.3, 0.25), Vector3d(0.9, 0.5, 0.5), 0.7, 30, "crate"));
  // Net frame: two posts, a top bar and a diagonal brace near the y = -3 wall.
  const Vector3d a(-2.0, -2.55, 0), b(0.0, -2.55, 0), a3(-2.0, -2.55, 3), b3(0.0, -2.55, 3);
  s.push_back(P::cylinder(a, a3, 0.04, 60, "net_post"));
  s.push_back(P::cylinder(b, b3, 0.04, 60, "net_post"));
  s.push_back(P::cylinder(a3, b3, 0.04, 60, "net_bar"));
  s.push_back(P::cylinder(a, b3, 0.03, 60, "net_brace"));
  // Doorway in the x = +3 wall: jambs, lintel and a dark recessed door leaf.
  s.push_back(P::box(Vector3d(2.9, -0.55, 1.05), Vector3d(0.2, 0.1, 2.1), 70, "door_jamb"));
  s.push_back(P::box(Vector3d(2.9, 0.55, 1.05), Vector3d(0.2, 0.1, 2.1), 70, "door_jamb"));
  s.push_back(P::box(Vector3d(2.9, 0.0, 2.15), Vector3d(0.2, 1.2, 0.1), 70, "door_lintel"));
  s.push_back(P::box(Vector3d(2.98, 0.0, 1.05), Vector3d(0.04, 1.0, 2.1), 10, "door_leaf"));
  // Ceiling truss beams and a column of wall panels on x = -3.
  for (double y : {-1.5, 0.0, 1.5}) {
    s.push_back(P::box(Vector3d(0, y, 11.6), Vector3d(6.0, 0.2, 0.3), 60, "truss"));
  }
  s.push_back(P::box(Vector3d(-2.95, 0.8, 4.0), Vector3d(0.1, 1.2, 2.0), 50, "panel"));
  s.push_back(
      P::oriented_box(Vector3d(-2.9, -1.2, 6.5), Vector3d(0.15, 0.8, 0.8), 0.2, 50, "panel"));
  // Mocap cameras: 16 small boxes around the walls at two heights.
  for (int k = 0; k < 16; ++k) {
    const double z = (k % 2 == 0) ? 3.5 : 7.0;
    const int side = k / 4;
    const double u = -1.8 + 1.2 * (k % 4);
    Vector3d c;
    if (side == 0) c = Vector3d(u, 2.9, z);
    if (side == 1) c = Vector3d(u, -2.9, z);
    if (side == 2) c = Vector3d(2.9, u, z + 1.0);
    if (side == 3) c = Vector3d(-2.9, u, z + 0.5);
    s.push_back(P::box(c, Vector3d(0.18, 0.18, 0.14), 15, "mocap_camera"));
  }
  FlightVolume v;
  v.center_w = Vector3d(0, 0, 1.5);
  v.half_extent_m = Vector3d(2.0, 1.2, 0.8);
  v.ground_z_m = 0.12;
  return {Scene("arena", std::move(s)), v};
}

// 40 (x) x 20 (y) x 10 (z) m warehouse with four rack rows along x.
SceneSpec warehouse() {
  std::vector<P> s;
  s.push_back(P::room(Vector3d(0, 0, 5), Vector3d(40, 20, 10), 45, "hall"));
  int pallet = 0;
  for (double y : {-8.0, -4.0, 4.0, 8.0}) {
    for (double z : {0.1, 2.0, 4.0}) {
      s.push_back(P::box(Vector3d(0, y, z), Vector3d(30, 1.1, 0.08), 55, "shelf"));
    }
    for (int i = 0; i <= 10; ++i) {
      const double x = -15.0 + 3.0 * i;
      for (double dy : {-0.5, 0.5}) {
        s.push_back(P::box(Vector3d(x, y + dy, 3.0), Vector3d(0.1, 0.1, 6.0), 90, "upright"));
      }
    }
    // Pallets on the shelves, irregularly spaced and sized.
    for (int i = 0; i < 9; ++i) {
      const double x = -13.0 + 3.0 * i + 0.3 * ((i * 7 + pallet) % 5);
      const double level = (i + pallet) % 3 == 0 ? 0.1 : ((i + pallet) % 3 == 1 ? 2.0 : 4.0);
      const double h = 0.6 + 0.2 * ((i + pallet) % 4);
      s.push_back(
          P::box(Vector3d(x, y, level + 0.04 + 0.5 * h), Vector3d(1.6, 0.9, h), 25, "pallet"));
    }
    ++pallet;
  }
  for (double x : {-18.0, 18.0}) {
    for (double y : {-2.0, 2.0}) {
      s.push_back(P::box(Vector3d(x, y, 5), Vector3d(0.4, 0.4, 10), 60, "column"));
    }
  }
  for (double x = -16.0; x <= 16.0; x += 8.0) {
    s.push_back(P::box(Vector3d(x, 0, 9.6), Vector3d(0.3, 20, 0.5), 60, "roof_beam"));
  }
  FlightVolume v;
  v.center_w = Vector3d(0, 0, 2.0);
  v.half_extent_m = Vector3d(10.0, 1.6, 1.0);
  v.ground_z_m = 0.12;
  return {Scene("warehouse", std::move(s)), v};
}

// 2 (x) x 40 (y) x 3 (z) m corridor: featureless along y, dark end walls beyond the dark-target
// range.
SceneSpec corridor() {
  std::vector<P> s;
  s.push_back(P::room(Vector3d(0, 0, 1.5), Vector3d(2, 40, 3), 40, "corridor"));
  // Dark end walls (2 % reflectivity: out of range at 20 m, see the range model).
  s.push_back(P::box(Vector3d(0, 19.99, 1.5), Vector3d(2, 0.02, 3), 2, "end_wall"));
  s.push_back(P::box(Vector3d(0, -19.99, 1.5), Vector3d(2, 0.02, 3), 2, "end_wall"));
  FlightVolume v;
  v.center_w = Vector3d(0, 0, 1.5);
  v.half_extent_m = Vector3d(0.4, 12.0, 0.6);
  v.ground_z_m = 0.12;
  return {Scene("corridor", std::move(s)), v};
}

}  // namespace

std::vector<std::string> scene_names() {
  return {"arena", "warehouse", "corridor"};
}

SceneSpec make_scene(const std::string& name) {
  if (name == "arena") return arena();
  if (name == "warehouse") return warehouse();
  if (name == "corridor") return corridor();
  throw std::invalid_argument("unknown scene '" + name + "' (arena | warehouse | corridor)");
}

}  // namespace frlio::sim
