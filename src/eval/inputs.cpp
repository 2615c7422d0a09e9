// Loading TUM and CSV inputs; bags are delegated to inputs_bag.cpp when the build has them.
#include "eval/inputs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "io/files/csv.hpp"
#include "io/files/tum.hpp"

namespace frlio::eval {

// Implemented in inputs_bag.cpp (or as "not supported" stubs when the build lacks bag support).
Estimate load_estimate_from_bag(const EstimateSource& source);
std::vector<PoseSample> load_poses_from_bag(const std::string& path, const std::string& topic);

namespace {

std::optional<std::vector<int64_t>> time_column(const io::CsvTable& table, const std::string& path,
                                                const std::vector<std::string>& seconds_names,
                                                const std::vector<std::string>& ns_names) {
  for (const auto& name : ns_names) {
    if (const auto c = table.find(name)) {
      std::vector<int64_t> out;
      for (double v : table.data[*c]) out.push_back(std::isfinite(v) ? std::llround(v) : 0);
      return out;
    }
  }
  for (const auto& name : seconds_names) {
    if (const auto c = table.find(name)) {
      std::vector<int64_t> out;
      for (double v : table.data[*c]) out.push_back(std::isfinite(v) ? std::llround(v * 1e9) : 0);
      return out;
    }
  }
  return std::nullopt;
}

// First alias triplet whose three columns all exist.
std::optional<std::array<size_t, 3>> vector_columns(
    const io::CsvTable& table, const std::vector<std::array<const char*, 3>>& aliases) {
  for (const auto& names : aliases) {
    const auto a = table.find(names[0]), b = table.find(names[1]), c = table.find(names[2]);
    if (a && b && c) return std::array<size_t, 3>{*a, *b, *c};
  }
  return std::nullopt;
}

Eigen::Vector3d row_vector(const io::CsvTable& table, const std::array<size_t, 3>& cols, size_t r) {
  return {table.data[cols[0]][r], table.data[cols[1]][r], table.data[cols[2]][r]};
}

std::string columns_of(const io::CsvTable& table) {
  std::string s;
  for (const auto& c : table.columns) s += (s.empty() ? "" : ", ") + c;
  return s;
}

const std::vector<std::string> kTimeSeconds = {"t", "t_s", "time", "time_s", "stamp_s"};
const std::vector<std::string> kTimeNs = {"t_ns", "time_ns", "stamp_ns"};

}  // namespace

bool is_bag_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (std::filesystem::is_directory(p)) return true;
  const std::string ext = p.extension().string();
  return ext == ".db3" || ext == ".mcap" || ext == ".bag";
}

std::vector<PoseSample> load_tum_poses(const std::string& path) {
  const std::vector<io::TumPose> tum = io::read_tum(path);
  std::vector<PoseSample> poses;
  poses.reserve(tum.size());
  for (const auto& p : tum) poses.push_back({p.t_ns, p.p, p.q});
  return poses;
}

Estimate load_estimate(const EstimateSource& source) {
  Estimate est;
  if (is_bag_path(source.path)) {
    est = load_estimate_from_bag(source);
  } else {
    est.poses = load_tum_poses(source.path);
  }
  est.label = source.label;
  if (est.label.empty()) {
    est.label = std::filesystem::path(source.path).stem().string();
    if (!source.topic.empty()) est.label += ":" + source.topic;
  }
  if (!source.velocity_csv.empty()) load_estimate_velocity_csv(source.velocity_csv, est);
  return est;
}

GroundTruth load_ground_truth(const GroundTruthSource& source) {
  GroundTruth gt;
  if (is_bag_path(source.path)) {
    gt.poses = load_poses_from_bag(source.path, source.topic);
  } else {
    gt.poses = load_tum_poses(source.path);
  }
  if (!source.velocity_csv.empty()) gt.velocity = load_true_velocity_csv(source.velocity_csv);
  return gt;
}

std::vector<TrueVelocitySample> load_true_velocity_csv(const std::string& path) {
  const io::CsvTable table = io::read_csv(path);
  const auto t = time_column(table, path, kTimeSeconds, kTimeNs);
  if (!t)
    throw std::runtime_error(path +
                             ": no time column (t, t_s or t_ns); columns: " + columns_of(table));
  const auto v_b = vector_columns(table, {{"vx_b", "vy_b", "vz_b"},
                                          {"v_b_x", "v_b_y", "v_b_z"},
                                          {"vbx", "vby", "vbz"},
                                          {"v_bx", "v_by", "v_bz"},
                                          {"vx_body", "vy_body", "vz_body"},
                                          {"vx_i", "vy_i", "vz_i"},
                                          {"v_i_x", "v_i_y", "v_i_z"}});
  if (!v_b) {
    throw std::runtime_error(
        path + ": no body-velocity columns (vx_b vy_b vz_b); columns: " + columns_of(table));
  }
  const auto w_b = vector_columns(table, {{"wx_b", "wy_b", "wz_b"},
                                          {"w_b_x", "w_b_y", "w_b_z"},
                                          {"wx", "wy", "wz"},
                                          {"w_bx", "w_by", "w_bz"},
                                          {"omega_i_x", "omega_i_y", "omega_i_z"},
                                          {"wx_i", "wy_i", "wz_i"},
                                          {"w_i_x", "w_i_y", "w_i_z"}});
  const auto v_w = vector_columns(
      table, {{"vx_w", "vy_w", "vz_w"}, {"v_w_x", "v_w_y", "v_w_z"}, {"v_wx", "v_wy", "v_wz"}});
  std::vector<TrueVelocitySample> out;
  out.reserve(table.rows());
  for (size_t r = 0; r < table.rows(); ++r) {
    TrueVelocitySample s;
    s.t_ns = (*t)[r];
    s.v_b = row_vector(table, *v_b, r);
    if (w_b) s.w_b = row_vector(table, *w_b, r);
    if (v_w) s.v_w = row_vector(table, *v_w, r);
    if (!out.empty() && s.t_ns <= out.back().t_ns) {
      throw std::runtime_error(path + ": row " + std::to_string(r + 1) + ": time not increasing");
    }
    out.push_back(s);
  }
  return out;
}

void load_estimate_velocity_csv(const std::string& path, Estimate& est) {
  const io::CsvTable table = io::read_csv(path);
  const auto t = time_column(table, path, kTimeSeconds, kTimeNs);
  if (!t)
    throw std::runtime_error(path +
                             ": no time column (t, t_s or t_ns); columns: " + columns_of(table));
  const auto v = vector_columns(table, {{"vx", "vy", "vz"}, {"vx_b", "vy_b", "vz_b"}});
  if (!v)
    throw std::runtime_error(path +
                             ": no velocity columns (vx vy vz); columns: " + columns_of(table));
  const auto raw =
      vector_columns(table, {{"vx_raw", "vy_raw", "vz_raw"}, {"vx_b_raw", "vy_b_raw", "vz_b_raw"}});
  const auto recv = time_column(table, path, {"recv_t", "recv_t_s", "wall_t", "wall_t_s"},
                                {"recv_t_ns", "wall_t_ns"});
  const auto age = table.find("correction_age_s");
  est.velocity.clear();
  est.velocity_raw.clear();
  est.corrections.clear();
  for (size_t r = 0; r < table.rows(); ++r) {
    est.velocity.push_back({(*t)[r], row_vector(table, *v, r)});
    if (raw) est.velocity_raw.push_back({(*t)[r], row_vector(table, *raw, r)});
    if (age) {
      const double age_s = table.data[*age][r];
      // A non-finite age (no correction yet) names no anchor.
      if (std::isfinite(age_s))
        est.corrections.push_back({(*t)[r], (*t)[r] - std::llround(age_s * 1e9)});
    }
  }
  if (recv) est.receive_stamps_ns = *recv;
}

}  // namespace frlio::eval
