// Umeyama rigid alignment and motion-onset detection.
#include "eval/alignment.hpp"

#include <random>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;

TEST(Alignment, RecoversAKnownRigidOffsetExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1.5, -0.25, 4.0);
  std::vector<Eigen::Vector3d> src, dst;
  for (int k = 0; k < 50; ++k) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.push_back(R * src.back() + t);
  }
  const RigidAlignment a = align_rigid(src, dst);
  EXPECT_TRUE(a.well_conditioned);
  EXPECT_LT((a.R - R).norm(), 1e-12);
  EXPECT_LT((a.t - t).norm(), 1e-12);
}

TEST(Alignment, NeverReturnsAReflection) {
  // dst is a mirror image of src: the best proper rotation has det +1.
  std::vector<Eigen::Vector3d> src = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.emplace_back(-p.x(), p.y(), p.z());
  const RigidAlignment a = align_rigid(src, dst);
  EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12);
}

TEST(Alignment, FlagsCollinearAndTooFewPoints) {
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}};
  EXPECT_FALSE(align_rigid(line, line).well_conditioned);
  EXPECT_NE(align_rigid(line, line).problem.find("collinear"), std::string::npos);
  std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(align_rigid(two, two).well_conditioned);
  EXPECT_EQ(align_rigid(std::vector<Eigen::Vector3d>{}, std::vector<Eigen::Vector3d>{}).count, 0u);
}

TEST(Alignment, ReportsThePrincipalSpreadOfTheTarget) {
  // A 2 x 0.4 m rectangle's corners, rotated: RMS distances 1 and 0.2 m from the centre along
  // its sides, 0 across its plane.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, 1, -0.4).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> src, dst;
  for (const double x : {-1.0, 1.0}) {
    for (const double y : {-0.2, 0.2}) {
      src.emplace_back(x, y, 0.0);
      dst.push_back(R * src.back() + Eigen::Vector3d(3, -1, 2));
    }
  }
  const RigidAlignment a = align_rigid(src, dst);
  EXPECT_TRUE(a.well_conditioned);
  EXPECT_NEAR(a.dst_spread_m(0), 1.0, 1e-9);
  EXPECT_NEAR(a.dst_spread_m(1), 0.2, 1e-9);
  EXPECT_NEAR(a.dst_spread_m(2), 0.0, 1e-6);
}

TEST(MotionOnset, CraftedSpeedProfile) {
  // 100 Hz: still until 1.0 s, a 0.2 s blip at 0.2 m/s (too short), still, then 0.15 m/s from 2.0
  // s.
  std::vector<int64_t> t;
  std::vector<double> speed;
  for (int k = 0; k <= 400; ++k) {
    const double ts = k * 0.01;
    t.push_back(ns(ts));
    double s = 0.0;
    if (k >= 100 && k < 120) s = 0.2;
    if (k >= 200) s = 0.15;
    speed.push_back(s);
  }
  const MotionOnset onset = detect_motion_onset(t, speed, {});
  ASSERT_TRUE(onset.found);
  EXPECT_EQ(onset.t_ns, ns(2.0));
}

TEST(MotionOnset, RunOfExactlyTheSustainCountsAndThresholdIsStrict) {
  std::vector<int64_t> t;
  std::vector<double> speed;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(ns(k * 0.01));
    // 0.1 exactly is not above the threshold; 0.5..0.8 s (31 samples spanning 0.3 s) is.
    speed.push_back(k >= 50 && k <= 80 ? 0.11 : 0.1);
  }
  const MotionOnset onset = detect_motion_onset(t, speed, {});
  ASSERT_TRUE(onset.found);
  EXPECT_EQ(onset.t_ns, ns(0.5));
  speed[80] = 0.0;  // now the run spans 0.29 s only
  EXPECT_FALSE(detect_motion_onset(t, speed, {}).found);
}

TEST(AlignMode, ParsesNames) {
  EXPECT_EQ(parse_align_mode("onset"), AlignMode::kOnsetWindow);
  EXPECT_EQ(parse_align_mode("whole"), AlignMode::kWhole);
  EXPECT_EQ(parse_align_mode("none"), AlignMode::kNone);
  EXPECT_THROW(parse_align_mode("umeyama"), std::invalid_argument);
}

}  // namespace
}  // namespace frlio::eval
