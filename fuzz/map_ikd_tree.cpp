// libFuzzer target: byte-driven writer operations on the incremental k-d tree; after each
// one, k-NN must equal brute force over flatten(), and size() must equal flatten().size().
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "map/ikd_tree.hpp"

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos = 0;
  bool empty() const { return pos >= size; }
  std::uint8_t byte() { return pos < size ? data[pos++] : 0; }
  float coord() { return static_cast<float>(byte() % 32) * 0.25f; }  // coarse grid: many ties
  Eigen::Vector3f point() {
    const float x = coord();
    const float y = coord();
    return {x, y, coord()};
  }
};

void check(const frlio::map::IkdTree& tree, const Eigen::Vector3f& q, int k) {
  const auto all = tree.flatten();
  if (all.size() != tree.size()) std::abort();
  std::vector<float> d2;
  for (const auto& p : all) d2.push_back((p - q).squaredNorm());
  std::sort(d2.begin(), d2.end());
  d2.resize(std::min(d2.size(), static_cast<std::size_t>(k)));
  frlio::map::KnnResult r;
  tree.knn(q, k, 0.0f, r);
  if (r.sq_dist_m2.size() != d2.size()) std::abort();
  for (std::size_t i = 0; i < d2.size(); ++i) {
    // Coordinates are multiples of 0.25 below 8: every square and sum is exact in float.
    if (r.sq_dist_m2[i] != d2[i]) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  frlio::map::IkdTreeParams params;
  params.min_rebuild_size = 2 + in.byte() % 12;
  params.balance_criterion = 0.75;
  params.delete_criterion = 0.2 + 0.1 * (in.byte() % 8);
  params.downsample_voxel_m = 0.5f;
  frlio::map::IkdTree tree(params);
  while (!in.empty()) {
    const std::uint8_t op = in.byte() % 6;
    const Eigen::Vector3f p = in.point();
    switch (op) {
      case 0:
      case 1:
        tree.add_points(std::span(&p, 1), op == 1);
        break;
      case 2:
        tree.delete_points(std::span(&p, 1));
        break;
      case 3:
        tree.delete_box(Eigen::AlignedBox3f(p, p + in.point()));
        break;
      case 4:
        tree.restore_box(Eigen::AlignedBox3f(p, p + in.point()));
        break;
      default:
        check(tree, p, 1 + in.byte() % 20);
        break;
    }
  }
  return 0;
}
