// Deterministic, platform-independent random streams for the simulator (hand-written: splitmix64
// seeding + xoshiro256** + Box-Muller, so a seed gives the same flight with any standard library).
#pragma once

#include <cstdint>
#include <string_view>

namespace frlio::sim {

/// One independent random stream. Each noise source owns its stream, derived from the flight seed
/// and a stream name, so enabling one source never shifts the numbers another source draws.
class RandomStream {
 public:
  RandomStream(uint64_t seed, std::string_view stream_name);

  /// Uniform 64-bit integer.
  uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal N(0, 1).
  double gaussian();

 private:
  uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace frlio::sim
