// Centroid voxel filter: sort (voxel key, index) pairs, average runs of equal keys.
#include "core/voxel_filter.hpp"

#include <algorithm>
#include <cmath>

namespace frlio::core {
namespace {

// 21 bits per axis, offset so negative cells are positive: ±2^20 cells (±524 km at 0.5 m).
constexpr int64_t kOffset = int64_t{1} << 20;
constexpr int64_t kMask = (int64_t{1} << 21) - 1;

uint64_t cell(float v, double inv_leaf) {
  const double c = std::floor(double(v) * inv_leaf);
  const int64_t i = std::clamp<int64_t>(static_cast<int64_t>(c), -kOffset, kOffset - 1);
  return static_cast<uint64_t>((i + kOffset) & kMask);
}

}  // namespace

void VoxelFilter::apply(std::span<const Eigen::Vector3f> in, double leaf_m,
                        std::vector<Eigen::Vector3f>& out, VoxelRepresentative mode) {
  out.clear();
  keys_.clear();
  const double inv = 1.0 / leaf_m;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3f& p = in[i];
    if (!p.allFinite()) continue;
    const uint64_t key = (cell(p.x(), inv) << 42) | (cell(p.y(), inv) << 21) | cell(p.z(), inv);
    keys_.emplace_back(key, static_cast<uint32_t>(i));
  }
  std::sort(keys_.begin(), keys_.end());
  std::size_t i = 0;
  while (i < keys_.size()) {
    std::size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const Eigen::Vector3f& first = in[keys_[i].second];
    const Eigen::Vector3d centre =
        ((first.cast<double>() * inv).array().floor() + 0.5).matrix() * leaf_m;
    uint32_t best = keys_[i].second;
    double best_d2 = INFINITY;
    while (j < keys_.size() && keys_[j].first == keys_[i].first) {
      const Eigen::Vector3d q = in[keys_[j].second].cast<double>();
      sum += q;
      const double d2 = (q - centre).squaredNorm();
      if (d2 < best_d2) {  // strict: the earliest index wins ties (deterministic)
        best_d2 = d2;
        best = keys_[j].second;
      }
      ++j;
    }
    if (mode == VoxelRepresentative::kCentroid) {
      out.push_back((sum / double(j - i)).cast<float>());
    } else {
      out.push_back(in[best]);
    }
    i = j;
  }
}

}  // namespace frlio::core
