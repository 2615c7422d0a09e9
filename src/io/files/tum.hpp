// TUM trajectory files: `t x y z qx qy qz qw` per line (t in seconds), as evo and the TUM RGB-D
// benchmark tools read them. Hand-written: no Debian library reads this format.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frlio::io {

/// One pose T_w_b at t_ns: p = p_w_b (m), q = q_w_b (unit, Hamilton, maps body into world).
struct TumPose {
  int64_t t_ns = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// Result of a lenient read: the poses that parsed and one "file:line: problem" per bad line.
struct TumReadResult {
  std::vector<TumPose> poses;
  std::vector<std::string> issues;
};

/// Strict read. Blank lines and lines starting with '#' are skipped; fields may be separated by
/// spaces, tabs or commas. Throws FileError ("path:line: problem") on the first line that does not
/// have 8 finite numbers, has a zero-norm quaternion, or whose stamp is not later than the
/// previous one. Quaternions are normalised. Timestamps are parsed from the decimal text exactly
/// (no double rounding) when written without an exponent.
std::vector<TumPose> read_tum(const std::string& path);

/// Lenient read: bad lines are skipped and reported; out-of-order or repeated stamps are kept in
/// file order and reported. Throws FileError only when the file cannot be opened.
TumReadResult read_tum_lenient(const std::string& path);

/// Parses one TUM line into `out`. Returns an empty string on success, otherwise the problem
/// (without file:line). Comment/blank lines return "skip".
std::string parse_tum_line(const std::string& line, TumPose& out);

/// Formats one pose as a TUM line (no newline): t with 9 decimals from the integer ns, the other
/// values with 17 significant digits (round-trip exact).
std::string format_tum_line(const TumPose& pose);

/// Writes a whole trajectory (with a '#' header line). Throws FileError.
void write_tum(const std::string& path, std::span<const TumPose> poses);

/// Streaming TUM writer for long runs: one line per pose, buffered. Not thread-safe.
class TumWriter {
 public:
  /// Opens (truncates) `path`; throws FileError when it cannot.
  explicit TumWriter(const std::string& path, bool write_header = true);
  ~TumWriter();
  TumWriter(const TumWriter&) = delete;
  TumWriter& operator=(const TumWriter&) = delete;
  TumWriter(TumWriter&& other) noexcept;
  TumWriter& operator=(TumWriter&& other) noexcept;

  void write(const TumPose& pose);
  void write(int64_t t_ns, const Eigen::Vector3d& p_w_b, const Eigen::Quaterniond& q_w_b);
  void flush();
  /// Flushes and closes; throws FileError if a write failed. Idempotent.
  void close();
  [[nodiscard]] uint64_t count() const { return count_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t count_ = 0;
};

}  // namespace frlio::io
