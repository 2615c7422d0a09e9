// DegeneracyFlag: sets and clears only after confirm_scans agreeing scans in a row.
#include "core/degeneracy_flag.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace frlio::core {
namespace {

// Feeds a pattern of per-scan tests ('w' weak, 's' strong) and returns the reported flags.
std::string run(DegeneracyFlag& flag, const std::string& tests) {
  std::string out;
  for (char c : tests) out += flag.update(c == 'w') ? 'D' : '.';
  return out;
}

TEST(DegeneracyFlag, OneConfirmScanReportsEachScansOwnTest) {
  DegeneracyFlag flag(1);
  EXPECT_EQ(run(flag, "swsswwws"), ".D..DDD.");
}

TEST(DegeneracyFlag, LoneWeakScansBetweenStrongOnesAreNotFlagged) {
  DegeneracyFlag flag(2);
  EXPECT_EQ(run(flag, "ssswsssswss"), "...........");
  EXPECT_FALSE(flag.degraded());
}

TEST(DegeneracyFlag, SetsAfterConfirmWeakScansAndClearsAfterAsManyStrongOnes) {
  DegeneracyFlag flag(2);
  // Set on the second weak scan in a row; a lone strong scan does not clear it.
  EXPECT_EQ(run(flag, "swwwswwssw"), "..DDDDDD..");
  DegeneracyFlag three(3);
  EXPECT_EQ(run(three, "wwswwwsswsss"), ".....DDDDDD.");
}

TEST(DegeneracyFlag, ResetAndInvalidConfirmCounts) {
  DegeneracyFlag flag(2);
  EXPECT_EQ(run(flag, "ww"), ".D");
  flag.reset();
  EXPECT_FALSE(flag.degraded());
  EXPECT_EQ(run(flag, "w"), ".");
  DegeneracyFlag clamped(0);  // below 1 behaves as 1
  EXPECT_EQ(run(clamped, "ws"), "D.");
}

}  // namespace
}  // namespace frlio::core
