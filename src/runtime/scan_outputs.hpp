// What one processed scan contributes to the outputs: the anchor for the flight layer, or the
// baseline (FAST-LIO) odometry message at scan end with zero twist.
#pragma once

#include <optional>

#include "core/imu_model.hpp"
#include "flight/flight_output.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "runtime/anchor_exchange.hpp"

namespace frlio::runtime {

/// The scan carries a state (corrected, or the estimator's IMU prediction when nothing
/// registered).
[[nodiscard]] bool scan_has_state(const pipeline::ScanOutput& scan);

/// The scan's state is a correction the flight layer may anchor on: the map's first scan (the
/// world is defined there) or an IESKF update. A scan where no point registered (or none arrived)
/// carries only the estimator's IMU prediction, which the flight layer already has: anchoring on
/// it would reset the correction age and report `corrected` while it dead-reckons.
[[nodiscard]] bool scan_is_correction(const pipeline::ScanOutput& scan);

/// The anchor a correction scan hands to the flight layer (state, covariance, degraded flag).
[[nodiscard]] AnchorMessage make_anchor(const pipeline::ScanOutput& scan,
                                        const core::AccelNormaliser& normaliser,
                                        int64_t ready_wall_ns);

/// FAST-LIO behaviour: pose at scan end, covariance of THIS scan's posterior, twist left zero.
/// Health: degraded / imu_only (a prediction, see scan_is_correction) / corrected.
[[nodiscard]] flight::FlightOutput baseline_output(const pipeline::ScanOutput& scan);

}  // namespace frlio::runtime
