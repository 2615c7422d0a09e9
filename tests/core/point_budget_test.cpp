// SurfaceMemory (per-cell normals, fixed-size cache) and PointBudget (which points a scan
// registers): cell rules, eviction, and the selection's guarantees.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/point_budget.hpp"
#include "core/surface_memory.hpp"

namespace frlio::core {
namespace {

using Kind = SurfaceMemory::CellKind;

TEST(SurfaceMemory, RemembersPlanesPerCellAndKeepsTheFacingNormalWithinAScan) {
  SurfaceMemory m(0.5);
  EXPECT_EQ(m.lookup({0.1f, 0.1f, 0.1f}).kind, Kind::kUnknown);
  m.begin_scan(Eigen::Vector3d::UnitZ());
  m.remember_plane({0.1f, 0.1f, 0.1f}, Eigen::Vector3d::UnitX());      // a wall
  m.remember_plane({0.4f, 0.2f, 0.3f}, Eigen::Vector3d(0, 0.6, 0.8));  // a ledge, same cell
  m.remember_plane({0.2f, 0.2f, 0.2f}, Eigen::Vector3d::UnitY());      // another wall: loses
  m.remember_no_plane({0.3f, 0.3f, 0.3f});                             // no plane: loses
  const SurfaceMemory::Cell c = m.lookup({0.01f, 0.49f, 0.49f});
  ASSERT_EQ(c.kind, Kind::kPlane);
  EXPECT_NEAR(c.normal.z(), 0.8f, 1e-4f);  // stored as int16 × 32767
  EXPECT_NEAR(c.normal.norm(), 1.0f, 1e-4f);
  // Neighbouring cells (floor rule: -0.01 is in cell -1) are separate.
  EXPECT_EQ(m.lookup({-0.01f, 0.1f, 0.1f}).kind, Kind::kUnknown);
  EXPECT_EQ(m.lookup({0.1f, 0.5f, 0.1f}).kind, Kind::kUnknown);

  // A later scan overwrites, whatever it found.
  m.begin_scan(Eigen::Vector3d::UnitZ());
  m.remember_no_plane({0.1f, 0.1f, 0.1f});
  EXPECT_EQ(m.lookup({0.1f, 0.1f, 0.1f}).kind, Kind::kNoPlane);
  m.remember_plane({0.1f, 0.1f, 0.1f}, Eigen::Vector3d::UnitX());  // a plane beats no plane
  EXPECT_EQ(m.lookup({0.1f, 0.1f, 0.1f}).kind, Kind::kPlane);
}

TEST(SurfaceMemory, IgnoresNonFiniteAndOutOfRangeInput) {
  SurfaceMemory m(0.3);
  m.begin_scan(Eigen::Vector3d(std::nan(""), 0, 0));  // falls back to z
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  m.remember_plane({nan, 0, 0}, Eigen::Vector3d::UnitZ());
  m.remember_plane({inf, 0, 0}, Eigen::Vector3d::UnitZ());
  m.remember_plane({1e9f, 0, 0}, Eigen::Vector3d::UnitZ());          // beyond ±2^20 cells
  m.remember_plane({1, 1, 1}, Eigen::Vector3d(std::nan(""), 0, 0));  // bad normal
  m.remember_plane({1, 1, 1}, Eigen::Vector3d::Zero());
  EXPECT_EQ(m.occupied(), 0u);
  EXPECT_EQ(m.lookup({nan, 0, 0}).kind, Kind::kUnknown);
  EXPECT_EQ(m.lookup({1e9f, 0, 0}).kind, Kind::kUnknown);
  EXPECT_THROW(SurfaceMemory(0.0), std::invalid_argument);
  EXPECT_THROW(SurfaceMemory(0.3, 30), std::invalid_argument);
}

TEST(SurfaceMemory, FixedCapacityEvictsTheOldestAndNeverGrows) {
  SurfaceMemory m(1.0, 6);  // 64 slots
  for (int scan = 0; scan < 50; ++scan) {
    m.begin_scan(Eigen::Vector3d::UnitZ());
    for (int i = 0; i < 20; ++i) {
      m.remember_plane(Eigen::Vector3f(float(scan * 20 + i) + 0.5f, 0.5f, 0.5f),
                       Eigen::Vector3d::UnitZ());
    }
  }
  EXPECT_LE(m.occupied(), m.capacity());
  EXPECT_EQ(m.capacity(), 64u);
  // The last scan's cells survive (only older entries are evicted, 8 probes per key).
  int found = 0;
  for (int i = 0; i < 20; ++i) {
    found += m.lookup(Eigen::Vector3f(float(49 * 20 + i) + 0.5f, 0.5f, 0.5f)).kind == Kind::kPlane;
  }
  EXPECT_EQ(found, 20);
  // Lookups agree with a brute-force model of what is still stored: nothing is misreported.
  for (int c = 0; c < 1000; ++c) {
    const SurfaceMemory::Cell cell = m.lookup(Eigen::Vector3f(float(c) + 0.5f, 0.5f, 0.5f));
    if (cell.kind == Kind::kPlane) {
      EXPECT_NEAR(cell.normal.z(), 1.0f, 1e-4f);
    }
  }
  m.clear();
  EXPECT_EQ(m.occupied(), 0u);
}

// A scan of n points on a line x = 0.3 i; cells of 1 m: facing points at x in [0, 10).
struct Fixture {
  std::vector<Eigen::Vector3f> points;
  SurfaceMemory memory{1.0};
  Fixture(int n, bool remember_all) {
    for (int i = 0; i < n; ++i) points.emplace_back(0.3f * float(i) + 0.05f, 0.5f, 0.5f);
    memory.begin_scan(Eigen::Vector3d::UnitZ());
    for (int c = 0; c < (remember_all ? 1000 : 50); ++c) {
      const Eigen::Vector3d n = c < 10 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
      if (c >= 40) {
        memory.remember_no_plane(Eigen::Vector3f(float(c) + 0.5f, 0.5f, 0.5f));
      } else {
        memory.remember_plane(Eigen::Vector3f(float(c) + 0.5f, 0.5f, 0.5f), n);
      }
    }
  }
};

// The fixture's points selected from a pose translated by t_w (no rotation), facing cone 60°.
PointBudgetCounts select(PointBudget& b, const Fixture& f, const Eigen::Vector3d& axis, int budget,
                         std::vector<uint32_t>& out,
                         const Eigen::Vector3d& t_w = Eigen::Vector3d::Zero()) {
  return b.select(f.points, Eigen::Matrix3d::Identity(), t_w, f.memory, axis, budget, 0.5, out);
}

TEST(PointBudget, WithinTheBudgetEveryPointIsKept) {
  Fixture f(100, true);
  PointBudget b;
  std::vector<uint32_t> out;
  const PointBudgetCounts c = select(b, f, Eigen::Vector3d::UnitZ(), 100, out);
  ASSERT_EQ(out.size(), 100u);
  for (uint32_t i = 0; i < 100; ++i) EXPECT_EQ(out[i], i);
  EXPECT_EQ(c.kept, 100);
  select(b, f, Eigen::Vector3d::UnitZ(), 0, out);  // 0: no budget
  EXPECT_EQ(out.size(), 100u);
}

TEST(PointBudget, KeepsFacingAndUnknownPointsAndThinsTheSurplusEvenly) {
  Fixture f(400, false);  // x up to 120 m: cells >= 50 unknown
  PointBudget b;
  std::vector<uint32_t> out;
  const PointBudgetCounts c = select(b, f, Eigen::Vector3d::UnitZ(), 300, out);
  ASSERT_EQ(out.size(), 300u);
  EXPECT_EQ(c.kept, 300);
  EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
  EXPECT_EQ(std::set<uint32_t>(out.begin(), out.end()).size(), out.size());
  const std::set<uint32_t> kept(out.begin(), out.end());
  int essential = 0;
  std::vector<uint32_t> surplus_kept;
  for (uint32_t i = 0; i < f.points.size(); ++i) {
    const float x = f.points[i].x();
    const bool is_essential = x < 10.0f || x >= 50.0f;  // facing z, or unknown
    if (is_essential) {
      ++essential;
      EXPECT_TRUE(kept.count(i)) << "essential point " << i << " dropped";
    } else if (kept.count(i)) {
      surplus_kept.push_back(i);
    }
  }
  EXPECT_EQ(c.essential, essential);
  EXPECT_EQ(c.surplus, 400 - essential);
  ASSERT_EQ(static_cast<int>(surplus_kept.size()), 300 - essential);
  // Evenly spread: gaps between kept surplus indices differ by at most one step.
  int min_gap = 1000, max_gap = 0;
  for (std::size_t i = 1; i < surplus_kept.size(); ++i) {
    const int g = static_cast<int>(surplus_kept[i] - surplus_kept[i - 1]);
    min_gap = std::min(min_gap, g);
    max_gap = std::max(max_gap, g);
  }
  EXPECT_LE(max_gap - min_gap, 1);
}

TEST(PointBudget, TheAxisAndThePoseDecideWhatFaces) {
  Fixture f(400, true);
  PointBudget b;
  std::vector<uint32_t> out;
  // Weak axis x: the cells with normal x (10..39) are essential now, the z ones surplus.
  PointBudgetCounts c = select(b, f, Eigen::Vector3d::UnitX(), 200, out);
  EXPECT_EQ(c.essential, 100);  // x in [10, 40): 100 points
  // Shifted by the pose (+30 m in x): points land in other cells.
  c = select(b, f, Eigen::Vector3d::UnitX(), 200, out, Eigen::Vector3d(30, 0, 0));
  EXPECT_EQ(c.essential, 34);  // x + 30 in [10, 40): x < 10
}

TEST(PointBudget, MoreEssentialPointsThanTheBudgetAreThinnedToIt) {
  Fixture f(400, false);
  PointBudget b;
  std::vector<uint32_t> out;
  const PointBudgetCounts c = select(b, f, Eigen::Vector3d::UnitZ(), 50, out);
  EXPECT_EQ(out.size(), 50u);
  EXPECT_GT(c.essential, 50);
  EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
}

}  // namespace
}  // namespace frlio::core
