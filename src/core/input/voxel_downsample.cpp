// Voxel downsampling: one representative per occupied voxel, chosen deterministically.
#include "core/input/voxel_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace frlio::core {
namespace {

struct VoxelKey {
  int32_t x, y, z;
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const {
    // Large primes (as in the usual spatial hash); only the bucket spread depends on them.
    const auto h = static_cast<uint64_t>(static_cast<uint32_t>(k.x)) * 73856093ULL ^
                   static_cast<uint64_t>(static_cast<uint32_t>(k.y)) * 19349669ULL ^
                   static_cast<uint64_t>(static_cast<uint32_t>(k.z)) * 83492791ULL;
    return static_cast<size_t>(h);
  }
};

struct Cell {
  size_t best = 0;  // kNearestToCentre: input index of the representative
  double best_d2 = 0.0;
  double sx = 0, sy = 0, sz = 0, si = 0;  // kCentroid sums
  double st = 0;  // time sum relative to the first point's time (keeps precision)
  size_t first = 0;
  int64_t n = 0;
};

int32_t cell_of(float v, double inv_leaf) {
  // Clamped so that absurd inputs cannot overflow the cast (they share the outermost cells).
  const double c = std::floor(static_cast<double>(v) * inv_leaf);
  return static_cast<int32_t>(std::clamp(c, -2.0e9, 2.0e9));
}

}  // namespace

std::vector<LidarPoint> voxel_downsample(const std::vector<LidarPoint>& in, double leaf_m,
                                         VoxelMode mode) {
  if (!(leaf_m > 0.0)) throw std::invalid_argument("voxel_downsample: leaf_m must be > 0");
  const double inv = 1.0 / leaf_m;
  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> index;  // key -> position in `cells`
  index.reserve(in.size() / 2 + 1);
  std::vector<Cell> cells;  // in order of first appearance: deterministic
  for (size_t i = 0; i < in.size(); ++i) {
    const LidarPoint& p = in[i];
    const VoxelKey key{cell_of(p.x_m, inv), cell_of(p.y_m, inv), cell_of(p.z_m, inv)};
    auto [it, inserted] = index.try_emplace(key, cells.size());
    if (inserted) cells.push_back(Cell{i, 0.0, 0, 0, 0, 0, 0, i, 0});
    Cell& c = cells[it->second];
    if (mode == VoxelMode::kNearestToCentre) {
      const double cx = (key.x + 0.5) * leaf_m - p.x_m;
      const double cy = (key.y + 0.5) * leaf_m - p.y_m;
      const double cz = (key.z + 0.5) * leaf_m - p.z_m;
      const double d2 = cx * cx + cy * cy + cz * cz;
      if (c.n == 0 || d2 < c.best_d2) {  // strict: ties keep the earlier point
        c.best = i;
        c.best_d2 = d2;
      }
    } else {
      c.sx += p.x_m;
      c.sy += p.y_m;
      c.sz += p.z_m;
      c.si += p.intensity;
      c.st += static_cast<double>(p.t_ns - in[c.first].t_ns);
    }
    ++c.n;
  }
  std::vector<LidarPoint> out;
  out.reserve(cells.size());
  for (const Cell& c : cells) {
    if (mode == VoxelMode::kNearestToCentre) {
      out.push_back(in[c.best]);
      continue;
    }
    const double n = static_cast<double>(c.n);
    LidarPoint q = in[c.first];
    q.x_m = static_cast<float>(c.sx / n);
    q.y_m = static_cast<float>(c.sy / n);
    q.z_m = static_cast<float>(c.sz / n);
    q.intensity = static_cast<float>(c.si / n);
    q.t_ns = in[c.first].t_ns + static_cast<int64_t>(std::llround(c.st / n));
    out.push_back(q);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const LidarPoint& a, const LidarPoint& b) { return a.t_ns < b.t_ns; });
  return out;
}

}  // namespace frlio::core
