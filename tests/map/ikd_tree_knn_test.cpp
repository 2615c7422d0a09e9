// k-NN search paths of the incremental k-d tree against brute force, bit for bit: a tree deeper
// than the iterative search's inline stack (the recursive continuation), ties at the k-th
// distance and at the inclusive max distance (the small set's tie handling and rank sort), and
// subtrees under pending delete / restore operations (bucket lane masks).
#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "map_oracle.hpp"

namespace frlio::map {
namespace {

/// Checks tree.knn against brute force over `pts`: same points (bit for bit), same order, same
/// float distances.
void expect_exact_knn(const IkdTree& tree, const std::vector<Eigen::Vector3f>& pts,
                      const Eigen::Vector3f& q, int k, float max_dist_m) {
  const auto all = testing::brute_knn(pts, q, k, max_dist_m);
  KnnResult got;
  tree.knn(q, k, max_dist_m, got);
  ASSERT_EQ(got.points.size(), all.size()) << "query " << q.transpose() << " k " << k;
  ASSERT_EQ(got.sq_dist_m2.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got.sq_dist_m2[i]),
              std::bit_cast<std::uint32_t>(all[i].first))
        << "query " << q.transpose() << " k " << k << " neighbour " << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(got.points[i][a]),
                std::bit_cast<std::uint32_t>(all[i].second[a]))
          << "query " << q.transpose() << " k " << k << " neighbour " << i << " got "
          << got.points[i].transpose() << " want " << all[i].second.transpose();
    }
  }
}

TEST(IkdTreeKnn, DeepTreeBeyondTheInlineStackMatchesBruteForce) {
  // Sorted insertion with rebuilds only above 1024 points and a loose balance bound grows a
  // spine far deeper than the search's inline stack (64 levels).
  IkdTreeParams params;
  params.min_rebuild_size = 1024;
  params.balance_criterion = 0.99;
  IkdTree tree(params);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) {
    pts.emplace_back(0.01f * static_cast<float>(i), 0.1f * static_cast<float>(i % 7),
                     0.05f * static_cast<float>(i % 3));
    tree.add_points(std::span(&pts.back(), 1), false);
  }
  // depth counts a bucket as up to 5 levels: 70 means more than 64 internal nodes on a path.
  ASSERT_GE(tree.stats().depth, 70u) << "the tree must be deeper than the inline stack";
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> ux(-1.0f, 31.0f), uy(-0.2f, 0.8f);
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3f q(ux(rng), uy(rng), uy(rng));
    for (const int k : {1, 9, 17}) {
      expect_exact_knn(tree, pts, q, k, 0.0f);
      expect_exact_knn(tree, pts, q, k, 0.3f);
    }
  }
}

TEST(IkdTreeKnn, TiesAtTheKthAndAtTheMaxDistance) {
  // Query at the origin: six points at distance exactly 1 (the axis neighbours, both signs of
  // zero among them), eight at sqrt(3) (cube corners) and a few farther away. Every k from 1 to
  // 16 cuts inside a tie; max_dist 1 admits exactly the six (the bound is inclusive).
  std::vector<Eigen::Vector3f> pts;
  for (const float s : {-1.0f, 1.0f}) {
    pts.emplace_back(s, 0.0f, 0.0f);
    pts.emplace_back(0.0f, s, -0.0f);
    pts.emplace_back(-0.0f, 0.0f, s);
    for (const float t : {-1.0f, 1.0f}) {
      for (const float u : {-1.0f, 1.0f}) pts.emplace_back(s, t, u);
    }
    pts.emplace_back(2.0f * s, 0.0f, 0.0f);
  }
  IkdTree built;
  built.build(pts);
  IkdTree inserted;  // the same points, one at a time in reverse order: another layout
  for (auto it = pts.rbegin(); it != pts.rend(); ++it)
    inserted.add_points(std::span(&*it, 1), false);
  for (const IkdTree* tree : {&built, &inserted}) {
    for (int k = 1; k <= 17; ++k) {
      expect_exact_knn(*tree, pts, Eigen::Vector3f::Zero(), k, 0.0f);
      expect_exact_knn(*tree, pts, Eigen::Vector3f::Zero(), k, 1.0f);
    }
  }
}

TEST(IkdTreeKnn, PendingDeleteAndRestoreInsideBuckets) {
  // A lattice, then box deletes and restores that leave pending operations at subtree roots
  // above buckets and per-point bits inside them, then downsampled insertion (ds-deleted points
  // that a restore must not bring back). Queries compare against the tree's own valid points.
  IkdTreeParams params;
  params.downsample_voxel_m = 0.5f;
  IkdTree tree(params);
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x < 16; ++x) {
    for (int y = 0; y < 16; ++y) {
      for (int z = 0; z < 4; ++z) {
        pts.emplace_back(0.25f * static_cast<float>(x) + 0.01f,
                         0.25f * static_cast<float>(y) + 0.02f,
                         0.25f * static_cast<float>(z) + 0.03f);
      }
    }
  }
  tree.build(pts);
  tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(2.6f, 4, 1)));
  tree.restore_box(Eigen::AlignedBox3f(Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(2, 3, 0.5f)));
  const std::vector<Eigen::Vector3f> extra = {{0.2f, 0.2f, 0.2f}, {3.1f, 3.1f, 0.6f}};
  tree.add_points(extra, true);
  tree.restore_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1.5f, 4, 1)));
  const auto valid = tree.flatten();
  ASSERT_LT(valid.size(), pts.size());
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.5f, 4.5f);
  for (int i = 0; i < 150; ++i) {
    const Eigen::Vector3f q(u(rng), u(rng), 0.25f * u(rng));
    for (const int k : {1, 5, 9, 16, 17}) {
      expect_exact_knn(tree, valid, q, k, 0.0f);
      expect_exact_knn(tree, valid, q, k, 0.4f);
    }
  }
}

}  // namespace
}  // namespace frlio::map
