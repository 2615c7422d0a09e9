// Mid-360 scan pattern and return model.
#include "sim/mid360.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace frlio::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Triangle wave in [0, 1] with period 1 in `cycles`.
double triangle(double cycles) {
  const double f = cycles - std::floor(cycles);
  return f < 0.5 ? 2.0 * f : 2.0 - 2.0 * f;
}

}  // namespace

int64_t Mid360Config::slot_period_ns() const {
  return static_cast<int64_t>(std::llround(1e9 / points_per_second));
}

void Mid360Config::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("Mid360Config: " + what); };
  if (!(points_per_second >= 1000.0 && points_per_second <= 2e6)) {
    fail("points_per_second must be in [1e3, 2e6]");
  }
  if (!(elevation_min_deg < elevation_max_deg) || elevation_min_deg < -90 ||
      elevation_max_deg > 90) {
    fail("elevation_min_deg < elevation_max_deg within [-90, 90] required");
  }
  if (!(min_range_m > 0 && min_range_m < max_range_m && max_range_m <= max_range_bright_m)) {
    fail("0 < min_range_m < max_range_m <= max_range_bright_m required");
  }
  if (!(range_noise_sigma_m >= 0 && range_noise_sigma_m < 1)) fail("range_noise_sigma_m in [0, 1)");
  if (!(max_incidence_deg > 0 && max_incidence_deg <= 90)) fail("max_incidence_deg in (0, 90]");
  if (!(azimuth_rate_hz > 0)) fail("azimuth_rate_hz must be > 0");
  if (!t_i_l_m.allFinite()) fail("t_i_l_m must be finite");
  if (!((R_i_l.transpose() * R_i_l - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
        R_i_l.determinant() > 0)) {
    fail("R_i_l must be a rotation matrix");
  }
}

Eigen::Vector3d mid360_direction(const Mid360Config& c, int64_t slot, uint8_t& line) {
  line = static_cast<uint8_t>(slot % 4);
  // Exact slot time in seconds; the integer part is split off first to keep phases accurate.
  const int64_t period = c.slot_period_ns();
  const int64_t t_ns = slot * period;
  const double t_s =
      static_cast<double>(t_ns / 1'000'000'000) + static_cast<double>(t_ns % 1'000'000'000) * 1e-9;
  const double az_cycles = c.azimuth_rate_hz * t_s + 0.25 * line;
  const double az = 2.0 * std::numbers::pi * (az_cycles - std::floor(az_cycles));
  // Each head starts its elevation sweep at a different phase (0.13, 0.38, 0.63, 0.88).
  const double el_cycles = c.elevation_rate_hz[line] * t_s + 0.13 + 0.25 * line;
  const double el =
      (c.elevation_min_deg + (c.elevation_max_deg - c.elevation_min_deg) * triangle(el_cycles)) *
      kDeg;
  const double ce = std::cos(el);
  return {ce * std::cos(az), ce * std::sin(az), std::sin(el)};
}

double mid360_max_range(const Mid360Config& c, double rho) {
  if (rho >= c.bright_reflectivity) return c.max_range_bright_m;
  if (rho >= 10.0) return c.max_range_m;
  return c.max_range_m * std::sqrt(std::max(rho, 0.0) / 10.0);
}

Mid360::Mid360(Mid360Config config, const Scene& scene, const Trajectory& trajectory,
               int64_t start_ns, bool noise, uint64_t seed)
    : config_(std::move(config)),
      scene_(scene),
      trajectory_(trajectory),
      start_ns_(start_ns),
      period_ns_(config_.slot_period_ns()),
      noise_(noise),
      rng_(seed, "mid360.range") {
  config_.validate();
}

int64_t Mid360::slot_at_or_after(int64_t t_rel_ns) const {
  if (t_rel_ns <= 0) return -((-t_rel_ns) / period_ns_);
  return (t_rel_ns + period_ns_ - 1) / period_ns_;
}

void Mid360::generate(int64_t slot_begin, int64_t slot_end, int64_t stamp_offset_ns,
                      std::vector<core::LidarPoint>& out) {
  const double cos_max_incidence = std::cos(config_.max_incidence_deg * kDeg);
  Eigen::Matrix3d R_w_i;
  Eigen::Vector3d p_w_i;
  for (int64_t slot = slot_begin; slot < slot_end; ++slot) {
    uint8_t line;
    const Eigen::Vector3d dir_l = mid360_direction(config_, slot, line);
    const int64_t t_rel_ns = slot * period_ns_;
    // The ray leaves from the LiDAR pose at this slot's own capture time (motion distortion).
    trajectory_.pose(static_cast<double>(t_rel_ns) * 1e-9, R_w_i, p_w_i);
    const Eigen::Vector3d origin_w = R_w_i * config_.t_i_l_m + p_w_i;
    const Eigen::Vector3d dir_w = R_w_i * (config_.R_i_l * dir_l);
    const RayHit hit = scene_.cast(origin_w, dir_w, 1e-6);
    if (!hit.hit) continue;
    const double cos_inc = -hit.normal_w.dot(dir_w);
    if (cos_inc < cos_max_incidence) continue;  // grazing: no usable echo
    // Diffuse targets return less light at oblique incidence; retro-reflectors keep their code.
    const double apparent = hit.reflectivity > 150 ? hit.reflectivity : hit.reflectivity * cos_inc;
    if (hit.range_m < config_.min_range_m || hit.range_m > mid360_max_range(config_, apparent)) {
      continue;
    }
    double range = hit.range_m;
    if (noise_ && config_.range_noise_sigma_m > 0) {
      range += config_.range_noise_sigma_m * rng_.gaussian();
    }
    core::LidarPoint p;
    p.x_m = static_cast<float>(range * dir_l.x());
    p.y_m = static_cast<float>(range * dir_l.y());
    p.z_m = static_cast<float>(range * dir_l.z());
    p.intensity = static_cast<float>(std::clamp(std::round(apparent), 0.0, 255.0));
    p.t_ns = start_ns_ + t_rel_ns + stamp_offset_ns;
    p.line = line;
    p.tag = 0;  // single (first) return, high confidence
    out.push_back(p);
  }
}

}  // namespace frlio::sim
