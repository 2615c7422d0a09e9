// PCD point-cloud files (PCL's format, v0.7): fields x y z [intensity], DATA ascii or binary.
// Hand-written (PCL is far too heavy a dependency for this). binary_compressed is not read.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace frlio::io {

/// A cloud: points (m, in whatever frame the caller documents) and optional per-point intensity
/// (empty, or the same size as points).
struct PcdCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> intensity;
};

enum class PcdFormat { kAscii, kBinary };

/// Writes a PCD v0.7 file with FIELDS x y z [intensity] as F4, WIDTH = size, HEIGHT = 1.
/// Throws std::invalid_argument when intensity is neither empty nor points-sized, FileError on I/O.
void write_pcd(const std::string& path, const PcdCloud& cloud,
               PcdFormat format = PcdFormat::kBinary);

/// Reads a PCD file with DATA ascii or binary. Fields x, y, z are required (any of the numeric
/// types F4 F8 I1 I2 I4 U1 U2 U4); intensity is read when present; other fields are skipped.
/// Throws FileError naming the file and the line (header, ascii) or byte offset (binary) on a bad
/// header, an unsupported DATA kind, a size that does not match the file, or a malformed value.
PcdCloud read_pcd(const std::string& path);

}  // namespace frlio::io
