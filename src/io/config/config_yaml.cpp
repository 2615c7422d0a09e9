// YAML reading (yaml-cpp) and writing (plain text, shortest round-trip numbers) of FrlioConfig.
#include "io/config/config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <span>
#include <sstream>
#include <utility>

namespace frlio::io {
namespace {

constexpr double kNsPerMs = 1e6;

template <class E>
using EnumNames = std::span<const std::pair<const char*, E>>;

constexpr std::pair<const char*, core::LidarType> kLidarTypes[] = {
    {"livox", core::LidarType::kLivox},
    {"velodyne", core::LidarType::kVelodyne},
    {"ouster", core::LidarType::kOuster},
    {"generic", core::LidarType::kGeneric}};
constexpr std::pair<const char*, core::TimestampUnit> kTimestampUnits[] = {
    {"s", core::TimestampUnit::kSecond},
    {"ms", core::TimestampUnit::kMillisecond},
    {"us", core::TimestampUnit::kMicrosecond},
    {"ns", core::TimestampUnit::kNanosecond}};
constexpr std::pair<const char*, core::VoxelMode> kVoxelModes[] = {
    {"nearest", core::VoxelMode::kNearestToCentre}, {"centroid", core::VoxelMode::kCentroid}};
constexpr std::pair<const char*, core::AccelerationUnit> kAccUnits[] = {
    {"auto", core::AccelerationUnit::kAuto},
    {"g", core::AccelerationUnit::kG},
    {"m/s2", core::AccelerationUnit::kMetersPerSecond2}};
constexpr std::pair<const char*, core::AccumulationMode> kAccumulationModes[] = {
    {"auto", core::AccumulationMode::kAuto},
    {"window", core::AccumulationMode::kWindow},
    {"passthrough", core::AccumulationMode::kPassThrough}};
constexpr std::pair<const char*, PublishMode> kPublishModes[] = {
    {"imu_rate", PublishMode::kImuRate}, {"scan_rate", PublishMode::kScanRate}};
constexpr std::pair<const char*, PropagationMode> kPropagationModes[] = {
    {"single_step", PropagationMode::kSingleStep}, {"integrated", PropagationMode::kIntegrated}};
constexpr std::pair<const char*, flight::PoseFilterMode> kPoseFilterModes[] = {
    {"paper", flight::PoseFilterMode::kPaper}, {"predictive", flight::PoseFilterMode::kPredictive}};
constexpr std::pair<const char*, flight::PositionFilterMode> kPositionFilterModes[] = {
    {"raw", flight::PositionFilterMode::kRaw},
    {"predictive", flight::PositionFilterMode::kPredictive}};
constexpr std::pair<const char*, flight::VelocityFilterMode> kVelocityFilterModes[] = {
    {"paper", flight::VelocityFilterMode::kPaper},
    {"predictive", flight::VelocityFilterMode::kPredictive}};

template <class E>
std::string enum_name(EnumNames<E> names, E v) {
  for (const auto& [name, value] : names) {
    if (value == v) return name;
  }
  return "?";
}

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

/// Reads the keys of one YAML mapping into fields, collecting errors and unknown keys.
class SectionReader {
 public:
  SectionReader(const YAML::Node& node, std::string section, ConfigLoadResult& result)
      : node_(node), section_(std::move(section)), result_(result) {}

  [[nodiscard]] std::string path(const std::string& key) const {
    return section_.empty() ? key : section_ + "." + key;
  }

  /// The node of `key`, or an undefined node; marks the key as known.
  YAML::Node take(const std::string& key) {
    known_.insert(key);
    if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node();  // absent section: no keys
    const YAML::Node& map = node_;                                  // const lookup never inserts
    return map[key];
  }

  template <class T>
  void get(const std::string& key, T& out) {
    const YAML::Node n = take(key);
    if (!n.IsDefined() || n.IsNull()) return;
    if (!n.IsScalar()) return error(key, n, "expected a scalar");
    T v{};
    if (!YAML::convert<T>::decode(n, v))
      return error(key, n, "cannot read '" + n.Scalar() + "' as " + kind<T>());
    if constexpr (std::is_same_v<T, double>) {
      if (!std::isfinite(v)) return error(key, n, "must be finite, got '" + n.Scalar() + "'");
    }
    out = v;
  }

  /// A duration given in ms (double), stored as integer ns.
  void get_ms(const std::string& key, int64_t& out_ns) {
    double ms = static_cast<double>(out_ns) / kNsPerMs;
    const double before = ms;
    get(key, ms);
    if (ms == before) return;
    if (std::abs(ms) > 1e9) return error(key, take(key), "out of range");
    out_ns = std::llround(ms * kNsPerMs);
  }

  template <class E>
  void get_enum(const std::string& key, E& out, EnumNames<E> names, bool allow_int) {
    const YAML::Node n = take(key);
    if (!n.IsDefined() || n.IsNull()) return;
    if (!n.IsScalar()) return error(key, n, "expected a scalar");
    const std::string s = n.Scalar();
    for (const auto& [name, value] : names) {
      if (s == name) {
        out = value;
        return;
      }
    }
    if (allow_int) {
      int i = 0;
      if (YAML::convert<int>::decode(n, i)) {
        out = static_cast<E>(i);  // range checked by validate(), which names the key
        return;
      }
    }
    std::string list;
    for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + std::string(name);
    error(key, n,
          "unknown value '" + s + "' (expected " + list + (allow_int ? " or a number" : "") + ")");
  }

  void get_vector(const std::string& key, double* out, size_t count) {
    const YAML::Node n = take(key);
    if (!n.IsDefined() || n.IsNull()) return;
    if (!n.IsSequence() || n.size() != count) {
      return error(key, n, "expected a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> v(count);
    for (size_t i = 0; i < count; ++i) {
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v[i]) || !std::isfinite(v[i])) {
        return error(key, n, "element " + std::to_string(i) + " is not a finite number");
      }
    }
    std::copy(v.begin(), v.end(), out);
  }

  /// Warns about keys nobody took; optionally keeps unknown scalars in `extra`.
  void finish(std::map<std::string, std::string>* extra = nullptr) {
    if (!node_.IsDefined() || node_.IsNull()) return;
    if (!node_.IsMap()) {
      result_.errors.push_back((section_.empty() ? "<root>" : section_) + line_of(node_) +
                               ": expected a mapping of keys");
      return;
    }
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (known_.count(key) != 0) continue;
      std::string note = "unknown key, ignored";
      if (extra != nullptr && kv.second.IsScalar()) {
        (*extra)[path(key)] = kv.second.Scalar();
        note = "unknown key, kept in FrlioConfig::extra";
      }
      result_.warnings.push_back(path(key) + line_of(kv.first) + ": " + note);
    }
  }

  void note(const std::string& key, const std::string& message) {
    result_.warnings.push_back(path(key) + ": " + message);
  }

 private:
  template <class T>
  static std::string kind() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean";
    if constexpr (std::is_same_v<T, int>) return "an integer";
    if constexpr (std::is_same_v<T, int64_t>) return "an integer";
    if constexpr (std::is_same_v<T, double>) return "a number";
    return "a string";
  }
  void error(const std::string& key, const YAML::Node& n, const std::string& why) {
    result_.errors.push_back(path(key) + line_of(n) + ": " + why);
  }

  YAML::Node node_;
  std::string section_;
  ConfigLoadResult& result_;
  std::set<std::string> known_;
};

/// FAST-LIO launch parameters that live at the root of its ROS 2 yaml (or as launch args).
void read_root_keys(SectionReader& root, FrlioConfig& c) {
  root.get("point_filter_num", c.preprocess.point_filter_num);
  root.get("max_iteration", c.estimator.max_iteration);
  root.get("filter_size_surf", c.estimator.filter_size_surf_m);
  root.get("filter_size_map", c.estimator.filter_size_map_m);
  root.get("cube_side_length", c.estimator.cube_side_length_m);
  bool feature_extract = false;
  root.get("feature_extract_enable", feature_extract);
  if (feature_extract)
    root.note("feature_extract_enable", "LOAM feature extraction is not implemented; ignored");
  bool unused = false;
  root.get("runtime_pos_log_enable", unused);
  std::string map_path;
  root.get("map_file_path", map_path);
}

void read_common(SectionReader r, FrlioConfig& c) {
  r.get("lid_topic", c.common.lid_topic);
  r.get("imu_topic", c.common.imu_topic);
  r.get("time_sync_en", c.common.time_sync_en);
  r.get("time_offset_lidar_to_imu", c.estimator.time_offset_lidar_to_imu_s);
  r.finish();
}

void read_preprocess(SectionReader r, FrlioConfig& c) {
  core::PreprocessParams& p = c.preprocess;
  r.get_enum("lidar_type", p.lidar_type, EnumNames<core::LidarType>(kLidarTypes), true);
  r.get("scan_line", p.scan_line);
  r.get("blind", p.blind_m);
  r.get_enum("timestamp_unit", p.timestamp_unit, EnumNames<core::TimestampUnit>(kTimestampUnits),
             true);
  r.get("scan_rate", p.scan_rate_hz);
  r.get("point_filter_num", p.point_filter_num);
  r.get("voxel_size", p.voxel_size_m);
  r.get_enum("voxel_mode", p.voxel_mode, EnumNames<core::VoxelMode>(kVoxelModes), false);
  r.get("max_abs_coord", p.max_abs_coord_m);
  bool feature_extract = false;
  r.get("feature_extract_enable", feature_extract);
  if (feature_extract)
    r.note("feature_extract_enable", "LOAM feature extraction is not implemented; ignored");
  r.finish();
}

void read_mapping(SectionReader r, FrlioConfig& c) {
  core::EstimatorParams& e = c.estimator;
  r.get("acc_cov", e.imu_noise.acc_cov);
  r.get("gyr_cov", e.imu_noise.gyr_cov);
  r.get("b_acc_cov", e.imu_noise.b_acc_cov);
  r.get("b_gyr_cov", e.imu_noise.b_gyr_cov);
  r.get("continuous_time_noise", e.imu_noise.continuous_time);
  r.get("fov_degree", c.fov.fov_degree);
  r.get("det_range", e.det_range_m);
  r.get("extrinsic_est_en", e.extrinsic.estimate_online);
  r.get_vector("extrinsic_T", e.extrinsic.t_i_l_m.data(), 3);
  double R[9];
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rm(R);
  Rm = e.extrinsic.R_i_l;
  r.get_vector("extrinsic_R", R, 9);  // row-major, as FAST-LIO writes it
  e.extrinsic.R_i_l = Rm;
  r.get("filter_size_surf", e.filter_size_surf_m);
  r.get("filter_size_map", e.filter_size_map_m);
  r.get("max_iteration", e.max_iteration);
  r.get("cube_side_length", e.cube_side_length_m);
  r.get("laser_point_cov", e.laser_point_cov);
  r.get("num_neighbors", e.num_neighbors);
  r.get("max_registration_points", e.max_registration_points);
  r.get("surface_memory_cell", e.surface_memory_cell_m);
  r.get("point_budget_warmup", e.point_budget_warmup_s);
  r.get("skip_represented_surface", e.skip_represented_surface);
  r.get("map_keep_first_point", e.map_keep_first_point);
  r.get("max_neighbor_sq_dist", e.max_neighbor_sq_dist_m2);
  r.get("plane_threshold", e.plane_threshold_m);
  r.get("plane_uncertainty", e.plane_uncertainty);
  r.get("plane_fit_variance", e.plane_fit_variance);
  r.get("convergence_eps", e.convergence_eps);
  r.get("residual_gate_factor", e.residual_gate_factor);
  r.get("init_insert_time", e.init_insert_time_s);
  r.get("max_imu_gap", e.max_imu_gap_s);
  r.get("degeneracy_min_facing_information", e.degeneracy_min_facing_information);
  r.get("degeneracy_min_eig_position", e.degeneracy_min_eig_position);
  r.get("degeneracy_min_eig_rotation", e.degeneracy_min_eig_rotation);
  r.get("degeneracy_confirm_scans", e.degeneracy_confirm_scans);
  int buffer = static_cast<int>(e.max_imu_buffer);
  r.get("max_imu_buffer", buffer);
  e.max_imu_buffer = buffer > 0 ? static_cast<size_t>(buffer) : 0;
  r.finish();
}

void read_init(SectionReader r, FrlioConfig& c) {
  core::InitParams& i = c.estimator.init;
  r.get("duration_s", i.duration_s);
  r.get("min_samples", i.min_samples);
  r.get("max_gyro_std_rad_s", i.max_gyro_std_rad_s);
  r.get("max_acc_std_ratio", i.max_acc_std_ratio);
  r.get("motion_block_s", i.motion_block_s);
  r.get("max_gyro_bias_rad_s", i.max_gyro_bias_rad_s);
  r.get("gravity_align", i.gravity_align);
  r.get_enum("acc_unit", i.acc_unit, EnumNames<core::AccelerationUnit>(kAccUnits), false);
  r.get("gravity_m_s2", i.gravity_m_s2);
  r.get("rescale_acc_to_gravity", i.rescale_acc_to_gravity);
  r.get("standstill_hold", i.standstill.enabled);
  r.get("standstill_velocity_sigma_m_s", i.standstill.velocity_sigma_m_s);
  r.get("standstill_max_gyro_change_rad_s", i.standstill.max_gyro_change_rad_s);
  r.get("standstill_max_acc_change_m_s2", i.standstill.max_acc_change_m_s2);
  r.get("standstill_max_displacement_m", i.standstill.max_displacement_m);
  r.finish();
}

void read_initial_cov(SectionReader r, FrlioConfig& c) {
  core::InitialCovarianceParams& v = c.estimator.initial_cov;
  r.get("pos_var", v.pos_var);
  r.get("rot_var", v.rot_var);
  r.get("R_i_l_var", v.R_i_l_var);
  r.get("t_i_l_var", v.t_i_l_var);
  r.get("vel_var", v.vel_var);
  r.get("b_g_var", v.b_g_var);
  r.get("b_a_var", v.b_a_var);
  r.get("grav_var", v.grav_var);
  r.finish();
}

void read_accumulator(SectionReader r, FrlioConfig& c) {
  core::AccumulatorParams& a = c.accumulator;
  r.get_enum("mode", a.mode, EnumNames<core::AccumulationMode>(kAccumulationModes), false);
  r.get_ms("window_ms", a.window_ns);
  r.get_ms("whole_scan_min_span_ms", a.whole_scan_min_span_ns);
  r.get_ms("max_gap_ms", a.max_gap_ns);
  r.get_ms("close_tolerance_ms", a.close_tolerance_ns);
  r.get_ms("clock_jump_forward_ms", a.clock_jump_forward_ns);
  r.get_ms("clock_jump_backward_ms", a.clock_jump_backward_ns);
  r.get("backward_confirm_packets", a.backward_confirm_packets);
  r.get_ms("max_packet_span_ms", a.max_packet_span_ns);
  r.get("max_points_per_scan", a.max_points_per_scan);
  r.get("short_fraction", a.short_fraction);
  r.finish();
}

void read_sync(SectionReader r, FrlioConfig& c) {
  r.get_ms("imu_lead_ms", c.sync.imu_lead_ns);
  r.get_ms("imu_gap_ms", c.sync.imu_gap_ns);
  r.get("max_pending_scans", c.sync.max_pending_scans);
  r.get("max_imu_buffer", c.sync.max_imu_buffer);
  r.get("drop_short_scans", c.sync.drop_short_scans);
  r.finish();
}

/// Returns whether the file set publish.vel_filter_alpha (fr-lio's name for flight.alpha).
bool read_publish(SectionReader r, FrlioConfig& c) {
  PublishParams& p = c.publish;
  const bool vel_filter_alpha_given = r.take("vel_filter_alpha").IsDefined();
  r.get_enum("mode", p.mode, EnumNames<PublishMode>(kPublishModes), false);
  r.get("path_rate_hz", p.path_rate_hz);
  r.get("vel_filter_alpha", p.vel_filter_alpha);
  r.get("path_en", p.path_en);
  r.get("scan_publish_en", p.scan_publish_en);
  r.get("dense_publish_en", p.dense_publish_en);
  r.get("scan_bodyframe_pub_en", p.scan_bodyframe_pub_en);
  r.get("odom_frame", p.odom_frame);
  r.get("body_frame", p.body_frame);
  r.finish(&c.extra);
  return vel_filter_alpha_given;
}

/// The flight layer's struct, every key; a fr-lio file's publish.vel_filter_alpha becomes
/// flight.alpha unless the flight section sets alpha itself.
void read_flight(SectionReader r, FrlioConfig& c, bool vel_filter_alpha_given) {
  FlightParams& f = c.flight;
  r.get_enum("propagation", f.propagation, EnumNames<PropagationMode>(kPropagationModes), false);
  r.get("chain_after_s", f.chain_after_s);
  const bool alpha_given = r.take("alpha").IsDefined();
  if (vel_filter_alpha_given && !alpha_given) f.alpha = c.publish.vel_filter_alpha;
  r.get("alpha", f.alpha);
  r.get_enum("pose_filter", f.pose_filter, EnumNames<flight::PoseFilterMode>(kPoseFilterModes),
             false);
  r.get_enum("position_filter", f.position_filter,
             EnumNames<flight::PositionFilterMode>(kPositionFilterModes), false);
  r.get_enum("velocity_filter", f.velocity_filter,
             EnumNames<flight::VelocityFilterMode>(kVelocityFilterModes), false);
  r.get("snap_after_gap_s", f.snap_after_gap_s);
  r.get("level_output", f.level_output);
  r.get("corrected_max_age_s", f.corrected_max_age_s);
  r.get("imu_only_horizon_s", f.imu_only_horizon_s);
  r.get("reset_jump_m", f.reset_jump_m);
  r.get("reset_jump_rad", f.reset_jump_rad);
  r.finish(&c.extra);
}

void read_pcd_save(SectionReader r, FrlioConfig& c) {
  r.get("pcd_save_en", c.pcd_save.pcd_save_en);
  r.get("interval", c.pcd_save.interval);
  r.finish();
}

/// FAST-LIO's ROS 2 yaml nests everything as `<node>: {ros__parameters: {...}}`.
YAML::Node unwrap_ros2(const YAML::Node& root) {
  if (!root.IsMap() || root.size() != 1) return root;
  const YAML::Node inner = root.begin()->second;
  if (inner.IsMap() && inner["ros__parameters"] && inner.size() == 1)
    return inner["ros__parameters"];
  return root;
}

// ---- writing ----

std::string number(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float in YAML
  return s;
}
std::string ms(int64_t ns) {
  return number(static_cast<double>(ns) / kNsPerMs);
}
std::string quoted(const std::string& s) {
  // YAML double-quoted scalar: escape quotes, backslashes and control characters.
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7F) {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}
std::string boolean(bool b) {
  return b ? "true" : "false";
}

class Writer {
 public:
  void section(const std::string& name) { os_ << (os_.tellp() > 0 ? "\n" : "") << name << ":\n"; }
  void kv(const std::string& key, const std::string& value, const std::string& comment = "") {
    os_ << "  " << key << ": " << value;
    if (!comment.empty()) os_ << "  # " << comment;
    os_ << "\n";
  }
  [[nodiscard]] std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

}  // namespace

ConfigLoadResult load_config_string(const std::string& yaml, const std::string& source) {
  ConfigLoadResult result;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    result.errors.push_back(source + ": YAML syntax error at line " +
                            std::to_string(e.mark.line + 1) + ", column " +
                            std::to_string(e.mark.column + 1) + ": " + e.msg);
    return result;
  }
  if (!root.IsDefined() || root.IsNull()) {
    result.warnings.push_back(source + ": empty document, defaults used");
  } else if (!root.IsMap()) {
    result.errors.push_back(source + ": top level must be a mapping of sections");
    return result;
  } else {
    root = unwrap_ros2(root);
    FrlioConfig& c = result.config;
    SectionReader top(root, "", result);
    read_root_keys(top, c);
    try {
      read_common(SectionReader(top.take("common"), "common", result), c);
      read_preprocess(SectionReader(top.take("preprocess"), "preprocess", result), c);
      read_mapping(SectionReader(top.take("mapping"), "mapping", result), c);
      read_init(SectionReader(top.take("init"), "init", result), c);
      read_initial_cov(SectionReader(top.take("initial_cov"), "initial_cov", result), c);
      read_accumulator(SectionReader(top.take("accumulator"), "accumulator", result), c);
      read_sync(SectionReader(top.take("sync"), "sync", result), c);
      const bool vel_filter_alpha_given =
          read_publish(SectionReader(top.take("publish"), "publish", result), c);
      read_flight(SectionReader(top.take("flight"), "flight", result), c, vel_filter_alpha_given);
      read_pcd_save(SectionReader(top.take("pcd_save"), "pcd_save", result), c);
      top.finish();
    } catch (const YAML::Exception& e) {  // e.g. a non-scalar map key
      result.errors.push_back(source + ": malformed YAML structure at line " +
                              std::to_string(e.mark.line + 1) + ": " + e.msg);
      return result;
    }
  }
  if (result.errors.empty()) {
    for (std::string& e : result.config.validate()) result.errors.push_back(std::move(e));
  }
  if (source != "<string>") {
    for (std::string& e : result.errors) e = source + ": " + e;
    for (std::string& w : result.warnings) w = source + ": " + w;
  }
  return result;
}

ConfigLoadResult load_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ConfigLoadResult r;
    r.errors.push_back(path + ": cannot open config file");
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  constexpr size_t kMaxConfigBytes = 16u << 20;  // a config, not a data file
  if (ss.tellp() > static_cast<std::streamoff>(kMaxConfigBytes)) {
    ConfigLoadResult r;
    r.errors.push_back(path + ": larger than 16 MiB, not a config file");
    return r;
  }
  return load_config_string(ss.str(), path);
}

std::string to_yaml(const FrlioConfig& c) {
  Writer w;
  w.section("common");
  w.kv("lid_topic", quoted(c.common.lid_topic));
  w.kv("imu_topic", quoted(c.common.imu_topic));
  w.kv("time_sync_en", boolean(c.common.time_sync_en));
  w.kv("time_offset_lidar_to_imu", number(c.estimator.time_offset_lidar_to_imu_s), "s");

  const core::PreprocessParams& p = c.preprocess;
  w.section("preprocess");
  w.kv("lidar_type", std::to_string(static_cast<int>(p.lidar_type)),
       enum_name(EnumNames<core::LidarType>(kLidarTypes), p.lidar_type));
  w.kv("scan_line", std::to_string(p.scan_line));
  w.kv("blind", number(p.blind_m), "m");
  w.kv("timestamp_unit", std::to_string(static_cast<int>(p.timestamp_unit)),
       enum_name(EnumNames<core::TimestampUnit>(kTimestampUnits), p.timestamp_unit));
  w.kv("scan_rate", number(p.scan_rate_hz), "Hz");
  w.kv("point_filter_num", std::to_string(p.point_filter_num));
  w.kv("voxel_size", number(p.voxel_size_m), "m, 0 = off");
  w.kv("voxel_mode", enum_name(EnumNames<core::VoxelMode>(kVoxelModes), p.voxel_mode));
  w.kv("max_abs_coord", number(p.max_abs_coord_m), "m");

  const core::EstimatorParams& e = c.estimator;
  w.section("mapping");
  w.kv("acc_cov", number(e.imu_noise.acc_cov));
  w.kv("gyr_cov", number(e.imu_noise.gyr_cov));
  w.kv("b_acc_cov", number(e.imu_noise.b_acc_cov));
  w.kv("b_gyr_cov", number(e.imu_noise.b_gyr_cov));
  w.kv("continuous_time_noise", boolean(e.imu_noise.continuous_time));
  w.kv("fov_degree", number(c.fov.fov_degree));
  w.kv("det_range", number(e.det_range_m), "m");
  w.kv("extrinsic_est_en", boolean(e.extrinsic.estimate_online));
  const Eigen::Vector3d& t = e.extrinsic.t_i_l_m;
  w.kv("extrinsic_T", "[" + number(t.x()) + ", " + number(t.y()) + ", " + number(t.z()) + "]",
       "m, LiDAR origin in the IMU frame");
  std::string R = "[";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      R += number(e.extrinsic.R_i_l(i, j)) + (i == 2 && j == 2 ? "]" : ", ");
  }
  w.kv("extrinsic_R", R, "row-major R_i_l");
  w.kv("filter_size_surf", number(e.filter_size_surf_m), "m");
  w.kv("filter_size_map", number(e.filter_size_map_m), "m");
  w.kv("max_iteration", std::to_string(e.max_iteration));
  w.kv("cube_side_length", number(e.cube_side_length_m), "m");
  w.kv("laser_point_cov", number(e.laser_point_cov), "m^2");
  w.kv("num_neighbors", std::to_string(e.num_neighbors));
  w.kv("max_registration_points", std::to_string(e.max_registration_points));
  w.kv("surface_memory_cell", number(e.surface_memory_cell_m), "m");
  w.kv("point_budget_warmup", number(e.point_budget_warmup_s), "s");
  w.kv("skip_represented_surface", boolean(e.skip_represented_surface));
  w.kv("map_keep_first_point", boolean(e.map_keep_first_point));
  w.kv("max_neighbor_sq_dist", number(e.max_neighbor_sq_dist_m2), "m^2");
  w.kv("plane_threshold", number(e.plane_threshold_m), "m");
  w.kv("plane_uncertainty", boolean(e.plane_uncertainty));
  w.kv("plane_fit_variance", boolean(e.plane_fit_variance));
  w.kv("convergence_eps", number(e.convergence_eps));
  w.kv("residual_gate_factor", number(e.residual_gate_factor));
  w.kv("init_insert_time", number(e.init_insert_time_s), "s");
  w.kv("max_imu_gap", number(e.max_imu_gap_s), "s");
  w.kv("degeneracy_min_facing_information", number(e.degeneracy_min_facing_information));
  w.kv("degeneracy_min_eig_position", number(e.degeneracy_min_eig_position));
  w.kv("degeneracy_min_eig_rotation", number(e.degeneracy_min_eig_rotation));
  w.kv("degeneracy_confirm_scans", std::to_string(e.degeneracy_confirm_scans));
  w.kv("max_imu_buffer", std::to_string(e.max_imu_buffer));

  const core::InitParams& i = e.init;
  w.section("init");
  w.kv("duration_s", number(i.duration_s));
  w.kv("min_samples", std::to_string(i.min_samples));
  w.kv("max_gyro_std_rad_s", number(i.max_gyro_std_rad_s));
  w.kv("max_acc_std_ratio", number(i.max_acc_std_ratio));
  w.kv("motion_block_s", number(i.motion_block_s));
  w.kv("max_gyro_bias_rad_s", number(i.max_gyro_bias_rad_s));
  w.kv("gravity_align", boolean(i.gravity_align));
  w.kv("acc_unit", enum_name(EnumNames<core::AccelerationUnit>(kAccUnits), i.acc_unit));
  w.kv("gravity_m_s2", number(i.gravity_m_s2));
  w.kv("rescale_acc_to_gravity", boolean(i.rescale_acc_to_gravity));
  w.kv("standstill_hold", boolean(i.standstill.enabled));
  w.kv("standstill_velocity_sigma_m_s", number(i.standstill.velocity_sigma_m_s));
  w.kv("standstill_max_gyro_change_rad_s", number(i.standstill.max_gyro_change_rad_s));
  w.kv("standstill_max_acc_change_m_s2", number(i.standstill.max_acc_change_m_s2));
  w.kv("standstill_max_displacement_m", number(i.standstill.max_displacement_m));

  const core::InitialCovarianceParams& v = e.initial_cov;
  w.section("initial_cov");
  w.kv("pos_var", number(v.pos_var));
  w.kv("rot_var", number(v.rot_var));
  w.kv("R_i_l_var", number(v.R_i_l_var));
  w.kv("t_i_l_var", number(v.t_i_l_var));
  w.kv("vel_var", number(v.vel_var));
  w.kv("b_g_var", number(v.b_g_var));
  w.kv("b_a_var", number(v.b_a_var));
  w.kv("grav_var", number(v.grav_var));

  const core::AccumulatorParams& a = c.accumulator;
  w.section("accumulator");
  w.kv("mode", enum_name(EnumNames<core::AccumulationMode>(kAccumulationModes), a.mode));
  w.kv("window_ms", ms(a.window_ns));
  w.kv("whole_scan_min_span_ms", ms(a.whole_scan_min_span_ns));
  w.kv("max_gap_ms", ms(a.max_gap_ns));
  w.kv("close_tolerance_ms", ms(a.close_tolerance_ns));
  w.kv("clock_jump_forward_ms", ms(a.clock_jump_forward_ns));
  w.kv("clock_jump_backward_ms", ms(a.clock_jump_backward_ns));
  w.kv("backward_confirm_packets", std::to_string(a.backward_confirm_packets));
  w.kv("max_packet_span_ms", ms(a.max_packet_span_ns));
  w.kv("max_points_per_scan", std::to_string(a.max_points_per_scan));
  w.kv("short_fraction", number(a.short_fraction));

  w.section("sync");
  w.kv("imu_lead_ms", ms(c.sync.imu_lead_ns));
  w.kv("imu_gap_ms", ms(c.sync.imu_gap_ns));
  w.kv("max_pending_scans", std::to_string(c.sync.max_pending_scans));
  w.kv("max_imu_buffer", std::to_string(c.sync.max_imu_buffer));
  w.kv("drop_short_scans", boolean(c.sync.drop_short_scans));

  const PublishParams& pub = c.publish;
  w.section("publish");
  w.kv("mode", enum_name(EnumNames<PublishMode>(kPublishModes), pub.mode));
  w.kv("path_rate_hz", number(pub.path_rate_hz));
  w.kv("vel_filter_alpha", number(pub.vel_filter_alpha));
  w.kv("path_en", boolean(pub.path_en));
  w.kv("scan_publish_en", boolean(pub.scan_publish_en));
  w.kv("dense_publish_en", boolean(pub.dense_publish_en));
  w.kv("scan_bodyframe_pub_en", boolean(pub.scan_bodyframe_pub_en));
  w.kv("odom_frame", quoted(pub.odom_frame));
  w.kv("body_frame", quoted(pub.body_frame));
  const FlightParams& f = c.flight;
  std::vector<std::pair<std::string, std::string>> flight_extra;
  for (const auto& [key, value] : c.extra) {
    if (key.rfind("publish.", 0) == 0)
      w.kv(quoted(key.substr(8)), quoted(value), "unknown key, passed through");
    if (key.rfind("flight.", 0) == 0) flight_extra.emplace_back(key.substr(7), value);
  }

  w.section("flight");
  w.kv("propagation", enum_name(EnumNames<PropagationMode>(kPropagationModes), f.propagation));
  w.kv("chain_after_s", number(f.chain_after_s));
  w.kv("alpha", number(f.alpha));
  w.kv("pose_filter",
       enum_name(EnumNames<flight::PoseFilterMode>(kPoseFilterModes), f.pose_filter));
  w.kv("position_filter",
       enum_name(EnumNames<flight::PositionFilterMode>(kPositionFilterModes), f.position_filter));
  w.kv("velocity_filter",
       enum_name(EnumNames<flight::VelocityFilterMode>(kVelocityFilterModes), f.velocity_filter));
  w.kv("snap_after_gap_s", number(f.snap_after_gap_s));
  w.kv("level_output", boolean(f.level_output));
  w.kv("corrected_max_age_s", number(f.corrected_max_age_s));
  w.kv("imu_only_horizon_s", number(f.imu_only_horizon_s));
  w.kv("reset_jump_m", number(f.reset_jump_m));
  w.kv("reset_jump_rad", number(f.reset_jump_rad));
  for (const auto& [key, value] : flight_extra)
    w.kv(quoted(key), quoted(value), "unknown key, passed through");

  w.section("pcd_save");
  w.kv("pcd_save_en", boolean(c.pcd_save.pcd_save_en));
  w.kv("interval", std::to_string(c.pcd_save.interval));
  return w.str();
}

}  // namespace frlio::io
