// Incremental k-d tree: random sequences against the brute-force oracle, deletion semantics,
// downsampling, restore, rebuild balance, determinism, concurrent readers, parameter checks.
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "map_oracle.hpp"

namespace frlio::map {
namespace {

using testing::expect_knn_matches;
using testing::expect_same_content;
using testing::Oracle;
using testing::sorted;

TEST(IkdTree, RandomSequenceMatchesOracleDefaultParams) {
  testing::run_random_sequence(1, 1500, IkdTreeParams{}, 100);
}

TEST(IkdTree, RandomSequenceMatchesOracleAggressiveRebuilds) {
  const IkdTreeParams params = testing::aggressive_rebuild_params();
  testing::run_random_sequence(2, 1500, params, 100);
}

TEST(IkdTree, RandomSequenceMatchesOracleWithoutDeleteRebuilds) {
  IkdTreeParams params;
  params.delete_criterion = 1.0;  // deletions stay lazy until a balance rebuild
  testing::run_random_sequence(3, 1500, params, 100);
}

TEST(IkdTree, EmptyTree) {
  IkdTree tree;
  KnnResult r;
  r.points.push_back({1, 2, 3});  // knn must clear stale output
  r.sq_dist_m2.push_back(1.0f);
  tree.knn({0, 0, 0}, 5, 0.0f, r);
  EXPECT_TRUE(r.points.empty());
  EXPECT_TRUE(r.sq_dist_m2.empty());
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_TRUE(tree.flatten().empty());
  EXPECT_EQ(
      tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, -1), Eigen::Vector3f(1, 1, 1))),
      0u);
  EXPECT_EQ(tree.stats().depth, 0u);
  tree.build({});
  EXPECT_EQ(tree.size(), 0u);
}

TEST(IkdTree, HandComputedNeighbours) {
  IkdTree tree;
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {5, 5, 5}};
  tree.build(pts);
  KnnResult r;
  tree.knn({0.25f, 0, 0}, 3, 0.0f, r);
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_EQ(r.points[0], Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(r.sq_dist_m2[0], 0.0625f);
  EXPECT_EQ(r.points[1], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(r.sq_dist_m2[1], 0.5625f);
  EXPECT_EQ(r.points[2], Eigen::Vector3f(0, 2, 0));
  EXPECT_EQ(r.sq_dist_m2[2], 4.0625f);
  // max_dist 1 m keeps the two within 1 m (inclusive bound on the distance).
  tree.knn({0, 0, 0}, 5, 1.0f, r);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.sq_dist_m2[1], 1.0f);
}

TEST(IkdTree, KLargerThanSizeReturnsAllSorted) {
  IkdTree tree;
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 7; ++i) pts.emplace_back(static_cast<float>(i * i), 0.0f, 1.0f);
  tree.build(pts);
  tree.delete_points(std::span(&pts[3], 1));
  KnnResult r;
  tree.knn({0, 0, 1}, 100, 0.0f, r);
  ASSERT_EQ(r.points.size(), 6u);
  EXPECT_TRUE(std::is_sorted(r.sq_dist_m2.begin(), r.sq_dist_m2.end()));
  for (const auto& p : r.points) EXPECT_NE(p, pts[3]);
  // A huge k is bounded by the content, not allocated as asked.
  tree.knn({0, 0, 1}, std::numeric_limits<int>::max(), 0.0f, r);
  EXPECT_EQ(r.points.size(), 6u);
}

TEST(IkdTree, HalfOpenBoxEdges) {
  IkdTree tree;
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x <= 4; ++x) {
    for (int y = 0; y <= 4; ++y) pts.emplace_back(static_cast<float>(x), static_cast<float>(y), 0);
  }
  tree.build(pts);
  const Eigen::AlignedBox3f box(Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(3, 3, 1));
  std::vector<Eigen::Vector3f> found;
  tree.box_search(box, found);
  // x, y in {1, 2}: the min face is inside, the max face (3) is outside.
  EXPECT_EQ(sorted(found), sorted({{1, 1, 0}, {1, 2, 0}, {2, 1, 0}, {2, 2, 0}}));
  EXPECT_EQ(tree.delete_box(box), 4u);
  EXPECT_EQ(tree.size(), 21u);
  found.clear();
  tree.box_search(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(5, 5, 1)), found);
  EXPECT_EQ(found.size(), 21u);
  for (const auto& p : found) EXPECT_FALSE(testing::in_half_open(box, p));
  // A box of zero thickness holds nothing.
  EXPECT_EQ(
      tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(4, 4, 0))), 0u);
}

TEST(IkdTree, PointDeleteRemovesEveryDuplicate) {
  IkdTree tree;
  const Eigen::Vector3f a(1.5f, 2.5f, 3.5f);
  std::vector<Eigen::Vector3f> pts(50, a);
  pts.emplace_back(0, 0, 0);
  tree.add_points(pts, false);
  EXPECT_EQ(tree.size(), 51u);
  EXPECT_EQ(tree.delete_points(std::span(&a, 1)), 50u);
  EXPECT_EQ(tree.size(), 1u);
  EXPECT_EQ(tree.delete_points(std::span(&a, 1)), 0u);
}

TEST(IkdTree, NonFiniteInputIgnored) {
  IkdTree tree;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> pts = {{nan, 0, 0}, {0, inf, 0}, {1, 1, 1}};
  EXPECT_EQ(tree.add_points(pts, false), 1u);
  EXPECT_EQ(tree.add_points(pts, true), 0u);  // (1,1,1) is already its voxel's point
  EXPECT_EQ(tree.size(), 1u);
  KnnResult r;
  tree.knn({nan, 0, 0}, 1, 0.0f, r);
  EXPECT_TRUE(r.points.empty());
  EXPECT_EQ(
      tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(5, 5, 5))),
      0u);
  tree.build(pts);
  EXPECT_EQ(tree.size(), 1u);
}

TEST(IkdTree, DownsampleKeepsOnePointPerVoxelNearestTheCentre) {
  IkdTreeParams params;
  params.downsample_voxel_m = 0.5f;
  IkdTree tree(params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<Eigen::Vector3f> all;
  for (int batch = 0; batch < 20; ++batch) {
    std::vector<Eigen::Vector3f> pts(200);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng) * 0.25f};
    tree.add_points(pts, true);
    all.insert(all.end(), pts.begin(), pts.end());
  }
  const auto kept = tree.flatten();
  std::map<std::array<std::int64_t, 3>, double> best;
  for (const auto& p : all) {
    const auto v = testing::voxel_of(p, 0.5f);
    const double d = testing::centre_sq_dist(p, 0.5f);
    auto it = best.find(v);
    if (it == best.end() || d < it->second) best[v] = d;
  }
  ASSERT_EQ(kept.size(), best.size());  // exactly one per occupied voxel
  std::set<std::array<std::int64_t, 3>> seen;
  for (const auto& p : kept) {
    const auto v = testing::voxel_of(p, 0.5f);
    EXPECT_TRUE(seen.insert(v).second) << "two points in one voxel";
    EXPECT_EQ(testing::centre_sq_dist(p, 0.5f), best[v]);
  }
}

TEST(IkdTree, DownsampleKeepingExistingPointsNeverReplacesThem) {
  // The same random batches with downsample_keeps_existing: every occupied voxel holds exactly
  // the first point that fell into it, in insertion order (against a brute-force record).
  IkdTreeParams params;
  params.downsample_voxel_m = 0.5f;
  params.downsample_keeps_existing = true;
  IkdTree tree(params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::map<std::array<std::int64_t, 3>, Eigen::Vector3f> first;
  std::size_t inserted = 0;
  for (int batch = 0; batch < 20; ++batch) {
    std::vector<Eigen::Vector3f> pts(200);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng) * 0.25f};
    inserted += tree.add_points(pts, true);
    for (const auto& p : pts) first.emplace(testing::voxel_of(p, 0.5f), p);
  }
  EXPECT_EQ(inserted, first.size());  // a point counts as inserted only into an empty voxel
  const auto kept = tree.flatten();
  ASSERT_EQ(kept.size(), first.size());
  for (const auto& p : kept) EXPECT_EQ(p, first.at(testing::voxel_of(p, 0.5f)));
  // A point nearer the centre of an occupied voxel is dropped; the plain path still inserts.
  const Eigen::Vector3f occupant = kept.front();
  const auto v = testing::voxel_of(occupant, 0.5f);
  const Eigen::Vector3f centre((v[0] + 0.5f) * 0.5f, (v[1] + 0.5f) * 0.5f, (v[2] + 0.5f) * 0.5f);
  EXPECT_EQ(tree.add_points(std::vector<Eigen::Vector3f>{centre}, true), 0u);
  EXPECT_EQ(tree.size(), kept.size());
  EXPECT_EQ(tree.add_points(std::vector<Eigen::Vector3f>{centre}, false), 1u);
  EXPECT_EQ(tree.size(), kept.size() + 1);
}

TEST(IkdTree, DownsampleOnVoxelBoundariesAndNegativeCoordinates) {
  IkdTreeParams params;
  params.downsample_voxel_m = 0.1f;  // not exactly representable: the floor rule must agree
  IkdTree tree(params);
  std::vector<Eigen::Vector3f> pts;
  for (int i = -30; i <= 30; ++i) {
    const float x = static_cast<float>(i) * 0.1f;
    pts.emplace_back(x, -x, 0.3f);
    pts.emplace_back(std::nextafter(x, 1e9f), -x, 0.3f);
    pts.emplace_back(std::nextafter(x, -1e9f), -x, 0.3f);
  }
  tree.add_points(pts, true);
  const auto kept = tree.flatten();
  std::set<std::array<std::int64_t, 3>> voxels;
  for (const auto& p : pts) voxels.insert(testing::voxel_of(p, 0.1f));
  EXPECT_EQ(kept.size(), voxels.size());
  std::set<std::array<std::int64_t, 3>> seen;
  for (const auto& p : kept) EXPECT_TRUE(seen.insert(testing::voxel_of(p, 0.1f)).second);
}

TEST(IkdTree, DownsampleDeletedPointsNeverResurrect) {
  IkdTreeParams params;
  params.downsample_voxel_m = 1.0f;
  params.delete_criterion = 1.0;  // keep lazily deleted nodes in place: restore could see them
  IkdTree tree(params);
  const Eigen::Vector3f far(0.9f, 0.9f, 0.9f);  // voxel (0,0,0), centre (0.5,0.5,0.5)
  const Eigen::Vector3f mid(0.7f, 0.7f, 0.7f);
  const Eigen::Vector3f near(0.55f, 0.5f, 0.5f);
  EXPECT_EQ(tree.add_points(std::span(&far, 1), true), 1u);
  EXPECT_EQ(tree.add_points(std::span(&mid, 1), true), 1u);  // replaces `far`
  EXPECT_EQ(tree.add_points(std::span(&far, 1), true), 0u);  // farther: dropped
  EXPECT_EQ(tree.flatten(), std::vector<Eigen::Vector3f>{mid});
  // Box delete the voxel (restorable), then a nearer point arrives: the downsample deletion
  // upgrades every point of the voxel, so restoring brings back nothing but `near`.
  const Eigen::AlignedBox3f everything(Eigen::Vector3f::Constant(-10),
                                       Eigen::Vector3f::Constant(10));
  EXPECT_EQ(tree.delete_box(everything), 1u);
  EXPECT_EQ(tree.restorable_points(), std::vector<Eigen::Vector3f>{mid});
  EXPECT_EQ(tree.restore_box(everything), 1u);
  EXPECT_EQ(tree.flatten(), std::vector<Eigen::Vector3f>{mid});
  EXPECT_EQ(tree.add_points(std::span(&near, 1), true), 1u);
  EXPECT_EQ(tree.delete_box(everything), 1u);
  EXPECT_EQ(tree.restore_box(everything), 1u);
  EXPECT_EQ(tree.flatten(), std::vector<Eigen::Vector3f>{near});
  EXPECT_TRUE(tree.restorable_points().empty());
  // Plain inserts into the voxel, then a downsampled one: the best existing point survives
  // (re-inserted), the others are downsample-deleted and stay so.
  const std::vector<Eigen::Vector3f> extra = {{0.1f, 0.1f, 0.1f}, {0.2f, 0.2f, 0.2f}};
  tree.add_points(extra, false);
  EXPECT_EQ(tree.size(), 3u);
  EXPECT_EQ(tree.add_points(std::span(&far, 1), true), 0u);
  EXPECT_EQ(tree.flatten(), std::vector<Eigen::Vector3f>{near});
  EXPECT_EQ(tree.restore_box(everything), 0u);
  EXPECT_EQ(tree.size(), 1u);
}

TEST(IkdTree, DownsampleDeletionOfWholeSubtreeSurvivesRestore) {
  // A built subtree lying wholly inside one voxel is downsample-deleted lazily (pending at its
  // root); a restore over it before any writer pushes that down must not revive its children.
  IkdTreeParams params;
  params.downsample_voxel_m = 1.0f;
  params.delete_criterion = 1.0;
  IkdTree tree(params);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 64; ++i) {
    const float t = 0.05f + 0.01f * static_cast<float>(i);
    pts.emplace_back(t, t * 0.5f, 0.9f);   // voxel (0,0,0), all far from the centre
    pts.emplace_back(50.0f + t, t, 0.9f);  // elsewhere
  }
  tree.build(pts);
  const Eigen::Vector3f centre(0.5f, 0.5f, 0.5f);
  EXPECT_EQ(tree.add_points(std::span(&centre, 1), true), 1u);
  EXPECT_EQ(tree.size(), 65u);
  const Eigen::AlignedBox3f everything(Eigen::Vector3f::Constant(-100),
                                       Eigen::Vector3f::Constant(100));
  EXPECT_EQ(tree.restore_box(everything), 0u);
  EXPECT_EQ(tree.size(), 65u);
  EXPECT_EQ(tree.delete_box(everything), 65u);
  EXPECT_EQ(tree.restore_box(everything), 65u);
  std::vector<Eigen::Vector3f> in_voxel;
  tree.box_search(Eigen::AlignedBox3f(Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()), in_voxel);
  EXPECT_EQ(in_voxel, std::vector<Eigen::Vector3f>{centre});
}

TEST(IkdTree, RestoreBringsBackLazilyDeletedPoints) {
  IkdTreeParams params;
  params.delete_criterion = 1.0;
  IkdTree tree(params);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 1000; ++i) {
    pts.emplace_back(static_cast<float>(i % 10), static_cast<float>(i / 10 % 10),
                     static_cast<float>(i / 100));
  }
  tree.build(pts);
  const Eigen::AlignedBox3f half(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(5, 10, 10));
  EXPECT_EQ(tree.delete_box(half), 500u);
  EXPECT_EQ(tree.restorable_points().size(), 500u);
  EXPECT_EQ(
      tree.restore_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(5, 10, 5))),
      250u);
  EXPECT_EQ(tree.size(), 750u);
  EXPECT_EQ(tree.restore_box(half), 250u);
  EXPECT_EQ(sorted(tree.flatten()), sorted(pts));
}

TEST(IkdTree, DeleteCriterionPhysicallyRemovesPoints) {
  IkdTree tree;  // α_del = 0.5
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 4096; ++i) {
    pts.emplace_back(static_cast<float>(i % 64), static_cast<float>(i / 64), 0.0f);
  }
  tree.build(pts);
  EXPECT_EQ(
      tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(48, 64, 1))),
      3072u);
  const auto s = tree.stats();
  EXPECT_EQ(s.valid_points, 1024u);
  EXPECT_GE(s.rebuilds, 1u);
  // At most α_del of any rebuilt-or-checked subtree may stay lazily deleted.
  EXPECT_LE(s.stored_nodes, 2 * s.valid_points);
  EXPECT_TRUE(tree.restorable_points().size() <= s.stored_nodes - s.valid_points);
}

std::size_t depth_bound(std::size_t n, const IkdTreeParams& p) {
  // Every subtree above min_rebuild_size puts at most α_bal (size-1) on one side.
  const double levels =
      std::ceil(std::log(static_cast<double>(n)) / std::log(1.0 / p.balance_criterion));
  return static_cast<std::size_t>(levels) + p.min_rebuild_size + 1;
}

TEST(IkdTree, RebuildKeepsBalanceUnderSortedInsertion) {
  IkdTree tree;
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20000; ++i) pts.emplace_back(static_cast<float>(i) * 0.01f, 0.0f, 0.0f);
  for (const auto& p : pts) tree.add_points(std::span(&p, 1), false);
  auto s = tree.stats();
  EXPECT_EQ(s.valid_points, 20000u);
  EXPECT_GT(s.rebuilds, 0u);
  EXPECT_LE(s.depth, depth_bound(20000, tree.params())) << "depth " << s.depth;
  // Reverse-sorted along a diagonal, in batches.
  IkdTree tree2;
  for (int b = 0; b < 200; ++b) {
    std::vector<Eigen::Vector3f> batch;
    for (int i = 0; i < 100; ++i) {
      const float t = static_cast<float>(20000 - (b * 100 + i));
      batch.emplace_back(t, t, t);
    }
    tree2.add_points(batch, false);
  }
  s = tree2.stats();
  EXPECT_LE(s.depth, depth_bound(20000, tree2.params()));
  // A fresh build is perfectly balanced.
  tree2.build(tree2.flatten());
  EXPECT_EQ(tree2.stats().depth, 15u);  // ceil(log2(20001))
}

TEST(IkdTree, DeterministicUnderIdenticalOperations) {
  auto run = [](IkdTree& tree) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 10.0f);
    for (int i = 0; i < 200; ++i) {
      std::vector<Eigen::Vector3f> pts(30);
      for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
      tree.add_points(pts, i % 2 == 0);
      if (i % 7 == 0) {
        const Eigen::Vector3f lo(u(rng), u(rng), u(rng));
        tree.delete_box(Eigen::AlignedBox3f(lo, lo + Eigen::Vector3f::Constant(2)));
      }
    }
  };
  IkdTree a;
  IkdTree b;
  run(a);
  run(b);
  EXPECT_EQ(a.flatten(), b.flatten());  // same order, not only the same set
  EXPECT_EQ(a.stats().rebuilds, b.stats().rebuilds);
  EXPECT_EQ(a.stats().depth, b.stats().depth);
  KnnResult ra;
  KnnResult rb;
  for (float x = 0; x < 10; x += 0.37f) {
    a.knn({x, 5, x}, 5, 0.0f, ra);
    b.knn({x, 5, x}, 5, 0.0f, rb);
    EXPECT_EQ(ra.points, rb.points);
    EXPECT_EQ(ra.sq_dist_m2, rb.sq_dist_m2);
  }
}

TEST(IkdTree, ConcurrentReadersMatchSingleThread) {
  IkdTree tree;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 30.0f);
  std::vector<Eigen::Vector3f> pts(20000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng) * 0.1f};
  tree.build(pts);
  tree.delete_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(10, 30, 5)));
  std::vector<Eigen::Vector3f> queries(2000);
  for (auto& q : queries) q = {u(rng), u(rng), 1.0f};
  std::vector<KnnResult> reference(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) tree.knn(queries[i], 5, 0.0f, reference[i]);
  std::vector<std::vector<KnnResult>> per_thread(3, std::vector<KnnResult>(queries.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < per_thread.size(); ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < queries.size(); ++i) {
        tree.knn(queries[i], 5, 0.0f, per_thread[t][i]);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& results : per_thread) {
    for (std::size_t i = 0; i < queries.size(); ++i) {
      ASSERT_EQ(results[i].points, reference[i].points);
    }
  }
}

TEST(IkdTree, MoveTransfersContent) {
  IkdTree a;
  const std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {4, 5, 6}};
  a.build(pts);
  IkdTree b(std::move(a));
  EXPECT_EQ(b.size(), 2u);
  IkdTree c;
  c = std::move(b);
  EXPECT_EQ(sorted(c.flatten()), sorted(pts));
}

TEST(IkdTree, ParamsValidateNamesTheKey) {
  IkdTreeParams p;
  EXPECT_FALSE(p.validate().has_value());
  p.delete_criterion = 0.0;
  ASSERT_TRUE(p.validate().has_value());
  EXPECT_NE(p.validate()->find("delete_criterion"), std::string::npos);
  EXPECT_THROW(IkdTree{p}, std::invalid_argument);
  p = IkdTreeParams{};
  p.balance_criterion = 0.52;  // a fresh build of 11 nodes would already violate it
  ASSERT_TRUE(p.validate().has_value());
  EXPECT_NE(p.validate()->find("balance_criterion"), std::string::npos);
  p.balance_criterion = 1.0;
  EXPECT_TRUE(p.validate().has_value());
  p = IkdTreeParams{};
  p.downsample_voxel_m = 0.0f;
  ASSERT_TRUE(p.validate().has_value());
  EXPECT_NE(p.validate()->find("downsample_voxel_m"), std::string::npos);
  p = IkdTreeParams{};
  p.min_rebuild_size = 0;
  EXPECT_NE(p.validate()->find("min_rebuild_size"), std::string::npos);
  p.min_rebuild_size = IkdTreeParams::kMaxMinRebuildSize + 1;
  EXPECT_TRUE(p.validate().has_value());
}

}  // namespace
}  // namespace frlio::map
