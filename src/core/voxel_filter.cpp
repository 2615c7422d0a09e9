// Centroid voxel filter: sort (voxel key, index) pairs, average runs of equal keys.
#include "core/voxel_filter.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>

namespace frlio::core {
namespace {

// Cells are clamped to ±2^20 per axis (±524 km at 0.5 m), so any box of them packs in 63 bits.
constexpr int64_t kCellLimit = int64_t{1} << 20;

int32_t cell(float v, double inv_leaf) {
  const double c = std::floor(double(v) * inv_leaf);
  return static_cast<int32_t>(std::clamp<double>(c, -double(kCellLimit), double(kCellLimit - 1)));
}

int bit_width(int64_t span) {
  return span <= 0 ? 0 : std::bit_width(static_cast<uint64_t>(span));
}

// Stable LSD radix sort by key, 11-bit digits over the `key_bits` low bits: the keys are pushed
// in index order, so the result is ordered by (key, index), exactly what std::sort of the pairs
// gives, in linear time.
void radix_sort_by_key(std::vector<std::pair<uint64_t, uint32_t>>& v,
                       std::vector<std::pair<uint64_t, uint32_t>>& tmp, int key_bits) {
  constexpr int kBits = 11;
  constexpr int kMaxDigits = (63 + kBits - 1) / kBits;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  const int digits = (key_bits + kBits - 1) / kBits;
  std::array<std::array<uint32_t, kBuckets>, kMaxDigits> count;
  for (int d = 0; d < digits; ++d) count[d].fill(0);
  for (const auto& e : v) {
    for (int d = 0; d < digits; ++d) ++count[d][(e.first >> (d * kBits)) & (kBuckets - 1)];
  }
  tmp.resize(v.size());
  for (int d = 0; d < digits; ++d) {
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
  cells_.clear();
  const double inv = 1.0 / leaf_m;
  std::array<int32_t, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX};
  std::array<int32_t, 3> hi{INT32_MIN, INT32_MIN, INT32_MIN};
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3f& p = in[i];
    if (!p.allFinite()) continue;
    const std::array<int32_t, 3> c{cell(p.x(), inv), cell(p.y(), inv), cell(p.z(), inv)};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
    cells_.push_back({c, static_cast<uint32_t>(i)});
  }
  // Keys relative to the scan's cell box with just the bits it spans: the same (x, y, z)
  // lexicographic order as a fixed 21-bit-per-axis packing, in 2-3 radix passes instead of 6.
  const int bz = bit_width(int64_t{hi[2]} - lo[2]);
  const int by = bit_width(int64_t{hi[1]} - lo[1]);
  const int bx = bit_width(int64_t{hi[0]} - lo[0]);
  for (const CellIndex& e : cells_) {
    const auto dx = static_cast<uint64_t>(int64_t{e.cell[0]} - lo[0]);
    const auto dy = static_cast<uint64_t>(int64_t{e.cell[1]} - lo[1]);
    const auto dz = static_cast<uint64_t>(int64_t{e.cell[2]} - lo[2]);
    keys_.emplace_back((dx << (by + bz)) | (dy << bz) | dz, e.index);
  }
  radix_sort_by_key(keys_, keys_scratch_, bx + by + bz);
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
