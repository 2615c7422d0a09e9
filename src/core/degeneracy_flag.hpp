// Debounced degeneracy flag: the per-scan test (weak facing information) must agree over several
// scans in a row before the reported status changes.
#pragma once

namespace frlio::core {

/// Degeneracy is a property of the scene around the sensor and lasts for seconds (a corridor, an
/// open field). A single weak scan between strong ones is the non-repetitive scan pattern
/// sampling few facing points by chance. The flag sets after `confirm_scans` weak scans in a row
/// and clears after as many strong ones; confirm_scans = 1 reports each scan's own test.
class DegeneracyFlag {
 public:
  explicit DegeneracyFlag(int confirm_scans = 1)
      : confirm_(confirm_scans < 1 ? 1 : confirm_scans) {}

  /// Feeds one updated scan's test result; returns the flag to report for it.
  bool update(bool weak) {
    if (weak == degraded_) {
      run_ = 0;  // agrees with the current flag
    } else if (++run_ >= confirm_) {
      degraded_ = weak;
      run_ = 0;
    }
    return degraded_;
  }

  [[nodiscard]] bool degraded() const { return degraded_; }
  void reset() {
    degraded_ = false;
    run_ = 0;
  }

 private:
  int confirm_;
  bool degraded_ = false;
  int run_ = 0;  // scans in a row disagreeing with the flag
};

}  // namespace frlio::core
