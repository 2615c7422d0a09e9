// Neighbour reuse in the IESKF passes (scan_registration.hpp) and the radix-sorted voxel filter:
// both must give exactly what the plain computation gives.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/scan_registration.hpp"
#include "core/voxel_filter.hpp"
#include "map/ikd_tree.hpp"

namespace frlio::core {
namespace {

// Surface-like map: three noisy planes on a 0.2 m grid, plus scattered points.
std::vector<Eigen::Vector3f> make_map(std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<Eigen::Vector3f> pts;
  for (float a = -3.0f; a <= 3.0f; a += 0.2f) {
    for (float b = -3.0f; b <= 3.0f; b += 0.2f) {
      pts.emplace_back(a + noise(rng), b + noise(rng), -1.0f + noise(rng));  // floor
      pts.emplace_back(3.0f + noise(rng), a + noise(rng), b + noise(rng));   // wall
      pts.emplace_back(a + noise(rng), 2.5f + noise(rng), b + noise(rng));   // wall
    }
  }
  for (int i = 0; i < 300; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

// make_map() in a tree on its 0.2 m voxels, and queries near its points.
struct MapAndQueries {
  std::mt19937 rng;
  std::vector<Eigen::Vector3f> map_pts;
  map::IkdTree tree;
  std::uniform_int_distribution<std::size_t> pick;
  std::normal_distribution<float> off{0.0f, 0.05f};

  explicit MapAndQueries(unsigned seed)
      : rng(seed), map_pts(make_map(rng)), tree(voxel_params()), pick(0, map_pts.size() - 1) {
    tree.build(map_pts);
  }
  static map::IkdTreeParams voxel_params() {
    map::IkdTreeParams tp;
    tp.downsample_voxel_m = 0.2f;
    return tp;
  }
  Eigen::Vector3f query() {
    return map_pts[pick(rng)] + Eigen::Vector3f(off(rng), off(rng), off(rng));
  }
  Eigen::Vector3f moved(const Eigen::Vector3f& q, float step_m) {
    const Eigen::Vector3f dir(off(rng), off(rng), off(rng));
    return q + step_m * dir.normalized();
  }
};

TEST(NeighbourReuse, ReusedNeighboursEqualAFreshSearch) {
  MapAndQueries m(7);
  const map::IkdTree& tree = m.tree;
  int reused = 0, searched_again = 0;
  for (const float max_dist : {2.236f, 0.25f, 0.0f}) {
    for (const float step_m : {1e-4f, 2e-3f, 2e-2f, 0.1f}) {
      for (int t = 0; t < 400; ++t) {
        const Eigen::Vector3f q0 = m.query();
        map::KnnResult nb;
        RegistrationWorkspace::Search rec;
        search_neighbours(tree, q0, 5, max_dist, nb, rec);
        map::KnnResult direct;
        tree.knn(q0, 5, max_dist, direct);
        ASSERT_EQ(nb.points, direct.points);  // the (k+1)-search keeps the k-search's answer
        ASSERT_EQ(nb.sq_dist_m2, direct.sq_dist_m2);

        const Eigen::Vector3f q1 = m.moved(q0, step_m);
        bool reordered = false;
        if (!reuse_neighbours(q1, 5, max_dist, rec, nb, reordered)) {
          ++searched_again;
          continue;
        }
        ++reused;
        map::KnnResult fresh;
        tree.knn(q1, 5, max_dist, fresh);
        ASSERT_EQ(nb.points, fresh.points) << "step " << step_m << " max_dist " << max_dist;
        ASSERT_EQ(nb.sq_dist_m2, fresh.sq_dist_m2);
      }
    }
  }
  // Both paths are exercised: small moves reuse, large ones search again.
  EXPECT_GT(reused, 1000);
  EXPECT_GT(searched_again, 100);
}

// A repeated search with the radius the old neighbours prove returns what a fresh search
// returns (points, distances and the record for later reuse), and says truly whether the k
// nearest are unchanged.
TEST(NeighbourReuse, BoundedSearchAgainEqualsAFreshSearch) {
  MapAndQueries m(11);
  const map::IkdTree& tree = m.tree;
  int same = 0, changed = 0;
  for (const float max_dist : {2.236f, 0.25f, 0.0f}) {
    for (const float step_m : {1e-3f, 2e-2f, 0.1f, 1.0f}) {
      for (int t = 0; t < 300; ++t) {
        const Eigen::Vector3f q0 = m.query();
        map::KnnResult nb;
        RegistrationWorkspace::Search rec;
        search_neighbours(tree, q0, 5, max_dist, nb, rec);
        const std::vector<Eigen::Vector3f> before = nb.points;
        const Eigen::Vector3f q1 = m.moved(q0, step_m);
        const bool unchanged = research_neighbours(tree, q1, 5, max_dist, nb, rec);
        map::KnnResult fresh;
        RegistrationWorkspace::Search fresh_rec;
        search_neighbours(tree, q1, 5, max_dist, fresh, fresh_rec);
        ASSERT_EQ(nb.points, fresh.points) << "step " << step_m << " max_dist " << max_dist;
        ASSERT_EQ(nb.sq_dist_m2, fresh.sq_dist_m2);
        ASSERT_EQ(rec.query, fresh_rec.query);
        ASSERT_EQ(rec.kth_m, fresh_rec.kth_m);
        ASSERT_EQ(rec.next_m, fresh_rec.next_m);
        ASSERT_EQ(unchanged, before.size() == 5 && nb.points == before);
        ++(unchanged ? same : changed);
      }
    }
  }
  EXPECT_GT(same, 500);
  EXPECT_GT(changed, 500);
}

TEST(NeighbourReuse, IncompleteSetsAreNeverReused) {
  map::IkdTree tree;
  tree.build(std::vector<Eigen::Vector3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  map::KnnResult nb;
  RegistrationWorkspace::Search rec;
  search_neighbours(tree, Eigen::Vector3f(0.1f, 0.1f, 0.0f), 5, 2.0f, nb, rec);
  EXPECT_EQ(nb.points.size(), 3u);
  bool reordered = true;
  EXPECT_FALSE(reuse_neighbours(Eigen::Vector3f(0.1f, 0.1f, 0.0f), 5, 2.0f, rec, nb, reordered));
}

// Reference: the filter's documented rule with std::sort of (voxel key, index).
std::vector<Eigen::Vector3f> reference_voxel_filter(const std::vector<Eigen::Vector3f>& in,
                                                    double leaf) {
  std::vector<std::pair<std::array<int64_t, 3>, std::size_t>> keys;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i].allFinite()) continue;
    std::array<int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = static_cast<int64_t>(std::floor(double(in[i][a]) / leaf));
    keys.emplace_back(c, i);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    std::size_t best = keys[i].second;
    double best_d2 = INFINITY;
    const Eigen::Vector3d centre =
        ((in[keys[i].second].cast<double>() / leaf).array().floor() + 0.5).matrix() * leaf;
    for (; j < keys.size() && keys[j].first == keys[i].first; ++j) {
      const double d2 = (in[keys[j].second].cast<double>() - centre).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = keys[j].second;
      }
    }
    out.push_back(in[best]);
    i = j;
  }
  return out;
}

TEST(VoxelFilterOrder, MatchesSortedReferenceIncludingNegativeAndDuplicatePoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-60.0f, 60.0f);
  std::vector<Eigen::Vector3f> in;
  for (int i = 0; i < 20000; ++i) in.emplace_back(u(rng), u(rng), 0.01f * u(rng));
  for (int i = 0; i < 500; ++i) in.push_back(in[static_cast<std::size_t>(i) * 7]);  // duplicates
  in.emplace_back(NAN, 0.0f, 0.0f);
  VoxelFilter filter;
  std::vector<Eigen::Vector3f> out;
  for (const double leaf : {0.2, 0.5, 3.0}) {
    filter.apply(in, leaf, out);
    EXPECT_EQ(out, reference_voxel_filter(in, leaf)) << "leaf " << leaf;
  }
  filter.apply(std::vector<Eigen::Vector3f>{}, 0.2, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace frlio::core
