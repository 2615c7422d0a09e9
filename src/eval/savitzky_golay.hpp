// Zero-phase Savitzky–Golay derivative of a sampled 3-vector signal (e.g. mocap position → v_w).
#pragma once

#include <span>
#include <vector>

#include "eval/types.hpp"

namespace frlio::eval {

struct SavitzkyGolayOptions {
  int window = 21;  ///< taps (odd): paper uses 21
  int order = 3;    ///< polynomial order: paper uses 3
  /// A window containing a sample spacing above this is not used (derivative = NaN there).
  int64_t max_gap_ns = 100'000'000;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// dx/dt at every sample: least-squares polynomial of `order` fitted to the `window` samples
/// centred on k (shifted inward at the ends) on their actual times, differentiated at t_k.
/// On uniform samples the centred fit is exactly the classical SG derivative filter (symmetric
/// taps, zero phase); the time-aware fit also handles jittered stamps. Exact for polynomials of
/// degree ≤ order. Entries are NaN where the signal is shorter than order + 1 samples or the
/// window straddles a gap. Throws std::invalid_argument when sizes differ or t is not increasing.
std::vector<Eigen::Vector3d> savgol_derivative(std::span<const int64_t> t_ns,
                                               std::span<const Eigen::Vector3d> x,
                                               const SavitzkyGolayOptions& options = {});

}  // namespace frlio::eval
