// Centroid voxel filter: sort (voxel key, index) pairs, average runs of equal keys.
#include "core/voxel_filter.hpp"

#include <algorithm>
#include <array>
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

// Stable LSD radix sort by key, 11-bit digits: the keys are pushed in index order, so the
// result is ordered by (key, index), exactly what std::sort of the pairs gives, in linear time.
void radix_sort_by_key(std::vector<std::pair<uint64_t, uint32_t>>& v,
                       std::vector<std::pair<uint64_t, uint32_t>>& tmp) {
  constexpr int kBits = 11;
  constexpr int kDigits = (63 + kBits - 1) / kBits;  // keys use 63 bits
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  std::array<std::array<uint32_t, kBuckets>, kDigits> count{};
  for (const auto& e : v) {
    for (int d = 0; d < kDigits; ++d) ++count[d][(e.first >> (d * kBits)) & (kBuckets - 1)];
  }
  tmp.resize(v.size());
  for (int d = 0; d < kDigits; ++d) {
    std::array<uint32_t, kBuckets>& c = count[d];
    if (c[(v.empty() ? 0 : v[0].first >> (d * kBits)) & (kBuckets - 1)] == v.size()) continue;
    uint32_t sum = 0;
    for (uint32_t& b : c) {
      const uint32_t n = b;
      b = sum;
      sum += n;
    }
    for (const auto& e : v) tmp[c[(e.first >> (d * kBits)) & (kBuckets - 1)]++] = e;
    v.swap(tmp);
  }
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
  radix_sort_by_key(keys_, keys_scratch_);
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
