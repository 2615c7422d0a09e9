// What the last registrations learnt about the surfaces around the sensor: per world cell, the
// normal of a plane fused there (or that no plane could be fitted). Read before the next scan's
// k-NN to tell which points can only repeat information the filter already has in plenty
// (docs/estimator.md §Point budget). A fixed-size cache (256 KiB by default): memory never grows
// with the flight.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace frlio::core {

class SurfaceMemory {
 public:
  /// What a cell holds.
  enum class CellKind : uint8_t { kUnknown, kPlane, kNoPlane };

  struct Cell {
    CellKind kind = CellKind::kUnknown;
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit, world (kPlane only)
  };

  /// cell_m: cell side; capacity_log2: 2^capacity_log2 slots (the cache's fixed size).
  explicit SurfaceMemory(double cell_m = 0.3, int capacity_log2 = 14);

  /// Starts recording one scan: a cell written again within the same scan keeps the normal that
  /// faces `axis` best (so a cell holding a wall and a ledge remembers the ledge).
  void begin_scan(const Eigen::Vector3d& axis);
  /// A plane with unit normal n_w was fused at p_w (world).
  void remember_plane(const Eigen::Vector3f& p_w, const Eigen::Vector3d& n_w);
  /// No plane could be fitted at p_w (too few or scattered neighbours), unless the scan already
  /// found one in that cell.
  void remember_no_plane(const Eigen::Vector3f& p_w);

  /// The cell containing p_w (kUnknown if never written, evicted or not finite).
  [[nodiscard]] Cell lookup(const Eigen::Vector3f& p_w) const;

  void clear();
  [[nodiscard]] double cell_m() const { return cell_m_; }
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }
  [[nodiscard]] std::size_t occupied() const;

 private:
  /// 16 bytes, so the default table (2^14 slots, 256 KiB) stays in a core's L2 cache: the
  /// lookups are random accesses, one per downsampled point.
  struct Slot {
    uint64_t key = 0;                 ///< packed cell coordinates; 0 = empty (never a key)
    std::array<int16_t, 3> normal{};  ///< unit normal × 32767; all zero: no plane
    uint16_t scan = 0;                ///< scan counter mod 2^16 (ages compare modulo)
  };
  [[nodiscard]] std::optional<uint64_t> key_of(const Eigen::Vector3f& p_w) const;
  Slot* slot_for_write(uint64_t key);
  void write(const Eigen::Vector3f& p_w, CellKind kind, const Eigen::Vector3f& n_w);

  double cell_m_;
  double inv_cell_;
  std::vector<Slot> slots_;
  uint64_t mask_;
  int shift_;  ///< hash bits used: the top capacity_log2
  uint16_t scan_ = 0;
  Eigen::Vector3f axis_ = Eigen::Vector3f::UnitZ();
};

}  // namespace frlio::core
