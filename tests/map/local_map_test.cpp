// Local map cube: the L > 3 D rule, no move inside the margin, hand-derived shifts and slabs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "map/ikd_tree.hpp"
#include "map/local_map.hpp"

namespace frlio::map {
namespace {

using Status = LocalMapUpdate::Status;

LocalMapParams params(double L, double D, bool half_spaces) {
  LocalMapParams p;
  p.cube_side_length_m = L;
  p.det_range_m = D;
  p.delete_half_spaces = half_spaces;
  return p;
}

TEST(LocalMap, ValidateRequiresCubeLargerThanThreeDetRanges) {
  for (const double L : {100.0, 120.0}) {  // 120 = 3 x 40 exactly: rejected (strict)
    const auto err = params(L, 40.0, true).validate();
    ASSERT_TRUE(err.has_value()) << L;
    EXPECT_NE(err->find("mapping.cube_side_length"), std::string::npos);
    EXPECT_NE(err->find("mapping.det_range"), std::string::npos);
    EXPECT_THROW(LocalMap{params(L, 40.0, true)}, std::invalid_argument);
  }
  EXPECT_FALSE(params(120.5, 40.0, true).validate().has_value());
  EXPECT_FALSE(LocalMapParams{}.validate().has_value());  // 200 > 3 x 40
  // FAST-LIO's Avia launch setup (L 1000, D 450) is the documented violation.
  EXPECT_TRUE(params(1000.0, 450.0, true).validate().has_value());
  const auto bad_d = params(100.0, 0.0, true).validate();
  ASSERT_TRUE(bad_d.has_value());
  EXPECT_NE(bad_d->find("mapping.det_range"), std::string::npos);
  EXPECT_TRUE(params(std::nan(""), 10.0, true).validate().has_value());
}

TEST(LocalMap, MoveDistanceFormula) {
  // max((L - 3 D) * 0.45, 0.5 D)
  EXPECT_DOUBLE_EQ(LocalMap(params(100, 10, true)).move_distance_m(), 31.5);
  EXPECT_DOUBLE_EQ(LocalMap(params(31, 10, true)).move_distance_m(), 5.0);
  EXPECT_DOUBLE_EQ(LocalMap(params(100, 10, true)).trigger_distance_m(), 15.0);
}

TEST(LocalMap, NoMoveInsideTheMargin) {
  LocalMap map(params(100, 10, true));
  EXPECT_EQ(map.update({0, 0, 0}).status, Status::kInitialized);
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-50, -50, -50));
  EXPECT_EQ(map.cube().max(), Eigen::Vector3d(50, 50, 50));
  // Faces at ±50, trigger 15: anything with |coord| < 35 on every axis keeps the cube.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(34.9, 0, 0), Eigen::Vector3d(-34.9, 34.9, -34.9),
                                   Eigen::Vector3d(0, 0, 34.99)}) {
    const auto u = map.update(p);
    EXPECT_EQ(u.status, Status::kUnchanged) << p.transpose();
    EXPECT_TRUE(u.boxes_to_delete.empty());
  }
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-50, -50, -50));
}

TEST(LocalMap, CrossingTheMarginMovesTowardTheLidarFastLioSlab) {
  LocalMap map(params(100, 10, false));
  map.update({0, 0, 0});
  // 15 m from the +x face (trigger is inclusive): the cube shifts +31.5 in x and the slab
  // x in [-50, -18.5) of the old cube is dropped.
  const auto u = map.update({35, 0, 0});
  ASSERT_EQ(u.status, Status::kMoved);
  ASSERT_EQ(u.boxes_to_delete.size(), 1u);
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-18.5, -50, -50));
  EXPECT_EQ(map.cube().max(), Eigen::Vector3d(81.5, 50, 50));
  const auto& slab = u.boxes_to_delete[0];
  EXPECT_EQ(slab.min(), Eigen::Vector3f(-50, -50, -50));
  EXPECT_EQ(slab.max(), Eigen::Vector3f(-18.5f, 50, 50));
  // Now near the -y face: the cube shifts -31.5 in y, dropping y in [18.5, 50] of that cube.
  const auto v = map.update({30, -35.5, 0});
  ASSERT_EQ(v.boxes_to_delete.size(), 1u);
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-18.5, -81.5, -50));
  EXPECT_EQ(v.boxes_to_delete[0].min(), Eigen::Vector3f(-18.5f, 18.5f, -50));
  EXPECT_EQ(v.boxes_to_delete[0].max(), Eigen::Vector3f(81.5f, 50, 50));
}

TEST(LocalMap, DiagonalCrossingMovesAlongTwoAxesWithHalfSpaces) {
  LocalMap map(params(100, 10, true));
  map.update({0, 0, 0});
  const auto u = map.update({-36, 0, 40});
  ASSERT_EQ(u.status, Status::kMoved);
  ASSERT_EQ(u.boxes_to_delete.size(), 2u);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-81.5, -50, -18.5));
  EXPECT_EQ(map.cube().max(), Eigen::Vector3d(18.5, 50, 81.5));
  // x moved down: everything at x >= 18.5 goes; z moved up: everything at z < -18.5 goes.
  EXPECT_EQ(u.boxes_to_delete[0].min(), Eigen::Vector3f(18.5f, -inf, -inf));
  EXPECT_EQ(u.boxes_to_delete[0].max(), Eigen::Vector3f(inf, inf, inf));
  EXPECT_EQ(u.boxes_to_delete[1].min(), Eigen::Vector3f(-inf, -inf, -inf));
  EXPECT_EQ(u.boxes_to_delete[1].max(), Eigen::Vector3f(inf, inf, -18.5f));
}

TEST(LocalMap, NonFinitePositionIgnored) {
  LocalMap map(params(100, 10, true));
  EXPECT_EQ(map.update({std::nan(""), 0, 0}).status, Status::kInvalidPosition);
  EXPECT_FALSE(map.initialized());
  map.update({1, 2, 3});
  EXPECT_EQ(map.update({0, std::numeric_limits<double>::infinity(), 0}).status,
            Status::kInvalidPosition);
  EXPECT_EQ(map.cube().min(), Eigen::Vector3d(-49, -48, -47));
}

TEST(LocalMap, TrajectoryKeepsMapInsideCube) {
  // A straight 400 m flight: after every move, applying the boxes leaves only points inside
  // the new cube, and no point within det_range of the LiDAR is ever deleted.
  LocalMap map(params(100, 10, true));
  IkdTree tree;
  std::size_t total_deleted = 0;
  for (int step = 0; step <= 400; ++step) {
    const Eigen::Vector3d p(step, 0.3 * step, 1.0);
    std::vector<Eigen::Vector3f> scan;
    for (int i = -10; i <= 10; ++i) {  // points within det_range along x and y
      scan.push_back((p + Eigen::Vector3d(i * 0.95, 0, -1)).cast<float>());
      scan.push_back((p + Eigen::Vector3d(0, i * 0.95, -1)).cast<float>());
    }
    const auto u = map.update(p);
    for (const auto& box : u.boxes_to_delete) {
      std::vector<Eigen::Vector3f> near;
      tree.box_search(Eigen::AlignedBox3f((p.array() - 10).cast<float>().matrix(),
                                          (p.array() + 10).cast<float>().matrix()),
                      near);
      for (const auto& q : near) EXPECT_FALSE(box.contains(q));
      total_deleted += tree.delete_box(box);
    }
    tree.add_points(scan, false);
    for (const auto& q : tree.flatten()) {
      ASSERT_TRUE(map.cube().contains(q.cast<double>())) << q.transpose() << " step " << step;
    }
  }
  EXPECT_GT(total_deleted, 0u);
  // The cube holds at most L of the 400 m path: the map stays bounded.
  EXPECT_LT(tree.size(), 42u * 130u);
}

}  // namespace
}  // namespace frlio::map
