// Flight generation: steps of 10 ms producing IMU samples, LiDAR messages and mocap poses.
#include "sim/flight.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/trajectories.hpp"

namespace frlio::sim {
namespace {

constexpr int64_t kStepNs = 10'000'000;  // 10 ms: the 100 Hz packet period

Eigen::Isometry3d make_iso(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

int64_t seconds_to_ns(double s) {
  return std::llround(s * 1e9);
}

}  // namespace

void FlightConfig::make_ideal() {
  lidar_noise = false;
  imu.noise = false;
  imu.jitter_sigma_s = 0.0;  // not applied without noise either; sim_info.yaml then says so
  imu.vibration = false;
  mocap.noise = false;
}

void FlightConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("FlightConfig: " + what); };
  if (!(duration_s > 0 && duration_s <= 3600)) fail("duration_s must be in (0, 3600]");
  const double ticks = 100.0 / lidar_message_rate_hz;
  if (!(lidar_message_rate_hz > 0 && lidar_message_rate_hz <= 100) ||
      std::abs(ticks - std::round(ticks)) > 1e-9) {
    fail("lidar_message_rate_hz must be 100 Hz / n (100, 50, 20, 10, ...)");
  }
  if (!(mocap.rate_hz > 0 && mocap.rate_hz <= 1000)) fail("mocap.rate_hz must be in (0, 1000]");
  if (!(mocap.position_sigma_m >= 0 && mocap.rotation_sigma_rad >= 0)) fail("mocap sigmas >= 0");
  lidar.validate();
  imu.validate();
  faults.validate();
  (void)make_scene(scene);  // throws for unknown names
}

GroundTruth::GroundTruth(std::shared_ptr<const SceneSpec> scene,
                         std::shared_ptr<const Trajectory> trajectory, int64_t start_ns,
                         Eigen::Isometry3d T_i_l, Eigen::Isometry3d T_i_m)
    : scene_(std::move(scene)),
      trajectory_(std::move(trajectory)),
      start_ns_(start_ns),
      T_i_l_(T_i_l),
      T_i_m_(T_i_m) {}

TruthState GroundTruth::at(int64_t t_ns) const {
  return trajectory_->state(static_cast<double>(t_ns - start_ns_) * 1e-9);
}

Eigen::Isometry3d GroundTruth::T_w_i(int64_t t_ns) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  trajectory_->pose(static_cast<double>(t_ns - start_ns_) * 1e-9, R, p);
  return make_iso(R, p);
}

int64_t GroundTruth::static_until_ns() const {
  return start_ns_ + seconds_to_ns(trajectory_->static_until_s());
}

struct FlightGenerator::Impl {
  FlightConfig config;
  std::shared_ptr<const SceneSpec> spec;
  std::shared_ptr<const Trajectory> trajectory;
  GroundTruth truth;
  Mid360 lidar;
  ImuModel imu;
  RandomStream mocap_rng, delay_rng;
  FaultStream<core::ImuSample> imu_faults;
  FaultStream<LidarMessage> lidar_faults;
  int64_t step = 0, total_steps = 0, ticks_per_lidar = 1;
  int64_t imu_k = 0, mocap_k = 0;
  int64_t duration_ns = 0, lidar_offset_ns = 0;

  explicit Impl(const FlightConfig& c)
      : config(c),
        spec(std::make_shared<const SceneSpec>(make_scene(c.scene))),
        trajectory(std::make_shared<const Trajectory>(
            make_trajectory(c.trajectory, spec->volume, c.duration_s))),
        truth(spec, trajectory, c.start_time_ns, make_iso(c.lidar.R_i_l, c.lidar.t_i_l_m),
              make_iso(Eigen::Matrix3d::Identity(), c.mocap.t_i_m_m)),
        lidar(c.lidar, spec->scene, *trajectory, c.start_time_ns, c.lidar_noise, c.seed),
        imu(c.imu, *trajectory, c.start_time_ns, c.seed),
        mocap_rng(c.seed, "mocap.noise"),
        delay_rng(c.seed, "transport.delay"),
        imu_faults(c.faults.duplicate_probability, c.faults.reorder_probability, c.seed, "imu"),
        lidar_faults(c.faults.duplicate_probability, c.faults.reorder_probability, c.seed,
                     "lidar") {
    duration_ns = seconds_to_ns(c.duration_s);
    total_steps = (duration_ns + kStepNs - 1) / kStepNs;
    ticks_per_lidar = std::llround(100.0 / c.lidar_message_rate_hz);
    lidar_offset_ns = seconds_to_ns(c.faults.lidar_clock_offset_s);
  }

  double rel_s(int64_t t_ns) const {
    return static_cast<double>(t_ns - config.start_time_ns) * 1e-9;
  }

  bool in_any(const std::vector<TimeWindow>& ws, int64_t t_ns) const {
    for (const auto& w : ws) {
      if (w.contains(rel_s(t_ns))) return true;
    }
    return false;
  }

  void imu_step(int64_t end_rel_ns, SimStep& out) {
    const int64_t period = config.imu.period_ns();
    while (imu_k * period < end_rel_ns && imu_k * period < duration_ns) {
      core::ImuSample s = imu.sample(imu_k++);
      if (in_any(config.faults.imu_gaps, s.t_ns)) continue;
      const int64_t rx = s.t_ns + 300'000 + static_cast<int64_t>(200'000 * delay_rng.uniform());
      imu_faults.push(std::move(s), rx, out.imu);
    }
  }

  void mocap_step(int64_t end_rel_ns, SimStep& out) {
    const int64_t period = std::llround(1e9 / config.mocap.rate_hz);
    while (mocap_k * period < end_rel_ns && mocap_k * period < duration_ns) {
      const int64_t t_ns = config.start_time_ns + mocap_k * period;
      ++mocap_k;
      const Eigen::Isometry3d T_w_m = truth.T_w_i(t_ns) * truth.T_i_m();
      MocapSample m;
      m.t_ns = t_ns;
      m.p_w_m = T_w_m.translation();
      Eigen::Quaterniond q(T_w_m.linear());
      if (config.mocap.noise) {
        const Eigen::Vector3d dp(mocap_rng.gaussian(), mocap_rng.gaussian(), mocap_rng.gaussian());
        const Eigen::Vector3d dr(mocap_rng.gaussian(), mocap_rng.gaussian(), mocap_rng.gaussian());
        m.p_w_m += config.mocap.position_sigma_m * dp;
        const Eigen::Vector3d rot = config.mocap.rotation_sigma_rad * dr;
        if (rot.norm() > 0)
          q = q * Eigen::Quaterniond(Eigen::AngleAxisd(rot.norm(), rot.normalized()));
      }
      m.q_w_m = q.normalized();
      out.mocap.push_back(
          {m, t_ns + 2'000'000 + static_cast<int64_t>(1'000'000 * delay_rng.uniform())});
    }
  }

  void lidar_step(SimStep& out) {
    if ((step + 1) % ticks_per_lidar != 0) return;
    const int64_t w_start_rel = (step + 1 - ticks_per_lidar) * kStepNs;
    const int64_t w_end_rel = (step + 1) * kStepNs;
    if (w_end_rel > duration_ns) return;  // only whole windows
    LidarMessage msg;
    msg.window = {config.start_time_ns + w_start_rel, config.start_time_ns + w_end_rel};
    msg.packet.stamp_ns = msg.window.start_ns + lidar_offset_ns;  // timebase = first slot time
    lidar.generate(lidar.slot_at_or_after(w_start_rel), lidar.slot_at_or_after(w_end_rel),
                   lidar_offset_ns, msg.packet.points);
    if (in_any(config.faults.lidar_dropouts, msg.packet.stamp_ns)) return;
    // The driver publishes once the window is complete.
    const int64_t rx =
        msg.window.end_ns + 800'000 + static_cast<int64_t>(400'000 * delay_rng.uniform());
    lidar_faults.push(std::move(msg), rx, out.lidar);
  }
};

FlightGenerator::FlightGenerator(const FlightConfig& config) {
  config.validate();
  impl_ = std::make_unique<Impl>(config);
}

FlightGenerator::~FlightGenerator() = default;

bool FlightGenerator::next(SimStep& step) {
  step.imu.clear();
  step.lidar.clear();
  step.mocap.clear();
  Impl& m = *impl_;
  if (m.step >= m.total_steps) return false;
  step.step_start_ns = m.config.start_time_ns + m.step * kStepNs;
  const int64_t end_rel = (m.step + 1) * kStepNs;
  m.imu_step(end_rel, step);
  m.mocap_step(end_rel, step);
  m.lidar_step(step);
  ++m.step;
  if (m.step == m.total_steps) {
    m.imu_faults.flush(step.imu);
    m.lidar_faults.flush(step.lidar);
  }
  return true;
}

double FlightGenerator::progress() const {
  return impl_->total_steps == 0
             ? 1.0
             : static_cast<double>(impl_->step) / static_cast<double>(impl_->total_steps);
}

const GroundTruth& FlightGenerator::truth() const {
  return impl_->truth;
}
const FlightConfig& FlightGenerator::config() const {
  return impl_->config;
}

SimulatedFlight simulate(const FlightConfig& config, const std::function<void(double)>& progress) {
  FlightGenerator gen(config);
  SimulatedFlight f;
  f.config = config;
  f.truth = std::make_shared<const GroundTruth>(gen.truth());
  SimStep step;
  int64_t n = 0;
  while (gen.next(step)) {
    for (auto& r : step.imu) {
      f.imu.push_back(r.msg);
      f.imu_receive_ns.push_back(r.receive_ns);
    }
    for (auto& r : step.lidar) {
      f.lidar.push_back(std::move(r.msg.packet));
      f.lidar_windows.push_back(r.msg.window);
      f.lidar_receive_ns.push_back(r.receive_ns);
    }
    for (auto& r : step.mocap) {
      f.mocap.push_back(r.msg);
      f.mocap_receive_ns.push_back(r.receive_ns);
    }
    if (progress && ++n % 100 == 0) progress(gen.progress());
  }
  if (progress) progress(1.0);
  return f;
}

}  // namespace frlio::sim
