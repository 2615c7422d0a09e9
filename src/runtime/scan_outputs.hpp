// What one processed scan contributes to the outputs: the anchor for the flight layer, or the
// baseline (FAST-LIO) odometry message at scan end with zero twist.
#pragma once

#include <optional>

#include "core/imu_model.hpp"
#include "flight/flight_output.hpp"
#include "pipeline/lio_pipeline.hpp"

namespace frlio::runtime {

/// The scan's corrected state, if the estimator produced one.
[[nodiscard]] bool scan_has_state(const pipeline::ScanOutput& scan);

/// FAST-LIO behaviour: pose at scan end, covariance of THIS scan's posterior, twist left zero.
[[nodiscard]] flight::FlightOutput baseline_output(const pipeline::ScanOutput& scan);

}  // namespace frlio::runtime
