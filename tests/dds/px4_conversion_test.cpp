// PX4 conversion against hand-derived frames (interop.md §5).
#include "dds/px4_conversion.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace frlio::dds {
namespace {

constexpr double kHalfSqrt2 = 0.70710678118654752;

flight::FlightOutput corrected_output() {
  flight::FlightOutput o;
  o.health = flight::Health::kCorrected;
  o.t_ns = 1'234'567'890;
  return o;
}

void expect_quat(const std::array<float, 4>& q, double w, double x, double y, double z) {
  EXPECT_NEAR(q[0], w, 1e-6);
  EXPECT_NEAR(q[1], x, 1e-6);
  EXPECT_NEAR(q[2], y, 1e-6);
  EXPECT_NEAR(q[3], z, 1e-6);
}

TEST(Px4Conversion, EnuYawZeroIsNedYawPlus90) {
  // Body x along ENU east = NED yaw +90 deg about down: q = (cos 45, 0, 0, sin 45).
  const auto m = to_vehicle_odometry(corrected_output(), 0);
  expect_quat(m.q, kHalfSqrt2, 0, 0, kHalfSqrt2);
}

TEST(Px4Conversion, EnuFacingNorthIsNedIdentity) {
  flight::FlightOutput o = corrected_output();
  o.q_w_i = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const auto m = to_vehicle_odometry(o, 0);
  expect_quat(m.q, 1, 0, 0, 0);
}

TEST(Px4Conversion, EnuFacingWestIsNedYawMinus90) {
  flight::FlightOutput o = corrected_output();
  o.q_w_i = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  const auto m = to_vehicle_odometry(o, 0);
  expect_quat(m.q, kHalfSqrt2, 0, 0, -kHalfSqrt2);
}

TEST(Px4Conversion, AttitudeMapsBodyVectorsConsistently) {
  // For any attitude: R_NED_FRD * frd(b) == ned(R_ENU_FLU * b).
  const Eigen::Quaterniond q_enu_flu =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const auto q = enu_flu_to_ned_frd({q_enu_flu.w(), q_enu_flu.x(), q_enu_flu.y(), q_enu_flu.z()});
  const Eigen::Quaterniond q_ned_frd(q[0], q[1], q[2], q[3]);
  EXPECT_NEAR(q_ned_frd.norm(), 1.0, 1e-12);
  EXPECT_GE(q[0], 0.0);
  for (const Eigen::Vector3d& b :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.2, -0.7, 1.1)}) {
    const Eigen::Vector3d w_enu = q_enu_flu * b;
    const Eigen::Vector3d w_ned(w_enu.y(), w_enu.x(), -w_enu.z());
    const Eigen::Vector3d b_frd(b.x(), -b.y(), -b.z());
    EXPECT_LT((q_ned_frd * b_frd - w_ned).norm(), 1e-12);
  }
}

TEST(Px4Conversion, PositionsBodyVectorsVariancesAndTimes) {
  flight::FlightOutput o = corrected_output();
  o.p_w_i = {1, 2, 3};
  o.v_i = {4, 5, 6};
  o.omega_i = {0.1, 0.2, 0.3};
  o.pose_covariance.diagonal() << 1, 2, 3, 4, 5, 6;
  o.twist_covariance.diagonal() << 7, 8, 9, 10, 11, 12;
  o.reset_counter = 257;
  const auto m = to_vehicle_odometry(o, 99'000'000);
  EXPECT_EQ(m.position, (std::array<float, 3>{2, 1, -3}));
  EXPECT_EQ(m.velocity, (std::array<float, 3>{4, -5, -6}));
  EXPECT_EQ(m.angular_velocity, (std::array<float, 3>{0.1f, -0.2f, -0.3f}));
  EXPECT_EQ(m.position_variance, (std::array<float, 3>{2, 1, 3}));
  EXPECT_EQ(m.orientation_variance, (std::array<float, 3>{5, 4, 6}));
  EXPECT_EQ(m.velocity_variance, (std::array<float, 3>{7, 8, 9}));
  EXPECT_EQ(m.timestamp, 99'000'000u);
  EXPECT_EQ(m.timestamp_sample, 1'234'567u);
  EXPECT_EQ(m.reset_counter, 1);
  EXPECT_EQ(m.pose_frame, io::msg::VehicleOdometry::kPoseFrameFrd);
  EXPECT_EQ(m.velocity_frame, io::msg::VehicleOdometry::kVelocityFrameBodyFrd);
  EXPECT_EQ(m.quality, 100);
}

TEST(Px4Conversion, NorthAlignedOptionSendsNed) {
  Px4OdometryOptions opt;
  opt.world_is_north_aligned = true;
  EXPECT_EQ(to_vehicle_odometry(corrected_output(), 0, opt).pose_frame,
            io::msg::VehicleOdometry::kPoseFrameNed);
}

TEST(Px4Conversion, QualityFollowsHealthAndInvalidIsNaN) {
  flight::FlightOutput o = corrected_output();
  o.health = flight::Health::kImuOnly;
  EXPECT_EQ(to_vehicle_odometry(o, 0).quality, 50);
  o.health = flight::Health::kDegraded;
  Px4OdometryOptions opt;
  opt.quality_degraded = 30;
  const auto degraded = to_vehicle_odometry(o, 0, opt);
  EXPECT_EQ(degraded.quality, 30);
  EXPECT_FALSE(std::isnan(degraded.position[0]));  // still a valid pose
  o.health = flight::Health::kInvalid;
  o.p_w_i = {1, 2, 3};
  const auto m = to_vehicle_odometry(o, 0);
  EXPECT_EQ(m.quality, 0);
  EXPECT_TRUE(std::isnan(m.position[0]));
  EXPECT_TRUE(std::isnan(m.q[0]));
  EXPECT_TRUE(std::isnan(m.velocity[2]));
}

}  // namespace
}  // namespace frlio::dds
