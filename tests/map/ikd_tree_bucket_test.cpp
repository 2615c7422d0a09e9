// Leaf buckets of the incremental k-d tree against brute force: bucket splits while points are
// lazily deleted, rebuilds of bucketed subtrees, k-NN with a maximum distance across buckets,
// and the coordinate tie rule (results independent of layout and history).
#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "map_oracle.hpp"

namespace frlio::map {
namespace {

using testing::expect_knn_matches;
using testing::expect_same_content;
using testing::Oracle;

/// Brute force with the tie rule: the exact points (not only distances) a query must return.
std::vector<Eigen::Vector3f> brute_knn_points(const std::vector<Eigen::Vector3f>& pts,
                                              const Eigen::Vector3f& q, int k, float max_dist_m) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& [d2, p] : testing::brute_knn(pts, q, k, max_dist_m)) out.push_back(p);
  return out;
}

void expect_bitwise_equal(const std::vector<Eigen::Vector3f>& got,
                          const std::vector<Eigen::Vector3f>& want, const Eigen::Vector3f& q) {
  ASSERT_EQ(got.size(), want.size()) << "query " << q.transpose();
  for (std::size_t i = 0; i < got.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(got[i][a]), std::bit_cast<std::uint32_t>(want[i][a]))
          << "query " << q.transpose() << " neighbour " << i << " got " << got[i].transpose()
          << " want " << want[i].transpose();
    }
  }
}

std::vector<Eigen::Vector3f> lattice(float step, int nx, int ny, int nz) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      for (int z = 0; z < nz; ++z) {
        pts.emplace_back(step * static_cast<float>(x), step * static_cast<float>(y),
                         step * static_cast<float>(z));
      }
    }
  }
  return pts;
}

TEST(IkdTreeBuckets, SplitsKeepLazilyDeletedPointsRestorable) {
  // No rebuilds at all (600 points, no subtree above min_rebuild_size): every lazily deleted
  // point stays stored through the bucket splits that the later inserts into the same small
  // region cause, so restore must bring all of them back.
  IkdTreeParams params;
  params.min_rebuild_size = IkdTreeParams::kMaxMinRebuildSize;
  IkdTree tree(params);
  Oracle oracle;
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> deleted;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng) * 0.2f);
    tree.add_points(std::span(&p, 1), false);
    oracle.insert(p);
    if (i % 3 == 0) {  // delete a recent point: it sits in a bucket that will still split
      ASSERT_EQ(tree.delete_points(std::span(&p, 1)), oracle.delete_point(p));
      deleted.push_back(p);
    }
    if (i % 50 == 49) {
      expect_same_content(tree, oracle);
      for (int j = 0; j < 5; ++j) {
        const Eigen::Vector3f q(u(rng), u(rng), u(rng) * 0.2f);
        expect_knn_matches(tree, oracle, q, 5, 0.0f);
        expect_knn_matches(tree, oracle, q, 20, 0.3f);
      }
    }
  }
  EXPECT_EQ(tree.stats().rebuilds, 0u);
  EXPECT_GT(tree.stats().leaf_buckets, 20u);  // the region really was split many times
  EXPECT_EQ(testing::sorted(tree.restorable_points()), testing::sorted(deleted));
  const Eigen::AlignedBox3f all(Eigen::Vector3f::Constant(-1.0f), Eigen::Vector3f::Constant(2.0f));
  EXPECT_EQ(tree.restore_box(all), deleted.size());
  EXPECT_EQ(tree.size(), 600u);
}

TEST(IkdTreeBuckets, RebuildOfBucketedSubtreesMatchesOracle) {
  // Aggressive criteria: almost every delete re-lays bucketed subtrees, and box deletes cut
  // through buckets (some points of a bucket in the box, others not).
  const IkdTreeParams params = testing::aggressive_rebuild_params();
  IkdTree tree(params);
  Oracle oracle;
  oracle.voxel_m = params.downsample_voxel_m;
  const auto pts = lattice(0.13f, 20, 20, 3);
  tree.build(pts);
  oracle.valid = pts;
  std::mt19937 rng(22);
  std::uniform_real_distribution<float> u(0.0f, 2.6f);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3f lo(u(rng), u(rng), -0.1f);
    const Eigen::AlignedBox3f box(lo, lo + Eigen::Vector3f(0.21f, 0.35f, 0.2f));
    ASSERT_EQ(tree.delete_box(box), oracle.delete_box(box));
    std::vector<Eigen::Vector3f> batch(12);
    for (auto& p : batch) p = {u(rng), u(rng), 0.1f};
    tree.add_points(batch, false);
    for (const auto& p : batch) oracle.insert(p);
    if (i % 10 == 9) {
      const Eigen::AlignedBox3f back(Eigen::Vector3f(0.5f, 0.5f, -1),
                                     Eigen::Vector3f(1.5f, 1.5f, 1));
      const auto restorable = tree.restorable_points();
      ASSERT_EQ(tree.restore_box(back), oracle.restore_box(back, restorable));
    }
    expect_same_content(tree, oracle);
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3f q(u(rng), u(rng), 0.13f);
      expect_knn_matches(tree, oracle, q, 5, 0.0f);
      expect_knn_matches(tree, oracle, q, 17, 0.25f);
    }
  }
  const auto s = tree.stats();
  EXPECT_GT(s.rebuilds, 10u);
  EXPECT_GT(s.leaf_buckets, 0u);
}

TEST(IkdTreeBuckets, KnnMaxDistanceAcrossBuckets) {
  // A 0.1 m lattice (many exact distance ties, bounds that equal the limit) queried with radii
  // that reach over several buckets, including radii equal to a lattice distance (inclusive).
  const auto pts = lattice(0.1f, 30, 30, 2);
  IkdTree tree;
  tree.build(pts);
  ASSERT_GT(tree.stats().leaf_buckets, 50u);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-0.2f, 3.1f);
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3f q =
        i % 2 == 0 ? pts[rng() % pts.size()] : Eigen::Vector3f(u(rng), u(rng), 0.05f);
    for (const float r : {0.1f, 0.15f, 0.2f, 0.35f, 0.6f}) {
      for (const int k : {1, 5, 40}) {
        KnnResult got;
        tree.knn(q, k, r, got);
        expect_bitwise_equal(got.points, brute_knn_points(pts, q, k, r), q);
      }
    }
  }
}

TEST(IkdTreeBuckets, TieRuleIndependentOfLayoutAndHistory) {
  // Three trees with the same valid points laid out differently: built at once, inserted one by
  // one in shuffled order, and grown with extra points that were deleted again. Every query must
  // return the same points, bit for bit, and the brute-force order (distance, then x, y, z).
  const auto pts = lattice(0.25f, 12, 12, 3);
  IkdTree built;
  built.build(pts);
  IkdTree inserted;
  auto shuffled = pts;
  std::mt19937 rng(24);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (const auto& p : shuffled) inserted.add_points(std::span(&p, 1), false);
  IkdTree churned;
  std::uniform_real_distribution<float> u(0.0f, 2.75f);
  for (std::size_t i = 0; i < pts.size(); i += 40) {
    churned.add_points(std::span(pts).subspan(i, std::min<std::size_t>(40, pts.size() - i)), false);
    std::vector<Eigen::Vector3f> extra(25);
    for (auto& p : extra) p = {u(rng), u(rng), 5.0f};  // z = 5: outside the lattice
    churned.add_points(extra, false);
    churned.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, 4), Eigen::Vector3f(4, 4, 6)));
  }
  ASSERT_EQ(churned.size(), pts.size());
  for (int i = 0; i < 80; ++i) {
    // Lattice points, cell centres, edge midpoints: equidistant from 2, 4 or 8 points.
    const Eigen::Vector3f base = pts[rng() % pts.size()];
    const Eigen::Vector3f q = base + Eigen::Vector3f(0.125f * static_cast<float>(i % 2),
                                                     0.125f * static_cast<float>((i / 2) % 2),
                                                     0.125f * static_cast<float>((i / 4) % 2));
    for (const int k : {1, 3, 5, 6, 20}) {
      const auto want = brute_knn_points(pts, q, k, 0.0f);
      for (const IkdTree* tree : {&built, &inserted, &churned}) {
        KnnResult got;
        tree->knn(q, k, 0.0f, got);
        expect_bitwise_equal(got.points, want, q);
      }
    }
  }
}

TEST(IkdTreeBuckets, NegativeZeroOrdersBeforePositiveZero) {
  IkdTree tree;
  const std::vector<Eigen::Vector3f> pts = {{0.0f, 0.0f, 1.0f}, {-0.0f, 0.0f, 1.0f}};
  tree.build(pts);
  KnnResult r;
  tree.knn({0, 0, 0}, 1, 0.0f, r);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_TRUE(std::signbit(r.points[0].x()));
  tree.knn({0, 0, 0}, 2, 0.0f, r);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(std::signbit(r.points[0].x()));
  EXPECT_FALSE(std::signbit(r.points[1].x()));
}

TEST(IkdTreeBuckets, SmallBuildIsOneBucketWithEquivalentDepth) {
  for (const std::size_t n : {1u, 2u, 7u, 16u}) {
    IkdTree tree;
    tree.build(lattice(1.0f, static_cast<int>(n), 1, 1));
    const auto s = tree.stats();
    EXPECT_EQ(s.leaf_buckets, 1u) << n;
    EXPECT_EQ(s.depth, static_cast<std::size_t>(std::bit_width(n))) << n;  // ceil(log2(n + 1))
  }
  IkdTree tree;
  tree.build(lattice(1.0f, 17, 1, 1));  // one point more: a node and two buckets
  EXPECT_EQ(tree.stats().leaf_buckets, 2u);
  EXPECT_EQ(tree.stats().depth, 5u);  // ceil(log2(18))
}

}  // namespace
}  // namespace frlio::map
