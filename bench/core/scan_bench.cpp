// frlio_bench_scan: per-scan cost of the deterministic pipeline (accumulate → preprocess →
// estimate) on one thread, on a simulated flight generated in memory (the same flight as
// `frlio sim --scene S --trajectory T --duration D --seed N`) or on a bag. Prints the per-scan
// time distribution (thread CPU and wall), the stage breakdown, point counts, iterations, the
// replay speed, resident memory and the scan-rate ATE against ground truth, so that a speed-up
// that costs accuracy shows.
//
//   frlio_bench_scan [--duration 60] [--seed 1] [--scene arena] [--trajectory figure8]
//                    [--no-vibration] [--bag DIR [--ground-truth FILE.tum]] [--config CFG]
//                    [--rss-every 60] [--csv per_scan.csv] [--tum trajectory.tum]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "eval/alignment.hpp"
#include "eval/association.hpp"
#include "eval/trajectory_metrics.hpp"
#include "io/config/config_yaml.hpp"
#include "io/config/default_config.hpp"
#include "io/files/tum.hpp"
#include "pipeline/bag_source.hpp"
#include "pipeline/config_bridge.hpp"
#include "pipeline/lio_pipeline.hpp"
#include "pipeline/replay.hpp"
#include "sim/flight.hpp"

namespace {

using frlio::core::ScanStatus;
namespace pl = frlio::pipeline;

struct Args {
  std::string bag;
  std::string ground_truth;  // TUM (IMU frame); default <bag>/ground_truth_imu.tum
  std::string config;
  std::string csv;
  std::string tum;  // scan-rate trajectory out
  frlio::sim::FlightConfig flight;
  double rss_every_s = 60.0;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "frlio_bench_scan: %s\nusage: frlio_bench_scan [--duration S] [--seed N] [--scene "
               "NAME] [--trajectory NAME] [--no-vibration] [--bag DIR [--ground-truth TUM]] "
               "[--config YAML] [--rss-every S] [--csv FILE] [--tum FILE]\n",
               why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  a.flight.duration_s = 60.0;
  a.flight.seed = 1;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) usage((std::string(argv[i]) + " needs a value").c_str());
    return argv[++i];
  };
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      if (k == "--duration") {
        a.flight.duration_s = std::stod(value(i));
      } else if (k == "--seed") {
        a.flight.seed = std::stoull(value(i));
      } else if (k == "--scene") {
        a.flight.scene = value(i);
      } else if (k == "--trajectory") {
        a.flight.trajectory = value(i);
      } else if (k == "--no-vibration") {
        a.flight.imu.vibration = false;
      } else if (k == "--bag") {
        a.bag = value(i);
      } else if (k == "--ground-truth") {
        a.ground_truth = value(i);
      } else if (k == "--config") {
        a.config = value(i);
      } else if (k == "--rss-every") {
        a.rss_every_s = std::stod(value(i));
      } else if (k == "--csv") {
        a.csv = value(i);
      } else if (k == "--tum") {
        a.tum = value(i);
      } else if (k == "--help" || k == "-h") {
        usage("help");
      } else {
        usage(("unknown argument " + k).c_str());
      }
    }
  } catch (const std::logic_error&) {
    usage("bad number");
  }
  if (!(a.flight.duration_s > 0.0)) usage("--duration must be > 0");
  return a;
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// VmRSS and VmHWM (peak) of this process, MiB.
struct Rss {
  double current_mib = 0;
  double peak_mib = 0;
};
Rss read_rss() {
  Rss r;
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    double kib = 0;
    if (key == "VmRSS:" && f >> kib) r.current_mib = kib / 1024.0;
    if (key == "VmHWM:" && f >> kib) r.peak_mib = kib / 1024.0;
  }
  return r;
}

/// One processed scan as the bench keeps it.
struct ScanRecord {
  double t_s = 0;
  ScanStatus status = ScanStatus::kInitialising;
  int raw_points = 0, preprocessed = 0, downsampled = 0, effective = 0, iterations = 0;
  double cpu_ms = 0, wall_ms = 0;  // preprocess + estimator
  double pre_cpu = 0, prop_cpu = 0, deskew_cpu = 0, down_cpu = 0, upd_cpu = 0, map_cpu = 0;
  double pre_wall = 0, prop_wall = 0, deskew_wall = 0, down_wall = 0, upd_wall = 0, map_wall = 0;
  std::size_t map_points = 0;
};

bool updated(ScanStatus s) {
  return s == ScanStatus::kOk || s == ScanStatus::kDegraded;
}

void print_distribution(const char* name, const std::vector<double>& v) {
  if (v.empty()) {
    std::printf("  %-14s (none)\n", name);
    return;
  }
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  std::printf("  %-14s mean %7.3f  p50 %7.3f  p90 %7.3f  p99 %7.3f  max %7.3f\n", name, mean,
              pl::percentile(v, 0.5), pl::percentile(v, 0.9), pl::percentile(v, 0.99),
              *std::max_element(v.begin(), v.end()));
}

template <class F>
std::vector<double> column(const std::vector<ScanRecord>& scans, F f) {
  std::vector<double> v;
  for (const ScanRecord& s : scans) {
    if (updated(s.status)) v.push_back(f(s));
  }
  return v;
}

/// Feeds the pipeline one simulated flight in receive order (as frlio sim writes the bag),
/// streaming, so memory stays bounded for long flights.
class SimFeeder {
 public:
  explicit SimFeeder(const frlio::sim::FlightConfig& config) : gen_(config) {}
  const frlio::sim::GroundTruth& truth() const { return gen_.truth(); }

  /// Calls feed(message) for each message in receive order; false at the end.
  template <class Feed>
  bool step(Feed&& feed) {
    if (done_) return false;
    frlio::sim::SimStep st;
    const bool more = gen_.next(st);
    for (auto& r : st.imu) push(r.receive_ns, Item::kImu, &r.msg, nullptr);
    for (auto& r : st.lidar) push(r.receive_ns, Item::kLidar, nullptr, &r.msg.packet);
    // Everything generated later is received after step_start − 10 ms (sim's own bound).
    const int64_t limit = more ? st.step_start_ns - 10'000'000 : INT64_MAX;
    while (!queue_.empty() && queue_.top().receive_ns < limit) {
      feed(queue_.top());
      queue_.pop();
    }
    done_ = !more;
    return more || !queue_.empty();
  }

  struct Item {
    enum Kind { kImu, kLidar };
    int64_t receive_ns = 0;
    uint64_t seq = 0;
    Kind kind = kImu;
    frlio::core::ImuSample imu;
    frlio::core::LidarPacket lidar;
    bool operator>(const Item& o) const {
      return receive_ns != o.receive_ns ? receive_ns > o.receive_ns : seq > o.seq;
    }
  };

 private:
  void push(int64_t receive_ns, Item::Kind kind, frlio::core::ImuSample* imu,
            frlio::core::LidarPacket* lidar) {
    Item it;
    it.receive_ns = receive_ns;
    it.seq = seq_++;
    it.kind = kind;
    if (imu != nullptr) it.imu = *imu;
    if (lidar != nullptr) it.lidar = std::move(*lidar);
    queue_.push(std::move(it));
  }

  frlio::sim::FlightGenerator gen_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue_;
  uint64_t seq_ = 0;
  bool done_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  frlio::io::ConfigLoadResult cfg = args.config.empty() ? frlio::io::load_default_config()
                                                        : frlio::io::load_config_file(args.config);
  if (cfg.ok()) {
    for (std::string& e : cfg.config.validate()) cfg.errors.push_back(std::move(e));
  }
  if (!cfg.ok()) {
    for (const std::string& e : cfg.errors) std::fprintf(stderr, "config error: %s\n", e.c_str());
    return 2;
  }

  std::vector<ScanRecord> scans;
  std::vector<frlio::eval::PoseSample> estimate;
  // The bench's own per-scan records are allocated and touched before the run, so the RSS
  // series shows the pipeline's memory, not these vectors growing (~230 B per scan, doubling).
  auto preallocate_records = [&](double duration_s) {
    const auto n =
        static_cast<std::size_t>(std::max(0.0, duration_s) * 12.0) + 64;  // 10 Hz + margin
    scans.resize(n);
    scans.clear();
    estimate.resize(n);
    estimate.clear();
  };
  pl::LioPipeline pipeline(pl::pipeline_params(cfg.config));
  pipeline.set_scan_observer([&](const pl::ScanOutput& o) {
    const frlio::core::ScanResult& r = o.result;
    const frlio::core::ScanTimings& c = r.cpu_timings;
    const frlio::core::ScanTimings& w = r.timings;
    ScanRecord s;
    s.t_s = 1e-9 * static_cast<double>(o.end_ns);
    s.status = r.status;
    s.raw_points = static_cast<int>(o.preprocess.input);
    s.preprocessed = static_cast<int>(o.preprocess.output);
    s.downsampled = r.downsampled_points;
    s.effective = r.effective_points;
    s.iterations = r.iterations;
    s.cpu_ms = o.preprocess_cpu_ms + 1e-3 * c.total_us;
    s.wall_ms = o.preprocess_ms + 1e-3 * w.total_us;
    s.pre_cpu = o.preprocess_cpu_ms;
    s.pre_wall = o.preprocess_ms;
    s.prop_cpu = 1e-3 * c.propagate_us;
    s.prop_wall = 1e-3 * w.propagate_us;
    s.deskew_cpu = 1e-3 * c.deskew_us;
    s.deskew_wall = 1e-3 * w.deskew_us;
    s.down_cpu = 1e-3 * c.downsample_us;
    s.down_wall = 1e-3 * w.downsample_us;
    s.upd_cpu = 1e-3 * c.update_us;
    s.upd_wall = 1e-3 * w.update_us;
    s.map_cpu = 1e-3 * c.map_us;
    s.map_wall = 1e-3 * w.map_us;
    s.map_points = r.map_points;
    scans.push_back(s);
    if (frlio::core::has_state(r.status)) {
      estimate.push_back({r.state.t_ns, r.state.p_w_i, Eigen::Quaterniond(r.state.R_w_i)});
    }
  });

  // Pipeline time only: the generator's / reader's own cost is excluded (but reported).
  double pipe_cpu_s = 0, pipe_wall_s = 0;
  auto timed = [&](auto&& call) {
    const double c0 = thread_cpu_s(), w0 = wall_s();
    call();
    pipe_cpu_s += thread_cpu_s() - c0;
    pipe_wall_s += wall_s() - w0;
  };
  const double all_cpu0 = thread_cpu_s(), all_wall0 = wall_s();
  double data_s = 0;
  double next_rss_s = args.rss_every_s;
  int64_t first_ns = 0;
  bool have_first = false;
  auto rss_tick = [&](int64_t t_ns) {
    if (!have_first) {
      first_ns = t_ns;
      have_first = true;
    }
    const double t = 1e-9 * static_cast<double>(t_ns - first_ns);
    if (args.rss_every_s > 0 && t >= next_rss_s) {
      const Rss r = read_rss();
      std::printf("  t = %6.0f s: RSS %7.1f MiB (peak %7.1f), map %zu points, %zu scans\n", t,
                  r.current_mib, r.peak_mib, pipeline.estimator().map_size(), scans.size());
      std::fflush(stdout);
      next_rss_s += args.rss_every_s;
    }
  };

  std::vector<frlio::eval::PoseSample> gt_samples;
  std::optional<SimFeeder> sim;
  std::string source_name;
  if (args.bag.empty()) {
    const frlio::sim::FlightConfig& f = args.flight;
    char buf[256];
    std::snprintf(buf, sizeof buf, "sim %s/%s %.0f s seed %llu%s (in memory, 100 Hz packets)",
                  f.scene.c_str(), f.trajectory.c_str(), f.duration_s,
                  static_cast<unsigned long long>(f.seed), f.imu.vibration ? "" : " no-vibration");
    source_name = buf;
    try {
      f.validate();
      sim.emplace(f);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "frlio_bench_scan: %s\n", e.what());
      return 2;
    }
    data_s = f.duration_s;
    preallocate_records(f.duration_s);
    while (sim->step([&](const SimFeeder::Item& it) {
      if (it.kind == SimFeeder::Item::kImu) {
        timed([&] { pipeline.add_imu(it.imu); });
      } else {
        timed([&] { pipeline.add_lidar(it.lidar); });
      }
      rss_tick(it.receive_ns);
    })) {
    }
  } else {
    source_name = "bag " + args.bag;
    try {
      pl::BagSource source(args.bag, cfg.config.common.lid_topic, cfg.config.common.imu_topic,
                           pl::point_time_policy(cfg.config.preprocess));
      preallocate_records(1e-9 * static_cast<double>(source.duration_ns()));
      pl::SourceMessage m;
      while (source.next(m)) {
        if (m.kind == pl::SourceMessage::Kind::kImu) {
          timed([&] { pipeline.add_imu(m.imu); });
        } else {
          timed([&] { pipeline.add_lidar(m.lidar); });
        }
        rss_tick(m.log_time_ns);
      }
      data_s = 1e-9 * static_cast<double>(source.duration_ns());
      std::filesystem::path gt = args.ground_truth.empty()
                                     ? std::filesystem::path(args.bag) / "ground_truth_imu.tum"
                                     : std::filesystem::path(args.ground_truth);
      if (std::filesystem::exists(gt)) {
        for (const frlio::io::TumPose& p : frlio::io::read_tum(gt.string())) {
          gt_samples.push_back({p.t_ns, p.p, p.q});
        }
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "frlio_bench_scan: %s\n", e.what());
      return 1;
    }
  }
  timed([&] { pipeline.finish(); });
  const double all_cpu_s = thread_cpu_s() - all_cpu0, all_wall_s = wall_s() - all_wall0;

  if (!args.csv.empty()) {
    std::ofstream f(args.csv);
    f << "t_s,status,raw,preprocessed,downsampled,effective,iterations,cpu_ms,wall_ms,"
         "preprocess_cpu_ms,propagate_cpu_ms,deskew_cpu_ms,downsample_cpu_ms,update_cpu_ms,"
         "map_cpu_ms,map_points\n";
    char line[512];
    for (const ScanRecord& s : scans) {
      std::snprintf(
          line, sizeof line, "%.3f,%s,%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu\n",
          s.t_s, std::string(frlio::core::to_string(s.status)).c_str(), s.raw_points,
          s.preprocessed, s.downsampled, s.effective, s.iterations, s.cpu_ms, s.wall_ms, s.pre_cpu,
          s.prop_cpu, s.deskew_cpu, s.down_cpu, s.upd_cpu, s.map_cpu, s.map_points);
      f << line;
    }
  }

  if (!args.tum.empty()) {
    frlio::io::TumWriter tum(args.tum);
    for (const frlio::eval::PoseSample& e : estimate) tum.write(e.t_ns, e.p_w_b, e.q_w_b);
    tum.close();
  }

  // ---- report
  int n_updated = 0, n_degraded = 0;
  for (const ScanRecord& s : scans) {
    n_updated += updated(s.status) ? 1 : 0;
    n_degraded += s.status == ScanStatus::kDegraded ? 1 : 0;
  }
  std::printf("frlio_bench_scan: %s, config %s\n", source_name.c_str(),
              args.config.empty() ? "built-in config/mid360.yaml" : args.config.c_str());
  std::printf("  %zu scans processed, %d updated (%d degraded); statistics over updated scans\n",
              scans.size(), n_updated, n_degraded);
  std::printf("per-scan time, ms (preprocess + estimator):\n");
  print_distribution("thread CPU", column(scans, [](const ScanRecord& s) { return s.cpu_ms; }));
  print_distribution("wall", column(scans, [](const ScanRecord& s) { return s.wall_ms; }));
  std::printf("stages, thread CPU ms:\n");
  print_distribution("preprocess", column(scans, [](const ScanRecord& s) { return s.pre_cpu; }));
  print_distribution("propagate", column(scans, [](const ScanRecord& s) { return s.prop_cpu; }));
  print_distribution("deskew", column(scans, [](const ScanRecord& s) { return s.deskew_cpu; }));
  print_distribution("downsample", column(scans, [](const ScanRecord& s) { return s.down_cpu; }));
  print_distribution("knn+update", column(scans, [](const ScanRecord& s) { return s.upd_cpu; }));
  print_distribution("map", column(scans, [](const ScanRecord& s) { return s.map_cpu; }));
  std::printf("stages, wall ms:\n");
  print_distribution("preprocess", column(scans, [](const ScanRecord& s) { return s.pre_wall; }));
  print_distribution("propagate", column(scans, [](const ScanRecord& s) { return s.prop_wall; }));
  print_distribution("deskew", column(scans, [](const ScanRecord& s) { return s.deskew_wall; }));
  print_distribution("downsample", column(scans, [](const ScanRecord& s) { return s.down_wall; }));
  print_distribution("knn+update", column(scans, [](const ScanRecord& s) { return s.upd_wall; }));
  print_distribution("map", column(scans, [](const ScanRecord& s) { return s.map_wall; }));
  std::printf("points per scan:\n");
  print_distribution("raw", column(scans, [](const ScanRecord& s) { return s.raw_points; }));
  print_distribution("preprocessed",
                     column(scans, [](const ScanRecord& s) { return s.preprocessed; }));
  print_distribution("downsampled",
                     column(scans, [](const ScanRecord& s) { return s.downsampled; }));
  print_distribution("effective", column(scans, [](const ScanRecord& s) { return s.effective; }));
  print_distribution("iterations", column(scans, [](const ScanRecord& s) { return s.iterations; }));
  print_distribution("map points",
                     column(scans, [](const ScanRecord& s) { return double(s.map_points); }));
  std::printf(
      "replay: %.1f s of data; pipeline %.3f s CPU (%.1fx real time), %.3f s wall (%.1fx); "
      "whole run incl. %s %.3f s CPU, %.3f s wall\n",
      data_s, pipe_cpu_s, pipe_cpu_s > 0 ? data_s / pipe_cpu_s : 0.0, pipe_wall_s,
      pipe_wall_s > 0 ? data_s / pipe_wall_s : 0.0,
      args.bag.empty() ? "simulation" : "bag reading and decoding", all_cpu_s, all_wall_s);
  const Rss rss = read_rss();
  std::printf("memory: RSS %.1f MiB at end, peak %.1f MiB\n", rss.current_mib, rss.peak_mib);

  // Scan-rate ATE: every state-carrying scan, ground truth at the same stamp, rigid alignment
  // over the whole run (evo_ape -a).
  std::vector<frlio::eval::PoseSample> est_used, gt_used;
  for (const frlio::eval::PoseSample& e : estimate) {
    std::optional<frlio::eval::PoseSample> g;
    if (sim) {
      const frlio::sim::TruthState t = sim->truth().at(e.t_ns);
      g = frlio::eval::PoseSample{e.t_ns, t.p_w_i, t.q_w_i()};
    } else {
      g = frlio::eval::interpolate_pose(gt_samples, e.t_ns, 100'000'000);
    }
    if (!g) continue;
    est_used.push_back(e);
    gt_used.push_back(*g);
  }
  if (est_used.size() >= 3) {
    std::vector<Eigen::Vector3d> src, dst;
    for (std::size_t i = 0; i < est_used.size(); ++i) {
      src.push_back(est_used[i].p_w_b);
      dst.push_back(gt_used[i].p_w_b);
    }
    const frlio::eval::RigidAlignment al = frlio::eval::align_rigid(src, dst);
    const std::vector<frlio::eval::PoseSample> aligned =
        frlio::eval::transform_poses(est_used, al.R, al.t);
    const frlio::eval::AteResult ate = frlio::eval::compute_ate(aligned, gt_used);
    std::printf(
        "accuracy: scan-rate ATE (whole rigid alignment, %zu poses) RMSE %.2f cm, max %.2f cm; "
        "rotation RMSE %.3f deg\n",
        est_used.size(), 100.0 * ate.translation_m.rmse, 100.0 * ate.translation_m.max,
        ate.rotation_deg.rmse);
  } else {
    std::printf("accuracy: no ground truth (or fewer than 3 poses)\n");
  }
  return scans.empty() ? 1 : 0;
}
