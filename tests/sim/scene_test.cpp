// Scene ray casting and distances: hand-derived intersections and BVH vs brute force.
#include <cmath>

#include <gtest/gtest.h>

#include "sim/random.hpp"
#include "sim/scene.hpp"
#include "sim/scenes.hpp"

namespace frlio::sim {
namespace {

using Eigen::Vector3d;

TEST(SimScene, BoxHitHandDerived) {
  // Unit cube centred at (5, 0, 0); a ray along +x from the origin enters at x = 4.5.
  Scene s("t", {Primitive::box(Vector3d(5, 0, 0), Vector3d(1, 1, 1), 50, "cube")});
  const RayHit h = s.cast(Vector3d::Zero(), Vector3d::UnitX());
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range_m, 4.5, 1e-12);
  EXPECT_NEAR(h.normal_w.x(), -1.0, 1e-12);
  EXPECT_FALSE(s.cast(Vector3d::Zero(), -Vector3d::UnitX()).hit);
  // Diagonal ray in the x-y plane towards (4.5, 0.25): range sqrt(4.5² + 0.25²).
  const Vector3d d = Vector3d(4.5, 0.25, 0).normalized();
  EXPECT_NEAR(s.cast(Vector3d::Zero(), d).range_m, std::hypot(4.5, 0.25), 1e-12);
}

TEST(SimScene, OrientedBoxHitHandDerived) {
  // A 2 x 2 x 2 box yawed 45° at (10, 0, 0): its vertex points at the origin, at x = 10 - sqrt(2).
  Scene s("t", {Primitive::oriented_box(Vector3d(10, 0, 0), Vector3d(2, 2, 2), M_PI / 4, 50, "b")});
  const RayHit h = s.cast(Vector3d::Zero(), Vector3d::UnitX());
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range_m, 10 - std::sqrt(2.0), 1e-12);
}

TEST(SimScene, RoomInteriorAndCylinder) {
  Scene s("t", {Primitive::room(Vector3d(0, 0, 5), Vector3d(10, 8, 10), 40, "room"),
                Primitive::cylinder(Vector3d(3, 0, 0), Vector3d(3, 0, 10), 0.5, 80, "pillar")});
  const Vector3d o(0, 0, 1);
  EXPECT_NEAR(s.cast(o, Vector3d::UnitX()).range_m, 2.5, 1e-12);   // pillar surface at x = 2.5
  EXPECT_NEAR(s.cast(o, -Vector3d::UnitX()).range_m, 5.0, 1e-12);  // wall at x = -5
  EXPECT_NEAR(s.cast(o, Vector3d::UnitY()).range_m, 4.0, 1e-12);
  EXPECT_NEAR(s.cast(o, Vector3d::UnitZ()).range_m, 9.0, 1e-12);   // ceiling
  EXPECT_NEAR(s.cast(o, -Vector3d::UnitZ()).range_m, 1.0, 1e-12);  // floor
  const RayHit up = s.cast(o, Vector3d::UnitZ());
  EXPECT_NEAR(up.normal_w.z(), -1.0, 1e-12);
  // Ray passing the pillar at y offset 0.3: hits at x = 3 - sqrt(0.25 - 0.09) = 2.6.
  const RayHit off = s.cast(Vector3d(0, 0.3, 1), Vector3d::UnitX());
  EXPECT_NEAR(off.range_m, 2.6, 1e-12);
  EXPECT_NEAR(off.normal_w.dot(Vector3d(-0.4, 0.3, 0) / 0.5), 1.0, 1e-12);
  // Capped end: a cylinder lying along x, seen end-on.
  Scene c("t", {Primitive::cylinder(Vector3d(2, 0, 0), Vector3d(4, 0, 0), 0.2, 50, "c")});
  EXPECT_NEAR(c.cast(Vector3d::Zero(), Vector3d::UnitX()).range_m, 2.0, 1e-12);
  // Distances and clearance.
  EXPECT_NEAR(s.distance_to_surface(Vector3d(0, 0, 1)), 1.0, 1e-12);
  EXPECT_NEAR(s.distance_to_surface(Vector3d(2.0, 0, 5)), 0.5, 1e-12);
  EXPECT_GT(s.clearance(Vector3d(0, 0, 1)), 0.0);
  EXPECT_LT(s.clearance(Vector3d(3, 0, 1)), 0.0);   // inside the pillar
  EXPECT_LT(s.clearance(Vector3d(0, 0, -1)), 0.0);  // below the floor
}

TEST(SimScene, BvhMatchesBruteForceAndHitsAreOnSurfaces) {
  for (const auto& name : scene_names()) {
    const SceneSpec spec = make_scene(name);
    RandomStream rng(7, "bvh");
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vector3d o = spec.volume.center_w +
                         Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5)
                             .cwiseProduct(spec.volume.half_extent_m);
      const Vector3d d = Vector3d(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
      double best = 1e300;
      for (const auto& p : spec.scene.primitives()) {
        double t;
        Vector3d n;
        if (intersect(p, o, d, 1e-9, best, t, n)) best = t;
      }
      const RayHit h = spec.scene.cast(o, d);
      ASSERT_EQ(h.hit, best < 1e300) << name;
      if (!h.hit) continue;
      ++hits;
      EXPECT_NEAR(h.range_m, best, 1e-12) << name;
      EXPECT_LT(spec.scene.distance_to_surface(o + h.range_m * d), 1e-9) << name;
      EXPECT_NEAR(h.normal_w.norm(), 1.0, 1e-12);
      EXPECT_LE(h.normal_w.dot(d), 0.0);
    }
    EXPECT_EQ(hits, 3000) << name << ": rays from inside a closed hall must all hit";
  }
}

TEST(SimScene, UnknownSceneThrows) {
  EXPECT_THROW(make_scene("moon"), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::sim
