// SLERP/linear ground-truth interpolation and association gap handling.
#include "eval/association.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace frlio::eval {
namespace {

using testing::ns;
using testing::pose;
using testing::yaw;

TEST(Interpolation, LinearPositionAndSlerpRotation) {
  const std::vector<PoseSample> gt = {pose(0.0, {0, 0, 0}, yaw(0)),
                                      pose(1.0, {4, -8, 2}, yaw(M_PI / 2))};
  const auto mid = interpolate_pose(gt, ns(0.25), ns(2.0));
  ASSERT_TRUE(mid);
  EXPECT_NEAR((mid->p_w_b - Eigen::Vector3d(1, -2, 0.5)).norm(), 0, 1e-12);
  // SLERP at s = 0.25 of a 90° yaw is a 22.5° yaw (constant angular rate).
  EXPECT_NEAR(mid->q_w_b.angularDistance(yaw(M_PI / 8)), 0, 1e-12);
}

TEST(Interpolation, SlerpTakesTheShortArcWhateverTheQuaternionSign) {
  Eigen::Quaterniond b = yaw(0.2);
  b.coeffs() *= -1;  // same rotation, opposite hemisphere
  const std::vector<PoseSample> gt = {pose(0.0, {0, 0, 0}, yaw(0)), pose(1.0, {0, 0, 0}, b)};
  const auto mid = interpolate_pose(gt, ns(0.5), ns(2.0));
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->q_w_b.angularDistance(yaw(0.1)), 0, 1e-12);
}

TEST(Interpolation, ExactStampsAndOutside) {
  const std::vector<PoseSample> gt = {pose(1.0, {1, 0, 0}), pose(2.0, {2, 0, 0})};
  bool outside = false;
  EXPECT_EQ(interpolate_pose(gt, ns(2.0), ns(0.1))->p_w_b.x(), 2.0);  // gap irrelevant at a sample
  EXPECT_FALSE(interpolate_pose(gt, ns(0.999), ns(5), &outside));
  EXPECT_TRUE(outside);
  EXPECT_FALSE(interpolate_pose(gt, ns(1.5), ns(0.5), &outside));  // gap 1 s > 0.5 s
  EXPECT_FALSE(outside);
}

TEST(Association, DropsOutsideAndAcrossGaps) {
  // gt at 0, 10, 20 ms, gap, 300, 310 ms.
  std::vector<PoseSample> gt;
  for (double t : {0.0, 0.010, 0.020, 0.300, 0.310}) gt.push_back(pose(t, {t, 0, 0}));
  std::vector<PoseSample> est;
  for (double t : {-0.005, 0.005, 0.150, 0.305, 0.310, 0.320}) est.push_back(pose(t, {0, 0, 0}));
  AssociationOptions options;
  options.max_gap_ns = ns(0.1);
  const Association a = associate(est, gt, options);
  ASSERT_EQ(a.est.size(), 3u);
  EXPECT_EQ(a.est_index, (std::vector<size_t>{1, 3, 4}));
  EXPECT_EQ(a.dropped_outside, 2u);
  EXPECT_EQ(a.dropped_gap, 1u);
  EXPECT_NEAR(a.gt[0].p_w_b.x(), 0.005, 1e-12);
  EXPECT_NEAR(a.gt[1].p_w_b.x(), 0.305, 1e-12);
}

TEST(Association, TimeOffsetAndExtrinsic) {
  const std::vector<PoseSample> gt = {pose(0.0, {0, 0, 0}), pose(1.0, {1, 0, 0})};
  // Estimate frame e is yawed 90° and offset from the gt body: T_e_b = (yaw 90°, (0, 1, 0)).
  const std::vector<PoseSample> est = {pose(0.4, {5, 5, 5}, yaw(-M_PI / 2))};
  AssociationOptions options;
  options.time_offset_ns = ns(0.1);
  options.max_gap_ns = ns(2.0);
  Eigen::Isometry3d T_e_b = Eigen::Isometry3d::Identity();
  T_e_b.linear() = yaw(M_PI / 2).toRotationMatrix();
  T_e_b.translation() = Eigen::Vector3d(0, 1, 0);
  options.T_est_gt = T_e_b;
  const Association a = associate(est, gt, options);
  ASSERT_EQ(a.est.size(), 1u);
  EXPECT_EQ(a.est[0].t_ns, ns(0.5));
  EXPECT_NEAR(a.gt[0].p_w_b.x(), 0.5, 1e-12);
  // p_w_b = p_w_e + R_w_e t_e_b = (5,5,5) + yaw(−90°)(0,1,0) = (6, 5, 5); rotation cancels.
  EXPECT_NEAR((a.est[0].p_w_b - Eigen::Vector3d(6, 5, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR(a.est[0].q_w_b.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-12);
}

}  // namespace
}  // namespace frlio::eval
