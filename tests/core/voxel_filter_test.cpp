// VoxelFilter against a std::map reference: one representative per occupied voxel in (x, y, z)
// cell order, for flat, wide, negative, clamped (huge) and degenerate inputs, in both modes.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/voxel_filter.hpp"

namespace frlio::core {
namespace {

std::vector<Eigen::Vector3f> reference(const std::vector<Eigen::Vector3f>& in, double leaf,
                                       VoxelRepresentative mode) {
  constexpr double kLimit = double(1 << 20);  // documented clamp: ±2^20 cells per axis
  auto cell = [&](float v) {
    return static_cast<int64_t>(std::clamp(std::floor(double(v) / leaf), -kLimit, kLimit - 1));
  };
  std::map<std::array<int64_t, 3>, std::vector<std::size_t>> voxels;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i].allFinite()) continue;
    voxels[{cell(in[i].x()), cell(in[i].y()), cell(in[i].z())}].push_back(i);
  }
  std::vector<Eigen::Vector3f> out;
  for (const auto& [key, idx] : voxels) {
    const Eigen::Vector3d centre =
        ((in[idx[0]].cast<double>() / leaf).array().floor() + 0.5).matrix() * leaf;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t best = idx[0];
    double best_d2 = INFINITY;
    for (std::size_t i : idx) {
      sum += in[i].cast<double>();
      const double d2 = (in[i].cast<double>() - centre).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    out.push_back(mode == VoxelRepresentative::kCentroid
                      ? Eigen::Vector3f((sum / double(idx.size())).cast<float>())
                      : in[best]);
  }
  return out;
}

TEST(VoxelFilter, MatchesMapReferenceOnVariedClouds) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<std::vector<Eigen::Vector3f>> clouds;
  for (const Eigen::Vector3f& scale : {Eigen::Vector3f(60, 60, 0.3f), Eigen::Vector3f(5, 80, 20),
                                       Eigen::Vector3f(1e6f, 3e5f, 1e6f)}) {
    std::vector<Eigen::Vector3f> c;
    for (int i = 0; i < 8000; ++i)
      c.emplace_back(scale.cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng))));
    for (int i = 0; i < 300; ++i) c.push_back(c[static_cast<std::size_t>(i) * 5]);  // duplicates
    clouds.push_back(c);
  }
  std::vector<Eigen::Vector3f> negative;  // one octant only, away from the origin
  for (int i = 0; i < 3000; ++i)
    negative.emplace_back(-100.0f - 3 * std::abs(u(rng)), -7.0f + u(rng), -0.5f);
  clouds.push_back(negative);
  clouds.push_back({Eigen::Vector3f(1.0f, 2.0f, 3.0f)});
  clouds.push_back(std::vector<Eigen::Vector3f>(50, Eigen::Vector3f(0.1f, 0.1f, 0.1f)));
  std::vector<Eigen::Vector3f> odd = clouds[0];
  odd[3] = Eigen::Vector3f(NAN, 0, 0);
  odd[9] = Eigen::Vector3f(0, std::numeric_limits<float>::infinity(), 0);
  odd.push_back(
      Eigen::Vector3f(std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 0));
  clouds.push_back(odd);
  VoxelFilter filter;
  std::vector<Eigen::Vector3f> out;
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    for (const double leaf : {0.05, 0.5, 4.0}) {
      for (const auto mode :
           {VoxelRepresentative::kNearestToCentre, VoxelRepresentative::kCentroid}) {
        filter.apply(clouds[k], leaf, out, mode);
        EXPECT_EQ(out, reference(clouds[k], leaf, mode)) << "cloud " << k << " leaf " << leaf;
      }
    }
  }
  filter.apply(std::vector<Eigen::Vector3f>{}, 0.5, out);
  EXPECT_TRUE(out.empty());
  filter.apply(std::vector<Eigen::Vector3f>{Eigen::Vector3f(NAN, NAN, NAN)}, 0.5, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace frlio::core
