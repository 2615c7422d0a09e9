// Savitzky–Golay derivative by local least squares on the sample times (see savitzky_golay.hpp).
#include "eval/savitzky_golay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace frlio::eval {

void SavitzkyGolayOptions::validate() const {
  if (window < 3 || window % 2 == 0)
    throw std::invalid_argument("savgol.window must be odd and >= 3");
  if (order < 1 || order >= window)
    throw std::invalid_argument("savgol.order must be in [1, window)");
  if (max_gap_ns <= 0) throw std::invalid_argument("savgol.max_gap_ns must be > 0");
}

std::vector<Eigen::Vector3d> savgol_derivative(std::span<const int64_t> t_ns,
                                               std::span<const Eigen::Vector3d> x,
                                               const SavitzkyGolayOptions& options) {
  options.validate();
  if (t_ns.size() != x.size()) throw std::invalid_argument("savgol_derivative: sizes differ");
  for (size_t k = 1; k < t_ns.size(); ++k) {
    if (t_ns[k] <= t_ns[k - 1]) {
      throw std::invalid_argument("savgol_derivative: times not increasing at index " +
                                  std::to_string(k));
    }
  }
  const size_t n = t_ns.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> out(n, Eigen::Vector3d::Constant(nan));
  const size_t order = static_cast<size_t>(options.order);
  if (n < order + 1) return out;
  const size_t w = std::min(static_cast<size_t>(options.window), n);
  const size_t half = w / 2;
  // big_gap_before[k]: number of spacings > max_gap among the first k spacings (prefix count).
  std::vector<size_t> gaps(n, 0);
  for (size_t k = 1; k < n; ++k)
    gaps[k] = gaps[k - 1] + (t_ns[k] - t_ns[k - 1] > options.max_gap_ns);
  const size_t m = order + 1;
  Eigen::MatrixXd AtA(m, m);
  Eigen::MatrixXd AtX(m, 3);
  Eigen::VectorXd powers(m);
  for (size_t k = 0; k < n; ++k) {
    const size_t first = std::min(k >= half ? k - half : 0, n - w);
    const size_t last = first + w - 1;
    if (gaps[last] - gaps[first] > 0) continue;
    // τ = (t − t_k)/scale keeps the normal equations well conditioned.
    const double scale = std::max(1e-9, 0.5 * static_cast<double>(t_ns[last] - t_ns[first]) * 1e-9);
    AtA.setZero();
    AtX.setZero();
    for (size_t j = first; j <= last; ++j) {
      const double tau = static_cast<double>(t_ns[j] - t_ns[k]) * 1e-9 / scale;
      powers(0) = 1.0;
      for (size_t p = 1; p < m; ++p) powers(p) = powers(p - 1) * tau;
      AtA.noalias() += powers * powers.transpose();
      AtX.noalias() += powers * x[j].transpose();
    }
    const Eigen::MatrixXd coeffs = AtA.ldlt().solve(AtX);
    // d/dt of Σ c_p τ^p at τ = 0 is c_1 / scale.
    out[k] = coeffs.row(1).transpose() / scale;
  }
  return out;
}

}  // namespace frlio::eval
