// Brute-force model of the incremental k-d tree for the map tests: a plain multiset of valid
// points plus the lazily deleted ones, with FAST-LIO's on-tree downsampling rule restated.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "map/ikd_tree.hpp"

namespace frlio::map::testing {

inline float oracle_sq_dist(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x();
  const float dy = a.y() - b.y();
  const float dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

inline bool lex_less(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

/// The tree's documented order of (squared distance, point): distance, then x, y, z, with -0
/// before +0 (IkdTree's tie rule).
inline bool neighbour_less(const std::pair<float, Eigen::Vector3f>& a,
                           const std::pair<float, Eigen::Vector3f>& b) {
  if (a.first != b.first) return a.first < b.first;
  for (int i = 0; i < 3; ++i) {
    const float x = a.second[i];
    const float y = b.second[i];
    if (x != y) return x < y;
    if (std::signbit(x) != std::signbit(y)) return std::signbit(x);
  }
  return false;
}

/// Brute-force k-NN with the tie rule: the (squared distance, point) pairs IkdTree::knn must
/// return, nearest first, at most k within max_dist_m (<= 0: unbounded).
inline std::vector<std::pair<float, Eigen::Vector3f>> brute_knn(
    const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q, int k, float max_dist_m) {
  const float max_d2 =
      max_dist_m > 0.0f ? max_dist_m * max_dist_m : std::numeric_limits<float>::infinity();
  std::vector<std::pair<float, Eigen::Vector3f>> all;
  for (const auto& p : pts) {
    const float d2 = oracle_sq_dist(p, q);
    if (d2 <= max_d2) all.emplace_back(d2, p);
  }
  std::sort(all.begin(), all.end(), neighbour_less);
  if (all.size() > static_cast<std::size_t>(k)) all.resize(static_cast<std::size_t>(k));
  return all;
}

inline std::vector<Eigen::Vector3f> sorted(std::vector<Eigen::Vector3f> v) {
  std::sort(v.begin(), v.end(), lex_less);
  return v;
}

inline bool in_half_open(const Eigen::AlignedBox3f& box, const Eigen::Vector3f& p) {
  return (p.array() >= box.min().array()).all() && (p.array() < box.max().array()).all();
}

inline std::array<std::int64_t, 3> voxel_of(const Eigen::Vector3f& p, float side) {
  std::array<std::int64_t, 3> v{};
  for (int a = 0; a < 3; ++a) {
    v[a] = static_cast<std::int64_t>(std::floor(static_cast<double>(p[a]) / side));
  }
  return v;
}

inline double centre_sq_dist(const Eigen::Vector3f& p, float side) {
  const auto v = voxel_of(p, side);
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double c = (static_cast<double>(v[a]) + 0.5) * side;
    const double d = static_cast<double>(p[a]) - c;
    d2 += d * d;
  }
  return d2;
}

struct Oracle {
  float voxel_m = 0.5f;
  std::vector<Eigen::Vector3f> valid;
  std::vector<Eigen::Vector3f> restorable;  // lazily deleted, not by downsampling

  void insert(const Eigen::Vector3f& p) { valid.push_back(p); }

  void insert_downsampled(const Eigen::Vector3f& p) {
    const auto v = voxel_of(p, voxel_m);
    std::vector<std::size_t> in_voxel;
    for (std::size_t i = 0; i < valid.size(); ++i) {
      if (voxel_of(valid[i], voxel_m) == v) in_voxel.push_back(i);
    }
    if (in_voxel.empty()) {
      valid.push_back(p);
      return;
    }
    std::size_t best = in_voxel[0];
    for (const std::size_t i : in_voxel) {
      if (centre_sq_dist(valid[i], voxel_m) < centre_sq_dist(valid[best], voxel_m)) best = i;
    }
    const bool new_wins = centre_sq_dist(p, voxel_m) < centre_sq_dist(valid[best], voxel_m);
    if (!new_wins && in_voxel.size() == 1) return;
    const Eigen::Vector3f winner = new_wins ? p : valid[best];
    // Downsample deletion: every point of the voxel, valid or restorable, is gone for good.
    auto in_v = [&](const Eigen::Vector3f& q) { return voxel_of(q, voxel_m) == v; };
    valid.erase(std::remove_if(valid.begin(), valid.end(), in_v), valid.end());
    restorable.erase(std::remove_if(restorable.begin(), restorable.end(), in_v), restorable.end());
    valid.push_back(winner);
  }

  template <typename Pred>
  std::size_t erase_valid_if(Pred pred) {
    std::size_t n = 0;
    std::vector<Eigen::Vector3f> keep;
    for (const auto& p : valid) {
      if (pred(p)) {
        restorable.push_back(p);
        ++n;
      } else {
        keep.push_back(p);
      }
    }
    valid.swap(keep);
    return n;
  }

  std::size_t delete_box(const Eigen::AlignedBox3f& box) {
    return erase_valid_if([&](const Eigen::Vector3f& p) { return in_half_open(box, p); });
  }
  std::size_t delete_point(const Eigen::Vector3f& q) {
    return erase_valid_if([&](const Eigen::Vector3f& p) { return p == q; });
  }

  /// `tree_restorable`: what the tree still holds (rebuilds may have dropped some).
  std::size_t restore_box(const Eigen::AlignedBox3f& box,
                          const std::vector<Eigen::Vector3f>& tree_restorable) {
    restorable.clear();
    std::size_t n = 0;
    for (const auto& p : tree_restorable) {
      if (in_half_open(box, p)) {
        valid.push_back(p);
        ++n;
      } else {
        restorable.push_back(p);
      }
    }
    return n;
  }

  std::vector<float> knn_dists(const Eigen::Vector3f& q, int k, float max_dist_m) const {
    std::vector<float> d;
    const float max_d2 =
        max_dist_m > 0.0f ? max_dist_m * max_dist_m : std::numeric_limits<float>::infinity();
    for (const auto& p : valid) {
      const float d2 = oracle_sq_dist(p, q);
      if (d2 <= max_d2) d.push_back(d2);
    }
    std::sort(d.begin(), d.end());
    if (d.size() > static_cast<std::size_t>(k)) d.resize(static_cast<std::size_t>(k));
    return d;
  }
};

/// Multiset inclusion: every element of `sub` occurs in `super` at least as often.
inline bool multiset_includes(std::vector<Eigen::Vector3f> super,
                              std::vector<Eigen::Vector3f> sub) {
  std::sort(super.begin(), super.end(), lex_less);
  std::sort(sub.begin(), sub.end(), lex_less);
  return std::includes(super.begin(), super.end(), sub.begin(), sub.end(), lex_less);
}

/// Checks one query against the oracle: exact distances, returned points valid and distinct.
inline void expect_knn_matches(const IkdTree& tree, const Oracle& oracle, const Eigen::Vector3f& q,
                               int k, float max_dist_m) {
  KnnResult r;
  tree.knn(q, k, max_dist_m, r);
  const std::vector<float> want = oracle.knn_dists(q, k, max_dist_m);
  ASSERT_EQ(r.points.size(), r.sq_dist_m2.size());
  ASSERT_EQ(r.sq_dist_m2, want) << "query " << q.transpose() << " k " << k;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_EQ(oracle_sq_dist(r.points[i], q), r.sq_dist_m2[i]);
  }
  EXPECT_TRUE(multiset_includes(oracle.valid, r.points)) << "knn returned a deleted point";
}

inline void expect_same_content(const IkdTree& tree, const Oracle& oracle) {
  ASSERT_EQ(tree.size(), oracle.valid.size());
  const auto got = sorted(tree.flatten());
  const auto want = sorted(oracle.valid);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i], want[i]) << "flatten differs at sorted index " << i;
  }
}

/// Small subtrees checked, tight criteria: rebuilds on nearly every operation.
inline IkdTreeParams aggressive_rebuild_params() {
  IkdTreeParams params;
  params.min_rebuild_size = 2;
  params.balance_criterion = 0.75;
  params.delete_criterion = 0.2;
  params.downsample_voxel_m = 0.3f;
  return params;
}

/// Runs `n_ops` random writer operations on a tree and the oracle side by side, checking
/// size() after each and content + k-NN every `check_every` operations.
inline void run_random_sequence(std::uint32_t seed, int n_ops, const IkdTreeParams& params,
                                int check_every) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.0f, 20.0f);
  std::uniform_real_distribution<float> uz(0.0f, 5.0f);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  IkdTree tree(params);
  Oracle oracle;
  oracle.voxel_m = params.downsample_voxel_m;
  auto random_point = [&]() -> Eigen::Vector3f {
    if (!oracle.valid.empty() && u01(rng) < 0.1f) {
      return oracle.valid[rng() % oracle.valid.size()];  // exact duplicate
    }
    return {ux(rng), ux(rng), uz(rng)};
  };
  auto random_box = [&]() {
    Eigen::Vector3f lo = random_point();
    Eigen::Vector3f ext(u01(rng) * 6.0f, u01(rng) * 6.0f, u01(rng) * 3.0f);
    return Eigen::AlignedBox3f(lo, lo + ext);  // min is often exactly a stored point
  };
  std::size_t restored = 0;
  std::size_t ds_dropped_or_replaced = 0;
  for (int op = 0; op < n_ops; ++op) {
    const float r = u01(rng);
    if (r < 0.35f || (r >= 0.6f && r < 0.62f)) {
      std::vector<Eigen::Vector3f> batch(1 + rng() % 20);
      for (auto& p : batch) p = random_point();
      ASSERT_EQ(tree.add_points(batch, false), batch.size());
      for (const auto& p : batch) oracle.insert(p);
    } else if (r < 0.6f) {
      std::vector<Eigen::Vector3f> batch(1 + rng() % 20);
      for (auto& p : batch) p = random_point();
      ds_dropped_or_replaced += batch.size() - tree.add_points(batch, true);
      for (const auto& p : batch) oracle.insert_downsampled(p);
    } else if (r < 0.72f) {
      const Eigen::Vector3f q = random_point();
      ASSERT_EQ(tree.delete_points(std::span(&q, 1)), oracle.delete_point(q));
    } else if (r < 0.87f) {
      const auto box = random_box();
      ASSERT_EQ(tree.delete_box(box), oracle.delete_box(box));
    } else if (r < 0.95f) {
      const auto box = random_box();
      const auto tree_restorable = tree.restorable_points();
      ASSERT_TRUE(multiset_includes(oracle.restorable, tree_restorable))
          << "the tree would restore a point never lazily deleted (or downsample-deleted)";
      const std::size_t n = tree.restore_box(box);
      ASSERT_EQ(n, oracle.restore_box(box, tree_restorable));
      restored += n;
    } else {
      tree.build(tree.flatten());  // explicit full rebuild
      oracle.restorable.clear();
    }
    ASSERT_EQ(tree.size(), oracle.valid.size()) << "after op " << op;
    if (op % check_every == check_every - 1) {
      expect_same_content(tree, oracle);
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3f q =
            u01(rng) < 0.5f ? random_point() : Eigen::Vector3f(ux(rng), ux(rng), uz(rng));
        for (const int k : {1, 5, 17}) {
          expect_knn_matches(tree, oracle, q, k, 0.0f);
          expect_knn_matches(tree, oracle, q, k, 1.5f);
        }
      }
    }
  }
  expect_same_content(tree, oracle);
  // The sequence must have exercised every path it claims to test.
  EXPECT_GT(restored, 0u);
  EXPECT_GT(ds_dropped_or_replaced, 0u);
  EXPECT_GT(tree.stats().rebuilds, 0u);
}

}  // namespace frlio::map::testing
