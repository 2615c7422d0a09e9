// Trajectory recipes. Motion is built in a pattern frame whose x is the longer horizontal axis of
// the flight volume; amplitudes are clamped to the volume's half extents.
#include "sim/trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace frlio::sim {
namespace {

using Env = ProfileTerm::Envelope;
constexpr double kPi = std::numbers::pi;

ProfileTerm constant(double value) {
  ProfileTerm t;
  t.wave = ProfileTerm::Wave::kConstant;
  t.amp = value;
  return t;
}

ProfileTerm sine(double amp, double omega, double phase, std::vector<Env> envelopes) {
  ProfileTerm t;
  t.wave = ProfileTerm::Wave::kSine;
  t.amp = amp;
  t.omega_rad_s = omega;
  t.phase_rad = phase;
  t.t_ref_s = kStaticDuration_s;
  t.envelopes = std::move(envelopes);
  return t;
}

// Sine whose phase speeds up from rest over the blend (time warp): |velocity| ≤ amp·omega.
ProfileTerm warped(double amp, double omega, double phase) {
  ProfileTerm t = sine(amp, omega, phase, {});
  t.warp_duration_s = kBlendDuration_s;
  return t;
}

ProfileTerm step(double amp, double t_start, double duration) {
  ProfileTerm t = constant(amp);
  t.envelopes = {Env{t_start, duration, true}};
  return t;
}

struct Builder {
  const FlightVolume& v;
  bool swap_xy;  // pattern x runs along world y
  std::array<Profile, 3> pos;
  Profile yaw;

  Builder(const FlightVolume& volume)
      : v(volume), swap_xy(volume.half_extent_m.y() > volume.half_extent_m.x()) {
    for (int k = 0; k < 3; ++k) pos[k].terms.push_back(constant(v.center_w[k]));
    if (swap_xy) yaw.terms.push_back(constant(kPi / 2));  // face along the long axis
  }
  double major() const { return swap_xy ? v.half_extent_m.y() : v.half_extent_m.x(); }
  double minor() const { return swap_xy ? v.half_extent_m.x() : v.half_extent_m.y(); }
  // Adds a term on pattern axis 0 (major), 1 (minor) or 2 (z).
  void add(int axis, ProfileTerm t) {
    int world = axis;
    if (axis == 0 && swap_xy) world = 1;
    if (axis == 1 && swap_xy) {
      world = 0;
      t.amp = -t.amp;  // keep the pattern frame right-handed
    }
    pos[world].terms.push_back(std::move(t));
  }
};

// Small wander shared by hover-like phases: incommensurate low frequencies. Started from rest by
// the time warp, or (env non-empty) faded in and out by amplitude envelopes.
void add_drift(Builder& b, const std::vector<Env>& env, double scale) {
  const double amp[4] = {0.08 * scale, 0.06 * scale, 0.04 * scale, 0.10 * scale};
  const double freq[4] = {0.13, 0.17, 0.23, 0.07};
  const double phase[4] = {0.0, 1.0, 2.0, 0.5};
  for (int k = 0; k < 4; ++k) {
    ProfileTerm t = env.empty() ? warped(amp[k], 2 * kPi * freq[k], phase[k])
                                : sine(amp[k], 2 * kPi * freq[k], phase[k], env);
    if (k < 3) {
      b.add(k, std::move(t));
    } else {
      b.yaw.terms.push_back(std::move(t));
    }
  }
}

}  // namespace

std::vector<std::string> trajectory_names() {
  return {"hover", "figure8", "yaw_sweep", "aggressive", "takeoff_land"};
}

Trajectory make_trajectory(const std::string& name, const FlightVolume& volume, double duration_s) {
  Builder b(volume);
  const double hz = volume.half_extent_m.z();
  if (name == "hover") {
    add_drift(b, {}, 1.0);
  } else if (name == "figure8") {
    // Lemniscate-like: peak speed ≈ sqrt((Aω)² + (2Bω)²) = 1.7 m/s with A = 2, B = 1, ω = 0.6.
    const double w = 0.6;
    b.add(0, warped(std::min(2.0, b.major()), w, 0.0));
    b.add(1, warped(std::min(1.0, b.minor()), 2 * w, 0.0));
    b.add(2, warped(std::min(0.25, hz), 0.5 * w, 0.0));
    b.yaw.terms.push_back(warped(0.5, 0.3, 0.0));
  } else if (name == "yaw_sweep") {
    // ψ = π sin(t'): up to ±180 °/s at the centre of each sweep.
    add_drift(b, {}, 0.5);
    b.yaw.terms.push_back(warped(kPi, 1.0, 0.0));
  } else if (name == "aggressive") {
    // 3 m/s through the centre, Aω² = 5.55 m/s² → ≈ 30° tilt at the ends.
    const double w = 1.85;
    const double a_major = std::min(3.0 / w, b.major());
    b.add(0, warped(a_major, w, 0.0));
    b.add(1, warped(std::min(0.25, b.minor()), 2 * w, 0.0));
    b.add(2, warped(std::min(0.2, hz), 0.5 * w, 0.3));
    b.yaw.terms.push_back(warped(0.3, 0.5, 0.0));
  } else if (name == "takeoff_land") {
    constexpr double kUp = 3.0, kDown = 3.5;
    const double t_up = kStaticDuration_s;
    const double t_down = std::max(t_up + kUp + 1.0, duration_s - kDown - 1.0);
    if (duration_s < t_down + kDown) {
      throw std::invalid_argument("takeoff_land needs a duration of at least " +
                                  std::to_string(t_down + kDown + 1.0) + " s");
    }
    const double climb = volume.center_w.z() - volume.ground_z_m;
    b.pos[2].terms.front() = constant(volume.ground_z_m);
    b.pos[2].terms.push_back(step(climb, t_up, kUp));
    b.pos[2].terms.push_back(step(-climb, t_down, kDown));
    // Hover wander only while airborne (on between climb end and descent start).
    std::vector<Env> airborne = {Env{t_up + kUp, 1.0, true}, Env{t_down - 1.0, 1.0, false}};
    add_drift(b, airborne, 1.0);
  } else {
    throw std::invalid_argument("unknown trajectory '" + name +
                                "' (hover | figure8 | yaw_sweep | aggressive | takeoff_land)");
  }
  return Trajectory(name, b.pos, b.yaw, kStaticDuration_s);
}

}  // namespace frlio::sim
