// Typed access to sensor_msgs/PointCloud2 points (any datatype, either byte order) and a builder
// for xyz + intensity (+ per-point time) clouds.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "io/codec/decode_result.hpp"
#include "io/msg/point_cloud2.hpp"

namespace frlio::io::codec {

/// Where one scalar field lives inside a point.
struct FieldRef {
  uint32_t offset = 0;
  uint8_t datatype = 0;  ///< msg::PointField::kInt8 .. kFloat64
  std::string name;
};

/// Size in bytes of a PointField datatype, 0 if unknown.
std::size_t datatype_size(uint8_t datatype);

/// How per-point time is encoded.
enum class PointTimeBase : uint8_t {
  kNone,      ///< no time field: every point gets the header stamp
  kRelative,  ///< value * scale = ns after header.stamp
  kAbsolute,  ///< value * scale = ns since the epoch
};

/// A per-point time field and its meaning.
struct PointTimeField {
  FieldRef field;
  PointTimeBase base = PointTimeBase::kNone;
  double scale_to_ns = 0;  ///< multiply the stored value by this to get ns
};

/// FAST-LIO's `timestamp_unit`: the unit of a relative per-point time field.
enum class TimeUnit : uint8_t {
  kSeconds = 0,
  kMilliseconds = 1,
  kMicroseconds = 2,
  kNanoseconds = 3
};

/// How to find and read per-point time.
///  - kAuto picks by name: Velodyne `time` (float32 s, relative), Ouster `t` (uint32 ns, rel.),
///    `offset_time` (uint32 ns, rel.), Nebula `time_stamp` (uint32 ns, rel.), `timestamp`
///    (absolute: Livox float64 ns if the first finite value > 1e14, else Hesai float64 s).
///  - kRelativeUnit (FAST-LIO timestamp_unit override): field `field_name` (or the auto-detected
///    one) holds time relative to header.stamp in `unit`.
///  - kAuto with `field_name` set: that field, with the meaning of the same-named candidate
///    above (an unknown name is read as relative seconds).
///  - kIgnore: no per-point time.
struct PointTimePolicy {
  enum class Mode : uint8_t { kAuto, kRelativeUnit, kIgnore };
  Mode mode = Mode::kAuto;
  TimeUnit unit = TimeUnit::kSeconds;
  std::string field_name;  ///< empty: auto-detect the field
};

/// Read-only typed view of a PointCloud2. Validate first (status()); reads are bounds-safe only
/// on a valid view. Not owning: the cloud must outlive the view.
class PointCloud2View {
 public:
  explicit PointCloud2View(const msg::PointCloud2& cloud);

  /// kInconsistent if sizes disagree (row_step, data size, field past point_step, unknown
  /// datatype of x/y/z) or x/y/z are missing.
  [[nodiscard]] const DecodeResult& status() const { return status_; }
  [[nodiscard]] bool ok() const { return status_.ok(); }
  [[nodiscard]] std::size_t size() const { return ok() ? num_points_ : 0; }

  /// Field by exact name (first element if count > 1), if present with a known datatype and
  /// inside point_step.
  [[nodiscard]] std::optional<FieldRef> find(std::string_view name) const;
  /// Value of `field` of point i converted to double (i < size()).
  [[nodiscard]] double read(const FieldRef& field, std::size_t i) const;

  [[nodiscard]] float x(std::size_t i) const { return static_cast<float>(read(x_, i)); }
  [[nodiscard]] float y(std::size_t i) const { return static_cast<float>(read(y_, i)); }
  [[nodiscard]] float z(std::size_t i) const { return static_cast<float>(read(z_, i)); }
  /// `intensity`, else `reflectivity`, else nullopt.
  [[nodiscard]] const std::optional<FieldRef>& intensity_field() const { return intensity_; }
  /// `ring`, else `line`, else `channel`, else nullopt.
  [[nodiscard]] const std::optional<FieldRef>& ring_field() const { return ring_; }

  /// Resolves the per-point time field under `policy` (base kNone if there is none).
  [[nodiscard]] PointTimeField time_field(const PointTimePolicy& policy = {}) const;
  /// Absolute time of point i in ns given header stamp and a resolved time field; nullopt if the
  /// stored value is not finite.
  [[nodiscard]] std::optional<int64_t> point_time_ns(const PointTimeField& tf, std::size_t i,
                                                     int64_t header_stamp_ns) const;

 private:
  const msg::PointCloud2& cloud_;
  DecodeResult status_;
  std::size_t num_points_ = 0;
  FieldRef x_, y_, z_;
  std::optional<FieldRef> intensity_, ring_;
};

/// One point for build_point_cloud2.
struct XyziPoint {
  float x = 0, y = 0, z = 0;
  float intensity = 0;
};

/// Builds a dense, unorganised (height 1) little-endian PointCloud2 with float32 fields x, y, z,
/// intensity and, if `time_offset_s` is non-empty (same size as points; std::invalid_argument
/// otherwise), a Velodyne-style float32 `time` (s after header.stamp). point_step 16 or 20.
msg::PointCloud2 build_point_cloud2(const msg::Header& header, std::span<const XyziPoint> points,
                                    std::span<const float> time_offset_s = {});

}  // namespace frlio::io::codec
