// Which runs publish in the gravity-aligned frame: output::levels_outputs and runtime_params.
#include <gtest/gtest.h>

#include "io/config/frlio_config.hpp"
#include "output/flight_replay.hpp"

namespace frlio::output {
namespace {

TEST(LevelsOutputs, FlightReadyOutputsOfAGravityAlignedInitOnly) {
  io::FrlioConfig c;
  ASSERT_TRUE(c.flight.level_output);
  ASSERT_TRUE(c.estimator.init.gravity_align);
  ASSERT_EQ(c.publish.mode, io::PublishMode::kImuRate);
  EXPECT_TRUE(levels_outputs(c));
  EXPECT_TRUE(runtime_params(c).flight.level_output);

  io::FrlioConfig baseline = c;  // FAST-LIO's behaviour: its map frame
  baseline.publish.mode = io::PublishMode::kScanRate;
  EXPECT_FALSE(levels_outputs(baseline));

  io::FrlioConfig imu_frame = c;  // FAST-LIO's frame asked for: the IMU's first attitude
  imu_frame.estimator.init.gravity_align = false;
  EXPECT_FALSE(levels_outputs(imu_frame));
  EXPECT_FALSE(runtime_params(imu_frame).flight.level_output);

  io::FrlioConfig off = c;
  off.flight.level_output = false;
  EXPECT_FALSE(levels_outputs(off));
}

}  // namespace
}  // namespace frlio::output
