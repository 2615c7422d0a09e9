// JSON report (see report.hpp). Hand-written writer: no JSON library is in the Debian set we use.
#include <cmath>
#include <cstdio>
#include <string>

#include "eval/report.hpp"

namespace frlio::eval {
namespace {

class JsonWriter {
 public:
  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }
  void key(const std::string& k) {
    comma();
    string(k);
    out_ += ':';
    after_key_ = true;
  }
  void value(double v) {
    comma();
    if (!std::isfinite(v)) {
      out_ += "null";
      return;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.9g", v);
    out_ += buffer;
  }
  void value(size_t v) {
    comma();
    out_ += std::to_string(v);
  }
  void value(int64_t v) {
    comma();
    out_ += std::to_string(v);
  }
  void value(bool v) {
    comma();
    out_ += v ? "true" : "false";
  }
  void value(const std::string& v) {
    comma();
    string(v);
  }
  void null() {
    comma();
    out_ += "null";
  }
  template <typename T>
  void field(const std::string& k, const T& v) {
    key(k);
    value(v);
  }
  void field(const std::string& k, const char* v) { field(k, std::string(v)); }
  void vec3(const std::string& k, const Eigen::Vector3d& v) {
    key(k);
    begin_array();
    for (int i = 0; i < 3; ++i) value(v(i));
    end_array();
  }
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  void open(char c) {
    comma();
    out_ += c;
    first_ = true;
  }
  void close(char c) {
    out_ += c;
    first_ = false;
  }
  void comma() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_ && !out_.empty()) out_ += ',';
    first_ = false;
  }
  void string(const std::string& s) {
    out_ += '"';
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += static_cast<char>(c);
      } else if (c < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
        out_ += buffer;
      } else {
        out_ += static_cast<char>(c);
      }
    }
    out_ += '"';
  }
  std::string out_;
  bool first_ = true;
  bool after_key_ = false;
};

void stats(JsonWriter& j, const std::string& name, const ErrorStats& s, const char* unit) {
  j.key(name);
  j.begin_object();
  j.field("count", s.count);
  const std::string u = unit;
  j.field("rmse_" + u, s.rmse);
  j.field("mean_" + u, s.mean);
  j.field("median_" + u, s.median);
  j.field("std_" + u, s.std);
  j.field("min_" + u, s.min);
  j.field("max_" + u, s.max);
  j.end_object();
}

void intervals(JsonWriter& j, const std::string& name, const IntervalStats& s) {
  j.key(name);
  j.begin_object();
  j.field("count", s.count);
  j.field("mean_ms", s.mean_ms);
  j.field("std_ms", s.std_ms);
  j.field("p50_ms", s.p50_ms);
  j.field("p99_ms", s.p99_ms);
  j.field("min_ms", s.min_ms);
  j.field("max_ms", s.max_ms);
  j.field("rate_hz", s.rate_hz);
  j.field("non_increasing", s.non_increasing);
  j.end_object();
}

void velocity(JsonWriter& j, const std::string& name, const VelocityResult& v) {
  j.key(name);
  j.begin_object();
  j.field("reference", v.reference);
  j.field("count", v.count);
  j.vec3("rmse_mps", v.rmse_mps);
  j.vec3("mean_error_mps", v.mean_error_mps);
  j.vec3("est_peak_to_peak_mps", v.est_peak_to_peak_mps);
  j.vec3("ref_peak_to_peak_mps", v.ref_peak_to_peak_mps);
  j.end_object();
}

}  // namespace

std::string to_json(const EvalReport& report) {
  JsonWriter j;
  j.begin_object();
  j.field("tool", "frlio eval");
  j.key("ground_truth");
  j.begin_object();
  j.field("poses", report.gt_poses);
  j.field("start_ns", report.gt_span.start_ns);
  j.field("end_ns", report.gt_span.end_ns);
  j.field("motion_onset_found", report.onset.found);
  j.key("motion_onset_ns");
  report.onset.found ? j.value(report.onset.t_ns) : j.null();
  j.end_object();
  j.key("estimates");
  j.begin_array();
  for (const EstimateResult& r : report.estimates) {
    j.begin_object();
    j.field("label", r.label);
    j.field("poses", r.poses);
    j.field("associated", r.associated);
    j.field("dropped_outside_gt", r.dropped_outside);
    j.field("dropped_gt_gap", r.dropped_gap);
    j.key("alignment");
    j.begin_object();
    j.field("mode", to_string(r.alignment.mode));
    j.field("window_start_ns", r.alignment.window.start_ns);
    j.field("window_end_ns", r.alignment.window.end_ns);
    j.field("pairs", r.alignment.transform.count);
    j.field("well_conditioned", r.alignment.transform.well_conditioned);
    j.vec3("gt_spread_m", r.alignment.transform.dst_spread_m);
    j.key("R_gt_est");
    j.begin_array();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) j.value(r.alignment.transform.R(row, col));
    }
    j.end_array();
    j.vec3("t_gt_est_m", r.alignment.transform.t);
    j.end_object();
    j.key("ate");
    j.begin_object();
    stats(j, "translation", r.ate.translation_m, "m");
    stats(j, "rotation", r.ate.rotation_deg, "deg");
    j.end_object();
    j.key("tilt_vs_gravity");
    j.begin_object();
    stats(j, "unaligned", r.tilt_deg, "deg");
    j.end_object();
    if (r.ate_rmse_whole_alignment_m) {
      j.field("ate_rmse_whole_alignment_m", *r.ate_rmse_whole_alignment_m);
    }
    j.key("rpe");
    j.begin_array();
    for (const RpeResult& rpe : r.rpe) {
      j.begin_object();
      j.field("delta_s", rpe.delta_s);
      stats(j, "translation", rpe.translation_m, "m");
      stats(j, "rotation", rpe.rotation_deg, "deg");
      j.end_object();
    }
    j.end_array();
    if (r.velocity_vs_mocap) velocity(j, "velocity_vs_mocap", *r.velocity_vs_mocap);
    if (r.velocity_vs_sim) velocity(j, "velocity_vs_sim", *r.velocity_vs_sim);
    if (r.filter_noise) {
      j.key("filter_noise");
      j.begin_object();
      j.field("count", r.filter_noise->count);
      j.vec3("removed_std_mps", r.filter_noise->removed_std_mps);
      j.vec3("raw_peak_to_peak_mps", r.filter_noise->raw_peak_to_peak_mps);
      j.vec3("filtered_peak_to_peak_mps", r.filter_noise->filtered_peak_to_peak_mps);
      j.end_object();
    }
    intervals(j, "header_intervals", r.header_intervals);
    if (r.receive_intervals) intervals(j, "receive_intervals", *r.receive_intervals);
    j.key("dropouts");
    j.begin_array();
    for (const DropoutResult& d : r.dropouts) {
      j.begin_object();
      j.field("start_ns", d.window.start_ns);
      j.field("end_ns", d.window.end_ns);
      j.field("valid", d.valid);
      j.field("problem", d.problem);
      j.field("error_at_start_m", d.error_at_start_m);
      j.field("error_at_end_m", d.error_at_end_m);
      j.field("drift_m", d.drift_m);
      j.vec3("drift_vector_m", d.drift_vector_m);
      j.field("max_error_in_window_m", d.max_error_in_window_m);
      j.field("pre_level_m", d.pre_level_m);
      j.key("reconverge_s");
      d.reconverge_s ? j.value(*d.reconverge_s) : j.null();
      j.key("reconverge_corrections");
      d.reconverge_corrections ? j.value(static_cast<int64_t>(*d.reconverge_corrections))
                               : j.null();
      j.end_object();
    }
    j.end_array();
    j.key("warnings");
    j.begin_array();
    for (const auto& w : r.warnings) j.value(w);
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.key("warnings");
  j.begin_array();
  for (const auto& w : report.warnings) j.value(w);
  j.end_array();
  j.end_object();
  return j.str() + "\n";
}

}  // namespace frlio::eval
