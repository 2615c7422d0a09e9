// Long randomized soak of the incremental k-d tree against the brute-force oracle (slow).
#include "map_oracle.hpp"

namespace frlio::map {
namespace {

TEST(IkdTreeSoak, LongRandomSequencesDefaultParams) {
  for (std::uint32_t seed = 100; seed < 104; ++seed) {
    testing::run_random_sequence(seed, 20000, IkdTreeParams{}, 250);
  }
}

TEST(IkdTreeSoak, LongRandomSequencesAggressiveRebuilds) {
  IkdTreeParams params;
  params.min_rebuild_size = 2;
  params.balance_criterion = 0.75;
  params.delete_criterion = 0.2;
  params.downsample_voxel_m = 0.3f;
  for (std::uint32_t seed = 200; seed < 203; ++seed) {
    testing::run_random_sequence(seed, 20000, params, 250);
  }
}

}  // namespace
}  // namespace frlio::map
