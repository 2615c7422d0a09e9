// Fixed-size open-addressing cache of per-cell surface knowledge; see surface_memory.hpp.
#include "core/surface_memory.hpp"

#include <cmath>
#include <stdexcept>

namespace frlio::core {
namespace {

constexpr int kProbes = 8;                // slots looked at per key (then the oldest is evicted)
constexpr int64_t kAxisOffset = 1 << 20;  // 21 bits per axis: ±2^20 cells
constexpr uint64_t kAxisMask = (uint64_t{1} << 21) - 1;

uint64_t hash(uint64_t key) {
  return key * 0x9E3779B97F4A7C15ull;  // Fibonacci hashing; the top bits are used
}

}  // namespace

SurfaceMemory::SurfaceMemory(double cell_m, int capacity_log2)
    : cell_m_(cell_m), inv_cell_(1.0 / cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument("SurfaceMemory: cell_m must be > 0");
  }
  if (capacity_log2 < 4 || capacity_log2 > 24) {
    throw std::invalid_argument("SurfaceMemory: capacity_log2 must be in [4, 24]");
  }
  slots_.resize(std::size_t{1} << capacity_log2);
  mask_ = slots_.size() - 1;
  shift_ = 64 - capacity_log2;
}

std::optional<uint64_t> SurfaceMemory::key_of(const Eigen::Vector3f& p_w) const {
  uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(double(p_w[a]) * inv_cell_);
    if (!(c >= -double(kAxisOffset) && c < double(kAxisOffset))) return std::nullopt;  // NaN too
    key = (key << 21) | (static_cast<uint64_t>(static_cast<int64_t>(c) + kAxisOffset) & kAxisMask);
  }
  return key + 1;  // 0 marks an empty slot
}

void SurfaceMemory::begin_scan(const Eigen::Vector3d& axis) {
  ++scan_;
  const Eigen::Vector3f a = axis.cast<float>();
  axis_ =
      a.allFinite() && a.norm() > 0.5f ? Eigen::Vector3f(a.normalized()) : Eigen::Vector3f::UnitZ();
}

SurfaceMemory::Slot* SurfaceMemory::slot_for_write(uint64_t key) {
  const uint64_t start = hash(key) >> shift_;
  Slot* victim = nullptr;
  int victim_age = -1;
  for (int i = 0; i < kProbes; ++i) {
    Slot& s = slots_[(start + uint64_t(i)) & mask_];
    if (s.key == key) return &s;
    // An empty slot is the best victim, then the one least recently written (age modulo 2^16).
    const int age = s.key == 0 ? 1 << 17 : static_cast<uint16_t>(scan_ - s.scan);
    if (age > victim_age) {
      victim = &s;
      victim_age = age;
    }
  }
  *victim = Slot{};
  victim->key = key;
  return victim;
}

namespace {

std::array<int16_t, 3> pack_normal(const Eigen::Vector3f& n) {
  std::array<int16_t, 3> q{};
  for (int a = 0; a < 3; ++a) q[a] = static_cast<int16_t>(std::lround(32767.0f * n[a]));
  return q;
}

Eigen::Vector3f unpack_normal(const std::array<int16_t, 3>& q) {
  return Eigen::Vector3f(float(q[0]), float(q[1]), float(q[2])) / 32767.0f;
}

bool is_plane(const std::array<int16_t, 3>& q) {
  return q[0] != 0 || q[1] != 0 || q[2] != 0;
}

}  // namespace

void SurfaceMemory::write(const Eigen::Vector3f& p_w, CellKind kind, const Eigen::Vector3f& n_w) {
  const std::optional<uint64_t> key = key_of(p_w);
  if (!key) return;
  Slot& s = *slot_for_write(*key);
  const std::array<int16_t, 3> q =
      kind == CellKind::kPlane ? pack_normal(n_w) : std::array<int16_t, 3>{};
  if (s.scan == scan_ && is_plane(s.normal)) {
    // Within one scan a plane beats no plane, and the normal facing the axis beats the others.
    if (!is_plane(q)) return;
    if (std::abs(unpack_normal(q).dot(axis_)) <= std::abs(unpack_normal(s.normal).dot(axis_))) {
      return;
    }
  }
  s.scan = scan_;
  s.normal = q;
}

void SurfaceMemory::remember_plane(const Eigen::Vector3f& p_w, const Eigen::Vector3d& n_w) {
  const Eigen::Vector3f n = n_w.cast<float>();
  if (!n.allFinite() || !(n.norm() > 0.5f)) return;
  write(p_w, CellKind::kPlane, n.normalized());
}

void SurfaceMemory::remember_no_plane(const Eigen::Vector3f& p_w) {
  write(p_w, CellKind::kNoPlane, Eigen::Vector3f::Zero());
}

SurfaceMemory::Cell SurfaceMemory::lookup(const Eigen::Vector3f& p_w) const {
  const std::optional<uint64_t> key = key_of(p_w);
  if (!key) return {};
  const uint64_t start = hash(*key) >> shift_;
  for (int i = 0; i < kProbes; ++i) {
    const Slot& s = slots_[(start + uint64_t(i)) & mask_];
    if (s.key == *key) {
      if (!is_plane(s.normal)) return {CellKind::kNoPlane, Eigen::Vector3f::Zero()};
      return {CellKind::kPlane, unpack_normal(s.normal)};
    }
    if (s.key == 0) break;  // slots only ever fill: the key is not further on
  }
  return {};
}

void SurfaceMemory::clear() {
  for (Slot& s : slots_) s = Slot{};
  scan_ = 0;
}

std::size_t SurfaceMemory::occupied() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.key != 0 ? 1 : 0;
  return n;
}

}  // namespace frlio::core
