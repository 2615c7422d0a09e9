// Long randomized soak of the incremental k-d tree against the brute-force oracle (slow).
#include "map_oracle.hpp"

namespace frlio::map {
namespace {

TEST(IkdTreeSoak, LongRandomSequencesDefaultParams) {
  for (std::uint32_t seed = 100; seed < 103; ++seed) {
    testing::run_random_sequence(seed, 20000, IkdTreeParams{}, 250);
  }
}

TEST(IkdTreeSoak, LongRandomSequencesAggressiveRebuilds) {
  const IkdTreeParams params = testing::aggressive_rebuild_params();
  for (std::uint32_t seed = 200; seed < 202; ++seed) {
    testing::run_random_sequence(seed, 20000, params, 250);
  }
}

}  // namespace
}  // namespace frlio::map
