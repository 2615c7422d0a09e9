// Helpers of the simulator-driven pipeline tests: the shipped default config and a flight fed to
// a LioPipeline in receive order (as a bag would deliver it).
#pragma once

#include <cstddef>
#include <string>

#include <gtest/gtest.h>

#include "io/config/config_yaml.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "sim/flight.hpp"

namespace frlio::pipeline::test {

/// config/mid360.yaml, the default every `frlio replay` runs with.
inline io::FrlioConfig default_config() {
  const io::ConfigLoadResult r =
      io::load_config_file(std::string(FRLIO_SOURCE_DIR) + "/config/mid360.yaml");
  EXPECT_TRUE(r.ok());
  return r.config;
}

/// Feeds every IMU sample and LiDAR message in receive order, then finishes the pipeline.
inline void feed_in_receive_order(const sim::SimulatedFlight& f, LioPipeline& pipeline) {
  std::size_t i = 0, l = 0;
  while (i < f.imu.size() || l < f.lidar.size()) {
    const bool take_imu =
        l >= f.lidar.size() || (i < f.imu.size() && f.imu_receive_ns[i] <= f.lidar_receive_ns[l]);
    if (take_imu) {
      pipeline.add_imu(f.imu[i++]);
    } else {
      pipeline.add_lidar(f.lidar[l++]);
    }
  }
  pipeline.finish();
}

}  // namespace frlio::pipeline::test
