// The estimator's IMU step (core::propagate_with_covariance) with the covariance product done on
// the rows the Jacobian actually changes: F_x is the identity except the position, attitude and
// velocity rows, so F P Fᵀ needs 9 of 23 row (and column) products — ~3× less work on the IMU
// thread, same result to rounding. Falls back to the dense product if the model ever changes F_x
// elsewhere.
#pragma once

#include "core/imu_model.hpp"
#include "core/nav_state.hpp"

namespace frlio::flight {

/// Same contract as core::propagate_with_covariance (x and P advanced by dt_s with input u).
void propagate_with_covariance_sparse(core::NavState& x, core::StateMatrix& P,
                                      const core::ImuInput& u, double dt_s,
                                      const core::ImuNoiseParams& noise);

}  // namespace frlio::flight
