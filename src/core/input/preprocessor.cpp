// Preprocessor stages, in order: invalid → line/tag (Livox) → duplicate → decimation → blind →
// voxel.
#include "core/input/preprocessor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace frlio::core {

Preprocessor::Preprocessor(const PreprocessParams& params) : params_(params) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("Preprocessor: ") + what);
  };
  require(params.scan_line >= 1, "scan_line must be >= 1");
  require(params.blind_m >= 0.0 && std::isfinite(params.blind_m), "blind_m must be >= 0");
  require(params.point_filter_num >= 1, "point_filter_num must be >= 1");
  require(params.voxel_size_m >= 0.0 && std::isfinite(params.voxel_size_m),
          "voxel_size_m must be >= 0");
  require(params.max_abs_coord_m > 0.0, "max_abs_coord_m must be > 0");
}

PreprocessStats Preprocessor::process(const LidarScan& in, LidarScan& out) const {
  if (&in == &out) throw std::invalid_argument("Preprocessor::process: in and out alias");
  PreprocessStats st;
  st.input = static_cast<int64_t>(in.points.size());
  out.points.clear();
  out.points.reserve(in.points.size() / static_cast<size_t>(params_.point_filter_num) + 1);
  // One pass: the time extent of all input points and the output's sortedness come with the
  // filter instead of separate sweeps.
  int64_t t_min = std::numeric_limits<int64_t>::max();
  int64_t t_max = std::numeric_limits<int64_t>::min();
  bool sorted = true;

  const bool livox = params_.lidar_type == LidarType::kLivox;
  const double blind2 = params_.blind_m * params_.blind_m;
  const auto lim = static_cast<float>(params_.max_abs_coord_m);
  const LidarPoint* previous = nullptr;  // previous input point (any validity): duplicate test
  int64_t valid = 0;                     // points past line/tag, for decimation
  for (const LidarPoint& p : in.points) {
    t_min = std::min(t_min, p.t_ns);
    t_max = std::max(t_max, p.t_ns);
    const LidarPoint* before = previous;
    previous = &p;
    if (!(std::abs(p.x_m) <= lim && std::abs(p.y_m) <= lim && std::abs(p.z_m) <= lim)) {
      ++st.invalid;  // NaN compares false, so it lands here too
      continue;
    }
    if (livox && (p.line >= params_.scan_line || !livox_tag_ok(p.tag))) {
      ++st.line_tag;
      continue;
    }
    if (before != nullptr && before->x_m == p.x_m && before->y_m == p.y_m && before->z_m == p.z_m) {
      ++st.duplicate;
      continue;
    }
    // Keep the 1st, (n+1)th, ... valid point (FAST-LIO keeps the n-th and always drops point 0).
    if (valid++ % params_.point_filter_num != 0) {
      ++st.decimated;
      continue;
    }
    const double r2 = static_cast<double>(p.x_m) * p.x_m + static_cast<double>(p.y_m) * p.y_m +
                      static_cast<double>(p.z_m) * p.z_m;
    if (r2 <= blind2) {
      ++st.blind;
      continue;
    }
    sorted = sorted && (out.points.empty() || out.points.back().t_ns <= p.t_ns);
    out.points.push_back(p);
  }
  out.start_ns = in.points.empty() ? in.start_ns : t_min;
  out.end_ns = in.points.empty() ? in.end_ns : t_max;
  if (!sorted) {
    std::stable_sort(out.points.begin(), out.points.end(),
                     [](const LidarPoint& a, const LidarPoint& b) { return a.t_ns < b.t_ns; });
  }
  if (params_.voxel_size_m > 0.0 && !out.points.empty()) {
    const auto before_voxel = static_cast<int64_t>(out.points.size());
    out.points = voxel_downsample(out.points, params_.voxel_size_m, params_.voxel_mode);
    st.voxel = before_voxel - static_cast<int64_t>(out.points.size());
  }
  st.output = static_cast<int64_t>(out.points.size());
  return st;
}

}  // namespace frlio::core
