// TUM trajectory reading and writing (see tum.hpp).
#include "io/files/tum.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <utility>

#include "io/files/file_error.hpp"
#include "io/files/text_number.hpp"

namespace frlio::io {
namespace {

std::string at_line(const std::string& path, size_t line_no, const std::string& problem) {
  return path + ":" + std::to_string(line_no) + ": " + problem;
}

std::ifstream open_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path + ": cannot open for reading: " + std::strerror(errno));
  return in;
}

template <typename OnPose, typename OnProblem>
void scan_tum(const std::string& path, OnPose&& on_pose, OnProblem&& on_problem) {
  std::ifstream in = open_text(path);
  std::string line;
  size_t line_no = 0;
  bool have_previous = false;
  int64_t previous_t_ns = 0;
  while (std::getline(in, line)) {
    ++line_no;
    TumPose pose;
    const std::string problem = parse_tum_line(line, pose);
    if (problem == "skip") continue;
    if (!problem.empty()) {
      on_problem(at_line(path, line_no, problem), false);
      continue;
    }
    if (have_previous && pose.t_ns <= previous_t_ns) {
      char a[32], b[32];
      on_problem(at_line(path, line_no,
                         "timestamp " + std::string(detail::format_ns_as_seconds(pose.t_ns, a)) +
                             " s is not after the previous " +
                             std::string(detail::format_ns_as_seconds(previous_t_ns, b)) +
                             " s (out of order or repeated)"),
                 true);
    }
    have_previous = true;
    previous_t_ns = pose.t_ns;
    on_pose(pose);
  }
}

}  // namespace

std::string parse_tum_line(const std::string& line, TumPose& out) {
  std::string_view view(line);
  const size_t first = view.find_first_not_of(" \t\r");
  if (first == std::string_view::npos || view[first] == '#') return "skip";
  std::string_view tokens[8];
  const int count = detail::split_tokens(view, tokens, 8);
  if (count != 8) {
    return "expected 8 fields 't x y z qx qy qz qw', found " + std::to_string(count);
  }
  const auto t_ns = detail::parse_seconds_to_ns(tokens[0]);
  if (!t_ns) return "bad timestamp '" + std::string(tokens[0]) + "'";
  double values[7];
  static constexpr const char* kNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int i = 0; i < 7; ++i) {
    const auto v = detail::parse_double(tokens[i + 1]);
    if (!v)
      return std::string("bad number for ") + kNames[i] + " '" + std::string(tokens[i + 1]) + "'";
    if (!std::isfinite(*v)) return std::string("non-finite ") + kNames[i];
    values[i] = *v;
  }
  Eigen::Quaterniond q(values[6], values[3], values[4], values[5]);
  const double norm = q.norm();
  if (!(norm > 1e-9)) return "zero-norm quaternion";
  out.t_ns = *t_ns;
  out.p = Eigen::Vector3d(values[0], values[1], values[2]);
  out.q = Eigen::Quaterniond(q.coeffs() / norm);
  return {};
}

std::vector<TumPose> read_tum(const std::string& path) {
  std::vector<TumPose> poses;
  scan_tum(
      path, [&](const TumPose& pose) { poses.push_back(pose); },
      [&](const std::string& message, bool) { throw FileError(message); });
  return poses;
}

TumReadResult read_tum_lenient(const std::string& path) {
  TumReadResult result;
  scan_tum(
      path, [&](const TumPose& pose) { result.poses.push_back(pose); },
      [&](const std::string& message, bool) { result.issues.push_back(message); });
  return result;
}

std::string format_tum_line(const TumPose& pose) {
  char stamp[32];
  const std::string_view t = detail::format_ns_as_seconds(pose.t_ns, stamp);
  char buffer[256];
  const int n = std::snprintf(buffer, sizeof(buffer), " %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                              pose.p.x(), pose.p.y(), pose.p.z(), pose.q.x(), pose.q.y(),
                              pose.q.z(), pose.q.w());
  std::string line(t);
  line.append(buffer, n > 0 ? static_cast<size_t>(n) : 0);
  return line;
}

void write_tum(const std::string& path, std::span<const TumPose> poses) {
  TumWriter writer(path);
  for (const TumPose& pose : poses) writer.write(pose);
  writer.close();
}

TumWriter::TumWriter(const std::string& path, bool write_header) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw FileError(path + ": cannot open for writing: " + std::strerror(errno));
  if (write_header) std::fputs("# timestamp tx ty tz qx qy qz qw\n", file_);
}

TumWriter::~TumWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

TumWriter::TumWriter(TumWriter&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, nullptr)),
      count_(other.count_) {}

TumWriter& TumWriter::operator=(TumWriter&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, nullptr);
    count_ = other.count_;
  }
  return *this;
}

void TumWriter::write(const TumPose& pose) {
  if (file_ == nullptr) throw FileError(path_ + ": write after close");
  const std::string line = format_tum_line(pose);
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fputc('\n', file_);
  ++count_;
}

void TumWriter::write(int64_t t_ns, const Eigen::Vector3d& p_w_b, const Eigen::Quaterniond& q_w_b) {
  write(TumPose{t_ns, p_w_b, q_w_b});
}

void TumWriter::flush() {
  if (file_ != nullptr) std::fflush(file_);
}

void TumWriter::close() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw FileError(path_ + ": write failed (disk full?)");
}

}  // namespace frlio::io
