// Incremental k-d tree on adversarial point sets: duplicates, lattices (ties everywhere),
// 1e6 m offsets, collinear and coplanar points; every query checked against brute force.
#include <map>

#include "map_oracle.hpp"

namespace frlio::map {
namespace {

using testing::expect_knn_matches;
using testing::expect_same_content;
using testing::Oracle;

/// Builds half the set, inserts the rest one by one, deletes a slab, and checks many queries.
void exercise(const std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3f>& queries,
              const Eigen::AlignedBox3f& slab) {
  IkdTree tree;
  Oracle oracle;
  const std::size_t half = pts.size() / 2;
  tree.build(std::span(pts).first(half));
  oracle.valid.assign(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(half));
  for (std::size_t i = half; i < pts.size(); ++i) {
    tree.add_points(std::span(&pts[i], 1), false);
    oracle.insert(pts[i]);
  }
  expect_same_content(tree, oracle);
  for (const auto& q : queries) {
    for (const int k : {1, 5, 20}) expect_knn_matches(tree, oracle, q, k, 0.0f);
  }
  EXPECT_EQ(tree.delete_box(slab), oracle.delete_box(slab));
  expect_same_content(tree, oracle);
  for (const auto& q : queries) {
    for (const int k : {1, 5, 20}) {
      expect_knn_matches(tree, oracle, q, k, 0.0f);
      expect_knn_matches(tree, oracle, q, k, 1.0f);
    }
  }
}

std::vector<Eigen::Vector3f> lattice(const Eigen::Vector3f& origin, float step, int nx, int ny,
                                     int nz) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      for (int z = 0; z < nz; ++z) {
        pts.push_back(origin + step * Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                                      static_cast<float>(z)));
      }
    }
  }
  return pts;
}

TEST(IkdTreeAdversarial, ManyDuplicates) {
  std::vector<Eigen::Vector3f> pts(3000, Eigen::Vector3f(1, 1, 1));
  for (int i = 0; i < 300; ++i) pts.emplace_back(static_cast<float>(i % 3), 0.0f, 2.0f);
  const std::vector<Eigen::Vector3f> queries = {{1, 1, 1}, {0, 0, 2}, {1.5f, 0.5f, 1.5f}};
  exercise(pts, queries,
           Eigen::AlignedBox3f(Eigen::Vector3f(0, -1, 1.5f), Eigen::Vector3f(1.5f, 1, 3)));
  IkdTree tree;
  tree.add_points(pts, false);
  EXPECT_LE(tree.stats().depth, 40u);  // duplicates all go right: rebuilds must cut the chain
}

TEST(IkdTreeAdversarial, RegularLatticeTiesEverywhere) {
  const auto pts = lattice({0, 0, 0}, 1.0f, 16, 16, 4);
  std::vector<Eigen::Vector3f> queries;
  for (float x = -1.0f; x < 17.0f; x += 1.5f) {
    queries.emplace_back(x, 7.5f, 1.5f);  // equidistant from many lattice points
    queries.emplace_back(x, 3.0f, 2.0f);  // on lattice points
  }
  exercise(pts, queries, Eigen::AlignedBox3f(Eigen::Vector3f(4, 4, 0), Eigen::Vector3f(8, 8, 2)));
}

TEST(IkdTreeAdversarial, HugeCoordinates) {
  // 1e6 m offsets: float spacing is 0.0625 there, so the 0.25 m lattice is exact.
  const Eigen::Vector3f origin(1.0e6f, -1.0e6f, 1.0e6f);
  auto pts = lattice(origin, 0.25f, 12, 12, 6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 3.0f);
  for (int i = 0; i < 500; ++i) pts.push_back(origin + Eigen::Vector3f(u(rng), u(rng), u(rng)));
  std::vector<Eigen::Vector3f> queries;
  for (int i = 0; i < 30; ++i) queries.push_back(origin + Eigen::Vector3f(u(rng), u(rng), u(rng)));
  exercise(pts, queries, Eigen::AlignedBox3f(origin, origin + Eigen::Vector3f(1.5f, 3.0f, 3.0f)));
}

TEST(IkdTreeAdversarial, CollinearPoints) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 2000; ++i) {
    const float t = static_cast<float>((i * 7919) % 2000) * 0.05f;  // shuffled order
    pts.emplace_back(t, 2.0f * t, -t);
  }
  std::vector<Eigen::Vector3f> queries;
  for (float t = -5.0f; t < 105.0f; t += 7.3f) queries.emplace_back(t, 2.0f * t + 1.0f, -t);
  exercise(pts, queries,
           Eigen::AlignedBox3f(Eigen::Vector3f(10, -1000, -1000), Eigen::Vector3f(50, 1000, 1000)));
}

TEST(IkdTreeAdversarial, CoplanarPoints) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), 0.0f);
  const auto grid = lattice({-10, -10, 0}, 0.5f, 40, 40, 1);
  pts.insert(pts.end(), grid.begin(), grid.end());
  std::vector<Eigen::Vector3f> queries;
  for (int i = 0; i < 30; ++i) queries.emplace_back(u(rng), u(rng), i % 2 == 0 ? 0.0f : 0.3f);
  exercise(pts, queries,
           Eigen::AlignedBox3f(Eigen::Vector3f(-10, -10, 0), Eigen::Vector3f(0, 10, 0.5f)));
}

TEST(IkdTreeAdversarial, DownsampledLatticeWithTies) {
  // Lattice points sit exactly on voxel corners: each voxel receives one lattice point (its
  // min corner), and points at equal distance from the centre tie; the tree must still keep
  // exactly one point per voxel at the minimal centre distance.
  IkdTreeParams params;
  params.downsample_voxel_m = 1.0f;
  IkdTree tree(params);
  auto pts = lattice({0, 0, 0}, 0.5f, 20, 20, 4);
  tree.add_points(pts, true);
  std::map<std::array<std::int64_t, 3>, double> best;
  for (const auto& p : pts) {
    const auto v = testing::voxel_of(p, 1.0f);
    const double d = testing::centre_sq_dist(p, 1.0f);
    if (!best.contains(v) || d < best[v]) best[v] = d;
  }
  const auto kept = tree.flatten();
  ASSERT_EQ(kept.size(), best.size());
  for (const auto& p : kept) {
    EXPECT_EQ(testing::centre_sq_dist(p, 1.0f), best[testing::voxel_of(p, 1.0f)]);
  }
}

}  // namespace
}  // namespace frlio::map
