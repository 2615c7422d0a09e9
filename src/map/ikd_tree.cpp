// Incremental k-d tree (ikd-Tree operations), hand-written from the description in docs/map.md.
//
// Internal nodes hold one point each, as in ikd-Tree; the leaves are buckets of up to
// kBucketCapacity points (structure of arrays), scanned linearly by k-NN instead of visiting one
// node per point. Nodes live in one pool (std::vector<Node>, 32-bit child indices, LIFO free
// list), one 64-byte cache line each; bucket points live in a second pool. A write that marks a
// whole subtree (box delete, downsample delete, restore) records a pending operation at the
// subtree root; writers push it to the children when they next pass through (into a bucket it is
// applied at once, per point), readers compose the pending operations of the ancestors on the way
// down and never mutate. Points disappear physically only when a partial rebuild re-lays their
// subtree; a full bucket that receives a point splits, keeping every point and its flags.
// The k-NN is iterative and nearly branch-free on its data-dependent tests (docs/map.md, "k-NN").
#include "map/ikd_tree.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

// SSE2 (baseline on x86-64) for the k-NN's distance lanes and masks; elsewhere, or with
// FRLIO_IKD_SCALAR (tested: frlio_map_scalar_tests), plain loops with the same float results.
#if defined(__SSE2__) && !defined(FRLIO_IKD_SCALAR)
#define FRLIO_IKD_SSE2 1
#include <emmintrin.h>
#else
#define FRLIO_IKD_SSE2 0
#endif

namespace frlio::map {
namespace {

constexpr std::uint32_t kNil = std::numeric_limits<std::uint32_t>::max();

/// Points per leaf bucket. 16 measured best on the scan bench (docs/map.md, "Leaf buckets").
constexpr std::uint32_t kBucketCapacity = 16;

/// Inline stack of the iterative k-NN: deeper than any tree of up to ~1e9 points under the
/// default balance criterion; deeper paths (large min_rebuild_size) continue recursively.
constexpr std::size_t kKnnStackDepth = 64;

/// Operation applied to a whole subtree. kDsDelete absorbs everything; otherwise the newest
/// of kDelete / kRestore wins (restore never touches downsample-deleted points).
enum Op : std::uint8_t { kNone = 0, kDelete = 1, kDsDelete = 2, kRestore = 3 };

Op compose(Op older, Op newer) {
  if (newer == kNone) return older;
  if (older == kDsDelete || newer == kDsDelete) return kDsDelete;
  return newer;
}

// Point state bits, the same in Node::flags (the node's own point) and Bucket::flags.
constexpr std::uint8_t kFlagDeleted = 1u;
constexpr std::uint8_t kFlagDsDeleted = 2u;  // implies kFlagDeleted
constexpr std::uint8_t kPointFlags = kFlagDeleted | kFlagDsDeleted;
constexpr int kPendingShift = 2;
constexpr std::uint8_t kPendingMask = 3u << kPendingShift;
// Transient, only inside one writer call (see Impl::finish / Impl::execute_rebuilds):
constexpr std::uint8_t kFlagRebuild = 16u;       // re-lay this subtree
constexpr std::uint8_t kFlagRebuildBelow = 32u;  // some descendant is marked kFlagRebuild
constexpr std::uint8_t kFlagBucket = 64u;        // a leaf bucket: Node::left is the bucket index

// One cache line per node: a k-NN visit reads every field, and 60-byte nodes packed back to
// back would straddle two lines for most nodes. A bucket node uses lo/hi, size (its point
// count), invalid, ds_invalid and flags (kFlagBucket and rebuild marks only: its points carry
// their own state, and it never holds a pending operation); `p`, `right` and `axis` are unused.
struct alignas(64) Node {
  std::array<float, 3> p;   // the point
  std::array<float, 3> lo;  // AABB of the subtree (deleted points included: still a bound)
  std::array<float, 3> hi;
  std::uint32_t left = kNil;
  std::uint32_t right = kNil;
  std::uint32_t size = 1;        // points in the subtree
  std::uint32_t invalid = 0;     // deleted points in the subtree (downsample-deleted included)
  std::uint32_t ds_invalid = 0;  // downsample-deleted points in the subtree
  std::uint8_t axis = 0;
  std::uint8_t flags = 0;  // point bits | pending op << kPendingShift | rebuild marks | bucket

  bool is_bucket() const { return (flags & kFlagBucket) != 0; }
  bool deleted() const { return (flags & kFlagDeleted) != 0; }
  bool ds_deleted() const { return (flags & kFlagDsDeleted) != 0; }
  Op pending() const { return static_cast<Op>((flags & kPendingMask) >> kPendingShift); }
  bool marked_rebuild() const { return (flags & kFlagRebuild) != 0; }
  bool marked_any() const { return (flags & (kFlagRebuild | kFlagRebuildBelow)) != 0; }
  void set_pending(Op op) {
    flags = static_cast<std::uint8_t>((flags & ~kPendingMask) |
                                      (static_cast<unsigned>(op) << kPendingShift));
  }
};
static_assert(sizeof(Node) == 64, "keep nodes memory-lean: one cache line");

/// Leaf points, structure of arrays so the k-NN distance loop vectorises. Lanes at and beyond
/// the owning node's size hold stale finite values (never read as points).
struct alignas(64) Bucket {
  std::array<float, kBucketCapacity> x{};
  std::array<float, kBucketCapacity> y{};
  std::array<float, kBucketCapacity> z{};
  std::array<std::uint8_t, kBucketCapacity> flags{};  // kFlagDeleted | kFlagDsDeleted
};

using P3 = std::array<float, 3>;

/// A point with its state bits, as re-laid by build_range (splits keep deleted points).
struct Stored {
  P3 p;
  std::uint8_t flags;
};

P3 to_p3(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3f to_vec(const P3& p) {
  return {p[0], p[1], p[2]};
}

// The squared distance everywhere (nodes and buckets): float, this order. The estimator's
// neighbour reuse recomputes it the same way (core/scan_registration.cpp).
float sq_dist(float px, float py, float pz, const Eigen::Vector3f& q) {
  const float dx = px - q.x();
  const float dy = py - q.y();
  const float dz = pz - q.z();
  return dx * dx + dy * dy + dz * dz;
}

/// cond ? a : b without a branch: which child is near depends on the query, and GCC emits a
/// float comparison feeding a select as a branch (mispredicted ~13 times per 9-NN query).
std::uint32_t pick(bool cond, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(cond);
  return (a & mask) | (b & ~mask);
}

/// A k-NN query point, also as SSE lanes (xyz0 and one broadcast per axis), built once per
/// query for the inner tests.
struct KnnQuery {
  Eigen::Vector3f p;
#if FRLIO_IKD_SSE2
  __m128 xyz;
  __m128 x;
  __m128 y;
  __m128 z;
#endif
  explicit KnnQuery(const Eigen::Vector3f& q) : p(q) {
#if FRLIO_IKD_SSE2
    xyz = _mm_setr_ps(q.x(), q.y(), q.z(), 0.0f);
    x = _mm_set1_ps(q.x());
    y = _mm_set1_ps(q.y());
    z = _mm_set1_ps(q.z());
#endif
  }
};

/// Squared distance from q to the node's AABB; never exceeds sq_dist() of a point inside it
/// (float subtraction and squaring are monotone, and the sum runs in sq_dist()'s order), so
/// pruning on it is exact. Branch-free: the k-NN's pruning tests are data-dependent, and as
/// branches (GCC keeps float selects and std::max as branches without -ffinite-math-only) they
/// mispredicted ~14 times per query on the scan workload (callgrind).
float box_sq_dist(const Node& n, const KnnQuery& q) {
#if FRLIO_IKD_SSE2
  // lo and hi are adjacent: lanes (lo0 lo1 lo2 hi0) and (lo2 hi0 hi1 hi2) shuffled to
  // (hi0 hi1 hi2 hi2). Lane 3 is never summed; it holds coordinates, never the bits of the
  // following integer fields (denormal floats, slow on some CPUs).
  static_assert(offsetof(Node, hi) == offsetof(Node, lo) + 3 * sizeof(float));
  const __m128 zero = _mm_setzero_ps();
  const __m128 lo = _mm_loadu_ps(n.lo.data());
  const __m128 hi_shifted = _mm_loadu_ps(n.lo.data() + 2);
  const __m128 hi = _mm_shuffle_ps(hi_shifted, hi_shifted, _MM_SHUFFLE(3, 3, 2, 1));
  const __m128 below = _mm_max_ps(_mm_sub_ps(lo, q.xyz), zero);
  const __m128 above = _mm_max_ps(_mm_sub_ps(q.xyz, hi), zero);
  const __m128 d = _mm_add_ps(below, above);  // at most one of the two is positive (lo <= hi)
  const __m128 sq = _mm_mul_ps(d, d);
  const __m128 xy = _mm_add_ss(sq, _mm_shuffle_ps(sq, sq, _MM_SHUFFLE(1, 1, 1, 1)));
  return _mm_cvtss_f32(_mm_add_ss(xy, _mm_shuffle_ps(sq, sq, _MM_SHUFFLE(2, 2, 2, 2))));
#else
  const auto axis_d = [&](int a) {
    const float below = n.lo[a] - q.p[a];
    const float above = q.p[a] - n.hi[a];
    return (below > 0.0f ? below : 0.0f) + (above > 0.0f ? above : 0.0f);
  };
  const float dx = axis_d(0);
  const float dy = axis_d(1);
  const float dz = axis_d(2);
  return dx * dx + dy * dy + dz * dz;
#endif
}

bool finite(const Eigen::Vector3f& p) {
  return p.allFinite();
}

/// State of a point with bits `f`, given the composed pending op of its ancestors.
bool point_valid(std::uint8_t f, Op inherited) {
  switch (inherited) {
    case kNone:
      return (f & kFlagDeleted) == 0;
    case kRestore:
      return (f & kFlagDsDeleted) == 0;
    default:
      return false;
  }
}
bool point_restorable(std::uint8_t f, Op inherited) {
  const bool ds = (f & kFlagDsDeleted) != 0;
  switch (inherited) {
    case kNone:
      return (f & kFlagDeleted) != 0 && !ds;
    case kDelete:
      return !ds;
    default:
      return false;  // kRestore: valid or ds-deleted; kDsDelete: ds-deleted
  }
}
/// The bits of a point after op is applied to it.
std::uint8_t apply_to_point(std::uint8_t f, Op op) {
  switch (op) {
    case kDelete:
      return f | kFlagDeleted;
    case kDsDelete:
      return f | kFlagDeleted | kFlagDsDeleted;
    case kRestore:
      return (f & kFlagDsDeleted) != 0 ? f : static_cast<std::uint8_t>(f & ~kFlagDeleted);
    default:
      return f;
  }
}
bool reader_subtree_empty(const Node& n, Op inherited) {
  switch (inherited) {
    case kNone:
      return n.invalid == n.size;
    case kRestore:
      return n.ds_invalid == n.size;
    default:
      return true;
  }
}

/// Lanes of a bucket whose point is valid under the inherited op (bit i: point i; lanes past
/// the bucket's size are meaningless), as point_valid() decides.
std::uint32_t valid_lanes(const Bucket& b, Op inherited) {
  if (inherited == kDelete || inherited == kDsDelete) return 0;
  const std::uint8_t dead = inherited == kRestore ? kFlagDsDeleted : kFlagDeleted;
#if FRLIO_IKD_SSE2
  const __m128i f = _mm_load_si128(reinterpret_cast<const __m128i*>(b.flags.data()));
  const __m128i alive =
      _mm_cmpeq_epi8(_mm_and_si128(f, _mm_set1_epi8(static_cast<char>(dead))), _mm_setzero_si128());
  return static_cast<std::uint32_t>(_mm_movemask_epi8(alive));
#else
  std::uint32_t m = 0;
  for (std::uint32_t i = 0; i < kBucketCapacity; ++i) {
    m |= static_cast<std::uint32_t>((b.flags[i] & dead) == 0) << i;
  }
  return m;
#endif
}

/// sq_dist() of every lane of a bucket (lanes past its size hold stale finite values).
void bucket_sq_dists(const Bucket& b, const KnnQuery& q, std::array<float, kBucketCapacity>& d2) {
#if FRLIO_IKD_SSE2
  for (std::uint32_t c = 0; c < kBucketCapacity; c += 4) {
    const __m128 dx = _mm_sub_ps(_mm_load_ps(b.x.data() + c), q.x);
    const __m128 dy = _mm_sub_ps(_mm_load_ps(b.y.data() + c), q.y);
    const __m128 dz = _mm_sub_ps(_mm_load_ps(b.z.data() + c), q.z);
    // (dx² + dy²) + dz², sq_dist()'s order: the same float bits.
    const __m128 s =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    _mm_storeu_ps(d2.data() + c, s);
  }
#else
  for (std::uint32_t i = 0; i < kBucketCapacity; ++i) d2[i] = sq_dist(b.x[i], b.y[i], b.z[i], q.p);
#endif
}

// ---- Regions for the box operations: exact point predicate plus AABB tests for pruning. ----

/// Half-open box [min, max).
struct HalfOpenBox {
  P3 min;
  P3 max;
  bool contains(const P3& p) const {
    for (int a = 0; a < 3; ++a) {
      if (!(p[a] >= min[a] && p[a] < max[a])) return false;
    }
    return true;
  }
  bool covers(const Node& n) const {
    for (int a = 0; a < 3; ++a) {
      if (!(n.lo[a] >= min[a] && n.hi[a] < max[a])) return false;
    }
    return true;
  }
  bool disjoint(const Node& n) const {
    for (int a = 0; a < 3; ++a) {
      if (n.hi[a] < min[a] || n.lo[a] >= max[a]) return true;
    }
    return false;
  }
};

/// Every point exactly equal to `p`.
struct ExactPoint {
  P3 p;
  bool contains(const P3& q) const { return q == p; }
  bool covers(const Node& n) const { return n.lo == p && n.hi == p; }
  bool disjoint(const Node& n) const {
    for (int a = 0; a < 3; ++a) {
      if (p[a] < n.lo[a] || p[a] > n.hi[a]) return true;
    }
    return false;
  }
};

/// One downsampling voxel (floor-aligned grid of side s). Membership is decided by the voxel
/// index of each coordinate alone, so the box search, the deletion and the insertion decision
/// all agree even where float box bounds would round.
struct Voxel {
  std::array<std::int64_t, 3> index;
  double side_m;
  static std::int64_t index_of(float x, double side_m) {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(x) / side_m));
  }
  static std::array<std::int64_t, 3> index_of(const P3& p, double side_m) {
    return {index_of(p[0], side_m), index_of(p[1], side_m), index_of(p[2], side_m)};
  }
  bool contains(const P3& p) const { return index_of(p, side_m) == index; }
  bool covers(const Node& n) const {
    return index_of(n.lo, side_m) == index && index_of(n.hi, side_m) == index;
  }
  bool disjoint(const Node& n) const {
    for (int a = 0; a < 3; ++a) {
      if (index_of(n.hi[a], side_m) < index[a] || index_of(n.lo[a], side_m) > index[a]) {
        return true;
      }
    }
    return false;
  }
  Eigen::Vector3d centre() const {
    return {(static_cast<double>(index[0]) + 0.5) * side_m,
            (static_cast<double>(index[1]) + 0.5) * side_m,
            (static_cast<double>(index[2]) + 0.5) * side_m};
  }
};

double sq_dist_d(const P3& p, const Eigen::Vector3d& c) {
  const double dx = static_cast<double>(p[0]) - c.x();
  const double dy = static_cast<double>(p[1]) - c.y();
  const double dz = static_cast<double>(p[2]) - c.z();
  return dx * dx + dy * dy + dz * dz;
}

/// Total order of floats that agrees with < and puts -0 before +0 (no NaN reaches it).
std::uint32_t order_key(float f) {
  const auto u = std::bit_cast<std::uint32_t>(f);
  return (u & 0x80000000u) != 0 ? ~u : (u | 0x80000000u);
}

/// A k-NN candidate. Candidates are ordered by squared distance, ties by the point's
/// coordinates (x, then y, then z, by order_key): a total order on distinct points, so the
/// result depends only on the valid points and the query, not on the tree's layout or history.
struct Candidate {
  float d2;
  P3 p;
};
bool candidate_less(const Candidate& a, const Candidate& b) {
  if (a.d2 != b.d2) return a.d2 < b.d2;
  for (int i = 0; i < 3; ++i) {
    const std::uint32_t ka = order_key(a.p[i]);
    const std::uint32_t kb = order_key(b.p[i]);
    if (ka != kb) return ka < kb;
  }
  return false;
}

// ---- 16-lane float masks (bit j: lane j) for the k-NN's small sets; SSE2 when available. ----
constexpr std::size_t kLanes = 16;
static_assert(kLanes == kBucketCapacity, "a bucket's distances are one lane set");
using Lanes = std::array<float, kLanes>;

#if FRLIO_IKD_SSE2
template <typename Cmp>
std::uint32_t lane_mask(const Lanes& a, float v, Cmp cmp) {
  const __m128 vv = _mm_set1_ps(v);
  std::uint32_t m = 0;
  for (std::size_t c = 0; c < kLanes / 4; ++c) {
    const auto bits = _mm_movemask_ps(cmp(_mm_loadu_ps(a.data() + 4 * c), vv));
    m |= static_cast<std::uint32_t>(bits) << (4 * c);
  }
  return m;
}
std::uint32_t mask_less_equal(const Lanes& a, float v) {
  return lane_mask(a, v, [](__m128 x, __m128 y) { return _mm_cmple_ps(x, y); });
}
std::uint32_t mask_equal(const Lanes& a, float v) {
  return lane_mask(a, v, [](__m128 x, __m128 y) { return _mm_cmpeq_ps(x, y); });
}
/// Lanes satisfying cmp(a[j], v), summed in a register (popcount is not baseline x86-64).
template <typename Cmp>
int lane_count(const Lanes& a, float v, Cmp cmp) {
  const __m128 vv = _mm_set1_ps(v);
  __m128i acc = _mm_setzero_si128();
  for (std::size_t c = 0; c < kLanes / 4; ++c) {
    acc = _mm_sub_epi32(acc, _mm_castps_si128(cmp(_mm_loadu_ps(a.data() + 4 * c), vv)));
  }
  acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(1, 0, 3, 2)));
  acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtsi128_si32(acc);
}
int count_less(const Lanes& a, float v) {
  return lane_count(a, v, [](__m128 x, __m128 y) { return _mm_cmplt_ps(x, y); });
}
float lanes_max(const Lanes& a) {
  const __m128 m01 = _mm_max_ps(_mm_loadu_ps(a.data()), _mm_loadu_ps(a.data() + 4));
  const __m128 m23 = _mm_max_ps(_mm_loadu_ps(a.data() + 8), _mm_loadu_ps(a.data() + 12));
  __m128 m = _mm_max_ps(m01, m23);
  m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtss_f32(m);
}
#else
template <typename Cmp>
std::uint32_t lane_mask(const Lanes& a, float v, Cmp cmp) {
  std::uint32_t m = 0;
  for (std::size_t j = 0; j < kLanes; ++j) m |= static_cast<std::uint32_t>(cmp(a[j], v)) << j;
  return m;
}
std::uint32_t mask_less_equal(const Lanes& a, float v) {
  return lane_mask(a, v, [](float x, float y) { return x <= y; });
}
std::uint32_t mask_equal(const Lanes& a, float v) {
  return lane_mask(a, v, [](float x, float y) { return x == y; });
}
int count_less(const Lanes& a, float v) {
  int n = 0;
  for (const float x : a) n += x < v ? 1 : 0;
  return n;
}
float lanes_max(const Lanes& a) {
  float m = a[0];
  for (std::size_t j = 1; j < kLanes; ++j) m = a[j] > m ? a[j] : m;
  return m;
}
#endif

/// The k smallest candidates seen so far (candidate_less order). For the usual small k an
/// unsorted inline set whose worst entry is found by a 16-lane max (no data-dependent branch
/// per offer: the sorted insertion it replaced mispredicted ~20 times per 9-NN query), sorted
/// once at the end by rank; beyond that a bounded max-heap. Both keep the same set: a
/// candidate enters only when it precedes the current worst.
class KnnHeap {
 public:
  KnnHeap(std::size_t k, float max_d2) : k_(k), limit_(max_d2) {
    if (k_ > kLanes) {
      heap_vec_.reserve(k_);
    } else {
      d2_.fill(-std::numeric_limits<float>::infinity());  // empty lanes never the max
    }
  }
  bool full() const { return count_ == k_; }
  /// Candidates farther than this can never enter: max_d2, then the k-th distance once full.
  /// A candidate at exactly limit() may still enter by the tie rule.
  float limit() const { return limit_; }
  /// Precondition: d2 <= limit().
  void offer(float d2, const P3& p) {
    if (k_ > kLanes) {
      offer_heap({d2, p});
      return;
    }
    if (count_ < k_) {
      d2_[count_] = d2;
      p_[count_] = p;
      if (++count_ == k_) find_worst();
      return;
    }
    // At the limit of a full set a candidate enters only by the coordinate tie rule.
    if (d2 == limit_ && !candidate_less({d2, p}, {d2_[worst_], p_[worst_]})) return;
    d2_[worst_] = d2;
    p_[worst_] = p;
    find_worst();
  }
  std::span<Candidate> sorted() {
    if (k_ > kLanes) {
      std::sort_heap(heap_vec_.begin(), heap_vec_.end(), candidate_less);
      return {heap_vec_.data(), count_};
    }
    // Each entry's rank is the number of smaller distances (the empty lanes, -inf, precede
    // every entry). Distinct distances give distinct ranks; equal distances (rare) share one
    // and need the coordinate rule: a sort.
    const int empty = static_cast<int>(kLanes - count_);
    std::uint32_t ranks_taken = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      const auto r = static_cast<std::size_t>(count_less(d2_, d2_[i]) - empty);
      ranks_taken |= std::uint32_t{1} << r;
      sorted_[r] = {d2_[i], p_[i]};
    }
    if (ranks_taken != (std::uint32_t{1} << count_) - 1u) {
      for (std::size_t i = 0; i < count_; ++i) sorted_[i] = {d2_[i], p_[i]};
      std::sort(sorted_.begin(), sorted_.begin() + static_cast<std::ptrdiff_t>(count_),
                candidate_less);
    }
    return {sorted_.data(), count_};
  }

 private:
  /// The worst entry of the full inline set: the largest distance, ties by coordinates.
  void find_worst() {
    const float m = lanes_max(d2_);
    std::uint32_t at_max = mask_equal(d2_, m);
    worst_ = static_cast<std::size_t>(std::countr_zero(at_max));
    for (at_max &= at_max - 1; at_max != 0; at_max &= at_max - 1) {  // rare: a tie at the max
      const auto j = static_cast<std::size_t>(std::countr_zero(at_max));
      if (candidate_less({d2_[worst_], p_[worst_]}, {d2_[j], p_[j]})) worst_ = j;
    }
    limit_ = m;
  }
  void offer_heap(const Candidate& c) {
    if (count_ < k_) {
      heap_vec_.push_back(c);
      ++count_;
      std::push_heap(heap_vec_.begin(), heap_vec_.end(), candidate_less);
    } else {
      if (c.d2 == limit_ && !candidate_less(c, heap_vec_.front())) return;
      std::pop_heap(heap_vec_.begin(), heap_vec_.end(), candidate_less);
      heap_vec_.back() = c;
      std::push_heap(heap_vec_.begin(), heap_vec_.end(), candidate_less);
    }
    if (full()) limit_ = heap_vec_.front().d2;
  }
  std::size_t k_;
  std::size_t count_ = 0;
  float limit_;
  std::size_t worst_ = 0;  // inline set, once full
  alignas(16) Lanes d2_;
  std::array<P3, kLanes> p_;
  std::array<Candidate, kLanes> sorted_;
  std::vector<Candidate> heap_vec_;
};

}  // namespace

std::optional<std::string> IkdTreeParams::validate() const {
  std::ostringstream msg;
  if (!(delete_criterion > 0.0 && delete_criterion <= 1.0)) {
    msg << "map.delete_criterion must be in (0, 1], got " << delete_criterion;
  } else if (!(min_rebuild_size >= 1 && min_rebuild_size <= kMaxMinRebuildSize)) {
    msg << "map.min_rebuild_size must be in [1, " << kMaxMinRebuildSize << "], got "
        << min_rebuild_size;
  } else if (!(balance_criterion >= 0.5 + 0.5 / static_cast<double>(min_rebuild_size) &&
               balance_criterion < 1.0)) {
    // A freshly built subtree of n > min_rebuild_size nodes puts floor(n/2) of n-1 on one side:
    // below this bound the rebuild itself would violate the criterion.
    msg << "map.balance_criterion must be in [0.5 + 0.5 / map.min_rebuild_size, 1) = ["
        << 0.5 + 0.5 / static_cast<double>(min_rebuild_size) << ", 1), got " << balance_criterion;
  } else if (!(std::isfinite(downsample_voxel_m) && downsample_voxel_m > 0.0f)) {
    msg << "map.downsample_voxel_m (mapping.filter_size_map) must be finite and > 0, got "
        << downsample_voxel_m;
  } else {
    return std::nullopt;
  }
  return msg.str();
}

struct IkdTree::Impl {
  IkdTreeParams params;
  std::vector<Node> nodes;
  std::vector<std::uint32_t> free_list;
  std::vector<Bucket> buckets;
  std::vector<std::uint32_t> free_buckets;
  std::uint32_t root = kNil;
  std::size_t rebuilds = 0;
  std::size_t rebuilt_points = 0;
  std::vector<P3> scratch;    // writer-only buffer for voxel searches
  std::vector<Stored> relay;  // writer-only buffer for rebuilds and bucket splits

  /// What a writer visit hands back to the parent: the subtree root, and whether it or a
  /// descendant is marked for rebuild (kFlagRebuild / kFlagRebuildBelow).
  struct Visit {
    std::uint32_t root;
    bool marked;
  };

  // ---------------------------------------------------------------- pools
  std::uint32_t alloc_node(const Node& n) {
    if (!free_list.empty()) {
      const std::uint32_t idx = free_list.back();
      free_list.pop_back();
      nodes[idx] = n;
      return idx;
    }
    if (nodes.size() >= kNil) throw std::length_error("IkdTree: more than 2^32-1 nodes");
    nodes.push_back(n);
    return static_cast<std::uint32_t>(nodes.size() - 1);
  }

  std::uint32_t alloc_point_node(const Stored& s, std::uint8_t axis) {
    Node n;
    n.p = s.p;
    n.lo = s.p;
    n.hi = s.p;
    n.axis = axis;
    n.flags = s.flags & kPointFlags;
    n.invalid = n.deleted() ? 1 : 0;
    n.ds_invalid = n.ds_deleted() ? 1 : 0;
    return alloc_node(n);
  }

  /// A bucket node holding [first, last) (1 to kBucketCapacity points).
  std::uint32_t alloc_bucket(const Stored* first, const Stored* last) {
    std::uint32_t b;
    if (!free_buckets.empty()) {
      b = free_buckets.back();
      free_buckets.pop_back();
    } else {
      buckets.emplace_back();
      b = static_cast<std::uint32_t>(buckets.size() - 1);
    }
    Bucket& bucket = buckets[b];
    Node n;
    n.flags = kFlagBucket;
    n.left = b;
    n.size = 0;
    n.lo = first->p;
    n.hi = first->p;
    for (const Stored* it = first; it != last; ++it) {
      bucket.x[n.size] = it->p[0];
      bucket.y[n.size] = it->p[1];
      bucket.z[n.size] = it->p[2];
      bucket.flags[n.size] = it->flags & kPointFlags;
      ++n.size;
    }
    refresh_bucket(n);
    return alloc_node(n);
  }

  void free_subtree_node(std::uint32_t idx) {
    if (nodes[idx].is_bucket()) free_buckets.push_back(nodes[idx].left);
    free_list.push_back(idx);
  }

  static P3 bucket_point(const Bucket& b, std::uint32_t i) { return {b.x[i], b.y[i], b.z[i]}; }

  /// Recomputes a bucket node's counters and AABB from its points.
  void refresh_bucket(Node& n) const {
    const Bucket& b = buckets[n.left];
    n.invalid = 0;
    n.ds_invalid = 0;
    n.lo = bucket_point(b, 0);
    n.hi = n.lo;
    for (std::uint32_t i = 0; i < n.size; ++i) {
      n.invalid += (b.flags[i] & kFlagDeleted) != 0 ? 1 : 0;
      n.ds_invalid += (b.flags[i] & kFlagDsDeleted) != 0 ? 1 : 0;
      const P3 p = bucket_point(b, i);
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], p[a]);
        n.hi[a] = std::max(n.hi[a], p[a]);
      }
    }
  }

  // ---------------------------------------------------------------- lazy flags
  /// Marks the whole subtree at idx with op; its children get it on the next writer visit
  /// (a bucket's points get it now: a bucket has no children to defer to).
  void apply(std::uint32_t idx, Op op) {
    if (op == kNone) return;
    Node& n = nodes[idx];
    if (n.is_bucket()) {
      Bucket& b = buckets[n.left];
      for (std::uint32_t i = 0; i < n.size; ++i) b.flags[i] = apply_to_point(b.flags[i], op);
      refresh_bucket(n);
      return;
    }
    switch (op) {
      case kDelete:
        n.flags |= kFlagDeleted;
        n.invalid = n.size;
        break;
      case kDsDelete:
        n.flags |= kFlagDeleted | kFlagDsDeleted;
        n.invalid = n.size;
        n.ds_invalid = n.size;
        break;
      case kRestore:
        if (!n.ds_deleted()) n.flags &= static_cast<std::uint8_t>(~kFlagDeleted);
        n.invalid = n.ds_invalid;
        break;
      default:
        break;
    }
    n.set_pending(compose(n.pending(), op));
  }

  void push_down(std::uint32_t idx) {
    const Op op = nodes[idx].pending();
    if (op == kNone) return;
    if (nodes[idx].left != kNil) apply(nodes[idx].left, op);
    if (nodes[idx].right != kNil) apply(nodes[idx].right, op);
    nodes[idx].set_pending(kNone);
  }

  /// Recomputes an internal node's counters and AABB from its children (which carry no stale
  /// state here). A child marked kFlagRebuild counts as already rebuilt: its valid points only
  /// (a rebuild keeps exactly those; marked subtrees keep size - invalid equal to their true
  /// valid count); its old AABB stays a valid, if loose, bound.
  void pull_up(std::uint32_t idx) {
    Node& n = nodes[idx];
    n.size = 1;
    n.invalid = n.deleted() ? 1 : 0;
    n.ds_invalid = n.ds_deleted() ? 1 : 0;
    n.lo = n.p;
    n.hi = n.p;
    for (const std::uint32_t c : {n.left, n.right}) {
      if (c == kNil) continue;
      const Node& ch = nodes[c];
      if (ch.marked_rebuild()) {
        n.size += ch.size - ch.invalid;
      } else {
        n.size += ch.size;
        n.invalid += ch.invalid;
        n.ds_invalid += ch.ds_invalid;
      }
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], ch.lo[a]);
        n.hi[a] = std::max(n.hi[a], ch.hi[a]);
      }
    }
  }

  // ---------------------------------------------------------------- rebuild
  /// A left child marked for rebuild counts with its valid points only (as in pull_up). A
  /// bucket has no sides: only the delete criterion applies (its rebuild compacts it).
  bool violates(std::uint32_t idx) const {
    const Node& n = nodes[idx];
    if (n.size <= params.min_rebuild_size) return false;
    const double size = n.size;
    if (static_cast<double>(n.invalid) > params.delete_criterion * size) return true;
    if (n.is_bucket()) return false;
    double left = 0.0;
    if (n.left != kNil) {
      const Node& l = nodes[n.left];
      left = l.marked_rebuild() ? l.size - l.invalid : l.size;
    }
    const double share = left / (size - 1.0);
    return share > params.balance_criterion || share < 1.0 - params.balance_criterion;
  }

  /// Appends the valid points of the subtree (in order) and frees its nodes.
  void collect_and_free(std::uint32_t idx, Op inherited, std::vector<Stored>& out) {
    if (idx == kNil) return;
    const Node& n = nodes[idx];
    if (n.is_bucket()) {
      const Bucket& b = buckets[n.left];
      for (std::uint32_t i = 0; i < n.size; ++i) {
        if (point_valid(b.flags[i], inherited)) out.push_back({bucket_point(b, i), 0});
      }
      free_subtree_node(idx);
      return;
    }
    const Op below = compose(n.pending(), inherited);
    const std::uint32_t l = n.left;
    const std::uint32_t r = n.right;
    const bool valid = point_valid(n.flags, inherited);
    const P3 p = n.p;
    collect_and_free(l, below, out);
    if (valid) out.push_back({p, 0});
    free_subtree_node(idx);
    collect_and_free(r, below, out);
  }

  /// A balanced subtree over [first, last): the median on the axis of largest extent at each
  /// internal node, down to ranges of at most kBucketCapacity points, which become buckets.
  /// Point bits travel with the points (a bucket split keeps deleted points).
  std::uint32_t build_range(Stored* first, Stored* last) {
    if (first == last) return kNil;
    if (last - first <= static_cast<std::ptrdiff_t>(kBucketCapacity)) {
      return alloc_bucket(first, last);
    }
    P3 lo = first->p;
    P3 hi = first->p;
    for (const Stored* it = first; it != last; ++it) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], it->p[a]);
        hi[a] = std::max(hi[a], it->p[a]);
      }
    }
    std::uint8_t axis = 0;
    for (std::uint8_t a = 1; a < 3; ++a) {
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    }
    Stored* mid = first + (last - first) / 2;
    std::nth_element(first, mid, last,
                     [axis](const Stored& a, const Stored& b) { return a.p[axis] < b.p[axis]; });
    const std::uint32_t idx = alloc_point_node(*mid, axis);
    const std::uint32_t l = build_range(first, mid);
    const std::uint32_t r = build_range(mid + 1, last);
    nodes[idx].left = l;
    nodes[idx].right = r;
    pull_up(idx);
    return idx;
  }

  std::uint32_t rebuild(std::uint32_t idx) {
    std::vector<Stored> pts;
    std::swap(pts, relay);  // reuse capacity; nested use is impossible (rebuild is a leaf op)
    pts.clear();
    collect_and_free(idx, kNone, pts);
    ++rebuilds;
    rebuilt_points += pts.size();
    const std::uint32_t r = build_range(pts.data(), pts.data() + pts.size());
    std::swap(pts, relay);
    return r;
  }

  /// A full bucket receiving p: re-laid with p as a small balanced subtree (an internal node
  /// and two buckets), every point kept with its bits, so the counts change exactly as for an
  /// append (size + 1) and the parent's in-place update stays right.
  std::uint32_t split_bucket(std::uint32_t idx, const P3& p) {
    relay.clear();
    const Node& n = nodes[idx];
    const Bucket& b = buckets[n.left];
    for (std::uint32_t i = 0; i < n.size; ++i) relay.push_back({bucket_point(b, i), b.flags[i]});
    relay.push_back({p, 0});
    free_subtree_node(idx);
    return build_range(relay.data(), relay.data() + relay.size());
  }

  /// Ends a writer visit of idx after its children were visited: refresh the counters as if
  /// every marked subtree below were already rebuilt, and mark this node if it then violates.
  /// Nothing is rebuilt during the visit; execute_rebuilds() then re-lays only the highest
  /// marked nodes (a marked node's marked descendants go with it).
  Visit finish(std::uint32_t idx, bool any_child_marked) {
    pull_up(idx);
    return mark(idx, any_child_marked);
  }

  Visit mark(std::uint32_t idx, bool any_child_marked) {
    if (violates(idx)) {
      nodes[idx].flags |= kFlagRebuild;
      return {idx, true};
    }
    if (any_child_marked) nodes[idx].flags |= kFlagRebuildBelow;
    return {idx, any_child_marked};
  }

  /// Second phase of a writer call: walks the marked paths, rebuilds the highest marked
  /// subtrees, clears the marks and refreshes the AABBs on the way back.
  std::uint32_t execute_rebuilds(std::uint32_t idx) {
    Node& n = nodes[idx];
    if (n.marked_rebuild()) return rebuild(idx);
    n.flags &= static_cast<std::uint8_t>(~kFlagRebuildBelow);
    if (n.is_bucket()) return idx;  // never marked below (no children); defensive
    const std::uint32_t l = n.left;
    const std::uint32_t r = n.right;
    if (l != kNil && nodes[l].marked_any()) nodes[idx].left = execute_rebuilds(l);
    if (r != kNil && nodes[r].marked_any()) nodes[idx].right = execute_rebuilds(r);
    pull_up(idx);  // counts were already right; the AABB tightens
    return idx;
  }

  void finish_root(Visit v) { root = v.marked ? execute_rebuilds(v.root) : v.root; }

  // ---------------------------------------------------------------- writers
  Visit insert(std::uint32_t idx, const P3& p) {
    if (idx == kNil) {
      const Stored s{p, 0};
      return {alloc_bucket(&s, &s + 1), false};
    }
    if (nodes[idx].is_bucket()) {
      Node& n = nodes[idx];
      if (n.size == kBucketCapacity) return mark(split_bucket(idx, p), false);
      Bucket& b = buckets[n.left];
      b.x[n.size] = p[0];
      b.y[n.size] = p[1];
      b.z[n.size] = p[2];
      b.flags[n.size] = 0;
      ++n.size;
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], p[a]);
        n.hi[a] = std::max(n.hi[a], p[a]);
      }
      return mark(idx, false);
    }
    push_down(idx);
    const std::uint8_t axis = nodes[idx].axis;
    const bool go_left = p[axis] < nodes[idx].p[axis];
    const Visit c = insert(go_left ? nodes[idx].left : nodes[idx].right, p);
    (go_left ? nodes[idx].left : nodes[idx].right) = c.root;  // re-index: alloc may reallocate
    if (!c.marked) {
      // Nothing below is marked: the subtree gained exactly one valid point, so update in
      // place instead of re-reading both children (saves a cache miss per level).
      Node& n = nodes[idx];
      ++n.size;
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], p[a]);
        n.hi[a] = std::max(n.hi[a], p[a]);
      }
      return mark(idx, false);
    }
    return finish(idx, true);
  }

  void insert_point(const P3& p) { finish_root(insert(root, p)); }

  /// Applies op to one point's bits; counts it when its validity changed.
  static void op_on_point(std::uint8_t& f, Op op, std::size_t& changed) {
    const std::uint8_t after = apply_to_point(f, op);
    if (((after ^ f) & kFlagDeleted) != 0) ++changed;
    f = after;
  }

  /// Applies op to every point of the region; counts points whose validity changed.
  template <typename Region>
  Visit region_op(std::uint32_t idx, const Region& region, Op op, std::size_t& changed) {
    if (idx == kNil) return {kNil, false};
    Node& n = nodes[idx];
    if (region.disjoint(n)) return {idx, false};
    const bool nothing_to_do = (op == kRestore) ? n.invalid == n.ds_invalid : n.invalid == n.size;
    if (nothing_to_do && op != kDsDelete) return {idx, false};
    if (op == kDsDelete && n.ds_invalid == n.size) return {idx, false};
    if (region.covers(n)) {
      changed += (op == kRestore) ? n.invalid - n.ds_invalid : n.size - n.invalid;
      apply(idx, op);
      return mark(idx, false);
    }
    if (n.is_bucket()) {
      Bucket& b = buckets[n.left];
      for (std::uint32_t i = 0; i < n.size; ++i) {
        if (region.contains(bucket_point(b, i))) op_on_point(b.flags[i], op, changed);
      }
      refresh_bucket(n);
      return mark(idx, false);
    }
    push_down(idx);
    if (region.contains(nodes[idx].p)) op_on_point(nodes[idx].flags, op, changed);
    const Visit l = region_op(nodes[idx].left, region, op, changed);
    nodes[idx].left = l.root;
    const Visit r = region_op(nodes[idx].right, region, op, changed);
    nodes[idx].right = r.root;
    return finish(idx, l.marked || r.marked);
  }

  template <typename Region>
  std::size_t region_op_root(const Region& region, Op op) {
    std::size_t changed = 0;
    finish_root(region_op(root, region, op, changed));
    return changed;
  }

  /// On-tree downsampling of one point: see docs/map.md ("Downsample on insert").
  bool insert_downsampled(const P3& p) {
    const double side = params.downsample_voxel_m;
    const Voxel voxel{Voxel::index_of(p, side), side};
    scratch.clear();
    collect_region(root, kNone, voxel, scratch);
    if (scratch.empty()) {
      insert_point(p);
      return true;
    }
    if (params.downsample_keeps_existing) return false;
    const Eigen::Vector3d c = voxel.centre();
    std::size_t best = 0;
    double best_d2 = sq_dist_d(scratch[0], c);
    for (std::size_t i = 1; i < scratch.size(); ++i) {
      const double d2 = sq_dist_d(scratch[i], c);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    const bool new_wins = sq_dist_d(p, c) < best_d2;  // ties keep the existing point
    if (!new_wins && scratch.size() == 1) return false;
    const P3 winner = new_wins ? p : scratch[best];
    region_op_root(voxel, kDsDelete);
    insert_point(winner);
    return new_wins;
  }

  // ---------------------------------------------------------------- readers
  template <typename Region>
  void collect_region(std::uint32_t idx, Op inherited, const Region& region,
                      std::vector<P3>& out) const {
    if (idx == kNil) return;
    const Node& n = nodes[idx];
    if (reader_subtree_empty(n, inherited) || region.disjoint(n)) return;
    if (n.is_bucket()) {
      const Bucket& b = buckets[n.left];
      for (std::uint32_t i = 0; i < n.size; ++i) {
        const P3 p = bucket_point(b, i);
        if (point_valid(b.flags[i], inherited) && region.contains(p)) out.push_back(p);
      }
      return;
    }
    const Op below = compose(n.pending(), inherited);
    collect_region(n.left, below, region, out);
    if (point_valid(n.flags, inherited) && region.contains(n.p)) out.push_back(n.p);
    collect_region(n.right, below, region, out);
  }

  /// Appends, in order, every point whose bits satisfy pred(bits, inherited op).
  template <typename Pred>
  void collect_if(std::uint32_t idx, Op inherited, const Pred& pred,
                  std::vector<Eigen::Vector3f>& out) const {
    if (idx == kNil) return;
    const Node& n = nodes[idx];
    if (n.is_bucket()) {
      const Bucket& b = buckets[n.left];
      for (std::uint32_t i = 0; i < n.size; ++i) {
        if (pred(b.flags[i], inherited)) out.push_back(to_vec(bucket_point(b, i)));
      }
      return;
    }
    const Op below = compose(n.pending(), inherited);
    collect_if(n.left, below, pred, out);
    if (pred(n.flags, inherited)) out.push_back(to_vec(n.p));
    collect_if(n.right, below, pred, out);
  }

  /// Every valid point of a bucket within heap.limit(). All 16 distances first (SSE2 lanes),
  /// then one mask of the lanes that are stored, valid and within the limit, so that only
  /// candidates cost a branch.
  void knn_bucket(const Node& n, Op inherited, const KnnQuery& q, KnnHeap& heap) const {
    const Bucket& b = buckets[n.left];
    alignas(16) Lanes d2;
    bucket_sq_dists(b, q, d2);
    const std::uint32_t stored = (std::uint32_t{1} << n.size) - 1u;
    std::uint32_t m = mask_less_equal(d2, heap.limit()) & stored & valid_lanes(b, inherited);
    for (; m != 0; m &= m - 1) {
      const auto i = static_cast<std::uint32_t>(std::countr_zero(m));
      if (d2[i] <= heap.limit()) heap.offer(d2[i], bucket_point(b, i));  // the limit shrinks
    }
  }

  /// Depth-first, near side of the split first. A subtree is skipped when its AABB (or, before
  /// touching the far child at all, the split plane) is farther than heap.limit(); a bound
  /// equal to the limit is still searched (a tie there may win by coordinates). Both bounds never
  /// exceed the float distance of any point behind them (float subtraction and squaring are
  /// monotone), so pruning is exact.
  ///
  /// Iterative: the descent goes straight down the near sides to a bucket and only then, on the
  /// way back up, offers each internal node's own point and tries its far side. The first bucket
  /// fills the heap, so most internal points and far sides meet a tight limit instead of
  /// max_dist (the result is the same set: it depends only on which points are offered within
  /// the final limit, not on the order). A path deeper than the inline stack (only possible with
  /// a large min_rebuild_size) continues recursively.
  void knn(std::uint32_t root_idx, const KnnQuery& q, KnnHeap& heap) const {
    struct Pending {
      std::uint32_t idx;  // an internal node whose near side is being searched
      Op inherited;       // the composed pending ops of its ancestors
    };
    std::array<Pending, kKnnStackDepth> stack;
    std::size_t top = 0;
    std::uint32_t idx = root_idx;
    Op inherited = kNone;
    for (;;) {
      // Descend: near sides down to a bucket, an empty side or a pruned subtree.
      while (idx != kNil) {
        const Node& n = nodes[idx];
        if (reader_subtree_empty(n, inherited) || box_sq_dist(n, q) > heap.limit()) break;
        if (n.is_bucket()) {
          knn_bucket(n, inherited, q, heap);
          break;
        }
        if (top == stack.size()) {
          knn_recursive(idx, inherited, q, heap);
          break;
        }
        stack[top++] = {idx, inherited};
        inherited = compose(n.pending(), inherited);
        idx = pick(q.p[n.axis] - n.p[n.axis] < 0.0f, n.left, n.right);
      }
      // Unwind to the next far side worth searching.
      idx = kNil;
      while (top > 0 && idx == kNil) {
        const Pending pend = stack[--top];
        const Node& n = nodes[pend.idx];
        if (point_valid(n.flags, pend.inherited)) {
          const float d2 = sq_dist(n.p[0], n.p[1], n.p[2], q.p);
          if (d2 <= heap.limit()) heap.offer(d2, n.p);
        }
        const float diff = q.p[n.axis] - n.p[n.axis];
        // Left holds coordinates <= the split, right >= it (insert: < goes left; build:
        // nth_element).
        const std::uint32_t far = pick(diff < 0.0f, n.right, n.left);
        if (far != kNil && diff * diff <= heap.limit()) {
          idx = far;
          inherited = compose(n.pending(), pend.inherited);
        }
      }
      if (idx == kNil) return;
    }
  }

  /// The same search, recursive (paths deeper than knn()'s inline stack).
  void knn_recursive(std::uint32_t idx, Op inherited, const KnnQuery& q, KnnHeap& heap) const {
    const Node& n = nodes[idx];
    if (reader_subtree_empty(n, inherited)) return;
    if (box_sq_dist(n, q) > heap.limit()) return;
    if (n.is_bucket()) {
      knn_bucket(n, inherited, q, heap);
      return;
    }
    if (point_valid(n.flags, inherited)) {
      const float d2 = sq_dist(n.p[0], n.p[1], n.p[2], q.p);
      if (d2 <= heap.limit()) heap.offer(d2, n.p);
    }
    const Op below = compose(n.pending(), inherited);
    const float diff = q.p[n.axis] - n.p[n.axis];
    const std::uint32_t near = diff < 0.0f ? n.left : n.right;
    const std::uint32_t far = diff < 0.0f ? n.right : n.left;
    if (near != kNil) knn_recursive(near, below, q, heap);
    if (far != kNil && diff * diff <= heap.limit()) knn_recursive(far, below, q, heap);
  }

  /// Depth of the equivalent point-per-node tree: a bucket of n points counts as the
  /// ceil(log2(n + 1)) levels of the balanced subtree it stands for.
  std::size_t depth(std::uint32_t idx) const {
    if (idx == kNil) return 0;
    if (nodes[idx].is_bucket()) return static_cast<std::size_t>(std::bit_width(nodes[idx].size));
    return 1 + std::max(depth(nodes[idx].left), depth(nodes[idx].right));
  }
};

namespace {
/// Buckets build_range() makes for n points (one call per bucket).
std::size_t buckets_for(std::size_t n) {
  if (n == 0) return 0;
  if (n <= kBucketCapacity) return 1;
  return buckets_for(n / 2) + buckets_for(n - n / 2 - 1);
}
HalfOpenBox to_region(const Eigen::AlignedBox3f& box) {
  return {to_p3(box.min()), to_p3(box.max())};
}
bool usable(const Eigen::AlignedBox3f& box) {
  return !box.min().hasNaN() && !box.max().hasNaN() && !box.isEmpty();
}
}  // namespace

IkdTree::IkdTree(const IkdTreeParams& params) : impl_(std::make_unique<Impl>()) {
  if (const auto err = params.validate()) throw std::invalid_argument("IkdTree: " + *err);
  impl_->params = params;
}
IkdTree::~IkdTree() = default;
IkdTree::IkdTree(IkdTree&&) noexcept = default;
IkdTree& IkdTree::operator=(IkdTree&&) noexcept = default;

void IkdTree::build(std::span<const Eigen::Vector3f> points) {
  Impl& m = *impl_;
  m.nodes.clear();
  m.free_list.clear();
  m.buckets.clear();
  m.free_buckets.clear();
  m.root = kNil;
  std::vector<Stored> pts;
  pts.reserve(points.size());
  for (const auto& p : points) {
    if (finite(p)) pts.push_back({to_p3(p), 0});
  }
  const std::size_t bucket_count = buckets_for(pts.size());
  m.buckets.reserve(bucket_count);
  m.nodes.reserve(2 * bucket_count);  // a bucket node each, and one internal node fewer
  m.root = m.build_range(pts.data(), pts.data() + pts.size());
}

std::size_t IkdTree::add_points(std::span<const Eigen::Vector3f> points, bool downsample) {
  Impl& m = *impl_;
  std::size_t inserted = 0;
  for (const auto& p : points) {
    if (!finite(p)) continue;
    if (downsample) {
      inserted += m.insert_downsampled(to_p3(p)) ? 1 : 0;
    } else {
      m.insert_point(to_p3(p));
      ++inserted;
    }
  }
  return inserted;
}

std::size_t IkdTree::delete_box(const Eigen::AlignedBox3f& box) {
  return usable(box) ? impl_->region_op_root(to_region(box), kDelete) : 0;
}

std::size_t IkdTree::delete_points(std::span<const Eigen::Vector3f> points) {
  std::size_t deleted = 0;
  for (const auto& p : points) {
    if (finite(p)) deleted += impl_->region_op_root(ExactPoint{to_p3(p)}, kDelete);
  }
  return deleted;
}

std::size_t IkdTree::restore_box(const Eigen::AlignedBox3f& box) {
  return usable(box) ? impl_->region_op_root(to_region(box), kRestore) : 0;
}

void IkdTree::knn(const Eigen::Vector3f& query, int k, float max_dist_m, KnnResult& out) const {
  out.clear();
  const Impl& m = *impl_;
  if (k <= 0 || size() == 0 || !finite(query) || std::isnan(max_dist_m)) return;
  const float max_d2 =
      max_dist_m > 0.0f ? max_dist_m * max_dist_m : std::numeric_limits<float>::infinity();
  // Never more than the tree holds: a huge k must not become a huge allocation.
  KnnHeap heap(std::min(static_cast<std::size_t>(k), size()), max_d2);
  m.knn(m.root, KnnQuery(query), heap);
  const auto found = heap.sorted();
  out.points.resize(found.size());
  out.sq_dist_m2.resize(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    out.points[i] = to_vec(found[i].p);
    out.sq_dist_m2[i] = found[i].d2;
  }
}

void IkdTree::box_search(const Eigen::AlignedBox3f& box, std::vector<Eigen::Vector3f>& out) const {
  const Impl& m = *impl_;
  if (!usable(box)) return;
  std::vector<P3> found;
  m.collect_region(m.root, kNone, to_region(box), found);
  out.reserve(out.size() + found.size());
  for (const auto& p : found) out.push_back(to_vec(p));
}

std::size_t IkdTree::size() const {
  const Impl& m = *impl_;
  return m.root == kNil ? 0 : m.nodes[m.root].size - m.nodes[m.root].invalid;
}

std::vector<Eigen::Vector3f> IkdTree::flatten() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(size());
  impl_->collect_if(impl_->root, kNone, point_valid, out);
  return out;
}

std::vector<Eigen::Vector3f> IkdTree::restorable_points() const {
  std::vector<Eigen::Vector3f> out;
  impl_->collect_if(impl_->root, kNone, point_restorable, out);
  return out;
}

IkdTreeStats IkdTree::stats() const {
  const Impl& m = *impl_;
  IkdTreeStats s;
  s.valid_points = size();
  s.stored_nodes = m.root == kNil ? 0 : m.nodes[m.root].size;
  s.depth = m.depth(m.root);
  s.rebuilds = m.rebuilds;
  s.rebuilt_points = m.rebuilt_points;
  s.leaf_buckets = m.buckets.size() - m.free_buckets.size();
  s.memory_bytes =
      m.nodes.capacity() * sizeof(Node) + m.free_list.capacity() * sizeof(std::uint32_t) +
      m.buckets.capacity() * sizeof(Bucket) + m.free_buckets.capacity() * sizeof(std::uint32_t) +
      m.scratch.capacity() * sizeof(P3) + m.relay.capacity() * sizeof(Stored);
  return s;
}

const IkdTreeParams& IkdTree::params() const {
  return impl_->params;
}

}  // namespace frlio::map
