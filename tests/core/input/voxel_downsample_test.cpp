// voxel_downsample: hand-computed representatives, determinism, negative coordinates.
#include "core/input/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <random>

namespace frlio::core {
namespace {

LidarPoint pt(float x, float y, float z, int64_t t, float intensity = 0) {
  LidarPoint p;
  p.x_m = x;
  p.y_m = y;
  p.z_m = z;
  p.t_ns = t;
  p.intensity = intensity;
  return p;
}

TEST(VoxelDownsample, CentroidAveragesPositionIntensityAndTime) {
  const std::vector<LidarPoint> in = {pt(0.1f, 0.1f, 0.1f, 100, 10), pt(0.3f, 0.2f, 0.4f, 300, 30),
                                      pt(-0.1f, 0.1f, 0.1f, 200, 5)};  // x < 0: its own voxel
  const auto out = voxel_downsample(in, 0.5, VoxelMode::kCentroid);
  ASSERT_EQ(out.size(), 2u);
  // Both have t = 200; equal times keep the order in which the voxels first appeared.
  EXPECT_EQ(out[0].t_ns, 200);  // mean of 100 and 300
  EXPECT_FLOAT_EQ(out[0].x_m, 0.2f);
  EXPECT_FLOAT_EQ(out[0].y_m, 0.15f);
  EXPECT_FLOAT_EQ(out[0].z_m, 0.25f);
  EXPECT_FLOAT_EQ(out[0].intensity, 20.0f);
  EXPECT_EQ(out[1].t_ns, 200);
  EXPECT_FLOAT_EQ(out[1].x_m, -0.1f);
}

TEST(VoxelDownsample, NearestToCentreKeepsARealPointAndFirstOnTies) {
  // Binary-exact offsets from the centre (0.25, 0.25, 0.25) of the 0.5 m voxel.
  const std::vector<LidarPoint> in = {pt(0.125f, 0.25f, 0.25f, 1), pt(0.375f, 0.25f, 0.25f, 2),
                                      pt(0.25f, 0.25f, 0.3125f, 3)};
  auto out = voxel_downsample(in, 0.5);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].t_ns, 3);
  out = voxel_downsample({in[0], in[1]}, 0.5);  // equal distance 0.125: the earlier wins
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].t_ns, 1);
}

TEST(VoxelDownsample, DeterministicAndOnePointPerOccupiedVoxel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  std::vector<LidarPoint> in;
  for (int i = 0; i < 20000; ++i) in.push_back(pt(u(rng), u(rng), u(rng), i));
  const auto a = voxel_downsample(in, 1.0);
  const auto b = voxel_downsample(in, 1.0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].t_ns, b[i].t_ns);
  EXPECT_EQ(a.size(), 1000u);  // 10x10x10 voxels of 1 m, all occupied by 20 points on average
}

TEST(VoxelDownsample, RejectsNonPositiveLeaf) {
  EXPECT_THROW(voxel_downsample({}, 0.0), std::invalid_argument);
  EXPECT_THROW(voxel_downsample({}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::core
