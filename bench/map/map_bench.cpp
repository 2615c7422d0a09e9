// Map benchmarks on indoor-like scenes (points on planes): IkdTree k-NN / insert / box delete,
// against brute force and nanoflann's static KD-tree; memory per point as counters.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include "map/ikd_tree.hpp"

#ifdef FRLIO_HAVE_NANOFLANN
#include <nanoflann.hpp>
#endif

namespace {

using frlio::map::IkdTree;
using frlio::map::IkdTreeParams;
using frlio::map::KnnResult;
using Points = std::vector<Eigen::Vector3f>;

struct Rect {  // origin + u [0,1] * a + v [0,1] * b
  Eigen::Vector3f origin, a, b;
  float area() const { return a.cross(b).norm(); }
};

/// A 40 x 25 x 3 m hall (floor, ceiling, four walls) with 24 box-shaped furniture items,
/// sampled uniformly by area with 1 cm Gaussian noise.
std::vector<Rect> indoor_scene() {
  std::vector<Rect> r;
  const float L = 40, W = 25, H = 3;
  r.push_back({{0, 0, 0}, {L, 0, 0}, {0, W, 0}});
  r.push_back({{0, 0, H}, {L, 0, 0}, {0, W, 0}});
  r.push_back({{0, 0, 0}, {L, 0, 0}, {0, 0, H}});
  r.push_back({{0, W, 0}, {L, 0, 0}, {0, 0, H}});
  r.push_back({{0, 0, 0}, {0, W, 0}, {0, 0, H}});
  r.push_back({{L, 0, 0}, {0, W, 0}, {0, 0, H}});
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> ux(2, L - 4), uy(2, W - 4), us(0.5f, 2.0f);
  for (int i = 0; i < 24; ++i) {
    const Eigen::Vector3f o(ux(rng), uy(rng), 0);
    const float sx = us(rng), sy = us(rng), sz = us(rng);
    r.push_back({o + Eigen::Vector3f(0, 0, sz), {sx, 0, 0}, {0, sy, 0}});  // top
    r.push_back({o, {sx, 0, 0}, {0, 0, sz}});
    r.push_back({o + Eigen::Vector3f(0, sy, 0), {sx, 0, 0}, {0, 0, sz}});
    r.push_back({o, {0, sy, 0}, {0, 0, sz}});
    r.push_back({o + Eigen::Vector3f(sx, 0, 0), {0, sy, 0}, {0, 0, sz}});
  }
  return r;
}

Points sample_rects(const std::vector<Rect>& rects, std::size_t n, float noise_m,
                    std::uint32_t seed) {
  std::vector<float> cum;
  float total = 0;
  for (const auto& r : rects) cum.push_back(total += r.area());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0, 1);
  std::normal_distribution<float> noise(0, noise_m);
  Points pts(n);
  for (auto& p : pts) {
    const float pick = u01(rng) * total;
    const auto i =
        static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), pick) - cum.begin());
    const Rect& r = rects[std::min(i, rects.size() - 1)];
    p = r.origin + u01(rng) * r.a + u01(rng) * r.b +
        Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
  }
  return pts;
}

Points sample_scene(std::size_t n, std::uint32_t seed) {
  return sample_rects(indoor_scene(), n, 0.01f, seed);
}

Points queries_near(const Points& pts, std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> off(0, 0.1f);
  Points q(n);
  for (auto& p : q) p = pts[rng() % pts.size()] + Eigen::Vector3f(off(rng), off(rng), off(rng));
  return q;
}

constexpr int kK = 5;
constexpr std::size_t kQueries = 4096;

void BM_IkdKnn(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  const auto qs = queries_near(pts, kQueries, 2);
  IkdTree tree;
  tree.build(pts);
  KnnResult r;
  std::size_t i = 0;
  for (auto _ : state) {
    tree.knn(qs[i++ % kQueries], kK, 0.0f, r);
    benchmark::DoNotOptimize(r.sq_dist_m2.data());
  }
  state.counters["bytes_per_point"] =
      static_cast<double>(tree.stats().memory_bytes) / static_cast<double>(pts.size());
  state.counters["depth"] = static_cast<double>(tree.stats().depth);
  state.counters["leaf_buckets"] = static_cast<double>(tree.stats().leaf_buckets);
}

/// Same query on a tree grown by incremental insertion (rebuilds included), as in mapping.
void BM_IkdKnnIncremental(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  const auto qs = queries_near(pts, kQueries, 2);
  IkdTree tree;
  for (std::size_t b = 0; b < pts.size(); b += 1000) {
    tree.add_points(std::span(pts).subspan(b, std::min<std::size_t>(1000, pts.size() - b)), false);
  }
  KnnResult r;
  std::size_t i = 0;
  for (auto _ : state) {
    tree.knn(qs[i++ % kQueries], kK, 0.0f, r);
    benchmark::DoNotOptimize(r.sq_dist_m2.data());
  }
  const auto s = tree.stats();
  state.counters["bytes_per_point"] =
      static_cast<double>(s.memory_bytes) / static_cast<double>(pts.size());
  state.counters["depth"] = static_cast<double>(s.depth);
  state.counters["rebuilt_pts_per_pt"] =
      static_cast<double>(s.rebuilt_points) / static_cast<double>(pts.size());
}

/// The estimator's workload (issue #5): a 6 x 6 x 6 m room with a few boxes (the arena's map
/// size), 2 cm noise, grown by downsampled insertion at 0.2 m voxels in scan-sized batches
/// (~11 k points); queries are one scan's worth of surface points, one per 0.2 m voxel in
/// voxel-key order (x, then y, then z: the estimator's VoxelFilter order), shifted 3 cm as a
/// pose iterate would be; 9 neighbours within sqrt(5) m (k + 1 of scan_registration's search).
struct ScanWorkload {
  Points map_pts;
  Points queries;
};
std::vector<Rect> room_scene() {
  std::vector<Rect> r;
  const float L = 6, W = 6, H = 6;
  const Eigen::Vector3f o(-3, -3, 0);
  r.push_back({o, {L, 0, 0}, {0, W, 0}});
  r.push_back({o + Eigen::Vector3f(0, 0, H), {L, 0, 0}, {0, W, 0}});
  r.push_back({o, {L, 0, 0}, {0, 0, H}});
  r.push_back({o + Eigen::Vector3f(0, W, 0), {L, 0, 0}, {0, 0, H}});
  r.push_back({o, {0, W, 0}, {0, 0, H}});
  r.push_back({o + Eigen::Vector3f(L, 0, 0), {0, W, 0}, {0, 0, H}});
  const std::array<std::array<float, 6>, 4> boxes{{{-1.5f, 2.0f, 0, 1.0f, 0.8f, 0.8f},
                                                   {1.0f, -2.7f, 0, 0.6f, 0.6f, 0.6f},
                                                   {2.0f, 2.0f, 0, 0.9f, 0.5f, 0.5f},
                                                   {-2.9f, 0.2f, 3, 0.1f, 1.2f, 2.0f}}};
  for (const auto& bx : boxes) {
    const Eigen::Vector3f c(bx[0], bx[1], bx[2]);
    const float sx = bx[3], sy = bx[4], sz = bx[5];
    r.push_back({c + Eigen::Vector3f(0, 0, sz), {sx, 0, 0}, {0, sy, 0}});  // top
    r.push_back({c, {sx, 0, 0}, {0, 0, sz}});
    r.push_back({c + Eigen::Vector3f(0, sy, 0), {sx, 0, 0}, {0, 0, sz}});
    r.push_back({c, {0, sy, 0}, {0, 0, sz}});
    r.push_back({c + Eigen::Vector3f(sx, 0, 0), {0, sy, 0}, {0, 0, sz}});
  }
  return r;
}
const ScanWorkload& scan_workload() {
  static const ScanWorkload w = [] {
    ScanWorkload s;
    const auto rects = room_scene();
    IkdTreeParams params;
    params.downsample_voxel_m = 0.2f;
    IkdTree tree(params);
    const auto grow = sample_rects(rects, 60 * 2000, 0.02f, 11);
    for (std::size_t b = 0; b < grow.size(); b += 2000) {
      tree.add_points(std::span(grow).subspan(b, 2000), true);
    }
    s.map_pts = tree.flatten();
    // One point per 0.2 m voxel, in (x, y, z) voxel-key order.
    const auto scan = sample_rects(rects, 4000, 0.02f, 12);
    std::vector<std::pair<std::array<int, 3>, Eigen::Vector3f>> keyed;
    for (const auto& p : scan) {
      keyed.push_back(
          {{static_cast<int>(std::floor(p.x() / 0.2f)), static_cast<int>(std::floor(p.y() / 0.2f)),
            static_cast<int>(std::floor(p.z() / 0.2f))},
           p});
    }
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const Eigen::Vector3f shift(0.03f, -0.02f, 0.01f);
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      if (i > 0 && keyed[i].first == keyed[i - 1].first) continue;
      s.queries.push_back(keyed[i].second + shift);
    }
    return s;
  }();
  return w;
}
constexpr int kScanK = 9;
constexpr float kScanMaxDistM = 2.2360680f;  // sqrt(5)

/// One pass over the scan's queries per iteration; tree grown as the estimator grows it.
void BM_IkdKnnScan(benchmark::State& state) {
  const ScanWorkload& w = scan_workload();
  IkdTreeParams params;
  params.downsample_voxel_m = 0.2f;
  IkdTree tree(params);
  for (std::size_t b = 0; b < w.map_pts.size(); b += 2000) {
    tree.add_points(
        std::span(w.map_pts).subspan(b, std::min<std::size_t>(2000, w.map_pts.size() - b)), false);
  }
  KnnResult r;
  for (auto _ : state) {
    for (const auto& q : w.queries) {
      tree.knn(q, kScanK, kScanMaxDistM, r);
      benchmark::DoNotOptimize(r.sq_dist_m2.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.queries.size()));
  state.counters["map_points"] = static_cast<double>(tree.size());
  state.counters["queries"] = static_cast<double>(w.queries.size());
  state.counters["ns_per_query"] =
      benchmark::Counter(static_cast<double>(state.iterations() * w.queries.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_BruteForceKnn(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  const auto qs = queries_near(pts, kQueries, 2);
  std::vector<std::pair<float, std::uint32_t>> best;
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3f& q = qs[i++ % kQueries];
    best.assign(kK, {std::numeric_limits<float>::infinity(), 0});
    std::make_heap(best.begin(), best.end());
    for (std::uint32_t j = 0; j < pts.size(); ++j) {
      const float d2 = (pts[j] - q).squaredNorm();
      if (d2 < best.front().first) {
        std::pop_heap(best.begin(), best.end());
        best.back() = {d2, j};
        std::push_heap(best.begin(), best.end());
      }
    }
    benchmark::DoNotOptimize(best.data());
  }
}

void BM_IkdBuild(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  for (auto _ : state) {
    IkdTree tree;
    tree.build(pts);
    benchmark::DoNotOptimize(tree.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

/// Scan-sized batches (2000 points) on the same surfaces into a map of range(0) points.
void insert_bench(benchmark::State& state, bool downsample, float voxel_m) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto map_pts = sample_scene(n, 1);
  const auto scan_pts = sample_scene(2000 * 64, 3);
  IkdTreeParams params;
  params.downsample_voxel_m = voxel_m;
  IkdTree tree(params);
  if (downsample) {
    tree.add_points(map_pts, true);  // a downsampled map, as the estimator keeps it
  } else {
    tree.build(map_pts);
  }
  const std::size_t rebuilt_before = tree.stats().rebuilt_points;
  std::size_t batch = 0;
  std::size_t inserted = 0;
  for (auto _ : state) {
    inserted +=
        tree.add_points(std::span(scan_pts).subspan((batch++ % 64) * 2000, 2000), downsample);
  }
  state.SetItemsProcessed(state.iterations() * 2000);
  state.counters["kept_per_batch"] =
      static_cast<double>(inserted) / static_cast<double>(state.iterations());
  state.counters["map_points"] = static_cast<double>(tree.size());
  state.counters["rebuilt_pts_per_pt"] =
      static_cast<double>(tree.stats().rebuilt_points - rebuilt_before) /
      static_cast<double>(state.iterations() * 2000);
}
void BM_IkdInsertPlain(benchmark::State& state) {
  insert_bench(state, false, 0.5f);
}
void BM_IkdInsertDownsample(benchmark::State& state) {
  insert_bench(state, true, 0.1f);
}

/// A 1 m slab across the hall (~2.5% of the points), lazily deleted; rebuilds that the
/// delete criterion triggers are part of the cost. The tree is rebuilt outside the timing.
void BM_IkdDeleteBox(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  IkdTree tree;
  float x = 1.0f;
  std::size_t deleted = 0;
  std::size_t rebuilt = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tree.build(pts);
    rebuilt -= tree.stats().rebuilt_points;
    x = x > 37.0f ? 1.0f : x + 3.0f;
    state.ResumeTiming();
    deleted += tree.delete_box(
        Eigen::AlignedBox3f(Eigen::Vector3f(x, -1, -1), Eigen::Vector3f(x + 1.0f, 26, 4)));
    state.PauseTiming();
    rebuilt += tree.stats().rebuilt_points;
    state.ResumeTiming();
  }
  state.counters["deleted_per_op"] =
      static_cast<double>(deleted) / static_cast<double>(state.iterations());
  state.counters["rebuilt_per_op"] =
      static_cast<double>(rebuilt) / static_cast<double>(state.iterations());
}

/// FAST-LIO's cube move: the far 10 m of the hall in one box (~25% of the points).
void BM_IkdDeleteFarSlab(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  IkdTree tree;
  std::size_t rebuilt = 0;
  std::size_t deleted = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tree.build(pts);
    rebuilt -= tree.stats().rebuilt_points;
    state.ResumeTiming();
    deleted += tree.delete_box(
        Eigen::AlignedBox3f(Eigen::Vector3f(30, -1, -1), Eigen::Vector3f(41, 26, 4)));
    state.PauseTiming();
    rebuilt += tree.stats().rebuilt_points;
    state.ResumeTiming();
  }
  state.counters["deleted_per_op"] =
      static_cast<double>(deleted) / static_cast<double>(state.iterations());
  state.counters["rebuilt_per_op"] =
      static_cast<double>(rebuilt) / static_cast<double>(state.iterations());
}

/// Resident set size from /proc/self/statm (bytes); 0 when unavailable.
double rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

/// Measured memory: RSS growth while a tree of range(0) points is built (state.range(1) = 0)
/// or grown by 1000-point insertions (1), divided by the number of points.
void BM_IkdMemory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto pts = sample_scene(n, 1);
  double per_point = 0.0;
  double accounted = 0.0;
  for (auto _ : state) {
    const double before = rss_bytes();
    IkdTree tree;
    if (state.range(1) == 0) {
      tree.build(pts);
    } else {
      for (std::size_t b = 0; b < n; b += 1000) {
        tree.add_points(std::span(pts).subspan(b, std::min<std::size_t>(1000, n - b)), false);
      }
    }
    per_point = (rss_bytes() - before) / static_cast<double>(n);
    accounted = static_cast<double>(tree.stats().memory_bytes) / static_cast<double>(n);
  }
  state.counters["rss_bytes_per_point"] = per_point;
  state.counters["pool_bytes_per_point"] = accounted;
}

#ifdef FRLIO_HAVE_NANOFLANN
struct CloudAdaptor {
  const Points* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};
using NanoTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                        CloudAdaptor, 3, std::uint32_t>;

void BM_NanoflannKnn(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  const auto qs = queries_near(pts, kQueries, 2);
  CloudAdaptor cloud{&pts};
  NanoTree index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  index.buildIndex();
  std::uint32_t idx[kK];
  float d2[kK];
  std::size_t i = 0;
  for (auto _ : state) {
    index.knnSearch(qs[i++ % kQueries].data(), kK, idx, d2);
    benchmark::DoNotOptimize(d2);
  }
  // Index memory only: nanoflann reads the caller's points (12 B/point more if counted).
  state.counters["bytes_per_point"] =
      static_cast<double>(index.usedMemory(index)) / static_cast<double>(pts.size());
}

/// BM_IkdKnnScan's workload on a static nanoflann tree (unbounded: knnSearch has no radius).
void BM_NanoflannKnnScan(benchmark::State& state) {
  const ScanWorkload& w = scan_workload();
  CloudAdaptor cloud{&w.map_pts};
  NanoTree index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  index.buildIndex();
  std::uint32_t idx[kScanK];
  float d2[kScanK];
  for (auto _ : state) {
    for (const auto& q : w.queries) {
      index.knnSearch(q.data(), kScanK, idx, d2);
      benchmark::DoNotOptimize(d2);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.queries.size()));
  state.counters["ns_per_query"] =
      benchmark::Counter(static_cast<double>(state.iterations() * w.queries.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_NanoflannBuild(benchmark::State& state) {
  const auto pts = sample_scene(static_cast<std::size_t>(state.range(0)), 1);
  CloudAdaptor cloud{&pts};
  for (auto _ : state) {
    NanoTree index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    index.buildIndex();
    benchmark::DoNotOptimize(&index);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
#endif

}  // namespace

// 1e4: the size of the estimator's local map on the 60 s arena flight (~11 k points).
BENCHMARK(BM_IkdKnn)->Arg(10'000)->Arg(100'000)->Arg(1'000'000);
BENCHMARK(BM_IkdKnnIncremental)->Arg(10'000)->Arg(100'000)->Arg(1'000'000);
BENCHMARK(BM_IkdKnnScan)->Unit(benchmark::kMicrosecond);
#ifdef FRLIO_HAVE_NANOFLANN
BENCHMARK(BM_NanoflannKnn)->Arg(10'000)->Arg(100'000)->Arg(1'000'000);
BENCHMARK(BM_NanoflannKnnScan)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NanoflannBuild)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
#endif
BENCHMARK(BM_BruteForceKnn)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkdBuild)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkdInsertPlain)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(25);
BENCHMARK(BM_IkdInsertDownsample)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(25);
BENCHMARK(BM_IkdDeleteBox)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(20);
BENCHMARK(BM_IkdDeleteFarSlab)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(10);

BENCHMARK(BM_IkdMemory)
    ->Args({1'000'000, 0})
    ->Args({1'000'000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
