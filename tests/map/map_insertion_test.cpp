// FAST-LIO's map insertion cases on hand-built neighbourhoods (voxel 0.5 m, centre 0.25).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "map/map_insertion.hpp"

namespace frlio::map {
namespace {

const MapInsertionParams kParams{0.5f, 5};
const Eigen::Vector3f kPoint(0.1f, 0.1f, 0.1f);  // voxel (0,0,0), centre (0.25, 0.25, 0.25)

TEST(MapInsertion, NoNeighboursInsertsDownsampled) {
  EXPECT_EQ(classify_insertion(kPoint, {}, kParams), InsertionCase::kDownsampled);
}

TEST(MapInsertion, NearestOutsideVoxelOnEveryAxisInsertsPlain) {
  const std::vector<Eigen::Vector3f> nn = {{0.76f, -0.26f, 0.76f}};  // offsets 0.51 > 0.25
  EXPECT_EQ(classify_insertion(kPoint, nn, kParams), InsertionCase::kPlain);
  // Inside the slab of the voxel on one axis (y offset 0.2 <= 0.25): not case 1.
  const std::vector<Eigen::Vector3f> nn2 = {{0.76f, 0.45f, 0.76f}};
  EXPECT_EQ(classify_insertion(kPoint, nn2, kParams), InsertionCase::kDownsampled);
}

TEST(MapInsertion, NeighbourCloserToCentreSkips) {
  // The point is 0.15 sqrt(3) = 0.26 m from the centre; the 4th neighbour is 0.05 m from it.
  std::vector<Eigen::Vector3f> nn = {{0.12f, 0.1f, 0.1f},
                                     {0.0f, 0.1f, 0.1f},
                                     {0.1f, 0.0f, 0.1f},
                                     {0.25f, 0.25f, 0.3f},
                                     {0.6f, 0.6f, 0.6f}};
  EXPECT_EQ(classify_insertion(kPoint, nn, kParams), InsertionCase::kSkip);
  // With fewer than num_match_points neighbours the skip test is not trusted.
  nn.pop_back();
  EXPECT_EQ(classify_insertion(kPoint, nn, kParams), InsertionCase::kDownsampled);
}

TEST(MapInsertion, AllNeighboursFartherFromCentreInsertsDownsampled) {
  const std::vector<Eigen::Vector3f> nn = {{0.05f, 0.1f, 0.1f},
                                           {0.0f, 0.0f, 0.0f},
                                           {-0.1f, 0.1f, 0.1f},
                                           {0.1f, -0.2f, 0.1f},
                                           {0.4f, 0.4f, -0.1f}};
  EXPECT_EQ(classify_insertion(kPoint, nn, kParams), InsertionCase::kDownsampled);
}

TEST(MapInsertion, NonFinitePointIsInvalid) {
  const Eigen::Vector3f nan_p(std::nanf(""), 0, 0);
  EXPECT_EQ(classify_insertion(nan_p, {}, kParams), InsertionCase::kInvalid);
}

TEST(MapInsertion, PlanSplitsBatchAndInitialPhaseDownsamplesAll) {
  std::vector<Eigen::Vector3f> pts = {kPoint, kPoint, {std::nanf(""), 0, 0}};
  std::vector<KnnResult> nn(3);
  nn[0].points = {{0.76f, 0.76f, 0.76f}};                                                // plain
  nn[1].points = std::vector<Eigen::Vector3f>(5, Eigen::Vector3f(0.25f, 0.25f, 0.25f));  // skip
  MapInsertionPlan plan;
  plan_map_insertion(pts, nn, kParams, false, plan);
  EXPECT_EQ(plan.without_downsample.size(), 1u);
  EXPECT_EQ(plan.with_downsample.size(), 0u);
  EXPECT_EQ(plan.skipped, 1u);
  EXPECT_EQ(plan.invalid, 1u);
  plan_map_insertion(pts, nn, kParams, true, plan);
  EXPECT_EQ(plan.with_downsample.size(), 2u);
  EXPECT_EQ(plan.invalid, 1u);
  nn.pop_back();
  EXPECT_THROW(plan_map_insertion(pts, nn, kParams, false, plan), std::invalid_argument);
}

TEST(MapInsertion, ApplyInsertsIntoTree) {
  IkdTreeParams tp;
  tp.downsample_voxel_m = 0.5f;
  IkdTree tree(tp);
  MapInsertionPlan plan;
  plan.without_downsample = {{5, 5, 5}};
  plan.with_downsample = {{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}, {0.3f, 0.3f, 0.3f}};
  const auto counts = apply_map_insertion(tree, plan);
  EXPECT_EQ(counts.inserted_plain, 1u);
  EXPECT_EQ(counts.inserted_downsampled, 2u);  // (0.2) beats (0.1); 0.3f is farther than 0.2f
  EXPECT_EQ(tree.size(), 2u);
}

}  // namespace
}  // namespace frlio::map

namespace frlio::map {
namespace {

// A wall's noisy points are treated alike on both sides of a voxel face. Skipping only the ones
// beyond the face kept those on the mapped side, so each wall's map points moved towards its
// voxel's interior; where a wall crosses the grid at a slant, that tilts the mapped wall towards
// the grid axes (measured: the arena map rotated by 2-3x the init levelling error).
TEST(MapInsertion, SurfaceSkipDoesNotDependOnTheSideOfAVoxelFace) {
  MapInsertionParams params{0.5f, 5};
  params.skip_represented_surface = true;
  const InsertionPlane wall{Eigen::Vector3f::UnitX(), -0.49f};  // x = 0.49, mapped in x < 0.5
  const std::vector<Eigen::Vector3f> nn = {{0.48f, 0.1f, 0.12f},
                                           {0.49f, 0.05f, 0.08f},
                                           {0.47f, 0.12f, 0.05f},
                                           {0.49f, 0.0f, 0.15f},
                                           {0.48f, 0.15f, 0.02f}};
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  int inserted_inside = 0, inserted_beyond = 0, inside = 0, beyond = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f p(0.49f + noise(rng), 0.1f, 0.1f);
    const bool is_beyond = p.x() >= 0.5f;
    (is_beyond ? beyond : inside) += 1;
    const InsertionCase c = classify_insertion(p, nn, params, wall);
    if (c == InsertionCase::kDownsampled || c == InsertionCase::kPlain) {
      (is_beyond ? inserted_beyond : inserted_inside) += 1;
    }
  }
  ASSERT_GT(inside, 500);
  ASSERT_GT(beyond, 500);
  // Every one of them is within voxel/4 of the mapped plane: none adds to the map, on either side.
  EXPECT_EQ(inserted_inside, 0);
  EXPECT_EQ(inserted_beyond, 0);
  // Off, FAST-LIO's own rule decides; a point at the voxel centre's height and nearer it than
  // every neighbour is inserted (downsampled) on the mapped side.
  params.skip_represented_surface = false;
  EXPECT_EQ(classify_insertion(Eigen::Vector3f(0.49f, 0.24f, 0.24f), nn, params, wall),
            InsertionCase::kDownsampled);
}

// kSkipSurface: a wall at x = 0.5 (a voxel face, voxel 0.5 m) mapped in voxel x in [0, 0.5);
// range noise puts a point at x = 0.52, in the empty voxel beyond the face.
TEST(MapInsertion, PointRepeatingAMappedSurfaceAcrossAVoxelFaceIsSkipped) {
  MapInsertionParams params{0.5f, 5};
  params.skip_represented_surface = true;
  const Eigen::Vector3f p(0.52f, 0.1f, 0.1f);
  // Neighbours on the wall, all farther from the point's voxel centre (0.75, 0.25, 0.25) than the
  // point itself, so FAST-LIO's own skip rule does not apply.
  const std::vector<Eigen::Vector3f> nn = {{0.48f, 0.1f, 0.12f},
                                           {0.49f, 0.05f, 0.08f},
                                           {0.47f, 0.12f, 0.05f},
                                           {0.49f, 0.0f, 0.15f},
                                           {0.48f, 0.15f, 0.02f}};
  const InsertionPlane wall{Eigen::Vector3f::UnitX(), -0.49f};  // x = 0.49
  EXPECT_EQ(classify_insertion(p, nn, params, wall), InsertionCase::kSkipSurface);
  // Off: FAST-LIO's rule (nearest outside the voxel on x only: downsampled insertion).
  params.skip_represented_surface = false;
  EXPECT_EQ(classify_insertion(p, nn, params, wall), InsertionCase::kDownsampled);
  params.skip_represented_surface = true;
  // No plane, or farther than voxel/4 from it (a real surface in front of the wall): inserted.
  EXPECT_EQ(classify_insertion(p, nn, params, InsertionPlane{}), InsertionCase::kDownsampled);
  const Eigen::Vector3f in_front(0.64f, 0.1f, 0.1f);  // 0.15 m > 0.125 m
  EXPECT_NE(classify_insertion(in_front, nn, params, wall), InsertionCase::kSkipSurface);
  // The surface extends along itself into a new voxel (y = 0.6): its projection is there too,
  // and no neighbour holds that voxel: inserted, so the map grows along real surfaces.
  const Eigen::Vector3f along(0.49f, 0.6f, 0.1f);
  EXPECT_NE(classify_insertion(along, nn, params, wall), InsertionCase::kSkipSurface);
  // The projection's voxel is empty of neighbours: inserted.
  const std::vector<Eigen::Vector3f> far_nn = {{0.9f, 0.9f, 0.9f}};
  EXPECT_NE(classify_insertion(p, far_nn, params, wall), InsertionCase::kSkipSurface);
  // The plan counts it, and checks the planes' count.
  std::vector<Eigen::Vector3f> pts = {p};
  std::vector<KnnResult> knn(1);
  knn[0].points = nn;
  MapInsertionPlan plan;
  const std::vector<InsertionPlane> planes = {wall};
  plan_map_insertion(pts, knn, params, false, plan, planes);
  EXPECT_EQ(plan.skipped, 1u);
  EXPECT_EQ(plan.skipped_surface, 1u);
  EXPECT_TRUE(plan.with_downsample.empty());
  const std::vector<InsertionPlane> two = {wall, wall};
  EXPECT_THROW(plan_map_insertion(pts, knn, params, false, plan, two), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::map
