// Flat-output profiles (sums of enveloped sinusoids), their exact derivatives, and flatness.
#include "sim/trajectory.hpp"

#include <cmath>
#include <numbers>
#include <utility>

namespace frlio::sim {
namespace {

constexpr double kBinom[5][5] = {
    {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

// Leibniz rule up to order n.
Jet mul(const Jet& a, const Jet& b, int n) {
  Jet r{};
  for (int k = 0; k <= n; ++k) {
    double s = 0;
    for (int j = 0; j <= k; ++j) s += kBinom[k][j] * a[j] * b[k - j];
    r[k] = s;
  }
  return r;
}

// d/dt of v/|v| given v and dv/dt.
Eigen::Vector3d normalized_derivative(const Eigen::Vector3d& v, const Eigen::Vector3d& v_dot) {
  const double n = v.norm();
  const Eigen::Vector3d u = v / n;
  return (v_dot - u * u.dot(v_dot)) / n;
}

}  // namespace

Jet smoothstep_jet(double t_s, double t_start_s, double duration_s) {
  const double u = (t_s - t_start_s) / duration_s;
  if (u <= 0.0) return {0, 0, 0, 0, 0};
  if (u >= 1.0) return {1, 0, 0, 0, 0};
  // Coefficients of S(u) = sum c_k u^k, k = 5..9, and its derivatives by term-wise differentiation.
  constexpr double c[10] = {0, 0, 0, 0, 0, 126, -420, 540, -315, 70};
  Jet r{};
  double scale = 1.0;
  for (int d = 0; d <= 4; ++d) {
    double s = 0;  // Horner over the d-th derivative's coefficients c_k k!/(k-d)!
    for (int k = 9; k >= d; --k) {
      double coeff = c[k];
      for (int j = 0; j < d; ++j) coeff *= (k - j);
      s = s * u + coeff;
    }
    r[d] = s * scale;
    scale /= duration_s;
  }
  return r;
}

Jet time_warp_jet(double t_s, double t_start_s, double duration_s) {
  const double u = (t_s - t_start_s) / duration_s;
  if (u <= 0.0) return {0, 0, 0, 0, 0};
  if (u >= 1.0) return {t_s - t_start_s - 0.5 * duration_s, 1, 0, 0, 0};
  // ∫₀ᵘ S = Σ c_k u^(k+1)/(k+1) (times the duration); the derivatives are the smooth step's.
  constexpr double c[10] = {0, 0, 0, 0, 0, 126, -420, 540, -315, 70};
  double integral = 0;
  for (int k = 9; k >= 5; --k) integral = integral * u + c[k] / (k + 1);
  integral *= std::pow(u, 6);
  const Jet s = smoothstep_jet(t_s, t_start_s, duration_s);
  return {duration_s * integral, s[0], s[1], s[2], s[3]};
}

Jet Profile::eval(double t_s, int max_order) const {
  Jet total{};
  for (const auto& term : terms) {
    Jet w_jet{};
    if (term.wave == ProfileTerm::Wave::kConstant) {
      w_jet = {term.amp, 0, 0, 0, 0};
    } else {
      if (term.warp_duration_s > 0) {
        // sin(θ(t)) with θ = ω τ(t) + phase, by Faà di Bruno up to order 4.
        const Jet tau = time_warp_jet(t_s, term.t_ref_s, term.warp_duration_s);
        const double w = term.omega_rad_s;
        const double p1 = w * tau[1], p2 = w * tau[2], p3 = w * tau[3], p4 = w * tau[4];
        const double th = w * tau[0] + term.phase_rad;
        const double s = std::sin(th), c = std::cos(th);
        const double a = term.amp;
        w_jet = {a * s, a * c * p1, a * (-s * p1 * p1 + c * p2),
                 a * (-c * p1 * p1 * p1 - 3 * s * p1 * p2 + c * p3),
                 a * (s * p1 * p1 * p1 * p1 - 6 * c * p1 * p1 * p2 - 3 * s * p2 * p2 -
                      4 * s * p1 * p3 + c * p4)};
      } else {
        const double th = term.omega_rad_s * (t_s - term.t_ref_s) + term.phase_rad;
        const double s = std::sin(th), c = std::cos(th);
        // k-th derivative: amp ω^k sin(θ + kπ/2): s, c, -s, -c, s.
        const double sgn[5] = {s, c, -s, -c, s};
        double wk = term.amp;
        for (int k = 0; k <= max_order; ++k) {
          w_jet[k] = wk * sgn[k];
          wk *= term.omega_rad_s;
        }
      }
    }
    for (const auto& e : term.envelopes) {
      Jet env = smoothstep_jet(t_s, e.t_start_s, e.duration_s);
      if (!e.rising) {
        env[0] = 1.0 - env[0];
        for (int k = 1; k <= 4; ++k) env[k] = -env[k];
      }
      w_jet = mul(w_jet, env, max_order);
    }
    for (int k = 0; k <= max_order; ++k) total[k] += w_jet[k];
  }
  return total;
}

void flatness_attitude(const Eigen::Vector3d& a_w, const Eigen::Vector3d& jerk_w, double yaw,
                       double yaw_rate, Eigen::Matrix3d& R_w_i, Eigen::Matrix3d* R_dot) {
  const Eigen::Vector3d f = a_w + Eigen::Vector3d(0, 0, kGravity_m_s2);  // a_w − g_w
  const Eigen::Vector3d b3 = f.normalized();
  const Eigen::Vector3d xc(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d c = b3.cross(xc);
  const Eigen::Vector3d b2 = c.normalized();
  const Eigen::Vector3d b1 = b2.cross(b3);
  R_w_i.col(0) = b1;
  R_w_i.col(1) = b2;
  R_w_i.col(2) = b3;
  if (R_dot != nullptr) {
    const Eigen::Vector3d b3_dot = normalized_derivative(f, jerk_w);
    const Eigen::Vector3d xc_dot = yaw_rate * Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
    const Eigen::Vector3d c_dot = b3_dot.cross(xc) + b3.cross(xc_dot);
    const Eigen::Vector3d b2_dot = normalized_derivative(c, c_dot);
    R_dot->col(0) = b2_dot.cross(b3) + b2.cross(b3_dot);
    R_dot->col(1) = b2_dot;
    R_dot->col(2) = b3_dot;
  }
}

Trajectory::Trajectory(std::string name, std::array<Profile, 3> position, Profile yaw,
                       double static_until_s)
    : name_(std::move(name)),
      position_(std::move(position)),
      yaw_(std::move(yaw)),
      static_until_s_(static_until_s) {}

TruthState Trajectory::state(double t_s) const {
  TruthState s;
  s.t_s = t_s;
  for (int k = 0; k < 3; ++k) {
    const Jet j = position_[k].eval(t_s, 3);
    s.p_w_i[k] = j[0];
    s.v_w[k] = j[1];
    s.a_w[k] = j[2];
    s.jerk_w[k] = j[3];
  }
  const Jet y = yaw_.eval(t_s, 1);
  s.yaw_rad = y[0];
  s.yaw_rate_rad_s = y[1];
  Eigen::Matrix3d R_dot;
  flatness_attitude(s.a_w, s.jerk_w, s.yaw_rad, s.yaw_rate_rad_s, s.R_w_i, &R_dot);
  // Body rate: ω^ = R_w_iᵀ dR_w_i/dt (skew-symmetric up to round-off).
  const Eigen::Matrix3d W = s.R_w_i.transpose() * R_dot;
  s.omega_i = 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
  s.v_i = s.R_w_i.transpose() * s.v_w;
  return s;
}

void Trajectory::pose(double t_s, Eigen::Matrix3d& R_w_i, Eigen::Vector3d& p_w_i) const {
  Eigen::Vector3d a_w;
  for (int k = 0; k < 3; ++k) {
    const Jet j = position_[k].eval(t_s, 2);
    p_w_i[k] = j[0];
    a_w[k] = j[2];
  }
  flatness_attitude(a_w, Eigen::Vector3d::Zero(), yaw_.eval(t_s, 0)[0], 0.0, R_w_i, nullptr);
}

Eigen::Vector3d Trajectory::position_derivative(double t_s, int order) const {
  Eigen::Vector3d r;
  for (int k = 0; k < 3; ++k) r[k] = position_[k].eval(t_s, 4)[order];
  return r;
}

}  // namespace frlio::sim
