// The estimator: IMU buffering and init, per-scan propagation, deskew, IESKF update, map upkeep.
#include "core/estimator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>

#include <time.h>

#include "core/degeneracy_flag.hpp"
#include "core/imu_init.hpp"
#include "core/point_budget.hpp"
#include "core/scan_registration.hpp"
#include "core/scan_trajectory.hpp"
#include "core/standstill.hpp"
#include "core/surface_memory.hpp"
#include "core/voxel_filter.hpp"
#include "map/ikd_tree.hpp"
#include "map/local_map.hpp"
#include "map/map_insertion.hpp"

namespace frlio::core {

std::string_view to_string(ScanStatus s) {
  switch (s) {
    case ScanStatus::kInitialising:
      return "initialising";
    case ScanStatus::kInitialised:
      return "initialised";
    case ScanStatus::kRejectedInitMotion:
      return "rejected-init-motion";
    case ScanStatus::kRejectedInitAccel:
      return "rejected-init-accel";
    case ScanStatus::kMapInitialised:
      return "map-initialised";
    case ScanStatus::kOk:
      return "ok";
    case ScanStatus::kDegraded:
      return "degraded";
    case ScanStatus::kNoEffectivePoints:
      return "no-effective-points";
    case ScanStatus::kTooFewPoints:
      return "too-few-points";
    case ScanStatus::kImuGap:
      return "imu-gap";
    case ScanStatus::kStaleScan:
      return "stale-scan";
  }
  return "unknown";
}

bool has_state(ScanStatus s) {
  switch (s) {
    case ScanStatus::kInitialising:
    case ScanStatus::kRejectedInitMotion:
    case ScanStatus::kRejectedInitAccel:
      return false;
    default:
      return true;
  }
}

namespace {

// Wall and thread-CPU time at one instant (the CPU clock excludes time other processes took).
struct Stamp {
  std::chrono::steady_clock::time_point wall;
  double cpu_us = 0;
  static Stamp now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return {std::chrono::steady_clock::now(), 1e6 * double(ts.tv_sec) + 1e-3 * double(ts.tv_nsec)};
  }
};

// Adds the time from a to b to one stage field of both timing records.
void add_stage(ScanResult& out, double ScanTimings::*field, const Stamp& a, const Stamp& b) {
  out.timings.*field += std::chrono::duration<double, std::micro>(b.wall - a.wall).count();
  out.cpu_timings.*field += b.cpu_us - a.cpu_us;
}

map::IkdTreeParams tree_params(const EstimatorParams& p) {
  map::IkdTreeParams t;
  t.downsample_voxel_m = static_cast<float>(p.filter_size_map_m);
  t.downsample_keeps_existing = p.map_keep_first_point;
  return t;
}

map::LocalMapParams local_map_params(const EstimatorParams& p) {
  map::LocalMapParams l;
  l.cube_side_length_m = p.cube_side_length_m;
  l.det_range_m = p.det_range_m;
  return l;
}

const EstimatorParams& checked(const EstimatorParams& p) {
  const std::string err = p.validate();
  if (!err.empty()) throw std::invalid_argument("EstimatorParams: " + err);
  return p;
}

}  // namespace

struct Estimator::Impl {
  explicit Impl(const EstimatorParams& p)
      : params(checked(p)),
        tree(tree_params(p)),
        local_map(local_map_params(p)),
        surfaces(p.surface_memory_cell_m),
        degeneracy(p.degeneracy_confirm_scans) {
    insertion.voxel_m = static_cast<float>(p.filter_size_map_m);
    insertion.num_match_points = p.num_neighbors;
    insertion.skip_represented_surface = p.skip_represented_surface;
  }

  EstimatorParams params;
  map::IkdTree tree;
  map::LocalMap local_map;
  map::MapInsertionParams insertion;

  bool initialised = false;
  bool map_built = false;
  int64_t map_built_t_ns = 0;
  AccelNormaliser normaliser;
  NavState x;
  StateMatrix P = StateMatrix::Identity();
  std::vector<ImuSample> imu;  // time-ordered; imu[0] may precede x.t_ns (interval head)
  bool have_last_imu = false;
  int64_t last_imu_t_ns = 0;
  EstimatorCounters counters;
  StandstillLatch standstill{params.init.standstill};
  bool standstill_retired = false;  // the vehicle moved before a reset: never hold again
  // The mean IMU input of the interval the last propagation covered (the standstill test).
  Eigen::Vector3d interval_acc_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d interval_gyro_sum = Eigen::Vector3d::Zero();
  int interval_inputs = 0;

  // Per-scan buffers, reused (allocation-free once warm).
  ScanTrajectory trajectory;
  std::vector<Eigen::Vector3f> deskewed;  // LiDAR frame at scan end
  std::vector<Eigen::Vector3f> down;      // voxel-filtered, LiDAR frame
  std::vector<Eigen::Vector3f> budgeted;  // the points within the budget, when it applies
  std::vector<uint32_t> budgeted_index;
  bool budget_applied = false;
  std::vector<Eigen::Vector3f> down_world;  // chosen() in the world (the map's input)
  SurfaceMemory surfaces;
  PointBudget budget;
  Eigen::Vector3d weak_axis = Eigen::Vector3d::Zero();  // of the last registration
  DegeneracyFlag degeneracy;
  RegistrationWorkspace registration;
  VoxelFilter voxel;
  map::MapInsertionPlan plan;
  std::vector<map::InsertionPlane> insertion_planes;  // per chosen point, world

  void add_imu(const ImuSample& s_in);
  void process(const LidarScan& scan, ScanResult& out);
  void try_init(const LidarScan& scan, ScanResult& out);
  bool propagate_to(int64_t end_ns, bool& gap);
  void update(ScanResult& out);
  void insert_into_map(int64_t t_ns);
  void transform_down(const NavState& s);
  void choose_points(int64_t t_ns, ScanResult& out);
  /// The points this scan registers and inserts: `down`, or its budgeted subset.
  std::span<const Eigen::Vector3f> chosen() const { return budget_applied ? budgeted : down; }
  double seconds_since_map(int64_t t_ns) const { return 1e-9 * double(t_ns - map_built_t_ns); }
  void remember_surfaces();
  void register_points(ScanResult& out) const;
};

void Estimator::Impl::add_imu(const ImuSample& s_in) {
  ++counters.imu_received;
  if (!s_in.gyro_rad_s.allFinite() || !s_in.acc_raw.allFinite()) {
    ++counters.imu_dropped_invalid;
    return;
  }
  ImuSample s = s_in;
  s.t_ns -= static_cast<int64_t>(std::llround(params.time_offset_lidar_to_imu_s * 1e9));
  if (have_last_imu && s.t_ns <= last_imu_t_ns) {
    ++counters.imu_dropped_out_of_order;
    return;
  }
  have_last_imu = true;
  last_imu_t_ns = s.t_ns;
  if (imu.size() >= params.max_imu_buffer) {
    imu.erase(imu.begin());
    ++counters.imu_dropped_overflow;
  }
  imu.push_back(s);
}

void Estimator::Impl::try_init(const LidarScan& scan, ScanResult& out) {
  const auto last = std::upper_bound(imu.begin(), imu.end(), scan.end_ns,
                                     [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  const std::size_t n = static_cast<std::size_t>(last - imu.begin());
  const InitResult r =
      static_init(std::span<const ImuSample>(imu.data(), n), params.init, params.extrinsic);
  switch (r.outcome) {
    case InitOutcome::kNotEnoughData:
      out.status = ScanStatus::kInitialising;
      return;
    case InitOutcome::kMoving:
    case InitOutcome::kBadAccel:
      // Restart the window with the samples after this scan.
      imu.erase(imu.begin(), last);
      out.status = r.outcome == InitOutcome::kMoving ? ScanStatus::kRejectedInitMotion
                                                     : ScanStatus::kRejectedInitAccel;
      return;
    case InitOutcome::kOk:
      break;
  }
  initialised = true;
  normaliser = r.normaliser;
  x = r.state;
  if (!standstill_retired) {
    standstill.arm(normaliser.to_m_s2(r.stats.mean_acc_raw), r.stats.mean_gyro_rad_s, x.p_w_i);
  }
  P = initial_covariance(params.initial_cov);
  imu.erase(imu.begin(), imu.begin() + static_cast<std::ptrdiff_t>(n - 1));  // keep the head
  out.status = ScanStatus::kInitialised;
}

bool Estimator::Impl::propagate_to(int64_t end_ns, bool& gap) {
  trajectory.clear();
  interval_acc_sum.setZero();
  interval_gyro_sum.setZero();
  interval_inputs = 0;
  const int64_t max_gap_ns = static_cast<int64_t>(std::llround(params.max_imu_gap_s * 1e9));
  // First sample after the state time.
  auto it = std::upper_bound(imu.begin(), imu.end(), x.t_ns,
                             [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  const ImuSample* prev = it == imu.begin() ? nullptr : &*(it - 1);
  if (prev == nullptr && it == imu.end()) return false;  // no IMU at all
  ImuInput u_last;
  bool have_input = false;
  for (; it != imu.end() && it->t_ns <= end_ns; ++it) {
    const ImuSample& a = prev != nullptr ? *prev : *it;
    if (it->t_ns - (prev != nullptr ? prev->t_ns : x.t_ns) > max_gap_ns) gap = true;
    u_last = midpoint_input(a, *it, normaliser);
    interval_acc_sum += u_last.acc_m_s2;
    interval_gyro_sum += u_last.gyro_rad_s;
    ++interval_inputs;
    have_input = true;
    trajectory.push(x, u_last);
    propagate_with_covariance(x, P, u_last, 1e-9 * double(it->t_ns - x.t_ns), params.imu_noise);
    x.t_ns = it->t_ns;
    prev = &*it;
  }
  if (x.t_ns < end_ns) {
    if (it != imu.end()) {
      // The interval straddling the scan end: same midpoint input the next scan will use.
      const ImuSample& a = prev != nullptr ? *prev : *it;
      if (it->t_ns - a.t_ns > max_gap_ns) gap = true;
      u_last = midpoint_input(a, *it, normaliser);
    } else {
      // IMU ends before the scan: hold the last input (FAST-LIO), flag a gap if too long.
      if (end_ns - prev->t_ns > max_gap_ns) gap = true;
      if (!have_input) u_last = midpoint_input(*prev, *prev, normaliser);
    }
    trajectory.push(x, u_last);
    propagate_with_covariance(x, P, u_last, 1e-9 * double(end_ns - x.t_ns), params.imu_noise);
    x.t_ns = end_ns;
  }
  // Keep the last sample at or before the new state time as the next interval's head.
  auto head = std::upper_bound(imu.begin(), imu.end(), x.t_ns,
                               [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  if (head != imu.begin()) imu.erase(imu.begin(), head - 1);
  return true;
}

void Estimator::Impl::transform_down(const NavState& s) {
  const std::span<const Eigen::Vector3f> pts = chosen();
  down_world.resize(pts.size());
  const Eigen::Matrix3d R_w_l = s.R_w_i * s.R_i_l;
  const Eigen::Vector3d t_w_l = s.R_w_i * s.t_i_l + s.p_w_i;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    down_world[i] = (R_w_l * pts[i].cast<double>() + t_w_l).cast<float>();
  }
}

// The budget picks from `down` at the prior pose; without one, every point is chosen.
void Estimator::Impl::choose_points(int64_t t_ns, ScanResult& out) {
  const bool warming_up = seconds_since_map(t_ns) < params.point_budget_warmup_s;
  // Online extrinsic estimation sees the lever arm through every point's small rotation
  // residuals: the surplus is information there, so the budget applies to a fixed mount only.
  const bool calibrating = params.extrinsic.estimate_online;
  budget_applied = params.max_registration_points > 0 && !warming_up && !calibrating;
  if (budget_applied) {
    const Eigen::Matrix3d R_w_l = x.R_w_i * x.R_i_l;
    const Eigen::Vector3d t_w_l = x.R_w_i * x.t_i_l + x.p_w_i;
    budget.select(down, R_w_l, t_w_l, surfaces, weak_axis, params.max_registration_points,
                  kFacingCos, budgeted_index);
    budgeted.resize(budgeted_index.size());
    for (std::size_t i = 0; i < budgeted_index.size(); ++i) budgeted[i] = down[budgeted_index[i]];
  }
  out.registration_points = static_cast<int>(chosen().size());
}

// What this scan's registration found about the surfaces, at the posterior (down_world).
void Estimator::Impl::remember_surfaces() {
  if (params.max_registration_points <= 0) return;
  surfaces.begin_scan(weak_axis);
  const RegistrationWorkspace& ws = registration;
  for (std::size_t i = 0; i < down_world.size(); ++i) {
    if (ws.plane_ok[i] != 0) {
      surfaces.remember_plane(down_world[i], ws.planes[i].n);
    } else {
      surfaces.remember_no_plane(down_world[i]);
    }
  }
}

void Estimator::Impl::register_points(ScanResult& out) const {
  out.registered_points_w.resize(deskewed.size());
  const Eigen::Matrix3d R_w_l = x.R_w_i * x.R_i_l;
  const Eigen::Vector3d t_w_l = x.R_w_i * x.t_i_l + x.p_w_i;
  for (std::size_t i = 0; i < deskewed.size(); ++i) {
    out.registered_points_w[i] = (R_w_l * deskewed[i].cast<double>() + t_w_l).cast<float>();
  }
}

void Estimator::Impl::update(ScanResult& out) {
  const RegistrationOutcome r = register_scan(params, tree, chosen(), x, P, registration);
  if (r.updated) weak_axis = r.weak_axis_position;
  out.iterations = r.iterations;
  out.converged = r.converged;
  out.effective_points = r.effective_points;
  out.min_eig_position = r.min_eig_position;
  out.min_eig_rotation = r.min_eig_rotation;
  out.weak_axis_position = r.weak_axis_position;
  out.weak_axis_information = r.weak_axis_information;
  out.weak_axis_facing_points = r.weak_axis_facing_points;
  if (!r.updated) {
    out.status = ScanStatus::kNoEffectivePoints;
    return;
  }
  const bool weak = r.weak_axis_information < params.degeneracy_min_facing_information ||
                    r.min_eig_position < params.degeneracy_min_eig_position ||
                    r.min_eig_rotation < params.degeneracy_min_eig_rotation;
  out.status = degeneracy.update(weak) ? ScanStatus::kDegraded : ScanStatus::kOk;
}

void Estimator::Impl::insert_into_map(int64_t t_ns) {
  transform_down(x);
  const bool initial_phase = seconds_since_map(t_ns) < params.init_insert_time_s;
  insertion_planes.clear();
  if (params.skip_represented_surface) {
    insertion_planes.resize(down_world.size());
    for (std::size_t i = 0; i < down_world.size(); ++i) {
      if (registration.plane_ok[i] == 0) continue;
      insertion_planes[i].n = registration.planes[i].n.cast<float>();
      insertion_planes[i].d = static_cast<float>(registration.planes[i].d);
    }
  }
  map::plan_map_insertion(
      down_world,
      std::span<const map::KnnResult>(registration.neighbours.data(), down_world.size()), insertion,
      initial_phase, plan, insertion_planes);
  map::apply_map_insertion(tree, plan);
}

void Estimator::Impl::process(const LidarScan& scan, ScanResult& out) {
  const Stamp t_start = Stamp::now();
  out.status = ScanStatus::kInitialising;
  out.timings = {};
  out.cpu_timings = {};
  out.input_points = out.downsampled_points = out.effective_points = out.iterations = 0;
  out.registration_points = 0;
  out.converged = false;
  out.standstill = false;
  out.min_eig_position = out.min_eig_rotation = out.weak_axis_information = 0.0;
  out.weak_axis_facing_points = 0;
  out.weak_axis_position.setZero();
  out.registered_points_w.clear();
  ++counters.scans_processed;
  auto finish = [&] {
    out.state = x;
    out.covariance = P;
    out.map_points = tree.size();
    add_stage(out, &ScanTimings::total_us, t_start, Stamp::now());
  };
  if (!initialised) {
    try_init(scan, out);
    finish();
    return;
  }
  if (scan.end_ns <= x.t_ns) {
    out.status = ScanStatus::kStaleScan;
    finish();
    return;
  }
  bool gap = false;
  if (!propagate_to(scan.end_ns, gap)) {
    out.status = ScanStatus::kImuGap;
    finish();
    return;
  }
  if (gap) {
    standstill.observe_gap();
  } else if (interval_inputs > 0) {
    standstill.observe_interval(interval_acc_sum / interval_inputs,
                                interval_gyro_sum / interval_inputs);
  }
  const Stamp t_prop = Stamp::now();
  add_stage(out, &ScanTimings::propagate_us, t_start, t_prop);

  counters.points_dropped_invalid += deskew_to_end(scan.points, trajectory, x, deskewed);
  const Stamp t_deskew = Stamp::now();
  add_stage(out, &ScanTimings::deskew_us, t_prop, t_deskew);
  voxel.apply(deskewed, params.filter_size_surf_m, down, params.scan_voxel);
  out.input_points = static_cast<int>(deskewed.size());
  out.downsampled_points = static_cast<int>(down.size());
  const Stamp t_down = Stamp::now();
  add_stage(out, &ScanTimings::downsample_us, t_deskew, t_down);

  if (gap) {
    out.status = ScanStatus::kImuGap;  // deskew unreliable: no update, no insertion
  } else if (static_cast<int>(down.size()) < params.num_neighbors + 1) {
    out.status = ScanStatus::kTooFewPoints;
  } else if (!map_built) {
    budget_applied = false;  // the first map takes every point
    out.registration_points = static_cast<int>(down.size());
    transform_down(x);
    tree.build(down_world);
    const Eigen::Vector3d p_w_l = x.p_w_i + x.R_w_i * x.t_i_l;
    (void)local_map.update(p_w_l);
    map_built = true;
    map_built_t_ns = scan.end_ns;
    out.status = ScanStatus::kMapInitialised;
    add_stage(out, &ScanTimings::map_us, t_down, Stamp::now());
  } else {
    // Move the local cube with the predicted LiDAR position (FAST-LIO does this before the
    // update), then register, then insert.
    const map::LocalMapUpdate lm = local_map.update(x.p_w_i + x.R_w_i * x.t_i_l);
    if (lm.status == map::LocalMapUpdate::Status::kMoved) {
      for (const Eigen::AlignedBox3f& box : lm.boxes_to_delete) tree.delete_box(box);
    }
    choose_points(scan.end_ns, out);
    if (standstill.holding()) {
      fuse_zero_velocity(x, P, params.init.standstill.velocity_sigma_m_s);
      out.standstill = true;
    }
    const Stamp t1 = Stamp::now();
    update(out);
    const Stamp t2 = Stamp::now();
    // FAST-LIO inserts even without effective points (else an unmapped region never heals).
    standstill.observe_position(x.p_w_i);
    insert_into_map(scan.end_ns);
    remember_surfaces();
    const Stamp t3 = Stamp::now();
    add_stage(out, &ScanTimings::map_us, t_down, t1);
    add_stage(out, &ScanTimings::update_us, t1, t2);
    add_stage(out, &ScanTimings::map_us, t2, t3);
  }
  register_points(out);
  finish();
}

Estimator::Estimator(const EstimatorParams& params) : impl_(std::make_unique<Impl>(params)) {}
Estimator::~Estimator() = default;
Estimator::Estimator(Estimator&&) noexcept = default;
Estimator& Estimator::operator=(Estimator&&) noexcept = default;

void Estimator::add_imu(const ImuSample& sample) {
  impl_->add_imu(sample);
}

ScanResult Estimator::process_scan(const LidarScan& scan) {
  ScanResult out;
  impl_->process(scan, out);
  return out;
}

void Estimator::process_scan(const LidarScan& scan, ScanResult& out) {
  impl_->process(scan, out);
}

bool Estimator::initialised() const {
  return impl_->initialised;
}
const NavState& Estimator::state() const {
  return impl_->x;
}
const StateMatrix& Estimator::covariance() const {
  return impl_->P;
}
const AccelNormaliser& Estimator::accel_normaliser() const {
  return impl_->normaliser;
}
const EstimatorParams& Estimator::params() const {
  return impl_->params;
}
EstimatorCounters Estimator::counters() const {
  return impl_->counters;
}
std::vector<Eigen::Vector3f> Estimator::map_points() const {
  return impl_->tree.flatten();
}
std::size_t Estimator::map_size() const {
  return impl_->tree.size();
}

void Estimator::reset() {
  const EstimatorParams p = impl_->params;
  const bool moved = impl_->standstill_retired || impl_->standstill.released();
  impl_ = std::make_unique<Impl>(p);
  impl_->standstill_retired = moved;
}

}  // namespace frlio::core
